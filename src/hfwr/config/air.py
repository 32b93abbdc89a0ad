"""The aerofoil-coefficient and environment sections of the configuration (Eqs 13-16).

Every numeric field is strict, finite and bounded (:mod:`hfwr.config.fields`).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, Field, field_validator, model_validator

from hfwr.config.fields import Range, entries, real, real_item
from hfwr.config.sections import STRICT

__all__ = ["MAX_PATH_CHARS", "Aero", "Environment", "check_text"]

COEFFICIENT = Range(0.0, 10.0)
COEFFICIENT_TEXT = (
    "a force coefficient; assumption: at most 10 (measured flapping-wing coefficients stay "
    "below 4), as for a polar table's cells"
)
MAX_PATH_CHARS = 4096
"""Longest file path accepted in a configuration (PATH_MAX on Linux)."""

INFLOW = Range(-50.0, 50.0, unit="m/s")


def check_text(value: str | None, max_chars: int) -> str | None:
    """``value`` unless it is longer than ``max_chars`` or holds a control character."""
    if value is None:
        return value
    if len(value) > max_chars:
        raise ValueError(f"has {len(value)} characters, at most {max_chars} are allowed")
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in value):
        raise ValueError("holds a control character (a newline, tab or NUL byte)")
    return value


class Aero(BaseModel):
    """Aerofoil coefficient model (C_L, C_D of alpha*) and its parameters."""

    model_config = STRICT
    polar: Literal["dickinson", "sinusoidal", "linear", "table"] = Field(
        "dickinson", description="C_L, C_D model by name (hfwr.physics.aero.coefficients)"
    )
    cl_max: float = real(
        1.8,
        Range(0.01, 10.0),
        f"sinusoidal: C_L = cl_max sin 2a [-]; {COEFFICIENT_TEXT}; at least 0.01 (a wing that "
        "lifts)",
    )
    cd0: float = real(0.4, COEFFICIENT, f"sinusoidal: C_D at a = 0 [-]; {COEFFICIENT_TEXT}")
    cd90: float = real(3.4, COEFFICIENT, f"sinusoidal: C_D at a = 90 deg [-]; {COEFFICIENT_TEXT}")
    lift_slope_per_rad: float = real(
        2 * math.pi,
        Range(0.01, 20.0, unit="1/rad"),
        "linear: C_L = a * alpha [1/rad]; thin-aerofoil theory gives 2 pi, assumption: at most "
        "about three times that",
    )
    cd0_linear: float = real(0.0, COEFFICIENT, f"linear: C_D = cd0_linear [-]; {COEFFICIENT_TEXT}")
    dickinson_extension: Literal["odd", "raw"] = Field(
        "odd",
        description=(
            "dickinson outside 0..90 deg: odd (flat-plate symmetry C_L(-a) = -C_L(a), "
            "C_L(180-a) = -C_L(a), C_D even) or raw (the fitted formula as is)"
        ),
    )
    table_file: str | None = Field(
        None,
        min_length=1,
        description="table: CSV with columns alpha_deg, cl, cd over -180..180 deg (a path, "
        f"relative to the configuration file's folder; at most {MAX_PATH_CHARS} characters)",
    )

    @field_validator("table_file")
    @classmethod
    def _path_text(cls, value: str | None) -> str | None:
        return check_text(value, MAX_PATH_CHARS)

    @model_validator(mode="after")
    def _check(self) -> Aero:
        if self.polar == "table" and not self.table_file:
            raise ValueError("aero.polar = 'table' needs aero.table_file (a CSV polar)")
        return self


class Environment(BaseModel):
    """Air and the hub's inflow (Eq 13's V_inf,hub; zero = hover)."""

    model_config = STRICT
    air_density_kg_m3: float = real(
        1.225,
        Range(1e-12, 5.0, unit="kg/m^3"),
        "air density rho [kg/m^3]; assumption: from a laboratory vacuum (1e-12, which isolates "
        "the wing's inertial load) to five times sea level",
    )
    hub_inflow_m_s: tuple[real_item(INFLOW), real_item(INFLOW), real_item(INFLOW)] = entries(  # type: ignore[valid-type]
        (0.0, 0.0, 0.0),
        INFLOW,
        "V_inf,hub (x, y, z) in hub axes [m/s]; (0, 0, 0) is hover; assumption: |v| <= 50 m/s "
        "in each axis, beyond any flight speed of a flapping-wing MAV",
    )
    azimuth_deg: float = real(
        0.0, Range(-360.0, 360.0, unit="deg"), "blade azimuth Psi [deg]; one turn either way"
    )
