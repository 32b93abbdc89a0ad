"""Tests of hfwr.calibrate and ``hfwr calibrate``: CSV validation, the Eq 17-18 motor fit, the
DC motor fit from bench data with speed, the model fit (known parameters plus seeded noise fitted
back within their intervals) and the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import typer
from scipy import stats
from typer.testing import CliRunner

from hfwr.calibrate import (
    BENCH_COLUMNS,
    LIFT_COLUMNS,
    PARAMETERS,
    Table,
    config_toml,
    fit_dc_motor,
    fit_line,
    fit_model,
    fit_motor,
    load_bench_csv,
    load_lift_csv,
    model_config_toml,
    model_fit_figure,
    motor_config_toml,
    motor_fit_figure,
    parse_assignments,
    parse_parameters,
    predict_lift,
)
from hfwr.cli.calibrate import calibrate_app
from hfwr.config import Config, default_config, load_config
from hfwr.errors import ConfigError, DataError, InputError
from hfwr.output.io import dumps_json
from hfwr.point import evaluate_points
from hfwr.readings import build_model

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SRC = ROOT / "src"

# Paper Eq 17 / Eq 18 coefficients, typed in from the paper (not read from the package).
EQ = {
    "current": (0.08811, 0.5217),
    "voltage": (0.02817, 0.1742),
    "frequency": (0.2, 3.386e-16),
    "torque": (0.00143, 0.000108),
}
COLUMN = {
    "current": "current_a",
    "voltage": "voltage_v",
    "frequency": "frequency_hz",
    "torque": "torque_nm",
}

CFG = default_config()


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def write_rows(path: Path, header: list[str], rows: list[list[float]]) -> Path:
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in row) for row in rows]
    return write(path, "\n".join(lines) + "\n")


def bench_file(
    path: Path, thr: np.ndarray, noise: dict[str, float] | None = None, seed: int = 0
) -> Path:
    rng = np.random.default_rng(seed)
    cols = {}
    for q, (a, b) in EQ.items():
        sigma = (noise or {}).get(q, 0.0)
        cols[q] = a * thr + b + (rng.normal(0.0, sigma, thr.size) if sigma else 0.0)
    header = ["throttle_pct", *COLUMN.values()]
    rows = [[t, *(cols[q][i] for q in EQ)] for i, t in enumerate(thr)]
    return write_rows(path, header, rows)


def sig(x: float, n: int = 4) -> str:
    return f"{x:.{n - 1}e}"


def one_line(err: pytest.ExceptionInfo[ConfigError]) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


# --------------------------------------------------------------------------- CSV validation

GOOD_BENCH = "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,2.3,0.73\n30,3.2,1.02\n"
GOOD_LIFT = "power_w,ratio,lift_g\n10,0.5,40\n10,0.5,41\n15,0.25,60\n"

# (file text, words the one-line message must contain)
BAD_BENCH = {
    "missing column": ("throttle_pct,current_a\n10,1\n", ["header (line 1)", "voltage_v"]),
    "wrong unit": (
        "throttle_pct,current_mA,voltage_v\n10,1400,0.46\n",
        ["header (line 1)", "current_mA", "wrong unit", "current_a"],
    ),
    "no unit": ("throttle_pct,current,voltage_v\n10,1,0.46\n", ["column current", "current_a"]),
    "non-numeric cell": (
        "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,abc,0.73\n",
        ["row 2 (line 3)", "column current_a", "'abc'"],
    ),
    "empty file": ("", ["line 1", "empty file", "throttle_pct", "current_a", "voltage_v"]),
    "blank file": ("\n  \n", ["line 1", "empty file", "current_a"]),
    "header only": (
        "throttle_pct,current_a,voltage_v\n",
        ["row 1 (line 2)", "no data rows", "current_a"],
    ),
    "NaN cell": (
        "throttle_pct,current_a,voltage_v\n10,1.4,nan\n",
        ["row 1 (line 2)", "column voltage_v", "finite"],
    ),
    "inf cell": (
        "throttle_pct,current_a,voltage_v\n10,inf,0.4\n",
        ["row 1 (line 2)", "column current_a", "finite"],
    ),
    "negative current": (
        "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,-2.3,0.73\n",
        ["row 2 (line 3)", "column current_a", "negative"],
    ),
    "negative voltage": (
        "throttle_pct,current_a,voltage_v\n10,1.4,-0.46\n",
        ["row 1 (line 2)", "column voltage_v", "negative"],
    ),
    "throttle above 100": (
        "throttle_pct,current_a,voltage_v\n120,1.4,0.46\n",
        ["row 1 (line 2)", "column throttle_pct", "100"],
    ),
    "negative torque": (
        "throttle_pct,current_a,voltage_v,torque_nm\n10,1.4,0.46,-0.01\n",
        ["row 1 (line 2)", "column torque_nm", "negative"],
    ),
    "empty required cell": (
        "throttle_pct,current_a,voltage_v\n10,,0.46\n",
        ["row 1 (line 2)", "column current_a", "empty"],
    ),
    "short row": ("throttle_pct,current_a,voltage_v\n10,1.4\n", ["row 1 (line 2)", "2 cells"]),
    "numbers as header": (
        "10,1.4,0.46\n20,2.3,0.73\n",
        ["header (line 1)", "numbers", "throttle_pct"],
    ),
    "duplicate column": (
        "throttle_pct,current_a,Current_A,voltage_v\n10,1,1,1\n",
        ["header (line 1)", "Current_A", "duplicate"],
    ),
    "row after blank lines": (
        "throttle_pct,current_a,voltage_v\n\n10,1.4,0.46\n\n20,x,1\n",
        ["row 2 (line 5)", "column current_a"],
    ),
    "speed as omega": (
        "throttle_pct,current_a,voltage_v,omega_rad_s\n10,1.4,0.46,700\n",
        ["header (line 1)", "omega_rad_s", "rpm"],
    ),
    "negative rpm": (
        "throttle_pct,current_a,voltage_v,rpm\n10,1.4,0.46,-5\n",
        ["row 1 (line 2)", "column rpm", "negative"],
    ),
}

BAD_LIFT = {
    "missing column": ("power_w,ratio\n10,0.5\n", ["header (line 1)", "lift_g"]),
    "wrong unit": (
        "power_w,ratio,lift_N\n10,0.5,0.4\n",
        ["header (line 1)", "lift_N", "wrong unit", "lift_g"],
    ),
    "wrong power unit": ("power_mw,ratio,lift_g\n10,0.5,4\n", ["power_mw", "power_w"]),
    "ratio in percent": ("power_w,ratio_pct,lift_g\n10,50,4\n", ["ratio_pct", "wrong unit"]),
    "rpm as omega": ("power_w,ratio,lift_g,omega_rad_s\n10,0.5,4,100\n", ["omega_rad_s", "rpm"]),
    "non-numeric cell": (
        "power_w,ratio,lift_g\n10,0.5,4\n12,half,5\n",
        ["row 2 (line 3)", "column ratio", "'half'"],
    ),
    "empty file": ("", ["line 1", "empty file", "power_w", "ratio", "lift_g"]),
    "header only": ("power_w,ratio,lift_g\n", ["row 1 (line 2)", "no data rows", "lift_g"]),
    "NaN cell": (
        "power_w,ratio,lift_g\n10,0.5,NaN\n",
        ["row 1 (line 2)", "column lift_g", "finite"],
    ),
    "negative lift": (
        "power_w,ratio,lift_g\n10,0.5,4\n10,0.5,-1\n",
        ["row 2 (line 3)", "column lift_g", "negative"],
    ),
    "negative power": (
        "power_w,ratio,lift_g\n-10,0.5,4\n",
        ["row 1 (line 2)", "column power_w", "negative"],
    ),
    "ratio above 1": (
        "power_w,ratio,lift_g\n10,1.5,4\n",
        ["row 1 (line 2)", "column ratio", "[0, 1]"],
    ),
    "negative rpm": (
        "power_w,ratio,lift_g,rpm\n10,0.5,4,-3\n",
        ["row 1 (line 2)", "column rpm", "negative"],
    ),
}


@pytest.mark.parametrize("case", list(BAD_BENCH))
def test_malformed_bench_file_names_row_and_column(tmp_path: Path, case: str) -> None:
    text, words = BAD_BENCH[case]
    path = write(tmp_path / "bench.csv", text)
    with pytest.raises(DataError) as err:
        load_bench_csv(path)
    msg = one_line(err)
    assert msg.startswith(str(path)), msg
    for w in words:
        assert w in msg, (w, msg)
    assert "row" in msg or "line" in msg


@pytest.mark.parametrize("case", list(BAD_LIFT))
def test_malformed_lift_file_names_row_and_column(tmp_path: Path, case: str) -> None:
    text, words = BAD_LIFT[case]
    path = write(tmp_path / "lift.csv", text)
    with pytest.raises(DataError) as err:
        load_lift_csv(path)
    msg = one_line(err)
    for w in words:
        assert w in msg, (w, msg)


def test_missing_file_and_binary_file(tmp_path: Path) -> None:
    with pytest.raises(DataError, match="no such"):
        load_bench_csv(tmp_path / "nope.csv")
    p = tmp_path / "bin.csv"
    p.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(DataError, match="UTF-8"):
        load_bench_csv(p)


def test_valid_files_load_with_bom_case_blank_lines_and_extra_columns(tmp_path: Path) -> None:
    text = (
        "\ufeffThrottle_PCT, Current_A ,voltage_v,frequency_hz,notes\n"
        "10,1.4,0.46,,first\n\n20,2.3,0.73,4.0,\n30,3.2,1.02,6.1,x\n"
    )
    t = load_bench_csv(write(tmp_path / "b.csv", text))
    assert t.n_rows == 3
    assert t.lines.tolist() == [2, 4, 5]
    np.testing.assert_array_equal(t["throttle_pct"], [10, 20, 30])
    np.testing.assert_array_equal(t["current_a"], [1.4, 2.3, 3.2])
    assert math.isnan(t["frequency_hz"][0]) and t["frequency_hz"][2] == 6.1
    assert t.has("frequency_hz") and not t.has("torque_nm")
    assert t.ignored == ("notes",)
    lift = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    assert lift.n_rows == 3 and not lift.has("rpm")


def test_schemas_carry_units_in_names() -> None:
    names = {c.name for c in BENCH_COLUMNS} | {c.name for c in LIFT_COLUMNS}
    assert names == {
        "throttle_pct",
        "current_a",
        "voltage_v",
        "frequency_hz",
        "torque_nm",
        "power_w",
        "ratio",
        "lift_g",
        "rpm",
    }
    assert [c.name for c in BENCH_COLUMNS if c.required] == [
        "throttle_pct",
        "current_a",
        "voltage_v",
    ]
    assert [c.name for c in LIFT_COLUMNS if c.required] == ["power_w", "ratio", "lift_g"]
    assert [c.name for c in BENCH_COLUMNS if not c.required] == ["frequency_hz", "torque_nm", "rpm"]


# --------------------------------------------------------------------------- motor fit


def test_noiseless_eq17_18_returns_paper_coefficients_to_4_sf(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(0.0, 100.1, 10.0))
    fit = fit_motor(load_bench_csv(path), CFG)
    for q, (a, b) in EQ.items():
        f = fit.fits[q]
        assert sig(f.slope) == sig(a), (q, f.slope)
        if q == "frequency":  # printed 3.386e-16: zero to machine precision
            assert abs(f.offset) < 1e-12
        else:
            assert sig(f.offset) == sig(b), (q, f.offset)
        assert f.r2 == pytest.approx(1.0, abs=1e-12)
    m = fit.config.motors
    assert sig(m.current_slope_a_per_pct) == sig(0.08811)
    assert sig(m.voltage_offset_v) == sig(0.1742)
    assert sig(m.torque_slope_nm_per_pct) == sig(0.00143)
    assert fit.kept == ()


def test_noisy_motor_fit_covers_true_values_with_its_95pct_intervals(tmp_path: Path) -> None:
    noise = {"current": 0.02, "voltage": 0.01, "frequency": 0.15, "torque": 3e-5}
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 5.0), noise, seed=20261214)
    fit = fit_motor(load_bench_csv(path), CFG)
    for q, (a, b) in EQ.items():
        f = fit.fits[q]
        assert f.slope_ci95[0] <= a <= f.slope_ci95[1], (q, a, f.slope_ci95)
        assert f.offset_ci95[0] <= max(b, 0.0) <= f.offset_ci95[1] or f.offset_fixed, q
        assert f.slope_ci95[0] < f.slope < f.slope_ci95[1]
        assert f.r2 > 0.99
        # standard errors agree with scipy's linregress
        if not f.offset_fixed:
            lr = stats.linregress(f.throttle, f.measured)
            assert f.slope == pytest.approx(lr.slope, rel=1e-10)
            assert f.offset == pytest.approx(lr.intercept, rel=1e-8, abs=1e-14)
            assert f.slope_stderr == pytest.approx(lr.stderr, rel=1e-8)
            assert f.offset_stderr == pytest.approx(lr.intercept_stderr, rel=1e-8)
            assert f.r2 == pytest.approx(lr.rvalue**2, rel=1e-10)


def test_negative_offset_consistent_with_zero_is_fitted_through_origin(tmp_path: Path) -> None:
    thr = np.array([10.0, 20.0, 30.0, 40.0])
    f_meas = 0.2 * thr + np.array([-0.05, 0.04, -0.06, 0.02])  # offset about -0.04 +- 0.07
    text = "throttle_pct,current_a,voltage_v,frequency_hz\n" + "".join(
        f"{t},{0.08811 * t + 0.5217},{0.02817 * t + 0.1742},{f}\n"
        for t, f in zip(thr, f_meas, strict=True)
    )
    fit = fit_motor(load_bench_csv(write(tmp_path / "b.csv", text)), CFG)
    f = fit.fits["frequency"]
    assert f.offset_fixed and f.offset == 0.0 and f.offset_stderr is None
    assert f.slope == pytest.approx(float(thr @ f_meas / (thr @ thr)))
    assert any("frequency_hz" in w for w in fit.warnings)
    assert fit.config.motors.frequency_offset_hz == 0.0
    # torque not measured: kept from the base configuration
    assert fit.kept == ("torque_slope_nm_per_pct", "torque_offset_nm")
    assert fit.config.motors.torque_slope_nm_per_pct == CFG.motors.torque_slope_nm_per_pct


def test_significantly_negative_offset_is_a_clear_error(tmp_path: Path) -> None:
    text = "throttle_pct,current_a,voltage_v\n" + "".join(
        f"{t},{0.088 * t - 0.5 + 0.001 * (-1) ** t},{0.028 * t + 0.17}\n" for t in range(10, 60, 10)
    )
    with pytest.raises(DataError) as err:
        fit_motor(load_bench_csv(write(tmp_path / "b.csv", text)), CFG)
    msg = one_line(err)
    assert "current_a" in msg and "negative" in msg and "current_offset_a" in msg


def test_motor_fit_needs_three_rows_and_two_throttles(tmp_path: Path) -> None:
    two = write(tmp_path / "two.csv", "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,2.3,0.7\n")
    with pytest.raises(DataError, match="at least 3"):
        fit_motor(load_bench_csv(two), CFG)
    same = write(
        tmp_path / "same.csv", "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n10,1.5,0.5\n10,1,1\n"
    )
    with pytest.raises(DataError, match="two throttles"):
        fit_line(load_bench_csv(same), "current")
    flat = write(
        tmp_path / "flat.csv", "throttle_pct,current_a,voltage_v\n10,3,0.46\n20,2,0.7\n30,1,1\n"
    )
    with pytest.raises(DataError, match="slope"):
        fit_motor(load_bench_csv(flat), CFG)


def test_motor_toml_is_a_whole_config_load_config_accepts(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 10.0), {"current": 0.01})
    fit = fit_motor(load_bench_csv(path), CFG)
    out = write(tmp_path / "motor.toml", motor_config_toml(fit))
    cfg = load_config(out)
    for f in fit.fits.values():
        assert getattr(cfg.motors, f.slope_field) == pytest.approx(f.slope, rel=1e-9)
        assert getattr(cfg.motors, f.offset_field) == pytest.approx(f.offset, rel=1e-9, abs=1e-15)
    base = CFG.model_dump(exclude={"motors", "source_dir"})
    assert cfg.model_dump(exclude={"motors", "source_dir"}) == base
    text = out.read_text()
    assert "± " in text and "[motors]" in text


def test_config_toml_round_trips_nested_and_unset_fields(tmp_path: Path) -> None:
    cfg = CFG.with_updates(
        {
            "name": 'odd "name" ϑ',
            "geometry.chord_table": {"r_frac": [0.0, 0.5, 1.0], "chord_m": [0.05, 0.06, 0.04]},
            "flap.stroke": "custom",
            "flap.beta_min_deg": -10.0,
            "flap.beta_max_deg": 35.0,
            "environment.hub_inflow_m_s": (1.0, 0.0, -0.5),
        }
    )
    text = config_toml(cfg, ["a header"])
    assert text.startswith("# a header\n")
    back = load_config(write(tmp_path / "c.toml", text))
    assert back.model_dump(exclude={"source_dir"}) == cfg.model_dump(exclude={"source_dir"})
    tomllib.loads(text)


# --------------------------------------------------------------------------- model fit

TRUE = {"pitch.k": 0.85, "cycle.mu_fixed": 0.45}
POWERS = (10.0, 18.0)
RATIOS = (0.25, 0.5, 0.75)


def lift_file(path: Path, cfg: Config, sigma: float, seed: int, trials: int = 3) -> Path:
    """The model's lift at POWERS x RATIOS under ``cfg``, plus seeded Gaussian noise."""
    pp, rr = np.meshgrid(POWERS, RATIOS, indexing="ij")
    b = evaluate_points(build_model(cfg), pp.ravel(), rr.ravel(), cfg.cycle.mu_fixed)
    assert np.all(b.feasible)
    rng = np.random.default_rng(seed)
    rows = [
        [pp.flat[i], rr.flat[i], b.lift_g[i] + rng.normal(0.0, sigma) if sigma else b.lift_g[i]]
        for i in range(pp.size)
        for _ in range(trials)
    ]
    return write_rows(path, ["power_w", "ratio", "lift_g"], rows)


def test_predict_lift_is_the_point_lift_at_mu_fixed(tmp_path: Path) -> None:
    data = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    pred = predict_lift(CFG, data)
    b = evaluate_points(build_model(CFG), data["power_w"], data["ratio"], CFG.cycle.mu_fixed)
    np.testing.assert_allclose(pred.lift_g, b.lift_g, rtol=1e-12)
    assert pred.lift_g[0] == pred.lift_g[1]  # repeated trials share one prediction


def test_noiseless_synthetic_lift_recovers_k_and_mu_fixed(tmp_path: Path) -> None:
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.0, 0, trials=1))
    fit = fit_model(CFG, data, ["k", "mu_fixed"])
    assert fit.values == pytest.approx([0.85, 0.45], abs=1e-6)
    assert fit.rmse_g < 1e-6
    assert fit.start.tolist() == [0.9, 0.5]


def test_noisy_synthetic_lift_is_fitted_back_within_its_confidence_intervals(
    tmp_path: Path,
) -> None:
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.5, seed=20261214))
    fit = fit_model(CFG, data, ["k", "mu_fixed"])
    for i, field in enumerate(fit.fields):
        assert fit.ci_low[i] <= TRUE[field] <= fit.ci_high[i], (field, fit.values, fit.stderr)
        assert fit.ci_low[i] < fit.values[i] < fit.ci_high[i]
    assert fit.stderr[1] < 0.03  # mu_fixed is well determined
    assert fit.residual_std_g == pytest.approx(0.5, rel=0.5)
    assert fit.dof == data.n_rows - 2
    assert fit.correlation.shape == (2, 2) and fit.correlation[0, 1] > 0.5
    assert fit.config.pitch.k == pytest.approx(fit.values[0])
    assert fit.config.cycle.mu_fixed == pytest.approx(fit.values[1])
    # the written configuration carries the fitted values and loads
    cfg = load_config(write(tmp_path / "fitted.toml", model_config_toml(fit)))
    assert cfg.pitch.k == pytest.approx(fit.values[0], rel=1e-9)
    d = fit.to_dict()
    assert set(d["parameters"]) == {"k", "mu_fixed"}
    assert len(d["residuals"]) == data.n_rows
    strict_json(dumps_json(d))


@pytest.mark.parametrize(
    ("name", "updates", "true_value"),
    [
        ("friction", {}, 0.002),
        ("cl_max", {"aero.polar": "sinusoidal"}, 1.5),
    ],
)
def test_single_parameter_fits_recover_truth(
    tmp_path: Path, name: str, updates: dict[str, Any], true_value: float
) -> None:
    base = CFG.with_updates(updates)
    truth = base.with_updates({PARAMETERS[name].field: true_value})
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.5, seed=7, trials=2))
    fit = fit_model(base, data, [name])
    assert fit.ci_low[0] <= true_value <= fit.ci_high[0], (fit.values, fit.stderr)
    assert fit.stderr[0] < 0.2 * true_value


def test_model_fit_input_errors(tmp_path: Path) -> None:
    data = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    with pytest.raises(InputError, match="unknown parameter"):
        parse_parameters("k,flux")
    with pytest.raises(InputError, match="twice"):
        parse_parameters("k,pitch.k")
    assert parse_parameters("pitch.k, mu_fixed") == ["k", "mu_fixed"]
    assert parse_assignments("k=0.8,mu_fixed=0.4", "--start") == {"k": 0.8, "mu_fixed": 0.4}
    assert parse_assignments("k=0.5:0.9", "--bounds", ranges=True) == {"k": (0.5, 0.9)}
    with pytest.raises(InputError, match="name=low:high"):
        parse_assignments("k=0.5", "--bounds", ranges=True)
    with pytest.raises(InputError, match="mu_factor"):
        fit_model(CFG, data, ["mu_factor"])  # weight reading: does not change lift
    with pytest.raises(InputError, match="sinusoidal"):
        fit_model(CFG, data, ["cl_max"])
    with pytest.raises(InputError, match="bounds"):
        fit_model(CFG, data, ["k"], start={"k": 0.995})
    with pytest.raises(InputError, match="within"):
        fit_model(CFG, data, ["k"], bounds={"k": (0.5, 1.5)})
    with pytest.raises(InputError, match="low < high"):
        fit_model(CFG, data, ["k"], bounds={"k": (0.9, 0.5)})
    with pytest.raises(DataError, match="more rows than parameters"):
        fit_model(CFG, data, ["k", "mu_fixed", "friction"])
    low = load_lift_csv(write(tmp_path / "low.csv", "power_w,ratio,lift_g\n10,0.5,4\n0.1,0.5,1\n"))
    with pytest.raises(DataError) as err:
        fit_model(CFG, low, ["k"])
    assert "row 2 (line 3), column power_w" in one_line(err)


def test_kinematic_reading_fits_the_eq25_factor(tmp_path: Path) -> None:
    """Under the kinematic reading mu comes from Eq 25's fixed point over the file's ratios,
    so the Eq 25 factor changes the lift and can be fitted; mu_fixed cannot."""
    cfg = CFG.with_updates({"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"})
    grid = [(p, r) for p in (10.0, 15.0) for r in (0.0, 0.5, 1.0)]
    probe = load_lift_csv(
        write_rows(
            tmp_path / "p.csv", ["power_w", "ratio", "lift_g"], [[p, r, 1.0] for p, r in grid]
        )
    )
    lift = predict_lift(cfg.with_updates({"cycle.mu_factor": 0.55}), probe)
    assert lift.mu_converged and np.all(np.isfinite(lift.lift_g))
    assert not np.allclose(lift.lift_g, predict_lift(cfg, probe).lift_g)
    rng = np.random.default_rng(1)
    rows = [
        [p, r, lift.lift_g[i] + rng.normal(0.0, 0.3)]
        for i, (p, r) in enumerate(grid)
        for _ in range(2)
    ]
    data = load_lift_csv(write_rows(tmp_path / "l.csv", ["power_w", "ratio", "lift_g"], rows))
    fit = fit_model(cfg, data, ["mu_factor"])
    assert fit.ci_low[0] <= 0.55 <= fit.ci_high[0], (fit.values, fit.stderr)
    assert fit.ci_high[0] - fit.ci_low[0] < 0.2
    with pytest.raises(InputError, match="mu_fixed"):
        fit_model(cfg, data, ["mu_fixed"])


def test_figures_build(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 10.0), {"current": 0.01})
    table = load_bench_csv(path)
    fig = motor_fit_figure(fit_motor(table, CFG))
    assert len(fig.axes) == 8
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.0, 0, trials=1))
    fit = fit_model(CFG, data, ["mu_fixed"])
    fig = model_fit_figure(fit, n_ratios=5)
    assert len(fig.axes) == 3


# --------------------------------------------------------------------------- CLI

app = typer.Typer()
app.add_typer(calibrate_app, name="calibrate")


@app.callback()
def _root() -> None:
    """test-local root app"""


runner = CliRunner()


def strict_json(text: str) -> Any:
    def reject(name: str) -> Any:
        raise AssertionError(f"JSON holds {name}")

    return json.loads(text, parse_constant=reject)


def test_examples_are_reproducible_from_the_committed_script(tmp_path: Path) -> None:
    script = EXAMPLES / "make_examples.py"
    env = {"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin"}
    subprocess.run(
        [sys.executable, str(script), "--out", str(tmp_path)],
        check=True,
        env=env,
        capture_output=True,
    )
    for name in ("bench_motor.csv", "lift_trials.csv", "bench_motor_speed.csv"):
        assert (tmp_path / name).read_text() == (EXAMPLES / name).read_text(), name
    assert load_lift_csv(EXAMPLES / "lift_trials.csv").n_rows <= 60


def test_cli_motor_json_out_and_plot(tmp_path: Path) -> None:
    out, png = tmp_path / "motor.toml", tmp_path / "motor.png"
    result = runner.invoke(
        app,
        [
            "calibrate",
            "motor",
            "--data",
            str(EXAMPLES / "bench_motor.csv"),
            "--out",
            str(out),
            "--plot",
            str(png),
            "--json",
        ],
    )
    assert result.exit_code == 0, result.stderr
    d = strict_json(result.stdout)
    assert {
        "data",
        "n_rows",
        "fits",
        "motors",
        "kept_from_config",
        "idle_power_w",
        "warnings",
        "config_out",
        "plot",
        "confidence",
    } <= set(d)
    assert set(d["fits"]) == {"current", "voltage", "frequency", "torque"}
    for f in d["fits"].values():
        assert {
            "slope",
            "slope_stderr",
            "slope_ci95",
            "offset",
            "offset_stderr",
            "offset_ci95",
            "r2",
            "rmse",
            "n",
            "fields",
            "residuals",
        } <= set(f)
    assert d["fits"]["current"]["slope"] == pytest.approx(0.08811, rel=0.01)
    cfg = load_config(out)
    assert cfg.motors.current_slope_a_per_pct == pytest.approx(
        d["motors"]["current_slope_a_per_pct"]
    )
    assert png.stat().st_size > 1000
    text = runner.invoke(app, ["calibrate", "motor", "--data", str(EXAMPLES / "bench_motor.csv")])
    assert text.exit_code == 0 and "current_slope_a_per_pct" in text.stdout


def test_cli_model_json_on_the_example_file(tmp_path: Path) -> None:
    fitted, png = tmp_path / "fitted.toml", tmp_path / "model.png"
    result = runner.invoke(
        app,
        [
            "calibrate",
            "model",
            "--data",
            str(EXAMPLES / "lift_trials.csv"),
            "--fit",
            "k,mu_fixed",
            "--out",
            str(fitted),
            "--plot",
            str(png),
            "--json",
        ],
    )
    assert result.exit_code == 0, result.stderr
    d = strict_json(result.stdout)
    assert {
        "data",
        "n_rows",
        "n_points",
        "parameters",
        "correlation",
        "metrics",
        "residuals",
        "warnings",
        "readings",
        "config_out",
        "plot",
    } <= set(d)
    assert {"rmse_g", "r2", "residual_std_g", "dof", "nfev", "success", "replicate_std_g"} <= set(
        d["metrics"]
    )
    # the examples were made with k = 0.85, mu_fixed = 0.45 (examples/make_examples.py)
    for name, true in (("k", 0.85), ("mu_fixed", 0.45)):
        p = d["parameters"][name]
        assert {"field", "value", "start", "stderr", "ci95", "bounds", "at_bound"} <= set(p)
        assert p["ci95"][0] <= true <= p["ci95"][1], (name, p)
    assert d["metrics"]["residual_std_g"] == pytest.approx(0.5, rel=0.25)  # the noise, 0.5 g
    row = d["residuals"][0]
    assert {
        "row",
        "line",
        "power_w",
        "ratio",
        "lift_g",
        "predicted_lift_g",
        "residual_g",
        "efficiency_g_per_w",
        "rpm",
        "predicted_rpm",
        "frequency_hz",
        "predicted_frequency_hz",
        "feasible",
    } <= set(row)
    assert d["n_rows"] == len(d["residuals"]) == 60 and d["n_points"] == 20
    cfg = load_config(fitted)
    assert cfg.pitch.k == pytest.approx(d["parameters"]["k"]["value"], rel=1e-9)
    assert png.stat().st_size > 1000
    text = runner.invoke(
        app,
        ["calibrate", "model", "--data", str(EXAMPLES / "lift_trials.csv"), "--fit", "mu_fixed"],
    )
    assert text.exit_code == 0, text.stderr
    assert "mu_fixed" in text.stdout and "Residuals per trial" in text.stdout


def test_calibrate_then_predict_workflow(tmp_path: Path) -> None:
    """motor fit -> model fit on top of it -> an operating point from the fitted config."""
    from hfwr import cli

    motor = tmp_path / "motor.toml"
    r1 = runner.invoke(
        app,
        ["calibrate", "motor", "--data", str(EXAMPLES / "bench_motor.csv"), "--out", str(motor)],
    )
    assert r1.exit_code == 0, r1.stderr
    lines = (EXAMPLES / "lift_trials.csv").read_text().splitlines()
    subset = [ln for ln in lines[1:] if ln.split(",")[1] in ("0.25", "0.5")]
    lift = write(tmp_path / "lift.csv", "\n".join([lines[0], *subset]) + "\n")
    fitted = tmp_path / "fitted.toml"
    r2 = runner.invoke(
        app,
        [
            "calibrate",
            "model",
            "--config",
            str(motor),
            "--data",
            str(lift),
            "--fit",
            "mu_fixed",
            "--out",
            str(fitted),
            "--json",
        ],
    )
    assert r2.exit_code == 0, r2.stderr
    mu = strict_json(r2.stdout)["parameters"]["mu_fixed"]["value"]
    cfg = load_config(fitted)
    assert cfg.motors == load_config(motor).motors
    assert cfg.cycle.mu_fixed == pytest.approx(mu, rel=1e-9)
    r3 = runner.invoke(
        cli.app, ["point", "--config", str(fitted), "--power", "15", "--ratio", "0.5", "--json"]
    )
    assert r3.exit_code == 0, r3.stderr
    point = strict_json(r3.stdout)
    assert point["mu"] == pytest.approx(mu, rel=1e-9) and point["lift_g"] > 0


@pytest.mark.parametrize(
    ("command", "text"),
    [
        ("motor", BAD_BENCH["wrong unit"][0]),
        ("motor", BAD_BENCH["non-numeric cell"][0]),
        ("motor", ""),
        ("model", BAD_LIFT["negative lift"][0]),
        ("model", BAD_LIFT["missing column"][0]),
        ("model", BAD_LIFT["header only"][0]),
    ],
)
def test_cli_bad_files_exit_2_with_one_line(tmp_path: Path, command: str, text: str) -> None:
    path = write(tmp_path / "bad.csv", text)
    args = ["calibrate", command, "--data", str(path)]
    if command == "model":
        args += ["--fit", "k"]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    assert "row" in lines[0] or "line" in lines[0]


@pytest.mark.parametrize(
    "extra",
    [
        ["--fit", "k,warp"],
        ["--fit", "mu_factor"],
        ["--fit", "k", "--bounds", "k=2:3"],
        ["--fit", "k", "--plot", "out.txt"],
    ],
)
def test_cli_model_bad_options_exit_2_with_one_line(tmp_path: Path, extra: list[str]) -> None:
    path = write(tmp_path / "l.csv", GOOD_LIFT)
    result = runner.invoke(app, ["calibrate", "model", "--data", str(path), *extra])
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr


def test_cli_missing_data_file_exits_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["calibrate", "motor", "--data", str(tmp_path / "none.csv")])
    assert result.exit_code == 2
    assert "no such" in result.stderr


# --------------------------------------------------------------------------- DC motor fit

# The "true" DC motor of examples/bench_motor_speed.csv (typed in from examples/make_examples.py)
# and the default [motor] rotation gear its torque_nm is referred through.
DC_KV_RPM, DC_R, DC_I0 = 16000.0, 0.22, 0.12
DC_GEAR = (28.0, 0.91, 5.92e-3)  # N, eta, Q_f [N m]
DC_THR = np.arange(10.0, 100.1, 5.0)
# the brush contact drop of the default [motor] (docs/motor.md: fitted to Eq 17-18), which
# fit_motor holds fixed; the example file's motor has the same (make_examples.py reads it from
# the config), so the example fits on the default configuration
CFG_VB = 0.0453
DC_VB = 0.0453  # V_b of the example file's "true" motor


def dc_columns(
    gear: tuple[float, float, float] = DC_GEAR,
    noise: dict[str, float] | None = None,
    rng: np.random.Generator | None = None,
    torque: bool = True,
    brush_drop_v: float = 0.0,
) -> dict[str, np.ndarray]:
    """Closed-form bench rows of motor1 with a brush drop V_b: chosen terminal U and output
    torque, I and rpm from the model (U = R I + V_b + omega_m/Kv, I = I0 + Kv (Q + Q_f)/(N eta)),
    plus Gaussian noise."""
    n_ratio, eta, q_f = gear
    kv = DC_KV_RPM * math.pi / 30.0
    u = 0.25 + 0.0375 * DC_THR
    q = 0.001 + 0.0003 * DC_THR
    i = DC_I0 + kv * (q + q_f) / (n_ratio * eta)
    rpm = kv * (u - brush_drop_v - i * DC_R) * 30.0 / math.pi
    cols = {"throttle_pct": DC_THR, "current_a": i, "voltage_v": u, "torque_nm": q, "rpm": rpm}
    if not torque:
        del cols["torque_nm"]
    for name, sigma in (noise or {}).items():
        assert rng is not None
        cols[name] = cols[name] + rng.normal(0.0, sigma, DC_THR.size)
    return cols


def dc_table(cols: dict[str, np.ndarray]) -> Table:
    return Table(path="synthetic.csv", columns=cols, lines=np.arange(2, 2 + DC_THR.size))


def dc_file(path: Path, cols: dict[str, np.ndarray]) -> Path:
    names = list(cols)
    rows = [[cols[c][k] for c in names] for k in range(DC_THR.size)]
    return write_rows(path, names, rows)


DC_NOISE = {"current_a": 0.005, "voltage_v": 0.002, "torque_nm": 2e-5, "rpm": 20.0}


def test_noiseless_dc_data_return_kv_r_i0_to_1e6(tmp_path: Path) -> None:
    data = load_bench_csv(dc_file(tmp_path / "b.csv", dc_columns()))
    fit = fit_dc_motor(data, *DC_GEAR)
    assert fit.kv.value == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert fit.resistance.value == pytest.approx(DC_R, rel=1e-6)
    assert fit.kv_torque is not None and fit.no_load_current is not None
    assert fit.kv_torque.value == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert fit.no_load_current.value == pytest.approx(DC_I0, rel=1e-6)
    assert fit.voltage_r2 == pytest.approx(1.0, abs=1e-12)
    assert fit.current_r2 == pytest.approx(1.0, abs=1e-12)
    assert fit.kv_consistency is not None and fit.kv_consistency["consistent"]
    assert fit.kv_consistency["gear_product_implied"] == pytest.approx(28.0 * 0.91, rel=1e-6)
    assert fit.warnings == ()
    assert fit.kv_rad_s_per_v == pytest.approx(DC_KV_RPM * math.pi / 30.0, rel=1e-6)
    # torque at the motor shaft: the default gear (N = 1, eta = 1, no friction)
    bare = fit_dc_motor(dc_table(dc_columns(gear=(1.0, 1.0, 0.0))))
    assert bare.no_load_current is not None and bare.kv_torque is not None
    assert bare.no_load_current.value == pytest.approx(DC_I0, rel=1e-6)
    assert bare.kv_torque.value == pytest.approx(DC_KV_RPM, rel=1e-6)


def test_dc_fit_without_torque_says_i0_is_not_identifiable() -> None:
    fit = fit_dc_motor(dc_table(dc_columns(torque=False)))
    assert fit.kv.value == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert fit.resistance.value == pytest.approx(DC_R, rel=1e-6)
    assert fit.no_load_current is None and fit.kv_torque is None and fit.kv_consistency is None
    notes = [n for n in fit.identifiable if n.startswith("no_load_current_a")]
    assert len(notes) == 1 and "not identifiable" in notes[0] and "torque_nm" in notes[0]
    d = fit.to_dict()
    assert d["parameters"]["no_load_current_a"] is None and d["current_fit"] is None


def test_noisy_dc_fit_covers_the_truth_with_its_95pct_intervals(tmp_path: Path) -> None:
    rng = np.random.default_rng(20261214 + 1)
    path = dc_file(tmp_path / "b.csv", dc_columns(noise=DC_NOISE, rng=rng))
    fit = fit_dc_motor(load_bench_csv(path), *DC_GEAR)
    assert fit.kv_torque is not None and fit.no_load_current is not None
    for est, true in (
        (fit.kv, DC_KV_RPM),
        (fit.resistance, DC_R),
        (fit.kv_torque, DC_KV_RPM),
        (fit.no_load_current, DC_I0),
    ):
        assert est.covers(true), (est, true)
        assert est.ci95[0] < est.value < est.ci95[1]
    assert fit.kv_consistency is not None and fit.kv_consistency["consistent"]
    # the intervals are calibrated: about 95 % of 400 seeded replicates cover the truth
    hits = np.zeros(4)
    for _ in range(400):
        f = fit_dc_motor(dc_table(dc_columns(noise=DC_NOISE, rng=rng)), *DC_GEAR)
        assert f.kv_torque is not None and f.no_load_current is not None
        hits += [
            f.kv.covers(DC_KV_RPM),
            f.resistance.covers(DC_R),
            f.kv_torque.covers(DC_KV_RPM),
            f.no_load_current.covers(DC_I0),
        ]
    assert np.all((hits / 400 > 0.92) & (hits / 400 < 0.98)), hits / 400


def test_dc_fit_holds_the_brush_drop_and_reports_its_sensitivity() -> None:
    """On one load line V_b trades off exactly against R and Kv, so the fit holds it fixed.

    Along the rows the current is a straight line in the speed, I = alpha + beta omega_m, so
    V_b = V_b (I - beta omega_m) / alpha: assuming V_b - c instead of V_b moves R by c / alpha
    and 1/Kv by -c beta / alpha and fits the voltage just as well.
    """
    cols = dc_columns(brush_drop_v=0.05)
    right = fit_dc_motor(dc_table(cols), *DC_GEAR, brush_drop_v=0.05)
    assert right.brush_drop_v == 0.05
    assert right.kv.value == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert right.resistance.value == pytest.approx(DC_R, rel=1e-6)
    assert right.kv_consistency is not None and right.kv_consistency["consistent"]
    np.testing.assert_allclose(right.voltage_fitted_v, cols["voltage_v"], rtol=1e-9)
    # the wrong V_b (motor1): the voltage equation still fits exactly ...
    wrong = fit_dc_motor(dc_table(cols), *DC_GEAR)
    assert wrong.voltage_r2 == pytest.approx(1.0, abs=1e-12)
    omega = cols["rpm"] * math.pi / 30.0
    beta, alpha = np.polyfit(omega, cols["current_a"], 1)
    b_true = 30.0 / (math.pi * DC_KV_RPM)
    assert wrong.resistance.value == pytest.approx(DC_R + 0.05 / alpha, rel=1e-9)
    assert 30.0 / (math.pi * wrong.kv.value) == pytest.approx(
        b_true - 0.05 * beta / alpha, rel=1e-9
    )
    # ... by the sensitivity the fit reports (exact: the fit is linear in U - V_b)
    d_r, d_kv = right.brush_sensitivity
    assert d_r == pytest.approx(-1.0 / alpha, rel=1e-9)
    assert d_kv == pytest.approx(-(30.0 / math.pi) * (beta / alpha) / b_true**2, rel=1e-9)
    assert wrong.resistance.value == pytest.approx(right.resistance.value - 0.05 * d_r, rel=1e-9)
    # the torque's Kv (through the known gear) exposes the wrong V_b
    assert wrong.kv_consistency is not None and not wrong.kv_consistency["consistent"]
    note = next(n for n in right.identifiable if n.startswith("brush_drop_v"))
    assert "V_b = 0.05 V" in note and "not fitted" in note
    d = right.to_dict()
    assert d["brush_drop_v"]["value"] == 0.05 and d["brush_drop_v"]["fitted"] is False
    assert d["brush_drop_v"]["d_resistance_ohm_per_v"] == pytest.approx(d_r)
    assert "V_b = 0.05 V fixed" in d["voltage_fit"]["equation"]
    with pytest.raises(InputError, match="brush_drop_v"):
        fit_dc_motor(dc_table(cols), brush_drop_v=-0.01)
    # fit_motor holds the base configuration's V_b and says so
    fit = fit_motor(dc_table(dc_columns(brush_drop_v=CFG_VB)), CFG, dc=True)
    assert fit.dc is not None and fit.dc.brush_drop_v == CFG_VB
    assert fit.config.motor.resistance_ohm == pytest.approx(DC_R, rel=1e-6)
    assert "motor.brush_drop_v" not in fit.dc_fields
    assert any(n.startswith("brush_drop_v kept") and "0.0453" in n for n in fit.dc_notes)
    record = fit.dc_dict()
    assert record is not None and "brush_drop_v" in record["kept_from_config"]


def test_dc_fit_errors_name_the_column() -> None:
    cols = dc_columns()
    no_rpm = {k: v for k, v in cols.items() if k != "rpm"}
    with pytest.raises(DataError, match="column rpm"):
        fit_dc_motor(dc_table(no_rpm))
    few = dict(cols, rpm=np.where(DC_THR < 20, cols["rpm"], np.nan))
    with pytest.raises(DataError, match="at least 3"):
        fit_dc_motor(dc_table(few))
    proportional = dict(cols, rpm=1000.0 * cols["current_a"])
    with pytest.raises(DataError, match="proportional") as err:
        fit_dc_motor(dc_table(proportional))
    one_line(err)
    backwards = dict(cols, rpm=cols["rpm"][::-1].copy())
    with pytest.raises(DataError, match="not positive"):
        fit_dc_motor(dc_table(backwards))
    flat = dict(cols, torque_nm=np.full(DC_THR.size, 0.01))
    with pytest.raises(DataError, match="two torques"):
        fit_dc_motor(dc_table(flat))
    with pytest.raises(InputError, match="voltage_at"):
        fit_dc_motor(dc_table(cols), voltage_at="battery")
    with pytest.raises(InputError, match="gear_efficiency"):
        fit_dc_motor(dc_table(cols), gear_efficiency=1.5)


def test_dc_toml_loads_and_the_motor_model_reproduces_the_bench(tmp_path: Path) -> None:
    from hfwr import cli
    from hfwr.physics.motor import motors_from_config, operate_at_voltage

    assert CFG.motor.brush_drop_v == CFG_VB
    cols = dc_columns(brush_drop_v=CFG_VB)  # the motor has the base configuration's V_b
    fit = fit_motor(load_bench_csv(dc_file(tmp_path / "b.csv", cols)), CFG, dc=True)
    assert fit.dc is not None and fit.dc.brush_drop_v == CFG_VB
    out = write(tmp_path / "motor.toml", motor_config_toml(fit))
    cfg = load_config(out)
    assert cfg.motor.kv_rpm_per_v == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert cfg.motor.resistance_ohm == pytest.approx(DC_R, rel=1e-6)
    assert cfg.motor.no_load_current_a == pytest.approx(DC_I0, rel=1e-6)
    assert cfg.motor.source_resistance_ohm == CFG.motor.source_resistance_ohm
    assert cfg.motor.brush_drop_v == CFG_VB  # kept
    skip = {"motors", "motor", "source_dir"}
    assert cfg.model_dump(exclude=skip) == CFG.model_dump(exclude=skip)
    # the fitted rotation motor at the bench's terminal voltage and torque gives its current, rpm
    rot = motors_from_config(cfg.motor)["rotation"]
    state = operate_at_voltage(rot, cols["voltage_v"], load_torque_nm=cols["torque_nm"])
    np.testing.assert_allclose(state.current_a, cols["current_a"], rtol=1e-6)
    np.testing.assert_allclose(state.motor_omega_rad_s * 30 / math.pi, cols["rpm"], rtol=1e-6)
    text = out.read_text()
    assert "fitted (DC, from the speed)" in text and "not identified" in text
    line = next(ln for ln in text.splitlines() if ln.startswith("brush_drop_v"))
    assert "0.0453" in line and "kept from the base configuration" in line
    r = runner.invoke(
        cli.app,
        ["motor", "--config", str(out), "--throttle", "50", "--load-torque", "0.01", "--json"],
    )
    assert r.exit_code == 0, r.stderr
    assert strict_json(r.stdout)["current_a"] > 0
    # voltage read at the source: the fit is R + R_s, the base R_s is subtracted
    r_s = CFG.motor.source_resistance_ohm
    src = {**cols, "voltage_v": cols["voltage_v"] + r_s * cols["current_a"]}
    fit_s = fit_motor(
        load_bench_csv(dc_file(tmp_path / "s.csv", src)), CFG, voltage_at="source", dc=True
    )
    assert fit_s.dc is not None
    assert fit_s.dc.resistance.value == pytest.approx(DC_R + r_s, rel=1e-6)
    assert fit_s.config.motor.resistance_ohm == pytest.approx(DC_R, rel=1e-6)
    assert any(f"source_resistance_ohm {r_s:g}" in n for n in fit_s.dc_notes)
    assert load_config(write(tmp_path / "s.toml", motor_config_toml(fit_s))).motor == (
        fit_s.config.motor
    )
    with pytest.raises(DataError, match="source_resistance_ohm"):
        fit_motor(
            dc_table(cols),
            CFG.with_updates({"motor.source_resistance_ohm": 0.5}),
            dc=True,
            voltage_at="source",
        )


def test_dc_torque_at_the_wrong_place_is_flagged_and_i0_kept() -> None:
    # rotor torques read as motor-shaft torques: the two Kv disagree by N eta = 25.5
    fit = fit_motor(dc_table(dc_columns(brush_drop_v=CFG_VB)), CFG, dc=True, torque_at="motor")
    assert fit.dc is not None and fit.dc.kv_consistency is not None
    c = fit.dc.kv_consistency
    assert not c["consistent"] and c["gear_product_implied"] == pytest.approx(25.48, rel=1e-6)
    assert "motor.no_load_current_a" not in fit.dc_fields
    assert fit.config.motor.no_load_current_a == CFG.motor.no_load_current_a
    assert fit.config.motor.kv_rpm_per_v == pytest.approx(DC_KV_RPM, rel=1e-6)
    assert any("Kv estimates differ" in w for w in fit.warnings)
    # a motor-shaft torque is not Eq 18's rotor torque: that line is kept
    assert "torque" not in fit.fits and "torque_slope_nm_per_pct" in fit.kept


def test_cli_motor_dc_json_on_the_example_file(tmp_path: Path) -> None:
    out = tmp_path / "motor.toml"
    data = str(EXAMPLES / "bench_motor_speed.csv")
    # the example's motor has the default [motor] brush drop, which the DC fit holds fixed: the
    # documented command works on the default configuration (no --config)
    assert CFG.motor.brush_drop_v == DC_VB
    args = ["calibrate", "motor", "--data", data, "--dc", "--out", str(out), "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.stderr
    d = strict_json(result.stdout)
    assert {"fits", "motors", "dc", "config_out"} <= set(d)
    dc = d["dc"]
    assert {
        "model",
        "voltage_at",
        "torque_at",
        "gear",
        "parameters",
        "voltage_fit",
        "current_fit",
        "kv_consistency",
        "identifiable",
        "config_fields",
        "kept_from_config",
        "motor",
        "confidence",
        "warnings",
    } <= set(dc)
    assert dc["voltage_at"] == "terminals" and dc["torque_at"] == "rotor"
    assert dc["brush_drop_v"]["value"] == DC_VB and dc["brush_drop_v"]["fitted"] is False
    assert "brush_drop_v" in dc["kept_from_config"]
    params = dc["parameters"]
    assert set(params) == {
        "kv_rpm_per_v",
        "resistance_ohm",
        "kv_torque_rpm_per_v",
        "no_load_current_a",
    }
    # examples/make_examples.py: Kv 16,000 rpm/V, R 0.22 ohm, I0 0.12 A (V_b 0.0453 V)
    for name, true in (
        ("kv_rpm_per_v", DC_KV_RPM),
        ("resistance_ohm", DC_R),
        ("kv_torque_rpm_per_v", DC_KV_RPM),
        ("no_load_current_a", DC_I0),
    ):
        p = params[name]
        assert {"value", "stderr", "ci95", "unit"} <= set(p)
        assert p["ci95"][0] <= true <= p["ci95"][1], (name, p)
    for key in ("voltage_fit", "current_fit"):
        assert {"r2", "n", "dof", "residuals"} <= set(dc[key]) and dc[key]["r2"] > 0.999
        assert dc[key]["n"] == 19
    assert {"z", "p_value", "consistent", "gear_product_implied"} <= set(dc["kv_consistency"])
    assert dc["kv_consistency"]["consistent"] is True
    assert dc["warnings"] == [] and d["warnings"] == []
    assert set(dc["config_fields"]) == {"kv_rpm_per_v", "resistance_ohm", "no_load_current_a"}
    assert "source_resistance_ohm" in dc["kept_from_config"]
    assert any(n.startswith("resistance_ohm") for n in dc["identifiable"])
    cfg = load_config(out)
    for name, value in dc["config_fields"].items():
        assert getattr(cfg.motor, name) == pytest.approx(value, rel=1e-9)
        assert dc["motor"][name] == pytest.approx(value, rel=1e-9)
    assert cfg.motor.kv_rpm_per_v == pytest.approx(params["kv_rpm_per_v"]["value"], rel=1e-9)
    text = runner.invoke(app, ["calibrate", "motor", "--data", data, "--dc"])
    assert text.exit_code == 0, text.stderr
    assert "DC motor fit" in text.stdout and "no_load_current_a" in text.stdout
    # the printed voltage equation is the one fitted, with the brush drop held fixed
    assert "U − V_b = R I + ω_m/Kv (V_b = 0.0453 V held fixed)" in text.stdout
    # a wrong V_b (0, motor1) fits the voltage as well but moves R and Kv off the truth; along
    # the file's load line I = alpha + beta omega_m (exactly, for the noiseless truth), so V_b = 0
    # gives R + V_b/alpha and 1/Kv - V_b beta/alpha; the torque's Kv (known gear) gives it away
    true = dc_columns(brush_drop_v=DC_VB)
    beta, alpha = np.polyfit(true["rpm"] * math.pi / 30.0, true["current_a"], 1)
    r_biased = DC_R + DC_VB / alpha
    kv_biased = 30.0 / math.pi / (30.0 / math.pi / DC_KV_RPM - DC_VB * beta / alpha)
    base = write(tmp_path / "base.toml", config_toml(CFG.with_updates({"motor.brush_drop_v": 0.0})))
    wrong = runner.invoke(
        app, ["calibrate", "motor", "--data", data, "--dc", "--json", "--config", str(base)]
    )
    assert wrong.exit_code == 0, wrong.stderr
    w = strict_json(wrong.stdout)["dc"]
    r_w, kv_w = w["parameters"]["resistance_ohm"], w["parameters"]["kv_rpm_per_v"]
    assert w["brush_drop_v"]["value"] == 0.0 and w["voltage_fit"]["r2"] > 0.99999
    assert not r_w["ci95"][0] <= DC_R <= r_w["ci95"][1]
    assert not kv_w["ci95"][0] <= DC_KV_RPM <= kv_w["ci95"][1]
    assert r_w["ci95"][0] <= r_biased <= r_w["ci95"][1], (r_w, r_biased)
    assert kv_w["ci95"][0] <= kv_biased <= kv_w["ci95"][1], (kv_w, kv_biased)
    assert r_biased - DC_R == pytest.approx(0.086, abs=0.002)  # docs/calibration.md
    assert w["kv_consistency"]["consistent"] is False and w["kv_consistency"]["z"] > 10
    assert "no_load_current_a" not in w["config_fields"]
    plain = runner.invoke(app, ["calibrate", "motor", "--data", data, "--json"])
    assert plain.exit_code == 0 and "dc" not in strict_json(plain.stdout)


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--dc"], ["--dc", "rpm"]),
        (["--torque-at", "motor"], ["--torque-at", "--dc"]),
        (["--dc", "--voltage-at", "battery"], ["--voltage-at", "terminals"]),
    ],
)
def test_cli_dc_bad_use_exits_2_with_one_line(extra: list[str], words: list[str]) -> None:
    data = str(EXAMPLES / "bench_motor.csv")  # no rpm column
    result = runner.invoke(app, ["calibrate", "motor", "--data", data, *extra])
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
