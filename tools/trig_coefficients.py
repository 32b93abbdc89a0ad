"""Derive the polynomial coefficients of :mod:`hfwr.physics.trig` (a development tool).

Needs mpmath (``pip install mpmath``; not a dependency of hfwr). Each polynomial is fitted by
weighted least squares at 400 Chebyshev nodes of its interval, in 60-digit arithmetic, to the
relative error of the function it serves, and printed as float64 literals (repr: the shortest
string that reads back to the same double). The degree is the smallest whose fitted
polynomial, evaluated exactly, is within 2**-56 relative of the function on a 4000-point grid;
the rounding of the evaluation in float64 then dominates (tests/test_trig.py measures the whole
function against libm in ulps).

- atan(z) = z + z**3 P(z**2) on |z| <= tan(pi/8);
- sin(r) = r + r**3 S(r**2) and cos(r) = 1 - r**2/2 + r**4 C(r**2) on |r| <= pi/4;
- pi/2 split into three doubles for the argument reduction (Cody and Waite): the first two
  with 33 significant bits, so that k * each is exact for |k| < 2**20.
"""

from __future__ import annotations

import mpmath as mp

mp.mp.dps = 60


def fit(target, weight, lo, hi, degree):  # type: ignore[no-untyped-def]
    """Least squares of sum c_i s**i to target(s), weighted, at Chebyshev nodes of [lo, hi]."""
    n = 400
    nodes = [lo + (hi - lo) * (1 - mp.cos(mp.pi * (j + 0.5) / n)) / 2 for j in range(n)]
    a = mp.matrix(n, degree + 1)
    b = mp.matrix(n, 1)
    for i, s in enumerate(nodes):
        w = weight(s)
        for j in range(degree + 1):
            a[i, j] = w * s**j
        b[i] = w * target(s)
    coeffs = mp.lu_solve(a.T * a, a.T * b)
    return [coeffs[j] for j in range(degree + 1)]


def max_rel(fn, approx, lo, hi):  # type: ignore[no-untyped-def]
    grid = [lo + (hi - lo) * mp.mpf(j) / 4000 for j in range(1, 4001)]
    return max(abs(approx(x) / fn(x) - 1) for x in grid)


def poly(c, s):  # type: ignore[no-untyped-def]
    return sum(ci * s**i for i, ci in enumerate(c))


def split(x, bits):  # type: ignore[no-untyped-def]
    """x rounded to ``bits`` significant bits."""
    m, e = mp.frexp(x)
    return mp.ldexp(mp.nint(mp.ldexp(m, bits)), e - bits)


def main() -> None:
    tol = mp.mpf(2) ** -56
    zmax = mp.tan(mp.pi / 8)
    for deg in range(4, 16):  # atan
        c = fit(lambda s: (mp.atan(mp.sqrt(s)) - mp.sqrt(s)) / mp.sqrt(s) ** 3,
                lambda s: mp.sqrt(s) ** 2, mp.mpf(0), zmax**2, deg)
        c = [mp.mpf(float(x)) for x in c]
        err = max_rel(mp.atan, lambda z, c=c: z + z**3 * poly(c, z * z), mp.mpf(0), zmax)
        if err < tol:
            print(f"ATAN_P = {tuple(float(x) for x in c)!r}  # max rel {float(err):.2e}")
            break
    rmax = mp.pi / 4
    for deg in range(3, 12):  # sin
        c = fit(lambda s: (mp.sin(mp.sqrt(s)) - mp.sqrt(s)) / mp.sqrt(s) ** 3,
                lambda s: s, mp.mpf(0), rmax**2, deg)
        c = [mp.mpf(float(x)) for x in c]
        err = max_rel(mp.sin, lambda r, c=c: r + r**3 * poly(c, r * r), mp.mpf(0), rmax)
        if err < tol:
            print(f"SIN_S = {tuple(float(x) for x in c)!r}  # max rel {float(err):.2e}")
            break
    for deg in range(3, 12):  # cos
        c = fit(lambda s: (mp.cos(mp.sqrt(s)) - 1 + s / 2) / s**2,
                lambda s: s**2, mp.mpf(0), rmax**2, deg)
        c = [mp.mpf(float(x)) for x in c]
        err = max_rel(mp.cos, lambda r, c=c: 1 - r * r / 2 + r**4 * poly(c, r * r), mp.mpf(0), rmax)
        if err < tol:
            print(f"COS_C = {tuple(float(x) for x in c)!r}  # max rel {float(err):.2e}")
            break
    half_pi = mp.pi / 2
    p1 = split(half_pi, 33)
    p2 = split(half_pi - p1, 33)
    p3 = mp.mpf(float(half_pi - p1 - p2))
    print(f"PIO2 = {(float(p1), float(p2), float(p3))!r}")
    print(f"TWO_OVER_PI = {float(2 / mp.pi)!r}")
    print(f"PI, PI/2, PI/4 = {float(mp.pi)!r}, {float(mp.pi / 2)!r}, {float(mp.pi / 4)!r}")
    print(f"TAN_PI_8 = {float(zmax)!r}")


if __name__ == "__main__":
    main()
