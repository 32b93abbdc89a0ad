"""Validated configuration: pydantic models loaded from TOML.

This is the one place that validates input. Angles are given in degrees in the file
(fields ending ``_deg``) and exposed in radians through properties; every other quantity is SI.
The paper's prototype ships as ``hfwr/data/prototype.toml`` and is the default everywhere.
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from hfwr.errors import ConfigError

_STRICT = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class ChordTable(BaseModel):
    """Chord as a table over span: ``r_frac`` in [0, 1] from the flap hinge, ``chord_m`` [m]."""

    model_config = _STRICT
    r_frac: list[float] = Field(min_length=2, description="span fraction from the flap hinge [-]")
    chord_m: list[float] = Field(min_length=2, description="chord at each r_frac [m]")

    @model_validator(mode="after")
    def _check(self) -> ChordTable:
        if len(self.r_frac) != len(self.chord_m):
            raise ValueError(
                f"r_frac has {len(self.r_frac)} entries but chord_m has {len(self.chord_m)}"
            )
        if any(b <= a for a, b in zip(self.r_frac, self.r_frac[1:], strict=False)):
            raise ValueError("r_frac must be strictly increasing")
        if self.r_frac[0] > 0.0 or self.r_frac[-1] < 1.0:
            raise ValueError("r_frac must cover 0..1 (first <= 0, last >= 1)")
        if any(c < 0 for c in self.chord_m):
            raise ValueError("chord_m must be >= 0")
        return self


class Geometry(BaseModel):
    """Rotor geometry. The paper gives none; the defaults are the group's test platform."""

    model_config = _STRICT
    n_wings: int = Field(2, ge=1, le=12, description="number of wings [-]")
    span_m: float = Field(0.15, gt=0, le=2.0, description="wing span from flap hinge to tip [m]")
    chord_m: float = Field(0.055, ge=0, le=1.0, description="constant chord [m]")
    chord_table: ChordTable | None = Field(None, description="chord over span; overrides chord_m")
    hinge_offset_m: float = Field(
        0.03, ge=0, le=1.0, description="flap-hinge distance from the rotation axis [m]"
    )
    pitch_axis_frac: float = Field(
        0.25,
        ge=0,
        le=1,
        description=(
            "pitch-hinge position, fraction of chord from leading edge; recorded as the reason "
            "for pitch.rest_stop, enters no equation (no pitch-moment model)"
        ),
    )
    n_elements: int = Field(12, ge=1, le=400, description="number of blade elements per wing [-]")
    wing_mass_kg: float = Field(
        0.8e-3,
        ge=0,
        le=1.0,
        description=(
            "mass of one wing, spread uniformly over its planform [kg]; only the flapping load's "
            "inertial part uses it (readings.flap_inertia); assumption, the paper gives none"
        ),
    )

    @property
    def tip_radius_m(self) -> float:
        """Rotor disc radius with the wing flat [m]."""
        return self.hinge_offset_m + self.span_m


class Flap(BaseModel):
    """Flapping stroke (Eqs 3-4). ``stroke`` names where centre and amplitude come from."""

    model_config = _STRICT
    stroke: Literal["printed", "mechanical", "custom"] = Field(
        "printed",
        description=(
            "printed: beta_INIT=27.5, beta_AMP=17.5 deg as printed below Eq 4; "
            "mechanical: the stated stop range -10..35 deg (centre 12.5, amplitude 22.5); "
            "custom: beta_init_deg/beta_amp_deg (or beta_min_deg/beta_max_deg) below"
        ),
    )
    beta_init_deg: float | None = Field(None, ge=-90, le=90, description="stroke centre [deg]")
    beta_amp_deg: float | None = Field(None, ge=0, le=90, description="stroke half-amplitude [deg]")
    beta_min_deg: float | None = Field(None, ge=-90, le=90, description="stroke bottom [deg]")
    beta_max_deg: float | None = Field(None, ge=-90, le=90, description="stroke top [deg]")
    rest_deg: float | None = Field(
        None,
        ge=-90,
        le=90,
        description="flap angle of a static wing (f = 0); default: beta_INIT - beta_AMP",
    )

    @model_validator(mode="after")
    def _check(self) -> Flap:
        explicit = [self.beta_init_deg, self.beta_amp_deg, self.beta_min_deg, self.beta_max_deg]
        if self.stroke != "custom" and any(v is not None for v in explicit):
            raise ValueError(
                f"flap.stroke = {self.stroke!r} fixes the stroke; set stroke = 'custom' to give "
                "beta_init_deg/beta_amp_deg or beta_min_deg/beta_max_deg"
            )
        if self.stroke == "custom":
            by_centre = self.beta_init_deg is not None and self.beta_amp_deg is not None
            by_range = self.beta_min_deg is not None and self.beta_max_deg is not None
            if by_centre == by_range:
                raise ValueError(
                    "flap.stroke = 'custom' needs exactly one of (beta_init_deg, beta_amp_deg) "
                    "or (beta_min_deg, beta_max_deg)"
                )
            if by_range and self.beta_min_deg > self.beta_max_deg:  # type: ignore[operator]
                raise ValueError(
                    f"flap.beta_min_deg = {self.beta_min_deg} must be <= "
                    f"flap.beta_max_deg = {self.beta_max_deg}"
                )
        return self

    @property
    def centre_amplitude_deg(self) -> tuple[float, float]:
        """(beta_INIT, beta_AMP) [deg]."""
        if self.stroke == "printed":
            return 27.5, 17.5
        if self.stroke == "mechanical":
            return 12.5, 22.5
        if self.beta_init_deg is not None and self.beta_amp_deg is not None:
            return self.beta_init_deg, self.beta_amp_deg
        assert self.beta_min_deg is not None and self.beta_max_deg is not None
        return (
            0.5 * (self.beta_min_deg + self.beta_max_deg),
            0.5 * (self.beta_max_deg - self.beta_min_deg),
        )

    @property
    def beta_init(self) -> float:
        """Stroke centre beta_INIT [rad]."""
        return math.radians(self.centre_amplitude_deg[0])

    @property
    def beta_amp(self) -> float:
        """Stroke half-amplitude beta_AMP [rad]."""
        return math.radians(self.centre_amplitude_deg[1])

    @property
    def beta_rest(self) -> float:
        """Flap angle of a static wing [rad]."""
        if self.rest_deg is not None:
            return math.radians(self.rest_deg)
        return self.beta_init - self.beta_amp


class Pitch(BaseModel):
    """Passive pitch (Eqs 5-12): stops and the stepping fraction k."""

    model_config = _STRICT
    phi_min_deg: float = Field(10.0, ge=-90, le=90, description="downstroke pitch stop [deg]")
    phi_max_deg: float = Field(25.0, ge=-90, le=90, description="upstroke pitch stop [deg]")
    k: float = Field(0.9, ge=0, le=1, description="fraction of each stroke spent on a stop [-]")
    rest_stop: Literal["min", "max"] = Field(
        "min", description="stop a static wing rests on (lift aft of the pitch axis: 'min')"
    )

    @model_validator(mode="after")
    def _check(self) -> Pitch:
        if self.phi_min_deg > self.phi_max_deg:
            raise ValueError(
                f"pitch.phi_min_deg = {self.phi_min_deg} must be <= "
                f"pitch.phi_max_deg = {self.phi_max_deg}"
            )
        return self

    @property
    def phi_min(self) -> float:
        """[rad]"""
        return math.radians(self.phi_min_deg)

    @property
    def phi_max(self) -> float:
        """[rad]"""
        return math.radians(self.phi_max_deg)

    @property
    def phi_rest(self) -> float:
        """[rad]"""
        return self.phi_min if self.rest_stop == "min" else self.phi_max


class Motors(BaseModel):
    """Bench fits of the 8520 coreless motors (Eqs 17-18), both motors identical.

    Throttle is the ESC PWM duty in percent.
    """

    model_config = _STRICT
    current_slope_a_per_pct: float = Field(0.08811, gt=0, description="Eq 17: dI/dThr [A/%]")
    current_offset_a: float = Field(0.5217, ge=0, description="Eq 17: I at Thr = 0 [A]")
    voltage_slope_v_per_pct: float = Field(0.02817, gt=0, description="Eq 17: dU/dThr [V/%]")
    voltage_offset_v: float = Field(0.1742, ge=0, description="Eq 17: U at Thr = 0 [V]")
    frequency_slope_hz_per_pct: float = Field(0.2, gt=0, description="Eq 18: df/dThr_flap [Hz/%]")
    frequency_offset_hz: float = Field(
        3.386e-16, ge=0, description="Eq 18: f at Thr = 0 [Hz] (printed 3.386e-16, i.e. zero)"
    )
    torque_slope_nm_per_pct: float = Field(0.00143, gt=0, description="Eq 18: dM/dThr_rot [N m/%]")
    torque_offset_nm: float = Field(0.000108, ge=0, description="Eq 18: M at Thr = 0 [N m]")
    throttle_min_pct: float = Field(0.0, ge=0, le=100, description="lowest motor throttle [%]")
    throttle_max_pct: float = Field(100.0, gt=0, le=100, description="highest motor throttle [%]")
    efficiency: float = Field(
        1.0, gt=0, le=1, description="eta: shaft power <= eta * electrical power (Eq 17) [-]"
    )
    friction_torque_nm: float = Field(
        0.0, ge=0, description="bearing friction on the rotation axis [N m]"
    )

    @model_validator(mode="after")
    def _check(self) -> Motors:
        if self.throttle_min_pct >= self.throttle_max_pct:
            raise ValueError(
                f"motors.throttle_min_pct = {self.throttle_min_pct} must be < "
                f"motors.throttle_max_pct = {self.throttle_max_pct}"
            )
        return self


class DCMotors(BaseModel):
    """First-order DC model of the two 8520 motors (Drela's QPROP motor1), issue: motor physics.

    Defaults: docs/motor.md (Kv from 60,000 rpm at 4.2 V; R and the brush drop fitted to Eq 17
    with Eq 18's f through the crank; I0, gearing: assumptions fitted to the Eq 17-18 bench
    lines; R_s and the duty offset fitted to Eq 17's voltage line at 4.2 V). Used by
    ``hfwr motor`` and readings.motor_model = "dc".
    """

    model_config = _STRICT
    kv_rpm_per_v: float = Field(15000.0, gt=0, le=1e6, description="speed constant Kv [rpm/V]")
    resistance_ohm: float = Field(
        0.2471,
        gt=0,
        le=100,
        description="winding resistance R [ohm] (fit: Eq 17's U and I with Eq 18's f through "
        "the 8:1 crank at 15,000 rpm/V, U - omega_m/Kv = I R + V_b, 0.24708 ohm, "
        "hfwr.physics.motor.fit_to_bench)",
    )
    brush_drop_v: float = Field(
        0.0453,
        ge=0,
        le=10,
        description="brush contact drop V_b [V]: U = I R + V_b + omega_m/Kv while current flows "
        "(fit: the same line's intercept, 0.04530 V, hfwr.physics.motor.fit_to_bench; 0 = motor1)",
    )
    no_load_current_a: float = Field(0.15, ge=0, le=100, description="no-load current I0 [A]")
    supply_voltage_v: float = Field(4.2, gt=0, le=100, description="supply (battery) [V]")
    source_resistance_ohm: float = Field(
        0.13,
        ge=0,
        le=100,
        description="ESC + wiring R_s [ohm] (fit: Eq 17's U line at 4.2 V with its I line, "
        "0.1295 ohm, hfwr.physics.motor.fit_source)",
    )
    duty_offset: float = Field(
        0.0576,
        ge=0,
        lt=1,
        description="throttle-to-duty offset D0 [-]: D = D0 + (1 - D0) Thr/100, D = 0 at Thr = 0 "
        "(fit: Eq 17's U line at 4.2 V with its I line, 0.05756, hfwr.physics.motor.fit_source)",
    )
    rotation_gear_ratio: float = Field(28.0, gt=0, le=1000, description="rotor reduction N [-]")
    rotation_gear_efficiency: float = Field(0.91, gt=0, le=1, description="rotor gear eta [-]")
    rotation_friction_torque_nm: float = Field(
        5.92e-3, ge=0, le=10, description="rotor output friction [N m]"
    )
    flap_gear_ratio: float = Field(8.0, gt=0, le=1000, description="flap crank reduction [-]")
    flap_gear_efficiency: float = Field(0.9, gt=0, le=1, description="flap crank eta [-]")
    flap_friction_torque_nm: float = Field(
        1.67e-3, ge=0, le=10, description="crank output friction [N m]"
    )


class Aero(BaseModel):
    """Aerofoil coefficient model (C_L, C_D of alpha*) and its parameters."""

    model_config = _STRICT
    polar: Literal["dickinson", "sinusoidal", "linear", "table", "neuralfoil"] = Field(
        "dickinson", description="C_L, C_D model by name (hfwr.physics.aero.coefficients)"
    )
    cl_max: float = Field(1.8, gt=0, le=10, description="sinusoidal: C_L = cl_max sin 2a [-]")
    cd0: float = Field(0.4, ge=0, le=10, description="sinusoidal: C_D at a = 0 [-]")
    cd90: float = Field(3.4, ge=0, le=10, description="sinusoidal: C_D at a = 90 deg [-]")
    lift_slope_per_rad: float = Field(
        2 * math.pi, gt=0, le=20, description="linear: C_L = a * alpha [1/rad]"
    )
    cd0_linear: float = Field(0.0, ge=0, le=10, description="linear: C_D = cd0_linear [-]")
    dickinson_extension: Literal["odd", "raw"] = Field(
        "odd",
        description=(
            "dickinson outside 0..90 deg: odd (flat-plate symmetry C_L(-a) = -C_L(a), "
            "C_L(180-a) = -C_L(a), C_D even) or raw (the fitted formula as is)"
        ),
    )
    table_file: str | None = Field(
        None,
        description="table: CSV with columns alpha_deg, cl, cd over -180..180 deg (and "
        "optionally re: an alpha x Re grid, hfwr.physics.aero.reynolds_table)",
    )
    # --- issue 13: Reynolds-aware polar, unsteady terms, centre of pressure (one block) ---
    section: Literal["flat_plate", "cambered_plate", "file"] = Field(
        "flat_plate",
        description="neuralfoil: wing section; flat_plate = 2 % thick symmetric plate, "
        "cambered_plate = 2 % thick on a 4 % circular arc (Pelletier & Mueller 2000, J. Aircraft "
        "37:825), file = section_file (hfwr.physics.aero.sections)",
    )
    section_file: str | None = Field(
        None, description="neuralfoil, section = file: Selig or Lednicer .dat coordinates"
    )
    neuralfoil_model_size: Literal[
        "xxsmall", "xsmall", "small", "medium", "large", "xlarge", "xxlarge", "xxxlarge"
    ] = Field("xlarge", description="neuralfoil: network size (NeuralFoil's default xlarge)")
    neuralfoil_n_crit: float = Field(
        9.0,
        ge=1.0,
        le=14.0,
        description="neuralfoil: e^N transition amplification N_crit [-] (9: average wind "
        "tunnel, XFoil manual; Drela 1989)",
    )
    neuralfoil_re_min: float = Field(
        1e3, ge=1e2, le=1e7, description="neuralfoil: lowest Reynolds number of the table [-]"
    )
    neuralfoil_re_max: float = Field(
        3e5,
        ge=1e3,
        le=1e8,
        description="neuralfoil: highest Reynolds number of the table [-] (the prototype meets "
        "~1e4-1e5: chord 0.055 m, up to ~25 m/s)",
    )
    neuralfoil_confidence_min: float = Field(
        0.5,
        ge=0.05,
        le=0.99,
        description="neuralfoil: trusted window = alpha range around 0 where NeuralFoil's "
        "analysis_confidence (max over Re) is at least this [-]",
    )
    neuralfoil_blend_deg: float = Field(
        6.0,
        ge=0.5,
        le=20.0,
        description="neuralfoil: width of the raised-cosine blend into the post-stall model "
        "inside each edge of the trusted window [deg]",
    )
    post_stall_cn90: float = Field(
        1.98,
        ge=0.5,
        le=4.0,
        description="neuralfoil: post-stall flat plate C_N = cn90 sin(alpha) [-] (2-D plate "
        "normal to the flow, Hoerner 1965 ch. 3; Viterna & Corrigan 1982)",
    )
    rotational_circulation: bool = Field(
        False,
        description="add the rotational force of the pitch rate, C_rot = pi (0.75 - "
        "pitch_axis_frac) (Sane & Dickinson 2002, J. Exp. Biol. 205:1087)",
    )
    added_mass: bool = Field(
        False,
        description="add the added-mass force rho pi c^2/4 of the mid-chord's normal "
        "acceleration (Sane & Dickinson 2002; Whitney & Wood 2010, J. Fluid Mech. 660:197)",
    )
    centre_of_pressure: Literal["dickinson", "quarter_chord"] = Field(
        "dickinson",
        description="hinge moment: x_cp/c = 0.82|a|/pi + 0.05 (Dickinson, Lehmann & Sane "
        "1999), mirrored beyond 90 deg; or thin-aerofoil quarter chord (3/4 beyond 90 deg)",
    )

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

    model_config = _STRICT
    air_density_kg_m3: float = Field(1.225, gt=0, le=5, description="air density rho [kg/m^3]")
    hub_inflow_m_s: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="V_inf,hub (x, y, z) in hub axes [m/s]; (0, 0, 0) is hover"
    )
    azimuth_deg: float = Field(0.0, ge=-360, le=360, description="blade azimuth Psi [deg]")
    # --- issue 13 ---
    air_dynamic_viscosity_pa_s: float = Field(
        1.7894e-5,
        ge=1e-6,
        le=1e-4,
        description="dynamic viscosity of air mu [Pa s]; Re = |W| c rho / mu (default 15 deg C "
        "at sea level, ISO 2533:1975 Standard Atmosphere)",
    )

    @property
    def kinematic_viscosity_m2_s(self) -> float:
        """nu = mu / rho [m^2/s]."""
        return self.air_dynamic_viscosity_pa_s / self.air_density_kg_m3


class Readings(BaseModel):
    """Every interpretation switch of the paper, in one frozen object recorded in all outputs."""

    model_config = _STRICT
    kinematics: Literal["periodic", "paper"] = Field(
        "periodic",
        description=(
            "periodic: upstroke rises the full stroke in mu*T, downstroke falls back in "
            "(1-mu)*T, Eq 10 with Delta T_down; paper: Eqs 3-4 and 10 as printed"
        ),
    )
    mu_coupling: Literal["kinematic", "weight"] = Field(
        "weight",
        description=(
            "kinematic: mu sets stroke durations, fixed point of Eqs 23-25 over the ratio sweep; "
            "weight: kinematics at cycle.mu_fixed, Eq 25's mu only weights Eq 23"
        ),
    )
    inflow: Literal["momentum", "none"] = Field(
        "momentum", description="induced velocity: uniform momentum theory, or none (literal)"
    )
    motor_model: Literal["fit", "dc"] = Field(
        "fit",
        description=(
            "rotation motor: fit = Eq 18 torque capped at eta*P_rot (Eq 17), the paper's bench "
            "fits; dc = the [motor] DC model's torque-speed line through its gear (energy "
            "conserved by the model); readings.flap_frequency = auto follows it for the flap"
        ),
    )
    flap_frequency: Literal["auto", "fit", "load"] = Field(
        "auto",
        description=(
            "flapping frequency: fit = Eq 18 from the flap throttle; load = where the [motor] DC "
            "flap motor, through its crank, meets the cycle-mean flapping load (solved with "
            "Omega and v_i); auto = load under motor_model dc, fit under motor_model fit"
        ),
    )
    flap_inertia: Literal["dissipated", "recovered"] = Field(
        "dissipated",
        description=(
            "the flap drive's cycle-mean load: dissipated = the mean of the positive part of "
            "the instantaneous aerodynamic plus inertial (wing acceleration, centrifugal) "
            "power, no energy returned (no regeneration, no spring); recovered = the signed "
            "mean, every negative part returned (an ideal flywheel or spring), where the "
            "inertial part averages to zero"
        ),
    )
    span_weighting: Literal["dynamic_pressure", "uniform"] = Field(
        "dynamic_pressure",
        description=(
            "how a wing's C_z(t) averages its elements: by q*c*dr, or by c*dr "
            "(area; a plain mean for a constant chord)"
        ),
    )


class Cycle(BaseModel):
    """Cycle evaluation, Eqs 23-25."""

    model_config = _STRICT
    mu_fixed: float = Field(
        0.5, gt=0, lt=1, description="kinematic mu where mu is not solved (weight reading) [-]"
    )
    mu_factor: float = Field(0.65, gt=0, lt=1, description="Eq 25 empirical factor [-]")
    mu_floor: float = Field(
        0.05, gt=0, lt=0.5, description="lower bound of mu in the kinematic reading [-]"
    )


class Numerics(BaseModel):
    """Discretisation and solver settings."""

    model_config = _STRICT
    samples_per_stroke: int = Field(24, ge=4, le=2000, description="time samples per stroke [-]")
    omega_max_rad_s: float = Field(
        1500.0, gt=0, le=1e5, description="upper bound of the rotation-speed search [rad/s]"
    )
    omega_xtol_rad_s: float = Field(1e-7, gt=0, le=1, description="Omega tolerance [rad/s]")
    inflow_xtol_m_s: float = Field(1e-9, gt=0, le=1, description="v_i tolerance [m/s]")
    flap_xtol_hz: float = Field(
        1e-9, gt=0, le=1, description="load-driven flapping frequency tolerance [Hz]"
    )
    omega_scan_points: int = Field(
        28, ge=4, le=200, description="points of the geometric scan for the first crossing [-]"
    )
    omega_scan_ratio: float = Field(
        1.5, gt=1.05, le=4.0, description="ratio between neighbouring scan speeds [-]"
    )
    chunk_points: int = Field(
        64, ge=1, le=10_000_000, description="points solved together in one batch [-]"
    )
    cold_start: Literal["newton", "bracket"] = Field(
        "newton",
        description=(
            "first solve of a point: Newton from a scaling estimate (bracketing where it fails), "
            "or bracketing only (the reference path)"
        ),
    )
    mu_tol: float = Field(1e-9, gt=0, le=1e-2, description="mu fixed-point tolerance [-]")
    mu_maxiter: int = Field(200, ge=1, le=10000, description="mu solver iterations [-]")
    mu_damped_steps: int = Field(
        8, ge=0, le=1000, description="damped iterations before the Newton-type solve [-]"
    )


class Config(BaseModel):
    """The whole effective configuration (units in field names or descriptions)."""

    model_config = _STRICT
    name: str = Field("prototype", description="label carried into outputs")
    geometry: Geometry = Geometry()
    flap: Flap = Flap()
    pitch: Pitch = Pitch()
    motors: Motors = Motors()
    aero: Aero = Aero()
    motor: DCMotors = DCMotors()
    environment: Environment = Environment()
    readings: Readings = Readings()
    cycle: Cycle = Cycle()
    numerics: Numerics = Numerics()
    source_dir: str | None = Field(
        None, description="folder relative paths in the file are resolved against"
    )

    def with_updates(self, updates: dict[str, Any]) -> Config:
        """A validated copy with dotted-key updates, e.g. ``{"readings.mu_coupling": "weight"}``."""
        data = self.model_dump()
        for key, value in updates.items():
            node = data
            parts = key.split(".")
            for part in parts[:-1]:
                if part not in node or not isinstance(node[part], dict):
                    raise ConfigError(f"{key}: no such configuration field")
                node = node[part]
            if parts[-1] not in node:
                raise ConfigError(f"{key}: no such configuration field")
            node[parts[-1]] = value
        return validate_config(data)

    def resolve_path(self, path: str) -> Path:
        """A path from the file, relative to the file's folder."""
        p = Path(path)
        if not p.is_absolute() and self.source_dir:
            p = Path(self.source_dir) / p
        return p


def _format_errors(err: ValidationError) -> list[str]:
    lines = []
    for e in err.errors():
        loc = ".".join(str(x) for x in e["loc"]) or "config"
        msg = e["msg"].removeprefix("Value error, ")
        if e["type"] in {"missing", "extra_forbidden"} or "input" not in e:
            lines.append(f"{loc}: {msg}")
        else:
            lines.append(f"{loc} = {e['input']!r}: {msg}")
    return lines


def validate_config(data: dict[str, Any]) -> Config:
    """Validate a dict as a Config; raise ConfigError with one line per problem."""
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        raise ConfigError(_format_errors(err)) from None


def load_config(path: str | Path | None = None) -> Config:
    """Load and validate a TOML configuration; ``None`` loads the shipped prototype."""
    if path is None:
        text = resources.files("hfwr").joinpath("data/prototype.toml").read_text("utf-8")
        where = "prototype.toml"
        source_dir: str | None = None
    else:
        p = Path(path)
        if not p.is_file():
            raise ConfigError(f"{p}: no such configuration file")
        text = p.read_text("utf-8")
        where = str(p)
        source_dir = str(p.resolve().parent)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{where}: malformed TOML: {err}") from None
    if source_dir is not None:
        data.setdefault("source_dir", source_dir)
    return validate_config(data)


def default_config() -> Config:
    """The paper's prototype (``hfwr/data/prototype.toml``)."""
    return load_config(None)
