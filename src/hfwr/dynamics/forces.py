"""Generalised forces of the simulated wing dynamics at one state (issue 14), compiled.

The aerodynamic part sums the blade elements with the scalar functions of
:mod:`hfwr.physics.aero` (Eqs 1-2, 13-16, the polar, the rotational and added-mass forces and
the hinge moment), so it holds no formula of its own; what is new is only their projection on
the coordinates (psi, phi, Omega):

    flap moment  M_b = sum r dF_z           -> Q_psi = n beta' M_b
    hinge moment M_p = sum m_pitch          -> Q_phi = n M_p
    torque       Q   = sum (e + r cos b) dF_x -> Q_Omega = -n Q

with dF_z, dF_x the element's blade-axis forces plus the unsteady normal force's components.
The added-mass force is linear in the accelerations: it is split into its part at
beta_ddot = beta'' psi_dot^2 (the part the state fixes) and phi_ddot = 0, and the
coefficients of psi_ddot and phi_ddot (by differencing the same scalar functions), which join
the mass matrix.

The motors: a DC motor behind its source and gear (:mod:`hfwr.physics.motor`'s equations,
no regeneration: I >= 0) and the Eq 18 fit capped at eta P_rot.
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
    rotational_coefficient,
    rotational_force_scalar,
)

__all__ = ["AeroLoads", "aero_loads", "dc_motor", "fit_motor"]

FloatArray = NDArray[np.float64]

#: indices of the shared constants ``c`` (see :mod:`hfwr.dynamics.params`)
C_E, C_NW, C_RHO, C_VX, C_VY, C_VZ, C_SPSI, C_CPSI = 0, 1, 2, 3, 4, 5, 6, 7
C_X0, C_COP, C_ROT, C_AM, C_NU = 8, 9, 10, 11, 12

#: AeroLoads fields
A_MB, A_MP, A_Q, A_T = 0, 1, 2, 3  # flap moment, hinge moment, torque, thrust (velocity part)
A_MB_DPSI, A_MB_DPHI, A_MP_DPSI, A_MP_DPHI, A_Q_DPSI, A_Q_DPHI, A_T_DPSI, A_T_DPHI = (
    4, 5, 6, 7, 8, 9, 10, 11,
)
N_AERO = 12
AeroLoads = FloatArray
"""The ``N_AERO`` generalised aerodynamic loads of one instant (the ``A_*`` indices): flap
moment, hinge moment, torque, thrust and their derivatives in the crank and pitch rates."""


@njit(cache=True)
def _polar(code: int, params: FloatArray, t_alpha: FloatArray, t_cl: FloatArray,
           t_cd: FloatArray, alpha: float, re: float) -> tuple[float, float]:
    if code == CODE_TABLE_RE:
        return tabulated_re_scalar(alpha, re, params[1:], t_alpha, t_cl, t_cd)
    return polar_scalar(code, params, t_alpha, t_cl, t_cd, alpha)


@njit(cache=True)
def aero_loads(
    c: FloatArray,
    r: FloatArray,
    chord: FloatArray,
    dr: FloatArray,
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    omega: float,
    v_i: float,
    beta: float,
    beta_dot: float,
    beta_ddot_v: float,
    db: float,
    phi: float,
    phi_dot: float,
) -> FloatArray:
    """Loads of ONE wing (see the module docstring): the flap moment [N m], hinge moment
    [N m] (nose up), torque [N m] (resisting) and thrust [N] at the state, with the added-mass
    force at beta_ddot = ``beta_ddot_v`` and phi_ddot = 0, and the coefficients of psi_ddot
    and phi_ddot of each (N_AERO values, indices A_*). ``db`` = beta'(psi)."""
    e, rho, x0 = c[C_E], c[C_RHO], c[C_X0]
    vx, vy, vz, s_psi, c_psi = c[C_VX], c[C_VY], c[C_VZ], c[C_SPSI], c[C_CPSI]
    cop = int(c[C_COP])
    rot_on = c[C_ROT] > 0.0
    am_on = c[C_AM] > 0.0
    nu = c[C_NU]
    cb, sb = math.cos(beta), math.sin(beta)
    cp, sp = math.cos(phi), math.sin(phi)
    c_rot = rotational_coefficient(x0)
    out = np.zeros(N_AERO)
    for k in range(r.size):
        rk, ck, dk = r[k], chord[k], dr[k]
        w_x, _, w_z = velocity_scalar(rk, e, omega, cb, sb, beta_dot, v_i, vx, vy, vz, s_psi,
                                      c_psi)
        b_star = inflow_angle_scalar(w_x, w_z)
        alpha = effective_aoa_scalar(phi, b_star)
        re = reynolds_number_scalar(w_x, w_z, ck, nu) if code == CODE_TABLE_RE else 0.0
        c_l, c_d = _polar(code, params, t_alpha, t_cl, t_cd, alpha, re)
        cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
        c_z, c_x = force_coefficients_scalar(c_l, c_d, cos_bs, sin_bs)
        f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, ck, dk)
        f_rot = 0.0
        if rot_on:
            f_rot = rotational_force_scalar(math.sqrt(w_x * w_x + w_z * w_z), phi_dot, ck, dk,
                                            rho, c_rot)
        f_own, f_cpl, g_b, g_p = 0.0, 0.0, 0.0, 0.0
        if am_on:
            mid = (0.5 - x0) * ck
            wxd, wzd = inflow_rate_scalar(rk, omega, cb, sb, beta_dot, beta_ddot_v, v_i, vx, vy,
                                          vz, s_psi, c_psi)
            a_own, a_cpl = added_mass_parts_scalar(w_x, w_z, wxd, wzd, cp, sp, phi_dot, 0.0, mid)
            f_own = added_mass_force_scalar(a_own, ck, dk, rho)
            f_cpl = added_mass_force_scalar(a_cpl, ck, dk, rho)
            # the force per unit psi_ddot (beta_ddot = beta' psi_ddot) and per unit phi_ddot
            wxd1, wzd1 = inflow_rate_scalar(rk, omega, cb, sb, beta_dot, beta_ddot_v + db, v_i,
                                            vx, vy, vz, s_psi, c_psi)
            a1, _ = added_mass_parts_scalar(w_x, w_z, wxd1, wzd1, cp, sp, phi_dot, 0.0, mid)
            a2, _ = added_mass_parts_scalar(w_x, w_z, wxd, wzd, cp, sp, phi_dot, 1.0, mid)
            g_b = added_mass_force_scalar(a1, ck, dk, rho) - f_own
            g_p = added_mass_force_scalar(a2, ck, dk, rho) - f_own
        f_n = f_rot + f_own + f_cpl
        fz = f_z + f_n * cp
        fx = f_x + f_n * sp
        arm = e + rk * cb
        out[A_MB] += rk * fz
        out[A_Q] += arm * fx
        out[A_T] += fz * cb
        out[A_MP] += element_hinge_moment_scalar(f_x * sp + f_z * cp, f_rot, f_own, f_cpl, 0.0,
                                                 alpha, x0, ck, dk, rho, cop)
        if am_on:
            out[A_MB_DPSI] += rk * g_b * cp
            out[A_MB_DPHI] += rk * g_p * cp
            out[A_Q_DPSI] += arm * g_b * sp
            out[A_Q_DPHI] += arm * g_p * sp
            out[A_T_DPSI] += g_b * cp * cb
            out[A_T_DPHI] += g_p * cp * cb
            # the moment of the own part at mid-chord, and the added pitch inertia
            out[A_MP_DPSI] += element_hinge_moment_scalar(0.0, 0.0, g_b, 0.0, 0.0, alpha, x0, ck,
                                                          dk, rho, cop)
            out[A_MP_DPHI] += element_hinge_moment_scalar(0.0, 0.0, g_p, 0.0, 1.0, alpha, x0, ck,
                                                          dk, rho, cop)
    return out


@njit(cache=True)
def dc_motor(
    v: float, v_b: float, r_t: float, i0: float, kv: float, n: float, eta: float, qf: float,
    omega_out: float,
) -> tuple[float, float, float, float, float]:
    """A DC motor behind its source (averaged drive voltage ``v`` = D V_s [V], total
    resistance ``r_t`` = R + R_s [Ohm], brush drop ``v_b`` [V], no-load current ``i0`` [A],
    ``kv`` [rad/s/V]) and a gear (ratio ``n``, efficiency ``eta``, output friction ``qf``
    [N m]) at output speed ``omega_out`` [rad/s] >= 0 (:mod:`hfwr.physics.motor`):
    (output torque [N m], electrical power D V_s I [W], motor losses copper + brush + no-load
    + gear mesh [W], friction Q_f omega [W], current I [A]). No regeneration: I >= 0 (the
    brush's dead band and a back-emf above the drive give no current). Exactly,
    P_elec = losses + friction + torque * omega."""
    emf = n * omega_out / kv
    cur = (v - v_b - emf) / r_t
    if cur < 0.0 or v <= 0.0:
        cur = 0.0
    q_m = (cur - i0) / kv
    torque = n * eta * q_m - qf
    p_el = v * cur
    losses = cur * cur * r_t + v_b * cur + i0 * emf + q_m * n * omega_out * (1.0 - eta)
    return torque, p_el, losses, qf * omega_out, cur


@njit(cache=True)
def fit_motor(m_fit: float, cap_w: float, p_el: float, omega: float) -> tuple[float, float, float]:
    """The Eq 18 torque capped at eta P_rot (``cap_w``) at Omega [rad/s]: (torque [N m],
    electrical power [W] (Eq 17's, ``p_el``), loss [W] = P_elec - torque * Omega)."""
    torque = m_fit
    if omega > 0.0 and torque * omega > cap_w:
        torque = cap_w / omega
    return torque, p_el, p_el - torque * max(omega, 0.0)
