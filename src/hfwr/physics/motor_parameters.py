"""Parameters of the first-order DC motor model (:mod:`hfwr.physics.motor`): the 8520 coreless
motor's constants, what was assumed and what fitted to the paper's bench (Eqs 17-18), the
:class:`DCMotor` parameter set (SI: Kv [rad/s/V], resistances [Ohm], currents [A], voltages [V],
torques [N m]) and the rotation and flap motor presets.

:mod:`hfwr.physics.motor` re-exports every name here; import them from there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from hfwr.errors import InputError

__all__ = [
    "BRUSH_DROP_FIT_V",
    "DUTY_OFFSET_FIT",
    "FLAP_FRICTION_NM",
    "FLAP_GEAR_EFFICIENCY",
    "FLAP_GEAR_RATIO",
    "I0_8520_A",
    "KV_8520_RPM_PER_V",
    "ROTATION_FRICTION_NM",
    "ROTATION_GEAR_EFFICIENCY",
    "ROTATION_GEAR_RATIO",
    "RPM_PER_RAD_S",
    "R_8520_OHM",
    "R_FIT_OHM",
    "SOURCE_FIT_OHM",
    "SOURCE_OHM",
    "SUPPLY_V",
    "DCMotor",
    "flap_motor",
    "kv_rad_s_per_v",
    "rotation_motor",
]

RPM_PER_RAD_S = 30.0 / math.pi
"""Conversion: 1 rad/s = 30/pi rpm (so Kv [rad/s/V] = Kv [rpm/V] * pi / 30)."""


def kv_rad_s_per_v(kv_rpm_per_v: float) -> float:
    """Speed constant in rad/s/V from rpm/V: ``Kv * pi / 30``."""
    return float(kv_rpm_per_v) / RPM_PER_RAD_S


# ---------------------------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------------------------

#: 8520 speed constant [rpm/V] (assumption): Table 2 gives 60,000 rpm at 4.2 V, which as a
#: no-load speed implies Kv >= 60000 / 4.2 = 14,286 rpm/V; 15,000 rpm/V is a round value above.
KV_8520_RPM_PER_V = 15000.0
#: winding resistance [Ohm] of a bare :class:`DCMotor` (no brush drop): the former motor1 fit to
#: Eq 17 U and Eq 18 f through the 8:1 crank at Kv = 15,000 rpm/V without a brush drop
#: (high-throttle slope 0.247, least squares 0.258 over 10-100 %), rounded. The presets and the
#: config use :data:`R_FIT_OHM` with :data:`BRUSH_DROP_FIT_V`.
R_8520_OHM = 0.25
#: winding resistance [Ohm] of the presets and the config (fit: Eq 17's U and I with Eq 18's f
#: through the 8:1 crank at Kv = 15,000 rpm/V, U - omega_m / Kv = I R + V_b,
#: :func:`hfwr.calibrate.paper_bench.fit_to_bench`: 0.24708 Ohm, exact over 10-100 %, rounded).
R_FIT_OHM = 0.2471
#: brush contact drop V_b [V] of the presets and the config (fit: the same line's intercept,
#: 0.04530 V, rounded).
BRUSH_DROP_FIT_V = 0.0453
#: no-load current [A] (assumption: typical of 8.5 mm coreless motors; not identified by the
#: bench, which fixes only I0 + Kv Q_f / (N eta) = 0.515 A).
I0_8520_A = 0.15
#: supply voltage [V] (assumption: one fully charged LiPo cell, Table 2's maximum voltage).
SUPPLY_V = 4.2
#: source/ESC resistance [Ohm] of a bare :class:`DCMotor` (assumption: cell + MOSFET + wiring),
#: paired with no duty offset. The presets and the config use :data:`SOURCE_FIT_OHM`.
SOURCE_OHM = 0.05
#: source/ESC resistance [Ohm] of the presets and the config (fit: Eq 17's voltage line at
#: V_s = 4.2 V with Eq 17's current line, :func:`hfwr.calibrate.paper_bench.fit_source`,
#: 0.1295 Ohm, rounded).
SOURCE_FIT_OHM = 0.13
#: throttle-to-duty offset D0 [-] of the presets and the config (fit: Eq 17's voltage line at
#: V_s = 4.2 V with Eq 17's current line, :func:`hfwr.calibrate.paper_bench.fit_source`,
#: 0.05756, rounded).
DUTY_OFFSET_FIT = 0.0576


@dataclass(frozen=True)
class DCMotor:
    """Parameters of one motor with its source and gear stages (all SI).

    Parameters
    ----------
    kv_rad_s_per_v : float
        Speed constant Kv [rad/s/V]; the torque constant is 1/Kv [N m/A].
        Default 15,000 rpm/V (assumption, see :data:`KV_8520_RPM_PER_V`).
    resistance_ohm : float
        Winding resistance R [Ohm] (default 0.25, the former fit without a brush drop, see
        :data:`R_8520_OHM`; the presets use the fitted 0.2471 with the brush drop,
        :data:`R_FIT_OHM`).
    no_load_current_a : float
        No-load current I0 [A] (default 0.15, assumption).
    supply_voltage_v : float
        Supply voltage V_s [V] at 100 % duty (default 4.2, assumption: one LiPo cell).
    source_resistance_ohm : float
        Source/ESC resistance R_s [Ohm] between the supply and the motor terminals
        (default 0.05, assumption; the presets use the fitted 0.13, :data:`SOURCE_FIT_OHM`).
    gear_ratio : float
        N, motor turns per output turn [-] (default 1: no gear).
    gear_efficiency : float
        eta in (0, 1]: the motor delivers (Q + Q_f) / (N eta) for an output torque Q [-].
    friction_torque_nm : float
        Q_f >= 0, friction torque at the output [N m] (default 0).
    duty_offset : float
        D0 in [0, 1), the throttle-to-duty offset [-]: ``D = D0 + (1 - D0) Thr / 100`` for
        Thr > 0 and D = 0 at Thr = 0 (:func:`~hfwr.physics.motor.duty`). Default 0
        (D = Thr / 100); the presets use the fitted 0.0576 (:data:`DUTY_OFFSET_FIT`).
    brush_drop_v : float
        V_b >= 0, the brush contact drop [V]: ``U = I R + V_b + omega_m / Kv`` while current
        flows (I > 0; no regeneration). Default 0 (Drela's motor1); the presets use the fitted
        0.0453 V (:data:`BRUSH_DROP_FIT_V`).
    """

    kv_rad_s_per_v: float = KV_8520_RPM_PER_V / RPM_PER_RAD_S
    resistance_ohm: float = R_8520_OHM
    no_load_current_a: float = I0_8520_A
    supply_voltage_v: float = SUPPLY_V
    source_resistance_ohm: float = SOURCE_OHM
    gear_ratio: float = 1.0
    gear_efficiency: float = 1.0
    friction_torque_nm: float = 0.0
    duty_offset: float = 0.0
    brush_drop_v: float = 0.0

    def __post_init__(self) -> None:
        problems: list[str] = []
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, int | float) or not math.isfinite(v):
                problems.append(f"motor.{f.name} = {v!r} must be a finite number")
        if problems:
            raise InputError(problems)
        positive = ("kv_rad_s_per_v", "resistance_ohm", "supply_voltage_v", "gear_ratio")
        for name in positive:
            if getattr(self, name) <= 0:
                problems.append(f"motor.{name} = {getattr(self, name)} must be > 0")
        nonnegative = (
            "no_load_current_a",
            "source_resistance_ohm",
            "friction_torque_nm",
            "brush_drop_v",
        )
        for name in nonnegative:
            if getattr(self, name) < 0:
                problems.append(f"motor.{name} = {getattr(self, name)} must be >= 0")
        if not 0 < self.gear_efficiency <= 1:
            problems.append(f"motor.gear_efficiency = {self.gear_efficiency} must be in (0, 1]")
        if not 0 <= self.duty_offset < 1:
            problems.append(f"motor.duty_offset = {self.duty_offset} must be in [0, 1)")
        if problems:
            raise InputError(problems)

    @property
    def kv_rpm_per_v(self) -> float:
        """Speed constant in rpm/V (for display)."""
        return self.kv_rad_s_per_v * RPM_PER_RAD_S

    @property
    def torque_constant_nm_per_a(self) -> float:
        """Torque constant Kt = 1/Kv [N m/A]."""
        return 1.0 / self.kv_rad_s_per_v

    @property
    def total_resistance_ohm(self) -> float:
        """R + R_s [Ohm]: winding plus source, what the averaged source voltage D V_s sees."""
        return self.resistance_ohm + self.source_resistance_ohm

    @property
    def free_current_a(self) -> float:
        """Current at zero output torque, I0 + Kv Q_f / (N eta) [A]."""
        return self.no_load_current_a + self._amps_per_nm * self.friction_torque_nm

    @property
    def _amps_per_nm(self) -> float:
        """Motor current per N m of output torque, Kv / (N eta) [A/(N m)]."""
        return self.kv_rad_s_per_v / (self.gear_ratio * self.gear_efficiency)


#: rotation motor: reduction ratio (assumption; the bench fixes only N eta, not N).
ROTATION_GEAR_RATIO = 28.0
#: rotation gear efficiency: N eta = Kv dM/dThr / (dI/dThr) = 25.49 (Eqs 17-18) with N = 28.
ROTATION_GEAR_EFFICIENCY = 0.91
#: rotation output friction [N m]: Eq 17's current at Eq 18's zero torque, 0.515 A, minus I0,
#: times N eta / Kv (fit; assumes I0 = 0.15 A).
ROTATION_FRICTION_NM = 5.92e-3
#: flap crank: motor turns per flap cycle (assumption, from the issue: about 8:1).
FLAP_GEAR_RATIO = 8.0
#: flap gear efficiency (assumption).
FLAP_GEAR_EFFICIENCY = 0.9
#: flap output friction [N m] (assumption: the same drag at the motor shaft as the rotation
#: motor, 5.92e-3 / 25.48 N m, times 8 * 0.9, so both draw Eq 17's 0.515 A unloaded).
FLAP_FRICTION_NM = 1.67e-3


def _fitted_8520(
    gear_ratio: float, gear_efficiency: float, friction_nm: float, overrides: dict[str, float]
) -> DCMotor:
    """The fitted 8520 motor and source (R, V_b, R_s, D0) behind a given gear, with overrides."""
    base = DCMotor(
        resistance_ohm=R_FIT_OHM,
        brush_drop_v=BRUSH_DROP_FIT_V,
        source_resistance_ohm=SOURCE_FIT_OHM,
        duty_offset=DUTY_OFFSET_FIT,
        gear_ratio=gear_ratio,
        gear_efficiency=gear_efficiency,
        friction_torque_nm=friction_nm,
    )
    return replace(base, **overrides)


def rotation_motor(**overrides: float) -> DCMotor:
    """The rotation motor: an 8520 (fitted R = 0.2471 Ohm, brush drop 0.0453 V) through a
    N = 28, eta = 0.91 reduction (N eta = 25.5), behind the fitted source (R_s = 0.13 Ohm,
    duty offset 0.0576).

    Keyword arguments override any :class:`DCMotor` field.
    """
    return _fitted_8520(
        ROTATION_GEAR_RATIO, ROTATION_GEAR_EFFICIENCY, ROTATION_FRICTION_NM, overrides
    )


def flap_motor(**overrides: float) -> DCMotor:
    """The flap motor: an 8520 (fitted R = 0.2471 Ohm, brush drop 0.0453 V) through an 8:1
    crank (eta = 0.9); output speed = 2 pi f; behind the fitted source (R_s = 0.13 Ohm, duty
    offset 0.0576).

    Keyword arguments override any :class:`DCMotor` field.
    """
    return _fitted_8520(FLAP_GEAR_RATIO, FLAP_GEAR_EFFICIENCY, FLAP_FRICTION_NM, overrides)
