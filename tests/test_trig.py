"""hfwr.physics.trig against libm (issue 16): the kernels' atan2, sin and cos.

Errors in units in the last place (ulp) of libm's value, on a few million arguments of the
kinds the kernels meet (normal, spread over 16 decades, next to the octant and quadrant
boundaries where the reductions switch) and by hypothesis; IEEE special values exactly as
libm (signed zeros, infinities, NaN).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from hfwr.physics.trig import atan2_scalar, sincos_scalar

ATAN2_ULP = 3.0
SINCOS_ULP = 2.0


@njit(cache=False)
def _atan2_both(y, x, ours, libm):  # type: ignore[no-untyped-def]
    for i in range(y.size):
        ours[i] = atan2_scalar(y[i], x[i])
        libm[i] = math.atan2(y[i], x[i])


@njit(cache=False)
def _sincos_both(x, ours, libm):  # type: ignore[no-untyped-def]
    for i in range(x.size):
        ours[0, i], ours[1, i] = sincos_scalar(x[i])
        libm[0, i], libm[1, i] = math.sin(x[i]), math.cos(x[i])


def _ulps(ours: np.ndarray, libm: np.ndarray) -> np.ndarray:
    return np.where(ours == libm, 0.0, np.abs(ours - libm) / np.spacing(np.abs(libm)))


def _atan2_ulps(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    ours, libm = np.empty(y.size), np.empty(y.size)
    _atan2_both(y, x, ours, libm)
    return _ulps(ours, libm)


def _sincos_ulps(x: np.ndarray) -> np.ndarray:
    ours, libm = np.empty((2, x.size)), np.empty((2, x.size))
    _sincos_both(x, ours, libm)
    return _ulps(ours, libm)


RNG = np.random.default_rng(16)
N = 1_000_000


@pytest.mark.parametrize(
    "case",
    ["normal", "sixteen decades", "near the octants", "axes and diagonals"],
)
def test_atan2_is_within_3_ulp_of_libm(case: str) -> None:
    sign = np.sign(RNG.normal(size=(2, N)))
    if case == "normal":
        y, x = RNG.normal(size=(2, N))
    elif case == "sixteen decades":
        y, x = RNG.normal(size=(2, N)) * 10.0 ** RNG.uniform(-8, 8, (2, N))
    elif case == "near the octants":  # |y|/|x| next to tan(pi/8), 1 and tan(3 pi/8)
        t = RNG.choice([math.tan(math.pi / 8), 1.0, math.tan(3 * math.pi / 8)], N)
        y, x = sign[0] * t * (1.0 + RNG.normal(size=N) * 1e-9), sign[1] * np.ones(N)
    else:  # on the axes and the diagonals, exactly
        y = sign[0] * RNG.choice([0.0, 1.0, 2.5], N)
        x = sign[1] * RNG.choice([0.0, 1.0, 2.5], N)
    u = _atan2_ulps(y, x)
    assert u.max() <= ATAN2_ULP
    assert u.mean() < 0.5  # most are libm's value or its neighbour


@pytest.mark.parametrize(
    "case",
    ["the polar's arguments", "a few turns", "next to k pi/2", "up to 1e5"],
)
def test_sin_and_cos_are_within_2_ulp_of_libm(case: str) -> None:
    if case == "the polar's arguments":  # Dickinson: (2.13 alpha - 7.2 deg) over a turn
        x = RNG.uniform(-4.0, 8.0, N)
    elif case == "a few turns":
        x = RNG.uniform(-50.0, 50.0, N)
    elif case == "next to k pi/2":  # the quadrant switches; sin or cos is tiny there
        x = np.round(RNG.uniform(-40, 40, N)) * (math.pi / 2) + RNG.normal(size=N) * 1e-9
    else:
        x = RNG.uniform(-1e5, 1e5, N)
    u = _sincos_ulps(x)
    assert u.max() <= SINCOS_ULP
    assert u.mean() < 0.5


@settings(deadline=None)  # the first example compiles the dispatch
@given(
    st.floats(allow_nan=False, allow_infinity=False, width=64),
    st.floats(allow_nan=False, allow_infinity=False, width=64),
)
def test_atan2_of_any_finite_pair_is_within_3_ulp(y: float, x: float) -> None:
    want = math.atan2(y, x)
    got = atan2_scalar(y, x)
    assert got == want or abs(got - want) <= ATAN2_ULP * math.ulp(want)


@settings(deadline=None)
@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False))
def test_sincos_of_any_argument_is_within_2_ulp(x: float) -> None:
    s, c = sincos_scalar(x)
    for got, want in ((s, math.sin(x)), (c, math.cos(x))):
        assert got == want or abs(got - want) <= SINCOS_ULP * math.ulp(want)


SPECIAL = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e308, -1e308, math.inf, -math.inf, math.nan]


@pytest.mark.parametrize("y", SPECIAL)
@pytest.mark.parametrize("x", SPECIAL)
def test_atan2_special_values_are_libms(y: float, x: float) -> None:
    got, want = atan2_scalar(y, x), math.atan2(y, x)
    if math.isnan(want):
        assert math.isnan(got)
    elif want == 0.0 or math.isinf(x) or math.isinf(y):  # signed zeros, infinities: exact
        assert got == want and math.copysign(1.0, got) == math.copysign(1.0, want)
    else:
        assert abs(got - want) <= ATAN2_ULP * math.ulp(want)


@pytest.mark.parametrize("x", [0.0, -0.0, 5e-324, -5e-324, 1e5, -1e5, 1e300, math.inf, math.nan])
def test_sincos_special_values_are_libms(x: float) -> None:
    s, c = sincos_scalar(x)
    if math.isinf(x) or math.isnan(x):
        assert math.isnan(s) and math.isnan(c)
        return
    assert s == pytest.approx(math.sin(x), rel=0, abs=SINCOS_ULP * math.ulp(math.sin(x)))
    assert math.copysign(1.0, s) == math.copysign(1.0, math.sin(x))  # sin(-0) = -0
    assert c == pytest.approx(math.cos(x), rel=0, abs=SINCOS_ULP * math.ulp(math.cos(x)))
