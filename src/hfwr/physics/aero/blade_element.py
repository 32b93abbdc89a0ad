"""Blade-element aerodynamics of one wing, Eqs 1-2 and 13-16.

Frames (docs/model.md, "Eqs 13-14"): hub axes X, Y horizontal and Z up; the wing at azimuth
Psi, flapped up by beta about the tangential axis. Blade axes: x_bl tangential, pointing the
way the wing rotates (leading edge), y_bl along the span, z_bl normal to the wing (up at
beta = 0). ``W`` is the velocity of the air relative to the blade element, in blade axes:
an element at span position r (from the flap hinge, hinge offset e from the axis) moves with
Omega (e + r cos beta) along x_bl and r beta_dot along z_bl.

Arrays broadcast with batch dimensions first: ``(..., n_elements, n_time)``.

Each equation is written once, as a scalar function compiled by numba (``*_scalar``). The array
functions apply it elementwise (:func:`hfwr.physics.elementwise.apply`); the fused cycle kernel
(:mod:`hfwr.physics.aero.kernel`) calls the same scalar functions per element and time sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Geometry
from hfwr.physics.elementwise import apply
from hfwr.physics.trig import atan2_scalar

__all__ = [
    "Blade",
    "discretise",
    "effective_aoa",
    "effective_aoa_scalar",
    "element_forces",
    "element_forces_scalar",
    "force_coefficients",
    "force_coefficients_scalar",
    "inflow_angle",
    "inflow_angle_scalar",
    "inflow_direction_scalar",
    "inflow_velocity",
    "velocity_scalar",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Blade:
    """A wing cut into elements: centres ``r`` [m] from the flap hinge, widths ``dr`` [m],
    ``chord`` [m] at each centre; ``hinge_offset`` [m] from the rotation axis."""

    r: FloatArray
    dr: FloatArray
    chord: FloatArray
    hinge_offset: float
    n_wings: int
    span: float
    flap_inertia_kg_m2: float = 0.0  # I_beta = sum m_e r_e^2, one wing about its flap hinge
    flap_first_moment_kg_m: float = 0.0  # S_beta = sum m_e r_e

    @property
    def disc_area(self) -> float:
        """Rotor disc area pi (e + span)^2 [m^2] used by momentum theory."""
        return float(np.pi * (self.hinge_offset + self.span) ** 2)


def discretise(geometry: Geometry) -> Blade:
    """Equal-width elements over the span, evaluated at their centres (midpoint rule)."""
    n = geometry.n_elements
    edges = np.linspace(0.0, geometry.span_m, n + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    dr = np.diff(edges)
    if geometry.chord_table is None:
        chord = np.full(n, geometry.chord_m)
    else:
        t = geometry.chord_table
        chord = np.interp(r / geometry.span_m, t.r_frac, t.chord_m)
    area = chord * dr
    total = float(np.sum(area))
    # the wing's mass spread uniformly over its planform (element masses m_e)
    m_e = geometry.wing_mass_kg * (area / total if total > 0 else dr / geometry.span_m)
    return Blade(
        r=r,
        dr=dr,
        chord=chord,
        hinge_offset=geometry.hinge_offset_m,
        n_wings=geometry.n_wings,
        span=geometry.span_m,
        flap_inertia_kg_m2=float(np.sum(m_e * r * r)),
        flap_first_moment_kg_m=float(np.sum(m_e * r)),
    )


@njit(cache=True)
def velocity_scalar(
    r: float,
    hinge_offset: float,
    omega: float,
    cos_beta: float,
    sin_beta: float,
    beta_dot: float,
    v_i: float,
    vx: float,
    vy: float,
    vz: float,
    sin_psi: float,
    cos_psi: float,
) -> tuple[float, float, float]:
    """(W_x, W_y, W_z) [m/s] of one element (Eqs 13-14, corrected; see :func:`inflow_velocity`),
    with beta and the azimuth Psi given by their cosines and sines."""
    radius = hinge_offset + r * cos_beta
    in_plane_radial = vx * cos_psi + vy * sin_psi
    normal_inflow = vz - v_i
    w_x = -omega * radius - vx * sin_psi + vy * cos_psi
    w_y = in_plane_radial * cos_beta + normal_inflow * sin_beta
    w_z = normal_inflow * cos_beta - r * beta_dot - in_plane_radial * sin_beta
    return w_x, w_y, w_z


@njit(cache=True)
def inflow_angle_scalar(w_x: float, w_z: float) -> float:
    """Inflow angle beta* [rad] (Eq 1) of one element: atan2(-W_z, -W_x) (the inlined
    polynomial of :func:`hfwr.physics.trig.atan2_scalar`)."""
    # 0.0 - x (not -x) so that still air (W = +-0) gives beta* = 0, not atan2(-0, -0) = -pi
    return atan2_scalar(0.0 - w_z, 0.0 - w_x)


@njit(cache=True)
def effective_aoa_scalar(phi: float, beta_star: float) -> float:
    """Effective angle of attack alpha* = phi - beta* [rad] (Eq 2)."""
    return phi - beta_star


@njit(cache=True)
def inflow_direction_scalar(w_x: float, w_z: float) -> tuple[float, float]:
    """(cos beta*, sin beta*) [-] of the inflow angle of Eq 1 without evaluating it:
    (-W_x, -W_z) / |W|, and (1, 0) in still air (beta* = 0)."""
    w = math.sqrt(w_x * w_x + w_z * w_z)
    if w == 0.0:
        return 1.0, 0.0
    return -w_x / w, -w_z / w


@njit(cache=True)
def force_coefficients_scalar(
    cl: float, cd: float, cos_beta_star: float, sin_beta_star: float
) -> tuple[float, float]:
    """(C_z, C_x) [-] of one element (Eq 15; see :func:`force_coefficients`), with beta*
    given by its cosine and sine."""
    c, s = cos_beta_star, sin_beta_star
    return cl * c - cd * s, cd * c + cl * s


@njit(cache=True)
def element_forces_scalar(
    c_z: float, c_x: float, w_x: float, w_z: float, rho: float, chord: float, dr: float
) -> tuple[float, float]:
    """(dF_z, dF_x) [N] of one element (Eq 16; see :func:`element_forces`)."""
    q_area = 0.5 * rho * (w_x * w_x + w_z * w_z) * chord * dr
    return q_area * c_z, q_area * c_x


@njit(cache=True)
def _velocity_loop(r, e, omega, beta, beta_dot, v_i, psi, vx, vy, vz):
    w = np.empty((3, r.size))
    for i in range(r.size):
        b, p = beta[i], psi[i]
        w[0, i], w[1, i], w[2, i] = velocity_scalar(
            r[i],
            e[i],
            omega[i],
            math.cos(b),
            math.sin(b),
            beta_dot[i],
            v_i[i],
            vx,
            vy,
            vz,
            math.sin(p),
            math.cos(p),
        )
    return w[0], w[1], w[2]


@njit(cache=True)
def _inflow_angle_loop(w_x, w_z):
    out = np.empty(w_x.size)
    for i in range(w_x.size):
        out[i] = inflow_angle_scalar(w_x[i], w_z[i])
    return out


@njit(cache=True)
def _effective_aoa_loop(phi, beta_star):
    out = np.empty(phi.size)
    for i in range(phi.size):
        out[i] = effective_aoa_scalar(phi[i], beta_star[i])
    return out


@njit(cache=True)
def _force_coefficients_loop(cl, cd, beta_star):
    out = np.empty((2, cl.size))
    for i in range(cl.size):
        c, s = math.cos(beta_star[i]), math.sin(beta_star[i])
        out[0, i], out[1, i] = force_coefficients_scalar(cl[i], cd[i], c, s)
    return out[0], out[1]


@njit(cache=True)
def _element_forces_loop(c_z, c_x, w_x, w_z, chord, dr, rho):
    out = np.empty((2, c_z.size))
    for i in range(c_z.size):
        out[0, i], out[1, i] = element_forces_scalar(
            c_z[i], c_x[i], w_x[i], w_z[i], rho, chord[i], dr[i]
        )
    return out[0], out[1]


def inflow_velocity(
    r: ArrayLike,
    hinge_offset: ArrayLike,
    omega: ArrayLike,
    beta: ArrayLike,
    beta_dot: ArrayLike,
    v_i: ArrayLike,
    hub_inflow: tuple[float, float, float] = (0.0, 0.0, 0.0),
    psi: ArrayLike = 0.0,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Air velocity relative to the element, (W_x, W_y, W_z) [m/s] (Eqs 13-14, corrected).

    W_x = -Omega (e + r cos beta) - V_x sin Psi + V_y cos Psi
    W_y = (V_x cos Psi + V_y sin Psi) cos beta + (V_z - v_i) sin beta
    W_z = (V_z - v_i) cos beta - r beta_dot - (V_x cos Psi + V_y sin Psi) sin beta

    ``r`` [m] from the flap hinge, ``omega`` [rad/s], ``beta`` [rad], ``beta_dot`` [rad/s],
    ``v_i`` [m/s] the induced velocity (positive downwards through the disc), ``hub_inflow``
    the air's velocity relative to the hub in hub axes [m/s], ``psi`` the azimuth [rad].
    Differences from the printed Eqs 13-14 (docs/model.md): cos[r beta] is read cos beta; the
    radius includes the hinge offset e; v_beta = -r beta_dot [m/s] (Eq 14 without its
    dimensionally inconsistent (v_i - V_z) cos beta factor); the printed (v_i - V_z) cos beta
    term of W_z has the opposite sign here because v_i is the downwash magnitude (induced flow
    reduces alpha*); W_z's in-plane term is -(V_x cos Psi + V_y sin Psi) sin beta (printed
    +V_x cos Psi sin beta); W_y gains (V_z - v_i) sin beta. All hub-inflow terms vanish in hover.
    """
    vx, vy, vz = (float(v) for v in hub_inflow)
    inputs = (r, hinge_offset, omega, beta, beta_dot, v_i, psi)
    w_x, w_y, w_z = apply(_velocity_loop, inputs, (vx, vy, vz))
    return w_x, w_y, w_z


def inflow_angle(w_x: ArrayLike, w_z: ArrayLike) -> FloatArray:
    """Inflow angle beta* [rad] (Eq 1): arctan(W_z / W_x), taken as atan2(-W_z, -W_x).

    The two agree wherever the element moves forward (W_x < 0); atan2 stays defined and
    continuous through W_x = 0 (a flapping wing on a rotor at rest); still air gives 0.
    """
    return apply(_inflow_angle_loop, (w_x, w_z))[0]


def effective_aoa(phi: ArrayLike, beta_star: ArrayLike) -> FloatArray:
    """Effective angle of attack alpha* = phi - beta* [rad] (Eq 2)."""
    return apply(_effective_aoa_loop, (phi, beta_star))[0]


def force_coefficients(
    cl: ArrayLike, cd: ArrayLike, beta_star: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Blade-axis force coefficients (C_z, C_x) (Eq 15).

    C_z = C_L cos beta* - C_D sin beta* along z_bl (up);
    C_x = C_D cos beta* + C_L sin beta* along -x_bl (positive resists the rotation).
    """
    c_z, c_x = apply(_force_coefficients_loop, (cl, cd, beta_star))
    return c_z, c_x


def element_forces(
    c_z: ArrayLike,
    c_x: ArrayLike,
    w_x: ArrayLike,
    w_z: ArrayLike,
    rho: float,
    chord: ArrayLike,
    dr: ArrayLike,
) -> tuple[FloatArray, FloatArray]:
    """Element forces (dF_z, dF_x) [N] (Eq 16 with the chord and element width it omits).

    dF = 1/2 rho (W_x^2 + W_z^2) c dr C; the spanwise W_y does not enter (blade-element
    independence).
    """
    f_z, f_x = apply(_element_forces_loop, (c_z, c_x, w_x, w_z, chord, dr), (float(rho),))
    return f_z, f_x
