"""hfwr sensitivity (issue 15): the wiring reproduces the published Sobol' indices of the
Ishigami function, the model run gives S1, ST and their intervals per input, bad inputs exit 2
with one line, and the report hook names what moves C1, C6 and C7."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hfwr import cli
from hfwr.analysis.design.sensitivity import problem_from_specs, run_sensitivity
from hfwr.cli.sensitivity_cmd import ishigami
from hfwr.config import default_config
from hfwr.config.design import SensitivitySection

runner = CliRunner()

# Sobol' & Levitan (1999), a = 7, b = 0.1: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
A, B = 7.0, 0.1
V1 = 0.5 * (1 + B * math.pi**4 / 5) ** 2
V2 = A**2 / 8
V13 = B**2 * math.pi**8 * (1 / 18 - 1 / 50)
V = V1 + V2 + V13
S1_REF = [V1 / V, V2 / V, 0.0]
ST_REF = [(V1 + V13) / V, V2 / V, V13 / V]


def test_the_reference_values_are_the_published_ones() -> None:
    assert np.round(S1_REF, 3).tolist() == [0.314, 0.442, 0.0]
    assert np.round(ST_REF, 3).tolist() == [0.558, 0.442, 0.244]


def test_sobol_reproduces_the_ishigami_indices_within_the_sampling_error() -> None:
    problem = problem_from_specs({f"x{i}": [-math.pi, math.pi] for i in (1, 2, 3)})
    res = run_sensitivity(problem, ishigami, SensitivitySection(samples=2048, seed=7), ["ishigami"])
    idx = res.indices["ishigami"]
    for i, name in enumerate(("x1", "x2", "x3")):
        for key, ref in (("S1", S1_REF[i]), ("ST", ST_REF[i])):
            value, conf = idx[name][key], idx[name][f"{key}_conf"]
            assert conf is not None and 0 < conf < 0.1
            assert abs(value - ref) <= 1.5 * conf, (name, key, value, ref, conf)


def test_the_cli_ishigami_check_prints_the_indices_as_json() -> None:
    result = runner.invoke(
        cli.app, ["sensitivity", "--function", "ishigami", "--samples", "512", "--json"]
    )
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["inputs"] == ["x1", "x2", "x3"] and doc["samples"] == 512 * 5
    assert doc["indices"]["ishigami"]["x2"]["S1"] == pytest.approx(S1_REF[1], abs=0.1)


def test_morris_ranks_the_ishigami_inputs() -> None:
    problem = problem_from_specs({f"x{i}": [-math.pi, math.pi] for i in (1, 2, 3)})
    res = run_sensitivity(
        problem, ishigami, SensitivitySection(method="morris", trajectories=40, seed=1), ["y"]
    )
    mu = {n: res.indices["y"][n]["mu_star"] for n in ("x1", "x2", "x3")}
    assert min(mu.values()) > 1.0  # every input matters (x3 through its interaction)
    assert res.x.shape == (40 * 4, 3)


def test_the_model_run_gives_s1_st_and_intervals_per_input(tmp_path: Path) -> None:
    study = tmp_path / "s.toml"
    study.write_text(
        """
[sensitivity]
outputs = ["gain@30"]
samples = 2
[sensitivity.inputs]
"pitch.k" = [0.8, 0.95]
"pitch.rest_stop" = ["min", "max"]
""",
        "utf-8",
    )
    result = runner.invoke(
        cli.app,
        [
            "sensitivity",
            "--inputs",
            str(study),
            "--ratios",
            "0,0.1,0.5",
            "--out",
            str(tmp_path / "o"),
            "--json",
        ],
    )
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["samples"] == 2 * (2 + 2) and doc["undefined_samples"] == {"gain@30": 0}
    for name in ("pitch.k", "pitch.rest_stop"):
        assert set(doc["indices"]["gain@30"][name]) == {"S1", "S1_conf", "ST", "ST_conf"}
    st = doc["indices"]["gain@30"]
    assert st["pitch.rest_stop"]["ST"] > st["pitch.k"]["ST"]  # the baseline assumption rules
    assert (tmp_path / "o" / "sensitivity.png").is_file()


BAD = {
    "lower > upper": ('"pitch.k" = [0.9, 0.8]', "lower 0.9 must be < upper 0.8"),
    "unknown variable": ('"pitch.kk" = [0.8, 0.9]', "did you mean k"),
    "not in this configuration": ('"flap.beta_amp_deg" = [10, 20]', "does not have"),
    "a choice the field refuses": ('"pitch.rest_stop" = ["min", "mid"]', "choice refused"),
}


@pytest.mark.parametrize("line,expected", BAD.values(), ids=BAD.keys())
def test_bad_inputs_exit_2_with_one_line(tmp_path: Path, line: str, expected: str) -> None:
    study = tmp_path / "s.toml"
    study.write_text(f"[sensitivity]\n[sensitivity.inputs]\n{line}\n", "utf-8")
    result = runner.invoke(cli.app, ["sensitivity", "--inputs", str(study)])
    assert result.exit_code == 2, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert expected in result.stderr


def test_robustness_summary_names_what_moves_the_claims() -> None:
    from hfwr.analysis.design.robustness import PAPER_GAINS, robustness_summary
    from hfwr.output.claims import CLAIMS

    c7 = next(c for c in CLAIMS if c["id"] == "C7")["paper"]
    assert {float(k): v for k, v in c7.items()} == PAPER_GAINS
    cfg = default_config()
    out = robustness_summary(cfg, inputs={"pitch.rest_stop": ["min", "max"]}, optimized=cfg)
    assert set(out["claims"]) == {"C1", "C6", "C7"}
    c7r = out["claims"]["C7"]
    assert c7r["holds_at_base"] is False
    assert c7r["drivers"][0]["input"] == "pitch.rest_stop"
    assert c7r["outputs"]["gain@30"] == pytest.approx(2.012, abs=0.01)
    rows = out["prototype"]["targets"]
    assert [r["lift_g"] for r in rows] == [30.0, 35.0, 40.0]
    assert all(r["gain"] == pytest.approx(1.0) for r in rows)  # the same configuration
