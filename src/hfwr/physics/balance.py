"""The balances that close the rotor model, as residual functions over arrays of points.

Each balance is written once here; the solvers (:mod:`hfwr.solvers`) drive them to zero and
:mod:`hfwr.equilibrium` composes the two (docs/model.md, "Rotation speed", "Induced velocity").

- Rotor torque balance: the rotation motor's net torque at Omega minus the cycle-mean
  aerodynamic torque, ``min(M - slope Omega, P_limit / Omega) - Q_f - Q_aero`` [N m].
- Momentum inflow (uniform momentum theory): ``T - 2 rho A v_i |v_i|`` [N].
- Crank balance of a load-driven flap motor: its torque at the crank minus the mean load
  torque, ``T0 - slope 2 pi f - P_drive / (2 pi f)`` [N m] (the crank turns once per cycle).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "available_torque",
    "available_torque_slope",
    "crank_residual",
    "crank_residual_tangents",
    "momentum_constant",
    "momentum_residual",
    "momentum_residual_slope",
    "momentum_velocity",
    "torque_residual",
]

FloatArray = NDArray[np.float64]


def available_torque(
    torque_nm: ArrayLike,
    slope_nm_s: ArrayLike,
    power_limit_w: ArrayLike,
    omega: ArrayLike,
    friction_nm: float,
) -> FloatArray:
    """Net driving torque [N m]: min(M - slope Omega, P_limit / Omega) less bearing friction.

    ``torque_nm`` is the motor's torque at rest M [N m] (<= 0: motor off), ``slope_nm_s`` the
    fall of its torque with speed [N m s/rad], ``power_limit_w`` its shaft-power limit [W].
    Eq 18 fit: slope 0, P_limit = eta P_rot (the energy cap, Eq 17). DC model: the linear
    torque-speed line through the gear, P_limit = inf (the model conserves energy itself); the
    torque never goes negative (no regeneration) and is 0 with the motor off.
    """
    om = np.asarray(omega, float)
    m = np.asarray(torque_nm)
    cap = np.divide(power_limit_w, om, out=np.full_like(om, np.inf), where=om > 0)
    line = np.where(m > 0, np.maximum(m - np.asarray(slope_nm_s) * om, 0.0), 0.0)
    return np.asarray(np.minimum(line, cap) - friction_nm)


def available_torque_slope(
    torque_nm: ArrayLike,
    slope_nm_s: ArrayLike,
    power_limit_w: ArrayLike,
    omega: ArrayLike,
) -> FloatArray:
    """d/dOmega of :func:`available_torque` [N m s/rad], on the branch its value takes: -slope
    on the torque line, -P_limit / Omega^2 on the power cap (where the cap is strictly below
    the line), 0 with the motor off or the line clipped at zero (one-sided at the switches)."""
    om = np.asarray(omega, float)
    m = np.asarray(torque_nm)
    s = np.asarray(slope_nm_s)
    p = np.asarray(power_limit_w)
    cap = np.divide(p, om, out=np.full_like(om, np.inf), where=om > 0)
    raw = m - s * om
    line = np.where(m > 0, np.maximum(raw, 0.0), 0.0)
    d_line = np.where((m > 0) & (raw > 0.0), -s, 0.0)
    d_cap = -np.divide(p, np.square(om), out=np.zeros_like(om), where=(om > 0) & np.isfinite(cap))
    return np.asarray(np.where(cap < line, d_cap, d_line))


def torque_residual(
    torque_nm: ArrayLike,
    slope_nm_s: ArrayLike,
    power_limit_w: ArrayLike,
    omega: ArrayLike,
    friction_nm: float,
    aero_torque_nm: ArrayLike,
) -> FloatArray:
    """Rotor torque balance h = M_avail(Omega) - Q_aero [N m] (see :func:`available_torque`);
    positive where the motor accelerates the rotor."""
    avail = available_torque(torque_nm, slope_nm_s, power_limit_w, omega, friction_nm)
    return np.asarray(avail - np.asarray(aero_torque_nm))


def momentum_constant(air_density_kg_m3: float, disc_area_m2: float) -> float:
    """The factor 2 rho A [kg/m] of uniform momentum theory, T = 2 rho A v_i |v_i|."""
    return 2.0 * air_density_kg_m3 * disc_area_m2


def momentum_residual(thrust_n: ArrayLike, v_i: ArrayLike, k_mom: float) -> FloatArray:
    """Momentum balance T - 2 rho A v_i |v_i| [N], ``k_mom`` = 2 rho A [kg/m]."""
    v = np.asarray(v_i)
    return np.asarray(np.asarray(thrust_n) - k_mom * v * np.abs(v))


def momentum_residual_slope(v_i: ArrayLike, k_mom: float) -> FloatArray:
    """d/dv_i of :func:`momentum_residual` at fixed thrust, -2 rho A |v_i| [kg/s] (``k_mom`` =
    2 rho A [kg/m])."""
    return np.asarray(-2.0 * k_mom * np.abs(np.asarray(v_i, float)))


def momentum_velocity(thrust_n: ArrayLike, k_mom: float) -> FloatArray:
    """The induced velocity [m/s] that balances a given thrust T [N]: sign(T) sqrt(|T| / k_mom);
    negative thrust gives an upward (negative) v_i."""
    t = np.asarray(thrust_n)
    return np.asarray(np.sign(t) * np.sqrt(np.abs(t) / k_mom))


def crank_residual(
    torque_nm: ArrayLike, slope_nm_s: ArrayLike, f_hz: ArrayLike, drive_power_w: ArrayLike
) -> FloatArray:
    """Crank balance of the flap motor T0 - slope 2 pi f - P_drive / (2 pi f) [N m].

    ``torque_nm`` T0 [N m] and ``slope_nm_s`` [N m s/rad] are the flap motor's torque line at the
    crank, ``f_hz`` the flapping frequency (> 0), ``drive_power_w`` the cycle-mean power the
    flap drive delivers [W] (P_drive / omega_c is the mean load torque).
    """
    w = 2.0 * np.pi * np.asarray(f_hz)
    p = np.asarray(drive_power_w)
    return np.asarray(np.asarray(torque_nm) - np.asarray(slope_nm_s) * w - p / w)


def crank_residual_tangents(
    slope_nm_s: ArrayLike,
    f_hz: ArrayLike,
    drive_power_w: ArrayLike,
    d_drive_power_w: FloatArray,
) -> FloatArray:
    """Derivatives (3, n) of :func:`crank_residual` in (Omega, v_i, f) from those of the drive
    power ``d_drive_power_w`` (3, n) [W per unit of each]: -(dP_drive)/(2 pi f), and in f also
    -2 pi slope + P_drive / (2 pi f^2)."""
    w = 2.0 * np.pi * np.asarray(f_hz, float)
    p = np.asarray(drive_power_w)
    d = -np.asarray(d_drive_power_w) / w
    d[2] += -2.0 * np.pi * np.asarray(slope_nm_s) + 2.0 * np.pi * p / np.square(w)
    return np.asarray(d)
