"""hfwr optimize (issue 15): bounds checked against the configuration with one line, the seeded
optimum beats the prototype's best ratio at 35 g and reproduces through best.toml, the same
seed gives the same answer, --resume replays the saved history, a front has no dominated
member. Tiny budgets: the full-size defaults are for users."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hfwr import cli
from hfwr.analysis.design.optimize import non_dominated
from hfwr.analysis.design.space import space_from_bounds
from hfwr.config import default_config
from hfwr.config.design import load_design_file, validate_design
from hfwr.errors import ConfigError

runner = CliRunner()

TINY = """
[optimize]
seed = 3
population = 6
generations = 2
polish_evaluations = 8
[optimize.variables]
"pitch.k" = [0.75, 0.95]
ratio = [0.05, 1.0]
"""


def _bounds(tmp_path: Path, text: str, name: str = "bounds.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, "utf-8")
    return p


def _run(args: list[str]) -> dict:
    result = runner.invoke(cli.app, args)
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def single(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    tmp = tmp_path_factory.mktemp("opt")
    b = _bounds(tmp, TINY)
    doc = _run(["optimize", "--lift", "35", "--bounds", str(b), "--out", str(tmp / "o"), "--json"])
    return doc, tmp


def test_the_optimum_beats_the_prototypes_best_ratio_at_35_g(single: tuple[dict, Path]) -> None:
    doc, _ = single
    eff = _run(["efficiency", "--lift", "35", "--json"])
    best = eff["targets"][0]["efficiency_opt_g_per_w"]
    assert doc["objective"] == "efficiency@35" and doc["feasible"] is True
    assert doc["efficiency_g_per_w"] >= best
    assert doc["reference"]["efficiency_g_per_w"] == pytest.approx(best, rel=1e-12)
    assert set(doc["design"]) == {"pitch.k", "ratio"}
    for key in ("lift_g", "power_w", "ratio", "config_path", "evaluations", "converged"):
        assert key in doc


def test_best_toml_gives_the_lift_at_the_returned_power_and_ratio(
    single: tuple[dict, Path],
) -> None:
    doc, _ = single
    pt = _run(
        [
            "point",
            "--config",
            doc["config_path"],
            "--power",
            repr(doc["power_w"]),
            "--ratio",
            repr(doc["ratio"]),
            "--json",
        ]
    )
    assert pt["feasible"] is True
    assert pt["lift_g"] == pytest.approx(35.0, rel=5e-3)
    assert pt["lift_g"] == pytest.approx(35.0, rel=1e-6)  # the root find's tolerance


def test_the_same_seed_gives_the_same_result_and_resume_replays_it(
    single: tuple[dict, Path],
) -> None:
    doc, tmp = single
    b = tmp / "bounds.toml"
    again = _run(
        ["optimize", "--lift", "35", "--bounds", str(b), "--out", str(tmp / "o2"), "--json"]
    )
    resumed = _run(
        [
            "optimize",
            "--lift",
            "35",
            "--bounds",
            str(b),
            "--out",
            str(tmp / "o"),
            "--resume",
            "--json",
        ]
    )
    timing = {"evaluations_per_s", "config_path", "evaluations_computed"}
    for other in (again, resumed):
        assert {k: v for k, v in other.items() if k not in timing} == {
            k: v for k, v in doc.items() if k not in timing
        }
    assert resumed["evaluations_computed"] == 0  # everything came from the saved history
    other_seed = _run(
        [
            "optimize",
            "--lift",
            "35",
            "--bounds",
            str(b),
            "--seed",
            "4",
            "--out",
            str(tmp / "o3"),
            "--json",
        ]
    )
    assert other_seed["design"] != doc["design"]


def test_resume_refuses_the_history_of_another_problem(single: tuple[dict, Path]) -> None:
    _, tmp = single
    result = runner.invoke(
        cli.app,
        [
            "optimize",
            "--lift",
            "30",
            "--bounds",
            str(tmp / "bounds.toml"),
            "--out",
            str(tmp / "o"),
            "--resume",
            "--json",
        ],
    )
    assert result.exit_code == 2
    assert "another problem" in result.stderr and len(result.stderr.splitlines()) == 1


def test_infeasible_candidates_are_recorded_with_their_reason(single: tuple[dict, Path]) -> None:
    _, tmp = single
    lines = (tmp / "o" / "history.csv").read_text("utf-8").splitlines()
    header = lines[0].split(",")
    assert {"feasible", "status", "reason", "violation", "value"} <= set(header)
    assert (
        len(lines) - 1
        == _run(
            [
                "optimize",
                "--lift",
                "35",
                "--bounds",
                str(tmp / "bounds.toml"),
                "--out",
                str(tmp / "o"),
                "--resume",
                "--json",
            ]
        )["evaluations"]
    )


def test_a_front_has_no_dominated_member(tmp_path: Path) -> None:
    b = _bounds(
        tmp_path,
        """
[optimize]
seed = 2
population = 8
generations = 3
[optimize.variables]
ratio = [0.05, 0.6]
power = [3.0, 12.0]
""",
    )
    doc = _run(
        [
            "optimize",
            "--objectives",
            "efficiency,lift",
            "--bounds",
            str(b),
            "--out",
            str(tmp_path / "f"),
            "--json",
        ]
    )
    front = doc["front"]
    assert len(front) >= 2
    f = np.array([[m["objectives"]["efficiency"], m["objectives"]["lift"]] for m in front])
    for i in range(len(f)):
        for j in range(len(f)):
            if i != j:
                assert not (np.all(f[i] >= f[j]) and np.any(f[i] > f[j])), (i, j)
    assert all(Path(m["config_path"]).is_file() for m in front)
    assert (tmp_path / "f" / "front.nc").is_file() and (tmp_path / "f" / "front.csv").is_file()


def test_non_dominated_keeps_exactly_the_front() -> None:
    f = np.array([[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [5.0, 1.0], [2.0, 2.0], [1.0, 6.0]])
    assert non_dominated(f).tolist() == [0, 1, 3]


BAD = {
    "lower > upper": ('"pitch.k" = [0.9, 0.8]', "lower 0.9 > upper 0.8"),
    "unknown variable": ('"geometry.spam_m" = [0.1, 0.2]', "did you mean span_m"),
    "unknown section": ('"geomtry.span_m" = [0.1, 0.2]', "unknown variable"),
    "not in this configuration": ('"flap.beta_amp_deg" = [10, 20]', "does not have"),
    "outside the field's range": ('"pitch.k" = [0.5, 1.5]', "allowed [0, 1]"),
}


@pytest.mark.parametrize("line,expected", BAD.values(), ids=BAD.keys())
def test_bad_bounds_exit_2_with_one_line(tmp_path: Path, line: str, expected: str) -> None:
    b = _bounds(tmp_path, f"[optimize]\n[optimize.variables]\n{line}\n")
    result = runner.invoke(
        cli.app, ["optimize", "--lift", "35", "--bounds", str(b), "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert expected in result.stderr


def test_the_shipped_study_file_is_valid_for_the_prototype() -> None:
    from importlib import resources

    cfg = default_config()
    with resources.as_file(resources.files("hfwr").joinpath("data/optimize.toml")) as p:
        study = load_design_file(p)
    assert study.optimize is not None and study.sensitivity is not None
    space = space_from_bounds(cfg, study.optimize.variables, study.optimize.choices)
    assert "ratio" in space.names
    with pytest.raises(ConfigError, match="optimise: unknown section; did you mean optimize"):
        validate_design({"optimize": {}, "optimise": {}})


def test_a_choice_of_a_motor_model_and_a_config_with_an_optimize_section(
    tmp_path: Path,
) -> None:
    cfg = default_config()
    space = space_from_bounds(cfg, {"ratio": [0.1, 0.1]}, {"readings.motor_model": ["fit", "dc"]})
    updates, op = space.decode([1.0])
    assert updates == {"readings.motor_model": "dc"} and op == {"ratio": 0.1}
    # a configuration file is one rotor: an [optimize] section in it is refused (strict), so
    # the bounds live in their own file and best.toml loads as it is
    from hfwr.config import load_config

    p = _bounds(tmp_path, "[optimize]\nseed = 1\n", "cfg.toml")
    with pytest.raises(ConfigError, match="optimize: unknown section"):
        load_config(p)
