"""What a reader must know next to a result (issue 18 items 3, 4): the μ rule `point` and
`sweep` used, and optima that sit within a grid step of a jump of the model."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from hfwr import cli
from hfwr.config import load_config
from hfwr.output import caveats
from hfwr.readings import MU_COUPLINGS, build_model

runner = CliRunner()


def run(*args: str) -> Any:
    result = runner.invoke(cli.app, list(args))
    assert result.exit_code == 0, result.stderr
    return result


def run_json(*args: str) -> Any:
    return json.loads(run(*args, "--json").stdout)


@pytest.fixture(scope="module")
def own_rotor(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The issue's own rotor: span 0.12 m, chord 0.045 m."""
    p = tmp_path_factory.mktemp("rotor") / "my_rotor.toml"
    p.write_text('name = "my rotor"\n[geometry]\nspan_m = 0.12\nchord_m = 0.045\n')
    return p


# --------------------------------------------------------------------------- μ rule


def test_point_and_sweep_say_which_mu_rule_they_used() -> None:
    """The issue's 0.600 against 0.685 at 15 W, ϑ = 0.7: both say why."""
    pt = run_json("point", "--power", "15", "--ratio", "0.7")
    assert pt["mu"] == 0.5 and pt["cz_mean"] == pytest.approx(0.600, abs=1e-3)
    assert "cycle.mu_fixed = 0.5" in pt["mu_rule"] and "point's own μ" in pt["mu_rule"]
    sw = run_json("sweep", "--power", "15", "--ratios", "0:1:0.1")
    at = next(p for p in sw["points"] if p["ratio"] == 0.7)
    assert at["mu"] == pytest.approx(0.287, abs=1e-3)
    assert at["cz_mean"] == pytest.approx(0.685, abs=1e-3)
    assert sw["mu_rule"].startswith("Eq 25 over the swept ratios")
    assert sw["mu_rule"] in pt["mu_rule"]  # the point names what a sweep does instead
    text = run("point", "--power", "15", "--ratio", "0.7", "--quiet").stdout
    assert "μ rule: kinematic μ = cycle.mu_fixed = 0.5" in " ".join(text.split())


def test_a_given_mu_is_named_as_the_source() -> None:
    pt = run_json("point", "--power", "15", "--ratio", "0.7", "--mu", "0.4")
    assert pt["mu_rule"].startswith("kinematic μ = given μ = 0.4")


def test_the_rule_comes_from_the_couplings_declared_attribute() -> None:
    cfg = load_config()
    rules = {}
    for name in ("weight", "kinematic"):
        c = cfg.with_updates({"readings.mu_coupling": name})
        rules[name] = caveats.sweep_mu_rule(c)
        assert rules[name] == MU_COUPLINGS.get(name).sweep_rule.format(mu_fixed=0.5)
    assert "self-consistent" in rules["kinematic"] and "weight only" in rules["weight"]


# --------------------------------------------------------------------------- polar jumps


def test_polar_jumps_are_found_where_the_polar_jumps() -> None:
    cfg = load_config()
    jumps = caveats.polar_jumps(build_model(cfg))
    assert [j.alpha_deg for j in jumps] == [-90.0, 0.0, 90.0]  # Dickinson's odd extension
    assert jumps[1].delta_cl == pytest.approx(2 * 0.0273, abs=2e-3)
    smooth = cfg.with_updates({"aero.polar": "sinusoidal"})
    assert caveats.polar_jumps(build_model(smooth)) == []


# --------------------------------------------------------------------------- optima


GRID = np.round(np.linspace(0.0, 1.0, 11), 10)


@pytest.mark.parametrize(
    "ratio,grid,kinds",
    [
        (0.0, GRID, {"at_rest_stop"}),
        (0.05, GRID, {"near_rest_stop_jump"}),
        (0.1, GRID, {"near_rest_stop_jump"}),
        (0.5, GRID, set()),
        (0.95, GRID, {"near_motor_off_jump"}),
        (1.0, GRID, {"at_motor_off"}),
        (0.8, np.array([0.2, 0.5, 0.8]), {"grid_edge"}),
        (0.2, np.array([0.2, 0.5, 0.8]), {"grid_edge"}),
    ],
)
def test_structural_warnings(ratio: float, grid: np.ndarray, kinds: set[str]) -> None:
    got = caveats._structural(caveats._around(ratio, grid), "min")
    assert {k for k, _ in got} == kinds


def test_no_rest_stop_warning_where_the_static_wing_settles_by_itself() -> None:
    """Under the simulated wing dynamics with a free hinge the static wing's pitch emerges
    (issue 14): ϑ = 0 is no rest-stop assumption and has no rest-stop jump; the motor-off
    warnings stay, and a prescribed hinge is back on pitch.rest_stop."""
    a0, a1 = caveats._around(0.0, GRID), caveats._around(1.0, GRID)
    cfg = load_config().with_updates({"readings.wing_dynamics": "simulated"})
    sim = build_model(cfg)
    args: tuple[Any, ...] = (None, np.ones(11, bool), [""] * 11, {}, [])
    assert caveats._records("ratio_max_lift", a0, sim, *args) == []
    assert caveats._records("ratio_max_lift", caveats._around(0.1, GRID), sim, *args) == []
    assert [r["kind"] for r in caveats._records("ratio_max_cz", a1, sim, *args)] == [
        "at_motor_off"
    ]
    locked = build_model(cfg.with_updates({"dynamics.hinge": "prescribed"}))
    assert [r["kind"] for r in caveats._records("ratio_max_lift", a0, locked, *args)] == [
        "at_rest_stop"
    ]
    default = build_model(load_config())
    assert [r["kind"] for r in caveats._records("ratio_max_lift", a0, default, *args)] == [
        "at_rest_stop"
    ]


def test_the_issue_optimum_on_the_rest_stop_jump_is_flagged(own_rotor: Path) -> None:
    """Own rotor, 35 g: ratio_opt 0.001 at a fraction of ϑ = 0's power, the wing barely
    flapping: a warning in the JSON, a ! and the reason in the table."""
    args = ["efficiency", "--config", str(own_rotor), "--lift", "35", "--ratios", "0,0.001,0.1,0.5"]
    t = run_json(*args)["targets"][0]
    assert t["ratio_opt"] == 0.001
    p = {q["ratio"]: q["power_electrical_w"] for q in t["points"]}
    assert p[0.001] < 0.6 * p[0.0]
    (w,) = t["warnings"]
    assert w["kind"] == "near_rest_stop_jump" and w["of"] == "ratio_opt"
    assert w["frequency_hz"] < 0.05
    text = " ".join(run(*args, "--quiet").stdout.split())
    assert "0.001 !" in text and "! 35 g ϑ opt 0.001: within one grid step" in text


def test_sweep_optima_carry_warnings() -> None:
    data = run_json("sweep", "--power", "15,30", "--ratios", "0:1:0.1")
    opt = {o["power_w"]: o for o in data["optimum"]}
    kinds15 = {(w["of"], w["kind"]) for w in opt[15.0]["warnings"]}
    assert ("ratio_max_lift", "near_rest_stop_jump") in kinds15  # 0.048, within 0.1 of 0
    assert ("ratio_max_cz", "near_motor_off_jump") in kinds15  # 0.985
    assert ("ratio_max_cz", "near_polar_jump") in kinds15  # upstroke α* crosses 0
    # 30 W: the C_Z optimum at 0.81 sits next to ϑ = 0.9, which is infeasible
    kinds30 = {(w["of"], w["kind"]) for w in opt[30.0]["warnings"]}
    assert ("ratio_max_cz", "next_to_infeasible") in kinds30
    for o in data["optimum"]:
        for w in o["warnings"]:
            assert set(w) >= {"kind", "of", "message"} and w["kind"] in caveats.WARNING_KINDS


def test_away_from_the_jumps_only_the_grid_edge_is_flagged() -> None:
    """Ratios 0.2-0.6 only: no jump of the model in reach; the lift optimum sits at the
    grid's lower edge and is flagged as such."""
    data = run_json("sweep", "--power", "15", "--ratios", "0.2:0.6:0.1")
    (o,) = data["optimum"]
    assert {w["kind"] for w in o["warnings"] if w["of"] == "ratio_max_lift"} == {"grid_edge"}
    assert {w["kind"] for w in o["warnings"]} <= {"grid_edge"}
