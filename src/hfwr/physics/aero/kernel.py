"""The fused cycle kernel: Eqs 1-2 and 13-16, the polar and the sums over the span, per point.

One compiled loop over points, time samples and blade elements; no ``(P, n_elements, n_time)``
temporary exists unless the histories are asked for. Every equation is the scalar function
of :mod:`hfwr.physics.aero.blade_element`, :mod:`hfwr.physics.aero.coefficients`,
:mod:`hfwr.physics.aero.reynolds_table`, :mod:`hfwr.physics.aero.unsteady` or
:mod:`hfwr.physics.aero.hinge_moment` that the array functions there also apply, so the kernel
holds no copy of any formula: it only wires them together and sums the element forces over the
span.

:func:`cycle_sums` runs the full kernel (issue 13): an (alpha, Re) polar at each element's
Reynolds number, the rotational and added-mass forces, the Reynolds range met and per-element
extra histories (EXTRA_HISTORY_FIELDS: Re, the two unsteady forces, the hinge moment), each
only when asked. :func:`span_sums` keeps its earlier signature and runs the same kernel with
nothing extra. What is not asked for is passed to the compiled kernel as ``None``, and numba
compiles a separate specialisation in which those branches do not exist: with nothing extra
the loop is exactly the arithmetic of Eqs 1-2 and 13-16 it was before (bit-identical results,
same speed for the 1-D polars).
"""

from __future__ import annotations

import math
from typing import NamedTuple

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
from hfwr.physics.aero.coefficients import CODE_DICKINSON_ODD, polar_scalar
from hfwr.physics.aero.hinge_moment import COP_DICKINSON, element_hinge_moment_scalar
from hfwr.physics.aero.lanes import LANE_CODES, sums_lanes, tangents_lanes
from hfwr.physics.aero.reynolds_table import (
    CODE_TABLE_RE,
    reynolds_number_scalar,
    tabulated_re_scalar,
)
from hfwr.physics.aero.tangents import (
    element_partials_scalar,
    polar_tangent_scalar,
    tabulated_re_tangent_scalar,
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
    "TANGENT_DIRECTIONS",
    "TERM_ADDED_MASS",
    "TERM_ROTATIONAL",
    "CycleSums",
    "CycleTangents",
    "cycle_sums",
    "cycle_tangents",
    "span_sums",
]

FloatArray = NDArray[np.float64]

HISTORY_FIELDS: tuple[str, ...] = ("w_x", "w_z", "b_star", "alpha", "c_l", "c_d", "c_z", "c_x")
"""Per-element histories the kernel writes when asked (first axis of ``hist``)."""

#: Per-element extra histories of cycle_sums (first axis of ``extra_hist``): the Reynolds number
#: [-], the rotational and added-mass forces normal to the chord [N] and the aerodynamic moment
#: about the pitch axis [N m], positive nose-up.
EXTRA_HISTORY_FIELDS: tuple[str, ...] = ("re", "f_rot", "f_am", "m_pitch")

# Bit flags of the kernel's ``terms``: which unsteady forces join Eq 16's.
TERM_ROTATIONAL = 1  #: the rotational force (aero.rotational_circulation)
TERM_ADDED_MASS = 2  #: the added-mass force (aero.added_mass)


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
        c_rot = rotational_coefficient(pitch_axis_frac)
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
def _extra_terms(
    p: int,
    t: int,
    k: int,
    f_z: float,
    f_x: float,
    w_x: float,
    w_z: float,
    alpha: float,
    re: float,
    geometry: tuple[float, float, float, float, float, float],
    motion: tuple[float, float, float, float, float, float, float],
    hub: tuple[float, float, float, float, float],
    rates: FloatArray | None,
    terms: int,
    cop_code: int,
    extra_hist: FloatArray | None,
) -> tuple[float, float]:
    """The unsteady forces' (dF_z, dF_x) [N] to add to Eq 16's (zero without ``rates``), and
    the extra histories of element k at sample (p, t) where ``extra_hist`` is given.
    ``geometry`` = (r, chord, dr, rho, pitch_axis_frac, unused), ``motion`` = (Omega, v_i,
    cos beta, sin beta, beta_dot, cos phi, sin phi)."""
    r, chord, dr, rho, x0 = geometry[0], geometry[1], geometry[2], geometry[3], geometry[4]
    om, vi, cb, sb, b_dot, c_ph, s_ph = motion
    f_rot, f_own, f_cpl = 0.0, 0.0, 0.0
    inertia_ddot = 0.0  # the added pitch inertia belongs to the added-mass term
    if rates is not None:
        b_ddot, ph_dot, ph_ddot = rates[0, p, t], rates[1, p, t], rates[2, p, t]
        f_rot, f_own, f_cpl = _unsteady_forces(
            terms, r, chord, dr, rho, om, cb, sb, b_dot, b_ddot, vi, hub, w_x, w_z, c_ph, s_ph,
            ph_dot, ph_ddot, x0,
        )
        if terms & TERM_ADDED_MASS:
            inertia_ddot = ph_ddot
    if extra_hist is not None:
        extra_hist[0, p, k, t] = re
        extra_hist[1, p, k, t] = f_rot
        extra_hist[2, p, k, t] = f_own + f_cpl
        extra_hist[3, p, k, t] = element_hinge_moment_scalar(
            f_x * s_ph + f_z * c_ph, f_rot, f_own, f_cpl, inertia_ddot, alpha, x0, chord, dr,
            rho, cop_code,
        )
    return normal_force_components_scalar(f_rot + f_own + f_cpl, c_ph, s_ph)


@njit(cache=True, inline="always")
def _write_history(
    hist: FloatArray, p: int, k: int, t: int, values: tuple[float, ...]
) -> None:
    """One element's HISTORY_FIELDS values at (point p, sample t) into ``hist[:, p, k, t]``."""
    for i in range(len(values)):
        hist[i, p, k, t] = values[i]


@njit(cache=True)
def _kernel(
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
    re_table: FloatArray,
    rates: FloatArray | None,
    terms: int,
    pitch_axis_frac: float,
    cop_code: int,
    re_range: FloatArray | None,
    extra_hist: FloatArray | None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The compiled loop behind :func:`span_sums` and :func:`cycle_sums` (see there). Each of
    ``rates``, ``re_range``, ``extra_hist`` may be None, which removes its branches from the
    compiled specialisation; ``re_table`` (an (alpha, Re) polar's, see ``_re_table``) is
    always an array, and the choice of polar a loop-invariant branch on ``code``, so that one
    specialisation serves the 1-D polars and the (alpha, Re) tables alike. The polar is called
    directly in the loop, not through a dispatching helper: that keeps it inlined, and LLVM
    then takes the loop-invariant choice of formula out of the loop (a helper layer measured
    1.9x slower)."""
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    hub = (vx, vy, vz, sin_psi, cos_psi)
    thrust = np.empty((n_p, n_t))
    torque = np.empty((n_p, n_t))
    flap = np.empty((n_p, n_t))
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        re_lo, re_hi = math.inf, -math.inf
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
                re = 0.0
                if code == CODE_TABLE_RE or re_range is not None or extra_hist is not None:
                    re = reynolds_number_scalar(w_x, w_z, chord[k], nu)
                if code != CODE_TABLE_RE:  # a 1-D polar; the call stays inline (see _kernel)
                    c_l, c_d = polar_scalar(code, params, t_alpha, t_cl, t_cd, alpha)
                else:
                    c_l, c_d = tabulated_re_scalar(alpha, re, re_table, t_alpha, t_cl, t_cd)
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                c_z, c_x = force_coefficients_scalar(c_l, c_d, cos_bs, sin_bs)
                f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, chord[k], dr[k])
                if rates is not None or extra_hist is not None:
                    geometry = (rk, chord[k], dr[k], rho, pitch_axis_frac, 0.0)
                    motion = (om, vi, cb, sb, b_dot, math.cos(ph), math.sin(ph))
                    d_z, d_x = _extra_terms(
                        p, t, k, f_z, f_x, w_x, w_z, alpha, re, geometry, motion, hub, rates,
                        terms, cop_code, extra_hist,
                    )
                    if rates is not None:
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
                if re_range is not None:
                    re_lo = min(re_lo, re)
                    re_hi = max(re_hi, re)
                if detail:
                    _write_history(hist, p, k, t, (w_x, w_z, b_star, alpha, c_l, c_d, c_z, c_x))
            thrust[p, t] = n_wings * s_z
            torque[p, t] = n_wings * s_x
            flap[p, t] = n_wings * s_f
        if re_range is not None:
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
    at Re = |W| c / nu with nu = ``params[0]``, see
    :meth:`hfwr.physics.aero.reynolds_table.PolarTableRe.kernel_arrays`), C_z, C_x (Eq 15,
    with cos beta* and sin beta* taken from W rather than from beta*: two transcendental calls
    fewer per sample) and dF_z, dF_x (Eq 16), then summed over the span in element order and
    times ``n_wings``:

    - thrust: dF_z cos beta;
    - torque about the rotation axis: dF_x (e + r cos beta);
    - flap power: -dF_z r beta_dot.

    ``hub_inflow`` (V_x, V_y, V_z) [m/s], ``psi`` the azimuth [rad]. With ``detail`` the
    per-element values named in HISTORY_FIELDS are written to ``hist[k, p, element, t]``
    (``hist`` of shape ``(len(HISTORY_FIELDS), P, n_elements, T)``; otherwise any shape).
    Returns three ``(P, T)`` arrays.
    """
    table_re = code == CODE_TABLE_RE
    return _kernel(
        r, chord, dr, hinge_offset, n_wings, rho, hub_inflow, psi, omega, v_i, beta, beta_dot,
        phi, code, params, t_alpha, t_cl, t_cd, detail, hist, params[0] if table_re else 1.0,
        params[1:] if table_re else params[:0], None, 0, 0.25, COP_DICKINSON, None, None,
    )


def _re_table(code: int, params: FloatArray) -> FloatArray:
    """The kernels' ``re_table``: ``params[1:]`` of an (alpha, Re) polar, empty otherwise; a
    new C-contiguous writable array either way, so that every polar passes the same type and
    numba compiles one specialisation of each kernel for all of them."""
    return np.array(params[1:] if code == CODE_TABLE_RE else params[:0], dtype=np.float64)


class CycleSums(NamedTuple):
    """What :func:`cycle_sums` returns: ``thrust``, ``torque``, ``flap_power`` of all wings
    per time sample (P, T) [N, N m, W]; ``re_range`` (P, 2) [-], the (min, max) element
    Reynolds number over elements and samples, or None; ``extra`` (EXTRA_HISTORY_FIELDS x P x
    n_elements x T), or None."""

    thrust: FloatArray
    torque: FloatArray
    flap_power: FloatArray
    re_range: FloatArray | None
    extra: FloatArray | None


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
    polar_args: tuple[int, FloatArray, FloatArray, FloatArray, FloatArray],
    *,
    nu: float,
    hist: FloatArray | None = None,
    rates: FloatArray | None = None,
    rotational: bool = False,
    added_mass: bool = False,
    pitch_axis_frac: float = 0.25,
    cop_code: int = COP_DICKINSON,
    reynolds_range: bool = False,
    extra_history: bool = False,
    lanes: bool = True,
) -> CycleSums:
    """:func:`span_sums` with the issue-13 options (the kernel phase 2 calls).

    Positional arguments as :func:`span_sums` up to ``phi``, then ``polar_args`` =
    ``Polar.kernel_args()``. Keywords:

    - ``nu``: kinematic viscosity [m^2/s] of each element's Re = |W| c / nu (used by an
      (alpha, Re) polar and by the two outputs below);
    - ``hist``: the HISTORY_FIELDS array to fill (as span_sums' ``detail``), or None;
    - ``rates``: (3, P, T) = (beta_ddot [rad/s^2], phi_dot [rad/s], phi_ddot [rad/s^2]),
      needed when ``rotational`` or ``added_mass`` is set: those forces
      (:mod:`hfwr.physics.aero.unsteady`) then join each element's dF_z, dF_x before the sums,
      so they enter thrust, torque and flap power as Eq 16's forces do. The histories' C_L,
      C_D, C_z, C_x stay those of the polar (Eq 15);
    - ``pitch_axis_frac``: x0 [-] (``geometry.pitch_axis_frac``); ``cop_code``: the centre of
      pressure model (:func:`hfwr.physics.aero.hinge_moment.centre_of_pressure_code`);
    - ``reynolds_range``: also return the (min, max) Re per point;
    - ``extra_history``: also return EXTRA_HISTORY_FIELDS per element and sample; the hinge
      moment is :func:`hfwr.physics.aero.hinge_moment.element_hinge_moment_scalar` with the
      translational normal force dF_x sin phi + dF_z cos phi of Eq 16.

    - ``lanes``: with a Dickinson polar and every option above off, take the vectorised
      kernel (:mod:`hfwr.physics.aero.lanes`: the same numbers bit for bit, five to seven
      times faster); False keeps the scalar kernel (the benchmarks' baseline, the tests'
      reference).

    With every option off this is :func:`span_sums`, bit for bit.
    """
    code, params, t_alpha, t_cl, t_cd = polar_args
    terms = (TERM_ROTATIONAL if rotational else 0) | (TERM_ADDED_MASS if added_mass else 0)
    n_p, n_t = beta.shape
    if terms and (rates is None or rates.shape != (3, n_p, n_t)):
        raise ValueError(f"rates must have shape (3, {n_p}, {n_t}) for the unsteady terms")
    plain = hist is None and not terms and not reynolds_range and not extra_history
    if lanes and plain and code in LANE_CODES:
        args = (r, chord, dr, float(hinge_offset), float(n_wings), float(rho), hub_inflow)
        thrust, torque, flap, ok = sums_lanes(
            *args, float(psi), omega, v_i, beta, beta_dot, phi, code == CODE_DICKINSON_ODD
        )
        if not ok.all():  # the points outside the branch-free range: the scalar kernel
            redo = np.flatnonzero(~ok)
            fixed = cycle_sums(
                *args, psi, omega[redo], v_i[redo], beta[redo], beta_dot[redo], phi[redo],
                polar_args, nu=nu, lanes=False,
            )  # fmt: skip
            thrust[redo], torque[redo], flap[redo] = fixed.thrust, fixed.torque, fixed.flap_power
        return CycleSums(thrust, torque, flap, None, None)
    re_table = _re_table(code, params)
    re_range = np.empty((n_p, 2)) if reynolds_range else None
    extra = np.empty((len(EXTRA_HISTORY_FIELDS), n_p, r.size, n_t)) if extra_history else None
    thrust, torque, flap = _kernel(
        r, chord, dr, float(hinge_offset), float(n_wings), float(rho), hub_inflow, float(psi),
        omega, v_i, beta, beta_dot, phi, code, params, t_alpha, t_cl, t_cd, hist is not None,
        np.empty((1, 1, 1, 1)) if hist is None else hist, float(nu), re_table,
        np.ascontiguousarray(rates) if terms else None, terms, float(pitch_axis_frac),
        int(cop_code), re_range, extra,
    )
    return CycleSums(thrust, torque, flap, re_range, extra)


# --------------------------------------------------------------------------- tangents

#: the directions :func:`cycle_tangents` differentiates in (first axis of its derivatives):
#: the unknowns of the equilibrium, Omega [rad/s], v_i [m/s] and f [Hz]
TANGENT_DIRECTIONS: tuple[str, ...] = ("omega", "v_i", "f")


@njit(cache=True)
def _tangent_kernel(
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
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    nu: float,
    re_table: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """The compiled loop behind :func:`cycle_tangents`: (sums (3, P, T), tangents (3, 3, P,
    T)), quantities (thrust, torque, flap power) first, then directions (TANGENT_DIRECTIONS).

    Forward mode through :func:`element_partials_scalar`: the relative wind moves with
    dW_x/dOmega = -(e + r cos beta), dW_z/dv_i = -cos beta and dW_z/df = -r beta_dot / f
    (beta and phi depend on the phase only, beta_dot is proportional to f); the flap power's
    own factor beta_dot adds -dF_z r beta_dot / f in f."""
    n_p, n_t = beta.shape
    n_e = r.size
    vx, vy, vz = hub_inflow[0], hub_inflow[1], hub_inflow[2]
    sin_psi, cos_psi = math.sin(psi), math.cos(psi)
    sums = np.empty((3, n_p, n_t))
    tan = np.empty((3, 3, n_p, n_t))
    for p in range(n_p):
        om, vi = omega[p], v_i[p]
        inv_f = 1.0 / f[p] if f[p] > 0.0 else 0.0
        for t in range(n_t):
            b, b_dot, ph = beta[p, t], beta_dot[p, t], phi[p, t]
            cb, sb = math.cos(b), math.sin(b)
            b_dot_f = b_dot * inv_f  # d beta_dot / d f
            s_z = s_x = s_f = 0.0
            z_om = z_v = z_f = x_om = x_v = x_f = p_om = p_v = p_f = 0.0
            for k in range(n_e):
                rk = r[k]
                w_x, _, w_z = velocity_scalar(
                    rk, hinge_offset, om, cb, sb, b_dot, vi, vx, vy, vz, sin_psi, cos_psi
                )
                alpha = effective_aoa_scalar(ph, inflow_angle_scalar(w_x, w_z))
                if code != CODE_TABLE_RE:  # a 1-D polar (inline, as in _kernel)
                    c_l, c_d, dcl, dcd = polar_tangent_scalar(
                        code, params, t_alpha, t_cl, t_cd, alpha
                    )
                    dcl_re = dcd_re = 0.0
                else:
                    re = reynolds_number_scalar(w_x, w_z, chord[k], nu)
                    c_l, c_d, dcl, dcd, dcl_re, dcd_re = tabulated_re_tangent_scalar(
                        alpha, re, re_table, t_alpha, t_cl, t_cd
                    )
                cos_bs, sin_bs = inflow_direction_scalar(w_x, w_z)
                f_z, f_x, z_wx, z_wz, x_wx, x_wz = element_partials_scalar(
                    c_l, c_d, dcl, dcd, dcl_re, dcd_re, cos_bs, sin_bs, w_x, w_z, rho,
                    chord[k], dr[k],
                )
                radius = hinge_offset + rk * cb
                lever = rk * b_dot
                # dF in each direction (Omega, v_i, f) from dW_x, dW_z
                fz_om, fx_om = -radius * z_wx, -radius * x_wx
                fz_v, fx_v = -cb * z_wz, -cb * x_wz
                fz_f, fx_f = -rk * b_dot_f * z_wz, -rk * b_dot_f * x_wz
                s_z += f_z * cb
                z_om += fz_om * cb
                z_v += fz_v * cb
                z_f += fz_f * cb
                s_x += f_x * radius
                x_om += fx_om * radius
                x_v += fx_v * radius
                x_f += fx_f * radius
                s_f -= f_z * lever
                p_om -= fz_om * lever
                p_v -= fz_v * lever
                p_f -= fz_f * lever + f_z * rk * b_dot_f
            sums[0, p, t] = n_wings * s_z
            sums[1, p, t] = n_wings * s_x
            sums[2, p, t] = n_wings * s_f
            tan[0, 0, p, t], tan[0, 1, p, t], tan[0, 2, p, t] = (
                n_wings * z_om, n_wings * z_v, n_wings * z_f
            )
            tan[1, 0, p, t], tan[1, 1, p, t], tan[1, 2, p, t] = (
                n_wings * x_om, n_wings * x_v, n_wings * x_f
            )
            tan[2, 0, p, t], tan[2, 1, p, t], tan[2, 2, p, t] = (
                n_wings * p_om, n_wings * p_v, n_wings * p_f
            )
    return sums, tan


class CycleTangents(NamedTuple):
    """What :func:`cycle_tangents` returns: ``thrust``, ``torque``, ``flap_power`` of all wings
    per time sample (P, T) [N, N m, W] as :func:`span_sums` gives them, and their derivatives
    (3, P, T) in (Omega [rad/s], v_i [m/s], f [Hz]) (TANGENT_DIRECTIONS), e.g. ``d_thrust[0]``
    = dT/dOmega [N s/rad]."""

    thrust: FloatArray
    torque: FloatArray
    flap_power: FloatArray
    d_thrust: FloatArray
    d_torque: FloatArray
    d_flap_power: FloatArray


def cycle_tangents(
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
    polar_args: tuple[int, FloatArray, FloatArray, FloatArray, FloatArray],
    *,
    nu: float,
    lanes: bool = True,
) -> CycleTangents:
    """Thrust, torque and flap power per time sample (as :func:`span_sums`, Eqs 1-2, 13-16)
    and their exact derivatives in (Omega, v_i, f), in one pass (forward mode, three tangent
    directions; issue 16).

    Arguments as :func:`cycle_sums` (the flapping frequency ``f`` [Hz] per point added after
    ``v_i``: beta_dot is proportional to it, beta and phi are not). The polar's slopes are those
    of :mod:`hfwr.physics.aero.tangents` (one-sided at its jumps and kinks). The unsteady
    terms of :func:`cycle_sums` are not differentiated here: a caller with them on takes the
    derivatives otherwise (finite differences). ``lanes`` as :func:`cycle_sums`' (a Dickinson
    polar: the vectorised kernel, the same numbers bit for bit).
    """
    code, params, t_alpha, t_cl, t_cd = polar_args
    if lanes and code in LANE_CODES:
        args = (r, chord, dr, float(hinge_offset), float(n_wings), float(rho), hub_inflow)
        sums, tan, ok = tangents_lanes(
            *args, float(psi), omega, v_i, f, beta, beta_dot, phi, code == CODE_DICKINSON_ODD
        )
        if not ok.all():  # the points outside the branch-free range: the scalar kernel
            redo = np.flatnonzero(~ok)
            fixed = cycle_tangents(
                *args, psi, omega[redo], v_i[redo], f[redo], beta[redo], beta_dot[redo],
                phi[redo], polar_args, nu=nu, lanes=False,
            )  # fmt: skip
            sums[:, redo] = (fixed.thrust, fixed.torque, fixed.flap_power)
            tan[:, :, redo] = (fixed.d_thrust, fixed.d_torque, fixed.d_flap_power)
        return CycleTangents(sums[0], sums[1], sums[2], tan[0], tan[1], tan[2])
    re_table = _re_table(code, params)
    sums, tan = _tangent_kernel(
        r, chord, dr, float(hinge_offset), float(n_wings), float(rho), hub_inflow, float(psi),
        omega, v_i, f, beta, beta_dot, phi, code, params, t_alpha, t_cl, t_cd, float(nu),
        re_table,
    )
    return CycleTangents(sums[0], sums[1], sums[2], tan[0], tan[1], tan[2])
