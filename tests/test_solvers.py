"""The physics-free solvers (hfwr.solvers) on closed-form problems."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import elementwise

from hfwr.solvers import (
    bracket_and_refine,
    first_crossing,
    local_root,
    newton_broyden,
    refine,
    scipy_root_finders,
    solve_fixed_point,
    waves,
)
from hfwr.solvers.chandrupatla import chandrupatla

# --------------------------------------------------------------------------- Newton-Broyden


def _circle_line(x: np.ndarray, idx: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """r = (x0^2 + x1^2 - c^2, x0 - x1): root (c / sqrt 2, c / sqrt 2) for x > 0."""
    cc = c[idx]
    r = np.stack([x[0] ** 2 + x[1] ** 2 - cc**2, x[0] - x[1]])
    return r, np.ones_like(r)


def _newton(fun, x0, **kw):  # type: ignore[no-untyped-def]
    k, n = np.shape(x0)
    opts = dict(
        live=np.ones((k, n), bool),
        lower=np.full((k, n), -np.inf),
        upper=np.full((k, n), np.inf),
        xtol=np.full(k, 1e-12),
        fd_rel=np.full(k, 1e-7),
        fd_floor=np.ones(k),
        step_frac=0.5,
        step_floor=np.ones(k),
        maxiter=60,
    )
    opts.update(kw)
    return newton_broyden(fun, x0, **opts)


def test_newton_solves_a_2x2_polynomial_system_per_point() -> None:
    c = np.array([1.0, 2.0, 5.0, 0.3])
    x0 = np.stack([c * 0.9 + 0.2, c * 0.6 + 0.1])
    res = _newton(lambda x, i: _circle_line(x, i, c), x0)
    assert np.all(res.converged)
    np.testing.assert_allclose(res.x, np.stack([c, c]) / math.sqrt(2.0), rtol=1e-10)
    # every point stopped on its own, after a handful of iterations
    assert np.all((res.iterations > 1) & (res.iterations < 60))
    assert np.max(np.abs(res.residual)) < 1e-9


def test_newton_keeps_inert_unknowns_and_respects_bounds() -> None:
    """x1 is not live: it stays at its start and its residual row is 0; x0 solves
    x0^3 = 8 inside [0, 10] from a start that would overshoot without the step limit."""

    def fun(x: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = np.stack([x[0] ** 3 - 8.0, np.zeros(x.shape[1])])
        return r, np.ones_like(r)

    x0 = np.array([[0.5, 9.0], [3.0, -4.0]])
    live = np.array([[True, True], [False, False]])
    lower = np.array([[0.0, 0.0], [-np.inf, -np.inf]])
    upper = np.array([[10.0, 10.0], [np.inf, np.inf]])
    res = _newton(fun, x0, live=live, lower=lower, upper=upper, interior_rows=(0,))
    assert np.all(res.converged)
    np.testing.assert_allclose(res.x[0], 2.0, rtol=1e-12)
    assert list(res.x[1]) == [3.0, -4.0]


def test_newton_fails_a_point_pinned_on_its_lower_bound() -> None:
    """r = x + 1 on [0, inf): the root -1 is outside; the iterate sits on the bound and the
    point fails instead of converging there (interior_rows)."""

    def fun(x: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = x + 1.0
        return r, np.ones_like(r)

    res = _newton(
        fun,
        np.array([[0.5]]),
        lower=np.zeros((1, 1)),
        upper=np.full((1, 1), np.inf),
        interior_rows=(0,),
    )
    assert not res.converged[0]
    assert res.x[0, 0] == 0.0
    assert res.iterations[0] < 60  # stopped early, not out of iterations


def test_newton_reports_a_singular_problem_unconverged() -> None:
    def fun(x: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = np.stack([np.ones(x.shape[1]), np.ones(x.shape[1])])  # no dependence on x
        return r, np.ones_like(r)

    res = _newton(fun, np.ones((2, 3)))
    assert not np.any(res.converged)


def test_newton_from_a_carried_jacobian_skips_the_differences() -> None:
    """A neighbour's Jacobian (here the exact one at a nearby point) starts Newton with one
    evaluation per iteration: the same root, fewer evaluations than a difference start, and
    the last Jacobian comes back for the next neighbour."""
    c = np.array([1.0, 2.0, 5.0])
    x0 = np.stack([c / np.sqrt(2.0) * 1.05, c / np.sqrt(2.0) * 0.97])
    cold = _newton(lambda x, i: _circle_line(x, i, c), x0)
    xs = x0 * 1.01
    jac = np.zeros((2, 2, 3))
    jac[0, 0], jac[0, 1], jac[1, 0], jac[1, 1] = 2 * xs[0], 2 * xs[1], 1.0, -1.0
    warm = _newton(lambda x, i: _circle_line(x, i, c), x0, jac0=jac)
    assert np.all(warm.converged) and np.all(cold.converged)
    np.testing.assert_allclose(warm.x, cold.x, rtol=1e-11)
    assert np.sum(warm.evaluations) < np.sum(cold.evaluations)
    assert np.all(cold.evaluations >= cold.iterations + 2)  # the start took differences
    assert np.all(warm.evaluations == warm.iterations)  # never needed them
    assert warm.jacobian.shape == (2, 2, 3) and np.all(np.isfinite(warm.jacobian))
    # a NaN Jacobian counts as none: differences as from a cold start
    nan = _newton(lambda x, i: _circle_line(x, i, c), x0, jac0=np.full((2, 2, 3), np.nan))
    np.testing.assert_array_equal(nan.x, cold.x)
    np.testing.assert_array_equal(nan.evaluations, cold.evaluations)


def _circle_line_jac(x: np.ndarray, idx: np.ndarray, c: np.ndarray, calls: list[int]):  # type: ignore[no-untyped-def]
    """_circle_line with its exact Jacobian; ``calls`` collects each call's batch size."""
    calls.append(x.shape[1])
    r, scale = _circle_line(x, idx, c)
    jac = np.zeros((2, 2, x.shape[1]))
    jac[0, 0], jac[0, 1], jac[1, 0], jac[1, 1] = 2 * x[0], 2 * x[1], 1.0, -1.0
    return r, scale, jac


def test_newton_with_the_exact_jacobian_takes_one_evaluation_per_iteration() -> None:
    """The callback gives the residual and its Jacobian: one call per iteration for the
    active points, no differences, the same root; quadratic convergence takes fewer
    iterations than differences and Broyden."""
    c = np.array([1.0, 2.0, 5.0, 0.3])
    x0 = np.stack([c * 0.9 + 0.2, c * 0.6 + 0.1])
    calls: list[int] = []

    def never(x: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise AssertionError("the residual without Jacobian is not called")

    res = _newton(never, x0, exact=lambda x, i: _circle_line_jac(x, i, c, calls))
    fd = _newton(lambda x, i: _circle_line(x, i, c), x0)
    assert np.all(res.converged)
    np.testing.assert_allclose(res.x, np.stack([c, c]) / math.sqrt(2.0), rtol=1e-14)
    np.testing.assert_array_equal(res.evaluations, res.iterations)
    assert len(calls) == int(res.iterations.max()) and sum(calls) == int(res.evaluations.sum())
    assert np.all(res.iterations <= fd.iterations)
    assert np.sum(res.evaluations) < np.sum(fd.evaluations)


def test_newton_with_the_exact_jacobian_keeps_inert_unknowns_and_fails_singular_points() -> None:
    """A dead unknown gets an identity row and column whatever the callback says (here NaN);
    a point whose exact Jacobian is singular fails at once."""

    def fun(x: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = np.stack([x[0] ** 3 - 8.0, np.zeros(x.shape[1])])
        jac = np.full((2, 2, x.shape[1]), np.nan)
        jac[0, 0] = 3 * x[0] ** 2
        jac[0, 0, idx == 2] = 0.0  # singular at the third point
        return r, np.ones_like(r), jac

    x0 = np.array([[0.5, 9.0, 3.0], [3.0, -4.0, 1.0]])
    live = np.array([[True, True, True], [False, False, False]])
    res = _newton(
        lambda x, i: (_ for _ in ()).throw(AssertionError()),
        x0,
        live=live,
        lower=np.array([[0.0] * 3, [-np.inf] * 3]),
        upper=np.array([[10.0] * 3, [np.inf] * 3]),
        interior_rows=(0,),
        exact=fun,
    )
    assert list(res.converged) == [True, True, False]
    np.testing.assert_allclose(res.x[0, :2], 2.0, rtol=1e-14)
    assert list(res.x[1]) == [3.0, -4.0, 1.0]
    assert res.iterations[2] == 1


def test_waves_cover_the_grid_each_from_its_predecessor() -> None:
    out = waves((2, 3, 4), axis=1, order=[2, 0, 1])
    flat = np.arange(24).reshape(2, 3, 4)
    assert [w[1] is None for w in out] == [True, False, False]
    np.testing.assert_array_equal(np.sort(np.concatenate([w[0] for w in out])), np.arange(24))
    for (cur, _), i in zip(out, [2, 0, 1], strict=True):
        np.testing.assert_array_equal(cur, flat[:, i, :].ravel())
    np.testing.assert_array_equal(out[1][1], flat[:, 2, :].ravel())  # same positions


# --------------------------------------------------------------------------- bracketing


def _three_roots(x: np.ndarray, a: np.ndarray) -> np.ndarray:
    """-(x - a)(x - 2a)(x - 3a) / a^3: 6 at x = 0, roots at a, 2a and 3a, falling through
    zero first at a."""
    return np.asarray(-(x - a) * (x - 2 * a) * (x - 3 * a) / a**3)


def test_first_crossing_picks_the_first_of_three_roots() -> None:
    a = np.array([1.0, 3.7, 20.0])
    grid = 100.0 * 1.5 ** -np.arange(27, -1, -1, dtype=float)
    cr = first_crossing(_three_roots, grid, (a,), xatol=1e-12)
    assert np.all(cr.converged)
    np.testing.assert_allclose(cr.x, a, rtol=1e-10)
    assert not np.any(cr.at_start) and not np.any(cr.no_crossing)
    assert np.all(cr.iterations > grid.size)  # refinement plus the scan's points


def test_first_crossing_at_start_and_without_crossing() -> None:
    def fun(x: np.ndarray, c: np.ndarray) -> np.ndarray:
        return np.asarray(c - 0.0 * x)  # constant: c <= 0 at start, c > 0 never crosses

    grid = np.array([0.1, 1.0, 10.0])
    cr = first_crossing(fun, grid, (np.array([-1.0, 2.0]),), xatol=1e-9)
    assert list(cr.at_start) == [True, False]
    assert list(cr.no_crossing) == [False, True]
    assert list(cr.x) == [0.0, 10.0]  # the start, and the grid's end
    assert list(cr.converged) == [True, False]


def test_first_crossing_with_a_hint_equals_the_full_scan_and_skips_points_at_rest() -> None:
    """The hint (an estimate of a root, here the middle or last root) splits the scan but not
    its answer; a problem <= 0 at rest is never scanned."""
    a = np.array([1.0, 3.7, 20.0, 2.0])
    grid = 100.0 * 1.5 ** -np.arange(27, -1, -1, dtype=float)
    on_grid: list[int] = []

    def fun(x: np.ndarray, aa: np.ndarray) -> np.ndarray:
        on_grid.append(int(np.isin(x, grid).sum()))
        # the last problem starts at -1 (at rest already)
        return np.where(aa == 2.0, -1.0, _three_roots(x, aa))

    full = first_crossing(fun, grid, (a,), xatol=1e-12)
    assert on_grid[1] == 3 * grid.size  # the scan: the whole grid, not for the one at rest
    scanned = sum(on_grid)
    on_grid.clear()
    hint = np.array([2.1, 11.2, 61.0, 1.0])
    hinted = first_crossing(fun, grid, (a,), xatol=1e-12, hint=hint)
    np.testing.assert_array_equal(hinted.x, full.x)
    np.testing.assert_array_equal(hinted.iterations, full.iterations)
    assert list(full.at_start) == [False, False, False, True]
    # the scan's first batch is the grid up to each hint, where the first crossing shows
    assert on_grid[1] == int(sum(np.sum(grid <= h) for h in hint[:3]))
    assert sum(on_grid) < scanned


def test_first_crossing_keeps_the_nonnegative_side_of_a_jump() -> None:
    """A step from +1 to -1 at x = 2 has no root: the estimate stays at the last x with
    fun >= 0, within the tolerance."""

    def step(x: np.ndarray, c: np.ndarray) -> np.ndarray:
        return np.where(x < c, 1.0, -1.0)

    cr = first_crossing(step, np.array([1.0, 4.0]), (np.array([2.0]),), xatol=1e-10)
    assert cr.converged[0]
    assert step(cr.x, np.array([2.0]))[0] == 1.0
    assert cr.x[0] == pytest.approx(2.0, abs=1e-9)


def test_local_root_only_inside_its_bracket() -> None:
    def fun(x: np.ndarray, c: np.ndarray) -> np.ndarray:
        return np.asarray(np.tanh(3.0 * (c - x)))  # root at c, positive below

    est = np.array([1.0, 1.0, 1.0])
    c = np.array([1.01, 0.5, 0.99])
    root, found, it = local_root(fun, est, (c,), lo_factor=0.98, hi_factor=1.02, xatol=1e-12)
    assert list(found) == [True, False, True]
    np.testing.assert_allclose(root[found], c[found], rtol=1e-11)
    assert np.isnan(root[1]) and it[1] == 0 and np.all(it[found] > 0)


def test_bracket_and_refine_expands_to_the_root() -> None:
    def fun(x: np.ndarray, t: np.ndarray) -> np.ndarray:
        return np.asarray(t - x * np.abs(x))  # root sign(t) sqrt|t|

    t = np.array([4.0, -9.0, 0.25])
    root = bracket_and_refine(fun, np.zeros(3), np.full(3, 0.1), (t,), xatol=1e-13)
    assert np.all(root.converged)
    np.testing.assert_allclose(root.x, np.sign(t) * np.sqrt(np.abs(t)), rtol=1e-12)


def test_refine_reports_its_bracket() -> None:
    root = refine(lambda x: x**3 - 2.0, np.array([0.0]), np.array([2.0]), xatol=1e-14)
    assert root.converged[0]
    assert root.x[0] == pytest.approx(2.0 ** (1 / 3), rel=1e-13)
    lo, hi = root.bracket
    assert lo[0] <= root.x[0] <= hi[0]
    assert root.f_bracket[0][0] <= 0.0 <= root.f_bracket[1][0]


# --------------------------------------------------------------------------- fixed point


def test_fixed_point_of_a_contraction() -> None:
    """G(x) = cos(x) componentwise (a contraction on [0, 1]): the Dottie number."""
    dottie = 0.7390851332151607

    def jac(x: np.ndarray) -> np.ndarray:
        return np.diag(-np.sin(x)) - np.eye(x.size)

    fp = solve_fixed_point(
        np.cos,
        np.full(3, 0.2),
        jacobian=jac,
        lower=0.0,
        upper=1.0,
        tol=1e-12,
        maxiter=50,
        damped_steps=4,
    )
    assert fp.converged
    np.testing.assert_allclose(fp.x, dottie, rtol=1e-12)
    assert fp.residual <= 1e-12
    assert fp.iterations >= 4


def test_fixed_point_without_solution_is_unconverged() -> None:
    """G(x) = x + 1 has no fixed point; the clipped result says so with its residual."""
    fp = solve_fixed_point(
        lambda x: x + 1.0,
        np.zeros(2),
        jacobian=lambda x: np.zeros((2, 2)),
        lower=-5.0,
        upper=5.0,
        tol=1e-9,
        maxiter=20,
        damped_steps=2,
    )
    assert not fp.converged
    assert fp.residual == pytest.approx(1.0)
    assert np.all((fp.x >= -5.0) & (fp.x <= 5.0))


# --------------------------------------------------------------------------- Chandrupatla


def _problems(n: int, seed: int) -> tuple[np.ndarray, ...]:
    """Random cubics c3 x^3 + c1 x + c0 (one real root in most brackets), a step (no root:
    a jump across zero), brackets of random width; some without a sign change."""
    rng = np.random.default_rng(seed)
    c = rng.normal(size=(3, n))
    lo = rng.uniform(-3, 0, n)
    hi = lo + rng.uniform(1e-6, 5, n)
    kind = rng.integers(0, 3, n).astype(float)
    return lo, hi, c[0], c[1], c[2], kind


def _f(x: np.ndarray, c0, c1, c3, kind) -> np.ndarray:  # type: ignore[no-untyped-def]
    smooth = c3 * x**3 + c1 * x + c0
    step = np.where(x < c0, 1.0, -1.0) * (1 + 0.1 * x**2)
    return np.where(kind == 2, step, smooth)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_chandrupatla_is_scipys_find_root_bit_for_bit(seed: int) -> None:
    lo, hi, *args = _problems(500, seed)
    for tol in ({}, {"xatol": 1e-7, "xrtol": 4 * np.finfo(float).eps}, {"xatol": 1e-3}):
        for maxiter in (None, 5, 200):
            want = elementwise.find_root(_f, (lo, hi), args=tuple(args), tolerances=tol,
                                         maxiter=maxiter)
            got = chandrupatla(_f, lo, hi, tuple(args), maxiter=maxiter, **tol)
            for name in ("x", "f_x", "status", "nit", "nfev"):
                np.testing.assert_array_equal(getattr(got, name), getattr(want, name), name)
            for k in range(2):
                np.testing.assert_array_equal(got.bracket[k], want.bracket[k])
                np.testing.assert_array_equal(got.f_bracket[k], want.f_bracket[k])
            np.testing.assert_array_equal(got.success, want.success)
            # the ends' values given instead of evaluated: the same
            given = chandrupatla(_f, lo, hi, tuple(args), fa=_f(lo, *args), fb=_f(hi, *args),
                                 maxiter=maxiter, **tol)
            np.testing.assert_array_equal(given.x, want.x)


def test_the_bracketing_calls_give_scipys_results_with_and_without_scipy() -> None:
    lo, hi, *args = _problems(300, 7)
    a = bracket_and_refine(_f, lo, hi, tuple(args), xatol=1e-9)
    b = refine(_f, lo, hi, tuple(args), xatol=1e-9, maxiter=100)
    c = first_crossing(lambda x, s: np.cos(x * s) - 0.3, np.geomspace(1e-3, 10, 20),
                       (np.linspace(0.5, 3, 40),), xatol=1e-9)
    d = local_root(lambda x, s: 2.0 - x * s, np.full(30, 2.0), (np.linspace(0.9, 1.1, 30),),
                   lo_factor=0.9, hi_factor=1.15, xatol=1e-10)
    with scipy_root_finders():
        a2 = bracket_and_refine(_f, lo, hi, tuple(args), xatol=1e-9)
        b2 = refine(_f, lo, hi, tuple(args), xatol=1e-9, maxiter=100)
        c2 = first_crossing(lambda x, s: np.cos(x * s) - 0.3, np.geomspace(1e-3, 10, 20),
                            (np.linspace(0.5, 3, 40),), xatol=1e-9)
        d2 = local_root(lambda x, s: 2.0 - x * s, np.full(30, 2.0), (np.linspace(0.9, 1.1, 30),),
                        lo_factor=0.9, hi_factor=1.15, xatol=1e-10)
    for got, want in ((a, a2), (b, b2)):
        for name in ("x", "converged", "iterations", "residual"):
            np.testing.assert_array_equal(getattr(got, name), getattr(want, name), name)
        np.testing.assert_array_equal(got.bracket, want.bracket)
        np.testing.assert_array_equal(got.f_bracket, want.f_bracket)
    assert np.any(~a.converged) and np.any(a.converged)  # brackets with and without a root
    for name in ("x", "converged", "iterations", "at_start", "no_crossing"):
        np.testing.assert_array_equal(getattr(c, name), getattr(c2, name))
    for got_d, want_d in zip(d, d2, strict=True):
        np.testing.assert_array_equal(got_d, want_d)
