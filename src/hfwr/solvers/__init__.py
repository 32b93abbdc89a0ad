"""Batched root finders that know no physics: they take callables over arrays of points and
return the roots, per-point convergence, iteration counts and residuals.

- :func:`newton_broyden`: Newton with a finite-difference start and Broyden updates, per-point
  masks, step limits and bounds, for a small system per point;
- :func:`first_crossing`, :func:`local_root`, :func:`bracket_and_refine`, :func:`refine`:
  bracketing (a geometric scan for the first sign change, a local bracket around an estimate,
  scipy's ``elementwise`` bracket expansion and Chandrupatla refinement);
- :func:`solve_fixed_point`: x = G(x) by damped iteration and a Newton-type solve;
- :func:`waves`: the order of a continuation over a grid (each wave from the previous one).
"""

from hfwr.solvers.bracket import (
    Crossing,
    Root,
    bracket_and_refine,
    first_crossing,
    local_root,
    refine,
    scipy_root_finders,
)
from hfwr.solvers.continuation import waves
from hfwr.solvers.fixed_point import FixedPoint, solve_fixed_point
from hfwr.solvers.newton import NewtonResult, newton_broyden

__all__ = [
    "Crossing",
    "FixedPoint",
    "NewtonResult",
    "Root",
    "bracket_and_refine",
    "first_crossing",
    "local_root",
    "newton_broyden",
    "refine",
    "scipy_root_finders",
    "solve_fixed_point",
    "waves",
]
