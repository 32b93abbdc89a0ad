"""Analyses over operating points: power x ratio sweeps and their optimum, constant-lift
efficiency (Eq 26), the gain decomposition, and chunked / parallel sweeps.

Modules: :mod:`~hfwr.analysis.grid` (defaults, ranges, grid checks),
:mod:`~hfwr.analysis.variables` (the output variables and their units),
:mod:`~hfwr.analysis.sweeps`, :mod:`~hfwr.analysis.optimal_ratio`,
:mod:`~hfwr.analysis.constant_lift` (Eq 26), :mod:`~hfwr.analysis.decomposition`,
:mod:`~hfwr.analysis.parallel`. The public functions are imported lazily from here.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

__all__ = [
    "DEFAULT_LIFTS",
    "DEFAULT_POWERS",
    "DEFAULT_RATIOS",
    "VARIABLES",
    "EfficiencySolution",
    "SweepSolution",
    "config_from_attrs",
    "decompose_gain",
    "efficiency",
    "max_power",
    "optimum",
    "parse_range",
    "shared_rotor",
    "solve_sweep",
    "sweep",
    "sweep_dataset",
    "sweep_with_optimum",
]

_WHERE = {
    "DEFAULT_LIFTS": "grid",
    "DEFAULT_POWERS": "grid",
    "DEFAULT_RATIOS": "grid",
    "parse_range": "grid",
    "VARIABLES": "variables",
    "SweepSolution": "sweeps",
    "config_from_attrs": "sweeps",
    "solve_sweep": "sweeps",
    "sweep": "sweeps",
    "sweep_dataset": "sweeps",
    "optimum": "optimal_ratio",
    "sweep_with_optimum": "optimal_ratio",
    "EfficiencySolution": "constant_lift",
    "efficiency": "constant_lift",
    "max_power": "constant_lift",
    "decompose_gain": "decomposition",
    "shared_rotor": "decomposition",
}

if TYPE_CHECKING:
    from hfwr.analysis.constant_lift import EfficiencySolution, efficiency, max_power
    from hfwr.analysis.decomposition import decompose_gain, shared_rotor
    from hfwr.analysis.grid import DEFAULT_LIFTS, DEFAULT_POWERS, DEFAULT_RATIOS, parse_range
    from hfwr.analysis.optimal_ratio import optimum, sweep_with_optimum
    from hfwr.analysis.sweeps import (
        SweepSolution,
        config_from_attrs,
        solve_sweep,
        sweep,
        sweep_dataset,
    )
    from hfwr.analysis.variables import VARIABLES


def __getattr__(name: str) -> Any:
    """Import the public names lazily (``import hfwr.analysis.grid`` stays light)."""
    if name not in _WHERE:
        raise AttributeError(f"module 'hfwr.analysis' has no attribute {name!r}")
    return getattr(import_module(f"hfwr.analysis.{_WHERE[name]}"), name)
