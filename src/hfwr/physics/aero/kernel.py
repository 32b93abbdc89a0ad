"""The fused cycle kernel: Eqs 1-2 and 13-16, the polar and the sums over the span, per point.

One compiled loop over points, time samples and blade elements; no ``(P, n_elements, n_time)``
temporary exists unless the histories are asked for. Every equation is the scalar function
of :mod:`hfwr.physics.aero.blade_element`, :mod:`hfwr.physics.aero.coefficients`,
:mod:`hfwr.physics.aero.reynolds_table`, :mod:`hfwr.physics.aero.unsteady` or
:mod:`hfwr.physics.aero.hinge_moment` that the array functions there also apply, so the kernel
holds no copy of any formula: it only wires them together and sums the element forces over the
span.

:func:`cycle_sums` is the full kernel (issue 13): an (alpha, Re) polar at each element's
Reynolds number, the rotational and added-mass forces behind bit flags (``TERM_*``), the
Reynolds range met and per-element extra histories (EXTRA_HISTORY_FIELDS: Re, the two unsteady
forces, the hinge moment) when asked. :func:`span_sums` is the same kernel with every flag off,
under its earlier signature: with the flags off the kernel does exactly the arithmetic of
Eqs 1-2 and 13-16 it did before, so the 1-D polars' results are bit-identical.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hfwr.physics.aero.blade_element import (
    effective_aoa_scalar,
    element_forces_scalar,
    force_coefficients_scalar,
    inflow_angle_scalar,
    inflow_direction_scalar,
    velocity_scalar,
)
from hfwr.physics.aero.coefficients import polar_scalar
from hfwr.physics.aero.hinge_moment import element_hinge_moment_scalar
from hfwr.physics.aero.reynolds_table import (
    CODE_TABLE_RE,
    reynolds_number_scalar,
    tabulated_re_scalar,
)
from hfwr.physics.aero.unsteady import (
    added_mass_force_scalar,
    added_mass_parts_scalar,
    inflow_rate_scalar,
    normal_force_components_scalar,
    rotational_coefficient,
    rotational_force_scalar,
)

__all__ = [
    "EXTRA_HISTORY_FIELDS",
    "HISTORY_FIELDS",
    "TERM_ADDED_MASS",
    "TERM_EXTRA_HISTORY",
    "TERM_REYNOLDS_RANGE",
    "TERM_ROTATIONAL",
    "cycle_sums",
    "polar_at_scalar",
    "span_sums",
]

FloatArray = NDArray[np.float64]

# Per-element histories the kernel writes when asked (first axis of ``hist``).
HISTORY_FIELDS: tuple[str, ...] = ("w_x", "w_z", "b_star", "alpha", "c_l", "c_d", "c_z", "c_x")

# Per-element extra histories of cycle_sums (first axis of ``extra_hist``): the Reynolds number
# [-], the rotational and added-mass forces normal to the chord [N] and the aerodynamic moment
# about the pitch axis [N m], positive nose-up.
EXTRA_HISTORY_FIELDS: tuple[str, ...] = ("re", "f_rot", "f_am", "m_pitch")

# Bit flags of cycle_sums' ``terms``.
TERM_ROTATIONAL = 1  # add the rotational force (aero.rotational_circulation)
TERM_ADDED_MASS = 2  # add the added-mass force (aero.added_mass)
TERM_REYNOLDS_RANGE = 4  # fill re_range[p] = (min, max) of Re over elements and samples
TERM_EXTRA_HISTORY = 8  # fill extra_hist (EXTRA_HISTORY_FIELDS)


@njit(cache=True)
def polar_at_scalar(
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    alpha: float,
    re: float,
) -> tuple[float, float]:
    """(C_L, C_D) [-] at alpha [rad] and Reynolds number ``re`` [-]: the (alpha, Re) table
    for CODE_TABLE_RE (``params[1:]`` its ln Re nodes), else the 1-D polar of
    :func:`hfwr.physics.aero.coefficients.polar_scalar`, which ignores ``re``."""
    if code == CODE_TABLE_RE:
        return tabulated_re_scalar(alpha, re, params[1:], t_alpha, t_cl, t_cd)
    return polar_scalar(code, params, t_alpha, t_cl, t_cd, alpha)




@njit(cache=True)
def _unsteady_forces(
    terms: int,
    r: float,
    chord: float,
    dr: float,
    rho: float,
    omega: float,
    cos_beta: float,
    sin_beta: float,
    beta_dot: float,
    beta_ddot: float,
    v_i: float,
    hub: tuple[float, float, float, float, float],
    w_x: float,
    w_z: float,
    cos_phi: float,
    sin_phi: float,
    phi_dot: float,
    phi_ddot: float,
    c_rot: float,
    pitch_axis_frac: float,
) -> tuple[float, float, float]:
    """(rotational force, added-mass force's own part, its coupling part) [N], normal to the
    chord, of one element; each zero unless its TERM_* flag is set. ``hub`` =
    (V_x, V_y, V_z, sin Psi, cos Psi)."""
    f_rot = 0.0
    own = 0.0
    coupling = 0.0
    if terms & TERM_ROTATIONAL:
        w = math.sqrt(w_x * w_x + w_z * w_z)
        f_rot = rotational_force_scalar(w, phi_dot, chord, dr, rho, c_rot)
    if terms & TERM_ADDED_MASS:
        w_x_dot, w_z_dot = inflow_rate_scalar(
            r, omega, cos_beta, sin_beta, beta_dot, beta_ddot, v_i, hub[0], hub[1], hub[2],
            hub[3], hub[4],
        )
        a_own, a_coupling = added_mass_parts_scalar(
            w_x, w_z, w_x_dot, w_z_dot, cos_phi, sin_phi, phi_dot, phi_ddot,
            (0.5 - pitch_axis_frac) * chord,
        )
        own = added_mass_force_scalar(a_own, chord, dr, rho)
        coupling = added_mass_force_scalar(a_coupling, chord, dr, rho)
    return f_rot, own, coupling


@njit(cache=True)
def cycle_sums(
    r: FloatArray,
    chord: FloatArray,
    dr: FloatArray,
    hinge_offset: float,
    n_wings: float,
    rho: float,
    hub_inflow: FloatArray,
    psi: float,
    omega: FloatArray,
    v_i: FloatArray,
    beta: FloatArray,
    beta_dot: FloatArray,
    phi: FloatArray,
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    detail: bool,
    hist: FloatArray,
    nu: float,
    beta_ddot: FloatArray,
    phi_dot: FloatArray,
    phi_ddot: FloatArray,
    terms: int,
    pitch_axis_frac: float,
    cop_code: int,
    re_range: FloatArray,
    extra_hist: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`span_sums` with the issue-13 terms: thrust [N], torque [N m] and flap power [W]
    of all wings at each time sample, ``(P, T)`` each.

    Arguments up to ``hist`` as :func:`span_sums`. Then ``nu`` the kinematic viscosity
    [m^2/s] of each element's Reynolds number Re = |W| c / nu (used by an (alpha, Re) polar,
    CODE_TABLE_RE, and by the outputs below); ``beta_ddot`` [rad/s^2], ``phi_dot`` [rad/s],
    ``phi_ddot`` [rad/s^2] of shape ``(P, T)`` (read only by the terms that need them: any
    shape otherwise); ``terms`` the TERM_* bit flags; ``pitch_axis_frac`` x0 [-];
    ``cop_code`` the centre-of-pressure model (hinge_moment.COP_*).

    - TERM_ROTATIONAL, TERM_ADDED_MASS: the rotational and added-mass forces
      (:mod:`hfwr.physics.aero.unsteady`) join each element's dF_z, dF_x before the sums, so
      they enter thrust, torque and flap power as Eq 16's forces do. The histories' C_L, C_D,
      C_z, C_x stay those of the polar (Eq 15).
    - TERM_REYNOLDS_RANGE: ``re_range[p] = (min, max)`` of Re over elements and samples
      (``re_range`` of shape ``(P, 2)``).
    - TERM_EXTRA_HISTORY: ``extra_hist[k, p, element, t]`` for EXTRA_HISTORY_FIELDS
      (shape ``(4, P, n_elements, T)``); the moment about the pitch axis is
      :func:`hfwr.physics.aero.hinge_moment.element_hinge_moment_scalar` with the
      translational normal force dF_x sin phi + dF_z cos phi of Eq 16.

    With ``terms = 0`` no extra quantity is computed and the sums are bit-identical to those
    of the kernel without these terms.
    """
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    hub = (vx, vy, vz, sin_psi, cos_psi)
    unsteady = (terms & (TERM_ROTATIONAL | TERM_ADDED_MASS)) != 0
    want_range = (terms & TERM_REYNOLDS_RANGE) != 0
    extra = (terms & TERM_EXTRA_HISTORY) != 0
    need_re = code == CODE_TABLE_RE or want_range or extra
    c_rot = rotational_coefficient(pitch_axis_frac)
    thrust = np.empty((n_p, n_t))
    torque = np.empty((n_p, n_t))
    flap = np.empty((n_p, n_t))
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        re_lo, re_hi = math.inf, -math.inf
        for t in range(n_t):
            b, b_dot, ph = beta[p, t], beta_dot[p, t], phi[p, t]
            cb, sb = math.cos(b), math.sin(b)
            cos_ph, sin_ph, ph_dot, ph_ddot, b_ddot = 1.0, 0.0, 0.0, 0.0, 0.0
            if unsteady or extra:
                cos_ph, sin_ph = math.cos(ph), math.sin(ph)
                if terms & (TERM_ROTATIONAL | TERM_ADDED_MASS):
                    ph_dot = phi_dot[p, t]
                if terms & TERM_ADDED_MASS:
                    ph_ddot, b_ddot = phi_ddot[p, t], beta_ddot[p, t]
            s_z = 0.0
            s_x = 0.0
            s_f = 0.0
            for k in range(n_e):
                rk = r[k]
                w_x, _, w_z = velocity_scalar(
                    rk, hinge_offset, om, cb, sb, b_dot, vi, vx, vy, vz, sin_psi, cos_psi
                )
                b_star = inflow_angle_scalar(w_x, w_z)
                alpha = effective_aoa_scalar(ph, b_star)
                re = reynolds_number_scalar(w_x, w_z, chord[k], nu) if need_re else 0.0
                c_l, c_d = polar_at_scalar(code, params, t_alpha, t_cl, t_cd, alpha, re)
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                c_z, c_x = force_coefficients_scalar(c_l, c_d, cos_bs, sin_bs)
                f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, chord[k], dr[k])
                if unsteady or extra:
                    f_rot, f_own, f_cpl = _unsteady_forces(
                        terms, rk, chord[k], dr[k], rho, om, cb, sb, b_dot, b_ddot, vi, hub,
                        w_x, w_z, cos_ph, sin_ph, ph_dot, ph_ddot, c_rot, pitch_axis_frac,
                    )
                    if extra:
                        f_n = f_x * sin_ph + f_z * cos_ph
                        extra_hist[0, p, k, t] = re
                        extra_hist[1, p, k, t] = f_rot
                        extra_hist[2, p, k, t] = f_own + f_cpl
                        extra_hist[3, p, k, t] = element_hinge_moment_scalar(
                            f_n, f_rot, f_own, f_cpl, ph_ddot, alpha, pitch_axis_frac,
                            chord[k], dr[k], rho, cop_code,
                        )
                    if unsteady:
                        d_z, d_x = normal_force_components_scalar(
                            f_rot + f_own + f_cpl, cos_ph, sin_ph
                        )
                        f_z += d_z
                        f_x += d_x
                if k == 0:
                    s_z = f_z * cb
                    s_x = f_x * (hinge_offset + rk * cb)
                    s_f = -f_z * rk * b_dot
                else:
                    s_z += f_z * cb
                    s_x += f_x * (hinge_offset + rk * cb)
                    s_f += -f_z * rk * b_dot
                if want_range:
                    re_lo = min(re_lo, re)
                    re_hi = max(re_hi, re)
                if detail:
                    hist[0, p, k, t] = w_x
                    hist[1, p, k, t] = w_z
                    hist[2, p, k, t] = b_star
                    hist[3, p, k, t] = alpha
                    hist[4, p, k, t] = c_l
                    hist[5, p, k, t] = c_d
                    hist[6, p, k, t] = c_z
                    hist[7, p, k, t] = c_x
            thrust[p, t] = n_wings * s_z
            torque[p, t] = n_wings * s_x
            flap[p, t] = n_wings * s_f
        if want_range:
            re_range[p, 0] = re_lo
            re_range[p, 1] = re_hi
    return thrust, torque, flap


@njit(cache=True)
def span_sums(
    r: FloatArray,
    chord: FloatArray,
    dr: FloatArray,
    hinge_offset: float,
    n_wings: float,
    rho: float,
    hub_inflow: FloatArray,
    psi: float,
    omega: FloatArray,
    v_i: FloatArray,
    beta: FloatArray,
    beta_dot: FloatArray,
    phi: FloatArray,
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    detail: bool,
    hist: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Thrust [N], torque [N m] and flap power [W] of all wings at each time sample.

    Per point p (``omega`` [rad/s], ``v_i`` [m/s]) and time sample t (``beta`` [rad],
    ``beta_dot`` [rad/s], ``phi`` [rad], shape ``(P, T)``), and per element (``r``, ``chord``,
    ``dr`` [m]): W from Eqs 13-14, beta* (Eq 1), alpha* (Eq 2), the polar ``code`` (see
    :func:`hfwr.physics.aero.coefficients.polar_scalar`; an (alpha, Re) table, CODE_TABLE_RE,
    at Re = |W| c / nu with nu = ``params[0]``), C_z, C_x (Eq 15, with cos beta* and sin beta*
    taken from W rather than from beta*: two transcendental calls fewer per sample) and dF_z,
    dF_x (Eq 16), then summed over the span in element order and times ``n_wings``:

    - thrust: dF_z cos beta;
    - torque about the rotation axis: dF_x (e + r cos beta);
    - flap power: -dF_z r beta_dot.

    ``hub_inflow`` (V_x, V_y, V_z) [m/s], ``psi`` the azimuth [rad]. With ``detail`` the
    per-element values named in HISTORY_FIELDS are written to ``hist[k, p, element, t]``
    (``hist`` of shape ``(len(HISTORY_FIELDS), P, n_elements, T)``; otherwise any shape).
    Returns three ``(P, T)`` arrays. This is :func:`cycle_sums` with no extra term.
    """
    nu = params[0] if code == CODE_TABLE_RE else 1.0
    none_2d = np.empty((1, 1))  # placeholders: read only under flags that are off here
    return cycle_sums(
        r, chord, dr, hinge_offset, n_wings, rho, hub_inflow, psi, omega, v_i, beta, beta_dot,
        phi, code, params, t_alpha, t_cl, t_cd, detail, hist, nu, none_2d, none_2d, none_2d, 0,
        0.25, 0, none_2d, np.empty((1, 1, 1, 1)),
    )
