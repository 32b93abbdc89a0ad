"""The readings, cycle and numerics sections: how the paper is read and how it is solved.

Every numeric field is strict, finite and bounded (:mod:`hfwr.config.fields`).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from hfwr.config.fields import Range, count, real
from hfwr.config.sections import STRICT

__all__ = ["Cycle", "Numerics", "Readings"]

TOLERANCE_TEXT = (
    "numerical; below 1e-15 an absolute tolerance is under float64 resolution at any useful "
    "scale (the solvers add a relative one), above 1 it is no tolerance"
)


class Readings(BaseModel):
    """Every interpretation switch of the paper, in one frozen object recorded in all outputs."""

    model_config = STRICT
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
    # issue 14 hook: the simulated wing dynamics ([dynamics], docs/model.md)
    wing_dynamics: Literal["prescribed", "simulated"] = Field(
        "prescribed",
        description=(
            "prescribed: the kinematics of Eqs 3-12 at the reading's f and mu (the paper); "
            "simulated: the crank, the passive pitch hinge and the rotor move under their own "
            "torques ([dynamics]), so f, mu, k and the rest pitch emerge (mu_coupling and "
            "flap_frequency are bypassed)"
        ),
    )


class Cycle(BaseModel):
    """Cycle evaluation, Eqs 23-25."""

    model_config = STRICT
    mu_fixed: float = real(
        0.5,
        Range(0.01, 0.99),
        "kinematic mu where mu is not solved (weight reading) [-]; a fraction of the cycle; "
        "assumption: a stroke shorter than 1 % of the cycle is no stroke (as hfwr calibrate's "
        "limits)",
    )
    mu_factor: float = real(
        0.65,
        Range(0.01, 0.99),
        "Eq 25 empirical factor [-]; a fraction; assumption: 0.01..0.99 as hfwr calibrate's limits",
    )
    mu_floor: float = real(
        0.05,
        Range(0.01, 0.5, hi_open=True),
        "lower bound of mu in the kinematic reading [-]; below 0.5 (a floor, not the "
        "symmetric stroke); assumption: at least 0.01, as mu_fixed",
    )


class Numerics(BaseModel):
    """Discretisation and solver settings."""

    model_config = STRICT
    samples_per_stroke: int = count(
        24,
        Range(4, 2000, integer=True),
        "time samples per stroke [-]; numerical: at least 4 resolve the pitch steps, 2000 "
        "bounds the cost",
    )
    omega_max_rad_s: float = real(
        1500.0,
        Range(1.0, 1e5, unit="rad/s"),
        "upper bound of the rotation-speed search [rad/s]; numerical: 1 rad/s to 1e5 rad/s "
        "(about 1e6 rpm, beyond any rotor)",
    )
    omega_xtol_rad_s: float = real(
        1e-7, Range(1e-15, 1.0, unit="rad/s"), f"Omega tolerance [rad/s]; {TOLERANCE_TEXT}"
    )
    inflow_xtol_m_s: float = real(
        1e-9, Range(1e-15, 1.0, unit="m/s"), f"v_i tolerance [m/s]; {TOLERANCE_TEXT}"
    )
    flap_xtol_hz: float = real(
        1e-9,
        Range(1e-15, 1.0, unit="Hz"),
        f"load-driven flapping frequency tolerance [Hz]; {TOLERANCE_TEXT}",
    )
    omega_scan_points: int = count(
        28,
        Range(4, 200, integer=True),
        "points of the geometric scan for the first crossing [-]; numerical",
    )
    omega_scan_ratio: float = real(
        1.5,
        Range(1.05, 4.0, lo_open=True),
        "ratio between neighbouring scan speeds [-]; numerical: above 4 a crossing can be "
        "stepped over",
    )
    chunk_points: int = count(
        64,
        Range(1, 10_000_000, integer=True),
        "points solved together in one batch [-]; numerical (memory)",
    )
    cold_start: Literal["newton", "bracket"] = Field(
        "newton",
        description=(
            "first solve of a point: Newton from a scaling estimate (bracketing where it fails), "
            "or bracketing only (the reference path)"
        ),
    )
    mu_tol: float = real(
        1e-9, Range(1e-15, 1e-2), f"mu fixed-point tolerance [-]; {TOLERANCE_TEXT}"
    )
    mu_maxiter: int = count(
        200, Range(1, 10000, integer=True), "mu solver iterations [-]; numerical (cost)"
    )
    mu_damped_steps: int = count(
        8,
        Range(0, 1000, integer=True),
        "damped iterations before the Newton-type solve [-]; numerical (cost)",
    )
