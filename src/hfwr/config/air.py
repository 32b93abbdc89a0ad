"""The aerofoil-coefficient and environment sections of the configuration (Eqs 13-16).

Every numeric field is strict, finite and bounded (:mod:`hfwr.config.fields`).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, Field, StrictBool, field_validator, model_validator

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
    polar: Literal["dickinson", "sinusoidal", "linear", "table", "neuralfoil"] = Field(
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
        description="table: CSV with columns alpha_deg, cl, cd over -180..180 deg, and "
        "optionally re (an alpha x Re grid, hfwr.physics.aero.reynolds_table) (a path, "
        f"relative to the configuration file's folder; at most {MAX_PATH_CHARS} characters)",
    )
    # --- issue 13: Reynolds-aware polar, unsteady terms, centre of pressure ---
    section: Literal["flat_plate", "cambered_plate", "file"] = Field(
        "flat_plate",
        description="neuralfoil: wing section; flat_plate = 2 % thick symmetric plate, "
        "cambered_plate = 2 % thick on a 4 % circular arc (Pelletier & Mueller 2000, J. Aircraft "
        "37:825), file = section_file (hfwr.physics.aero.sections)",
    )
    section_file: str | None = Field(
        None,
        min_length=1,
        description="neuralfoil, section = file: Selig or Lednicer .dat coordinates (a path, "
        f"relative to the configuration file's folder; at most {MAX_PATH_CHARS} characters)",
    )
    neuralfoil_model_size: Literal[
        "xxsmall", "xsmall", "small", "medium", "large", "xlarge", "xxlarge", "xxxlarge"
    ] = Field("xlarge", description="neuralfoil: network size (NeuralFoil's default xlarge)")
    neuralfoil_n_crit: float = real(
        9.0,
        Range(1.0, 14.0),
        "neuralfoil: e^N transition amplification N_crit [-] (9: an average wind tunnel, XFoil "
        "manual; Drela 1989); XFoil's usual range, 1 a very noisy flow, 14 a sailplane's",
    )
    neuralfoil_re_min: float = real(
        1e3,
        Range(1e2, 1e5),
        "neuralfoil: lowest Reynolds number of the table [-]; below 1e2 the flow is no longer "
        "an aerofoil's, above 1e5 a micro rotor's root elements fall off the table "
        "(assumption)",
    )
    neuralfoil_re_max: float = real(
        3e5,
        Range(1e4, 1e8),
        "neuralfoil: highest Reynolds number of the table [-] (the prototype meets ~1e4-1.4e5: "
        "chord 0.055 m, up to ~25 m/s); at least 1e4, a micro rotor's tip, and NeuralFoil's "
        "training range ends near 1e8",
    )
    neuralfoil_confidence_min: float = real(
        0.5,
        Range(0.05, 0.99),
        "neuralfoil: the trusted window is the alpha range around 0 where NeuralFoil's "
        "analysis_confidence (its maximum over Re) is at least this [-]; assumption: a "
        "confidence outside 0.05-0.99 trusts everything or nothing",
    )
    neuralfoil_blend_deg: float = real(
        6.0,
        Range(0.5, 20.0, unit="deg"),
        "neuralfoil: width of the raised-cosine blend into the post-stall model inside each "
        "edge of the trusted window [deg]; assumption: narrower than 0.5 deg is a jump, wider "
        "than 20 deg reaches into the attached-flow range",
    )
    post_stall_cn90: float = real(
        1.98,
        Range(0.5, 4.0),
        "neuralfoil: post-stall flat plate C_N = cn90 sin(alpha) [-] (a 2-D plate normal to the "
        "flow, Hoerner 1965 ch. 3; Viterna & Corrigan 1982); measured plates give 1.8-2.1",
    )
    rotational_circulation: StrictBool = Field(
        False,
        description="add the rotational force of the pitch rate, C_rot = pi (0.75 - "
        "pitch_axis_frac) (Sane & Dickinson 2002, J. Exp. Biol. 205:1087)",
    )
    added_mass: StrictBool = Field(
        False,
        description="add the added-mass force rho pi c^2/4 of the mid-chord's normal "
        "acceleration (Sane & Dickinson 2002; Whitney & Wood 2010, J. Fluid Mech. 660:197)",
    )
    centre_of_pressure: Literal["dickinson", "quarter_chord"] = Field(
        "dickinson",
        description="hinge moment: x_cp/c = 0.82|a|/pi + 0.05 (Dickinson, Lehmann & Sane "
        "1999), mirrored beyond 90 deg; or thin-aerofoil quarter chord (3/4 beyond 90 deg)",
    )

    @field_validator("table_file", "section_file")
    @classmethod
    def _path_text(cls, value: str | None) -> str | None:
        return check_text(value, MAX_PATH_CHARS)

    @model_validator(mode="after")
    def _check(self) -> Aero:
        if self.polar == "table" and not self.table_file:
            raise ValueError("aero.polar = 'table' needs aero.table_file (a CSV polar)")
        if self.polar == "neuralfoil" and self.section == "file" and not self.section_file:
            raise ValueError("aero.section = 'file' needs aero.section_file (a .dat file)")
        if self.neuralfoil_re_min >= self.neuralfoil_re_max:
            raise ValueError(
                f"aero.neuralfoil_re_min = {self.neuralfoil_re_min:g} must be < "
                f"aero.neuralfoil_re_max = {self.neuralfoil_re_max:g}"
            )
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
    air_dynamic_viscosity_pa_s: float = real(
        1.7894e-5,
        Range(1e-6, 1e-4, unit="Pa s"),
        "dynamic viscosity of air mu [Pa s]; Re = |W| c rho / mu (default 15 deg C at sea "
        "level, ISO 2533:1975); the range spans any gas a rotor flies in (assumption)",
    )

    @property
    def kinematic_viscosity_m2_s(self) -> float:
        """nu = mu / rho [m^2/s]."""
        return self.air_dynamic_viscosity_pa_s / self.air_density_kg_m3
