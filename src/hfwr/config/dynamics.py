"""The ``[dynamics]`` section: parameters of the simulated wing dynamics (issue 14).

Used only under ``readings.wing_dynamics = "simulated"`` (docs/model.md, "Simulated wing
dynamics"): the inertias the prescribed reading does not need, the pitch hinge's damping and
stops as contacts, and the integrator and limit-cycle settings. Every numeric field is strict,
finite and bounded (:mod:`hfwr.config.fields`); its description gives its unit, its source or
"assumption", and why its bounds are what they are.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from hfwr.config.fields import Range, count, real
from hfwr.config.sections import STRICT

__all__ = ["Dynamics"]

INERTIA = Range(0.0, 1e-2, unit="kg m^2")
INERTIA_TEXT = "at most 1e-2 kg m^2, a 1 kg mass at 10 cm, far beyond a MAV drive"


class Dynamics(BaseModel):
    """Simulated wing dynamics: inertias, hinge, contacts, integrator, limit cycle."""

    model_config = STRICT
    motor_rotor_inertia_kg_m2: float = real(
        5e-9,
        INERTIA,
        "rotor inertia of one 8520 coreless motor at its shaft [kg m^2], reflected through "
        "each gear as N^2 J; assumption, order of magnitude: a 10 mm coreless motor lists "
        "0.03 g cm^2 (Orbray BMS10 datasheet) and a 1.5 g winding cup at 3.5 mm radius is "
        f"below 0.2 g cm^2; {INERTIA_TEXT}",
    )
    crank_inertia_kg_m2: float = real(
        1e-7,
        INERTIA,
        "crank, output gear and linkage inertia about the crank axis [kg m^2]; assumption: "
        f"about 1 g at a 1 cm radius of gyration; {INERTIA_TEXT}",
    )
    hub_inertia_kg_m2: float = real(
        1e-6,
        INERTIA,
        "hub and flapping mechanism inertia about the rotation axis, wings excluded [kg m^2]; "
        f"assumption: 10 g at a 1 cm radius of gyration; {INERTIA_TEXT}",
    )
    hinge_damping_nm_s: float = real(
        1e-6,
        Range(0.0, 1e-2, unit="N m s/rad"),
        "viscous damping of each pitch hinge [N m s/rad]; assumption: a pin in a printed "
        "nylon bore, small against the aerodynamic pitch damping; at most 1e-2 (a hinge that "
        "barely moves)",
    )
    restitution: float = real(
        0.3,
        Range(0.0, 1.0),
        "coefficient of restitution of the wing on a pitch stop [-]; assumption: a film wing "
        "and its spar on a printed nylon rod, strongly damped; 0 = plastic, 1 = elastic",
    )
    stick_rate_rad_s: float = real(
        0.5,
        Range(0.0, 100.0, unit="rad/s"),
        "below this impact pitch rate the wing sticks to the stop (no rebound) [rad/s]; "
        "numerical: ends the chatter of a wing pressed into a stop (rebound rates shrink by "
        "the restitution each impact); far below the 10^2 rad/s of a pitch flip",
    )
    gravity_m_s2: float = real(
        9.80665,
        Range(0.0, 20.0, unit="m/s^2"),
        "gravity on the wings [m/s^2]; standard gravity (0 removes it); at most 20",
    )
    crank: Literal["motor", "constant_speed"] = Field(
        "motor",
        description=(
            "motor: the DC flap motor's torque-speed line turns the crank against the wings' "
            "reaction; constant_speed: the crank turns at 2 pi times the prescribed reading's "
            "load-driven f (a limit case: mu = 0.5 exactly)"
        ),
    )
    hinge: Literal["free", "prescribed"] = Field(
        "free",
        description=(
            "free: the pitch moves under its moments between the stops; prescribed: Eqs 5-12 "
            "at mu = 0.5 in crank phase (a limit case, with crank = constant_speed only)"
        ),
    )
    rotor: Literal["motor", "constant_speed"] = Field(
        "motor",
        description=(
            "motor: the rotor speed moves under the rotation motor and the aerodynamic torque; "
            "constant_speed: held at the prescribed reading's Omega (a limit case)"
        ),
    )
    steps_per_cycle: int = count(
        256,
        Range(16, 20000, integer=True),
        "RK4 steps per crank revolution [-] (even: the stroke reversal is a step boundary); "
        "numerical: docs/model.md's step study, 20000 bounds the cost",
    )
    rest_step_s: float = real(
        2e-4,
        Range(1e-6, 1e-2, unit="s"),
        "RK4 time step of a wing whose crank stands (flap motor off) [s]; numerical: below a "
        "tenth of the pitch's natural period",
    )
    settle_time_s: float = real(
        1.5,
        Range(0.01, 60.0, unit="s"),
        "spin-up time simulated from rest before the steady state of a standing crank is "
        "polished [s]; numerical: several rotor time constants",
    )
    settle_tol: float = real(
        1e-2,
        Range(0.0, 1.0),
        "spin-up tolerance of a standing crank [-]: the spin-up ends at the first window "
        "that changes the state by less than this (scaled as periodic_tol), or after "
        "settle_time_s, and Newton then solves the steady state; numerical: the wing has "
        "chosen its stop long before (0: always the whole settle_time_s)",
    )
    transient_cycles: int = count(
        4,
        Range(0, 1000, integer=True),
        "crank revolutions integrated before the limit-cycle Newton starts [-]; numerical: the "
        "pitch and crank transients decay within a few cycles",
    )
    newton_iterations: int = count(
        25,
        Range(1, 200, integer=True),
        "Newton-Broyden iterations on the return map [-]; numerical (cost)",
    )
    fallback_cycles: int = count(
        120,
        Range(0, 10000, integer=True),
        "plain revolutions integrated where Newton fails, before a point is reported without "
        "a limit cycle [-]; numerical (cost)",
    )
    periodic_tol: float = real(
        1e-7,
        Range(1e-13, 1e-2),
        "limit-cycle tolerance: largest scaled change of the section state over one cycle "
        "(crank rate and Omega by their value, pitch by the stop range, pitch rate by the "
        "stop range times the crank rate, inflow by v_i) [-]; numerical",
    )
