"""Bracketing root finders over batches of scalar problems (scipy ``elementwise``).

Every function takes ``fun(x, *args)``, evaluated elementwise over 1-D arrays (one problem per
element, ``args`` arrays of the same length), and solves all problems together.

- :func:`first_crossing`: the first sign change of ``fun`` from positive to non-positive on
  [0, grid[-1]], by a scan over an increasing grid and a bracketed refinement;
- :func:`local_root`: a root inside [lo_factor x, hi_factor x] around an estimate x;
- :func:`bracket_and_refine`: scipy's bracket expansion from a start interval, then refinement;
- :func:`refine`: Chandrupatla's method on a given bracket.

Chandrupatla's method is :func:`hfwr.solvers.chandrupatla.chandrupatla`, scipy's
``elementwise.find_root`` bit for bit with less overhead per iteration, and it takes the
function values at the bracket's ends where they are known (each evaluation here can be a
nested root solve). :func:`bracket_and_refine` asks scipy's ``bracket_root`` only where the
start interval does not bracket already (there it returns the start interval, and nothing
else happens). :func:`scipy_root_finders` switches both back to scipy's own calls (for the
tests that compare, and the benchmark's per-point loop, defined with them).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise

from hfwr.solvers.chandrupatla import chandrupatla

__all__ = [
    "Crossing",
    "Root",
    "bracket_and_refine",
    "first_crossing",
    "local_root",
    "refine",
    "scipy_root_finders",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]
BoolArray = NDArray[np.bool_]
Fun = Callable[..., Any]

EPS = float(np.finfo(float).eps)

_SCIPY = {"on": False}  # scipy_root_finders() in force


@contextmanager
def scipy_root_finders() -> Iterator[None]:
    """Within the block, :func:`refine` and :func:`bracket_and_refine` call scipy's
    ``elementwise.find_root`` and ``bracket_root`` themselves (the same results, scipy's
    overhead)."""
    before = _SCIPY["on"]
    _SCIPY["on"] = True
    try:
        yield
    finally:
        _SCIPY["on"] = before


@dataclass(frozen=True)
class Root:
    """Result of a refinement: the estimate ``x``, ``converged``, ``iterations``, the residual
    ``fun(x)``, and the final bracket (``bracket`` = (lo, hi), ``f_bracket`` = fun there)."""

    x: FloatArray
    converged: BoolArray
    iterations: IntArray
    residual: FloatArray
    bracket: tuple[FloatArray, FloatArray]
    f_bracket: tuple[FloatArray, FloatArray]

    @property
    def nonnegative_end(self) -> FloatArray:
        """The end of the final bracket where fun >= 0 (the lower end if both are)."""
        return np.asarray(np.where(self.f_bracket[0] >= 0.0, self.bracket[0], self.bracket[1]))


def refine(
    fun: Fun,
    lo: ArrayLike,
    hi: ArrayLike,
    args: tuple[Any, ...] = (),
    *,
    xatol: float | None = None,
    xrtol: float | None = None,
    fatol: float | None = None,
    maxiter: int | None = None,
    f_lo: ArrayLike | None = None,
    f_hi: ArrayLike | None = None,
) -> Root:
    """A root of ``fun`` in each bracket [lo, hi] (signs must differ), by Chandrupatla's method
    with the given tolerances (scipy's defaults where None); ``f_lo``, ``f_hi``: fun at the
    ends where the caller has it (not evaluated again)."""
    res: Any
    if _SCIPY["on"]:
        tol = {
            k: v for k, v in (("xatol", xatol), ("xrtol", xrtol), ("fatol", fatol)) if v is not None
        }
        res = elementwise.find_root(fun, (lo, hi), args=args, tolerances=tol, maxiter=maxiter)
    else:
        res = chandrupatla(
            fun, lo, hi, args, fa=f_lo, fb=f_hi, xatol=xatol, xrtol=xrtol, fatol=fatol,
            maxiter=maxiter,
        )
    return Root(
        x=res.x,
        converged=res.success,
        iterations=res.nit,
        residual=res.f_x,
        bracket=(res.bracket[0], res.bracket[1]),
        f_bracket=(res.f_bracket[0], res.f_bracket[1]),
    )


def bracket_and_refine(
    fun: Fun,
    lo: ArrayLike,
    hi: ArrayLike,
    args: tuple[Any, ...] = (),
    *,
    xatol: float,
    xrtol: float = 4 * EPS,
    bracket_maxiter: int = 60,
    maxiter: int = 100,
) -> Root:
    """Expand [lo, hi] until ``fun`` changes sign (scipy ``bracket_root``), then refine; a
    problem converges when both succeed.

    scipy's expansion stops at once, returning [lo, hi] with its values, where fun at lo and
    hi is finite and has opposite signs or a zero; those problems are not passed to it (the
    same result, without its overhead), and the refinement takes the end values it has.
    """
    if _SCIPY["on"]:
        br = elementwise.bracket_root(fun, lo, hi, args=args, maxiter=bracket_maxiter)
        res = refine(
            fun, br.bracket[0], br.bracket[1], args, xatol=xatol, xrtol=xrtol, maxiter=maxiter
        )
        return Root(
            x=res.x,
            converged=br.success & res.converged,
            iterations=res.iterations,
            residual=res.residual,
            bracket=res.bracket,
            f_bracket=res.f_bracket,
        )
    lo_, hi_, *argv = np.broadcast_arrays(
        np.asarray(lo, float), np.asarray(hi, float), *(np.asarray(a) for a in args)
    )
    lo_, hi_ = lo_.astype(float).ravel(), hi_.astype(float).ravel()
    argv = [np.asarray(a).ravel() for a in argv]
    n = lo_.size
    both = np.asarray(fun(np.concatenate([lo_, hi_]), *(np.concatenate([a, a]) for a in argv)))
    f_lo, f_hi = both[:n].astype(float), both[n:].astype(float)
    s_lo, s_hi = np.sign(f_lo), np.sign(f_hi)
    done = (
        np.isfinite(f_lo) & np.isfinite(f_hi) & (lo_ < hi_)
        & ((s_lo == -s_hi) | (s_lo == 0) | (s_hi == 0))
    )
    ok = done.copy()
    rest = np.flatnonzero(~done)
    if rest.size:
        br = elementwise.bracket_root(
            fun, lo_[rest], hi_[rest], args=tuple(a[rest] for a in argv), maxiter=bracket_maxiter
        )
        lo_[rest], hi_[rest] = br.bracket
        f_lo[rest], f_hi[rest] = br.f_bracket
        ok[rest] = br.success
    res = refine(
        fun, lo_, hi_, tuple(argv), xatol=xatol, xrtol=xrtol, maxiter=maxiter, f_lo=f_lo,
        f_hi=f_hi,
    )
    return Root(
        x=res.x,
        converged=ok & res.converged,
        iterations=res.iterations,
        residual=res.residual,
        bracket=res.bracket,
        f_bracket=res.f_bracket,
    )


@dataclass(frozen=True)
class Crossing:
    """Result of :func:`first_crossing`.

    ``x``: the first crossing (0 where fun(0) <= 0 already; the grid's end where fun stays
    positive on the whole grid); ``converged`` False where no crossing was found or the
    refinement failed; ``at_start``: fun(0) <= 0; ``no_crossing``: fun(0) > 0 and fun > 0 at
    every grid point.
    """

    x: FloatArray
    converged: BoolArray
    iterations: IntArray
    at_start: BoolArray
    no_crossing: BoolArray


def first_crossing(
    fun: Fun,
    grid: FloatArray,
    args: tuple[FloatArray, ...],
    *,
    xatol: float,
    xrtol: float = 4 * EPS,
    maxiter: int = 200,
    hint: FloatArray | None = None,
) -> Crossing:
    """The smallest x in [0, grid[-1]] where ``fun`` falls from positive to <= 0.

    ``fun`` is evaluated at 0 and, where it is positive there, at the points of the
    increasing ``grid``, the first grid interval whose right end is <= 0 is refined, and the
    estimate kept on the bracket's non-negative end (a function that jumps across zero has no
    exact root; the non-negative end is the last point before the crossing). ``hint`` (per
    problem, e.g. a root found by another method) splits the scan in two batches: the grid
    points up to the hint first, the rest only where no sign change showed there. The result
    is the same as scanning the whole grid, since the first sign change is all that counts.
    ``iterations`` counts the refinement's iterations plus the grid's points.
    """
    m = args[0].size
    f0 = np.asarray(fun(np.zeros(m), *args))
    x = np.zeros(m)
    conv = np.ones(m, bool)
    it = np.zeros(m, int)
    at_start = f0 <= 0.0
    # a problem already <= 0 at the start needs no scan (its answer is 0)
    todo = np.broadcast_to(~at_start[:, None], (m, grid.size))
    fs = np.full((m, grid.size), np.inf)
    if hint is not None:
        first = todo & (grid[None, :] <= np.where(np.isfinite(hint), hint, np.inf)[:, None])
        _scan_block(fun, grid, args, first, fs)
        todo = todo & ~first & ~np.any(fs <= 0.0, axis=1)[:, None]
    _scan_block(fun, grid, args, todo, fs)
    neg = fs <= 0.0
    first = np.argmax(neg, axis=1)
    crossed = neg.any(axis=1)
    none = ~crossed & ~at_start
    conv[none] = False
    x[none] = grid[-1]
    go = ~at_start & crossed
    if np.any(go):
        k = first[go]
        lo_b = np.where(k > 0, grid[np.maximum(k - 1, 0)], 0.0)
        hi_b = grid[k]
        rows = np.flatnonzero(go)
        f_lo = np.where(k > 0, fs[rows, np.maximum(k - 1, 0)], f0[go])
        res = refine(
            fun,
            lo_b,
            hi_b,
            tuple(a[go] for a in args),
            xatol=xatol,
            xrtol=xrtol,
            maxiter=maxiter,
            f_lo=f_lo,
            f_hi=fs[rows, k],
        )
        x[go] = np.where(res.converged, res.nonnegative_end, res.x)
        conv[go] = res.converged
        it[go] = res.iterations + grid.size
    return Crossing(x=x, converged=conv, iterations=it, at_start=at_start, no_crossing=none)


def _scan_block(
    fun: Fun, grid: FloatArray, args: tuple[FloatArray, ...], sel: BoolArray, fs: FloatArray
) -> None:
    """``fs[j, g] = fun(grid[g], *args[j])`` for every selected (problem j, grid point g), in
    one batch."""
    j, g = np.nonzero(sel)
    if j.size:
        fs[j, g] = np.asarray(fun(grid[g], *(a[j] for a in args)))


def local_root(
    fun: Fun,
    x: FloatArray,
    args: tuple[FloatArray, ...],
    *,
    lo_factor: float,
    hi_factor: float,
    xatol: float,
    xrtol: float = 4 * EPS,
    maxiter: int = 200,
) -> tuple[FloatArray, BoolArray, IntArray]:
    """A root of ``fun`` in [lo_factor x, hi_factor x] where fun > 0 at the lower end and
    <= 0 at the upper end (one batch of evaluations at both ends, then a refinement).

    Returns (root on the bracket's non-negative end, found, iterations); where not found the
    root is NaN and the iterations 0.
    """
    n = x.size
    lo, hi = lo_factor * x, hi_factor * x
    both = np.asarray(fun(np.concatenate([lo, hi]), *(np.concatenate([a, a]) for a in args)))
    ok = (both[:n] > 0.0) & (both[n:] <= 0.0)
    root = np.full(n, np.nan)
    found = np.zeros(n, bool)
    it = np.zeros(n, int)
    if np.any(ok):
        res = refine(
            fun,
            lo[ok],
            hi[ok],
            tuple(a[ok] for a in args),
            xatol=xatol,
            xrtol=xrtol,
            maxiter=maxiter,
            f_lo=both[:n][ok],
            f_hi=both[n:][ok],
        )
        i = np.flatnonzero(ok)[res.converged]
        root[i] = res.nonnegative_end[res.converged]
        found[i] = True
        it[i] = res.iterations[res.converged]
    return root, found, it
