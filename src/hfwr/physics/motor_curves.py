"""Characteristic points of the DC motor (:mod:`hfwr.physics.motor`) at a throttle, and its
operating point on a load law.

Stall torque [N m], free-running speed [rad/s] and best efficiency (its current [A] and value
[-]) follow in closed form from the torque-speed line
(:func:`hfwr.physics.motor.torque_speed_line`); :func:`operate_on_load_law` finds where that
line meets a load torque Q(omega) [N m]. The model's own operating points use
:func:`hfwr.physics.motor.operate`; these serve the motor's analysis, its documentation
(docs/motor.md) and its tests.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise

from hfwr.errors import InputError
from hfwr.physics.motor import DCMotor, MotorState, _indices, duty, operate, torque_speed_line

__all__ = [
    "max_efficiency",
    "max_efficiency_current",
    "no_load_speed",
    "operate_on_load_law",
    "stall_torque",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
StrArray = NDArray[np.str_]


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
    thr = np.asarray(throttle_pct, dtype=float)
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
    running = operate(motor, thr, omega_rad_s=omega)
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
