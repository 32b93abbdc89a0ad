"""Simulated wing dynamics (issue 14): the crank, the passive pitch hinge and the rotor moving
under their own torques, so that f, mu, k and the rest pitch emerge from the physics.

Modules: :mod:`~hfwr.dynamics.mass` (mass moments, the Lagrangian mass matrix),
:mod:`~hfwr.dynamics.forces` (generalised aerodynamic and motor forces, compiled),
:mod:`~hfwr.dynamics.kernel` (the compiled RK4 integrator with contact events),
:mod:`~hfwr.dynamics.params` (a model and its points packed for the kernel),
:mod:`~hfwr.dynamics.limit_cycle` (periodic steady states: shooting with Newton-Broyden),
:mod:`~hfwr.dynamics.points` (the simulated points as a :class:`hfwr.point.PointBatch`).
Reached through ``readings.wing_dynamics = "simulated"`` (:mod:`hfwr.readings`).
"""

__all__: list[str] = []
"""The package exports nothing itself: its modules are the API."""
