"""Fixed points x = G(x) of a map over a flat vector: damped iteration, then a Newton-type
solve (scipy.optimize.root, MINPACK hybrd) on G(x) - x with a given Jacobian."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize

__all__ = ["FixedPoint", "solve_fixed_point"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FixedPoint:
    """``x`` after the solve (clipped to the bounds), ``residual`` = max |G(x) - x| there,
    ``converged`` = residual <= tol, ``iterations`` = map evaluations of the Newton-type solve
    plus the damped steps."""

    x: FloatArray
    converged: bool
    iterations: int
    residual: float


def solve_fixed_point(
    gmap: Callable[[FloatArray], FloatArray],
    x0: ArrayLike,
    *,
    jacobian: Callable[[FloatArray], FloatArray],
    lower: float,
    upper: float,
    tol: float,
    maxiter: int,
    damped_steps: int,
) -> FixedPoint:
    """Solve x = G(x) from ``x0``.

    ``damped_steps`` steps x <- (x + G(x)) / 2 start the solve (plain iteration may cycle);
    then scipy.optimize.root (hybr, ``xtol = tol / 100``, at most ``maxiter`` evaluations) on
    F(x) = G(x) - x with ``jacobian(x)`` = dF/dx. Convergence is judged on the map itself:
    max |G(x) - x| <= tol at the clipped result (no fixed point need exist).
    """
    x = np.asarray(x0, float)
    for _ in range(damped_steps):
        x = 0.5 * (x + gmap(x))

    def fun(v: FloatArray) -> FloatArray:
        return gmap(v) - v

    sol = optimize.root(
        fun, x, jac=jacobian, method="hybr", options={"xtol": 0.01 * tol, "maxfev": maxiter}
    )
    out = np.clip(sol.x, lower, upper)
    residual = float(np.max(np.abs(gmap(out) - out)))
    return FixedPoint(
        x=out,
        converged=residual <= tol,
        iterations=int(sol.nfev) + damped_steps,
        residual=residual,
    )
