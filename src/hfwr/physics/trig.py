"""atan2, sin and cos as inlined polynomials for the compiled kernels (issue 16).

The cycle kernels spend most of a sample in libm's atan2 (Eq 1) and in the sin and cos of the
Dickinson polar: calls of 10-20 ns each that LLVM can neither inline nor interleave with the
element's other arithmetic (benchmarks/RESULTS.md, ninth run). These functions compute the
same values with a range reduction and a polynomial each, in straight-line code that LLVM
inlines into the loop:

- :func:`atan2_scalar`: |y|/|x| (or its inverse) into [0, 1], then into |z| <= tan(pi/8) by
  atan(t) = pi/4 + atan((t - 1)/(t + 1)), atan(z) = z + z^3 P(z^2) with P of degree 10, and the
  octant restored; signed zeros and the quadrants as libm's atan2 (C99 Annex F), infinities
  and NaN passed to libm;
- :func:`sincos_scalar`: x - k pi/2 with pi/2 in three parts (Cody and Waite; exact products
  for |k| < 2^20), sin r = r + r^3 S(r^2), cos r = 1 - r^2/2 + r^4 C(r^2) with S, C of degree
  5 on |r| <= pi/4, and the quadrant k mod 4; |x| >= 1e5 (and NaN, infinities) is passed to
  libm.

The coefficients come from ``tools/trig_coefficients.py`` (least squares at Chebyshev nodes in
60-digit arithmetic, each polynomial within 2^-56 relative of its function). The functions'
error against libm is measured in tests/test_trig.py: at most 3 units in the last place for
atan2 and 2 for sin and cos on the kernels' arguments (libm is itself within 1 ulp), so a
kernel's sums move by about 1e-16 relative.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["REDUCE_MAX", "atan2_lanes", "atan2_scalar", "sincos_lanes", "sincos_scalar"]

# tools/trig_coefficients.py
_ATAN_P = (
    -0.33333333333333187, 0.19999999999951815, -0.14285714280044026, 0.11111110776759447,
    -0.09090897585414695, 0.07692057439988456, -0.06663075229586649, 0.05847696323165607,
    -0.05038499894536994, 0.03804554892856584, -0.017887779925664465,
)  # fmt: skip
_SIN_S = (
    -0.1666666666666663, 0.008333333333322219, -0.00019841269829682216,
    2.7557313655329285e-06, -2.5050753161004457e-08, 1.5896542207786722e-10,
)  # fmt: skip
_COS_C = (
    0.041666666666666595, -0.001388888888887362, 2.4801587289206567e-05,
    -2.7557314281167143e-07, 2.0875714493184434e-09, -1.135923037716418e-11,
)  # fmt: skip
_PIO2_1, _PIO2_2, _PIO2_3 = 1.5707963267341256, 6.077100506303966e-11, 2.0222662487959506e-21
_TWO_OVER_PI = 0.6366197723675814
_PI, _PI_2, _PI_4 = 3.141592653589793, 1.5707963267948966, 0.7853981633974483
_TAN_PI_8 = 0.41421356237309503
REDUCE_MAX = 1e5
"""The bound on abs(x) [rad] below which :func:`sincos_lanes`' three-part reduction is exact."""


@njit(cache=True, inline="always")
def _atan_poly(z2: float) -> float:
    """P(z^2) of atan(z) = z + z^3 P(z^2) (Horner)."""
    c = _ATAN_P
    p = c[10]
    p = p * z2 + c[9]
    p = p * z2 + c[8]
    p = p * z2 + c[7]
    p = p * z2 + c[6]
    p = p * z2 + c[5]
    p = p * z2 + c[4]
    p = p * z2 + c[3]
    p = p * z2 + c[2]
    p = p * z2 + c[1]
    return p * z2 + c[0]


@njit(cache=True, inline="always")
def atan2_lanes(y: float, x: float) -> float:
    """atan2(y, x) [rad] of finite y, x as :func:`atan2_scalar`, in branch-free form (every
    choice a select, no call), so that LLVM can vectorise a loop over it; the caller checks
    that y and x are finite (infinities and NaN give wrong values here)."""
    ax, ay = abs(x), abs(y)
    swap = ay > ax
    hi = ay if swap else ax
    lo = ax if swap else ay
    t = lo / hi if hi > 0.0 else 0.0  # in [0, 1]
    big = t > _TAN_PI_8
    z = (t - 1.0) / (t + 1.0) if big else t  # |z| <= tan(pi/8)
    z2 = z * z
    r = z + z * z2 * _atan_poly(z2)
    r = _PI_4 + r if big else r
    r = _PI_2 - r if swap else r
    r = _PI - r if math.copysign(1.0, x) < 0.0 else r  # x < 0 or x = -0: the left half plane
    return math.copysign(r, y)


@njit(cache=True, inline="always")
def atan2_scalar(y: float, x: float) -> float:
    """atan2(y, x) [rad] in (-pi, pi], as ``math.atan2`` to within 3 ulp (module
    docstring): the angle of the point (x, y) from the positive x axis."""
    if not (abs(x) < math.inf and abs(y) < math.inf):  # infinities and NaN: libm's conventions
        return math.atan2(y, x)
    return atan2_lanes(y, x)


@njit(cache=True, inline="always")
def sincos_lanes(x: float) -> tuple[float, float]:
    """(sin x, cos x) [-] of x [rad] below :data:`REDUCE_MAX` in magnitude, as
    :func:`sincos_scalar`, in branch-free form (the quadrant and sin(+-0) = +-0 by selects, no
    call), so that LLVM can vectorise a loop over it; the caller checks the range (larger
    arguments, infinities and NaN give wrong values here)."""
    k = math.floor(x * _TWO_OVER_PI + 0.5)
    r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_3  # |r| <= pi/4 (+ rounding)
    r2 = r * r
    s, c = _SIN_S, _COS_C
    ps = ((((s[5] * r2 + s[4]) * r2 + s[3]) * r2 + s[2]) * r2 + s[1]) * r2 + s[0]
    pc = ((((c[5] * r2 + c[4]) * r2 + c[3]) * r2 + c[2]) * r2 + c[1]) * r2 + c[0]
    sin_r = r + r * r2 * ps
    cos_r = (1.0 - 0.5 * r2) + r2 * r2 * pc
    q = int(k) & 3  # sin, cos of x = (sin_r, cos_r) turned by q quarter turns
    odd = (q & 1) == 1
    s_q = cos_r if odd else sin_r
    c_q = sin_r if odd else cos_r
    sin_x = -s_q if (q & 2) == 2 else s_q
    return (x if x == 0.0 else sin_x), (-c_q if ((q + 1) & 2) == 2 else c_q)  # sin(-0) = -0


@njit(cache=True, inline="always")
def sincos_scalar(x: float) -> tuple[float, float]:
    """(sin x, cos x) [-] of x [rad], each as ``math.sin``, ``math.cos`` to within
    2 ulp (module docstring)."""
    if not abs(x) < REDUCE_MAX:  # large, infinite or NaN: libm's reduction
        return math.sin(x), math.cos(x)
    return sincos_lanes(x)
