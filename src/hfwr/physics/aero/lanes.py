"""The cycle kernels of :mod:`hfwr.physics.aero.kernel` in a form LLVM vectorises (issue 16).

:func:`hfwr.physics.aero.kernel.cycle_sums` and
:func:`hfwr.physics.aero.kernel.cycle_tangents` loop over points, time samples and blade
elements, and sum each sample's element forces over the span in an inner loop. That inner
loop cannot be vectorised as it stands: its sum would have to be reordered (which changes
the results), and atan2 (Eq 1), the polar's sin and cos, and the polar's fold of alpha have
branches that call libm. These kernels compute the same numbers with the loops interchanged
(per point: elements outside, time samples inside, each sample's sums accumulated in element
order, so every sum adds the same terms in the same order) and with the branch-free forms of
the transcendental functions (:func:`hfwr.physics.trig.atan2_lanes`,
:func:`hfwr.physics.trig.sincos_lanes`, ``hfwr.physics.aero.coefficients.dickinson_lanes``),
so that the inner loop over the time samples is straight-line arithmetic that LLVM turns into
SIMD instructions (``error_model="numpy"``: a division does not test for zero).

They serve the common case only: a Dickinson polar (the default), no histories, no unsteady
terms, no Reynolds range: the evaluations the solvers repeat, not the one detailed evaluation
per point at the end (whose dozen output streams LLVM would not vectorise in one loop, and
whose compiled variants would cost a first run more compile time than they save). Each returns,
beside its sums, a flag per point: False where some argument was outside the range of the
branch-free forms (an infinite or NaN relative wind, a sine's argument of 1e5 rad or more,
alpha beyond (-180, 180] deg); the caller recomputes those points with the scalar kernel, whose
branches handle them. Everywhere else the results are those of the scalar kernels bit for bit
(tests/test_lanes.py): the same IEEE operations in the same order, only several samples at a
time.

An (alpha, Re) table (NeuralFoil's) stays on the scalar kernel: LLVM does not vectorise its
indexed loads on this processor, and a branch-free form with the cells looked up in a scalar
pass between two vectorised ones, tried, gave 2.2x on the plain evaluations and 1.5x with
derivatives but cost a first run of ``hfwr reproduce`` 7 s more of compile (4.5 s of wall time;
benchmarks/RESULTS.md, tenth run).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hfwr.physics.aero.blade_element import (
    element_forces_scalar,
    force_coefficients_scalar,
    inflow_direction_scalar,
    velocity_scalar,
)
from hfwr.physics.aero.coefficients import (
    CODE_DICKINSON_ODD,
    CODE_DICKINSON_RAW,
    dickinson_lanes,
)
from hfwr.physics.aero.tangents import dickinson_tangent_lanes, element_partials_scalar
from hfwr.physics.trig import atan2_lanes

__all__ = ["LANE_CODES", "sums_lanes", "tangents_lanes"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: the polar codes these kernels serve
LANE_CODES: tuple[int, ...] = (CODE_DICKINSON_ODD, CODE_DICKINSON_RAW)


@njit(cache=True, inline="always")
def _finite(x: float, y: float) -> bool:
    """Whether x and y are both finite (False for NaN)."""
    return (abs(x) < math.inf) & (abs(y) < math.inf)


@njit(cache=True, error_model="numpy")
def sums_lanes(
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
    odd: bool,
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """(thrust [N], torque [N m], flap power [W], in range) of
    :func:`hfwr.physics.aero.kernel.span_sums` with a Dickinson polar (``odd``: the "odd"
    extension, else "raw") and nothing extra: three (P, T) arrays and a (P,) flag, False
    where a point must be recomputed by the scalar kernel (module docstring)."""
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    thrust = np.empty((n_p, n_t))
    torque = np.empty((n_p, n_t))
    flap = np.empty((n_p, n_t))
    in_range = np.empty(n_p, dtype=np.bool_)
    cos_b, sin_b = np.empty(n_t), np.empty(n_t)
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        s_z, s_x, s_f = thrust[p], torque[p], flap[p]
        b_dot, ph = beta_dot[p], phi[p]
        for t in range(n_t):
            cos_b[t], sin_b[t] = math.cos(beta[p, t]), math.sin(beta[p, t])
            # -0.0 + x is x for every x: the first element's term as the scalar kernel's s = x
            s_z[t] = s_x[t] = s_f[t] = -0.0
        ok = True
        for k in range(n_e):
            rk, c_k, dr_k = r[k], chord[k], dr[k]
            for t in range(n_t):
                cb, sb = cos_b[t], sin_b[t]
                w_x, _, w_z = velocity_scalar(
                    rk, hinge_offset, om, cb, sb, b_dot[t], vi, vx, vy, vz, sin_psi, cos_psi
                )
                # Eq 1 as inflow_angle_scalar, Eq 2 as effective_aoa_scalar
                alpha = ph[t] - atan2_lanes(0.0 - w_z, 0.0 - w_x)
                c_l, c_d, ok_polar = dickinson_lanes(alpha, odd)
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                c_z, c_x = force_coefficients_scalar(c_l, c_d, cos_bs, sin_bs)
                f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, c_k, dr_k)
                s_z[t] += f_z * cb
                s_x[t] += f_x * (hinge_offset + rk * cb)
                s_f[t] += -f_z * rk * b_dot[t]
                ok &= _finite(w_x, w_z) & ok_polar
        for t in range(n_t):
            s_z[t] *= n_wings
            s_x[t] *= n_wings
            s_f[t] *= n_wings
        in_range[p] = ok
    return thrust, torque, flap, in_range


@njit(cache=True, error_model="numpy")
def tangents_lanes(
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
    f: FloatArray,
    beta: FloatArray,
    beta_dot: FloatArray,
    phi: FloatArray,
    odd: bool,
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """(sums (3, P, T), tangents (3, 3, P, T), in range) of the compiled loop behind
    :func:`hfwr.physics.aero.kernel.cycle_tangents` with a Dickinson polar (``odd`` as
    :func:`sums_lanes`), the flag False where a point must be recomputed by the scalar
    kernel (module docstring)."""
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    sums = np.zeros((3, n_p, n_t))  # += from 0.0, as the scalar kernel's sums
    tan = np.zeros((3, 3, n_p, n_t))
    in_range = np.empty(n_p, dtype=np.bool_)
    cos_b = np.empty(n_t)
    sin_b = np.empty(n_t)
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        inv_f = 1.0 / f[p] if f[p] > 0.0 else 0.0
        b_dot, ph = beta_dot[p], phi[p]
        s_z, s_x, s_f = sums[0, p], sums[1, p], sums[2, p]
        z_om, z_v, z_f = tan[0, 0, p], tan[0, 1, p], tan[0, 2, p]
        x_om, x_v, x_f = tan[1, 0, p], tan[1, 1, p], tan[1, 2, p]
        p_om, p_v, p_f = tan[2, 0, p], tan[2, 1, p], tan[2, 2, p]
        for t in range(n_t):
            cos_b[t], sin_b[t] = math.cos(beta[p, t]), math.sin(beta[p, t])
        ok = True
        for k in range(n_e):
            rk, c_k, dr_k = r[k], chord[k], dr[k]
            for t in range(n_t):
                cb, sb, bd = cos_b[t], sin_b[t], b_dot[t]
                b_dot_f = bd * inv_f  # d beta_dot / d f
                w_x, _, w_z = velocity_scalar(
                    rk, hinge_offset, om, cb, sb, bd, vi, vx, vy, vz, sin_psi, cos_psi
                )
                alpha = ph[t] - atan2_lanes(0.0 - w_z, 0.0 - w_x)
                c_l, c_d, dcl, dcd, ok_polar = dickinson_tangent_lanes(alpha, odd)
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                f_z, f_x, z_wx, z_wz, x_wx, x_wz = element_partials_scalar(
                    c_l, c_d, dcl, dcd, 0.0, 0.0, cos_bs, sin_bs, w_x, w_z, rho, c_k, dr_k
                )
                radius = hinge_offset + rk * cb
                lever = rk * bd
                fz_om, fx_om = -radius * z_wx, -radius * x_wx
                fz_v, fx_v = -cb * z_wz, -cb * x_wz
                fz_f, fx_f = -rk * b_dot_f * z_wz, -rk * b_dot_f * x_wz
                s_z[t] += f_z * cb
                z_om[t] += fz_om * cb
                z_v[t] += fz_v * cb
                z_f[t] += fz_f * cb
                s_x[t] += f_x * radius
                x_om[t] += fx_om * radius
                x_v[t] += fx_v * radius
                x_f[t] += fx_f * radius
                s_f[t] -= f_z * lever
                p_om[t] -= fz_om * lever
                p_v[t] -= fz_v * lever
                p_f[t] -= fz_f * lever + f_z * rk * b_dot_f
                ok &= _finite(w_x, w_z) & ok_polar
        in_range[p] = ok
    sums *= n_wings
    tan *= n_wings
    return sums, tan, in_range
