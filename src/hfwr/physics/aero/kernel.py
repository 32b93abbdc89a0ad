"""The fused cycle kernel: Eqs 1-2 and 13-16, the polar and the sums over the span, per point.

One compiled loop over points, time samples and blade elements; no ``(P, n_elements, n_time)``
temporary exists unless the histories are asked for. Every equation is the scalar function
of :mod:`hfwr.physics.aero.blade_element` or :mod:`hfwr.physics.aero.coefficients` that the
array functions there also apply, so the kernel holds no copy of any formula: it only wires
them together and sums the element forces over the span.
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

__all__ = ["HISTORY_FIELDS", "span_sums"]

FloatArray = NDArray[np.float64]

# Per-element histories the kernel writes when asked (first axis of ``hist``).
HISTORY_FIELDS: tuple[str, ...] = ("w_x", "w_z", "b_star", "alpha", "c_l", "c_d", "c_z", "c_x")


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
    :func:`hfwr.physics.aero.coefficients.polar_scalar`), C_z, C_x (Eq 15, with cos beta* and
    sin beta* taken from W rather than from beta*: two transcendental calls fewer per sample) and
    dF_z, dF_x (Eq 16), then summed over the span in element order and times ``n_wings``:

    - thrust: dF_z cos beta;
    - torque about the rotation axis: dF_x (e + r cos beta);
    - flap power: -dF_z r beta_dot.

    ``hub_inflow`` (V_x, V_y, V_z) [m/s], ``psi`` the azimuth [rad]. With ``detail`` the
    per-element values named in HISTORY_FIELDS are written to ``hist[k, p, element, t]``
    (``hist`` of shape ``(len(HISTORY_FIELDS), P, n_elements, T)``; otherwise any shape).
    Returns three ``(P, T)`` arrays.
    """
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    thrust = np.empty((n_p, n_t))
    torque = np.empty((n_p, n_t))
    flap = np.empty((n_p, n_t))
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        for t in range(n_t):
            b, b_dot, ph = beta[p, t], beta_dot[p, t], phi[p, t]
            cb, sb = math.cos(b), math.sin(b)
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
                c_l, c_d = polar_scalar(code, params, t_alpha, t_cl, t_cd, alpha)
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                c_z, c_x = force_coefficients_scalar(c_l, c_d, cos_bs, sin_bs)
                f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, chord[k], dr[k])
                if k == 0:
                    s_z = f_z * cb
                    s_x = f_x * (hinge_offset + rk * cb)
                    s_f = -f_z * rk * b_dot
                else:
                    s_z += f_z * cb
                    s_x += f_x * (hinge_offset + rk * cb)
                    s_f += -f_z * rk * b_dot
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
    return thrust, torque, flap
