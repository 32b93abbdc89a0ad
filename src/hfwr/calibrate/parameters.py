"""The model parameters ``hfwr calibrate model`` can fit to lift data, and the parsing of the
``--fit``, ``--start`` and ``--bounds`` options that name them.

Each :class:`FitParameter` maps a short name (``k``, ``mu_fixed`` ...) to its configuration
field, its default fitting bounds and its hard limits, in the field's unit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from hfwr.errors import InputError

__all__ = ["PARAMETERS", "FitParameter", "parse_assignments", "parse_parameters"]


@dataclass(frozen=True)
class FitParameter:
    """A fittable model parameter: its config field, default bounds and hard limits [``unit``]."""

    name: str
    field: str
    lower: float
    upper: float
    limit_lower: float
    limit_upper: float
    unit: str
    description: str


PARAMETERS: dict[str, FitParameter] = {
    p.name: p
    for p in (
        FitParameter("k", "pitch.k", 0.0, 0.99, 0.0, 1.0, "1", "pitch stepping fraction (Eq 12)"),
        FitParameter(
            "mu_factor", "cycle.mu_factor", 0.05, 0.95, 0.01, 0.99, "1", "Eq 25 empirical factor"
        ),
        FitParameter(
            "mu_fixed",
            "cycle.mu_fixed",
            0.05,
            0.95,
            0.01,
            0.99,
            "1",
            "kinematic upstroke fraction (weight reading)",
        ),
        FitParameter(
            "cl_max", "aero.cl_max", 0.1, 5.0, 0.01, 10.0, "1", "sinusoidal polar C_L max"
        ),
        FitParameter("cd0", "aero.cd0", 0.0, 2.0, 0.0, 10.0, "1", "sinusoidal polar C_D at 0 deg"),
        FitParameter(
            "cd90", "aero.cd90", 0.5, 6.0, 0.0, 10.0, "1", "sinusoidal polar C_D at 90 deg"
        ),
        FitParameter(
            "friction",
            "motors.friction_torque_nm",
            0.0,
            0.05,
            0.0,
            1.0,
            "N m",
            "bearing friction torque",
        ),
        FitParameter(
            "efficiency",
            "motors.efficiency",
            0.05,
            1.0,
            0.01,
            1.0,
            "1",
            "motor efficiency eta (shaft <= eta * electrical power)",
        ),
    )
}
"""Every parameter ``hfwr calibrate model --fit`` can fit, by name."""


def parse_parameters(text: str | Sequence[str]) -> list[str]:
    """Parameter names from ``"k,mu_fixed"`` (or a list); config field names are accepted too."""
    items = [s.strip() for s in text.split(",")] if isinstance(text, str) else list(text)
    items = [s for s in items if s]
    by_field = {p.field: p.name for p in PARAMETERS.values()}
    names: list[str] = []
    for item in items:
        key = item.lower()
        name = key if key in PARAMETERS else by_field.get(key)
        if name is None:
            raise InputError(
                f"--fit: unknown parameter {item!r}; choose from {', '.join(PARAMETERS)}"
            )
        if name in names:
            raise InputError(f"--fit: parameter {name!r} given twice")
        names.append(name)
    if not names:
        raise InputError(f"--fit: no parameters given; choose from {', '.join(PARAMETERS)}")
    return names


def parse_assignments(text: str | None, option: str, ranges: bool = False) -> dict[str, Any]:
    """``"k=0.8,mu_fixed=0.4"`` (or with ``ranges``: ``"k=0.5:0.99"``) to a dict by name."""
    out: dict[str, Any] = {}
    if not text:
        return out
    for item in text.split(","):
        if not item.strip():
            continue
        key, sep, value = item.partition("=")
        if not sep:
            form = "name=low:high" if ranges else "name=value"
            raise InputError(f"{option}: {item.strip()!r} is not {form}")
        name = parse_parameters([key.strip()])[0]
        try:
            if ranges:
                lo, colon, hi = value.partition(":")
                if not colon:
                    raise ValueError
                out[name] = (float(lo), float(hi))
            else:
                out[name] = float(value)
        except ValueError:
            form = "name=low:high" if ranges else "name=value"
            raise InputError(f"{option}: {item.strip()!r} is not {form} with numbers") from None
    return out
