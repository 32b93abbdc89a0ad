"""Exact derivatives (issue 16 phase B) against finite differences.

- every polar's slope (hfwr.physics.aero.tangents), with the value of the scalar it
  differentiates;
- the kernel's per-sample tangents (cycle_tangents) against span_sums;
- the cycle means (loads.evaluate_cycle_tangents) under both flap-inertia readings and both
  kinematics;
- the equilibrium Newton's Jacobian (every closure, with and without momentum inflow,
  load-driven f), also over random points (hypothesis).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hfwr.config import default_config
from hfwr.equilibrium import Drive
from hfwr.equilibrium.rotor import equilibrium_residuals, exact_jacobian
from hfwr.loads import evaluate_cycle, evaluate_cycle_tangents
from hfwr.physics.aero.coefficients import (
    CODE_DICKINSON_ODD,
    CODE_DICKINSON_RAW,
    CODE_LINEAR,
    CODE_SINUSOIDAL,
    CODE_TABLE,
    Polar,
    polar_scalar,
    tabulated,
)
from hfwr.physics.aero.kernel import cycle_tangents, span_sums
from hfwr.physics.aero.polar_table import PolarTable
from hfwr.physics.aero.reynolds_table import (
    CODE_TABLE_RE,
    PolarTableRe,
    tabulated_re,
    tabulated_re_scalar,
)
from hfwr.physics.aero.tangents import polar_tangent_scalar, tabulated_re_tangent_scalar
from hfwr.physics.balance import available_torque, available_torque_slope
from hfwr.physics.kinematics import cycle_motion, stroke_phases
from hfwr.readings import build_model

NONE = np.zeros(2)
SIN = np.array([1.7, 0.15, 3.2])
LIN = np.array([5.8, 0.03])
FOLDS = np.array([-math.pi, -math.pi / 2, 0.0, math.pi / 2, math.pi])


def _table() -> PolarTable:
    """A 1-D table over -180..180 deg, unevenly spaced (19 knots), C_L and C_D both varying."""
    a = np.radians(
        [-180, -150, -110, -90, -60, -30, -12, -5, 0, 3, 8, 15, 30, 50, 90, 120, 150, 170, 180]
    )
    return PolarTable(
        alpha=a, cl=np.sin(2 * a) * 1.4 + 0.1 * np.cos(a), cd=1.6 - 1.5 * np.cos(2 * a)
    )


def _table_re() -> PolarTableRe:
    """An (alpha, Re) table: 1-deg alpha nodes, five Re nodes, coefficients varying in both."""
    a = np.radians(np.arange(-180.0, 180.5, 1.0))
    re = np.array([1e3, 5e3, 2e4, 6e4, 2e5])
    lr = np.log(re)[:, None]
    cl = np.sin(2 * a)[None, :] * (1.0 + 0.1 * lr) + 0.02 * lr
    cd = 0.05 + 1.5 * np.sin(a)[None, :] ** 2 + 2.0 / np.sqrt(re)[:, None]
    return PolarTableRe(alpha=a, re=re, cl=cl, cd=cd)


ONE_D = {
    "dickinson_odd": (CODE_DICKINSON_ODD, NONE, None),
    "dickinson_raw": (CODE_DICKINSON_RAW, NONE, None),
    "sinusoidal": (CODE_SINUSOIDAL, SIN, None),
    "linear": (CODE_LINEAR, LIN, None),
    "table": (CODE_TABLE, NONE, _table()),
}


def _cols(table: PolarTable | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (NONE, NONE, NONE) if table is None else (table.alpha, table.cl, table.cd)


def _away(alpha: np.ndarray, nodes: np.ndarray, margin: float) -> np.ndarray:
    return np.asarray(np.min(np.abs(alpha[:, None] - nodes[None, :]), axis=1) > margin)


@pytest.mark.parametrize("name", sorted(ONE_D))
def test_every_1d_polar_slope_matches_finite_differences(name: str) -> None:
    code, params, table = ONE_D[name]
    cols = _cols(table)
    rng = np.random.default_rng(16)
    alpha = rng.uniform(-3 * math.pi, 3 * math.pi, 400)
    wrapped = (alpha + math.pi) % (2 * math.pi) - math.pi
    nodes = FOLDS if table is None else np.concatenate([table.alpha, FOLDS])
    alpha = alpha[_away(wrapped, nodes, 1e-4)]
    h = 1e-7
    for a in alpha:
        cl, cd, dcl, dcd = polar_tangent_scalar(code, params, *cols, a)
        # the values are those of the scalar the slopes belong to
        assert (cl, cd) == polar_scalar(code, params, *cols, a)
        lo = polar_scalar(code, params, *cols, a - h)
        hi = polar_scalar(code, params, *cols, a + h)
        assert dcl == pytest.approx((hi[0] - lo[0]) / (2 * h), rel=1e-6, abs=1e-6)
        assert dcd == pytest.approx((hi[1] - lo[1]) / (2 * h), rel=1e-6, abs=1e-6)


def test_slopes_are_one_sided_on_the_side_the_value_is_taken() -> None:
    # Dickinson "odd" at alpha = 0: C_L jumps (+-0.027), the slope is the fit's slope at 0
    cl, _, dcl, dcd = polar_tangent_scalar(CODE_DICKINSON_ODD, NONE, *_cols(None), 0.0)
    eps = 1e-9
    right = polar_scalar(CODE_DICKINSON_ODD, NONE, *_cols(None), eps)
    assert cl == pytest.approx(right[0], abs=1e-6)
    assert dcl == pytest.approx(
        (polar_scalar(CODE_DICKINSON_ODD, NONE, *_cols(None), 2e-6)[0] - right[0]) / (2e-6 - eps),
        rel=1e-4,
    )
    # a table knot (as wrapped into [-pi, pi)): the segment to its right
    t = _table()
    for i in range(1, t.alpha.size - 1):
        knot = float(t.alpha[i])
        if (knot + math.pi) % (2 * math.pi) - math.pi != knot:
            continue  # the wrap moves it by a rounding: not on the knot any more
        _, _, dcl_k, dcd_k = polar_tangent_scalar(CODE_TABLE, NONE, *_cols(t), knot)
        width = t.alpha[i + 1] - t.alpha[i]
        assert dcl_k == pytest.approx((t.cl[i + 1] - t.cl[i]) / width, rel=1e-12)
        assert dcd_k == pytest.approx((t.cd[i + 1] - t.cd[i]) / width, rel=1e-12)
    assert math.isfinite(dcd)


def test_the_reynolds_table_slopes_match_finite_differences() -> None:
    t = _table_re()
    params, t_alpha, t_cl, t_cd = t.kernel_arrays(1.0)
    table = params[1:]
    rng = np.random.default_rng(10)
    alpha = rng.uniform(-math.pi, math.pi, 300)
    log_re = rng.uniform(math.log(1.2e3), math.log(1.8e5), 300)
    keep = _away(alpha, t.alpha, 1e-6) & _away(log_re, np.log(t.re), 1e-6)
    h = 1e-7
    for a, lr in zip(alpha[keep], log_re[keep], strict=True):
        re = math.exp(lr)
        out = tabulated_re_tangent_scalar(a, re, table, t_alpha, t_cl, t_cd)
        assert out[:2] == tabulated_re_scalar(a, re, table, t_alpha, t_cl, t_cd)
        da = [tabulated_re_scalar(a + s * h, re, table, t_alpha, t_cl, t_cd) for s in (-1, 1)]
        dr = [
            tabulated_re_scalar(a, math.exp(lr + s * h), table, t_alpha, t_cl, t_cd)
            for s in (-1, 1)
        ]
        for k in range(2):
            assert out[2 + k] == pytest.approx((da[1][k] - da[0][k]) / (2 * h), rel=1e-6, abs=1e-7)
            assert out[4 + k] == pytest.approx((dr[1][k] - dr[0][k]) / (2 * h), rel=1e-6, abs=1e-7)
    # Re held at an end node: no slope in ln Re
    held = tabulated_re_tangent_scalar(0.3, 10.0, table, t_alpha, t_cl, t_cd)
    assert held[4] == 0.0 and held[5] == 0.0


# --------------------------------------------------------------------------- the kernel


def _polar_args(name: str) -> tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    if name == "table_re":
        return (CODE_TABLE_RE, *_table_re().kernel_arrays(1.46e-5))
    code, params, table = ONE_D[name]
    return (code, params, *_cols(table))


@pytest.mark.parametrize("name", [*sorted(ONE_D), "table_re"])
def test_kernel_tangents_match_finite_differences_per_sample(name: str) -> None:
    cfg = default_config()
    blade = build_model(cfg).blade
    rng = np.random.default_rng(3)
    n = 12
    f, mu = rng.uniform(4, 25, n), rng.uniform(0.3, 0.7, n)
    om, v = rng.uniform(20, 250, n), rng.uniform(-0.3, 2.5, n)
    hub, psi = np.array([0.4, -0.3, 0.2]), 0.7
    code, params, ta, tcl, tcd = _polar_args(name)
    nu = float(params[0]) if code == CODE_TABLE_RE else 1.0

    def sums(f_: np.ndarray, om_: np.ndarray, v_: np.ndarray) -> np.ndarray:
        s, _ = stroke_phases(mu, cfg.numerics.samples_per_stroke)
        mo = cycle_motion(cfg.flap, cfg.pitch, f_, mu, s)
        out = span_sums(
            blade.r,
            blade.chord,
            blade.dr,
            blade.hinge_offset,
            blade.n_wings,
            1.2,
            hub,
            psi,
            om_,
            v_,
            mo.beta,
            mo.beta_dot,
            mo.phi,
            code,
            params,
            ta,
            tcl,
            tcd,
            False,
            np.empty((1, 1, 1, 1)),
        )
        return np.stack(out)

    s, _ = stroke_phases(mu, cfg.numerics.samples_per_stroke)
    mo = cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    c = cycle_tangents(
        blade.r,
        blade.chord,
        blade.dr,
        blade.hinge_offset,
        blade.n_wings,
        1.2,
        hub,
        psi,
        om,
        v,
        f,
        mo.beta,
        mo.beta_dot,
        mo.phi,
        (code, params, ta, tcl, tcd),
        nu=nu,
    )
    base = sums(f, om, v)
    np.testing.assert_allclose(
        np.stack([c.thrust, c.torque, c.flap_power]), base, rtol=1e-13, atol=1e-16
    )
    exact = np.stack([c.d_thrust, c.d_torque, c.d_flap_power])  # (quantity, direction, P, T)
    steps = (1e-6 * om, np.full(n, 1e-7), 1e-7 * f)
    for j, h in enumerate(steps):
        args = [[f, om, v], [f, om, v]]
        idx = (1, 2, 0)[j]
        args[0][idx] = args[0][idx] - h
        args[1][idx] = args[1][idx] + h
        fd = (sums(*args[1]) - sums(*args[0])) / (2 * h[None, :, None])
        err = np.abs(fd - exact[:, j]) / (np.abs(exact[:, j]) + 1e-3 * np.abs(exact[:, j]).max())
        # a sample can straddle a jump of the polar (a C_L step, a table kink) within the
        # differences' step; nowhere else do the two differ
        assert np.quantile(err, 0.99) < 1e-5, (name, j)
        assert np.median(err) < 1e-7, (name, j)


# --------------------------------------------------------------------------- cycle means


READINGS = {
    "default": {},
    "recovered": {"readings.flap_inertia": "recovered"},
    "paper": {"readings.kinematics": "paper"},
    "sinusoidal": {"aero.polar": "sinusoidal"},
    "hub_inflow": {"environment.hub_inflow_m_s": [0.5, -0.2, 0.3], "environment.azimuth_deg": 40.0},
}


def _fd_loads(model, f, mu, om, v, j: int, h: np.ndarray) -> dict[str, np.ndarray]:
    x = [om, v, f]
    lo = [a.copy() for a in x]
    hi = [a.copy() for a in x]
    lo[j] = lo[j] - h
    hi[j] = hi[j] + h
    a = evaluate_cycle(model, lo[2], mu, lo[0], lo[1])[0]
    b = evaluate_cycle(model, hi[2], mu, hi[0], hi[1])[0]
    return {
        k: (getattr(b, k) - getattr(a, k)) / (2 * h)
        for k in ("thrust_n", "torque_nm", "flap_power_w", "flap_drive_w")
    }


@pytest.mark.parametrize("reading", sorted(READINGS))
def test_cycle_mean_tangents_match_finite_differences(reading: str) -> None:
    model = build_model(default_config().with_updates(READINGS[reading]))
    rng = np.random.default_rng(5)
    n = 40
    f, mu = rng.uniform(3, 30, n), rng.uniform(0.2, 0.8, n)
    om, v = rng.uniform(5, 300, n), rng.uniform(-0.5, 3, n)
    loads, tan = evaluate_cycle_tangents(model, f, mu, om, v)
    plain = evaluate_cycle(model, f, mu, om, v)[0]
    for k in ("thrust_n", "torque_nm", "flap_power_w", "flap_drive_w"):
        np.testing.assert_allclose(getattr(loads, k), getattr(plain, k), rtol=1e-13, atol=1e-16)
    for j, h in enumerate((1e-5 * om, np.full(n, 1e-6), 1e-6 * f)):
        fd = _fd_loads(model, f, mu, om, v, j, h)
        for k, want in fd.items():
            got = getattr(tan, k)[j]
            np.testing.assert_allclose(
                got,
                want,
                rtol=2e-5,
                atol=1e-7 * np.abs(want).max(),
                err_msg=f"{reading} {k} direction {j}",
            )


def test_table_polars_carry_their_slopes_into_the_cycle_means() -> None:
    base = build_model(default_config())
    t1, t2 = _table(), _table_re()
    polars = {
        "table": Polar("table", lambda a: tabulated(a, t1), CODE_TABLE, table=t1),
        "table_re": Polar(
            "table", lambda a, re: tabulated_re(a, re, t2), CODE_TABLE_RE, table_re=t2
        ),
    }
    rng = np.random.default_rng(8)
    n = 30
    f, mu = rng.uniform(3, 30, n), rng.uniform(0.2, 0.8, n)
    om, v = rng.uniform(5, 300, n), rng.uniform(0.0, 3, n)
    for name, polar in polars.items():
        model = dataclasses.replace(base, polar=polar)
        _, tan = evaluate_cycle_tangents(model, f, mu, om, v)
        for j, h in enumerate((1e-5 * om, np.full(n, 1e-6), 1e-6 * f)):
            fd = _fd_loads(model, f, mu, om, v, j, h)
            for k, want in fd.items():
                err = np.abs(getattr(tan, k)[j] - want) / (np.abs(want) + 1e-6 * np.abs(want).max())
                # a table's kinks can fall inside the step at a point or two
                assert np.quantile(err, 0.9) < 1e-5, (name, k, j)


# --------------------------------------------------------------------------- Newton's Jacobian


def _drive(model, p: float, r: float, mu: float, load: bool | None = None) -> Drive:
    from hfwr.physics.power import split_power

    split = split_power(np.array([p]), np.array([r]), model.cfg.motors)
    torque, limit, slope = model.rotation_drive.drive(split.throttle_rot)
    crank = model.flap_frequency.crank(split)
    d = Drive(
        f=crank.f_hz,
        mu=np.array([mu]),
        torque_fit_nm=torque,
        power_limit_w=limit,
        omega_prescribed=np.array([np.nan]),
        torque_slope_nm_s=slope,
        flap_torque_nm=crank.torque_nm,
        flap_slope_nm_s=crank.slope_nm_s,
    )
    return d


def _jacobian_error(model, d: Drive, x: np.ndarray, rel_steps=(1e-6, 1e-6, 1e-7)) -> np.ndarray:
    """|exact - central difference| / scale, (3, 3), of the equilibrium residuals at x (3, 1),
    in the columns of the unknowns Newton solves (0 elsewhere: f given, v_i not solved)."""
    _, scale, jac = equilibrium_residuals(model, d, x, jacobian=True)
    assert jac is not None
    err = np.zeros((3, 3))
    live = (True, model.inflow.solved, bool(d.flap_from_load[0]))
    for j, rel in enumerate(rel_steps):
        if not live[j]:
            continue
        h = rel * max(abs(float(x[j, 0])), 1.0)
        lo, hi = x.copy(), x.copy()
        lo[j] -= h
        hi[j] += h
        fd = equilibrium_residuals(model, d, hi)[0] - equilibrium_residuals(model, d, lo)[0]
        fd = fd[:, 0] / (2 * h)
        err[:, j] = np.abs(jac[:, j, 0] - fd) / (np.abs(fd) + 1e-6 * np.abs(scale[:, 0]) + 1e-15)
    return err


# (reading, power, ratio, mu, Omega, v_i, f or None): the torque line, the power cap, the DC
# line, a passive rotor, no inflow, load-driven f (DC and fit motors), both flap inertias
CASES = {
    "torque closure": ({}, 15.0, 0.3, 0.5, 60.0, 1.2, None),
    "power cap": ({}, 15.0, 0.0, 0.5, 300.0, 2.0, None),
    "dc line": (
        {"readings.motor_model": "dc", "readings.flap_frequency": "fit"},
        15.0,
        0.4,
        0.5,
        80.0,
        1.3,
        None,
    ),
    "passive": ({}, 12.0, 1.0, 0.5, 20.0, 0.5, None),
    "no inflow": ({"readings.inflow": "none"}, 15.0, 0.5, 0.4, 90.0, 0.0, None),
    "load-driven f, dc": ({"readings.motor_model": "dc"}, 15.0, 0.6, 0.5, 40.0, 1.0, 25.0),
    "load-driven f, fit": ({"readings.flap_frequency": "load"}, 20.0, 0.5, 0.5, 70.0, 1.4, 12.0),
    "load-driven f, recovered": (
        {"readings.motor_model": "dc", "readings.flap_inertia": "recovered"},
        15.0,
        0.6,
        0.5,
        40.0,
        1.0,
        25.0,
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_newtons_exact_jacobian_matches_finite_differences(case: str) -> None:
    upd, p, r, mu, om, v, f = CASES[case]
    model = build_model(default_config().with_updates(upd))
    assert exact_jacobian(model)
    d = _drive(model, p, r, mu)
    x = np.array([[om], [v], [float(d.f[0]) if f is None else f]])
    err = _jacobian_error(model, d, x)
    assert np.all(err < 1e-5), (case, err)


def test_the_power_cap_and_the_line_each_give_their_slope() -> None:
    om = np.array([10.0, 100.0, 400.0, 0.0])
    slope = available_torque_slope(np.full(4, 0.02), np.full(4, 1e-5), np.full(4, 3.0), om)
    # line 0.02 - 1e-5 Omega against the cap 3 / Omega: the line below about 170 rad/s
    np.testing.assert_allclose(slope, [-1e-5, -1e-5, -3.0 / 400.0**2, -1e-5])
    h = 1e-6
    for o, s in zip(om[:3], slope[:3], strict=True):
        fd = (
            available_torque(0.02, 1e-5, 3.0, o + h, 0.0)
            - available_torque(0.02, 1e-5, 3.0, o - h, 0.0)
        ) / (2 * h)
        assert float(fd) == pytest.approx(s, rel=1e-6)
    # motor off, or the line clipped at zero: no slope
    assert (
        available_torque_slope(
            np.array([0.0]), np.array([1e-5]), np.array([3.0]), np.array([50.0])
        )[0]
        == 0.0
    )
    assert (
        available_torque_slope(
            np.array([0.01]), np.array([1e-3]), np.array([np.inf]), np.array([50.0])
        )[0]
        == 0.0
    )


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    reading=st.sampled_from(
        ["default", "dc", "fit_load", "no_inflow", "recovered_dc", "sinusoidal"]
    ),
    p=st.floats(4.0, 28.0),
    r=st.floats(0.0, 1.0),
    mu=st.floats(0.2, 0.8),
    om=st.floats(5.0, 300.0),
    v=st.floats(0.0, 3.0),
    f=st.floats(4.0, 35.0),
)
def test_the_jacobian_matches_finite_differences_at_random_points(reading, p, r, mu, om, v, f):
    upd = {
        "default": {},
        "dc": {"readings.motor_model": "dc"},
        "fit_load": {"readings.flap_frequency": "load"},
        "no_inflow": {"readings.inflow": "none"},
        "recovered_dc": {"readings.motor_model": "dc", "readings.flap_inertia": "recovered"},
        "sinusoidal": {"aero.polar": "sinusoidal"},
    }[reading]
    model = _models(tuple(sorted(upd.items())))
    d = _drive(model, p, r, mu)
    load = bool(d.flap_from_load[0])
    if load:
        f = min(f, 0.95 * float(d.flap_max_hz[0]))
    x = np.array([[om], [v if model.inflow.solved else 0.0], [f if load else float(d.f[0])]])
    err = _jacobian_error(model, d, x)
    # the differences straddle a C_L step now and then: those give two different quotients
    # at two step sizes, which says nothing about the derivative
    err_half = _jacobian_error(model, d, x, rel_steps=(2e-7, 2e-7, 2e-8))
    assume(np.all(np.abs(err - err_half) < 1e-3))
    # where a derivative is small against its residual's scale the quotient's rounding
    # (relative eps / h) is what these steps measure: e.g. dc, 4 W, ratio 1, f = 7.5 Hz gives
    # 1.8e-5 at f's step 1e-7, 1.4e-4 at 2e-8, 2.2e-6 at 1e-6 (found by hypothesis,
    # 2026-12-25); a ten times larger step shows the derivative itself
    err_wide = _jacobian_error(model, d, x, rel_steps=(1e-5, 1e-5, 1e-6))
    assert np.all(np.minimum(np.minimum(err, err_half), err_wide) < 1e-5), err


_MODEL_CACHE: dict[tuple, object] = {}


def _models(key: tuple):
    if key not in _MODEL_CACHE:
        _MODEL_CACHE[key] = build_model(default_config().with_updates(dict(key)))
    return _MODEL_CACHE[key]


def test_the_unsteady_terms_and_the_reference_path_take_finite_differences() -> None:
    cfg = default_config()
    assert exact_jacobian(build_model(cfg))
    assert not exact_jacobian(build_model(cfg.with_updates({"aero.added_mass": True})))
    assert not exact_jacobian(build_model(cfg.with_updates({"aero.rotational_circulation": True})))
    assert not exact_jacobian(build_model(cfg.with_updates({"numerics.cold_start": "bracket"})))
