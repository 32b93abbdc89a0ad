"""Exact derivatives of the blade-element chain (issue 16, phase B): the polars' slopes and
the element forces' partial derivatives in the relative wind, for forward-mode tangents in the
cycle kernel (:func:`hfwr.physics.aero.kernel.cycle_tangents`).

Each function returns the value the scalar function it differentiates returns (computed by
that function, so the values are the same) and its derivatives:

- :func:`polar_tangent_scalar`: (C_L, C_D, dC_L/dalpha, dC_D/dalpha) of every 1-D polar of
  :func:`hfwr.physics.aero.coefficients.polar_scalar` [-, -, 1/rad, 1/rad];
- :func:`tabulated_re_tangent_scalar`: the (alpha, Re) table's C_L, C_D and their derivatives
  in alpha [1/rad] and in ln Re [-] (bilinear: the slopes of the cell used);
- :func:`element_partials_scalar`: Eq 16's dF_z, dF_x [N] and their partial derivatives in
  W_x and W_z [N s/m], through Eq 1 (beta*), Eq 2 (alpha*), the polar and Eq 15.

Where a formula is only piecewise smooth the derivative is that of the piece the value comes
from: the Dickinson "odd" extension's folds at 0, +-90 and 180 deg (C_L jumps there; its slope
is the slope of the side the value is taken on), a table's knots (the slope of the segment
to the right; 0 outside the table, where the end value is held). The solvers keep their
bracketing fallback for the points that sit on a jump.

Derivation (docs/model.md, "Solvers"). With beta* = atan2(-W_z, -W_x) and |W|^2 = W_x^2 +
W_z^2: d beta*/dW_x = -W_z/|W|^2, d beta*/dW_z = W_x/|W|^2, alpha* = phi - beta*. Eq 15 with
c = cos beta*, s = sin beta*:

    dC_z = (C_L' c - C_D' s) d alpha - C_x d beta*,   dC_x = (C_D' c + C_L' s) d alpha + C_z d beta*

and Eq 16, dF = q C with q = rho |W|^2 c dr / 2, gives with K = rho c dr, u = dC_z/dalpha + C_x,
w = dC_x/dalpha - C_z (and B_z, B_x the derivatives of C_z, C_x in ln Re at fixed beta*, for
an (alpha, Re) polar; ln Re changes by (W . dW)/|W|^2):

    dF_z/dW_x = K (W_x (C_z + B_z/2) + u W_z/2),   dF_z/dW_z = K (W_z (C_z + B_z/2) - u W_x/2)
    dF_x/dW_x = K (W_x (C_x + B_x/2) + w W_z/2),   dF_x/dW_z = K (W_z (C_x + B_x/2) - w W_x/2)

(the factor 1/|W|^2 of the angle derivatives cancels against q: no division, and still air
gives 0).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hfwr.physics.aero.blade_element import element_forces_scalar, force_coefficients_scalar
from hfwr.physics.aero.coefficients import (
    _DLS_CD_AMP,
    _DLS_CD_FREQ,
    _DLS_CL_AMP,
    _DLS_CL_FREQ,
    CODE_DICKINSON_ODD,
    CODE_DICKINSON_RAW,
    CODE_LINEAR,
    CODE_SINUSOIDAL,
    _dickinson_fit_parts,
    dickinson_fit_parts_lanes,
    linear_scalar,
    odd_extension,
    odd_extension_lanes,
    sinusoidal_scalar,
    tabulated_scalar,
)
from hfwr.physics.aero.reynolds_table import _bracket, tabulated_re_scalar

__all__ = [
    "dickinson_tangent_lanes",
    "dickinson_tangent_scalar",
    "element_partials_scalar",
    "polar_tangent_scalar",
    "tabulated_re_tangent_scalar",
]

FloatArray = NDArray[np.float64]

_TWO_PI = 2.0 * math.pi
# d/d alpha [1/rad] of C_L = a + b sin(x_l), C_D = c - d cos(x_d), x = (freq a_deg - phase) rad
_CL_SLOPE = _DLS_CL_AMP * _DLS_CL_FREQ
_CD_SLOPE = _DLS_CD_AMP * _DLS_CD_FREQ


@njit(cache=True)
def _dickinson_fit_with_slopes(alpha_deg: float) -> tuple[float, float, float, float]:
    """The raw Dickinson fit at alpha [deg], (C_L, C_D) as ``_dickinson_fit_deg`` gives them,
    and its slopes d/d alpha [1/rad], from one ``_dickinson_fit_parts``."""
    cl, cd, cos_l, sin_d = _dickinson_fit_parts(alpha_deg)
    return cl, cd, _CL_SLOPE * cos_l, _CD_SLOPE * sin_d


@njit(cache=True)
def dickinson_tangent_scalar(alpha: float, odd: bool) -> tuple[float, float, float, float]:
    """(C_L, C_D, dC_L/dalpha, dC_D/dalpha) of the Dickinson fit at alpha [rad]
    (``dickinson_scalar`` of :mod:`hfwr.physics.aero.coefficients`). Under ``odd`` the fold
    a' = |wrapped| or 180 deg - |wrapped| has slope s or -s (s = sign of the wrapped angle), and
    C_L = s (+-1) CL_fit(a'), so dC_L/dalpha = CL_fit'(a') and dC_D/dalpha = (+-s) CD_fit'(a')."""
    angle, factor = odd_extension(alpha, odd)
    cl_fit, cd_fit, dcl_fit, dcd_fit = _dickinson_fit_with_slopes(angle)
    return factor * cl_fit, cd_fit, dcl_fit, factor * dcd_fit


@njit(cache=True, inline="always")
def dickinson_tangent_lanes(alpha: float, odd: bool) -> tuple[float, float, float, float, bool]:
    """:func:`dickinson_tangent_scalar` in branch-free form for vectorised loops, and whether
    alpha is in range (as ``hfwr.physics.aero.coefficients.dickinson_lanes``: where it is
    not, the caller takes the scalar path)."""
    angle, factor, ok_fold = odd_extension_lanes(alpha, odd)
    cl, cd, cos_l, sin_d, ok = dickinson_fit_parts_lanes(angle)
    return factor * cl, cd, _CL_SLOPE * cos_l, factor * (_CD_SLOPE * sin_d), ok & ok_fold


@njit(cache=True)
def _interp_slope(x: float, xp: FloatArray, fp: FloatArray) -> float:
    """d/dx of :func:`hfwr.physics.aero.coefficients._interp` (numpy.interp): the slope of the
    segment [xp[j], xp[j+1]) that holds x (at a knot the one to its right, at the last node the
    last segment), 0 outside the nodes (end values held) or for NaN."""
    n = xp.size
    if not (xp[0] <= x <= xp[n - 1]):
        return 0.0
    j = min(int(np.searchsorted(xp, x, side="right")) - 1, n - 2)
    return float((fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]))


@njit(cache=True, inline="always")
def polar_tangent_scalar(
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    alpha: float,
) -> tuple[float, float, float, float]:
    """(C_L, C_D, dC_L/dalpha, dC_D/dalpha) [-, -, 1/rad, 1/rad] at alpha [rad] of the 1-D
    polar ``code`` (arguments as :func:`hfwr.physics.aero.coefficients.polar_scalar`, whose
    values these are)."""
    if code == CODE_DICKINSON_ODD:
        return dickinson_tangent_scalar(alpha, True)
    if code == CODE_DICKINSON_RAW:
        return dickinson_tangent_scalar(alpha, False)
    if code == CODE_SINUSOIDAL:
        cl, cd = sinusoidal_scalar(alpha, params[0], params[1], params[2])
        s2 = math.sin(2.0 * alpha)
        return cl, cd, 2.0 * params[0] * math.cos(2.0 * alpha), (params[2] - params[1]) * s2
    if code == CODE_LINEAR:
        cl, cd = linear_scalar(alpha, params[0], params[1])
        return cl, cd, params[0], 0.0
    cl, cd = tabulated_scalar(alpha, t_alpha, t_cl, t_cd)
    a = (alpha + math.pi) % _TWO_PI - math.pi
    return cl, cd, _interp_slope(a, t_alpha, t_cl), _interp_slope(a, t_alpha, t_cd)


@njit(cache=True)
def _row_slope(
    values: FloatArray, base: int, i: int, ta: float, inv_h: float
) -> tuple[float, float]:
    """(value, d/dalpha) of one Reynolds row of the table at cell i, fraction ta; ``inv_h`` =
    1 / the cell's width [1/rad], 0 where alpha is held at an end node (no cell: slope 0)."""
    v = values[base + i]
    if inv_h == 0.0:
        return float(v), 0.0
    d = values[base + i + 1] - v
    return float(v + ta * d), float(d * inv_h)


@njit(cache=True)
def tabulated_re_tangent_scalar(
    alpha: float,
    re: float,
    re_table: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
) -> tuple[float, float, float, float, float, float]:
    """(C_L, C_D, dC_L/dalpha [1/rad], dC_D/dalpha [1/rad], dC_L/dlnRe, dC_D/dlnRe) of the
    (alpha, Re) table (:func:`hfwr.physics.aero.reynolds_table.tabulated_re_scalar`, whose
    values these are): the slopes of the bilinear cell used, one-sided (the cell above) on a
    node line, 0 in a variable held at an end node."""
    cl, cd = tabulated_re_scalar(alpha, re, re_table, t_alpha, t_cl, t_cd)
    if math.isnan(cl) or math.isnan(cd):
        return cl, cd, math.nan, math.nan, math.nan, math.nan
    a = alpha if -math.pi <= alpha < math.pi else (alpha + math.pi) % _TWO_PI - math.pi
    n_a = t_alpha.size
    i, ta = _bracket(t_alpha, 0, n_a, a, re_table[0])
    n_r = re_table.size - 2
    x = math.log(re) if re > 0.0 else re_table[2]
    j, tr = _bracket(re_table, 2, n_r, x, re_table[1])
    inv_ha = 1.0 / (t_alpha[i + 1] - t_alpha[i]) if t_alpha[0] <= a < t_alpha[n_a - 1] else 0.0
    cl0, s_cl0 = _row_slope(t_cl, j * n_a, i, ta, inv_ha)
    cd0, s_cd0 = _row_slope(t_cd, j * n_a, i, ta, inv_ha)
    if not (re_table[2] <= x < re_table[1 + n_r]):  # Re held at an end node
        return cl, cd, s_cl0, s_cd0, 0.0, 0.0
    cl1, s_cl1 = _row_slope(t_cl, (j + 1) * n_a, i, ta, inv_ha)
    cd1, s_cd1 = _row_slope(t_cd, (j + 1) * n_a, i, ta, inv_ha)
    inv_hr = 1.0 / (re_table[3 + j] - re_table[2 + j])
    return (
        cl,
        cd,
        s_cl0 + tr * (s_cl1 - s_cl0),
        s_cd0 + tr * (s_cd1 - s_cd0),
        (cl1 - cl0) * inv_hr,
        (cd1 - cd0) * inv_hr,
    )


@njit(cache=True)
def element_partials_scalar(
    c_l: float,
    c_d: float,
    dcl_da: float,
    dcd_da: float,
    dcl_dlnre: float,
    dcd_dlnre: float,
    cos_bs: float,
    sin_bs: float,
    w_x: float,
    w_z: float,
    rho: float,
    chord: float,
    dr: float,
) -> tuple[float, float, float, float, float, float]:
    """(dF_z, dF_x [N], d dF_z/dW_x, d dF_z/dW_z, d dF_x/dW_x, d dF_x/dW_z [N s/m]) of one
    element (Eqs 1, 2, 15, 16; module docstring) from its polar values and slopes in alpha*
    [1/rad] and ln Re [-] (0 for a 1-D polar), cos beta*, sin beta* and (W_x, W_z) [m/s]."""
    c, s = cos_bs, sin_bs
    c_z, c_x = force_coefficients_scalar(c_l, c_d, c, s)
    f_z, f_x = element_forces_scalar(c_z, c_x, w_x, w_z, rho, chord, dr)
    k = rho * chord * dr
    u = 0.5 * (dcl_da * c - dcd_da * s + c_x)
    w = 0.5 * (dcd_da * c + dcl_da * s - c_z)
    g_z = c_z + 0.5 * (dcl_dlnre * c - dcd_dlnre * s)
    g_x = c_x + 0.5 * (dcd_dlnre * c + dcl_dlnre * s)
    return (
        f_z,
        f_x,
        k * (w_x * g_z + u * w_z),
        k * (w_z * g_z - u * w_x),
        k * (w_x * g_x + w * w_z),
        k * (w_z * g_x - w * w_x),
    )
