"""Bracketing root finders over batches of scalar problems (scipy ``elementwise``).

Every function takes ``fun(x, *args)``, evaluated elementwise over 1-D arrays (one problem per
element, ``args`` arrays of the same length), and solves all problems together.

- :func:`first_crossing`: the first sign change of ``fun`` from positive to non-positive on
  [0, grid[-1]], by a scan over an increasing grid and a bracketed refinement;
- :func:`local_root`: a root inside [lo_factor x, hi_factor x] around an estimate x;
- :func:`bracket_and_refine`: scipy's bracket expansion from a start interval, then refinement;
- :func:`refine`: Chandrupatla's method (``elementwise.find_root``) on a given bracket.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise

__all__ = ["Crossing", "Root", "bracket_and_refine", "first_crossing", "local_root", "refine"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]
BoolArray = NDArray[np.bool_]
Fun = Callable[..., Any]

EPS = float(np.finfo(float).eps)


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
) -> Root:
    """A root of ``fun`` in each bracket [lo, hi] (signs must differ), by Chandrupatla's method
    with the given tolerances (scipy's defaults where None)."""
    tol = {k: v for k, v in (("xatol", xatol), ("xrtol", xrtol), ("fatol", fatol)) if v is not None}
    res = elementwise.find_root(fun, (lo, hi), args=args, tolerances=tol, maxiter=maxiter)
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
    problem converges when both succeed."""
    br = elementwise.bracket_root(fun, lo, hi, args=args, maxiter=bracket_maxiter)
    res = refine(fun, br.bracket[0], br.bracket[1], args, xatol=xatol, xrtol=xrtol, maxiter=maxiter)
    return Root(
        x=res.x,
        converged=br.success & res.converged,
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
        lo_b = np.where(first[go] > 0, grid[np.maximum(first[go] - 1, 0)], 0.0)
        hi_b = grid[first[go]]
        res = refine(
            fun, lo_b, hi_b, tuple(a[go] for a in args), xatol=xatol, xrtol=xrtol, maxiter=maxiter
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
        )
        i = np.flatnonzero(ok)[res.converged]
        root[i] = res.nonnegative_end[res.converged]
        found[i] = True
        it[i] = res.iterations[res.converged]
    return root, found, it
