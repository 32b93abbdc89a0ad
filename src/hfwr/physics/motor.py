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

The parameters (:class:`DCMotor`, the 8520's constants) and the rotation and flap presets are
in :mod:`hfwr.physics.motor_parameters`, re-exported here. Characteristic points (stall torque,
free-running speed, best efficiency) and the operating point on a load law are in
:mod:`hfwr.physics.motor_curves`. The calibration to the paper's bench (Eqs 17-18) and what it
can and cannot identify is in :mod:`hfwr.calibrate.paper_bench`
(:func:`~hfwr.calibrate.paper_bench.fit_to_bench`,
:func:`~hfwr.calibrate.paper_bench.bench_comparison`) and ``docs/motor.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.errors import InputError
from hfwr.physics.motor_parameters import (
    BRUSH_DROP_FIT_V,
    DUTY_OFFSET_FIT,
    FLAP_FRICTION_NM,
    FLAP_GEAR_EFFICIENCY,
    FLAP_GEAR_RATIO,
    I0_8520_A,
    KV_8520_RPM_PER_V,
    R_8520_OHM,
    R_FIT_OHM,
    ROTATION_FRICTION_NM,
    ROTATION_GEAR_EFFICIENCY,
    ROTATION_GEAR_RATIO,
    RPM_PER_RAD_S,
    SOURCE_FIT_OHM,
    SOURCE_OHM,
    SUPPLY_V,
    DCMotor,
    flap_motor,
    kv_rad_s_per_v,
    rotation_motor,
)

__all__ = [
    "BRUSH_DROP_FIT_V",
    "DUTY_OFFSET_FIT",
    "FLAP_FRICTION_NM",
    "FLAP_GEAR_EFFICIENCY",
    "FLAP_GEAR_RATIO",
    "I0_8520_A",
    "JSON_KEYS",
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
    "MotorState",
    "duty",
    "flap_motor",
    "kv_rad_s_per_v",
    "motors_from_config",
    "operate",
    "operate_at_voltage",
    "rotation_motor",
    "stall_current",
    "state_as_dict",
    "torque_speed_line",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
StrArray = NDArray[np.str_]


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


# ---------------------------------------------------------------------------------------------
# Solvers
# ---------------------------------------------------------------------------------------------


def _at_torque(
    motor: DCMotor,
    q_given: FloatArray,
    drive_v: FloatArray,
    source_r: float,
    reason: NDArray[Any],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, BoolArray, BoolArray]:
    """(I, E, Q, omega, invalid, stalled) at a given output load torque Q [N m].

    ``I = I0 + Kv (Q + Q_f) / (N eta)``; a negative E means the motor stands (the stall state,
    unless the load is within the standstill torque). Sets ``reason`` where not feasible.
    """
    kv, n, i0 = motor.kv_rad_s_per_v, motor.gear_ratio, motor.no_load_current_a
    qf, k = motor.friction_torque_nm, motor._amps_per_nm
    r_t = motor.resistance_ohm + source_r
    i_stall = _stall_current(motor, drive_v, source_r)
    q_stall = (i_stall - i0) / k - qf
    q = q_given.copy()
    invalid = q < 0
    current = i0 + k * (q + qf)
    emf = drive_v - motor.brush_drop_v - current * r_t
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
            f"negative load torque {q_given[idx]:.6g} N m: the load would drive the motor "
            "(no regeneration in this model)"
        )
    return current, emf, q, omega, invalid, stalled


def _at_speed(
    motor: DCMotor,
    omega_given: FloatArray,
    drive_v: FloatArray,
    source_r: float,
    reason: NDArray[Any],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, BoolArray]:
    """(I, E, Q, omega, invalid) at a given output speed omega [rad/s].

    ``I = (V - V_b - omega N / Kv) / (R + R_s)``, no current in the brush's dead band; a speed
    below 0 or above the free-running speed is invalid. Sets ``reason`` where not feasible.
    """
    kv, n, i0 = motor.kv_rad_s_per_v, motor.gear_ratio, motor.no_load_current_a
    qf, k, v_b = motor.friction_torque_nm, motor._amps_per_nm, motor.brush_drop_v
    r_t = motor.resistance_ohm + source_r
    drive_eff = drive_v - v_b  # what drives I (R + R_s) + E while current flows
    q_stall = (_stall_current(motor, drive_v, source_r) - i0) / k - qf
    omega = omega_given.copy()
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
    omega_free = (drive_eff - motor.free_current_a * r_t) * kv / n
    for idx in _indices(negative):
        reason[idx] = f"negative speed {omega[idx]:.6g} rad/s (the motor runs one way)"
    for idx in _indices(over):
        reason[idx] = (
            f"overspeed: {omega[idx]:.6g} rad/s exceeds the free-running speed "
            f"{omega_free[idx]:.6g} rad/s: the load would drive the motor "
            "(no regeneration in this model)"
        )
    return current, emf, q, omega, negative | over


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
    n, i0, kv = motor.gear_ratio, motor.no_load_current_a, motor.kv_rad_s_per_v
    eta, qf = motor.gear_efficiency, motor.friction_torque_nm
    given = np.asarray(load_torque_nm if omega_rad_s is None else omega_rad_s, dtype=float)
    if not np.all(np.isfinite(given)):
        name = "load_torque_nm" if omega_rad_s is None else "omega_rad_s"
        raise InputError(f"{name} must be finite")
    throttle, pwm_duty, drive_v, given = np.broadcast_arrays(throttle, pwm_duty, drive_v, given)
    reason = np.full(given.shape, "", dtype=object)
    if omega_rad_s is None:
        current, emf, q, omega, invalid, stalled = _at_torque(
            motor, given, drive_v, source_r, reason
        )
    else:
        current, emf, q, omega, invalid = _at_speed(motor, given, drive_v, source_r, reason)
        stalled = np.zeros(given.shape, dtype=bool)
    nan = np.where(invalid, np.nan, 1.0)
    current, emf, q, omega = current * nan, emf * nan, q * nan, omega * nan
    p_elec = drive_v * current
    p_shaft = q * omega
    friction = qf * omega
    with np.errstate(divide="ignore", invalid="ignore"):
        efficiency = np.where(p_elec > 0, p_shaft / p_elec, 0.0) * nan
    return MotorState(
        throttle=throttle.astype(float),
        duty=pwm_duty.astype(float),
        current_a=current,
        voltage_v=drive_v - current * source_r,
        omega_rad_s=omega,
        torque_nm=q,
        motor_omega_rad_s=omega * n,
        motor_torque_nm=(current - i0) / kv,
        back_emf_v=emf,
        power_electrical_w=p_elec,
        power_shaft_w=p_shaft,
        efficiency=efficiency,
        loss_copper_w=current**2 * (motor.resistance_ohm + source_r),
        loss_source_w=current**2 * source_r,
        loss_brush_w=motor.brush_drop_v * current,
        loss_no_load_w=i0 * emf,
        # = (I - I0) E - Q omega
        loss_gear_w=(q + qf) * omega * (1.0 / eta - 1.0) + friction,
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
