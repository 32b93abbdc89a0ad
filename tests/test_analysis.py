"""Tests of hfwr.analysis: sweeps (Eqs 17-25), the optimum and the Eq 26 efficiency.

Expected values are independent of the code under test: Eq 17/22 by hand from the configured
motor fits, Eq 23-25 re-evaluated here on the returned stroke means, a fine ratio grid for the
optimum, and permutation / round-trip invariants. Grids are small and shared through
module-scoped fixtures to keep the file fast.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import hfwr
import hfwr.analysis as analysis
from hfwr.config import Config, default_config
from hfwr.errors import InputError
from hfwr.physics.cycle import upstroke_fraction
from hfwr.physics.power import split_power
from hfwr.point import operating_point
from hfwr.readings import Model, build_model

CFG = default_config()
CFG_KP = CFG.with_updates({"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"})
CFG_KK = CFG.with_updates({"readings.mu_coupling": "kinematic"})  # periodic kinematics
FACTOR = CFG.cycle.mu_factor
FLOOR = CFG.cycle.mu_floor
R5 = (0.0, 0.25, 0.5, 0.75, 1.0)
R11 = tuple(np.round(np.linspace(0.0, 1.0, 11), 10))
ULP_BOUND = 1e-12  # a solver iterate (not Eq 25 itself) may sit a rounding above 0.65


def motor_power_by_hand(thr: float, cfg: Config = CFG) -> float:
    """Eq 17 for one motor, written out: P = (a_I Thr + b_I)(a_U Thr + b_U)."""
    m = cfg.motors
    return (m.current_slope_a_per_pct * thr + m.current_offset_a) * (
        m.voltage_slope_v_per_pct * thr + m.voltage_offset_v
    )


def throttle_by_hand(power: float, ratio: float, cfg: Config = CFG) -> float:
    """Eq 22 by hand: the larger root of A T^2 + B T + C = 0 from Eqs 17 and 19."""
    m = cfg.motors
    ai, bi = m.current_slope_a_per_pct, m.current_offset_a
    au, bu = m.voltage_slope_v_per_pct, m.voltage_offset_v
    a = ai * au * (ratio**2 + (1 - ratio) ** 2)
    b = ai * bu + au * bi  # both motors share the same linear term once summed over the split
    c = 2 * bi * bu - power
    return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)


def eq25(cf: np.ndarray, floor: float = 0.0) -> np.ndarray:
    """Eq 25 per power row (last axis), re-implemented here, bounded below by ``floor``."""
    lo = cf.min(axis=-1, keepdims=True)
    hi = cf.max(axis=-1, keepdims=True)
    return np.maximum(floor, FACTOR * (cf - lo) / (hi - lo))


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def model_w() -> Model:
    return build_model(CFG)


@pytest.fixture(scope="module")
def ds_w(model_w: Model) -> xr.Dataset:
    """Weight reading, powers 10, 15, 30 W (30 W has infeasible ends)."""
    return analysis.sweep(CFG, (10.0, 15.0, 30.0), R5, model=model_w)


@pytest.fixture(scope="module")
def ds_kp() -> xr.Dataset:
    """Kinematic reading with the printed Eq 3-4 kinematics: the fixed point exists."""
    return analysis.sweep(CFG_KP, (10.0, 15.0), R11)


@pytest.fixture(scope="module")
def ds_kk() -> xr.Dataset:
    """Kinematic reading with the default periodic kinematics: no converged fixed point."""
    return analysis.sweep(CFG_KK, (10.0, 15.0), R11)


@pytest.fixture(scope="module")
def eff_w(model_w: Model) -> analysis.EfficiencySolution:
    # 150 g is beyond every ratio's reach; 60 g is beyond ratios 0.75 and 1 only
    return analysis.efficiency(CFG, (30.0, 60.0, 150.0), R5, model=model_w)


@pytest.fixture(scope="module")
def eff_kp() -> analysis.EfficiencySolution:
    return analysis.efficiency(CFG_KP, (30.0, 60.0), R5)


def float_vars(ds: xr.Dataset) -> list[str]:
    return [k for k in ds.data_vars if np.issubdtype(ds[k].dtype, np.floating)]


# --------------------------------------------------------------------------- sweep


def test_sweep_dims_coords_units(ds_w: xr.Dataset) -> None:
    assert ds_w.sizes == {"power": 3, "ratio": 5}
    np.testing.assert_array_equal(ds_w["power"].values, [10.0, 15.0, 30.0])
    np.testing.assert_array_equal(ds_w["ratio"].values, R5)
    assert ds_w["power"].attrs["units"] == "W"
    assert ds_w["ratio"].attrs["units"] == "1"
    assert len(ds_w.data_vars) > 30
    for name, var in ds_w.data_vars.items():
        assert var.dims == ("power", "ratio"), name
        assert "units" in var.attrs, name
    assert ds_w["lift_g"].attrs["units"] == "g"
    assert ds_w["omega_rad_s"].attrs["units"] == "rad/s"


def test_sweep_attrs_record_config_and_version(ds_w: xr.Dataset) -> None:
    a = ds_w.attrs
    for key in ("config_json", "readings_json", "hfwr_version", "converged"):
        assert key in a, key
    assert a["hfwr_version"] == hfwr.__version__
    assert Config.model_validate_json(a["config_json"]) == CFG
    assert json.loads(a["readings_json"]) == CFG.readings.model_dump()
    assert analysis.config_from_attrs(ds_w) == json.loads(CFG.model_dump_json())
    assert a["converged"] == 1
    assert a["mu_coupling"] == "weight"


def test_sweep_keeps_infeasible_points(ds_w: xr.Dataset) -> None:
    feas = ds_w["feasible"].values
    reason = ds_w["reason"].values
    # every infeasible point has a reason, every feasible one none
    assert np.all((reason == "") == feas)
    # 10 and 15 W: all in range; 30 W at ratio 0 and 1 one motor runs past 100 %
    assert feas[:2].all()
    np.testing.assert_array_equal(feas[2], [False, True, True, True, False])

    thr = throttle_by_hand(30.0, 0.0)
    assert thr == pytest.approx(103.72, abs=0.01)
    p30 = ds_w.sel(power=30.0)
    assert float(p30["throttle_rot"].sel(ratio=0.0)) == pytest.approx(thr, rel=1e-10)
    assert float(p30["throttle_flap"].sel(ratio=1.0)) == pytest.approx(thr, rel=1e-10)
    r0 = str(p30["reason"].sel(ratio=0.0).values)
    assert "rotation throttle" in r0 and f"{thr:.1f}" in r0 and "103.7" in r0
    r1 = str(p30["reason"].sel(ratio=1.0).values)
    assert "flap throttle" in r1 and "103.7" in r1
    # the infeasible points are still solved: finite, positive lift
    assert float(p30["lift_g"].sel(ratio=0.0)) > 0


def test_sweep_throttles_match_eq22_by_hand(ds_w: xr.Dataset) -> None:
    for p in ds_w["power"].values:
        for r in ds_w["ratio"].values:
            thr = throttle_by_hand(float(p), float(r))
            pt = ds_w.sel(power=p, ratio=r)
            assert float(pt["throttle_input"]) == pytest.approx(thr, rel=1e-10)
            assert float(pt["throttle_flap"]) == pytest.approx(r * thr, rel=1e-10, abs=1e-12)
            got_p = motor_power_by_hand(r * thr) + motor_power_by_hand((1 - r) * thr)
            assert got_p == pytest.approx(float(p), rel=1e-10)


@pytest.mark.parametrize("which", ["ds_w", "ds_kp", "ds_kk"])
def test_sweep_no_nan(which: str, request: pytest.FixtureRequest) -> None:
    ds = request.getfixturevalue(which)
    names = float_vars(ds)
    assert "lift_g" in names and "mu" in names
    for name in names:
        assert np.all(np.isfinite(ds[name].values)), name


# --------------------------------------------------------------------------- Eq 23-25 on a sweep


def test_weight_reading_mu_is_eq25_of_cf_up(ds_w: xr.Dataset) -> None:
    mu = ds_w["mu"].values
    cf = np.abs(ds_w["cz_up"].values) + np.abs(ds_w["cx_up"].values)  # Eq 24
    np.testing.assert_allclose(ds_w["cf_up"].values, cf, rtol=1e-14)
    np.testing.assert_allclose(mu, eq25(cf), rtol=0, atol=1e-14)
    assert np.all(mu >= 0.0) and np.all(mu <= FACTOR)
    for row_cf, row_mu in zip(cf, mu, strict=True):
        assert row_mu[np.argmin(row_cf)] == 0.0
        assert row_mu[np.argmax(row_cf)] == FACTOR
    # the kinematics ran at the fixed stroke split
    np.testing.assert_array_equal(ds_w["mu_kinematic"].values, CFG.cycle.mu_fixed)
    # Eq 23 with Eq 25's weight
    cz = mu * ds_w["cz_up"].values + (1 - mu) * ds_w["cz_down"].values
    np.testing.assert_allclose(ds_w["cz_mean"].values, cz, rtol=1e-14, atol=1e-15)
    cx = mu * ds_w["cx_up"].values + (1 - mu) * ds_w["cx_down"].values
    np.testing.assert_allclose(ds_w["cx_mean"].values, cx, rtol=1e-14, atol=1e-15)


def test_kinematic_paper_mu_is_a_fixed_point(ds_kp: xr.Dataset) -> None:
    a = ds_kp.attrs
    assert a["mu_coupling"] == "kinematic"
    assert a["mu_converged"] == 1
    assert a["converged"] == 1
    tol = CFG_KP.numerics.mu_tol
    assert a["mu_residual"] <= tol
    mu = ds_kp["mu"].values
    np.testing.assert_array_equal(ds_kp["mu_kinematic"].values, mu)
    assert np.all(mu >= FLOOR) and np.all(mu <= FACTOR + ULP_BOUND)
    # not a degenerate solution: each row spans floor..0.65 with interior values
    assert np.all(mu.min(axis=1) == FLOOR)
    np.testing.assert_allclose(mu.max(axis=1), FACTOR, atol=ULP_BOUND)
    assert np.all(((mu > FLOOR + 1e-3) & (mu < FACTOR - 1e-3)).sum(axis=1) >= 3)
    # Eq 25 re-evaluated on the C_f,up of the returned points reproduces mu
    cf = np.abs(ds_kp["cz_up"].values) + np.abs(ds_kp["cx_up"].values)
    g = eq25(cf, FLOOR)
    assert np.max(np.abs(g - mu)) <= tol
    g2 = np.maximum(FLOOR, upstroke_fraction(ds_kp["cf_up"].values, FACTOR))
    assert np.max(np.abs(g2 - mu)) <= tol


def test_kinematic_periodic_does_not_converge(ds_kk: xr.Dataset) -> None:
    a = ds_kk.attrs
    assert a["mu_converged"] == 0
    assert a["converged"] == 0
    tol = CFG_KK.numerics.mu_tol
    assert a["mu_residual"] > 100 * tol
    assert 0.01 < a["mu_residual"] < 0.3  # documented: residual of order 0.1
    # the reported residual is the true one at the returned mu (it does not pretend)
    mu = ds_kk["mu"].values
    cf = np.abs(ds_kk["cz_up"].values) + np.abs(ds_kk["cx_up"].values)
    true_res = float(np.max(np.abs(eq25(cf, FLOOR) - mu)))
    assert a["mu_residual"] == pytest.approx(true_res, rel=1e-6, abs=1e-12)
    assert np.all(mu >= FLOOR) and np.all(mu <= 1 - FLOOR)


# --------------------------------------------------------------------------- netCDF


def test_netcdf_round_trip(ds_w: xr.Dataset, tmp_path: Path) -> None:
    path = tmp_path / "sweep.nc"
    ds_w.to_netcdf(path, engine="h5netcdf")
    back = xr.load_dataset(path, engine="h5netcdf")
    assert set(back.variables) == set(ds_w.variables)
    for name in ds_w.variables:
        a, b = ds_w[name], back[name]
        assert a.dims == b.dims, name
        assert a.attrs == b.attrs, name
        if a.dtype.kind in "US":
            assert b.dtype.kind in "US", name
            assert a.values.tolist() == b.values.astype(str).tolist(), name
        else:
            assert a.dtype == b.dtype, name
            np.testing.assert_array_equal(a.values, b.values, err_msg=name)
    assert back.attrs == ds_w.attrs
    assert Config.model_validate_json(back.attrs["config_json"]) == CFG
    # an infeasible reason survives as text
    assert "103.7" in str(back["reason"].sel(power=30.0, ratio=0.0).values)
    xr.testing.assert_identical(ds_w, back)


# --------------------------------------------------------------------------- order


def _assert_same_per_ratio(a: xr.Dataset, b: xr.Dataset, rtol: float, atol: float) -> None:
    a, b = a.sortby("ratio"), b.sortby("ratio")
    np.testing.assert_array_equal(a["ratio"].values, b["ratio"].values)
    for name in a.data_vars:
        if name == "iterations":  # solver diagnostic, not a result
            continue
        x, y = a[name].values, b[name].values
        if np.issubdtype(x.dtype, np.floating):
            np.testing.assert_allclose(x, y, rtol=rtol, atol=atol, err_msg=name)
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)


SHUFFLED = [0.0, 0.5, 1.0, 0.25, 0.75]


@pytest.mark.parametrize(
    ("cfg", "rtol", "atol"),
    [(CFG, 1e-12, 1e-12), (CFG_KP, 1e-7, 1e-8)],
    ids=["weight", "kinematic-paper"],
)
def test_sweep_independent_of_ratio_order(cfg: Config, rtol: float, atol: float) -> None:
    shuffled = analysis.sweep(cfg, (10.0, 15.0), SHUFFLED)
    ordered = analysis.sweep(cfg, (10.0, 15.0), sorted(SHUFFLED))
    np.testing.assert_array_equal(shuffled["ratio"].values, SHUFFLED)  # order as given
    assert shuffled.attrs["mu_converged"] == ordered.attrs["mu_converged"] == 1
    _assert_same_per_ratio(shuffled, ordered, rtol, atol)


# --------------------------------------------------------------------------- optimum


@pytest.fixture(scope="module")
def opt15(model_w: Model) -> dict[str, object]:
    ds = analysis.sweep(CFG, (15.0,), R5, model=model_w)
    (row,) = analysis.optimum(CFG, ds, model=model_w)
    return row


def test_optimum_lift_agrees_with_fine_grid(opt15: dict[str, object], model_w: Model) -> None:
    r_opt = opt15["ratio_max_lift"]
    assert isinstance(r_opt, float)
    # the grid optimum is 0.25 (interior); the refinement moves into (0, 0.25)
    assert 0.0 < r_opt < 0.25
    # fine grid (step 0.01) over ratios > 0: ratio 0 is the static wing, a discontinuity
    fine = np.round(np.arange(0.01, 0.301, 0.01), 10)
    ds_f = analysis.sweep(CFG, (15.0,), fine, model=model_w)
    lift = ds_f["lift_g"].values[0]
    assert ds_f["feasible"].values.all()
    i = int(np.argmax(lift))
    assert 0 < i < fine.size - 1  # the fine-grid optimum is interior too
    assert abs(r_opt - fine[i]) <= 0.01
    # the refined value is the model's lift at the refined ratio and at least the grid best
    lift_max = opt15["lift_max_g"]
    assert isinstance(lift_max, float)
    assert lift_max >= lift[i] - 1e-6
    assert operating_point(CFG, 15.0, r_opt, model=model_w).lift_g == pytest.approx(
        lift_max, rel=1e-9
    )
    # gain vs the pure rotor (ratio 0 of the sweep)
    base = operating_point(CFG, 15.0, 0.0, model=model_w).lift_g
    assert opt15["rotor_feasible"] is True
    assert opt15["lift_gain_vs_rotor"] == pytest.approx(lift_max / base, rel=1e-9)


def test_optimum_independent_of_ratio_order() -> None:
    _, o1 = analysis.sweep_with_optimum(CFG, (15.0,), SHUFFLED)
    _, o2 = analysis.sweep_with_optimum(CFG, (15.0,), sorted(SHUFFLED))
    for k, v in o2[0].items():
        if isinstance(v, float):
            assert o1[0][k] == pytest.approx(v, rel=1e-9), k
        else:
            assert o1[0][k] == v, k


def test_optimum_independent_of_power_order() -> None:
    _, o_sorted = analysis.sweep_with_optimum(CFG, (10.0, 15.0), R5)
    _, o_rev = analysis.sweep_with_optimum(CFG, (15.0, 10.0), R5)
    by_p = {o["power_w"]: o for o in o_rev}
    for o in o_sorted:
        assert by_p[o["power_w"]]["ratio_max_lift"] == pytest.approx(o["ratio_max_lift"])


def test_optimum_refined_ratio_is_feasible(model_w: Model) -> None:
    ds = analysis.sweep(CFG, (30.0,), R5, model=model_w)
    (row,) = analysis.optimum(CFG, ds, model=model_w)
    r = row["ratio_max_lift"]
    assert r is not None
    pt = operating_point(CFG, 30.0, r, model=model_w)
    assert pt.feasible, pt.reason


# --------------------------------------------------------------------------- Eq 26


@pytest.mark.parametrize("which", ["eff_w", "eff_kp"])
def test_efficiency_lift_matches_target(which: str, request: pytest.FixtureRequest) -> None:
    sol: analysis.EfficiencySolution = request.getfixturevalue(which)
    ds = sol.dataset
    assert ds["power_w"].dims == ("lift", "ratio")
    feas = ds["feasible"].values
    assert feas.any() and not feas.all()
    target = np.broadcast_to(ds["lift"].values[:, None], feas.shape)
    model_lift = ds["lift_g_model"].values
    assert np.all(np.abs(model_lift - target)[feas] <= 0.1)
    eps = ds["efficiency_g_per_w"].values
    np.testing.assert_allclose(eps[feas], (target / ds["power_w"].values)[feas], rtol=1e-12)
    # powers inside idle .. largest in-range power
    p_hi = analysis.max_power(ds["ratio"].values, CFG)
    assert np.all(ds["power_w"].values[feas] <= np.broadcast_to(p_hi, feas.shape)[feas])
    idle = 2 * CFG.motors.current_offset_a * CFG.motors.voltage_offset_v  # Eq 17 at Thr = 0
    assert np.all(ds["power_w"].values > idle)
    # unreachable: flagged with the reason and the model's lift falls short
    for i, j in zip(*np.nonzero(~feas), strict=True):
        reason = str(ds["reason"].values[i, j])
        assert reason != ""
        if "not reached" in reason:
            assert model_lift[i, j] < target[i, j] - 0.1
    if which == "eff_kp":
        mu = ds["mu"].values
        assert np.all(mu >= FLOOR) and np.all(mu <= FACTOR + ULP_BOUND)
        assert ds.attrs["mu_converged"] == 1


def test_efficiency_unreachable_targets(eff_w: analysis.EfficiencySolution) -> None:
    ds = eff_w.dataset
    # ratio 1 (flapping only) never lifts 30 g; 150 g is out of every ratio's reach
    for lift, ratio in [(30.0, 1.0), (60.0, 1.0), (60.0, 0.75)]:
        pt = ds.sel(lift=lift, ratio=ratio)
        assert not bool(pt["feasible"])
        assert "not reached" in str(pt["reason"].values)
    row = ds.sel(lift=150.0)
    assert not row["feasible"].values.any()
    assert all("not reached" in str(s) for s in row["reason"].values)
    # the flagged maximum is the model's lift at the largest in-range power
    p_max = float(analysis.max_power(1.0, CFG))
    top = operating_point(CFG, p_max, 1.0).lift_g
    assert f"{top:.1f} g" in str(ds["reason"].sel(lift=30.0, ratio=1.0).values)
    assert f"{p_max:.1f} W" in str(ds["reason"].sel(lift=30.0, ratio=1.0).values)
    assert top < 30.0
    (t150,) = [t for t in eff_w.targets if t["lift_g"] == 150.0]
    assert t150["ratio_opt"] is None and t150["efficiency_ratio_vs_rotor"] is None


@pytest.mark.parametrize("which", ["eff_w", "eff_kp"])
def test_efficiency_targets_consistent(which: str, request: pytest.FixtureRequest) -> None:
    sol: analysis.EfficiencySolution = request.getfixturevalue(which)
    ds = sol.dataset
    assert [t["lift_g"] for t in sol.targets] == ds["lift"].values.tolist()
    for t in sol.targets:
        row = ds.sel(lift=t["lift_g"])
        feas = row["feasible"].values
        eps = row["efficiency_g_per_w"].values
        assert [p["ratio"] for p in t["points"]] == row["ratio"].values.tolist()
        assert [p["feasible"] for p in t["points"]] == feas.tolist()
        if not feas.any():
            assert t["ratio_opt"] is None
            continue
        j = int(np.argmax(np.where(feas, eps, -np.inf)))
        assert t["ratio_opt"] == float(row["ratio"].values[j])
        assert t["efficiency_opt_g_per_w"] == pytest.approx(eps[j], rel=1e-12)
        base = float(row["efficiency_g_per_w"].sel(ratio=0.0))
        assert bool(row["feasible"].sel(ratio=0.0))
        assert t["efficiency_rotor_g_per_w"] == pytest.approx(base, rel=1e-12)
        assert t["efficiency_ratio_vs_rotor"] == pytest.approx(eps[j] / base, rel=1e-12)
        assert t["efficiency_ratio_vs_rotor"] >= 1.0


def test_efficiency_weight_power_is_root_of_lift(eff_w: analysis.EfficiencySolution) -> None:
    # independent check: the single-point solver at the returned power gives the target lift
    ds = eff_w.dataset
    pt = ds.sel(lift=30.0, ratio=0.25)
    op = operating_point(CFG, float(pt["power_w"]), 0.25)
    assert op.lift_g == pytest.approx(30.0, abs=0.1)
    assert op.feasible


@pytest.mark.parametrize(
    ("lifts", "ratios", "match"),
    [
        ((0.0,), R5, "lift"),
        ((-5.0,), R5, "lift"),
        ((30.0, float("nan")), R5, "lift"),
        ((30.0,), (0.0, 1.5), "ratio"),
        ((30.0,), (-0.1, 0.5), "ratio"),
        ((30.0,), (0.0, 0.5, 0.5), "distinct"),
    ],
)
def test_efficiency_bad_inputs(
    lifts: tuple[float, ...], ratios: tuple[float, ...], match: str, model_w: Model
) -> None:
    with pytest.raises(InputError, match=match):
        analysis.efficiency(CFG, lifts, ratios, model=model_w)


def test_efficiency_infinite_lift_is_input_error(model_w: Model) -> None:
    with pytest.raises(InputError, match="lift"):
        analysis.efficiency(CFG, (float("inf"),), R5, model=model_w)


# --------------------------------------------------------------------------- parse_range


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("0:1:0.25", [0.0, 0.25, 0.5, 0.75, 1.0]),
        ("10,15", [10.0, 15.0]),
        (" 10 , 15 ", [10.0, 15.0]),
        ("0:0.3:0.1", [0.0, 0.1, 0.2, 0.3]),
        ("5", [5.0]),
        ("2:2:1", [2.0]),
    ],
)
def test_parse_range(text: str, expected: list[float]) -> None:
    got = analysis.parse_range(text, "ratios")
    assert got == pytest.approx(expected, abs=1e-12)
    assert len(got) == len(expected)


def test_parse_range_tenths_include_stop() -> None:
    got = analysis.parse_range("0:1:0.1", "ratios")
    assert len(got) == 11
    assert got[-1] == 1.0 and got[0] == 0.0
    np.testing.assert_allclose(got, np.linspace(0, 1, 11), atol=1e-12)


@pytest.mark.parametrize(
    "text", ["", ",", "a", "0:1", "0:1:0", "0:1:-0.1", "1:0:0.1", "1:2:3:4", "1;2", "nan", "1,inf"]
)
def test_parse_range_rejects(text: str) -> None:
    with pytest.raises(InputError, match="ratios"):
        analysis.parse_range(text, "ratios")


# --------------------------------------------------------------------------- max_power


@pytest.mark.parametrize("ratio", [0.0, 0.1, 0.25, 0.5, 0.6, 0.75, 1.0])
def test_max_power_by_hand(ratio: float) -> None:
    # the busier motor at 100 %: Thr_input = 100 / max(theta, 1 - theta), Eq 17 per motor
    busier = max(ratio, 1 - ratio)
    thr = 100.0 / busier
    expected = motor_power_by_hand(ratio * thr) + motor_power_by_hand((1 - ratio) * thr)
    got = float(analysis.max_power(ratio, CFG))
    assert got == pytest.approx(expected, rel=1e-12)
    # and back through Eq 22: that power puts the busier motor exactly at 100 %
    sp = split_power(got, ratio, CFG.motors)
    assert max(float(sp.throttle_flap), float(sp.throttle_rot)) == pytest.approx(100.0, rel=1e-9)
    assert bool(sp.feasible)


def test_max_power_values_and_vectorised() -> None:
    # ratio 0.5: both motors at 100 %, 2 P(100); ratio 0 and 1: P(100) + P(0)
    p100, p0 = motor_power_by_hand(100.0), motor_power_by_hand(0.0)
    got = analysis.max_power(np.array([0.0, 0.5, 1.0]), CFG)
    np.testing.assert_allclose(got, [p100 + p0, 2 * p100, p100 + p0], rtol=1e-12)
    assert 2 * p100 == pytest.approx(55.83, abs=0.01)
