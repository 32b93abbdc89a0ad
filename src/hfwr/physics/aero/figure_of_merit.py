"""Figure of merit of a hovering rotor (issue 13).

    FM = P_ideal / P_shaft,   P_ideal = T^1.5 / sqrt(2 rho A),   A = pi (e + span)^2

P_ideal is the induced power of an actuator disc of area A carrying thrust T in uniform
momentum theory (Leishman 2006, Sec. 2.8), the same disc and the same momentum balance as the
model's induced velocity (``readings.inflow = "momentum"``: T = 2 rho A v_i^2, so
P_ideal = T v_i). With no profile drag a blade-element rotor under that inflow needs exactly
T v_i of shaft power, so FM = 1 (:func:`ideal_power` is the check); real micro rotors reach
0.4-0.65 (Bohorquez, Pines & Samuel 2010).

References
----------
Leishman, J. G. (2006). *Principles of Helicopter Aerodynamics*, 2nd ed., Sec. 2.8.
Bohorquez, F., Pines, D. & Samuel, P. D. (2010). Small rotor design optimization using blade
element momentum theory and hover tests. *J. Aircraft* 47(1), 268-283.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["figure_of_merit", "ideal_power"]

FloatArray = NDArray[np.float64]


def ideal_power(thrust_n: ArrayLike, rho: float, disc_area_m2: float) -> FloatArray:
    """Ideal induced power T^1.5 / sqrt(2 rho A) [W] of thrust ``thrust_n`` [N] (NaN where
    T < 0: a disc pushing air upwards has no hover figure of merit)."""
    t = np.asarray(thrust_n, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.where(
            t >= 0.0, np.power(np.abs(t), 1.5) / np.sqrt(2.0 * rho * disc_area_m2), np.nan
        )


def figure_of_merit(
    thrust_n: ArrayLike, shaft_power_w: ArrayLike, rho: float, disc_area_m2: float
) -> FloatArray:
    """FM = T^1.5 / sqrt(2 rho A) / P_shaft [-] (broadcast), with thrust [N], the mechanical
    power the drives put into the rotor [W], air density [kg/m^3] and disc area [m^2].

    Where T < 0 (the disc pushes air upwards: no hover merit) FM is negative,
    -|T|^1.5 / sqrt(2 rho A) / P_shaft, continuous through T = 0, so a feasible point of the
    model always has a finite FM; 0 where T = 0, whatever the power (a wing without chord or
    stroke takes no power either); NaN where T != 0 and P_shaft <= 0. For the model's points,
    P_shaft = ``power_rot_aero_w + power_flap_drive_w`` (rotation shaft against the air, plus
    the flap drive's load; friction is not aerodynamic) and A = ``Blade.disc_area``.
    """
    p = np.asarray(shaft_power_w, dtype=np.float64)
    t = np.asarray(thrust_n, dtype=np.float64)
    ideal = np.sign(t) * ideal_power(np.abs(t), rho, disc_area_m2)
    with np.errstate(divide="ignore", invalid="ignore"):
        fm = np.where(p > 0.0, ideal / np.where(p > 0.0, p, 1.0), np.nan)
    return np.where(t == 0.0, 0.0, fm)
