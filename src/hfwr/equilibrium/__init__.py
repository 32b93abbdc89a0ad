"""Rotor equilibrium: induced velocity, rotation speed and (load-driven) flapping frequency,
for many points.

Every function works on 1-D batches of operating points (one entry per point) and advances
all points together; no Python loop runs over points, elements or time samples. The package
composes the balances of :mod:`hfwr.physics.balance` (torque, momentum, crank) with the
physics-free solvers of :mod:`hfwr.solvers` (Newton-Broyden, bracketing scans), over the cycle
evaluation :func:`hfwr.loads.evaluate_cycle`:

- :mod:`~hfwr.equilibrium.state`: the drive, the solved equilibrium, and the warm start a
  neighbouring point takes from it (continuation: its Jacobian and its screen);
- :mod:`~hfwr.equilibrium.rotor`: v_i and Omega at a given f (Newton, local bracket, scan);
- :mod:`~hfwr.equilibrium.screen`: the spin-up screen and where a continuation may skip it;
- :mod:`~hfwr.equilibrium.flapping`: f from the flap motor's load, and
  :func:`solve_equilibrium`.
"""

from hfwr.equilibrium.flapping import solve_equilibrium
from hfwr.equilibrium.rotor import InflowSolution, initial_guess, solve_given_f, solve_inflow
from hfwr.equilibrium.state import (
    Drive,
    Equilibrium,
    Guess,
    SolveRecord,
    WarmStart,
    WarmStarts,
)

__all__ = [
    "Drive",
    "Equilibrium",
    "Guess",
    "InflowSolution",
    "SolveRecord",
    "WarmStart",
    "WarmStarts",
    "initial_guess",
    "solve_equilibrium",
    "solve_given_f",
    "solve_inflow",
]
