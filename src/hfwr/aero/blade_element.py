"""Blade-element aerodynamics of one wing, Eqs 1-2 and 13-16.

Frames (docs/model.md, "Eqs 13-14"): hub axes X, Y horizontal and Z up; the wing at azimuth
Psi, flapped up by beta about the tangential axis. Blade axes: x_bl tangential, pointing the
way the wing rotates (leading edge), y_bl along the span, z_bl normal to the wing (up at
beta = 0). ``W`` is the velocity of the air relative to the blade element, in blade axes:
an element at span position r (from the flap hinge, hinge offset e from the axis) moves with
Omega (e + r cos beta) along x_bl and r beta_dot along z_bl.

Arrays broadcast with batch dimensions first: ``(..., n_elements, n_time)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Geometry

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
    rr = np.asarray(r, float)
    b = np.asarray(beta, float)
    cb, sb = np.cos(b), np.sin(b)
    vx, vy, vz = hub_inflow
    p = np.asarray(psi, float)
    radius = np.asarray(hinge_offset, float) + rr * cb
    in_plane_radial = vx * np.cos(p) + vy * np.sin(p)
    normal_inflow = vz - np.asarray(v_i, float)
    w_x = -np.asarray(omega, float) * radius - vx * np.sin(p) + vy * np.cos(p)
    w_y = in_plane_radial * cb + normal_inflow * sb
    w_z = normal_inflow * cb - rr * np.asarray(beta_dot, float) - in_plane_radial * sb
    return w_x, w_y, w_z


def inflow_angle(w_x: ArrayLike, w_z: ArrayLike) -> FloatArray:
    """Inflow angle beta* [rad] (Eq 1): arctan(W_z / W_x), taken as atan2(-W_z, -W_x).

    The two agree wherever the element moves forward (W_x < 0); atan2 stays defined and
    continuous through W_x = 0 (a flapping wing on a rotor at rest); still air gives 0.
    """
    # 0.0 - x (not -x) so that still air (W = +-0) gives beta* = 0, not atan2(-0, -0) = -pi
    return np.arctan2(0.0 - np.asarray(w_z, float), 0.0 - np.asarray(w_x, float))


def effective_aoa(phi: ArrayLike, beta_star: ArrayLike) -> FloatArray:
    """Effective angle of attack alpha* = phi - beta* [rad] (Eq 2)."""
    return np.asarray(phi, float) - np.asarray(beta_star, float)


def force_coefficients(
    cl: ArrayLike, cd: ArrayLike, beta_star: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Blade-axis force coefficients (C_z, C_x) (Eq 15).

    C_z = C_L cos beta* - C_D sin beta* along z_bl (up);
    C_x = C_D cos beta* + C_L sin beta* along -x_bl (positive resists the rotation).
    """
    c, s = np.cos(beta_star), np.sin(beta_star)
    cl_, cd_ = np.asarray(cl, float), np.asarray(cd, float)
    return cl_ * c - cd_ * s, cd_ * c + cl_ * s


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
    q_area = 0.5 * rho * (np.square(w_x) + np.square(w_z)) * np.asarray(chord) * np.asarray(dr)
    return q_area * np.asarray(c_z), q_area * np.asarray(c_x)
