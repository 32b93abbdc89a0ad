"""`hfwr report` for your own rotor and `hfwr compare` (issue 18 items 14, 15), and the
assumptions written from the configuration a report ran (item 2)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console
from typer.testing import CliRunner

from hfwr import cli
from hfwr.config import load_config
from hfwr.output.assumptions import assumption_texts, assumptions

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[1]
PROTOTYPE = ROOT / "src" / "hfwr" / "data" / "prototype.toml"
ROTOR = 'name = "my rotor"\n[geometry]\nspan_m = 0.12\nchord_m = 0.045\n[pitch]\nk = 0.8\n'
GRID = ["--ratios", "0,0.1,0.5,1"]


def run_json(*args: str) -> Any:
    result = runner.invoke(cli.app, [*args, "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def my_rotor(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("rotor") / "my_rotor.toml"
    p.write_text(ROTOR)
    return p


@pytest.fixture(scope="module")
def design(my_rotor: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("design")
    doc = run_json(
        "report", "--config", str(my_rotor), "--power", "10,30", "--lift", "30", *GRID,
        "--out", str(out),
    )  # fmt: skip
    return out, doc


# --------------------------------------------------------------------------- assumptions


def test_assumptions_state_the_configuration_they_ran() -> None:
    cfg = load_config().with_updates(
        {
            "geometry.span_m": 0.12,
            "geometry.chord_m": 0.045,
            "aero.polar": "sinusoidal",
            "pitch.rest_stop": "max",
            "readings.motor_model": "dc",
        }
    )
    text = " ".join(assumption_texts(cfg))
    assert "span 0.12 m" in text and "chord 0.045 m" in text
    assert "0.15 m" not in text and "0.055 m" not in text
    assert "sinusoidal polar, C_L = 1.8 sin 2α" in text
    assert "φ_max = 25° stop" in text
    assert "DC motor models" in text and "28:1 (rotor)" in text
    default = " ".join(assumption_texts(load_config()))
    assert "span 0.15 m" in default and "Dickinson" in default and "φ_min = 10° stop" in default
    assert {a["topic"] for a in assumptions(cfg)} >= {"geometry", "polar", "rest stop", "μ rule"}


# --------------------------------------------------------------------------- hfwr report


def test_report_answers_for_your_rotor(design: tuple[Path, dict]) -> None:
    out, doc = design
    assert doc["config"] == "my rotor" and doc["powers"] == [10.0, 30.0]
    assert doc["efficiency_power"] == "electrical_drawn" and doc["mu_rule"]
    assert json.loads((out / "design.json").read_text()) == doc
    for name in ("design_report.html", "design_sweep.png", "design_efficiency.png",
                 "design_envelope.png", "design_sweep.nc", "design_efficiency.csv"):  # fmt: skip
        assert (out / name).stat().st_size > 500, name
    # the best ratio at each power and each lift, with its warnings
    assert [o["power_w"] for o in doc["at_power"]] == [10.0, 30.0]
    assert all("warnings" in o and len(o["points"]) == 4 for o in doc["at_power"])
    (t,) = doc["at_lift"]
    assert t["lift_g"] == 30.0 and t["ratio_opt"] is not None and "warnings" in t
    # the envelope: 30 W at ϑ = 0 needs more than 100 % rotation throttle
    limits = {x["status"]: x for x in doc["envelope"]["limits"]}
    assert "30 W: ϑ 0" in limits["ROTATION_THROTTLE_HIGH"]["where"]
    assert 0 < doc["envelope"]["feasible_share"] < 1
    # what sets Ω, where
    closures = {x["closure"]: x for x in doc["omega"]}
    assert "passive" in closures and "ϑ 1" in closures["passive"]["where"]
    assert sum(x["count"] for x in doc["omega"]) == sum(
        p["feasible"] for o in doc["at_power"] for p in o["points"]
    )
    # the assumptions that drive it, with the answer under each change
    sens = {s["assumption"]: s for s in doc["sensitivity"]}
    assert set(sens) == {"as configured", "rest stop", "motor model", "polar"}
    assert sens["rest stop"]["change"] == "pitch.rest_stop = max"
    assert sens["as configured"]["at_lift"]["30"]["ratio_opt"] == t["ratio_opt"]


def test_report_page_states_your_geometry(design: tuple[Path, dict]) -> None:
    out, _ = design
    page = (out / "design_report.html").read_text("utf-8")
    assert "Design report — my rotor" in page
    assert "span 0.12 m" in page and "chord 0.045 m" in page and "k = 0.8" in page
    assert "span 0.15 m" not in page
    assert page.index("The answer") < page.index("The feasible envelope") < page.index("Figures")
    assert len(re.findall(r'<img alt="design_', page)) == 3


def test_report_text_view(design: tuple[Path, dict]) -> None:
    from hfwr.cli.report_cmd import _view

    _, doc = design
    console = Console(width=80, record=True, highlight=False, markup=False, emoji=False)
    for block in _view(doc):
        console.print(block)
    text = console.export_text()
    flat = " ".join(text.split())
    assert "Design report — my rotor" in flat and "Best ratio per lift target" in flat
    assert "Feasible envelope" in flat and "Ω set by passive" in flat
    assert "if pitch.rest_stop = max:" in flat
    assert all(len(line) <= 80 for line in text.splitlines())


# --------------------------------------------------------------------------- hfwr compare


def test_compare_json_contract(my_rotor: Path) -> None:
    doc = run_json(
        "compare", str(PROTOTYPE), str(my_rotor), "--power", "15", "--lift", "30", *GRID
    )
    assert list(doc) == ["configs", "differences", "results"]
    assert doc["configs"] == [str(PROTOTYPE), str(my_rotor)]
    diff = doc["differences"]
    assert diff["geometry.span_m"] == [0.15, 0.12]
    assert diff["geometry.chord_m"] == [0.055, 0.045]
    assert diff["pitch.k"] == [0.9, 0.8]
    assert "source_dir" not in diff and "geometry.n_wings" not in diff
    assert [r["config"] for r in doc["results"]] == doc["configs"]
    for r in doc["results"]:
        assert {"config", "optimum", "efficiency"} <= set(r)
        assert r["optimum"][0]["power_w"] == 15.0 and r["efficiency"][0]["lift_g"] == 30.0
    # same analyses, different rotors: different numbers
    a, b = (r["efficiency"][0]["efficiency_opt_g_per_w"] for r in doc["results"])
    assert a != b


def test_compare_table_marks_differences_and_lists_fields(my_rotor: Path, tmp_path: Path) -> None:
    png = tmp_path / "cmp.png"
    res = runner.invoke(
        cli.app,
        ["compare", str(PROTOTYPE), str(my_rotor), "--power", "15", "--lift", "30", *GRID,
         "--plot", str(png), "--quiet"],
        env={"COLUMNS": "80"},
    )  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert "•" in res.stdout and "Configuration differences" in res.stdout
    assert "geometry.span_m" in res.stdout
    assert all(len(line) <= 80 for line in res.stdout.splitlines())
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_compare_needs_two_configurations(my_rotor: Path) -> None:
    res = runner.invoke(cli.app, ["compare", str(my_rotor)])
    assert res.exit_code == 2 and "at least two" in res.stderr
