"""hfwr: a model of the Hybrid Flapping Wing Rotor (power, kinematics, blade-element
aerodynamics, rotor equilibrium, cycle evaluation and hybrid-ratio analyses, Eqs 1-26).

Public API::

    import hfwr
    cfg = hfwr.load_config()                      # the paper's prototype
    model = hfwr.build_model(cfg)                 # readings resolved once, reusable
    op = hfwr.operating_point(cfg, 15.0, 0.7)     # one point: lift_g, omega_rad_s, ...
    ds = hfwr.sweep(cfg, powers=[10, 15, 20])     # xarray.Dataset (power, ratio)
    eff = hfwr.efficiency(cfg, lifts=[30, 40])    # constant-lift efficiency (Eq 26)
    dec = hfwr.decompose_gain(cfg, eff=eff)       # load sharing vs flapping
    out = hfwr.reproduce(cfg, "reproduce-out")    # figures, claims.json, report.html

Every entry point is imported lazily (``import hfwr`` and the CLI start fast).
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from hfwr._cache import configure_numba_cache

__version__ = "0.1.0"
"""The version of hfwr (the package metadata's, ``hfwr --version``)."""

configure_numba_cache()  # numba's cache in a per-user folder, before numba is imported

__all__ = [
    "__version__",
    "build_model",
    "decompose_gain",
    "efficiency",
    "load_config",
    "operating_point",
    "reproduce",
    "sweep",
]

_WHERE = {
    "build_model": "hfwr.readings",
    "decompose_gain": "hfwr.analysis.decomposition",
    "efficiency": "hfwr.analysis.constant_lift",
    "load_config": "hfwr.config",
    "operating_point": "hfwr.point",
    "reproduce": "hfwr.output.report",
    "sweep": "hfwr.analysis.sweeps",
}

if TYPE_CHECKING:
    from hfwr.analysis.constant_lift import efficiency
    from hfwr.analysis.decomposition import decompose_gain
    from hfwr.analysis.sweeps import sweep
    from hfwr.config import load_config
    from hfwr.output.report import reproduce
    from hfwr.point import operating_point
    from hfwr.readings import build_model


def __getattr__(name: str) -> Any:
    """Import the public functions lazily (keeps ``import hfwr`` and the CLI start fast)."""
    if name not in _WHERE:
        raise AttributeError(f"module 'hfwr' has no attribute {name!r}")
    return getattr(import_module(_WHERE[name]), name)
