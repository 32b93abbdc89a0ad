"""Tests of hfwr.physics.cycle: Eqs 23-25 and the self-consistent mu solver.

Expected values are computed by hand (closed forms written out in the tests) or by an
independent re-implementation of Eq 25 in this file; nothing is taken from the code under test.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hfwr.errors import InputError
from hfwr.physics.cycle import (
    RECENT_MAPS,
    cycle_lift_coefficient,
    solve_mu_fixed_point,
    upstroke_force_coefficient,
    upstroke_fraction,
)

FACTOR = 0.65
FLOOR = 0.05
TOL = 1e-10


def eq25_with_floor(cf: np.ndarray, factor: float = FACTOR, floor: float = FLOOR) -> np.ndarray:
    """Independent Eq 25 along the last axis, bounded below by ``floor`` (the kinematic map G)."""
    cf = np.asarray(cf, float)
    out = np.empty_like(cf)
    for i, row in enumerate(cf.reshape(-1, cf.shape[-1])):
        lo, hi = min(row), max(row)
        out.reshape(-1, cf.shape[-1])[i] = [max(floor, factor * (c - lo) / (hi - lo)) for c in row]
    return out


# --------------------------------------------------------------------------- Eq 23


def test_cycle_lift_coefficient_hand_values() -> None:
    # 0.3 * 1.0 + 0.7 * 2.0 = 1.7 ; 0.8 * (-0.5) + 0.2 * 1.5 = -0.1
    got = cycle_lift_coefficient([1.0, -0.5], [2.0, 1.5], [0.3, 0.8])
    np.testing.assert_allclose(got, [1.7, -0.1], rtol=0, atol=1e-15)


def test_cycle_lift_coefficient_limits_and_broadcast() -> None:
    up = np.array([0.2, -1.0, 3.0])
    down = np.array([1.1, 2.0, -0.4])
    np.testing.assert_array_equal(cycle_lift_coefficient(up, down, 0.0), down)
    np.testing.assert_array_equal(cycle_lift_coefficient(up, down, 1.0), up)
    # scalar mu broadcasts: 0.25 * up + 0.75 * down
    np.testing.assert_allclose(
        cycle_lift_coefficient(up, down, 0.25), [0.875, 1.25, 0.45], rtol=0, atol=1e-15
    )
    # (2, 1) mu against (3,) coefficients -> (2, 3)
    got = cycle_lift_coefficient(up, down, np.array([[0.0], [1.0]]))
    assert got.shape == (2, 3)
    np.testing.assert_array_equal(got, np.vstack([down, up]))


# --------------------------------------------------------------------------- Eq 24


def test_upstroke_force_coefficient_uses_absolute_values() -> None:
    # |cz| + |cx| for every sign combination: all give 0.3 + 0.4 = 0.7
    cz = np.array([0.3, -0.3, 0.3, -0.3])
    cx = np.array([0.4, 0.4, -0.4, -0.4])
    np.testing.assert_allclose(upstroke_force_coefficient(cz, cx), 0.7, rtol=0, atol=1e-15)
    # not |cz + cx|: 1.0 + -1.0 would give 0
    assert float(upstroke_force_coefficient(1.0, -1.0)) == 2.0
    assert float(upstroke_force_coefficient(0.0, 0.0)) == 0.0


# --------------------------------------------------------------------------- Eq 25


def test_upstroke_fraction_hand_values() -> None:
    # lo = 1, hi = 3, span = 2: 0.65 * (c - 1) / 2
    got = upstroke_fraction([1.0, 2.0, 3.0, 1.5])
    np.testing.assert_allclose(got, [0.0, 0.325, 0.65, 0.1625], rtol=0, atol=1e-15)
    # the factor is a parameter
    np.testing.assert_allclose(upstroke_fraction([2.0, 4.0, 3.0], 1.0), [0.0, 1.0, 0.5])


def test_upstroke_fraction_min_zero_max_factor_per_row() -> None:
    cf = np.array([[0.4, 0.9, 0.6, 0.2], [5.0, 1.0, 3.0, 2.0]])
    mu = upstroke_fraction(cf, FACTOR)
    assert mu.shape == cf.shape
    for row_cf, row_mu in zip(cf, mu, strict=True):
        assert row_mu[np.argmin(row_cf)] == 0.0
        assert row_mu[np.argmax(row_cf)] == FACTOR
    # second row by hand: span 4, (c - 1) / 4 * 0.65
    np.testing.assert_allclose(mu[1], [0.65, 0.0, 0.325, 0.1625], rtol=0, atol=1e-15)


def test_upstroke_fraction_axis() -> None:
    cf = np.array([[1.0, 10.0], [3.0, 20.0]])
    # along axis 0 each column is normalised: column 0 -> [0, 0.65], column 1 -> [0, 0.65]
    np.testing.assert_allclose(upstroke_fraction(cf, FACTOR, axis=0), [[0, 0], [0.65, 0.65]])
    # along the last axis each row: [0, 0.65] both
    np.testing.assert_allclose(upstroke_fraction(cf, FACTOR), [[0, 0.65], [0, 0.65]])


@pytest.mark.parametrize(
    "cf",
    [
        [0.7, 0.7, 0.7],
        [1.0],
        [[1.0, 2.0], [3.0, 3.0]],  # one power row without spread is enough to be undefined
    ],
)
def test_upstroke_fraction_raises_without_spread(cf: list[float]) -> None:
    with pytest.raises(InputError, match="Eq 25"):
        upstroke_fraction(cf)


@settings(max_examples=200, deadline=None)
@given(
    cf=hnp.arrays(
        np.float64,
        st.integers(2, 12),
        elements=st.floats(0.0, 100.0, allow_nan=False, allow_subnormal=False),
    ),
    factor=st.floats(0.01, 0.99),
)
def test_upstroke_fraction_property_in_range(cf: np.ndarray, factor: float) -> None:
    if np.ptp(cf) == 0.0:
        with pytest.raises(InputError):
            upstroke_fraction(cf, factor)
        return
    mu = upstroke_fraction(cf, factor)
    # exact bounds: (c - lo) / span lies in [0, 1] and is exactly 1 at the maximum
    assert np.all(mu >= 0.0)
    assert np.all(mu <= factor)
    assert mu[np.argmin(cf)] == 0.0
    assert mu[np.argmax(cf)] == factor
    # the map is monotone: a larger C_f,up never gets a smaller mu
    order = np.argsort(cf, kind="stable")
    assert np.all(np.diff(mu[order]) >= 0.0)


def test_upstroke_fraction_max_is_exactly_factor() -> None:
    # regression: written as factor * (c - lo) / span this gave 0.6500000000000001 here
    cf = [2.991629807367633, 2.9425060163286902]
    mu = upstroke_fraction(cf, 0.65)
    assert mu[0] == 0.65
    assert mu[1] == 0.0


# --------------------------------------------------------------------------- mu fixed point


class LinearCf:
    """Synthetic C_f,up(mu) = a + b mu per point, counting its evaluations."""

    def __init__(self, a: np.ndarray, b: np.ndarray) -> None:
        self.a = np.asarray(a, float)
        self.b = np.asarray(b, float)
        self.calls = 0
        self.mu_seen: list[np.ndarray] = []

    def __call__(self, mu: np.ndarray, idx: np.ndarray) -> np.ndarray:
        self.calls += 1
        self.mu_seen.append(np.array(mu, float))
        return self.a.ravel()[idx] + self.b.ravel()[idx] * mu

    def cf(self, mu: np.ndarray) -> np.ndarray:
        return self.a + self.b * np.asarray(mu, float)


def _solve(model: LinearCf, **kw: float) -> object:
    return solve_mu_fixed_point(
        model,
        model.a.shape,
        factor=FACTOR,
        floor=FLOOR,
        tol=kw.get("tol", TOL),
        maxiter=200,
        damped_steps=8,
    )


def hand_fixed_point() -> np.ndarray:
    """Closed-form fixed point of the (2, 3) model used below.

    Row 0: a = (1, 2, 3), b = (0, 0.1, 0). Point 0 stays the minimum (cf = 1) -> mu = floor,
    point 2 the maximum (cf = 3 > 2.1 >= cf_1) -> mu = 0.65; point 1:
    mu1 = 0.65 (2 + 0.1 mu1 - 1) / 2  =>  mu1 = 0.325 / (1 - 0.0325).
    Row 1: a = (0.5, 0.8, 0.6), b = (0.05, -0.1, 0.2). Guess: point 0 minimum (mu = floor,
    lo = 0.5 + 0.05 * 0.05 = 0.5025), point 1 maximum (mu = 0.65, hi = 0.8 - 0.065 = 0.735);
    point 2: mu2 = 0.65 (0.6 + 0.2 mu2 - lo) / (hi - lo)
    =>  mu2 = 0.65 (0.6 - lo) / (hi - lo) / (1 - 0.65 * 0.2 / (hi - lo)).
    The guess is checked below (cf_2 lies between lo and hi).
    """
    mu1 = 0.325 / (1.0 - 0.0325)
    lo, hi = 0.5 + 0.05 * FLOOR, 0.8 - 0.1 * FACTOR
    span = hi - lo
    mu2 = FACTOR * (0.6 - lo) / span / (1.0 - FACTOR * 0.2 / span)
    cf2 = 0.6 + 0.2 * mu2
    assert lo < cf2 < hi  # the ordering assumed in the closed form holds
    return np.array([[FLOOR, mu1, FACTOR], [FLOOR, FACTOR, mu2]])


def picard(model: LinearCf, n: int = 400) -> np.ndarray:
    """Plain fixed-point iteration of the independent map (a contraction for these slopes)."""
    mu = np.full(model.a.shape, 0.5)
    for _ in range(n):
        mu = eq25_with_floor(model.cf(mu))
    return mu


def test_fixed_point_converges_to_known_solution() -> None:
    model = LinearCf([[1.0, 2.0, 3.0], [0.5, 0.8, 0.6]], [[0.0, 0.1, 0.0], [0.05, -0.1, 0.2]])
    expected = hand_fixed_point()
    # a second, independent route to the same point
    np.testing.assert_allclose(picard(model), expected, rtol=0, atol=1e-12)

    sol = _solve(model)
    assert sol.converged is True
    assert sol.residual <= TOL
    assert sol.mu.shape == (2, 3)
    np.testing.assert_allclose(sol.mu, expected, rtol=0, atol=1e-8)
    assert np.all(sol.mu >= FLOOR) and np.all(sol.mu <= 1.0 - FLOOR)
    # re-evaluating the map at the returned mu moves it by less than tol: it is a fixed point
    assert np.max(np.abs(eq25_with_floor(model.cf(sol.mu)) - sol.mu)) <= TOL
    # the solver never hands the model a stroke split outside [floor, 1 - floor]
    seen = np.concatenate(model.mu_seen)
    assert seen.min() >= FLOOR and seen.max() <= 1.0 - FLOOR
    assert sol.evaluations == model.calls
    assert sol.iterations >= 8  # the damped steps are counted


def test_fixed_point_asks_the_model_once_per_mu() -> None:
    # scipy evaluates the map and the Jacobian at the start before MINPACK asks for both, and
    # the Jacobian is taken where the map was just evaluated: the recent evaluations are
    # reused, so no two of the latest RECENT_MAPS calls are at the same mu
    model = LinearCf([[1.0, 2.0, 3.0], [0.5, 0.8, 0.6]], [[0.0, 0.1, 0.0], [0.05, -0.1, 0.2]])
    sol = _solve(model)
    assert sol.converged
    seen = model.mu_seen
    for i in range(len(seen)):
        for j in range(max(0, i - RECENT_MAPS + 1), i):
            assert not np.array_equal(seen[i], seen[j]), (i, j)
    np.testing.assert_allclose(sol.mu, hand_fixed_point(), rtol=0, atol=1e-8)


def test_fixed_point_constant_cf_is_one_pass() -> None:
    # b = 0: G does not depend on mu, the fixed point is Eq 25 of a, floored
    a = np.array([[0.2, 0.9, 0.55, 0.3]])
    model = LinearCf(a, np.zeros_like(a))
    sol = _solve(model)
    expected = np.maximum(FLOOR, FACTOR * (a - 0.2) / 0.7)
    assert sol.converged
    np.testing.assert_allclose(sol.mu, expected, rtol=0, atol=1e-12)


def test_no_fixed_point_is_reported_unconverged() -> None:
    """Two points, cf_0 = 1 - 2 mu_0, cf_1 = 1.1 - 2 mu_1 (steep, decreasing).

    With two points G(mu) is (floor, 0.65) if cf_0 < cf_1, (0.65, floor) if cf_0 > cf_1 and
    (floor, floor) if they are equal, so a fixed point must be one of these three, and none is:
    - (0.05, 0.65): cf = (0.9, -0.2), so cf_0 > cf_1 and G = (0.65, 0.05);
    - (0.65, 0.05): cf = (-0.3, 1.0), so cf_0 < cf_1 and G = (0.05, 0.65);
    - (0.05, 0.05): cf = (0.9, 1.0), not equal, G = (0.05, 0.65).
    Quantitatively: if max|G(x) - x| = r with G(x) = (f, F) then cf_0(x_0) < cf_1(x_1) needs
    0.9 - 2r < -0.2 + 2r, r > 0.275; G(x) = (F, f) needs -0.3 + 2r > 1.0 - 2r, r > 0.325;
    G(x) = (f, f) needs x_1 - x_0 = 0.05, so r >= 0.025. Every mu has residual >= 0.025.
    """
    model = LinearCf([[1.0, 1.1]], [[-2.0, -2.0]])
    sol = _solve(model)
    assert sol.converged is False
    assert sol.residual > TOL
    assert sol.residual >= 0.025
    # the residual reported is the true one at the returned mu
    true_res = float(np.max(np.abs(eq25_with_floor(model.cf(sol.mu)) - sol.mu)))
    assert sol.residual == pytest.approx(true_res, abs=1e-12)
    assert np.all(sol.mu >= FLOOR) and np.all(sol.mu <= 1.0 - FLOOR)


def test_loose_tolerance_judged_on_full_map() -> None:
    # the same no-fixed-point model stays unconverged even with the loosest allowed tol
    model = LinearCf([[1.0, 1.1]], [[-2.0, -2.0]])
    sol = _solve(model, tol=1e-2)
    assert not sol.converged
    assert sol.residual > 1e-2


# --------------------------------------------------------------------------- Eq 25 variants


def test_upstroke_fraction_floor_and_lenient_flat_rows() -> None:
    cf = np.array([[1.0, 2.0, 3.0], [2.0, 2.0, 2.0]])
    with pytest.raises(InputError):
        upstroke_fraction(cf, FACTOR)
    mu = upstroke_fraction(cf, FACTOR, floor=FLOOR, strict=False)
    np.testing.assert_allclose(mu[0], [FLOOR, 0.5 * FACTOR, FACTOR], rtol=1e-15)
    np.testing.assert_array_equal(mu[1], FLOOR)  # no spread: 0, then the floor


def test_upstroke_fraction_of_candidates_extends_the_range() -> None:
    """A candidate inside the sweep's range is normalised by it; one outside extends it and
    maps to 0 (below) or the factor (above)."""
    cf = np.array([[1.0, 3.0], [2.0, 4.0]])
    got = upstroke_fraction(cf, FACTOR, candidates=np.array([2.0, 5.0]))
    np.testing.assert_allclose(got, [0.5 * FACTOR, FACTOR], rtol=1e-15)
    low = upstroke_fraction(cf, FACTOR, floor=FLOOR, candidates=np.array([0.5, 3.0]))
    np.testing.assert_allclose(low, [FLOOR, 0.5 * FACTOR], rtol=1e-15)
    # equal to Eq 25 over the grid plus the candidate, computed directly
    for i, c in enumerate([2.0, 5.0]):
        row = np.append(cf[i], c)
        assert got[i] == pytest.approx(upstroke_fraction(row, FACTOR)[-1], rel=1e-15)


def test_upstroke_fraction_jacobian_matches_finite_differences() -> None:
    from hfwr.physics.cycle import upstroke_fraction_jacobian

    a = np.array([[0.5, 0.8, 0.6, 0.7], [1.0, 1.3, 1.2, 1.25]])
    b = np.array([[0.05, -0.1, 0.2, 0.3], [0.1, 0.02, -0.2, 0.05]])

    def g(mu: np.ndarray) -> np.ndarray:
        return upstroke_fraction(a + b * mu.reshape(a.shape), FACTOR, floor=FLOOR).ravel()

    mu = np.full(a.size, 0.4)
    jac = upstroke_fraction_jacobian(a + b * mu.reshape(a.shape), b, FACTOR, FLOOR)
    h = 1e-7
    fd = np.column_stack([(g(mu + h * e) - g(mu - h * e)) / (2 * h) for e in np.eye(a.size)])
    np.testing.assert_allclose(jac, fd, rtol=1e-6, atol=1e-7)
    # block-diagonal: one block per sweep
    assert np.all(jac[:4, 4:] == 0.0) and np.all(jac[4:, :4] == 0.0)
