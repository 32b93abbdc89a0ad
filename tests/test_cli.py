"""The hfwr command line: output contracts, files, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from hfwr import cli
from hfwr.cli import render
from hfwr.config import load_config, validate_config
from hfwr.output.io import read_dataset

runner = CliRunner()
SRC = Path(__file__).resolve().parents[1] / "src"

POWER_KEYS = {
    "power_w",
    "ratio",
    "throttle_input",
    "throttle_flap",
    "throttle_rot",
    "frequency_hz",
    "torque_nm",
    "power_flap_w",
    "power_rot_w",
    "feasible",
    "reason",
}
POINT_KEYS = [
    "power_w",
    "ratio",
    "mu",
    "frequency_hz",
    "omega_rad_s",
    "induced_velocity_m_s",
    "cz_mean",
    "cx_mean",
    "cz_up",
    "cz_down",
    "cx_up",
    "cx_down",
    "lift_n",
    "lift_g",
    "torque_nm",
    "mechanical_power_w",
    "efficiency_g_per_w",
    "closure",
    "feasible",
    "reason",
    "converged",
]
SWEEP_POINT_KEYS = {
    "power_w",
    "ratio",
    "mu",
    "cz_mean",
    "lift_g",
    "efficiency_g_per_w",
    "frequency_hz",
    "omega_rad_s",
    "feasible",
    "reason",
}


def _strict_json(text: str) -> Any:
    def reject(name: str) -> Any:
        raise AssertionError(f"JSON holds {name}")

    return json.loads(text, parse_constant=reject)


def run(*args: str) -> Any:
    return runner.invoke(cli.app, list(args))


def run_json(*args: str) -> Any:
    result = run(*args, "--json")
    assert result.exit_code == 0, result.stderr
    return _strict_json(result.stdout)


def assert_one_line_error(result: Any) -> str:
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert "Traceback" not in result.stderr + result.stdout
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def configs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("configs")
    files = {
        "malformed": "[pitch\nk = 0.5\n",
        "phi_swapped": "[pitch]\nphi_min_deg = 30.0\nphi_max_deg = 20.0\n",
        "two_problems": "[pitch]\nk = 2.0\n[geometry]\nspan_m = -1.0\n",
        "good": "[pitch]\nk = 0.8\n",
    }
    out = {}
    for name, text in files.items():
        out[name] = d / f"{name}.toml"
        out[name].write_text(text)
    out["missing"] = d / "no_such_file.toml"
    return out


# --------------------------------------------------------------------------- app


def test_help_lists_every_command() -> None:
    result = run("--help")
    assert result.exit_code == 0
    for name in ("config", "power", "kinematics", "point", "sweep"):
        assert name in result.stdout


def test_no_arguments_shows_help() -> None:
    result = run()
    assert result.exit_code == 2
    assert "Usage" in result.stdout + result.stderr
    assert "Traceback" not in result.stdout + result.stderr


# --------------------------------------------------------------------------- config


def test_config_show_json_is_the_effective_configuration() -> None:
    assert run_json("config", "show") == json.loads(json.dumps(load_config(None).model_dump()))


def test_config_show_text_is_toml_that_loads_back(tmp_path: Path, configs: dict[str, Path]) -> None:
    result = run("config", "show", "--config", str(configs["good"]))
    assert result.exit_code == 0
    data = tomllib.loads(result.stdout)
    assert validate_config(data) == load_config(configs["good"])
    assert data["pitch"]["k"] == 0.8
    copy = tmp_path / "copy.toml"
    copy.write_text(result.stdout)
    check = run("config", "check", str(copy))
    assert check.exit_code == 0
    assert check.stdout.strip() == f"{copy}: ok"


def test_config_check_ok(configs: dict[str, Path]) -> None:
    result = run("config", "check", str(configs["good"]))
    assert result.exit_code == 0
    assert result.stdout.strip() == f"{configs['good']}: ok"
    assert run_json("config", "check", str(configs["good"])) == {
        "file": str(configs["good"]),
        "ok": True,
        "problems": [],
        "notes": [],
    }


def test_config_check_phi_min_above_phi_max_is_one_line(configs: dict[str, Path]) -> None:
    line = assert_one_line_error(run("config", "check", str(configs["phi_swapped"])))
    assert "phi_min_deg" in line and "phi_max_deg" in line


def test_config_check_prints_one_line_per_problem(configs: dict[str, Path]) -> None:
    result = run("config", "check", str(configs["two_problems"]))
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 2
    assert any("pitch.k" in ln and "2" in ln for ln in lines)
    assert any("geometry.span_m" in ln and "-1" in ln for ln in lines)
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("name", ["malformed", "missing"])
def test_config_check_unreadable_file_is_one_line(configs: dict[str, Path], name: str) -> None:
    line = assert_one_line_error(run("config", "check", str(configs[name])))
    assert str(configs[name]) in line


# --------------------------------------------------------------------------- power


def _hand_throttle(power_w: float) -> float:
    a = 0.08811 * 0.02817
    b = 0.08811 * 0.1742 + 0.02817 * 0.5217
    c0 = 2 * 0.5217 * 0.1742
    return (-b + math.sqrt(b * b - 4 * a * (c0 - power_w))) / (2 * a)


def test_power_json_has_exactly_the_contract_keys() -> None:
    out = run_json("power", "--power", "15", "--ratio", "0.5")
    assert isinstance(out, dict)
    assert set(out) == POWER_KEYS
    assert out["feasible"] is True and out["reason"] == ""
    assert out["power_flap_w"] + out["power_rot_w"] == pytest.approx(15.0)


def test_power_30w_rotor_only_is_infeasible_at_hand_computed_throttle() -> None:
    out = run_json("power", "--power", "30", "--ratio", "0")
    assert out["feasible"] is False
    assert "rotation" in out["reason"]
    assert out["throttle_rot"] == pytest.approx(_hand_throttle(30.0), rel=1e-9)
    assert out["throttle_rot"] == pytest.approx(103.7, abs=0.05)
    assert out["throttle_flap"] == 0.0 and out["frequency_hz"] == 0.0


def test_power_lists_pair_and_broadcast() -> None:
    out = run_json("power", "--power", "10,15,20", "--ratio", "0.5")
    assert isinstance(out, list) and len(out) == 3
    assert [r["power_w"] for r in out] == [10.0, 15.0, 20.0]
    assert all(r["ratio"] == 0.5 and set(r) == POWER_KEYS for r in out)
    paired = run_json("power", "--power", "10,20", "--ratio", "0,1")
    assert [(r["power_w"], r["ratio"]) for r in paired] == [(10.0, 0.0), (20.0, 1.0)]
    assert paired[1]["throttle_rot"] == 0.0
    one = run_json("power", "--power", "10,", "--ratio", "0.5")
    assert isinstance(one, list) and len(one) == 1


def test_power_text_table() -> None:
    result = run("power", "--power", "10,30", "--ratio", "0")
    assert result.exit_code == 0
    assert "throttle_rot" in result.stdout and "rotation throttle" in result.stdout


# --------------------------------------------------------------------------- kinematics


def test_kinematics_json_samples_one_period() -> None:
    out = run_json("kinematics", "--frequency", "4", "--mu", "0.3")
    assert set(out) >= {"frequency_hz", "mu", "k", "t_s", "beta_deg", "beta_dot_deg_s", "phi_deg"}
    t = np.array(out["t_s"])
    beta = np.array(out["beta_deg"])
    assert t.size == 201 and all(len(out[k]) == 201 for k in ("beta_deg", "phi_deg"))
    assert t[0] == 0.0 and t[-1] == pytest.approx(1 / 4, rel=1e-15)
    assert np.all(np.diff(t) > 0)
    assert out["k"] == 0.9 and out["static"] is False
    assert beta[0] == pytest.approx(10.0)  # stroke bottom 27.5 - 17.5 at the upstroke start
    assert beta.max() == pytest.approx(45.0)
    assert t[np.argmax(beta)] == pytest.approx(0.3 / 4, abs=t[1])
    assert beta[-1] == pytest.approx(beta[0])  # t = T wraps to phase 0
    assert out["phi_deg"][-1] == pytest.approx(out["phi_deg"][0])
    assert min(out["phi_deg"]) == pytest.approx(10.0) and max(out["phi_deg"]) == pytest.approx(25.0)


def test_kinematics_lists_and_static_wing() -> None:
    out = run_json("kinematics", "--frequency", "0,2", "--mu", "0.4", "--samples", "11", "--k", "1")
    assert isinstance(out, list) and len(out) == 2
    static, flapping = out
    assert static["static"] is True and len(static["t_s"]) == 11
    assert static["t_s"][-1] == pytest.approx(1.0)
    assert len(set(static["beta_deg"])) == 1 and set(static["beta_dot_deg_s"]) == {0.0}
    assert flapping["static"] is False and flapping["t_s"][-1] == pytest.approx(0.5)
    assert flapping["k"] == 1.0 and flapping["mu"] == 0.4


def test_kinematics_csv_and_plot(tmp_path: Path) -> None:
    csv_path, png = tmp_path / "k.csv", tmp_path / "k.png"
    result = run("kinematics", "-f", "4", "--mu", "0.3", "--csv", str(csv_path), "--plot", str(png))
    assert result.exit_code == 0, result.stderr
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "t_s,beta_deg,beta_dot_deg_s,phi_deg"
    assert len(lines) == 1 + 201
    assert [float(x) for x in lines[1].split(",")][:2] == [0.0, pytest.approx(10.0)]
    data = png.read_bytes()
    assert data[:4] == b"\x89PNG" and len(data) > 10_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv", "k.png"]


def test_kinematics_csv_with_lists_names_each_series(tmp_path: Path) -> None:
    csv_path = tmp_path / "k.csv"
    result = run("kinematics", "-f", "2,4", "--mu", "0.3,0.6", "-n", "5", "--csv", str(csv_path))
    assert result.exit_code == 0, result.stderr
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "frequency_hz,mu,t_s,beta_deg,beta_dot_deg_s,phi_deg"
    assert len(lines) == 1 + 10
    assert lines[6].startswith("4.0,0.6,0.0,")


# --------------------------------------------------------------------------- point


def test_point_json_converged_feasible() -> None:
    out = run_json("point", "--power", "15", "--ratio", "0.7")
    assert list(out)[: len(POINT_KEYS)] == POINT_KEYS
    assert out["converged"] is True and out["feasible"] is True and out["reason"] == ""
    assert 10.0 < out["lift_g"] < 100.0
    assert out["power_w"] == 15.0 and out["ratio"] == 0.7


def test_point_infeasible_is_a_valid_answer() -> None:
    out = run_json("point", "--power", "30", "--ratio", "0")
    assert out["feasible"] is False and "throttle" in out["reason"]


def test_point_text_and_plot(tmp_path: Path) -> None:
    png = tmp_path / "p.png"
    result = run("point", "-p", "15", "-r", "0.7", "--mu", "0.4", "--plot", str(png))
    assert result.exit_code == 0, result.stderr
    assert "lift_g" in result.stdout and "rad/s" in result.stdout
    assert png.read_bytes()[:4] == b"\x89PNG"


# --------------------------------------------------------------------------- sweep


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Path]:
    out = tmp_path_factory.mktemp("sweep") / "run"
    result = runner.invoke(
        cli.app,
        ["sweep", "--power", "10,15", "--ratios", "0:1:0.25", "--json", "--out", str(out)],
    )
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""  # no progress indicator with --json
    return _strict_json(result.stdout), out


def test_sweep_json_contract(swept: tuple[Any, Path]) -> None:
    data, _ = swept
    assert set(data) >= {"points", "optimum", "converged"}
    assert isinstance(data["converged"], bool)
    points = data["points"]
    assert len(points) == 2 * 5
    assert all(set(p) >= SWEEP_POINT_KEYS for p in points)
    assert [(p["power_w"], p["ratio"]) for p in points[:5]] == [
        (10.0, r) for r in (0.0, 0.25, 0.5, 0.75, 1.0)
    ]
    assert len(data["optimum"]) == 2
    assert [row["power_w"] for row in data["optimum"]] == [10.0, 15.0]


def test_sweep_files_round_trip(swept: tuple[Any, Path]) -> None:
    data, out = swept
    assert sorted(p.name for p in out.iterdir()) == [
        ".hfwr.lock",  # the folder's lock (hfwr.output.results)
        "manifest.json",  # the result set's manifest, written last
        "optimum.json",
        "sweep.csv",
        "sweep.nc",
    ]
    ds = read_dataset(out / "sweep.nc")
    assert ds["lift_g"].dims == ("power", "ratio")
    lift = [p["lift_g"] for p in data["points"]]
    np.testing.assert_array_equal(ds["lift_g"].values.ravel(), lift)
    np.testing.assert_array_equal(ds["ratio"].values, [0.0, 0.25, 0.5, 0.75, 1.0])
    assert [bool(x) for x in ds["feasible"].values.ravel()] == [
        p["feasible"] for p in data["points"]
    ]
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["power", "ratio"] and "lift_g" in header
    assert len((out / "sweep.csv").read_text().splitlines()) == 1 + 10
    assert _strict_json((out / "optimum.json").read_text()) == data["optimum"]


def test_sweep_text_mode() -> None:
    result = run("sweep", "--power", "10", "--ratios", "0,1", "--quiet")
    assert result.exit_code == 0, result.stderr
    assert "Lift [g]" in result.stdout and "Optimum" in result.stdout


def test_delayed_status_only_after_the_delay(capsys: pytest.CaptureFixture[str]) -> None:
    with render.delayed_status("working", enabled=True, delay_s=0.01):
        time.sleep(0.05)
    with render.delayed_status("working", enabled=True, delay_s=10.0):
        pass
    with render.delayed_status("working", enabled=False):
        pass
    assert capsys.readouterr().out == ""


# --------------------------------------------------------------------------- bad input

BAD_INPUTS = {
    "negative power": ["power", "--power", "-5", "--ratio", "0.5"],
    "ratio 1.5": ["power", "--power", "10", "--ratio", "1.5"],
    "power below idle": ["power", "--power", "0.15", "--ratio", "0.5"],
    "list lengths differ": ["power", "--power", "10,20", "--ratio", "0,0.5,1"],
    "power not a number": ["power", "--power", "abc", "--ratio", "0.5"],
    "mu 0": ["kinematics", "--frequency", "4", "--mu", "0"],
    "mu 1.2": ["kinematics", "--frequency", "4", "--mu", "1.2"],
    "k 2": ["kinematics", "--frequency", "4", "--mu", "0.3", "--k", "2"],
    "frequency -1": ["kinematics", "--frequency", "-1", "--mu", "0.3"],
    "samples 1": ["kinematics", "--frequency", "4", "--samples", "1"],
    "csv folder missing": ["kinematics", "-f", "4", "--csv", "/no/such/folder/k.csv"],
    "point mu 1.2": ["point", "--power", "15", "--ratio", "0.5", "--mu", "1.2"],
    "point negative omega": ["point", "--power", "15", "--ratio", "0.5", "--omega", "-3"],
    "point ratio 1.5": ["point", "--power", "15", "--ratio", "1.5"],
    "ratios reversed": ["sweep", "--power", "10", "--ratios", "1:0:0.1"],
    "ratios abc": ["sweep", "--power", "10", "--ratios", "abc"],
    "sweep power below idle": ["sweep", "--power", "0.1,10", "--ratios", "0,1"],
    "usage: missing option": ["point", "--ratio", "0.5"],
    "usage: not a number": ["point", "--power", "x", "--ratio", "0.5"],
    "usage: unknown command": ["fly"],
}


@pytest.mark.parametrize("args", BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_input_is_one_line_with_status_2(args: list[str]) -> None:
    assert_one_line_error(run(*args))


@pytest.mark.parametrize("name", ["malformed", "phi_swapped", "missing", "two_problems"])
@pytest.mark.parametrize(
    "command",
    [
        ["power", "--power", "10", "--ratio", "0.5"],
        ["point", "--power", "10", "--ratio", "0.5"],
        ["config", "show"],
    ],
    ids=["power", "point", "config-show"],
)
def test_bad_config_is_one_line_with_status_2(
    configs: dict[str, Path], name: str, command: list[str]
) -> None:
    line = assert_one_line_error(run(*command, "--config", str(configs[name])))
    if name == "two_problems":  # joined on one line
        assert "pitch.k" in line and "geometry.span_m" in line and "; " in line


def test_messages_name_the_option_and_range() -> None:
    assert "[0, 1]" in assert_one_line_error(run(*BAD_INPUTS["k 2"]))
    assert "(0, 1)" in assert_one_line_error(run(*BAD_INPUTS["mu 0"]))
    assert "frequency" in assert_one_line_error(run(*BAD_INPUTS["frequency -1"]))
    assert "ratio" in assert_one_line_error(run(*BAD_INPUTS["ratio 1.5"]))
    assert "--ratios" in assert_one_line_error(run(*BAD_INPUTS["ratios abc"]))


# --------------------------------------------------------------------------- real entry point


def _python(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(SRC), env.get("PYTHONPATH")]))
    return subprocess.run(
        [sys.executable, "-m", "hfwr.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )


def test_entry_point_bad_input_has_no_traceback() -> None:
    bad = _python("power", "--power", "-5", "--ratio", "0.5")
    assert bad.returncode == 2
    assert "Traceback" not in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1
    assert bad.stderr.startswith("error: power = -5")
    usage = _python("kinematics", "--frequency", "4", "--samples", "many")
    assert usage.returncode == 2 and len(usage.stderr.strip().splitlines()) == 1
    good = _python("power", "--power", "15", "--ratio", "0.5", "--json")
    assert good.returncode == 0, good.stderr
    assert set(_strict_json(good.stdout)) == POWER_KEYS


# --------------------------------------------------------------------------- several values


def test_point_lists_give_one_point_per_combination() -> None:
    out = run_json("point", "--power", "10,15", "--ratio", "0.5,0.7")
    assert set(out) == {"points"}
    pairs = [(p["power_w"], p["ratio"]) for p in out["points"]]
    assert pairs == [(10.0, 0.5), (10.0, 0.7), (15.0, 0.5), (15.0, 0.7)]
    single = run_json("point", "--power", "15", "--ratio", "0.7")
    assert list(single)[: len(POINT_KEYS)] == POINT_KEYS  # one point: the object, unchanged
    assert out["points"][3] == single


def test_point_range_and_mu_list() -> None:
    out = run_json("point", "-p", "15", "-r", "0:1:0.5", "--mu", "0.4,0.6")
    got = [(p["power_w"], p["ratio"], p["mu"]) for p in out["points"]]
    assert got == [(15.0, r, m) for r in (0.0, 0.5, 1.0) for m in (0.4, 0.6)]
    assert out["points"][3] == run_json("point", "-p", "15", "-r", "0.5", "--mu", "0.6")
    one = run_json("point", "-p", "15,", "-r", "0.7")
    assert set(one) == {"points"} and len(one["points"]) == 1


def test_point_lists_text_has_a_row_per_point() -> None:
    result = run("point", "--power", "10,30", "--ratio", "0")
    assert result.exit_code == 0, result.stderr
    assert "2 operating points" in result.stdout
    assert "infeasible at P = 30 W" in result.stdout


def test_point_plot_needs_one_point(tmp_path: Path) -> None:
    line = assert_one_line_error(
        run("point", "-p", "10,15", "-r", "0.5", "--plot", str(tmp_path / "p.png"))
    )
    assert "--plot" in line and "2 points" in line
    assert not list(tmp_path.iterdir())


def test_plural_and_singular_aliases_are_the_same_option() -> None:
    assert run_json("power", "--powers", "10,15", "--ratios", "0.5") == run_json(
        "power", "--power", "10,15", "--ratio", "0.5"
    )
    assert run_json("point", "--powers", "15", "--ratios", "0.7") == run_json(
        "point", "--power", "15", "--ratio", "0.7"
    )
    a = run_json("sweep", "--powers", "10", "--ratio", "0,1")
    b = run_json("sweep", "--power", "10", "--ratios", "0,1")
    assert a == b and len(a["points"]) == 2
    kin = run_json("kinematics", "--frequencies", "2,4", "-n", "5")
    assert [k["frequency_hz"] for k in kin] == [2.0, 4.0]


def test_motor_lists_pair_with_the_throttle() -> None:
    one = run_json("motor", "--throttle", "60", "--load-torque", "0.05")
    assert isinstance(one, dict) and one["throttle"] == 60.0
    many = run_json("motor", "--throttle", "20:60:20", "--load-torque", "0.05")
    assert [m["throttle"] for m in many] == [20.0, 40.0, 60.0]
    assert many[2] == one
    speeds = run_json("motor", "--throttle", "60", "--omega", "10,20")
    assert [m["omega_rad_s"] for m in speeds] == pytest.approx([10.0, 20.0])


def test_efficiency_table_shows_the_power_needed() -> None:
    result = run("efficiency", "--lifts", "30", "--ratio", "0,0.5", "--quiet")
    assert result.exit_code == 0, result.stderr
    flat = " ".join(result.stdout.split())
    assert "Electrical power needed P [W] per lift target" in flat and "P opt [W]" in flat
    data = run_json("efficiency", "--lift", "30", "--ratios", "0,0.5")
    p0 = data["targets"][0]["points"][0]["power_electrical_w"]
    assert f"{p0:.4g}" in result.stdout


# --------------------------------------------------------------------------- --quiet


def test_quiet_drops_hints_and_wrote_lines_not_results(tmp_path: Path) -> None:
    csv_path = tmp_path / "k.csv"
    loud = run("kinematics", "-f", "4", "--csv", str(csv_path))
    quiet = run("kinematics", "-f", "4", "--csv", str(csv_path), "--quiet")
    assert loud.exit_code == quiet.exit_code == 0
    assert f"wrote {csv_path}" in loud.stdout and "--json or --csv" in loud.stdout
    assert "wrote" not in quiet.stdout and "--json or --csv" not in quiet.stdout
    assert "flap β max" in quiet.stdout
    assert quiet.stderr == ""


def test_quiet_leaves_json_unchanged() -> None:
    for args in (
        ["power", "--power", "10,15", "--ratio", "0.5"],
        ["point", "--power", "15", "--ratio", "0.7"],
        ["config", "show"],
        ["config", "check"],
        ["motor", "--throttle", "60", "--omega", "20"],
    ):
        assert run_json(*args, "--quiet") == run_json(*args), args


def test_config_check_quiet_still_reports_problems(configs: dict[str, Path]) -> None:
    result = run("config", "check", str(configs["two_problems"]), "--quiet")
    assert result.exit_code == 2 and len(result.stderr.splitlines()) == 2


# --------------------------------------------------------------------------- renderer


def test_render_prints_json_or_the_view_and_wrote_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = [tmp_path / "a.csv", tmp_path / "b.json"]
    out = render.Output(
        {"x": float("nan"), "n": np.int64(3)},
        view=lambda d: [render.table("T", ["k", "v"], [("n", d["n"])]), "a line"],
        notes=["a hint"],
        written=files,
    )
    render.render(out, json_out=True)
    assert _strict_json(capsys.readouterr().out) == {"x": None, "n": 3}
    render.render(out, json_out=False)
    text = capsys.readouterr().out
    assert "a line" in text and "a hint" in text and f"wrote {files[1]}" in text
    render.render(out, json_out=False, quiet=True)
    text = capsys.readouterr().out
    assert "a line" in text and "a hint" not in text and "wrote" not in text
    assert render.wrote_lines(files, tmp_path, " (open it)") == [
        f"wrote 2 files to {tmp_path} (open it)"
    ]


def test_render_errors_go_to_stderr_and_exit() -> None:
    import typer

    with pytest.raises(typer.Exit) as exc:
        render.render(render.Output({"ok": False}, errors=["bad"], exit_code=2), json_out=False)
    assert exc.value.exit_code == 2


def test_fmt_cells() -> None:
    assert render.fmt(None) == "—" and render.fmt(float("nan")) == "—"
    assert render.fmt(np.bool_(True)) == "yes" and render.fmt(False) == "no"
    assert render.fmt(np.int64(7)) == "7" and render.fmt(1 / 3) == "0.3333"
    assert render.fmt("text") == "text"
