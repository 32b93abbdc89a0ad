"""One ε (issue 18 item 1): lift over the electrical power actually drawn, the same number for
the same point in `point`, `sweep`, `efficiency` and the design report, under every motor
model; every JSON that reports ε says which power it used."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from hfwr import cli

runner = CliRunner()
RATIO = 0.5
LIFT = 30.0


def run_json(*args: str) -> Any:
    result = runner.invoke(cli.app, [*args, "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


@pytest.mark.parametrize("motor_model", ["fit", "dc"])
def test_epsilon_is_one_number_in_every_command(motor_model: str, tmp_path: Path) -> None:
    mm = ["--motor-model", motor_model]
    eff = run_json("efficiency", "--lift", f"{LIFT:g}", "--ratios", f"0,{RATIO:g}", *mm)
    assert eff["efficiency_power"] == "electrical_drawn"
    target = eff["targets"][0]
    assert target["efficiency_power"] == "electrical_drawn"
    at = next(p for p in target["points"] if p["ratio"] == RATIO)
    power = at["power_w"]  # the nominal P_total that makes the lift
    eps = at["efficiency_g_per_w"]
    assert eps == pytest.approx(LIFT / at["power_electrical_w"], rel=1e-12)

    pt = run_json("point", "--power", repr(power), "--ratio", f"{RATIO:g}", *mm)
    assert pt["efficiency_power"] == "electrical_drawn"
    assert pt["efficiency_g_per_w"] == pytest.approx(pt["lift_g"] / pt["power_electrical_w"])
    assert pt["power_electrical_w"] == pytest.approx(
        pt["power_rot_electrical_w"] + pt["power_flap_electrical_w"], rel=1e-12
    )
    # the model's lift equals the target within the root find's 1e-6 g
    assert pt["efficiency_g_per_w"] == pytest.approx(eps, rel=1e-6)
    assert pt["power_electrical_w"] == pytest.approx(at["power_electrical_w"], rel=1e-9)

    sw = run_json("sweep", "--power", repr(power), "--ratios", f"0,{RATIO:g}", *mm)
    assert sw["efficiency_power"] == "electrical_drawn"
    rec = next(p for p in sw["points"] if p["ratio"] == RATIO)
    assert rec["efficiency_g_per_w"] == pytest.approx(pt["efficiency_g_per_w"], rel=1e-12)
    assert rec["power_electrical_w"] == pytest.approx(pt["power_electrical_w"], rel=1e-12)

    cfg = tmp_path / "rotor.toml"
    cfg.write_text(f'[readings]\nmotor_model = "{motor_model}"\n')
    rep = run_json(
        "report", "--config", str(cfg), "--power", repr(power), "--lift", f"{LIFT:g}",
        "--ratios", f"0,{RATIO:g}", "--no-sensitivity", "--out", str(tmp_path / "out"),
    )  # fmt: skip
    assert rep["efficiency_power"] == "electrical_drawn"
    row = next(p for p in rep["at_power"][0]["points"] if p["ratio"] == RATIO)
    assert row["efficiency_g_per_w"] == pytest.approx(pt["efficiency_g_per_w"], rel=1e-12)
    rep_at = next(p for p in rep["at_lift"][0]["points"] if p["ratio"] == RATIO)
    assert rep_at["efficiency_g_per_w"] == pytest.approx(eps, rel=1e-12)

    if motor_model == "dc":
        # the DC motors draw less than the nominal P_total: the old ε = L / P_total differs
        assert pt["power_electrical_w"] < 0.99 * pt["power_w"]
        assert pt["efficiency_g_per_w"] != pytest.approx(pt["lift_g"] / pt["power_w"], rel=1e-3)
    else:
        assert pt["power_electrical_w"] == pytest.approx(pt["power_w"], rel=1e-12)


def test_the_issue_point_divides_by_what_the_dc_motors_draw() -> None:
    """`hfwr point --power 15 --ratio 0.7 --motor-model dc`: the motors draw 13.96 W."""
    pt = run_json("point", "--power", "15", "--ratio", "0.7", "--motor-model", "dc")
    assert pt["power_electrical_w"] == pytest.approx(13.96, abs=0.01)
    assert pt["efficiency_g_per_w"] == pytest.approx(pt["lift_g"] / 13.959, rel=1e-3)


def test_the_sweep_dataset_carries_the_drawn_power() -> None:
    import numpy as np

    import hfwr

    cfg = hfwr.load_config().with_updates({"readings.motor_model": "dc"})
    ds = hfwr.sweep(cfg, powers=[15.0], ratios=[0.0, 0.7])
    assert ds.attrs["efficiency_power"] == "electrical_drawn"
    p_el = ds["power_rot_electrical_w"] + ds["power_flap_electrical_w"]
    np.testing.assert_allclose(ds["power_electrical_w"], p_el, rtol=1e-15)
    np.testing.assert_allclose(ds["efficiency_g_per_w"], ds["lift_g"] / p_el, rtol=1e-15)
    assert "drawn" in ds["efficiency_g_per_w"].attrs["long_name"]
