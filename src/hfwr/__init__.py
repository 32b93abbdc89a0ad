"""hfwr: a model of the Hybrid Flapping Wing Rotor (power, kinematics, blade-element
aerodynamics, rotor equilibrium, cycle evaluation and hybrid-ratio analyses, Eqs 1-26).

Public API::

    import hfwr
    cfg = hfwr.load_config()                      # the paper's prototype
    op = hfwr.operating_point(cfg, 15.0, 0.7)     # one point: lift_g, omega_rad_s, ...
    ds = hfwr.sweep(cfg, powers=[10, 15, 20])     # xarray.Dataset (power, ratio)
    eff = hfwr.efficiency(cfg, lifts=[30, 40])    # constant-lift efficiency (Eq 26)
    out = hfwr.reproduce(cfg, "reproduce-out")    # figures, claims.json, report.html
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from hfwr._cache import configure_numba_cache

__version__ = "0.1.0"

configure_numba_cache()  # numba's cache in a per-user folder, before numba is imported

__all__ = [
    "__version__",
    "efficiency",
    "load_config",
    "operating_point",
    "reproduce",
    "sweep",
]

if TYPE_CHECKING:
    from hfwr.analysis.sweeps import efficiency, sweep
    from hfwr.config import load_config
    from hfwr.output.report import reproduce
    from hfwr.point import operating_point


def __getattr__(name: str) -> Any:
    """Import the public functions lazily (keeps ``import hfwr`` and the CLI start fast)."""
    if name in ("sweep", "efficiency"):
        from hfwr.analysis import sweeps as analysis

        return getattr(analysis, name)
    if name == "load_config":
        from hfwr.config import load_config

        return load_config
    if name == "operating_point":
        from hfwr.point import operating_point

        return operating_point
    if name == "reproduce":
        from hfwr.output.report import reproduce

        return reproduce
    raise AttributeError(f"module 'hfwr' has no attribute {name!r}")
