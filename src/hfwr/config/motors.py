"""The two motor sections: the paper's bench fits (Eqs 17-18) and the first-order DC model.

Throttle is the ESC PWM duty in percent. Every numeric field is strict, finite and bounded
(:mod:`hfwr.config.fields`). The bounds are judgements about what a flapping-wing-rotor MAV's
drive can be (the paper's 8520 coreless motors sit well inside them) and say so.
"""

from __future__ import annotations

from pydantic import BaseModel, model_validator

from hfwr.config.fields import Range, real
from hfwr.config.sections import STRICT

__all__ = ["DCMotors", "Motors"]

FRICTION = Range(0.0, 1.0, unit="N m")
FRICTION_TEXT = (
    "assumption: at most 1 N m, several times the largest stall torque a MAV motor and gear "
    "give (Eq 18's fit reaches 0.143 N m)"
)
GEAR_RATIO = Range(0.1, 1000.0)
GEAR_EFFICIENCY = Range(0.01, 1.0)


class Motors(BaseModel):
    """Bench fits of the 8520 coreless motors (Eqs 17-18), both motors identical.

    Throttle is the ESC PWM duty in percent.
    """

    model_config = STRICT
    current_slope_a_per_pct: float = real(
        0.08811,
        Range(1e-4, 1.0, unit="A/%"),
        "Eq 17: dI/dThr [A/%]; assumption: 0.01 to 100 A at full throttle covers MAV motors "
        "(the paper's: 8.8 A)",
    )
    current_offset_a: float = real(
        0.5217,
        Range(0.0, 10.0, unit="A"),
        "Eq 17: I at Thr = 0 [A]; assumption: an idle current above 10 A is no MAV motor",
    )
    voltage_slope_v_per_pct: float = real(
        0.02817,
        Range(1e-4, 1.0, unit="V/%"),
        "Eq 17: dU/dThr [V/%]; assumption: 0.01 to 100 V at full throttle (the paper's: 2.8 V "
        "from one 4.2 V cell)",
    )
    voltage_offset_v: float = real(
        0.1742,
        Range(0.0, 100.0, unit="V"),
        "Eq 17: U at Thr = 0 [V]; assumption: at most the 100 V of the largest pack considered",
    )
    frequency_slope_hz_per_pct: float = real(
        0.2,
        Range(1e-3, 1.0, unit="Hz/%"),
        "Eq 18: df/dThr_flap [Hz/%]; assumption: 0.1 to 100 Hz at full throttle, the range of "
        "flapping wings from large ornithopters to insects (the paper's: 20 Hz)",
    )
    frequency_offset_hz: float = real(
        3.386e-16,
        Range(0.0, 10.0, unit="Hz"),
        "Eq 18: f at Thr = 0 [Hz] (printed 3.386e-16, i.e. zero); assumption: at most a tenth "
        "of the highest full-throttle frequency",
    )
    torque_slope_nm_per_pct: float = real(
        0.00143,
        Range(1e-6, 0.1, unit="N m/%"),
        "Eq 18: dM/dThr_rot [N m/%]; assumption: 1e-4 to 10 N m at full throttle (the paper's: "
        "0.143 N m)",
    )
    torque_offset_nm: float = real(
        0.000108,
        FRICTION,
        f"Eq 18: M at Thr = 0 [N m]; {FRICTION_TEXT}",
    )
    throttle_min_pct: float = real(
        0.0,
        Range(0.0, 100.0, hi_open=True, unit="%"),
        "lowest motor throttle [%]; a PWM duty, below throttle_max_pct",
    )
    throttle_max_pct: float = real(
        100.0,
        Range(0.0, 100.0, lo_open=True, unit="%"),
        "highest motor throttle [%]; a PWM duty, above throttle_min_pct",
    )
    efficiency: float = real(
        1.0,
        Range(0.01, 1.0),
        "eta: shaft power <= eta * electrical power (Eq 17) [-]; an efficiency; assumption: "
        "below 1 % no motor turns a rotor",
    )
    friction_torque_nm: float = real(
        0.0, FRICTION, f"bearing friction on the rotation axis [N m]; {FRICTION_TEXT}"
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

    model_config = STRICT
    kv_rpm_per_v: float = real(
        15000.0,
        Range(10.0, 1e6, unit="rpm/V"),
        "speed constant Kv [rpm/V]; assumption: 10 (large outrunners) to 1e6 rpm/V",
    )
    resistance_ohm: float = real(
        0.2471,
        Range(1e-4, 100.0, unit="ohm"),
        "winding resistance R [ohm] (fit: Eq 17's U and I with Eq 18's f through "
        "the 8:1 crank at 15,000 rpm/V, U - omega_m/Kv = I R + V_b, 0.24708 ohm, "
        "hfwr.physics.motor.fit_to_bench); assumption: 0.1 mohm to 100 ohm",
    )
    brush_drop_v: float = real(
        0.0453,
        Range(0.0, 10.0, unit="V"),
        "brush contact drop V_b [V]: U = I R + V_b + omega_m/Kv while current flows "
        "(fit: the same line's intercept, 0.04530 V, hfwr.physics.motor.fit_to_bench; 0 = motor1); "
        "assumption: at most 10 V",
    )
    no_load_current_a: float = real(
        0.15,
        Range(0.0, 100.0, unit="A"),
        "no-load current I0 [A]; assumption: at most 100 A",
    )
    supply_voltage_v: float = real(
        4.2,
        Range(0.1, 100.0, unit="V"),
        "supply (battery) [V]; assumption: 0.1 V to a 100 V pack (the paper's: one 4.2 V cell)",
    )
    source_resistance_ohm: float = real(
        0.13,
        Range(0.0, 100.0, unit="ohm"),
        "ESC + wiring R_s [ohm] (fit: Eq 17's U line at 4.2 V with its I line, "
        "0.1295 ohm, hfwr.physics.motor.fit_source); assumption: at most 100 ohm",
    )
    duty_offset: float = real(
        0.0576,
        Range(0.0, 1.0, hi_open=True),
        "throttle-to-duty offset D0 [-]: D = D0 + (1 - D0) Thr/100, D = 0 at Thr = 0 "
        "(fit: Eq 17's U line at 4.2 V with its I line, 0.05756, hfwr.physics.motor.fit_source); "
        "a duty, below 1",
    )
    rotation_gear_ratio: float = real(
        28.0, GEAR_RATIO, "rotor reduction N [-]; assumption: 0.1 (overdrive) to 1000"
    )
    rotation_gear_efficiency: float = real(
        0.91, GEAR_EFFICIENCY, "rotor gear eta [-]; an efficiency, assumption: at least 1 %"
    )
    rotation_friction_torque_nm: float = real(
        5.92e-3, FRICTION, f"rotor output friction [N m]; {FRICTION_TEXT}"
    )
    flap_gear_ratio: float = real(
        8.0, GEAR_RATIO, "flap crank reduction [-]; assumption: 0.1 (overdrive) to 1000"
    )
    flap_gear_efficiency: float = real(
        0.9, GEAR_EFFICIENCY, "flap crank eta [-]; an efficiency, assumption: at least 1 %"
    )
    flap_friction_torque_nm: float = real(
        1.67e-3, FRICTION, f"crank output friction [N m]; {FRICTION_TEXT}"
    )
