"""Batched Newton(-Broyden) for a small system of k unknowns at each of n points.

The points advance together, one batch of residual evaluations per iteration, and each point
stops on its own. Where the caller gives the exact Jacobian with the residual (``exact``), each
iteration is one evaluation of both and nothing is approximated. Otherwise the Jacobian is
taken by forward differences at the first iterate (or given, e.g. a solved neighbour's, for a
continuation) and then carried by Broyden's rank-one update; it is refreshed by differences
where a step stopped reducing the (scaled) residual or the carried Jacobian is singular.
Steps are limited to a fraction of each unknown and the iterates kept inside bounds. Nothing
here knows what the unknowns are.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["NewtonResult", "Residual", "ResidualJacobian", "newton_broyden"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]
BoolArray = NDArray[np.bool_]

#: ``fun(x, idx) -> (r, scale)``: residuals ``r`` (k, m) of the trial points ``x`` (k, m), whose
#: columns belong to the points ``idx`` (m,), and the scale (k, m) each residual is judged by.
Residual = Callable[[FloatArray, IntArray], tuple[FloatArray, FloatArray]]

#: ``exact(x, idx) -> (r, scale, jac)``: a :data:`Residual` with its exact Jacobian ``jac``
#: (k, k, m), ``jac[i, j]`` = d r_i / d x_j, from one evaluation.
ResidualJacobian = Callable[[FloatArray, IntArray], tuple[FloatArray, FloatArray, FloatArray]]


@dataclass(frozen=True)
class NewtonResult:
    """Roots ``x`` (k, n), per-point convergence and iterations, the residual (k, n) at each
    point's last evaluated iterate, the Jacobian (k, k, n) its last step used (a start for a
    neighbouring problem) and the residual evaluations each point cost (``evaluations``)."""

    x: FloatArray
    converged: BoolArray
    iterations: IntArray
    residual: FloatArray
    jacobian: FloatArray
    evaluations: IntArray


@dataclass
class _State:
    """Per-point state of the iteration (Broyden Jacobian, last step and residual)."""

    x: FloatArray
    jac: FloatArray
    fresh: BoolArray
    last_dx: FloatArray
    last_r: FloatArray
    conv: BoolArray
    nit: IntArray
    act: BoolArray
    started: BoolArray  # last_r / last_dx hold a previous iterate (Broyden may update)
    nev: IntArray


def newton_broyden(
    fun: Residual,
    x0: ArrayLike,
    *,
    live: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    xtol: ArrayLike,
    fd_rel: ArrayLike,
    fd_floor: ArrayLike,
    step_frac: float,
    step_floor: ArrayLike,
    interior_rows: Sequence[int] = (),
    maxiter: int = 30,
    jac0: FloatArray | None = None,
    exact: ResidualJacobian | None = None,
) -> NewtonResult:
    """Solve r(x) = 0 at every point from ``x0`` (k, n).

    Parameters
    ----------
    fun : callable
        ``fun(x, idx) -> (r, scale)`` (see :data:`Residual`).
    live : (k, n) bool
        Unknowns that are solved; the others keep their start value (an identity row and
        column in the Jacobian, a zero step; their residual should be 0).
    lower, upper : (k, n)
        Bounds the iterates are clipped to.
    xtol : (k,)
        A point has converged when a full (unlimited) step is below ``xtol`` in every unknown.
    fd_rel, fd_floor : (k,)
        Finite-difference steps ``fd_rel * max(|x|, fd_floor)``.
    step_frac, step_floor : float, (k,)
        Steps are scaled down (all unknowns together) to at most ``step_frac |x| + step_floor``.
    interior_rows : sequence of int
        Unknowns whose root must lie above their lower bound: a point there has not converged,
        and one that stays on that bound for two iterates has failed.
    maxiter : int
        Iterations (each one batch of evaluations).
    jac0 : (k, k, n), optional
        A starting Jacobian (e.g. a solved neighbour's): points where it is finite skip the
        finite differences of the first iterate (one evaluation instead of 1 + live unknowns);
        it is corrected by Broyden's update and refreshed by differences like any other.
    exact : callable, optional
        ``exact(x, idx) -> (r, scale, jac)`` (see :data:`ResidualJacobian`): the residual and
        its exact Jacobian in one evaluation, called instead of ``fun`` at every iterate (one
        evaluation per point and iteration: no finite differences, no Broyden update;
        ``jac0`` is not needed). Unknowns that are not live get an identity row and column.

    Returns
    -------
    NewtonResult
        Points that failed (singular fresh Jacobian, stuck on a bound, out of iterations) are
        returned with ``converged`` False at their last iterate.
    """
    x = np.array(x0, dtype=float)
    k, n = x.shape
    live_, lo, hi = (np.broadcast_to(np.asarray(a), (k, n)) for a in (live, lower, upper))
    opts = {
        "xtol": np.asarray(xtol, float)[:, None],
        "fd_rel": np.asarray(fd_rel, float)[:, None],
        "fd_floor": np.asarray(fd_floor, float)[:, None],
        "step_floor": np.asarray(step_floor, float)[:, None],
    }
    jac = np.zeros((k, k, n))  # per-point Jacobian d r_i / d x_j (Broyden state)
    fresh = np.ones(n, bool)  # take a finite-difference Jacobian at this iterate
    if jac0 is not None:
        given = np.all(np.isfinite(jac0), axis=(0, 1))
        jac[:, :, given] = jac0[:, :, given]
        fresh &= ~given
    st = _State(
        x=x,
        jac=jac,
        fresh=fresh,
        last_dx=np.zeros((k, n)),
        last_r=np.zeros((k, n)),
        conv=np.zeros(n, bool),
        nit=np.zeros(n, int),
        act=np.ones(n, bool),
        started=np.zeros(n, bool),
        nev=np.zeros(n, int),
    )
    rows = list(interior_rows)
    for _ in range(maxiter):
        if not np.any(st.act):
            break
        _iterate(fun, st, live_, lo, hi, opts, step_frac, rows, exact)
    return NewtonResult(st.x, st.conv, st.nit, st.last_r, st.jac, st.nev)


def _exact_jacobian(
    exact: ResidualJacobian, st: _State, a: IntArray, xa: FloatArray, lv: BoolArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(r, scale, Jacobian (k, k, m)) of the active points ``a`` from one evaluation of the
    exact callback; identity rows and columns for the unknowns that are not live."""
    r, scale, jac = exact(xa, a)
    st.nev[a] += 1
    dead = ~lv  # (k, m)
    j_a = np.where(dead[:, None, :] | dead[None, :, :], 0.0, jac)
    k = xa.shape[0]
    for u in range(k):
        j_a[u, u] = np.where(dead[u], 1.0, j_a[u, u])
    return r, scale, j_a


def _fd_broyden_jacobian(
    fun: Residual,
    st: _State,
    a: IntArray,
    xa: FloatArray,
    lv: BoolArray,
    fd: BoolArray,
    opts: dict[str, FloatArray],
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(r, scale, Jacobian (k, k, m)) of the active points ``a``: one batch of evaluations,
    with the finite-difference columns of the points ``fd`` that take a fresh Jacobian; the
    others carry theirs by Broyden's rank-one update."""
    k = xa.shape[0]
    h = opts["fd_rel"] * np.maximum(np.abs(xa), opts["fd_floor"])
    # perturbed columns: the live unknowns of the points that take a fresh Jacobian
    cols = [np.flatnonzero(fd & lv[j]) for j in range(k)]
    xs = [xa]
    for j, idx in enumerate(cols):
        xp = xa[:, idx].copy()
        xp[j] += h[j, idx]
        xs.append(xp)
    sel = np.concatenate([np.arange(a.size), *cols])
    r_all, scale = fun(np.concatenate(xs, axis=1), a[sel])
    np.add.at(st.nev, a[sel], 1)
    na = a.size
    r = r_all[:, :na]
    j_a = st.jac[:, :, a]
    # Broyden's rank-one update where the Jacobian is carried over from a previous iterate
    b_idx = np.flatnonzero(~fd & st.started[a])
    if b_idx.size:
        dx = st.last_dx[:, a[b_idx]]
        dr = r[:, b_idx] - st.last_r[:, a[b_idx]]
        jb = j_a[:, :, b_idx]
        pred = np.einsum("ijn,jn->in", jb, dx)
        denom = np.maximum(np.sum(dx * dx, axis=0), 1e-300)
        j_a[:, :, b_idx] = jb + np.einsum("in,jn->ijn", dr - pred, dx) / denom
    fresh_idx = np.flatnonzero(fd)
    if fresh_idx.size:
        j_a[:, :, fresh_idx] = np.eye(k)[:, :, None]  # inert unknowns: identity row and column
        off = na
        for j, idx in enumerate(cols):
            if idx.size:
                j_a[:, j, idx] = (r_all[:, off : off + idx.size] - r[:, idx]) / h[j, idx]
            off += idx.size
    return r, scale[:, :na], j_a


def _iterate(
    fun: Residual,
    st: _State,
    live: NDArray[np.bool_],
    lo: FloatArray,
    hi: FloatArray,
    opts: dict[str, FloatArray],
    step_frac: float,
    rows: list[int],
    exact: ResidualJacobian | None = None,
) -> None:
    """One Newton(-Broyden) iteration of the active points, updating ``st`` in place."""
    k = st.x.shape[0]
    a = np.flatnonzero(st.act)
    xa = st.x[:, a]
    lv = live[:, a]
    if exact is not None:
        fd = np.ones(a.size, bool)  # every iterate has its own (exact) Jacobian
        r, norm, j_a = _exact_jacobian(exact, st, a, xa, lv)
    else:
        fd = st.fresh[a]
        r, norm, j_a = _fd_broyden_jacobian(fun, st, a, xa, lv, fd, opts)
    na = a.size
    started = st.started[a]
    jm = np.moveaxis(j_a, -1, 0)
    det = np.linalg.det(jm)
    ok = np.isfinite(det) & (det != 0.0)
    step = np.zeros((k, na))
    if np.any(ok):
        step[:, ok] = -np.linalg.solve(jm[ok], r[:, ok].T[:, :, None])[:, :, 0].T
    step = np.where(lv, step, 0.0)  # inert unknowns stay exactly where they are
    lim = step_frac * np.abs(xa) + opts["step_floor"]
    scale_step = np.min(np.minimum(1.0, lim / np.maximum(np.abs(step), 1e-300)), axis=0)
    x_new = np.clip(xa + scale_step * step, lo[:, a], hi[:, a])
    st.nit[a] += 1
    done = ok & (scale_step == 1.0) & np.all(np.abs(step) <= opts["xtol"], axis=0)
    on_bound = np.zeros(na, bool)
    for i in rows:
        done &= x_new[i] > lo[i, a]
        on_bound |= (x_new[i] == lo[i, a]) & (xa[i] == lo[i, a])
    # a carried Jacobian that stopped reducing the residual, or a singular one, is refreshed
    # by finite differences at the next iterate; a fresh (or exact) singular one fails
    r_norm = np.sqrt(np.sum(np.square(r / norm), axis=0))
    prev_norm = np.sqrt(np.sum(np.square(st.last_r[:, a] / norm), axis=0))
    worse = ~fd & started & (r_norm > prev_norm)
    failed = (~ok & fd) | on_bound
    st.jac[:, :, a] = j_a
    st.fresh[a] = worse | ~ok
    st.last_dx[:, a] = x_new - xa
    st.last_r[:, a] = r
    st.started[a] = True
    st.x[:, a] = x_new
    st.conv[a[done]] = True
    st.act[a[done | failed]] = False
