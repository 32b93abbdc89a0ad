"""Quasi-steady unsteady forces of a pitching, flapping blade element (issue 13).

Two terms, each behind its own switch (``aero.rotational_circulation``, ``aero.added_mass``;
both off by default, which leaves Eq 16 as it was). Both act **normal to the chord**; with the
chord pitched by phi from x_bl (nose up), a normal force F_n (positive towards the upper
surface, n = (-sin phi, cos phi) in (x_bl, z_bl)) adds ``F_n cos phi`` to the element's dF_z
(up) and ``F_n sin phi`` to its dF_x (along -x_bl, positive resists the rotation), and then
enters the thrust, the torque and the flap power exactly as Eq 16's forces do
(:func:`normal_force_components_scalar`).

Rotational circulation (Sane & Dickinson 2002, their Eq. 3; the quasi-steady 3/4-chord term of
Theodorsen 1935):

    dF_rot = C_rot rho |W| phi_dot c^2 dr,    C_rot = pi (0.75 - x0)

with phi_dot the pitch rate about the pitch axis (positive nose up), |W| the element's
in-section air speed and x0 = ``geometry.pitch_axis_frac`` the pitch axis in chords from the
leading edge. It vanishes at zero pitch rate, changes sign with it, and vanishes for an axis
at 3/4 chord.

Added mass (Sane & Dickinson 2002, Eq. 4; Whitney & Wood 2010, Eq. 2.12; Theodorsen 1935's
non-circulatory lift):

    dF_am = -rho pi c^2 / 4 * a_n dr

a_n the normal acceleration of the element's mid-chord relative to the air, the time
derivative of the mid-chord's normal velocity in the chord frame:

    V_n,mid = -W . n - phi_dot d,   d = (0.5 - x0) c (mid-chord aft of the axis)
    a_n = -W_dot . n + phi_dot (W . c_hat) - phi_ddot d

(c_hat = (cos phi, sin phi) towards the leading edge; W_dot from :func:`inflow_rate_scalar`).
The three parts are the plunge/stroke acceleration, the coupling of pitch rate with the
chordwise flow (Theodorsen's pi rho b^2 U alpha_dot, S&D's r phi_dot alpha_dot cos alpha) and
the pitch acceleration about an axis off mid-chord (S&D's alpha_ddot rho pi c^3 / 16 for
x0 = 1/4). As in those references, the derivative is taken of the components in the
rotating blade frame; the frame's own rotation (centripetal and Coriolis terms of Omega and
beta_dot) is left out. The force is minus the derivative of a periodic quantity times a
constant, so at constant pitch and speed its cycle mean is zero.

References
----------
Sane, S. P. & Dickinson, M. H. (2002). The aerodynamic effects of wing rotation and a revised
quasi-steady model of flapping flight. *J. Exp. Biol.* 205, 1087-1096.
Whitney, J. P. & Wood, R. J. (2010). Aeromechanics of passive rotation in flapping flight.
*J. Fluid Mech.* 660, 197-220.
Theodorsen, T. (1935). General theory of aerodynamic instability and the mechanism of
flutter. NACA Report 496.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.physics.elementwise import apply

__all__ = [
    "added_mass_force",
    "added_mass_force_scalar",
    "added_mass_parts_scalar",
    "inflow_rate_scalar",
    "midchord_normal_acceleration_scalar",
    "normal_force_components_scalar",
    "rotational_coefficient",
    "rotational_force",
    "rotational_force_scalar",
]

FloatArray = NDArray[np.float64]


@njit(cache=True)
def rotational_coefficient(pitch_axis_frac: float) -> float:
    """C_rot = pi (0.75 - x0) [-] for the pitch axis at x0 chords from the leading edge."""
    return math.pi * (0.75 - pitch_axis_frac)


@njit(cache=True)
def rotational_force_scalar(
    w: float, phi_dot: float, chord: float, dr: float, rho: float, c_rot: float
) -> float:
    """dF_rot = C_rot rho |W| phi_dot c^2 dr [N], normal to the chord (positive towards the
    upper surface), for air speed ``w`` = |W| [m/s] and pitch rate ``phi_dot`` [rad/s]."""
    return c_rot * rho * w * phi_dot * chord * chord * dr


@njit(cache=True)
def inflow_rate_scalar(
    r: float,
    omega: float,
    cos_beta: float,
    sin_beta: float,
    beta_dot: float,
    beta_ddot: float,
    v_i: float,
    vx: float,
    vy: float,
    vz: float,
    sin_psi: float,
    cos_psi: float,
) -> tuple[float, float]:
    """(dW_x/dt, dW_z/dt) [m/s^2] of an element, at constant Omega, v_i and hub inflow.

    The time derivative of :func:`hfwr.physics.aero.blade_element.velocity_scalar` (the flapping
    is the only motion that changes W within a cycle)::

        dW_x/dt = Omega r sin(beta) beta_dot
        dW_z/dt = -(V_z - v_i) sin(beta) beta_dot - r beta_ddot
                  - (V_x cos Psi + V_y sin Psi) cos(beta) beta_dot
    """
    in_plane_radial = vx * cos_psi + vy * sin_psi
    w_x_dot = omega * r * sin_beta * beta_dot
    w_z_dot = (
        -(vz - v_i) * sin_beta * beta_dot - r * beta_ddot - in_plane_radial * cos_beta * (beta_dot)
    )
    return w_x_dot, w_z_dot


@njit(cache=True)
def added_mass_parts_scalar(
    w_x: float,
    w_z: float,
    w_x_dot: float,
    w_z_dot: float,
    cos_phi: float,
    sin_phi: float,
    phi_dot: float,
    phi_ddot: float,
    midchord_offset: float,
) -> tuple[float, float]:
    """The mid-chord normal acceleration split in two [m/s^2]: (the plate's own part
    -W_dot . n - phi_ddot d, the coupling phi_dot (W . c_hat)); ``midchord_offset`` d =
    (0.5 - x0) c [m]. Their sum is :func:`midchord_normal_acceleration_scalar`."""
    w_dot_n = -w_x_dot * sin_phi + w_z_dot * cos_phi
    w_c = w_x * cos_phi + w_z * sin_phi
    return -w_dot_n - phi_ddot * midchord_offset, phi_dot * w_c


@njit(cache=True)
def midchord_normal_acceleration_scalar(
    w_x: float,
    w_z: float,
    w_x_dot: float,
    w_z_dot: float,
    cos_phi: float,
    sin_phi: float,
    phi_dot: float,
    phi_ddot: float,
    midchord_offset: float,
) -> float:
    """a_n = -W_dot . n + phi_dot (W . c_hat) - phi_ddot d [m/s^2] of the mid-chord (see the
    module docstring), W [m/s] and W_dot [m/s^2] in blade axes, phi by its cosine and sine."""
    own, coupling = added_mass_parts_scalar(
        w_x, w_z, w_x_dot, w_z_dot, cos_phi, sin_phi, phi_dot, phi_ddot, midchord_offset
    )
    return own + coupling


@njit(cache=True)
def added_mass_force_scalar(a_n: float, chord: float, dr: float, rho: float) -> float:
    """dF_am = -rho pi c^2/4 a_n dr [N], normal to the chord (positive towards the upper
    surface): the air's reaction to the mid-chord's normal acceleration a_n [m/s^2]."""
    return -rho * math.pi * 0.25 * chord * chord * a_n * dr


@njit(cache=True)
def normal_force_components_scalar(
    f_n: float, cos_phi: float, sin_phi: float
) -> tuple[float, float]:
    """(dF_z, dF_x) [N] of a force ``f_n`` normal to the chord: (f_n cos phi, f_n sin phi),
    dF_x along -x_bl as in Eq 16."""
    return f_n * cos_phi, f_n * sin_phi


@njit(cache=True)
def _rotational_loop(w, phi_dot, chord, dr, rho, pitch_axis_frac):
    out = np.empty(w.size)
    c_rot = rotational_coefficient(pitch_axis_frac)
    for i in range(w.size):
        out[i] = rotational_force_scalar(w[i], phi_dot[i], chord[i], dr[i], rho, c_rot)
    return out


@njit(cache=True)
def _added_mass_loop(w_x, w_z, w_x_dot, w_z_dot, phi, phi_dot, phi_ddot, chord, dr, rho, x0):
    out = np.empty(w_x.size)
    for i in range(w_x.size):
        c, s = math.cos(phi[i]), math.sin(phi[i])
        a_n = midchord_normal_acceleration_scalar(
            w_x[i],
            w_z[i],
            w_x_dot[i],
            w_z_dot[i],
            c,
            s,
            phi_dot[i],
            phi_ddot[i],
            (0.5 - x0) * chord[i],
        )
        out[i] = added_mass_force_scalar(a_n, chord[i], dr[i], rho)
    return out


def rotational_force(
    w: ArrayLike,
    phi_dot: ArrayLike,
    chord: ArrayLike,
    dr: ArrayLike,
    rho: float,
    pitch_axis_frac: float,
) -> FloatArray:
    """Rotational force dF_rot [N] per element, normal to the chord (broadcast): air speed
    ``w`` [m/s], pitch rate ``phi_dot`` [rad/s], ``chord``, ``dr`` [m], ``rho`` [kg/m^3] and
    the pitch axis at ``pitch_axis_frac`` chords (Sane & Dickinson 2002)."""
    inputs = (w, phi_dot, chord, dr)
    return apply(_rotational_loop, inputs, (float(rho), float(pitch_axis_frac)))[0]


def added_mass_force(
    w_x: ArrayLike,
    w_z: ArrayLike,
    w_x_dot: ArrayLike,
    w_z_dot: ArrayLike,
    phi: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    chord: ArrayLike,
    dr: ArrayLike,
    rho: float,
    pitch_axis_frac: float,
) -> FloatArray:
    """Added-mass force dF_am [N] per element, normal to the chord (broadcast): W [m/s] and
    its rate [m/s^2] in blade axes, pitch phi [rad], its rate [rad/s] and acceleration
    [rad/s^2], ``chord``, ``dr`` [m], ``rho`` [kg/m^3], pitch axis at ``pitch_axis_frac``."""
    inputs = (w_x, w_z, w_x_dot, w_z_dot, phi, phi_dot, phi_ddot, chord, dr)
    return apply(_added_mass_loop, inputs, (float(rho), float(pitch_axis_frac)))[0]
