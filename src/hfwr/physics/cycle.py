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
from scipy import optimize

from hfwr.errors import InputError

FloatArray = NDArray[np.float64]


def cycle_lift_coefficient(cz_up: ArrayLike, cz_down: ArrayLike, mu: ArrayLike) -> FloatArray:
    """Cycle-averaged coefficient mu <C_up> + (1 - mu) <C_down> (Eq 23; also used for C_X)."""
    m = np.asarray(mu, float)
    return np.asarray(m * np.asarray(cz_up, float) + (1.0 - m) * np.asarray(cz_down, float))


def upstroke_force_coefficient(cz_up: ArrayLike, cx_up: ArrayLike) -> FloatArray:
    """C_f,up = |<C_z,up>| + |<C_x,up>| (Eq 24)."""
    return np.asarray(np.abs(np.asarray(cz_up, float)) + np.abs(np.asarray(cx_up, float)))


def upstroke_fraction(cf_up: ArrayLike, factor: float = 0.65, axis: int = -1) -> FloatArray:
    """mu from Eq 25, normalising C_f,up over the ratio sweep along ``axis``.

    Raises InputError when the sweep has no spread (fewer than two distinct C_f,up values):
    Eq 25 is then undefined.
    """
    c = np.asarray(cf_up, float)
    lo = np.min(c, axis=axis, keepdims=True)
    hi = np.max(c, axis=axis, keepdims=True)
    span = hi - lo
    if np.any(span <= 0.0):
        raise InputError(
            "ratios: Eq 25 needs at least two hybrid ratios with different upstroke force "
            "coefficients at each power (it normalises C_f,up over the sweep)"
        )
    return np.asarray(factor * ((c - lo) / span))  # the maximum maps to factor exactly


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


def _normalised_map(c: FloatArray, factor: float, floor: float) -> FloatArray:
    lo = np.min(c, axis=-1, keepdims=True)
    hi = np.max(c, axis=-1, keepdims=True)
    span = np.where(hi > lo, hi - lo, 1.0)
    return np.asarray(np.maximum(floor, factor * ((c - lo) / span)))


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
    diagonal (one extra evaluation) and the normalisation's derivative is analytic. Plain
    iteration cycles, so ``damped_steps`` damped steps mu <- (mu + G(mu)) / 2 start a
    Newton-type solve, scipy.optimize.root (MINPACK hybrd) on the flattened system.
    Convergence is judged on the full map: max |G(mu) - mu| <= tol; no fixed point need
    exist (docs/model.md, "Eq 25"), and an unconverged result says so.
    """
    n_pts = int(np.prod(shape))
    idx_all = np.arange(n_pts)
    count = {"n": 0}
    hi_mu = 1.0 - floor

    def cf(mu: FloatArray) -> FloatArray:
        count["n"] += 1
        return np.asarray(cf_at(np.clip(np.asarray(mu, float), floor, hi_mu), idx_all), float)

    def gmap(mu: FloatArray) -> tuple[FloatArray, FloatArray]:
        c = cf(mu)
        return _normalised_map(c.reshape(shape), factor, floor).ravel(), c

    mu = np.full(n_pts, float(np.clip(mu0, floor, factor)))
    for _ in range(damped_steps):
        mu = 0.5 * (mu + gmap(mu)[0])

    def fun(x: FloatArray) -> FloatArray:
        return gmap(x)[0] - x

    def jac(x: FloatArray) -> FloatArray:
        c = cf(x).reshape(shape)
        dc = (cf(x + step).reshape(shape) - c) / step
        rows, n = shape
        lo_i, hi_i = np.argmin(c, axis=1), np.argmax(c, axis=1)
        full = np.zeros((n_pts, n_pts))
        for b in range(rows):  # one n x n block per power (n = number of ratios)
            lo, hi = c[b, lo_i[b]], c[b, hi_i[b]]
            span = hi - lo if hi > lo else 1.0
            u = (c[b] - lo) / span
            blk = np.diag(dc[b] / span)
            blk[:, lo_i[b]] -= dc[b, lo_i[b]] / span * (1.0 - u)
            blk[:, hi_i[b]] -= dc[b, hi_i[b]] / span * u
            blk *= factor
            blk[factor * u <= floor] = 0.0
            full[b * n : (b + 1) * n, b * n : (b + 1) * n] = blk - np.eye(n)
        return full

    sol = optimize.root(
        fun, mu, jac=jac, method="hybr", options={"xtol": 0.01 * tol, "maxfev": maxiter}
    )
    x = np.clip(sol.x, floor, hi_mu)
    g, _ = gmap(x)
    residual = float(np.max(np.abs(g - x)))
    return MuSolution(
        mu=x.reshape(shape),
        converged=residual <= tol,
        iterations=int(sol.nfev) + damped_steps,
        evaluations=count["n"],
        residual=residual,
        method="damped start + scipy.optimize.root (hybr, analytic normalisation Jacobian)",
    )
