"""Chandrupatla's bracketing root finder over a batch of scalar problems, with little overhead.

The same algorithm, arithmetic and termination as scipy's ``optimize.elementwise.find_root``
(scipy 1.17, ``scipy.optimize._chandrupatla``): every operation on the iterates is the one
scipy performs, in the same order, so the results are bit for bit scipy's
(``tests/test_solvers.py`` compares the two on random problems, a jump and the equilibrium's
own balances). What differs is the cost around it: scipy's elementwise framework (array-API
dispatch, result bookkeeping) takes about 0.2-0.3 ms per iteration, which dominated the
rotation-speed brackets of the equilibrium (each trial speed solves its own inflow by a
nested bracketing: about 12 iterations of tiny batches; issue 16, benchmarks/RESULTS.md, sixth
run). Here an iteration is a few numpy operations on the active problems, and the function
values at the bracket's ends can be given when the caller has them (they are evaluated
otherwise, as scipy does).

Chandrupatla, T. R. (1997). A new hybrid quadratic/bisection algorithm for finding the zero of
a nonlinear function without using derivatives. Adv. Eng. Softw. 28(3), 145-149.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ChandrupatlaResult", "chandrupatla"]

FloatArray = NDArray[np.float64]

_TINY = float(np.finfo(float).smallest_normal)
_EPS = float(np.finfo(float).eps)
# scipy's default: the number of bisections within the normal floating point numbers
_MAXITER = math.log2(float(np.finfo(float).max)) - math.log2(_TINY)
# scipy's status codes (scipy._lib._elementwise_iterative_method)
_CONVERGED, _SIGNERR, _CONVERR, _VALUEERR, _IN_PROGRESS = 0, -1, -2, -3, 1


class ChandrupatlaResult:
    """``x`` (the bracket end of smaller |f|), ``f_x``, ``success``, ``status`` (scipy's
    codes), ``nit``, ``nfev``, ``bracket`` = (lo, hi) and ``f_bracket``, one entry per
    problem, as scipy's ``find_root`` result."""

    def __init__(self, n: int) -> None:
        self.x = np.zeros(n)
        self.f_x = np.zeros(n)
        self.status = np.full(n, _IN_PROGRESS, dtype=np.int32)
        self.nit = np.zeros(n, dtype=np.int32)
        self.nfev = np.zeros(n, dtype=np.int32)
        self.xl, self.xr = np.zeros(n), np.zeros(n)
        self.fl, self.fr = np.zeros(n), np.zeros(n)

    @property
    def success(self) -> NDArray[np.bool_]:
        return np.asarray(self.status == _CONVERGED)

    @property
    def bracket(self) -> tuple[FloatArray, FloatArray]:
        return self.xl, self.xr

    @property
    def f_bracket(self) -> tuple[FloatArray, FloatArray]:
        return self.fl, self.fr


@dataclass
class _Work:
    """The active problems' state (scipy's ``work``), compressed as problems stop."""

    x1: FloatArray
    f1: FloatArray
    x2: FloatArray
    f2: FloatArray
    x3: FloatArray
    f3: FloatArray
    t: FloatArray | float
    frtol: FloatArray
    status: NDArray[np.int32]
    active: NDArray[np.int_]
    xmin: FloatArray = field(default_factory=lambda: np.zeros(0))
    fmin: FloatArray = field(default_factory=lambda: np.zeros(0))
    dx: FloatArray = field(default_factory=lambda: np.zeros(0))
    tol: FloatArray = field(default_factory=lambda: np.zeros(0))

    def keep(self, mask: NDArray[np.bool_]) -> None:
        """Only the problems ``mask`` stay active."""
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray) and value.ndim > 0:
                setattr(self, f.name, value[mask])


def _check(w: _Work, xatol: float, xrtol: float, fatol: float) -> NDArray[np.bool_]:
    """scipy's ``check_termination``: which active problems stop (status set)."""
    i = np.abs(w.f1) < np.abs(w.f2)
    w.xmin = np.where(i, w.x1, w.x2)
    w.fmin = np.where(i, w.f1, w.f2)
    stop = np.zeros(w.x1.shape, dtype=bool)
    i = np.abs(w.fmin) <= fatol + w.frtol
    w.status[i] = _CONVERGED
    stop[i] = True
    i = (np.sign(w.f1) == np.sign(w.f2)) & ~stop
    w.xmin[i], w.fmin[i], w.status[i] = np.nan, np.nan, _SIGNERR
    stop[i] = True
    x_nonfinite = ~(np.isfinite(w.x1) & np.isfinite(w.x2))
    f_nan = np.isnan(w.f1) & np.isnan(w.f2)
    i = (x_nonfinite | f_nan) & ~stop
    w.xmin[i], w.fmin[i], w.status[i] = np.nan, np.nan, _VALUEERR
    stop[i] = True
    w.dx = np.abs(w.x2 - w.x1)
    w.tol = np.abs(w.xmin) * xrtol + xatol
    i = w.dx < w.tol
    w.status[i] = _CONVERGED
    stop[i] = True
    return stop


def _record(
    res: ChandrupatlaResult, w: _Work, sel: NDArray[np.bool_] | None, nit: int, nfev: int
) -> None:
    """Copy the problems ``sel`` of the active set (all where None) into the result."""
    s = slice(None) if sel is None else sel
    idx = w.active[s]
    res.status[idx] = w.status[s]
    res.x[idx], res.f_x[idx] = w.xmin[s], w.fmin[s]
    res.nit[idx], res.nfev[idx] = nit, nfev
    res.xl[idx], res.fl[idx] = w.x1[s], w.f1[s]
    res.xr[idx], res.fr[idx] = w.x2[s], w.f2[s]


def _next_t(w: _Work) -> None:
    """scipy's ``post_termination_check``: the next point's fraction of the bracket, inverse
    quadratic interpolation where it is safe, else bisection, kept tol/2 from the ends."""
    with np.errstate(divide="ignore", invalid="ignore"):
        xi1 = (w.x1 - w.x2) / (w.x3 - w.x2)
        phi1 = (w.f1 - w.f2) / (w.f3 - w.f2)
        alpha = (w.x3 - w.x1) / (w.x2 - w.x1)
        j = ((1 - np.sqrt(1 - xi1)) < phi1) & (phi1 < np.sqrt(xi1))
        f1j, f2j, f3j, alphaj = w.f1[j], w.f2[j], w.f3[j], alpha[j]
        t = np.full_like(alpha, 0.5)
        t[j] = f1j / (f1j - f2j) * f3j / (f3j - f2j) - alphaj * f1j / (f3j - f1j) * f2j / (
            f2j - f3j
        )
        tl = 0.5 * w.tol / w.dx
    w.t = np.clip(t, tl, 1 - tl)


def chandrupatla(
    fun: Callable[..., Any],
    a: ArrayLike,
    b: ArrayLike,
    args: tuple[Any, ...] = (),
    *,
    fa: ArrayLike | None = None,
    fb: ArrayLike | None = None,
    xatol: float | None = None,
    xrtol: float | None = None,
    fatol: float | None = None,
    maxiter: float | None = None,
) -> ChandrupatlaResult:
    """A root of ``fun(x, *args)`` (elementwise over 1-D arrays) in each bracket [a, b], as
    scipy's ``elementwise.find_root(fun, (a, b), args=args, tolerances=...)`` with frtol 0.

    ``fa``, ``fb``: fun at a and b where the caller evaluated them already (the same values
    scipy would compute, fun being elementwise and deterministic); evaluated here otherwise,
    both in one call. Tolerances and ``maxiter`` default to scipy's.
    """
    x1, x2, *arrs = np.broadcast_arrays(
        np.asarray(a, float), np.asarray(b, float), *(np.asarray(v) for v in args)
    )
    x1 = np.array(x1, dtype=float).ravel()
    x2 = np.array(x2, dtype=float).ravel()
    argv = [np.array(v).ravel() for v in arrs]
    n = x1.size
    if fa is None or fb is None:
        both = np.asarray(
            fun(np.concatenate([x1, x2]), *(np.concatenate([v, v]) for v in argv)), dtype=float
        )
        f1, f2 = both[:n].copy(), both[n:].copy()
    else:
        f1 = np.array(fa, dtype=float).ravel()
        f2 = np.array(fb, dtype=float).ravel()
    xatol = 4 * _TINY if xatol is None else float(xatol)
    xrtol = 4 * _EPS if xrtol is None else float(xrtol)
    fatol = _TINY if fatol is None else float(fatol)
    maxiter = _MAXITER if maxiter is None else maxiter
    res = ChandrupatlaResult(n)
    w = _Work(
        x1=x1,
        f1=f1,
        x2=x2,
        f2=f2,
        x3=np.zeros(n),
        f3=np.zeros(n),
        t=0.5,
        frtol=0.0 * np.minimum(np.abs(f1), np.abs(f2)),
        status=np.full(n, _IN_PROGRESS, dtype=np.int32),
        active=np.arange(n),
    )
    nit, nfev = 0, 2
    stop = _check(w, xatol, xrtol, fatol)
    if np.any(stop):
        _record(res, w, stop, nit, nfev)
        w.keep(~stop)
        argv = [v[~stop] for v in argv]
    while nit < maxiter and w.active.size:
        x = w.x1 + w.t * (w.x2 - w.x1)
        f = np.asarray(fun(x, *argv), dtype=float)
        nfev += 1
        # scipy's post_func_eval: the new point replaces the end of the same sign
        w.x3, w.f3 = w.x2.copy(), w.f2.copy()
        j = np.sign(f) == np.sign(w.f1)
        nj = ~j
        w.x3[j], w.f3[j] = w.x1[j], w.f1[j]
        w.x2[nj], w.f2[nj] = w.x1[nj], w.f1[nj]
        w.x1, w.f1 = x, f
        nit += 1
        stop = _check(w, xatol, xrtol, fatol)
        if np.any(stop):
            _record(res, w, stop, nit, nfev)
            w.keep(~stop)
            argv = [v[~stop] for v in argv]
        if w.active.size == 0:
            break
        _next_t(w)
    if w.active.size:
        w.status[:] = _CONVERR
        _record(res, w, None, nit, nfev)
    # the bracket as (lower, upper)
    i = res.xl < res.xr
    xl, xr, fl, fr = res.xl, res.xr, res.fl, res.fr
    res.xl, res.xr = np.where(i, xl, xr), np.where(i, xr, xl)
    res.fl, res.fr = np.where(i, fl, fr), np.where(i, fr, fl)
    return res
