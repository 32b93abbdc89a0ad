"""Mass properties of a flapping, pitching wing on a rotor and the Lagrangian mass matrix
(issue 14; docs/model.md, "Simulated wing dynamics").

Coordinates: the crank angle psi (the stroke beta(psi) = beta_INIT - beta_AMP cos psi), the
pitch phi about the span axis at x0 = ``geometry.pitch_axis_frac`` chords from the leading
edge (nose up positive), and the rotor angle (rate Omega about Z). A point of a wing at span
r from the flap hinge and xi aft of the pitch axis sits, in the rotor's frame (radial,
tangential = x_bl, vertical), at::

    a = e + r cos(beta) + xi sin(phi) sin(beta)
    b = -xi cos(phi)
    h = r sin(beta) - xi sin(phi) cos(beta)

so with the wing's mass moments per wing (uniform over the planform: element masses m_e,
chord c_e, d_e = (0.5 - x0) c_e the element's centre of mass aft of the axis)::

    M = sum m_e,   S_b = sum m_e r_e,   I_b = sum m_e r_e^2            (flap)
    S_d = sum m_e d_e,   P = sum m_e r_e d_e,   J = sum m_e (c_e^2/12 + d_e^2)   (pitch)

the kinetic energy of one wing is (derived term by term in docs/model.md; Whitney & Wood
2010, J. Fluid Mech. 660:197, Sec 2.2 write the same terms for a flapping wing without the
rotor)::

    T_w = 1/2 [A beta_dot^2 + 2 B beta_dot phi_dot + C phi_dot^2 + D Omega^2]
          + Omega (E phi_dot + F beta_dot)
    A = I_b + J sin^2 phi                B = -P cos phi            C = J
    D = M e^2 + 2 e S_b cos b + I_b cos^2 b + 2 sin phi sin b (e S_d + P cos b)
        + J (sin^2 phi sin^2 b + cos^2 phi)                  (the moment about Z)
    E = sin phi (e S_d + P cos b) + J sin b
    F = cos phi (J sin phi cos b - P sin b)

and the potential of gravity V_w = g (S_b sin beta - S_d sin phi cos beta). B beta_ddot is the
flapping acceleration acting on the mass offset (a lagging trailing edge pitches the nose up),
1/2 Omega^2 dD/dphi the centrifugal "propeller" moment (-J Omega^2 sin phi cos phi at
beta = 0, towards the rotor plane), and the Omega E, Omega F terms the Coriolis couplings.

With beta_dot = beta'(psi) psi_dot the mass matrix over (psi_dot, phi_dot, Omega) of n wings on
a crank of inertia J_c and a rotor of fixed inertia J_r is::

    [[J_c + n A b'^2,  n B b',  n F b'],
     [n B b',          n C,     n E   ],
     [n F b',          n E,     J_r + n D]]

and Lagrange's equations read M q_ddot = Q - dM/dt q_dot + [1/2 q_dot^T dM/dq_k q_dot]_k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "WingMass",
    "mass_matrix",
    "mechanical_energy",
    "potential_gradient",
    "wing_mass",
    "wing_terms",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WingMass:
    """Mass moments of one wing (see the module docstring): M [kg], S_b [kg m], I_b [kg m^2],
    S_d [kg m], P [kg m^2], J [kg m^2]."""

    mass: float
    s_b: float
    i_b: float
    s_d: float
    p: float
    j: float

    def as_array(self) -> FloatArray:
        """(M, S_b, I_b, S_d, P, J)."""
        return np.array([self.mass, self.s_b, self.i_b, self.s_d, self.p, self.j], float)


def wing_mass(
    r: FloatArray, chord: FloatArray, dr: FloatArray, mass_kg: float, pitch_axis_frac: float
) -> WingMass:
    """The mass moments of a wing of ``mass_kg`` spread uniformly over its planform (elements
    at span ``r`` [m], ``chord`` [m], width ``dr`` [m]) about its flap hinge and its pitch axis
    at ``pitch_axis_frac`` chords from the leading edge (as
    :func:`hfwr.physics.aero.blade_element.discretise` spreads it)."""
    area = chord * dr
    total = float(np.sum(area))
    m_e = mass_kg * (area / total if total > 0 else dr / float(np.sum(dr)))
    d = (0.5 - pitch_axis_frac) * chord
    return WingMass(
        mass=float(np.sum(m_e)),
        s_b=float(np.sum(m_e * r)),
        i_b=float(np.sum(m_e * r * r)),
        s_d=float(np.sum(m_e * d)),
        p=float(np.sum(m_e * r * d)),
        j=float(np.sum(m_e * (chord * chord / 12.0 + d * d))),
    )


Terms = tuple[float, float, float, float, float, float]


@njit(cache=True)
def wing_terms(wm: FloatArray, e: float, beta: float, phi: float) -> tuple[Terms, Terms, Terms]:
    """(A, B, C, D, E, F) of one wing (module docstring) and their derivatives by beta and by
    phi, at hinge offset ``e`` [m]; ``wm`` = (M, S_b, I_b, S_d, P, J). (Tuples: no arrays to
    allocate at every evaluation of the dynamics.)"""
    m, s_b, i_b, s_d, p, j = wm[0], wm[1], wm[2], wm[3], wm[4], wm[5]
    sb, cb = math.sin(beta), math.cos(beta)
    sp, cp = math.sin(phi), math.cos(phi)
    g = e * s_d + p * cb  # e S_d + P cos(beta)
    val = (
        i_b + j * sp * sp,
        -p * cp,
        j,
        m * e * e + 2.0 * e * s_b * cb + i_b * cb * cb + 2.0 * sp * sb * g
        + j * (sp * sp * sb * sb + cp * cp),
        sp * g + j * sb,
        cp * (j * sp * cb - p * sb),
    )
    # d/d beta (A, B, C do not depend on beta)
    d_b = (
        0.0,
        0.0,
        0.0,
        -2.0 * e * s_b * sb
        - 2.0 * i_b * cb * sb
        + 2.0 * sp * (e * s_d * cb + p * (cb * cb - sb * sb))
        + 2.0 * j * sp * sp * sb * cb,
        -sp * p * sb + j * cb,
        cp * (-j * sp * sb - p * cb),
    )
    # d/d phi
    d_p = (
        2.0 * j * sp * cp,
        p * sp,
        0.0,
        2.0 * cp * sb * g - 2.0 * j * sp * cp * cb * cb,
        cp * g,
        j * cb * (cp * cp - sp * sp) + p * sp * sb,
    )
    return val, d_b, d_p


@njit(cache=True)
def mass_matrix(
    wm: FloatArray,
    e: float,
    n_wings: float,
    j_crank: float,
    j_rotor: float,
    beta: float,
    db: float,
    ddb: float,
    phi: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(M, dM/dpsi, dM/dphi), each 3 x 3 over (psi_dot, phi_dot, Omega), at the stroke beta
    [rad] with beta' = ``db`` and beta'' = ``ddb`` (derivatives by the crank angle)."""
    v, vb, vp = wing_terms(wm, e, beta, phi)
    a, b, c, d, ee, f = v[0], v[1], v[2], v[3], v[4], v[5]
    n = n_wings
    mm = np.empty((3, 3))
    mm[0, 0] = j_crank + n * a * db * db
    mm[0, 1] = mm[1, 0] = n * b * db
    mm[0, 2] = mm[2, 0] = n * f * db
    mm[1, 1] = n * c
    mm[1, 2] = mm[2, 1] = n * ee
    mm[2, 2] = j_rotor + n * d
    m_psi = np.zeros((3, 3))  # d/dpsi = (d/dbeta) beta' plus the beta'(psi) factors
    m_psi[0, 0] = n * (vb[0] * db * db * db + 2.0 * a * db * ddb)
    m_psi[0, 1] = m_psi[1, 0] = n * (vb[1] * db * db + b * ddb)
    m_psi[0, 2] = m_psi[2, 0] = n * (vb[5] * db * db + f * ddb)
    m_psi[1, 2] = m_psi[2, 1] = n * vb[4] * db
    m_psi[2, 2] = n * vb[3] * db
    m_phi = np.zeros((3, 3))
    m_phi[0, 0] = n * vp[0] * db * db
    m_phi[0, 1] = m_phi[1, 0] = n * vp[1] * db
    m_phi[0, 2] = m_phi[2, 0] = n * vp[5] * db
    m_phi[1, 2] = m_phi[2, 1] = n * vp[4]
    m_phi[2, 2] = n * vp[3]
    return mm, m_psi, m_phi


@njit(cache=True)
def potential_gradient(
    wm: FloatArray, n_wings: float, g: float, beta: float, db: float, phi: float
) -> tuple[float, float, float]:
    """(V [J], dV/dpsi [N m], dV/dphi [N m]) of gravity on ``n_wings`` wings."""
    s_b, s_d = wm[1], wm[3]
    sb, cb = math.sin(beta), math.cos(beta)
    sp, cp = math.sin(phi), math.cos(phi)
    v = n_wings * g * (s_b * sb - s_d * sp * cb)
    dv_db = n_wings * g * (s_b * cb + s_d * sp * sb)
    dv_dp = -n_wings * g * s_d * cp * cb
    return v, dv_db * db, dv_dp


@njit(cache=True)
def mechanical_energy(
    wm: FloatArray,
    e: float,
    n_wings: float,
    j_crank: float,
    j_rotor: float,
    g: float,
    beta: float,
    db: float,
    phi: float,
    qd: FloatArray,
) -> float:
    """Kinetic plus potential energy [J] at velocities ``qd`` = (psi_dot, phi_dot, Omega)."""
    mm, _, _ = mass_matrix(wm, e, n_wings, j_crank, j_rotor, beta, db, 0.0, phi)
    kin = 0.0
    for i in range(3):
        for k in range(3):
            kin += 0.5 * qd[i] * mm[i, k] * qd[k]
    v, _, _ = potential_gradient(wm, n_wings, g, beta, db, phi)
    return kin + v
