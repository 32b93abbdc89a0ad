"""First-order DC motor model of the 8520 coreless motors, with a source and a gear stage.

The motor stage is Drela's QPROP ``motor1`` model (M. Drela, *QPROP Formulation*, MIT, 2006;
*First-Order DC Electric Motor Model*, MIT, 2007): a back-emf proportional to speed, a torque
proportional to the current above the no-load current, and a constant winding resistance; plus
the constant brush contact drop V_b of the standard brushed-DC motor model,
``U = I R + V_b sign(I) + omega_m / Kv`` (the 8520 is a brushed coreless motor; V_b = 0 is
motor1). The model never regenerates, so I >= 0 and the drop is V_b while current flows; in the
dead band |U - E| <= V_b no current flows. Ahead of it sits an averaged PWM source (duty D
times the supply voltage, through the source/ESC resistance; the duty follows the throttle with
an offset D0, :func:`duty`); behind it a gear stage (ratio, efficiency, friction torque at the
output). Every quantity is SI: Kv is in rad/s/V inside the model (rpm/V only in the presets'
conversions), torques in N m, speeds in rad/s, powers in W.

Equations (all at one operating point; subscript m: motor shaft, no subscript: gear output)::

    D     = D0 + (1 - D0) Thr / 100 (Thr > 0), D = 0 at Thr = 0     PWM duty [-]
    V     = D V_s                            averaged source voltage [V]
    U     = V - I R_s                        motor terminal voltage [V]
    E     = U - I R - V_b = omega_m / Kv     back-emf [V] (I > 0; V_b brush drop)
    Q_m   = (I - I0) / Kv                    motor shaft torque [N m]
    Q_m   = (Q + Q_f) / (N eta)              gear stage: output torque Q, friction Q_f
    omega = omega_m / N                      output speed [rad/s]

Power, exactly::

    P_elec = V I = D V_s I                   drawn from the supply (ideal PWM converter)
           = P_shaft + P_copper + P_brush + P_no_load + P_gear
    P_shaft   = Q omega                      at the gear output
    P_copper  = I^2 (R + R_s)                winding + source/ESC
    P_brush   = V_b I                        brush contact drop
    P_no_load = I0 E                         the motor's own drag (I0 = Q0 Kv)
    P_gear    = (Q + Q_f) omega (1/eta - 1) + Q_f omega     gear mesh + friction

The calibration to the paper's bench (Eqs 17-18) and what it can and cannot identify is in
:func:`fit_to_bench`, :func:`bench_comparison` and ``docs/motor.md``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise, lsq_linear

from hfwr.errors import InputError

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
StrArray = NDArray[np.str_]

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
#: through the 8:1 crank at Kv = 15,000 rpm/V, U - omega_m / Kv = I R + V_b, :func:`fit_to_bench`:
#: 0.24708 Ohm, exact over 10-100 %, rounded).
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
#: V_s = 4.2 V with Eq 17's current line, :func:`fit_source`, 0.1295 Ohm, rounded).
SOURCE_FIT_OHM = 0.13
#: throttle-to-duty offset D0 [-] of the presets and the config (fit: Eq 17's voltage line at
#: V_s = 4.2 V with Eq 17's current line, :func:`fit_source`, 0.05756, rounded).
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
        Thr > 0 and D = 0 at Thr = 0 (:func:`duty`). Default 0 (D = Thr / 100); the presets use
        the fitted 0.0576 (:data:`DUTY_OFFSET_FIT`).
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


# ---------------------------------------------------------------------------------------------
# Operating state
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MotorState:
    """One operating state per element (all arrays of the broadcast input shape).

    ``power_electrical_w = power_shaft_w + loss_copper_w + loss_brush_w + loss_no_load_w +
    loss_gear_w`` exactly (to rounding) at every feasible element and at stall. Where the model
    does not apply (a negative load torque or speed, or a speed above the free-running speed:
    the load would drive the motor, and there is no regeneration) every number is NaN.

    Attributes
    ----------
    throttle : throttle Thr [%] (NaN when driven at a terminal voltage unless labelled).
    duty : PWM duty D of the source stage [-], :func:`duty` of the throttle (NaN when driven at
        a terminal voltage).
    current_a : motor current I [A].
    voltage_v : motor terminal voltage U = D V_s - I R_s [V].
    omega_rad_s : output speed omega = omega_m / N [rad/s]; 0 at stall, never negative.
    torque_nm : output torque Q [N m] (at stall: the stall torque, which the load exceeds).
    motor_omega_rad_s : motor shaft speed omega_m [rad/s].
    motor_torque_nm : motor shaft torque Q_m = (I - I0)/Kv [N m].
    back_emf_v : E = omega_m / Kv = U - I R - V_b [V].
    power_electrical_w : P_elec = D V_s I, drawn from the supply [W].
    power_shaft_w : P_shaft = Q omega at the output [W].
    efficiency : P_shaft / P_elec (0 where P_elec = 0) [-].
    loss_copper_w : I^2 (R + R_s), winding plus source [W].
    loss_source_w : I^2 R_s, the source part of ``loss_copper_w`` [W].
    loss_brush_w : V_b I, the brush contact drop [W].
    loss_no_load_w : I0 E [W].
    loss_gear_w : gear mesh plus friction, (Q + Q_f) omega / eta - Q omega [W].
    loss_friction_w : Q_f omega, the friction part of ``loss_gear_w`` [W].
    feasible : the motor turns the load as asked.
    reason : "" where feasible, else why not.
    """

    throttle: FloatArray
    duty: FloatArray
    current_a: FloatArray
    voltage_v: FloatArray
    omega_rad_s: FloatArray
    torque_nm: FloatArray
    motor_omega_rad_s: FloatArray
    motor_torque_nm: FloatArray
    back_emf_v: FloatArray
    power_electrical_w: FloatArray
    power_shaft_w: FloatArray
    efficiency: FloatArray
    loss_copper_w: FloatArray
    loss_source_w: FloatArray
    loss_brush_w: FloatArray
    loss_no_load_w: FloatArray
    loss_gear_w: FloatArray
    loss_friction_w: FloatArray
    feasible: BoolArray
    reason: StrArray

    @property
    def loss_total_w(self) -> FloatArray:
        """Sum of the losses [W]: copper + brush + no-load + gear (source, friction included)."""
        return self.loss_copper_w + self.loss_brush_w + self.loss_no_load_w + self.loss_gear_w


#: keys of :func:`state_as_dict`, in order (the ``hfwr motor --json`` contract).
JSON_KEYS = (
    "throttle",
    "duty",
    "current_a",
    "voltage_v",
    "omega_rad_s",
    "torque_nm",
    "power_electrical_w",
    "power_shaft_w",
    "efficiency",
    "loss_copper_w",
    "loss_brush_w",
    "loss_no_load_w",
    "loss_gear_w",
    "feasible",
    "reason",
)


def state_as_dict(state: MotorState) -> dict[str, Any]:
    """The state as plain Python values under :data:`JSON_KEYS` (NaN becomes ``None``).

    Scalars for a 0-d state, nested lists otherwise; omega and torque are at the gear output.
    """

    def plain(a: NDArray[Any]) -> Any:
        if a.dtype.kind == "f":
            obj = np.where(np.isfinite(a), a, np.nan).astype(object)
            obj[~np.isfinite(a)] = None
            return obj.tolist() if obj.ndim else obj.item()
        return a.tolist()

    return {key: plain(np.asarray(getattr(state, key))) for key in JSON_KEYS}


# ---------------------------------------------------------------------------------------------
# Closed forms
# ---------------------------------------------------------------------------------------------


def _indices(mask: BoolArray) -> list[tuple[int, ...]]:
    """Index tuples of the True elements (works for 0-d arrays too)."""
    return [tuple(int(j) for j in row) for row in np.argwhere(mask)]


def duty(motor: DCMotor, throttle_pct: ArrayLike, *, extrapolate: bool = False) -> FloatArray:
    """PWM duty D [-] of the source stage at the throttle Thr [%]: the one throttle-to-duty map.

    ``D = D0 + (1 - D0) Thr / 100`` for Thr != 0 and ``D = 0`` at Thr = 0 exactly (the motor
    is off: an idle offset must not make an off motor draw current), with D0 the motor's
    ``duty_offset``; D0 = 0 gives ``D = Thr / 100``. Raises InputError for a throttle outside
    0..100 % or not finite, unless ``extrapolate`` (a flagged point past 100 % keeps a definite,
    extrapolated duty; NaN stays NaN).
    """
    thr = np.asarray(throttle_pct, dtype=float)
    if not extrapolate:
        bad = ~np.isfinite(thr) | (thr < 0) | (thr > 100)
        if np.any(bad):
            raise InputError(f"throttle = {thr[bad].ravel()[0]!r} % is outside 0..100 % (PWM duty)")
    d0 = motor.duty_offset
    return np.asarray(np.where(thr == 0.0, 0.0, d0 + (1.0 - d0) * (thr / 100.0)), dtype=float)


def _stall_current(motor: DCMotor, drive_v: ArrayLike, source_r: float) -> FloatArray:
    """``max(V - V_b, 0) / (R + R_s)`` at an averaged drive voltage V behind ``source_r``."""
    v = np.asarray(drive_v, dtype=float)
    r_t = motor.resistance_ohm + source_r
    return np.asarray(np.maximum(v - motor.brush_drop_v, 0.0) / r_t, dtype=float)


def stall_current(motor: DCMotor, throttle_pct: ArrayLike) -> FloatArray:
    """Stall current ``I_stall = max(D V_s - V_b, 0) / (R + R_s)`` [A] (omega = 0, so E = 0).

    D = duty(Thr); 0 where the averaged source voltage does not exceed the brush drop.
    """
    v = duty(motor, throttle_pct) * motor.supply_voltage_v
    return _stall_current(motor, v, motor.source_resistance_ohm)


def torque_speed_line(
    motor: DCMotor,
    pwm_duty: ArrayLike | None = None,
    *,
    throttle_pct: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """The output torque line T(omega) = Q_stall - slope omega at a PWM duty or a throttle.

    Give exactly one of ``pwm_duty`` (the duty D itself [-], e.g. from :func:`duty`) and
    ``throttle_pct`` (Thr [%], turned into D by :func:`duty`, extrapolated past 100 %).
    ``Q_stall = ((D V_s - V_b) / (R + R_s) - I0) N eta / Kv - Q_f`` [N m] (the brush drop
    V_b lowers the voltage that drives the current) and ``slope = N^2 eta / (Kv^2 (R + R_s))``
    [N m s/rad]. Where ``D V_s <= V_b`` no current flows at standstill and ``Q_stall`` is the
    drag alone, ``-(I0 N eta / Kv + Q_f)`` (the motor cannot turn). Neither is range-checked (a
    flagged point may be extrapolated past 100 %); negative current at speed, i.e.
    regeneration, is not excluded here: callers clip the line.
    """
    if (pwm_duty is None) == (throttle_pct is None):
        raise InputError("torque_speed_line: give exactly one of pwm_duty and throttle_pct")
    if throttle_pct is not None:
        d = duty(motor, throttle_pct, extrapolate=True)
    else:
        d = np.asarray(pwm_duty, dtype=float)
    r_t = motor.total_resistance_ohm
    i_stall = _stall_current(motor, d * motor.supply_voltage_v, motor.source_resistance_ohm)
    stall = (i_stall - motor.no_load_current_a) / motor._amps_per_nm - motor.friction_torque_nm
    slope = motor.gear_ratio / (motor._amps_per_nm * motor.kv_rad_s_per_v * r_t)
    return np.asarray(stall, float), np.full(d.shape, slope)


def stall_torque(motor: DCMotor, throttle_pct: ArrayLike) -> FloatArray:
    """Output torque at standstill [N m].

    ``Q_stall = (I_stall - I0) / Kv * N eta - Q_f`` with
    ``I_stall = max(D V_s - V_b, 0) / (R + R_s)``. Negative where the throttle cannot overcome
    the brush drop, the motor's own drag and the friction.
    """
    return torque_speed_line(motor, duty(motor, throttle_pct))[0]


def no_load_speed(motor: DCMotor, throttle_pct: ArrayLike) -> FloatArray:
    """Free-running output speed, at zero output torque [rad/s].

    ``omega_free = Kv (D V_s - V_b - I_free (R + R_s)) / N`` with
    ``I_free = I0 + Kv Q_f / (N eta)``; without friction ``Kv (D V_s - V_b - I0 (R + R_s)) / N``.
    The output speed falls linearly with the load torque, ``omega = omega_free (1 - Q / Q_stall)``.
    Negative where the motor cannot turn even unloaded.
    """
    v = duty(motor, throttle_pct) * motor.supply_voltage_v
    emf = v - motor.brush_drop_v - motor.free_current_a * motor.total_resistance_ohm
    return emf * motor.kv_rad_s_per_v / motor.gear_ratio


def max_efficiency_current(motor: DCMotor, throttle_pct: ArrayLike) -> FloatArray:
    """Current of the motor's best efficiency, ``I* = sqrt(I0 (V - V_b) / R_t)`` [A].

    ``V = D V_s`` (the averaged source voltage, ahead of the source resistance),
    ``R_t = R + R_s`` and V_b the brush drop: the efficiency maximised is the motor shaft power
    over the supply power, ``eta_m(I) = (1 - I0 / I)(1 - (I R_t + V_b) / V)``, before the gear
    stage. With W = V - V_b, ``eta_m = (1 - I0 / I)(W - I R_t) / V``, whose derivative in I
    vanishes at ``I0 W / I^2 = R_t``. 0 where V <= V_b. With V_b = 0: ``sqrt(I0 V / R_t)``.
    """
    v = duty(motor, throttle_pct) * motor.supply_voltage_v
    w = np.maximum(v - motor.brush_drop_v, 0.0)
    return np.sqrt(motor.no_load_current_a * w / motor.total_resistance_ohm)


def max_efficiency(motor: DCMotor, throttle_pct: ArrayLike) -> FloatArray:
    """Best motor efficiency ``(sqrt(V - V_b) - sqrt(I0 R_t))^2 / V`` at ``I*`` [-].

    Same ``V = D V_s``, ``R_t = R + R_s``, brush drop V_b and motor-shaft efficiency as
    :func:`max_efficiency_current`; equivalently ``(1 - V_b / V)(1 - sqrt(I0 R_t / (V - V_b)))^2``,
    which is ``(1 - sqrt(I0 R_t / V))^2`` with V_b = 0. 0 where ``V - V_b <= I0 R_t`` (the
    motor cannot turn even unloaded). The efficiency at the gear output is this times
    ``eta Q / (Q + Q_f)``. NaN at zero duty.
    """
    v = duty(motor, throttle_pct) * motor.supply_voltage_v
    w = v - motor.brush_drop_v
    drag = motor.no_load_current_a * motor.total_resistance_ohm
    with np.errstate(divide="ignore", invalid="ignore"):
        best = np.where(w > drag, (np.sqrt(np.maximum(w, 0.0)) - math.sqrt(drag)) ** 2 / v, 0.0)
    return np.where(v > 0, best, np.nan)


# ---------------------------------------------------------------------------------------------
# Solvers
# ---------------------------------------------------------------------------------------------


def _state(
    motor: DCMotor,
    throttle: FloatArray,
    pwm_duty: FloatArray,
    drive_v: FloatArray,
    source_r: float,
    *,
    load_torque_nm: ArrayLike | None,
    omega_rad_s: ArrayLike | None,
) -> MotorState:
    """The state for an averaged drive voltage ``drive_v`` behind ``source_r`` [Ohm].

    ``throttle`` and ``pwm_duty`` are carried into the state as they are. While current flows,
    ``drive_v - V_b = I (R + source_r) + E``; no current flows in the brush's dead band.
    """
    if (load_torque_nm is None) == (omega_rad_s is None):
        raise InputError("give exactly one of load_torque_nm and omega_rad_s")
    kv, n, i0 = motor.kv_rad_s_per_v, motor.gear_ratio, motor.no_load_current_a
    eta, qf = motor.gear_efficiency, motor.friction_torque_nm
    r_t = motor.resistance_ohm + source_r
    k = motor._amps_per_nm
    given = np.asarray(load_torque_nm if omega_rad_s is None else omega_rad_s, dtype=float)
    if not np.all(np.isfinite(given)):
        name = "load_torque_nm" if omega_rad_s is None else "omega_rad_s"
        raise InputError(f"{name} must be finite")
    throttle, pwm_duty, drive_v, given = np.broadcast_arrays(throttle, pwm_duty, drive_v, given)
    shape = given.shape
    reason = np.full(shape, "", dtype=object)
    v_b = motor.brush_drop_v
    drive_eff = drive_v - v_b  # what drives I (R + R_s) + E while current flows
    i_stall = _stall_current(motor, drive_v, source_r)
    q_stall = (i_stall - i0) / k - qf
    if omega_rad_s is None:
        q = given.copy()
        invalid = q < 0
        current = i0 + k * (q + qf)
        emf = drive_eff - current * r_t
        # E < 0: the motor stands; stalled unless the load is within the standstill torque
        # (to rounding at the stall torque, or a zero current in the brush's dead band)
        standstill = ~invalid & (emf < 0)
        stalled = standstill & (q > q_stall)
        for idx in _indices(stalled):
            reason[idx] = (
                f"stalled: load torque {q[idx]:.6g} N m exceeds stall torque {q_stall[idx]:.6g} N m"
            )
        current = np.where(standstill, i_stall, current)
        emf = np.where(standstill, 0.0, emf)
        q = np.where(standstill, q_stall, q)
        omega = emf * kv / n
        for idx in _indices(invalid):
            reason[idx] = (
                f"negative load torque {given[idx]:.6g} N m: the load would drive the motor "
                "(no regeneration in this model)"
            )
    else:
        omega = given.copy()
        emf = omega * n / kv
        current = (drive_eff - emf) / r_t
        # the brush's dead band, |U - E| <= V_b: no current (V_b = 0: empty)
        dead = (current < 0) & (drive_v - emf >= -v_b) & (v_b > 0)
        current = np.where(dead, 0.0, current)
        q = (current - i0) / k - qf
        # a speed at the free-running speed to rounding is the free-running state, not overspeed
        # (Q is a difference of currents: its rounding scales with I + I0, not with Q itself)
        scale = np.abs(q_stall) + qf + np.abs(q) + (np.abs(current) + i0) / k
        tol = 64 * np.finfo(float).eps * scale
        snap = (q < 0) & (q >= -tol)
        current = np.where(snap, motor.free_current_a, current)
        emf = np.where(snap, drive_eff - current * r_t, emf)
        omega = np.where(snap, emf * kv / n, omega)
        q = np.where(snap, 0.0, q)
        negative = omega < 0
        over = ~negative & (q < 0)
        invalid = negative | over
        stalled = np.zeros(shape, dtype=bool)
        omega_free = (drive_eff - motor.free_current_a * r_t) * kv / n
        for idx in _indices(negative):
            reason[idx] = f"negative speed {omega[idx]:.6g} rad/s (the motor runs one way)"
        for idx in _indices(over):
            reason[idx] = (
                f"overspeed: {omega[idx]:.6g} rad/s exceeds the free-running speed "
                f"{omega_free[idx]:.6g} rad/s: the load would drive the motor "
                "(no regeneration in this model)"
            )
    nan = np.where(invalid, np.nan, 1.0)
    current, emf, q, omega = current * nan, emf * nan, q * nan, omega * nan
    omega_m = omega * n
    q_m = (current - i0) / kv
    p_elec = drive_v * current
    copper = current**2 * r_t
    source = current**2 * source_r
    brush = v_b * current
    no_load = i0 * emf
    p_shaft = q * omega
    friction = qf * omega
    gear = (q + qf) * omega * (1.0 / eta - 1.0) + friction  # = (I - I0) E - Q omega
    with np.errstate(divide="ignore", invalid="ignore"):
        efficiency = np.where(p_elec > 0, p_shaft / p_elec, 0.0) * nan
    return MotorState(
        throttle=throttle.astype(float),
        duty=pwm_duty.astype(float),
        current_a=current,
        voltage_v=drive_v - current * source_r,
        omega_rad_s=omega,
        torque_nm=q,
        motor_omega_rad_s=omega_m,
        motor_torque_nm=q_m,
        back_emf_v=emf,
        power_electrical_w=p_elec,
        power_shaft_w=p_shaft,
        efficiency=efficiency,
        loss_copper_w=copper,
        loss_source_w=source,
        loss_brush_w=brush,
        loss_no_load_w=no_load,
        loss_gear_w=gear,
        loss_friction_w=friction,
        feasible=~(invalid | stalled),
        reason=reason.astype(str),
    )


def operate(
    motor: DCMotor,
    throttle_pct: ArrayLike,
    *,
    load_torque_nm: ArrayLike | None = None,
    omega_rad_s: ArrayLike | None = None,
) -> MotorState:
    """Operating state at a throttle and a load (a torque, or a speed), vectorised.

    Parameters
    ----------
    motor : DCMotor
    throttle_pct : array_like
        Throttle Thr in 0..100 [%]; the PWM duty is ``D = D0 + (1 - D0) Thr / 100`` (0 at
        Thr = 0, :func:`duty`) and the averaged source voltage ``V = D V_s``.
    load_torque_nm : array_like, optional
        Output load torque Q >= 0 [N m]. Then ``I = I0 + Kv (Q + Q_f) / (N eta)``,
        ``E = V - V_b - I (R + R_s)``, ``omega = Kv E / N``. If E < 0 the motor cannot turn the
        load: the element is not feasible, its reason says so, and the stall state is reported
        (omega = 0, I = I_stall = max(V - V_b, 0) / (R + R_s), torque = the stall torque), never
        a negative speed. Where V <= V_b no current flows and the motor cannot turn at all.
    omega_rad_s : array_like, optional
        Output speed omega >= 0 [rad/s] instead of a torque. Then
        ``I = (V - V_b - omega N / Kv) / (R + R_s)`` and ``Q = (I - I0) N eta / Kv - Q_f``; a
        speed that needs a negative load torque (above the free-running speed) is not feasible.

    Returns
    -------
    MotorState
        Arrays of the broadcast shape of the throttle and the load.

    Raises
    ------
    InputError
        Throttle outside 0..100 %, a non-finite load, or not exactly one of the two loads.
    """
    d = duty(motor, throttle_pct)
    return _state(
        motor,
        np.asarray(throttle_pct, dtype=float),
        d,
        d * motor.supply_voltage_v,
        motor.source_resistance_ohm,
        load_torque_nm=load_torque_nm,
        omega_rad_s=omega_rad_s,
    )


def operate_at_voltage(
    motor: DCMotor,
    voltage_v: ArrayLike,
    *,
    load_torque_nm: ArrayLike | None = None,
    omega_rad_s: ArrayLike | None = None,
    throttle_pct: ArrayLike = math.nan,
) -> MotorState:
    """Operating state with the motor terminals held at ``voltage_v`` [V] (no source stage).

    What a bench measuring at the motor terminals sees: ``V_s`` and ``R_s`` are not used,
    ``U = voltage_v = I R + V_b + E``, ``P_elec = U I`` and ``loss_source_w = 0``.
    ``throttle_pct`` is only carried into the state as a label; ``duty`` is NaN. Otherwise as
    :func:`operate`.
    """
    u = np.asarray(voltage_v, dtype=float)
    if not np.all(np.isfinite(u)) or np.any(u < 0):
        raise InputError("voltage_v must be finite and >= 0")
    return _state(
        motor,
        np.asarray(throttle_pct, dtype=float),
        np.asarray(math.nan),
        u,
        0.0,
        load_torque_nm=load_torque_nm,
        omega_rad_s=omega_rad_s,
    )


def _masked(state: MotorState, mask: BoolArray, reasons: StrArray) -> MotorState:
    """``state`` with every number NaN, ``feasible`` False and ``reason`` set where ``mask``."""
    out: dict[str, Any] = {}
    for f in fields(MotorState):
        a = getattr(state, f.name)
        if f.name == "feasible":
            a = a & ~mask
        elif f.name == "reason":
            a = np.where(mask, reasons, a)
        elif f.name not in ("throttle", "duty"):
            a = np.where(mask, np.nan, a)
        out[f.name] = a
    return MotorState(**out)


def operate_on_load_law(
    motor: DCMotor,
    throttle_pct: ArrayLike,
    load: Callable[[FloatArray], ArrayLike],
) -> MotorState:
    """Operating state on a load law Q(omega) [N m, of the output speed in rad/s], vectorised.

    Solves ``Q_motor(omega) = Q(omega)`` on ``0 <= omega <= omega_free`` with scipy's bracketing
    root finder (:func:`scipy.optimize.elementwise.find_root`), where the motor's output torque
    line is ``Q_motor(omega) = Q_stall (1 - omega / omega_free)`` (:func:`stall_torque`,
    :func:`no_load_speed`). The load must be elementwise (it is called with 1-D arrays holding
    any subset of the elements, and with the throttle's shape) and continuous; it need not be
    monotonic, but where it crosses the motor line more than once any one crossing may be found.

    Not feasible: a load at standstill above the stall torque (the stall state is reported, as
    in :func:`operate`), and a load negative at the free-running speed (it would drive the
    motor; NaN state).
    """
    d = duty(motor, throttle_pct)
    thr = np.asarray(throttle_pct, dtype=float)
    drive = d * motor.supply_voltage_v
    w_free = np.asarray(no_load_speed(motor, thr), dtype=float)
    q_stall = np.asarray(stall_torque(motor, thr), dtype=float)

    def q_load(w: FloatArray) -> FloatArray:
        q = np.asarray(load(w), dtype=float)
        q = np.broadcast_to(q, np.shape(w)).astype(float)
        if not np.all(np.isfinite(q)):
            raise InputError("load law: the load torque must be finite")
        return q

    can_turn = q_stall > 0  # equivalent to w_free > 0
    q0 = q_load(np.zeros(thr.shape)) + 0.0  # no -0.0 in the reasons
    q_free = q_load(np.where(can_turn, w_free, 0.0))
    stalled = q0 > q_stall
    # standing, the load exactly at the stall torque (when the motor cannot turn: a zero load
    # on a drag-free motor in the brush's dead band, no current)
    at_zero = ~stalled & (q0 == q_stall) & (can_turn | (q0 == 0))
    over = ~stalled & ~at_zero & (~can_turn | (q_free < 0))
    at_free = ~stalled & ~over & ~at_zero & (q_free == 0)
    solve = ~stalled & ~over & ~at_zero & ~at_free
    omega = np.where(at_free, w_free, 0.0)
    if np.any(solve):
        ws, qs = w_free[solve], q_stall[solve]

        def residual(w: FloatArray, w_f: FloatArray, q_s: FloatArray) -> FloatArray:
            return q_s * (1.0 - w / w_f) - q_load(w)

        res = elementwise.find_root(residual, (np.zeros_like(ws), ws), args=(ws, qs))
        if not np.all(res.success):
            raise InputError("load law: the root finder failed (is the load continuous?)")
        omega[solve] = np.clip(res.x, 0.0, ws)
    running = _state(
        motor,
        thr,
        d,
        drive,
        motor.source_resistance_ohm,
        load_torque_nm=None,
        omega_rad_s=omega,
    )
    standstill = operate(motor, thr, load_torque_nm=np.where(stalled, q0, 0.0))
    merged: dict[str, Any] = {
        f.name: np.where(stalled, getattr(standstill, f.name), getattr(running, f.name))
        for f in fields(MotorState)
    }
    reasons = np.full(thr.shape, "", dtype=object)
    w_at = np.where(can_turn, w_free, 0.0)
    q_at = np.where(can_turn, q_free, q0)
    q_motor_at = np.where(can_turn, 0.0, q_stall)
    for idx in _indices(over):
        reasons[idx] = (
            f"overspeed: at {w_at[idx]:.6g} rad/s the load torque {q_at[idx]:.6g} N m is below "
            f"the motor's {q_motor_at[idx]:.6g} N m: the load would drive the motor "
            "(no regeneration in this model)"
        )
    return _masked(MotorState(**merged), over, reasons.astype(str))


# ---------------------------------------------------------------------------------------------
# The paper's bench (Eqs 17-18): fit and comparison
# ---------------------------------------------------------------------------------------------


class BenchLike(Protocol):
    """Eqs 17-18 line coefficients (:class:`BenchLines`, or ``hfwr.config.Motors``)."""

    @property
    def current_slope_a_per_pct(self) -> float: ...
    @property
    def current_offset_a(self) -> float: ...
    @property
    def voltage_slope_v_per_pct(self) -> float: ...
    @property
    def voltage_offset_v(self) -> float: ...
    @property
    def frequency_slope_hz_per_pct(self) -> float: ...
    @property
    def frequency_offset_hz(self) -> float: ...
    @property
    def torque_slope_nm_per_pct(self) -> float: ...
    @property
    def torque_offset_nm(self) -> float: ...


@dataclass(frozen=True)
class BenchLines:
    """The paper's bench fits, Eq 17 (I, U of one motor) and Eq 18 (f of the flap motor, M of
    the rotation motor), all linear in the throttle Thr [%]."""

    current_slope_a_per_pct: float = 0.08811
    current_offset_a: float = 0.5217
    voltage_slope_v_per_pct: float = 0.02817
    voltage_offset_v: float = 0.1742
    frequency_slope_hz_per_pct: float = 0.2
    frequency_offset_hz: float = 3.386e-16
    torque_slope_nm_per_pct: float = 0.00143
    torque_offset_nm: float = 0.000108


PAPER_BENCH = BenchLines()
#: the throttle range the comparison covers [%].
BENCH_THROTTLE_PCT: FloatArray = np.linspace(10.0, 100.0, 91)


def _lines(b: BenchLike, thr: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(I [A], U [V], f [Hz], M [N m]) of Eqs 17-18 at ``thr`` [%]."""
    return (
        b.current_slope_a_per_pct * thr + b.current_offset_a,
        b.voltage_slope_v_per_pct * thr + b.voltage_offset_v,
        b.frequency_slope_hz_per_pct * thr + b.frequency_offset_hz,
        b.torque_slope_nm_per_pct * thr + b.torque_offset_nm,
    )


@dataclass(frozen=True)
class BenchFit:
    """What Eqs 17-18 identify, with the assumptions that close the rest (see fit_to_bench).

    Attributes
    ----------
    apparent_resistance_ohm : dU/dI of Eq 17, a_U / a_I [Ohm] (0.320): Eq 17 alone.
    apparent_offset_v : U - R_app I, constant along Eq 17 [V] (0.0074).
    ui_ratio_min_ohm, ui_ratio_max_ohm : U/I over the throttle range [Ohm] (0.3205-0.3250).
    kv_rad_s_per_v : the assumed Kv [rad/s/V].
    crank_ratio : the assumed flap crank ratio [-].
    resistance_ohm : winding R fitted with ``brush_drop_v`` to ``U - omega_m / Kv = I R + V_b``
        (least squares of the relative flap current error; exact for straight lines) [Ohm]
        (0.2471).
    brush_drop_v : the brush contact drop V_b fitted with it [V] (0.0453).
    resistance_max_error : max relative flap-current error with ``resistance_ohm`` and
        ``brush_drop_v`` [-] (rounding only).
    resistance_slope_ohm : winding R from the slopes alone [Ohm] (the same 0.2471 for lines).
    unexplained_offset_v : U - I R at zero throttle (where f = 0) with the slope R [V]: the
        brush drop of the slopes (0.0453), what motor1 (V_b = 0) cannot carry.
    resistance_motor1_ohm : winding R without a brush drop (motor1), least squares of the
        relative flap current error [Ohm] (0.258).
    resistance_motor1_max_error : max relative flap-current error with it [-] (0.082).
    gear_ratio_times_efficiency : N eta = Kv a_M / a_I [-].
    free_current_a : current at zero output torque, I0 + Kv Q_f / (N eta) [A].
    no_load_current_a : the assumed I0 [A].
    friction_torque_nm : Q_f at the rotation output for that I0 [N m].
    full_throttle_voltage_v, full_throttle_current_a : Eq 17 at 100 % [V], [A].
    supply_voltage_v : the assumed V_s [V].
    source_resistance_ohm : R_s fitted with ``duty_offset`` to Eq 17's U for that V_s
        (:func:`fit_source`) [Ohm] (0.1295).
    duty_offset : the throttle-to-duty offset D0 fitted with it [-] (0.0576).
    source_voltage_max_error : max |U_model / U_bench - 1| of that fit over the range [-].
    full_throttle_source_resistance_ohm : ``(V_s - U_100) / I_100``, what full throttle alone
        fixes (D = 1 there for any D0) [Ohm].
    """

    apparent_resistance_ohm: float
    apparent_offset_v: float
    ui_ratio_min_ohm: float
    ui_ratio_max_ohm: float
    kv_rad_s_per_v: float
    crank_ratio: float
    resistance_ohm: float
    brush_drop_v: float
    resistance_max_error: float
    resistance_slope_ohm: float
    unexplained_offset_v: float
    resistance_motor1_ohm: float
    resistance_motor1_max_error: float
    gear_ratio_times_efficiency: float
    free_current_a: float
    no_load_current_a: float
    friction_torque_nm: float
    full_throttle_voltage_v: float
    full_throttle_current_a: float
    supply_voltage_v: float
    source_resistance_ohm: float
    duty_offset: float
    source_voltage_max_error: float
    full_throttle_source_resistance_ohm: float


def fit_source(
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
    supply_voltage_v: float = SUPPLY_V,
) -> tuple[float, float, float]:
    """Duty offset D0 and source resistance R_s from Eq 17's voltage line, at a given V_s.

    Reads Eq 17's U as the terminal voltage behind the averaged source,
    ``U = D V_s - I R_s`` with ``D = D0 + (1 - D0) Thr / 100`` (:func:`duty`) and Eq 17's own
    current line I(Thr), and fits (D0, R_s) by bounded linear least squares of the relative
    voltage error over ``throttle_pct`` (:func:`scipy.optimize.lsq_linear`, 0 <= D0 < 1,
    R_s >= 0). Both sides are linear in Thr, so two parameters reproduce the line exactly
    when the bounds are not active: D0 V_s - R_s b_I = b_U and (1 - D0) V_s / 100 - R_s a_I
    = a_U. Returns (D0 [-], R_s [Ohm], max relative voltage error [-]).
    """
    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, _, _ = _lines(bench, thr)
    v_s = float(supply_voltage_v)
    # the duty is affine in D0 (through the one map, duty()): D = d_0 + D0 dd
    d_0 = duty(DCMotor(duty_offset=0.0), thr)
    dd = (duty(DCMotor(duty_offset=0.5), thr) - d_0) / 0.5
    # U = (d_0 + D0 dd) V_s - R_s I, as a relative error: [dd V_s, -I] / U . (D0, R_s) = 1 - ...
    design = np.column_stack([dd * v_s / volt, -cur / volt])
    target = 1.0 - d_0 * v_s / volt
    res = lsq_linear(
        design, target, bounds=([0.0, 0.0], [np.nextafter(1.0, 0.0), np.inf]), tol=1e-14
    )
    d0, r_s = float(res.x[0]), float(res.x[1])
    model = duty(DCMotor(duty_offset=d0), thr) * v_s - cur * r_s
    return d0, r_s, float(np.max(np.abs(model / volt - 1.0)))


def fit_to_bench(
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
    kv_rpm_per_v: float = KV_8520_RPM_PER_V,
    crank_ratio: float = FLAP_GEAR_RATIO,
    no_load_current_a: float = I0_8520_A,
    supply_voltage_v: float = SUPPLY_V,
) -> BenchFit:
    """Fit the DC parameters to the bench lines of Eqs 17-18 over ``throttle_pct``.

    What the lines identify, reading Eq 17's U and I as the motor's terminal voltage and
    current (``U = I R + V_b + omega_m / Kv``):

    * **Eq 17 alone** fixes ``dU/dI = a_U / a_I = 0.320 Ohm`` and ``U/I = 0.320..0.325 Ohm``
      at every throttle: the bench ran close to stall, so ``I ~ U / R_total`` and the back-emf
      is a small remainder. It does not split 0.32 Ohm between winding resistance and back-emf
      (i.e. Kv and the speed), nor the winding from the source.
    * **A speed** fixes the split. The paper gives no rotor speed; the flap frequency of Eq 18
      through the crank ratio (assumed 8:1) does: with Kv from Table 2 (assumed
      15,000 rpm/V), ``U - 2 pi N_c f / Kv = I R + V_b`` along Eq 17 is a straight line in I,
      whose slope is R and whose intercept is the brush contact drop V_b:
      ``a_U = a_I R + 2 pi N_c a_f / Kv`` and ``b_U = b_I R + V_b + 2 pi N_c b_f / Kv``. Fitted
      as a bounded linear least squares of the relative flap current error over
      ``throttle_pct`` (:func:`scipy.optimize.lsq_linear` in 1/R and V_b/R, both >= 0):
      R = 0.2471 Ohm, V_b = 0.0453 V, exact (``resistance_ohm``, ``brush_drop_v``). Without
      the drop (motor1) no constant R fits all throttles: at f = 0 Eq 17's offsets need
      U/I = 0.334 Ohm, more than the slopes allow; the best R is 0.258 Ohm with 8.2 % error
      (``resistance_motor1_ohm``).
    * **Eq 17 I with Eq 18 M** fixes ``N eta = Kv a_M / a_I = 25.5`` (so N eta / Kv, not N or
      eta, nor Kv) and the current at zero output torque, ``I0 + Kv Q_f / (N eta) = 0.515 A``
      (not its split: ``friction_torque_nm`` is for the assumed I0).
    * **The source**: at full throttle (D = 1) ``V_s - I_100 R_s = U_100 = 2.99 V``
      (``full_throttle_source_resistance_ohm``, 0.13 Ohm at 4.2 V). With D = Thr/100 no
      (V_s, R_s) reproduces the rest of the line (U / D falls with D, (D V_s - I R_s) / D
      rises); with the throttle-to-duty offset of :func:`duty` the two lines of Eq 17 fix D0
      and R_s at the assumed V_s (:func:`fit_source`: D0 = 0.0576, R_s = 0.1295 Ohm at
      4.2 V, exact). V_s itself is not identified.
    """
    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, freq, _ = _lines(bench, thr)
    a_i, b_i = bench.current_slope_a_per_pct, bench.current_offset_a
    a_u, b_u = bench.voltage_slope_v_per_pct, bench.voltage_offset_v
    kv = kv_rad_s_per_v(kv_rpm_per_v)
    r_app = a_u / a_i
    emf = 2.0 * math.pi * crank_ratio * freq / kv
    # I_model = (U - E - V_b) / R = g (U - E) - h with g = 1/R, h = V_b/R: the relative error
    # I_model / I - 1 is linear in (g, h); bounded least squares (R > 0, V_b >= 0)
    design = np.column_stack([(volt - emf) / cur, -1.0 / cur])
    res = lsq_linear(design, np.ones(thr.shape), bounds=([0.0, 0.0], [np.inf, np.inf]), tol=1e-14)
    g, h = float(res.x[0]), float(res.x[1])
    r_fit, v_b = 1.0 / g, h / g
    x = (volt - emf) / cur  # motor1: I_model / I_bench = x / R
    g1 = float(np.sum(x) / np.sum(x * x))  # least squares of (x g1 - 1), g1 = 1/R
    r_slope = (a_u - 2.0 * math.pi * crank_ratio * bench.frequency_slope_hz_per_pct / kv) / a_i
    n_eta = kv * bench.torque_slope_nm_per_pct / a_i
    i_free = b_i - a_i * bench.torque_offset_nm / bench.torque_slope_nm_per_pct
    u100, i100 = a_u * 100.0 + b_u, a_i * 100.0 + b_i
    d0, r_s, u_err = fit_source(bench, throttle_pct=thr, supply_voltage_v=supply_voltage_v)
    return BenchFit(
        apparent_resistance_ohm=r_app,
        apparent_offset_v=b_u - b_i * r_app,
        ui_ratio_min_ohm=float(np.min(volt / cur)),
        ui_ratio_max_ohm=float(np.max(volt / cur)),
        kv_rad_s_per_v=kv,
        crank_ratio=float(crank_ratio),
        resistance_ohm=r_fit,
        brush_drop_v=v_b,
        resistance_max_error=float(np.max(np.abs(design @ res.x - 1.0))),
        resistance_slope_ohm=r_slope,
        unexplained_offset_v=b_u - b_i * r_slope,
        resistance_motor1_ohm=1.0 / g1,
        resistance_motor1_max_error=float(np.max(np.abs(x * g1 - 1.0))),
        gear_ratio_times_efficiency=n_eta,
        free_current_a=i_free,
        no_load_current_a=float(no_load_current_a),
        friction_torque_nm=(i_free - no_load_current_a) * n_eta / kv,
        full_throttle_voltage_v=u100,
        full_throttle_current_a=i100,
        supply_voltage_v=float(supply_voltage_v),
        source_resistance_ohm=r_s,
        duty_offset=d0,
        source_voltage_max_error=u_err,
        full_throttle_source_resistance_ohm=(supply_voltage_v - u100) / i100,
    )


def _max_dev(model: FloatArray, bench: FloatArray) -> float:
    dev = np.abs(model / bench - 1.0)
    return float(np.nanmax(dev)) if np.any(np.isfinite(dev)) else math.nan


def _range(a: FloatArray, ok: BoolArray) -> tuple[float, float]:
    if not np.any(ok):
        return math.nan, math.nan
    return float(np.min(a[ok])), float(np.max(a[ok]))


def bench_comparison(
    rotation: DCMotor | None = None,
    flap: DCMotor | None = None,
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
) -> dict[str, dict[str, float]]:
    """Max relative deviations of the model from Eqs 17-18 at the bench's load.

    The bench's load: the rotation motor carries Eq 18's torque M(Thr) at its output; the flap
    motor turns its crank at Eq 18's frequency, omega = 2 pi f(Thr). Two drives:

    * ``*_terminal``: the motor terminals at Eq 17's voltage U(Thr) (:func:`operate_at_voltage`);
      this tests Kv, R, the brush drop, I0, the gear and the friction, which the bench
      constrains.
    * ``*_supply``: the full chain at the duty D(Thr) of the motor's supply (:func:`operate`,
      :func:`duty`); this also tests the source stage (V_s, R_s and the duty offset).

    Each case maps a line name to ``max |model / bench - 1|`` over the feasible throttles:
    ``current`` (Eq 17 I), ``voltage`` (Eq 17 U), ``torque`` (Eq 18 M, rotation),
    ``frequency`` (Eq 18 f, flap); a line the case imposes is reported as 0. Also
    ``current_worst_throttle_pct``, ``feasible_fraction``, and the model's predictions without a
    bench line: ``omega_min_rad_s``/``omega_max_rad_s`` (rotation output speed) or
    ``torque_min_nm``/``torque_max_nm`` (flap crank torque).
    """
    rot = rotation_motor() if rotation is None else rotation
    flp = flap_motor() if flap is None else flap
    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, freq, torque = _lines(bench, thr)
    omega_flap = 2.0 * math.pi * freq
    out: dict[str, dict[str, float]] = {}
    cases: dict[str, MotorState] = {
        "rotation_terminal": operate_at_voltage(rot, volt, load_torque_nm=torque, throttle_pct=thr),
        "flap_terminal": operate_at_voltage(flp, volt, omega_rad_s=omega_flap, throttle_pct=thr),
        "rotation_supply": operate(rot, thr, load_torque_nm=torque),
        "flap_supply": operate(flp, thr, omega_rad_s=omega_flap),
    }
    for name, st in cases.items():
        ok = st.feasible
        c = np.where(ok, st.current_a, np.nan)
        dev = np.abs(c / cur - 1.0)
        row: dict[str, float] = {
            "current": _max_dev(c, cur),
            "voltage": _max_dev(np.where(ok, st.voltage_v, np.nan), volt),
            "current_worst_throttle_pct": (
                float(thr[int(np.nanargmax(dev))]) if np.any(ok) else math.nan
            ),
            "feasible_fraction": float(np.mean(ok)),
        }
        if name.startswith("rotation"):
            row["torque"] = _max_dev(np.where(ok, st.torque_nm, np.nan), torque)
            row["omega_min_rad_s"], row["omega_max_rad_s"] = _range(st.omega_rad_s, ok)
        else:
            f_model = np.where(ok, st.omega_rad_s / (2.0 * math.pi), np.nan)
            row["frequency"] = _max_dev(f_model, freq)
            row["torque_min_nm"], row["torque_max_nm"] = _range(st.torque_nm, ok)
        out[name] = row
    return out


def motors_from_config(params: Any) -> dict[str, DCMotor]:
    """The rotation and flap motors from a ``config.DCMotors`` section."""
    common = dict(
        kv_rad_s_per_v=kv_rad_s_per_v(params.kv_rpm_per_v),
        resistance_ohm=params.resistance_ohm,
        no_load_current_a=params.no_load_current_a,
        supply_voltage_v=params.supply_voltage_v,
        source_resistance_ohm=params.source_resistance_ohm,
        duty_offset=params.duty_offset,
        brush_drop_v=params.brush_drop_v,
    )
    return {
        "rotation": rotation_motor(
            **common,
            gear_ratio=params.rotation_gear_ratio,
            gear_efficiency=params.rotation_gear_efficiency,
            friction_torque_nm=params.rotation_friction_torque_nm,
        ),
        "flap": flap_motor(
            **common,
            gear_ratio=params.flap_gear_ratio,
            gear_efficiency=params.flap_gear_efficiency,
            friction_torque_nm=params.flap_friction_torque_nm,
        ),
    }
