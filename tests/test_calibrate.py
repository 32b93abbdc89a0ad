"""Tests of ``hfwr calibrate`` (hfwr.cli.calibrate) on the example files, and of the package
hfwr.calibrate as a whole: every documented name importable, and an import that loads neither
matplotlib, nor scipy.stats, nor the model. The fits themselves are tested in
tests/test_calibrate_<module>.py, one file per module of hfwr.calibrate."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

import hfwr.calibrate
from calibrate_data import (
    BAD_BENCH,
    BAD_LIFT,
    CFG,
    DC_I0,
    DC_KV_RPM,
    DC_R,
    DC_VB,
    EXAMPLES,
    GOOD_LIFT,
    SRC,
    dc_columns,
    strict_json,
    write,
)
from hfwr.calibrate import config_toml, load_lift_csv
from hfwr.cli.calibrate import calibrate_app
from hfwr.config import load_config

# --------------------------------------------------------------------------- the package


def test_every_public_name_is_importable() -> None:
    for name in hfwr.calibrate.__all__:
        assert getattr(hfwr.calibrate, name) is not None, name


def test_import_loads_neither_matplotlib_nor_scipy_stats_nor_the_model() -> None:
    """``import hfwr.calibrate`` stays light (issue 12: fast CLI start): the figures import
    matplotlib, the quantiles scipy.stats and the lift fit the model (numba) when called."""
    heavy = ["matplotlib", "scipy.stats", "numba", "xarray", "dask", "hfwr.point"]
    code = (
        "import sys, hfwr.calibrate; "
        f"print(','.join(m for m in {heavy!r} if m in sys.modules))"
    )
    env = {"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, env=env, capture_output=True, text=True
    )
    assert out.stdout.strip() == "", out.stdout

# --------------------------------------------------------------------------- CLI

app = typer.Typer()
app.add_typer(calibrate_app, name="calibrate")


@app.callback()
def _root() -> None:
    """test-local root app"""


runner = CliRunner()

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
