"""hfwr: a model of the Hybrid Flapping Wing Rotor (power, kinematics, blade-element
aerodynamics, rotor equilibrium, cycle evaluation and hybrid-ratio analyses, Eqs 1-26)."""

from __future__ import annotations

__version__ = "0.1.0"
