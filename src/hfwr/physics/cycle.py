"""Cycle evaluation, Eqs 23-25: the cycle-averaged lift coefficient and the upstroke fraction.

Eq 23: C_Z = mu <C_z,up> + (1 - mu) <C_z,down>, <.> the mean over a stroke's samples.
Eq 24: C_f,up = |<C_z,up>| + |<C_x,up>|.
Eq 25: mu = 0.65 (C_f,up - min C_f,up) / (max C_f,up - min C_f,up), min and max over the
hybrid-ratio sweep at one power.

Readings (``readings.mu_coupling``): ``"weight"`` evaluates the kinematics at a fixed mu and
uses Eq 25's mu only as the weight in Eq 23 (mu = 0 allowed); ``"kinematic"`` makes mu the
stroke split of the kinematics too, so mu over the sweep is a fixed point of Eqs 3-25, solved by
:func:`solve_mu_fixed_point` with mu bounded below by ``cycle.mu_floor``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.errors import InputError
from hfwr.solvers.fixed_point import solve_fixed_point

__all__ = [
    "RECENT_MAPS",
    "MuSolution",
    "cycle_lift_coefficient",
    "solve_mu_fixed_point",
    "upstroke_force_coefficient",
    "upstroke_fraction",
    "upstroke_fraction_jacobian",
]

FloatArray = NDArray[np.float64]


def cycle_lift_coefficient(cz_up: ArrayLike, cz_down: ArrayLike, mu: ArrayLike) -> FloatArray:
    """Cycle-averaged coefficient mu <C_up> + (1 - mu) <C_down> (Eq 23; also used for C_X)."""
    m = np.asarray(mu, float)
    return np.asarray(m * np.asarray(cz_up, float) + (1.0 - m) * np.asarray(cz_down, float))


def upstroke_force_coefficient(cz_up: ArrayLike, cx_up: ArrayLike) -> FloatArray:
    """C_f,up = |<C_z,up>| + |<C_x,up>| (Eq 24)."""
    return np.asarray(np.abs(np.asarray(cz_up, float)) + np.abs(np.asarray(cx_up, float)))


def upstroke_fraction(
    cf_up: ArrayLike,
    factor: float = 0.65,
    axis: int = -1,
    *,
    floor: float = 0.0,
    strict: bool = True,
    candidates: ArrayLike | None = None,
) -> FloatArray:
    """mu from Eq 25, normalising C_f,up over the ratio sweep along ``axis``, at least ``floor``:
    mu = max(floor, factor (C_f,up - min C_f,up) / (max C_f,up - min C_f,up)).

    ``candidates`` (one C_f,up per sweep, the shape of ``cf_up`` without ``axis``): the mu of
    each candidate instead, with the sweep's range extended by the candidate itself (Eq 25 over
    the sweep plus that point; docs/model.md, "Optimum").

    Raises InputError, if ``strict``, when a sweep has no spread (all C_f,up equal): Eq 25 is
    then undefined. Not strict, such a sweep maps to 0 (then the floor).
    """
    c = np.asarray(cf_up, float)
    lo = np.min(c, axis=axis, keepdims=True)
    hi = np.max(c, axis=axis, keepdims=True)
    x = c
    if candidates is not None:
        x = np.expand_dims(np.asarray(candidates, float), axis)
        lo, hi = np.minimum(lo, x), np.maximum(hi, x)
    if strict:
        span = hi - lo
        if np.any(span <= 0.0):
            raise InputError(
                "ratios: Eq 25 needs at least two hybrid ratios with different upstroke force "
                "coefficients at each power (it normalises C_f,up over the sweep)"
            )
    else:
        span = np.where(hi > lo, hi - lo, 1.0)
    # the maximum maps to factor exactly
    mu = np.maximum(floor, factor * ((x - lo) / span))
    return np.asarray(mu if candidates is None else np.squeeze(mu, axis=axis))


def upstroke_fraction_jacobian(
    cf_up: FloatArray, dcf_up: FloatArray, factor: float, floor: float = 0.0
) -> FloatArray:
    """Jacobian d mu_i / d x_j of Eq 25 row by row (:func:`upstroke_fraction` along the last
    axis of ``cf_up``, shape (rows, n)) where each C_f,up_i depends on its own x_i only, with
    derivative ``dcf_up`` (same shape). Block-diagonal (rows * n, rows * n); zero rows where
    the floor holds.
    """
    rows, n = cf_up.shape
    lo_i, hi_i = np.argmin(cf_up, axis=1), np.argmax(cf_up, axis=1)
    full = np.zeros((rows * n, rows * n))
    for b in range(rows):  # one n x n block per sweep
        lo, hi = cf_up[b, lo_i[b]], cf_up[b, hi_i[b]]
        span = hi - lo if hi > lo else 1.0
        u = (cf_up[b] - lo) / span
        blk = np.diag(dcf_up[b] / span)
        blk[:, lo_i[b]] -= dcf_up[b, lo_i[b]] / span * (1.0 - u)
        blk[:, hi_i[b]] -= dcf_up[b, hi_i[b]] / span * u
        blk *= factor
        blk[factor * u <= floor] = 0.0
        full[b * n : (b + 1) * n, b * n : (b + 1) * n] = blk
    return full


#: map evaluations of the mu fixed point kept for reuse at the same mu
RECENT_MAPS = 4


@dataclass(frozen=True)
class MuSolution:
    """Self-consistent mu over a sweep and the solver's diagnostics.

    ``residual`` is max |mu - G(mu)| after the solve; ``converged`` means residual <= tol.
    """

    mu: FloatArray
    converged: bool
    iterations: int
    evaluations: int
    residual: float
    method: str


def solve_mu_fixed_point(
    cf_at: Callable[[FloatArray, NDArray[np.int_]], FloatArray],
    shape: tuple[int, int],
    *,
    factor: float,
    floor: float,
    tol: float,
    maxiter: int,
    damped_steps: int,
    mu0: float = 0.5,
    step: float = 1e-6,
) -> MuSolution:
    """Solve mu = G(mu) = max(floor, Eq 25(C_f,up(mu))) over a (power, ratio) grid ``shape``.

    ``cf_at(mu, idx)`` returns C_f,up (Eq 24) of the flat points ``idx`` run with stroke
    splits ``mu``; a point's C_f,up depends on its own mu only, so the Jacobian of C_f,up is
    diagonal (one extra evaluation) and the normalisation's derivative is analytic
    (:func:`upstroke_fraction_jacobian`). Plain iteration cycles, so ``damped_steps`` damped
    steps mu <- (mu + G(mu)) / 2 start a Newton-type solve
    (:func:`hfwr.solvers.fixed_point.solve_fixed_point`). Convergence is judged on the full
    map: max |G(mu) - mu| <= tol; no fixed point need exist (docs/model.md, "Eq 25"), and an
    unconverged result says so.
    """
    n_pts = int(np.prod(shape))
    idx_all = np.arange(n_pts)
    count = {"n": 0}
    hi_mu = 1.0 - floor

    # the latest evaluations: the Newton-type solve evaluates the map again where it has just
    # done so (scipy checks the map and the Jacobian at the start before MINPACK asks for
    # both; the Jacobian is asked for where the map was evaluated)
    recent: list[tuple[FloatArray, FloatArray]] = []

    def cf(mu: FloatArray) -> FloatArray:
        m = np.clip(np.asarray(mu, float), floor, hi_mu)
        for seen, c_seen in recent:
            if np.array_equal(m, seen):
                return c_seen
        count["n"] += 1
        c_new = np.asarray(cf_at(m, idx_all), float)
        recent[:] = [(m.copy(), c_new), *recent[: RECENT_MAPS - 1]]
        return c_new

    def gmap(mu: FloatArray) -> FloatArray:
        g = upstroke_fraction(cf(mu).reshape(shape), factor, floor=floor, strict=False)
        return g.ravel()

    def jac(x: FloatArray) -> FloatArray:
        c = cf(x).reshape(shape)
        dc = (cf(x + step).reshape(shape) - c) / step
        return upstroke_fraction_jacobian(c, dc, factor, floor) - np.eye(n_pts)

    fp = solve_fixed_point(
        gmap,
        np.full(n_pts, float(np.clip(mu0, floor, factor))),
        jacobian=jac,
        lower=floor,
        upper=hi_mu,
        tol=tol,
        maxiter=maxiter,
        damped_steps=damped_steps,
    )
    return MuSolution(
        mu=fp.x.reshape(shape),
        converged=fp.converged,
        iterations=fp.iterations,
        evaluations=count["n"],
        residual=fp.residual,
        method="damped start + scipy.optimize.root (hybr, analytic normalisation Jacobian)",
    )
