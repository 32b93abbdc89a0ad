"""Tests of hfwr.calibrate.dc_fit: the first-order DC motor fitted to bench data with speed
(Kv, R and I0 back from noiseless data, calibrated intervals on noisy data, the brush drop held
fixed, what is written to [motor] and what is kept)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from calibrate_data import (
    CFG,
    CFG_VB,
    DC_GEAR,
    DC_I0,
    DC_KV_RPM,
    DC_NOISE,
    DC_R,
    DC_THR,
    dc_columns,
    dc_file,
    dc_table,
    one_line,
    strict_json,
    write,
)
from hfwr.calibrate import fit_dc_motor, fit_motor, load_bench_csv, motor_config_toml
from hfwr.config import default_config, load_config
from hfwr.errors import DataError, InputError

runner = CliRunner()
# the brush drop of the default [motor] (docs/motor.md, fitted to Eqs 17-18), typed in
VB_FIT = 0.0453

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


def test_calibrate_dc_keeps_the_duty_offset(tmp_path: Path) -> None:
    """``hfwr calibrate motor --dc`` writes [motor] with the base duty_offset and says so."""
    from hfwr.calibrate import fit_motor, load_bench_csv, motor_config_toml
    from hfwr.config import load_config

    data = Path(__file__).resolve().parents[1] / "examples" / "bench_motor_speed.csv"
    base = default_config().with_updates({"motor.duty_offset": 0.0321})
    fit = fit_motor(load_bench_csv(data), base, dc=True)
    # the example's motor (examples/make_examples.py: Kv 16,000 rpm/V, R 0.22 ohm, I0 0.12 A) has
    # the default brush drop, which the fit holds: the truth is recovered, the Kv estimates agree
    assert fit.dc is not None and fit.dc.brush_drop_v == VB_FIT == base.motor.brush_drop_v
    assert fit.dc.kv.covers(16000.0) and fit.dc.resistance.covers(0.22)
    assert fit.dc.no_load_current is not None and fit.dc.no_load_current.covers(0.12)
    assert fit.dc.kv_consistency is not None and fit.dc.kv_consistency["consistent"]
    assert fit.config.motor.duty_offset == 0.0321
    assert "motor.duty_offset" not in fit.dc_fields
    assert any(n.startswith("duty_offset kept") and "0.0321" in n for n in fit.dc_notes)
    text = motor_config_toml(fit)
    line = next(ln for ln in text.splitlines() if ln.startswith("duty_offset"))
    assert "0.0321" in line and "not identified" in line
    out = tmp_path / "motor.toml"
    out.write_text(text, encoding="utf-8")
    assert load_config(out).motor.duty_offset == 0.0321
    record = fit.dc_dict()
    assert record is not None and "duty_offset" in record["kept_from_config"]
