"""The paper's equations as pure functions, SI units, arrays in and out: power (Eqs 17-22),
motor (DC model), kinematics (Eqs 3-12), aero (Eqs 1-2, 13-16), cycle (Eqs 23-25), and the
balances that close the rotor model (torque, momentum, crank)."""

__all__ = ["aero", "balance", "cycle", "elementwise", "kinematics", "motor", "power"]
