"""Power model of the two 8520 motors and the hybrid split, Eqs 17-22.

Throttle ``thr`` is the ESC PWM duty in percent, as in the paper. All functions broadcast over
arrays. The quadratic of Eqs 20-22 is derived here from the configured Eq 17 coefficients; for the
paper's prototype they agree with the printed A, B, C within 0.07 % (A and C to 3 significant
figures; B = 0.030045 against the printed 0.03006).

References
----------
Eq 17: I = a_I Thr + b_I, U = a_U Thr + b_U, P = I U (one motor).
Eq 18: f = a_f Thr_flap + b_f, M = a_M Thr_rot + b_M.
Eq 19: Thr_flap = theta Thr_input, Thr_rot = (1 - theta) Thr_input.
Eqs 20-22: A Thr_input^2 + B Thr_input + C = 0, the larger root.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Motors
from hfwr.errors import InputError
from hfwr.status import Status, first_failure, reasons, where_failed

__all__ = [
    "PowerSplit",
    "check_power",
    "check_ratio",
    "flapping_frequency",
    "idle_power",
    "motor_current",
    "motor_power",
    "motor_throttle_for_power",
    "motor_voltage",
    "power_coefficients",
    "rotor_torque",
    "split_power",
    "split_throttle",
    "throttle_for_power",
    "total_power",
]

FloatArray = NDArray[np.float64]


def motor_current(thr: ArrayLike, motors: Motors) -> FloatArray:
    """Motor current I [A] at throttle ``thr`` [%] (Eq 17)."""
    return motors.current_slope_a_per_pct * np.asarray(thr, float) + motors.current_offset_a


def motor_voltage(thr: ArrayLike, motors: Motors) -> FloatArray:
    """Motor voltage U [V] at throttle ``thr`` [%] (Eq 17)."""
    return motors.voltage_slope_v_per_pct * np.asarray(thr, float) + motors.voltage_offset_v


def motor_power(thr: ArrayLike, motors: Motors) -> FloatArray:
    """Electrical power P = I U [W] of one motor at throttle ``thr`` [%] (Eq 17)."""
    return motor_current(thr, motors) * motor_voltage(thr, motors)


def split_throttle(thr_input: ArrayLike, ratio: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Throttles (Thr_flap, Thr_rot) [%] of the two motors for the hybrid ratio (Eq 19)."""
    thr = np.asarray(thr_input, float)
    r = np.asarray(ratio, float)
    return thr * r, thr * (1.0 - r)


def power_coefficients(
    ratio: ArrayLike, motors: Motors
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Coefficients (A, B, C0) of Eq 21 derived from Eq 17, with C = C0 - P_total.

    With P(x) = (a_I x + b_I)(a_U x + b_U) for each motor and Eq 19's split,
    P_total = a_I a_U (theta^2 + (1 - theta)^2) Thr^2 + (a_I b_U + a_U b_I) Thr + 2 b_I b_U,
    so A = a_I a_U (1 + 2 theta^2 - 2 theta), B = a_I b_U + a_U b_I, C0 = 2 b_I b_U [W].
    """
    r = np.asarray(ratio, float)
    a_i, b_i = motors.current_slope_a_per_pct, motors.current_offset_a
    a_u, b_u = motors.voltage_slope_v_per_pct, motors.voltage_offset_v
    a = a_i * a_u * (1.0 + 2.0 * r**2 - 2.0 * r)
    b = np.full_like(a, a_i * b_u + a_u * b_i)
    c0 = np.full_like(a, 2.0 * b_i * b_u)
    return a, b, c0


def idle_power(motors: Motors) -> float:
    """Power both motors draw at zero throttle, 2 b_I b_U [W] (the C0 of Eq 21)."""
    return 2.0 * motors.current_offset_a * motors.voltage_offset_v


def total_power(thr_input: ArrayLike, ratio: ArrayLike, motors: Motors) -> FloatArray:
    """P_total = P_flap + P_rot [W] at input throttle ``thr_input`` [%] (Eqs 17, 19)."""
    thr_flap, thr_rot = split_throttle(thr_input, ratio)
    return motor_power(thr_flap, motors) + motor_power(thr_rot, motors)


def throttle_for_power(power_w: ArrayLike, ratio: ArrayLike, motors: Motors) -> FloatArray:
    """Input throttle Thr_input [%] that draws ``power_w`` [W] at hybrid ratio ``ratio`` (Eq 22).

    The larger root of Eq 20, written in the cancellation-free form 2|C| / (B + sqrt(B^2 - 4AC)).
    Raises InputError for a power below the idle draw of both motors or a ratio outside [0, 1].
    """
    p = np.asarray(power_w, float)
    r = np.asarray(ratio, float)
    check_ratio(r)
    check_power(p, motors)
    a, b, c0 = power_coefficients(r, motors)
    return _larger_root(a, b, c0 - p)


def _larger_root(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Larger root of a x^2 + b x + c = 0 for a, b > 0 >= c, cancellation-free (Eq 22)."""
    return np.asarray(-2.0 * c / (b + np.sqrt(b**2 - 4.0 * a * c)), float)


def motor_throttle_for_power(power_w: ArrayLike, motors: Motors) -> FloatArray:
    """Throttle [%] at which ONE motor draws ``power_w`` [W] (Eq 17 inverted).

    ``power_w`` must be at least that motor's idle draw b_I b_U.
    """
    p = np.asarray(power_w, float)
    a_i, b_i = motors.current_slope_a_per_pct, motors.current_offset_a
    a_u, b_u = motors.voltage_slope_v_per_pct, motors.voltage_offset_v
    return _larger_root(
        np.full_like(p, a_i * a_u), np.full_like(p, a_i * b_u + a_u * b_i), b_i * b_u - p
    )


def flapping_frequency(thr_flap: ArrayLike, motors: Motors) -> FloatArray:
    """Flapping frequency f [Hz] at flap-motor throttle [%] (Eq 18); 0 when the motor is off."""
    thr = np.asarray(thr_flap, float)
    f = motors.frequency_slope_hz_per_pct * thr + motors.frequency_offset_hz
    return np.where(thr > 0.0, f, 0.0)


def rotor_torque(thr_rot: ArrayLike, motors: Motors) -> FloatArray:
    """Rotation-motor torque M [N m] at throttle [%] from the Eq 18 fit; 0 when the motor is off.

    At Thr_rot = 0 (ratio 1) the motor is not driven and the rotor turns passively, so the fit's
    offset M(0) = b_M is not applied there.
    """
    thr = np.asarray(thr_rot, float)
    m = motors.torque_slope_nm_per_pct * thr + motors.torque_offset_nm
    return np.where(thr > 0.0, m, 0.0)


def check_ratio(ratio: ArrayLike) -> None:
    """Raise InputError unless every hybrid ratio is finite and in [0, 1]."""
    r = np.asarray(ratio, float)
    bad = ~np.isfinite(r) | (r < 0.0) | (r > 1.0)
    if np.any(bad):
        raise InputError(f"ratio = {r[bad].flat[0]:g}: the hybrid ratio must be in [0, 1]")


def check_power(power_w: ArrayLike, motors: Motors) -> None:
    """Raise InputError unless every total power is finite and above the idle draw."""
    p = np.asarray(power_w, float)
    p_idle = idle_power(motors)
    bad = ~np.isfinite(p) | (p <= p_idle)
    if np.any(bad):
        raise InputError(
            f"power = {p[bad].flat[0]:g} W: the total power must exceed {p_idle:.4g} W, what "
            "both motors draw at zero throttle (Eq 17)"
        )


@dataclass(frozen=True)
class PowerSplit:
    """Throttles and motor outputs for (P_total, ratio), arrays of one shape (Eqs 17-22).

    ``status`` is a :class:`hfwr.status.Status` per point (a throttle outside
    [throttle_min_pct, throttle_max_pct] %, the range the split was checked against).
    """

    power_w: FloatArray
    ratio: FloatArray
    throttle_input: FloatArray
    throttle_flap: FloatArray
    throttle_rot: FloatArray
    frequency_hz: FloatArray
    torque_nm: FloatArray
    power_flap_w: FloatArray
    power_rot_w: FloatArray
    status: NDArray[np.int8]
    throttle_min_pct: float
    throttle_max_pct: float

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """Both throttles inside their range."""
        return np.asarray(self.status == Status.OK)

    @property
    def reason(self) -> NDArray[np.str_]:
        """Why a point is infeasible (``""`` if feasible)."""
        return reasons(
            self.status,
            throttle_flap=self.throttle_flap,
            throttle_rot=self.throttle_rot,
            throttle_min=self.throttle_min_pct,
            throttle_max=self.throttle_max_pct,
        )


def split_power(power_w: ArrayLike, ratio: ArrayLike, motors: Motors) -> PowerSplit:
    """Solve Eqs 19-22 and evaluate Eqs 17-18 for each (P_total, ratio), broadcast together.

    A motor throttle outside [throttle_min_pct, throttle_max_pct] makes the point infeasible
    (its status); the values are reported as computed, never clamped.
    """
    p, r = np.broadcast_arrays(np.asarray(power_w, float), np.asarray(ratio, float))
    thr = throttle_for_power(p, r, motors)
    thr_flap, thr_rot = split_throttle(thr, r)
    lo, hi = motors.throttle_min_pct, motors.throttle_max_pct
    checks = []
    for t, high, low in (
        (thr_flap, Status.FLAP_THROTTLE_HIGH, Status.FLAP_THROTTLE_LOW),
        (thr_rot, Status.ROTATION_THROTTLE_HIGH, Status.ROTATION_THROTTLE_LOW),
    ):
        checks += [
            where_failed(t > hi * (1 + 1e-12), high),
            where_failed((t < lo) & (t > 0.0), low),
        ]
    return PowerSplit(
        power_w=p.copy(),
        ratio=r.copy(),
        throttle_input=thr,
        throttle_flap=thr_flap,
        throttle_rot=thr_rot,
        frequency_hz=flapping_frequency(thr_flap, motors),
        torque_nm=rotor_torque(thr_rot, motors),
        power_flap_w=motor_power(thr_flap, motors),
        power_rot_w=motor_power(thr_rot, motors),
        status=first_failure(*checks),
        throttle_min_pct=float(lo),
        throttle_max_pct=float(hi),
    )
