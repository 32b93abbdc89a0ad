"""Tests of hfwr.physics.motor and hfwr.physics.motor_curves: closed forms of the motor1 model,
energy balance, load sharing, the motor at the paper's bench (its fits:
tests/test_calibrate_paper_bench.py).

Expected values are computed here from the equations (or typed in from the paper), not read
back from the module.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from hfwr.cli import app
from hfwr.config import default_config
from hfwr.errors import InputError
from hfwr.physics.motor import (
    JSON_KEYS,
    DCMotor,
    MotorState,
    duty,
    flap_motor,
    kv_rad_s_per_v,
    motors_from_config,
    operate,
    operate_at_voltage,
    rotation_motor,
    stall_current,
    state_as_dict,
    torque_speed_line,
)
from hfwr.physics.motor_curves import (
    max_efficiency,
    max_efficiency_current,
    no_load_speed,
    operate_on_load_law,
    stall_torque,
)

# Paper Eq 17 / Eq 18 coefficients, typed in from the paper.
A_I, B_I = 0.08811, 0.5217
A_U, B_U = 0.02817, 0.1742
A_F = 0.2
A_M, B_M = 0.00143, 0.000108
KV = 15000.0 * math.pi / 30.0  # rad/s/V
V_S = 4.2  # supply [V] (Table 2's maximum voltage)
# the fitted source of the presets and the config, rounded (docs/motor.md, item 4)
D0_FIT, RS_FIT = 0.0576, 0.13
# the fitted winding resistance and brush drop of the presets and the config, rounded (item 2):
# U - omega_m / Kv = I R + V_b along Eq 17 with Eq 18's f through the 8:1 crank, Kv = 500 pi:
# omega_m / Kv = 2 pi 8 0.2 Thr / (500 pi) = 0.0064 Thr, so R = (0.02817 - 0.0064) / 0.08811
# = 0.24708 Ohm and V_b = 0.1742 - 0.5217 R = 0.04530 V
R_FIT, VB_FIT = 0.2471, 0.0453

# a plain motor with round numbers, for hand calculations
PLAIN = DCMotor(
    kv_rad_s_per_v=1000.0,
    resistance_ohm=0.2,
    no_load_current_a=0.1,
    supply_voltage_v=4.0,
    source_resistance_ohm=0.05,
    gear_ratio=10.0,
    gear_efficiency=0.8,
    friction_torque_nm=0.002,
)


def balance_error(s: MotorState) -> np.ndarray:
    """|P_elec - (P_shaft + losses)| / P_elec, elementwise (absolute where P_elec = 0)."""
    p = s.power_electrical_w
    total = s.power_shaft_w + s.loss_copper_w + s.loss_brush_w + s.loss_no_load_w + s.loss_gear_w
    return np.where(p > 0, np.abs(p - total) / np.where(p > 0, p, 1.0), np.abs(total))


# --------------------------------------------------------------------------- parameters


def test_kv_conversion_and_defaults() -> None:
    m = DCMotor()
    assert m.kv_rad_s_per_v == pytest.approx(KV, rel=1e-15)
    assert m.kv_rpm_per_v == pytest.approx(15000.0, rel=1e-12)
    assert kv_rad_s_per_v(60.0 / (2 * math.pi)) == pytest.approx(1.0)  # 1 rev/s per V
    assert (m.resistance_ohm, m.source_resistance_ohm, m.no_load_current_a) == (0.25, 0.05, 0.15)
    assert m.supply_voltage_v == 4.2 and m.duty_offset == 0.0  # a bare motor: D = Thr / 100
    assert m.brush_drop_v == 0.0  # and no brush drop (Drela's motor1)
    assert m.total_resistance_ohm == pytest.approx(0.30)
    assert m.torque_constant_nm_per_a == pytest.approx(30.0 / (15000.0 * math.pi))


def test_table2_max_speed() -> None:
    """The bare 8520 at 4.2 V free-runs above Table 2's 60,000 rpm (Kv >= 14,286 rpm/V)."""
    bare = DCMotor()
    omega = float(no_load_speed(bare, 100.0))
    assert omega == pytest.approx(KV * (4.2 - 0.15 * 0.30))
    assert omega * 30.0 / math.pi > 60000.0


def test_presets() -> None:
    rot, flp = rotation_motor(), flap_motor()
    assert rot.gear_ratio * rot.gear_efficiency == pytest.approx(25.48)
    assert flp.gear_ratio == 8.0
    # both draw the same current unloaded (the bench's Eq 17 is one line for both motors)
    assert rot.free_current_a == pytest.approx(flp.free_current_a, rel=2e-3)
    assert rotation_motor(gear_ratio=20.0).gear_ratio == 20.0
    for m in (rot, flp):
        assert (m.duty_offset, m.source_resistance_ohm) == (D0_FIT, RS_FIT)
        assert (m.resistance_ohm, m.brush_drop_v) == (R_FIT, VB_FIT)
    assert rotation_motor(duty_offset=0.0).duty_offset == 0.0
    assert flap_motor(brush_drop_v=0.0).brush_drop_v == 0.0


def test_config_defaults_are_the_presets() -> None:
    """The config's [motor] defaults give exactly the two presets (duty offset included)."""
    cfg = default_config().motor
    assert (cfg.duty_offset, cfg.source_resistance_ohm) == (D0_FIT, RS_FIT)
    assert (cfg.resistance_ohm, cfg.brush_drop_v) == (R_FIT, VB_FIT)
    motors = motors_from_config(cfg)
    assert motors["rotation"] == rotation_motor()
    assert motors["flap"] == flap_motor()
    other = motors_from_config(cfg.model_copy(update={"duty_offset": 0.2, "brush_drop_v": 0.1}))
    assert other["rotation"].duty_offset == 0.2 and other["flap"].duty_offset == 0.2
    assert other["rotation"].brush_drop_v == 0.1 and other["flap"].brush_drop_v == 0.1


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("kv_rad_s_per_v", 0.0),
        ("resistance_ohm", -0.1),
        ("no_load_current_a", -1.0),
        ("supply_voltage_v", 0.0),
        ("source_resistance_ohm", -0.01),
        ("gear_ratio", 0.0),
        ("gear_efficiency", 1.5),
        ("gear_efficiency", 0.0),
        ("friction_torque_nm", -1e-3),
        ("resistance_ohm", math.nan),
        ("duty_offset", -0.01),
        ("duty_offset", 1.0),
        ("duty_offset", math.inf),
        ("brush_drop_v", -0.01),
        ("brush_drop_v", math.nan),
    ],
)
def test_invalid_parameters(field: str, value: float) -> None:
    with pytest.raises(InputError, match=field):
        DCMotor(**{field: value})


def test_invalid_duty_offset_message() -> None:
    with pytest.raises(InputError, match=r"motor\.duty_offset = 1\.0 must be in \[0, 1\)"):
        DCMotor(duty_offset=1.0)
    with pytest.raises(InputError, match=r"motor\.brush_drop_v = -0\.01 must be >= 0"):
        DCMotor(brush_drop_v=-0.01)


def test_invalid_inputs() -> None:
    with pytest.raises(InputError, match="throttle"):
        operate(PLAIN, 101.0, load_torque_nm=0.0)
    with pytest.raises(InputError, match="throttle"):
        operate(PLAIN, [50.0, -1.0], load_torque_nm=0.0)
    with pytest.raises(InputError, match="exactly one"):
        operate(PLAIN, 50.0)
    with pytest.raises(InputError, match="exactly one"):
        operate(PLAIN, 50.0, load_torque_nm=0.0, omega_rad_s=1.0)
    with pytest.raises(InputError, match="finite"):
        operate(PLAIN, 50.0, load_torque_nm=math.inf)
    with pytest.raises(InputError, match="voltage"):
        operate_at_voltage(PLAIN, -1.0, load_torque_nm=0.0)


# --------------------------------------------------------------------------- closed forms


def test_hand_point() -> None:
    """One point worked by hand: PLAIN at 50 % and 0.05 N m."""
    v = 0.5 * 4.0
    i = 0.1 + 1000.0 * (0.05 + 0.002) / (10.0 * 0.8)  # 6.6 A
    e = v - i * 0.25  # 0.35 V
    s = operate(PLAIN, 50.0, load_torque_nm=0.05)
    assert float(s.current_a) == pytest.approx(i, rel=1e-14)
    assert float(s.voltage_v) == pytest.approx(v - i * 0.05, rel=1e-14)
    assert float(s.back_emf_v) == pytest.approx(e, rel=1e-12)
    assert float(s.omega_rad_s) == pytest.approx(e * 1000.0 / 10.0, rel=1e-12)
    assert float(s.motor_torque_nm) == pytest.approx((i - 0.1) / 1000.0, rel=1e-14)
    assert float(s.power_electrical_w) == pytest.approx(v * i, rel=1e-14)
    assert float(s.loss_copper_w) == pytest.approx(i * i * 0.25, rel=1e-14)
    assert float(s.loss_source_w) == pytest.approx(i * i * 0.05, rel=1e-14)
    assert float(s.loss_no_load_w) == pytest.approx(0.1 * e, rel=1e-12)
    omega = e * 100.0
    assert float(s.loss_friction_w) == pytest.approx(0.002 * omega, rel=1e-12)
    assert float(s.loss_gear_w) == pytest.approx(0.052 * omega / 0.8 - 0.05 * omega, rel=1e-12)
    assert float(s.power_shaft_w) == pytest.approx(0.05 * omega, rel=1e-12)
    assert float(s.efficiency) == pytest.approx(0.05 * omega / (v * i), rel=1e-12)
    assert bool(s.feasible) and str(s.reason) == ""


OFFSET = DCMotor(**{**PLAIN.__dict__, "duty_offset": 0.1})


def test_duty_map() -> None:
    """D = D0 + (1 - D0) Thr / 100 for Thr > 0, and exactly 0 at Thr = 0."""
    thr = np.array([0.0, 1e-9, 10.0, 50.0, 100.0])
    np.testing.assert_array_equal(duty(PLAIN, thr), thr / 100.0)
    np.testing.assert_allclose(
        duty(OFFSET, thr), [0.0, 0.1 + 0.9e-11, 0.19, 0.55, 1.0], rtol=1e-14, atol=1e-18
    )
    assert float(duty(OFFSET, 0.0)) == 0.0
    with pytest.raises(InputError, match="throttle"):
        duty(OFFSET, 100.5)
    with pytest.raises(InputError, match="throttle"):
        duty(OFFSET, math.nan)
    # extrapolated past 100 % (flagged points), on the same line
    assert float(duty(OFFSET, 120.0, extrapolate=True)) == pytest.approx(0.1 + 0.9 * 1.2)


def test_hand_point_with_duty_offset() -> None:
    """OFFSET (D0 = 0.1) at 50 % and 0.05 N m: D = 0.1 + 0.9 * 0.5, U = D V_s - I R_s."""
    d = 0.1 + 0.9 * 0.5  # 0.55
    v = d * 4.0  # 2.2 V ahead of R_s
    i = 0.1 + 1000.0 * (0.05 + 0.002) / (10.0 * 0.8)  # 6.6 A, set by the load torque
    e = v - i * 0.25
    s = operate(OFFSET, 50.0, load_torque_nm=0.05)
    assert float(s.throttle) == 50.0 and float(s.duty) == pytest.approx(d, rel=1e-15)
    assert float(s.current_a) == pytest.approx(i, rel=1e-14)
    assert float(s.voltage_v) == pytest.approx(v - i * 0.05, rel=1e-14)
    assert float(s.omega_rad_s) == pytest.approx(e * 1000.0 / 10.0, rel=1e-12)
    assert float(s.power_electrical_w) == pytest.approx(d * 4.0 * i, rel=1e-14)
    # by speed: I = (D V_s - omega N / Kv) / R_t
    w = 100.0
    s = operate(OFFSET, 50.0, omega_rad_s=w)
    assert float(s.current_a) == pytest.approx((v - w * 10.0 / 1000.0) / 0.25, rel=1e-14)
    # the closed forms use the same duty
    assert float(stall_current(OFFSET, 50.0)) == pytest.approx(v / 0.25, rel=1e-15)
    i_free = 0.1 + 1000.0 * 0.002 / 8.0
    w_free = 1000.0 * (v - i_free * 0.25) / 10.0
    assert float(no_load_speed(OFFSET, 50.0)) == pytest.approx(w_free, rel=1e-14)
    q_stall = (v / 0.25 - 0.1) / 1000.0 * 8.0 - 0.002
    assert float(stall_torque(OFFSET, 50.0)) == pytest.approx(q_stall, rel=1e-14)
    assert float(max_efficiency_current(OFFSET, 50.0)) == pytest.approx(math.sqrt(0.1 * v / 0.25))
    assert float(max_efficiency(OFFSET, 50.0)) == pytest.approx((1 - math.sqrt(0.025 / v)) ** 2)
    line = torque_speed_line(OFFSET, throttle_pct=50.0)
    assert float(line[0]) == pytest.approx(q_stall, rel=1e-14)
    assert float(line[1]) == pytest.approx(100.0 * 0.8 / (1e6 * 0.25), rel=1e-14)
    assert torque_speed_line(OFFSET, duty(OFFSET, 50.0)) == line
    with pytest.raises(InputError, match="exactly one"):
        torque_speed_line(OFFSET, 0.5, throttle_pct=50.0)
    law = operate_on_load_law(OFFSET, 50.0, lambda w: 0.05 + 0 * w)
    assert float(law.current_a) == pytest.approx(i, rel=1e-12)
    assert float(law.duty) == pytest.approx(d, rel=1e-15)


BRUSH = DCMotor(**{**PLAIN.__dict__, "brush_drop_v": 0.1})


def test_hand_point_with_brush_drop() -> None:
    """BRUSH (PLAIN with V_b = 0.1 V) at 50 %: U = I R + V_b + E while current flows."""
    v = 0.5 * 4.0  # D V_s, ahead of R_s
    i = 0.1 + 1000.0 * (0.05 + 0.002) / (10.0 * 0.8)  # 6.6 A, set by the load torque
    e = v - 0.1 - i * 0.25  # 0.25 V
    omega = e * 1000.0 / 10.0  # 25 rad/s
    s = operate(BRUSH, 50.0, load_torque_nm=0.05)
    assert bool(s.feasible) and str(s.reason) == ""
    assert float(s.current_a) == pytest.approx(i, rel=1e-14)
    assert float(s.voltage_v) == pytest.approx(v - i * 0.05, rel=1e-14)
    assert float(s.voltage_v) == pytest.approx(i * 0.2 + 0.1 + e, rel=1e-14)  # at the terminals
    assert float(s.back_emf_v) == pytest.approx(e, rel=1e-12)
    assert float(s.omega_rad_s) == pytest.approx(omega, rel=1e-12)
    assert float(s.loss_brush_w) == pytest.approx(0.1 * i, rel=1e-14)
    assert float(s.loss_copper_w) == pytest.approx(i * i * 0.25, rel=1e-14)
    assert float(s.power_electrical_w) == pytest.approx(v * i, rel=1e-14)
    assert float(s.loss_total_w) == pytest.approx(v * i - 0.05 * omega, rel=1e-12)
    assert float(balance_error(s)) <= 1e-14
    # by speed: I = (D V_s - V_b - omega N / Kv) / R_t
    s = operate(BRUSH, 50.0, omega_rad_s=10.0)
    assert float(s.current_a) == pytest.approx((2.0 - 0.1 - 0.1) / 0.25, rel=1e-14)  # 7.2 A
    assert float(s.torque_nm) == pytest.approx((7.2 - 0.1) / 1000.0 * 8.0 - 0.002, rel=1e-12)
    # closed forms: the drop lowers the voltage that drives the current
    i_stall = (2.0 - 0.1) / 0.25  # 7.6 A
    q_stall = (i_stall - 0.1) / 1000.0 * 8.0 - 0.002  # 0.058 N m
    w_free = 1000.0 * (2.0 - 0.1 - (0.1 + 1000.0 * 0.002 / 8.0) * 0.25) / 10.0  # 181.25 rad/s
    assert float(stall_current(BRUSH, 50.0)) == pytest.approx(i_stall, rel=1e-15)
    assert float(stall_torque(BRUSH, 50.0)) == pytest.approx(q_stall, rel=1e-14)
    assert float(no_load_speed(BRUSH, 50.0)) == pytest.approx(w_free, rel=1e-14)
    stall, slope = torque_speed_line(BRUSH, throttle_pct=50.0)
    assert float(stall) == pytest.approx(q_stall, rel=1e-14)
    assert float(slope) == pytest.approx(100.0 * 0.8 / (1e6 * 0.25), rel=1e-14)
    assert float(stall) / float(slope) == pytest.approx(w_free, rel=1e-12)  # one straight line
    # the stall state: P_elec = copper + brush, nothing else
    s = operate(BRUSH, 50.0, load_torque_nm=2 * q_stall)
    assert not bool(s.feasible) and float(s.omega_rad_s) == 0.0
    assert float(s.current_a) == pytest.approx(i_stall, rel=1e-15)
    assert float(s.torque_nm) == pytest.approx(q_stall, rel=1e-14)
    assert float(s.loss_copper_w) + float(s.loss_brush_w) == pytest.approx(2.0 * i_stall, rel=1e-14)
    # at the terminals (no source stage): U = I R + V_b + E
    t = operate_at_voltage(BRUSH, 2.0, load_torque_nm=0.05)
    assert float(t.omega_rad_s) == pytest.approx((2.0 - 0.1 - i * 0.2) * 100.0, rel=1e-12)
    assert float(t.loss_brush_w) == pytest.approx(0.1 * i, rel=1e-14)
    law = operate_on_load_law(BRUSH, 50.0, lambda w: 0.05 + 0 * w)
    assert float(law.omega_rad_s) == pytest.approx(omega, rel=1e-9)


def test_duty_below_the_brush_drop_cannot_turn() -> None:
    """D V_s <= V_b: no current flows at standstill, and the motor cannot turn at all."""
    m = DCMotor(**{**PLAIN.__dict__, "brush_drop_v": 0.5})  # D V_s = 0.4 V at 10 %
    drag = 0.1 * 8.0 / 1000.0 + 0.002  # I0 N eta / Kv + Q_f = 0.0028 N m
    for thr in (10.0, 12.5):  # below and at D V_s = V_b
        s = operate(m, thr, load_torque_nm=0.0)
        assert not bool(s.feasible) and str(s.reason).startswith("stalled")
        assert float(s.omega_rad_s) == 0.0 and float(s.current_a) == 0.0
        assert float(s.power_electrical_w) == 0.0 and float(s.loss_brush_w) == 0.0
        assert float(stall_current(m, thr)) == 0.0
        assert float(stall_torque(m, thr)) == pytest.approx(-drag, rel=1e-14)
        assert float(torque_speed_line(m, throttle_pct=thr)[0]) == pytest.approx(-drag, rel=1e-14)
        assert float(no_load_speed(m, thr)) < 0.0
        assert float(max_efficiency(m, thr)) == 0.0
        assert float(max_efficiency_current(m, thr)) == 0.0
        assert not bool(operate(m, thr, omega_rad_s=0.0).feasible)  # would need a negative load
        assert not bool(operate_on_load_law(m, thr, lambda w: 0 * w).feasible)
    # just above it the motor turns once D V_s - V_b exceeds I_free R_t (0.35 A * 0.25 Ohm)
    assert float(no_load_speed(m, 15.0)) == pytest.approx(1000.0 * (0.6 - 0.5 - 0.0875) / 10.0)
    assert bool(operate(m, 15.0, load_torque_nm=0.0).feasible)
    # a drag-free motor in the brush's dead band stands with no current: a valid state
    ideal = DCMotor(kv_rad_s_per_v=1000.0, no_load_current_a=0.0, brush_drop_v=0.5)
    for s in (
        operate(ideal, 10.0, load_torque_nm=0.0),
        operate(ideal, 10.0, omega_rad_s=0.0),
    ):
        assert bool(s.feasible), str(s.reason)
        assert float(s.current_a) == 0.0 and float(s.omega_rad_s) == 0.0
        assert float(s.torque_nm) == 0.0 and float(s.power_electrical_w) == 0.0


def test_throttle_zero_is_off_despite_the_offset() -> None:
    """At Thr = 0 the duty is 0: no current, no power, no speed, whatever the offset."""
    for m in (OFFSET, rotation_motor(), flap_motor()):
        s = operate(m, 0.0, load_torque_nm=0.0)
        assert float(s.duty) == 0.0 and float(s.current_a) == 0.0
        assert float(s.power_electrical_w) == 0.0 and float(s.omega_rad_s) == 0.0
        assert float(stall_current(m, 0.0)) == 0.0
        assert float(no_load_speed(m, 0.0)) < 0.0  # cannot turn: the motor is off
        assert math.isnan(float(max_efficiency(m, 0.0)))
    # just above zero the offset applies
    s = operate(OFFSET, 1e-6, load_torque_nm=0.0)
    assert float(s.duty) == pytest.approx(0.1, rel=1e-7) and float(s.current_a) > 0.0


def test_no_load_speed() -> None:
    thr = np.array([20.0, 60.0, 100.0])
    i_free = 0.1 + 1000.0 * 0.002 / 8.0  # 0.35 A
    expected = 1000.0 * (thr / 100.0 * 4.0 - i_free * 0.25) / 10.0
    np.testing.assert_allclose(no_load_speed(PLAIN, thr), expected, rtol=1e-14)
    s = operate(PLAIN, thr, load_torque_nm=0.0)
    np.testing.assert_allclose(s.omega_rad_s, expected, rtol=1e-12)
    np.testing.assert_allclose(s.current_a, i_free, rtol=1e-14)
    # without friction: Kv (V - I0 R_t) / N
    bare = DCMotor(kv_rad_s_per_v=1000.0, resistance_ohm=0.2, no_load_current_a=0.1)
    assert float(no_load_speed(bare, 100.0)) == pytest.approx(1000.0 * (4.2 - 0.1 * 0.25))


def test_stall_torque_and_linear_line() -> None:
    thr = 80.0
    i_stall = 0.8 * 4.0 / 0.25  # 12.8 A
    q_stall = (i_stall - 0.1) / 1000.0 * 8.0 - 0.002
    assert float(stall_current(PLAIN, thr)) == pytest.approx(i_stall)
    assert float(stall_torque(PLAIN, thr)) == pytest.approx(q_stall, rel=1e-14)
    w_free = float(no_load_speed(PLAIN, thr))
    q = np.linspace(0.0, q_stall, 7)
    s = operate(PLAIN, thr, load_torque_nm=q)
    np.testing.assert_allclose(s.omega_rad_s, w_free * (1.0 - q / q_stall), atol=1e-12 * w_free)
    assert np.all(s.feasible)
    assert float(s.omega_rad_s[-1]) == pytest.approx(0.0, abs=1e-9)


def test_stalled_load_is_reported_not_clamped() -> None:
    q_stall = float(stall_torque(PLAIN, 80.0))
    s = operate(PLAIN, 80.0, load_torque_nm=2.0 * q_stall)
    assert not bool(s.feasible)
    assert str(s.reason).startswith("stalled: load torque ")
    assert f"exceeds stall torque {q_stall:.6g} N m" in str(s.reason)
    assert float(s.omega_rad_s) == 0.0  # the stall state, never a negative speed
    assert float(s.current_a) == pytest.approx(0.8 * 4.0 / 0.25)
    assert float(s.torque_nm) == pytest.approx(q_stall)
    assert float(s.power_shaft_w) == 0.0
    assert float(s.power_electrical_w) == pytest.approx(float(s.loss_copper_w), rel=1e-14)
    # a throttle too low to overcome the drag stalls even unloaded
    s0 = operate(PLAIN, 1.0, load_torque_nm=0.0)
    assert not bool(s0.feasible) and float(s0.omega_rad_s) == 0.0
    assert float(s0.torque_nm) < 0.0


def test_max_efficiency_closed_form() -> None:
    """At I* = sqrt(I0 V / R_t) the motor efficiency is (1 - sqrt(I0 R_t / V))^2, and maximal.

    A motor without gear stage (N = 1, eta = 1, Q_f = 0), so the output is the motor shaft;
    V = D V_s and R_t = R + R_s.
    """
    m = DCMotor(
        kv_rad_s_per_v=1000.0,
        resistance_ohm=0.2,
        no_load_current_a=0.1,
        supply_voltage_v=4.0,
        source_resistance_ohm=0.05,
    )
    thr = 75.0
    v, r_t, i0 = 3.0, 0.25, 0.1
    i_star = math.sqrt(i0 * v / r_t)
    eta_star = (1.0 - math.sqrt(i0 * r_t / v)) ** 2
    assert float(max_efficiency_current(m, thr)) == pytest.approx(i_star, rel=1e-14)
    assert float(max_efficiency(m, thr)) == pytest.approx(eta_star, rel=1e-14)
    q_star = (i_star - i0) / 1000.0
    s = operate(m, thr, load_torque_nm=q_star)
    assert float(s.current_a) == pytest.approx(i_star, rel=1e-14)
    assert float(s.efficiency) == pytest.approx(eta_star, rel=1e-12)
    scan = operate(m, thr, load_torque_nm=np.linspace(0.0, float(stall_torque(m, thr)), 2001))
    assert float(np.max(scan.efficiency)) <= eta_star * (1 + 1e-12)
    assert float(np.max(scan.efficiency)) == pytest.approx(eta_star, rel=1e-4)
    assert math.isnan(float(max_efficiency(m, 0.0)))


def test_max_efficiency_with_brush_drop() -> None:
    """With V_b the motor efficiency is eta_m(I) = (1 - I0/I)(1 - (I R_t + V_b)/V).

    With W = V - V_b, eta_m = (I - I0)(W - I R_t) / (V I) = (W - I R_t - I0 W / I + I0 R_t) / V;
    d/dI = (-R_t + I0 W / I^2) / V = 0 at I* = sqrt(I0 W / R_t), where
    eta* = (W + I0 R_t - 2 sqrt(I0 W R_t)) / V = (sqrt(W) - sqrt(I0 R_t))^2 / V.
    Checked here against a numerical maximisation of eta_m(I) and against operate().
    """
    from scipy.optimize import minimize_scalar

    m = DCMotor(
        kv_rad_s_per_v=1000.0,
        resistance_ohm=0.2,
        no_load_current_a=0.1,
        supply_voltage_v=4.0,
        source_resistance_ohm=0.05,
        brush_drop_v=0.3,
    )
    thr = 75.0
    v, v_b, r_t, i0 = 3.0, 0.3, 0.25, 0.1
    w = v - v_b
    i_star = math.sqrt(i0 * w / r_t)  # 1.0392 A
    eta_star = (math.sqrt(w) - math.sqrt(i0 * r_t)) ** 2 / v

    def eta_m(i: float) -> float:
        return (1.0 - i0 / i) * (1.0 - (i * r_t + v_b) / v)

    best = minimize_scalar(
        lambda i: -eta_m(i), bounds=(i0, w / r_t), method="bounded", options={"xatol": 1e-12}
    )
    assert best.x == pytest.approx(i_star, rel=1e-6)
    assert -best.fun == pytest.approx(eta_star, rel=1e-12)
    assert eta_star == pytest.approx((1 - v_b / v) * (1 - math.sqrt(i0 * r_t / w)) ** 2)
    assert float(max_efficiency_current(m, thr)) == pytest.approx(i_star, rel=1e-14)
    assert float(max_efficiency(m, thr)) == pytest.approx(eta_star, rel=1e-14)
    # without the drop the formula would be off: sqrt(I0 V / R_t) = 1.095 A
    assert math.sqrt(i0 * v / r_t) - i_star > 0.05
    s = operate(m, thr, load_torque_nm=(i_star - i0) / 1000.0)
    assert float(s.current_a) == pytest.approx(i_star, rel=1e-14)
    assert float(s.efficiency) == pytest.approx(eta_star, rel=1e-12)
    scan = operate(m, thr, load_torque_nm=np.linspace(0.0, float(stall_torque(m, thr)), 2001))
    assert float(np.max(scan.efficiency)) <= eta_star * (1 + 1e-12)
    assert float(np.max(scan.efficiency)) == pytest.approx(eta_star, rel=1e-4)
    # too small a duty to beat the drop and the drag (W <= I0 R_t): no useful efficiency
    assert float(max_efficiency(m, 8.0)) == 0.0  # V = 0.32 V, W = 0.02 V < 0.025 V


def test_speed_mode_inverts_torque_mode() -> None:
    thr = np.array([30.0, 70.0, 100.0])
    q = np.array([0.01, 0.05, 0.1])
    a = operate(PLAIN, thr, load_torque_nm=q)
    b = operate(PLAIN, thr, omega_rad_s=a.omega_rad_s)
    np.testing.assert_allclose(b.torque_nm, q, rtol=1e-10)
    np.testing.assert_allclose(b.current_a, a.current_a, rtol=1e-12)
    np.testing.assert_allclose(b.power_electrical_w, a.power_electrical_w, rtol=1e-12)
    assert np.all(b.feasible)


def test_no_regeneration() -> None:
    s = operate(PLAIN, 50.0, load_torque_nm=-0.01)
    assert not bool(s.feasible) and "no regeneration" in str(s.reason)
    assert math.isnan(float(s.current_a)) and math.isnan(float(s.power_electrical_w))
    w_free = float(no_load_speed(PLAIN, 50.0))
    s = operate(PLAIN, 50.0, omega_rad_s=1.1 * w_free)
    assert not bool(s.feasible) and str(s.reason).startswith("overspeed")
    assert math.isnan(float(s.torque_nm))
    s = operate(PLAIN, 50.0, omega_rad_s=-1.0)
    assert not bool(s.feasible) and "negative speed" in str(s.reason)
    s = operate(PLAIN, 50.0, omega_rad_s=w_free)  # exactly free-running: fine
    assert bool(s.feasible) and float(s.torque_nm) == pytest.approx(0.0, abs=1e-15)


def test_vectorised_shapes() -> None:
    thr = np.array([[20.0], [60.0], [100.0]])
    q = np.array([[0.0, 0.01, 0.1, 10.0]])
    s = operate(PLAIN, thr, load_torque_nm=q)
    for name in ("current_a", "omega_rad_s", "efficiency", "loss_gear_w", "feasible", "reason"):
        assert np.shape(getattr(s, name)) == (3, 4), name
    assert not np.any(s.feasible[:, 3])
    one = operate(PLAIN, 50.0, load_torque_nm=0.01)
    assert np.shape(one.current_a) == () and np.shape(one.reason) == ()
    # elementwise equals one at a time
    for i in range(3):
        for j in range(4):
            e = operate(PLAIN, float(thr[i, 0]), load_torque_nm=float(q[0, j]))
            assert float(s.current_a[i, j]) == float(e.current_a)
            assert str(s.reason[i, j]) == str(e.reason)


def test_operate_at_voltage() -> None:
    """Terminal drive = the full chain with R_s = 0 and D V_s = U."""
    s = operate_at_voltage(PLAIN, 2.0, load_torque_nm=0.05, throttle_pct=42.0)
    ref = operate(
        DCMotor(**{**PLAIN.__dict__, "source_resistance_ohm": 0.0, "supply_voltage_v": 4.0}),
        50.0,
        load_torque_nm=0.05,
    )
    assert float(s.current_a) == pytest.approx(float(ref.current_a), rel=1e-14)
    assert float(s.omega_rad_s) == pytest.approx(float(ref.omega_rad_s), rel=1e-12)
    assert float(s.voltage_v) == 2.0 and float(s.loss_source_w) == 0.0
    assert math.isnan(float(s.duty))  # no source stage, no duty
    assert float(s.power_electrical_w) == pytest.approx(2.0 * float(s.current_a), rel=1e-14)
    assert float(s.throttle) == 42.0


def test_state_as_dict_is_json() -> None:
    s = operate(PLAIN, [50.0, 50.0], load_torque_nm=[0.01, -1.0])
    d = state_as_dict(s)
    assert tuple(d) == JSON_KEYS
    assert d["feasible"] == [True, False] and d["current_a"][1] is None
    assert d["throttle"] == [50.0, 50.0] and d["duty"] == [0.5, 0.5]
    json.dumps(d, allow_nan=False)
    one = state_as_dict(operate(PLAIN, 50.0, load_torque_nm=0.01))
    assert isinstance(one["current_a"], float) and one["reason"] == ""


# --------------------------------------------------------------------------- energy balance


def zero_or(lo: float, hi: float) -> st.SearchStrategy[float]:
    """0, or a value in [lo, hi]: no subnormal magnitudes, where relative error is undefined."""
    return st.one_of(st.just(0.0), st.floats(lo, hi))


motors = st.builds(
    DCMotor,
    kv_rad_s_per_v=st.floats(100.0, 5000.0),
    resistance_ohm=st.floats(0.01, 3.0),
    no_load_current_a=zero_or(1e-4, 1.0),
    supply_voltage_v=st.floats(1.0, 25.0),
    source_resistance_ohm=zero_or(1e-4, 1.0),
    gear_ratio=st.floats(1.0, 60.0),
    gear_efficiency=st.floats(0.3, 1.0),
    friction_torque_nm=zero_or(1e-7, 0.05),
    duty_offset=zero_or(1e-4, 0.95),
    brush_drop_v=zero_or(1e-4, 2.0),
)
throttles = zero_or(0.01, 100.0)


@settings(max_examples=300, deadline=None)
@given(motors, throttles, zero_or(1e-9, 1.3))
def test_energy_balance_torque(m: DCMotor, thr: float, frac: float) -> None:
    q_stall = float(stall_torque(m, thr))
    q = frac * q_stall if q_stall > 0 else frac * 0.01
    s = operate(m, thr, load_torque_nm=q)
    assert float(s.omega_rad_s) >= 0.0
    assert float(balance_error(s)) <= 1e-12  # feasible and stall states alike
    assert float(s.loss_brush_w) == pytest.approx(m.brush_drop_v * float(s.current_a), rel=1e-15)
    if bool(s.feasible):
        assert float(s.loss_copper_w) >= 0 and float(s.loss_no_load_w) >= 0
        assert float(s.loss_gear_w) >= 0 and 0 <= float(s.efficiency) <= 1
        assert float(s.loss_brush_w) >= 0 and float(s.current_a) >= 0


@settings(max_examples=300, deadline=None)
@given(motors, throttles, zero_or(1e-9, 1.0))
def test_energy_balance_speed(m: DCMotor, thr: float, frac: float) -> None:
    w_free = float(no_load_speed(m, thr))
    assume(w_free > 0)
    s = operate(m, thr, omega_rad_s=frac * w_free)
    assume(bool(s.feasible))
    assert float(balance_error(s)) <= 1e-12


@settings(max_examples=100, deadline=None)
@given(motors, st.floats(1.0, 100.0), zero_or(1e-9, 1e-4), zero_or(1e-7, 0.05))
def test_energy_balance_load_law(m: DCMotor, thr: float, c: float, q_c: float) -> None:
    s = operate_on_load_law(m, thr, lambda w: q_c + c * w**2)
    assert float(balance_error(s)) <= 1e-12
    if bool(s.feasible):
        w = float(s.omega_rad_s)
        scale = abs(float(stall_torque(m, thr)))  # Q from omega: a difference of O(Q_stall) terms
        assert float(s.torque_nm) == pytest.approx(q_c + c * w * w, rel=1e-9, abs=1e-13 * scale)


# --------------------------------------------------------------------------- load law


def test_load_law_quadratic_closed_form() -> None:
    """Q = c omega^2 on the line Q_s (1 - omega / omega_f): a quadratic in omega."""
    thr = np.array([30.0, 60.0, 100.0])
    c = 2e-6
    s = operate_on_load_law(PLAIN, thr, lambda w: c * w**2)
    w_f, q_s = no_load_speed(PLAIN, thr), stall_torque(PLAIN, thr)
    a = c * w_f / q_s  # a w^2 + w - w_f = 0
    w = (-1.0 + np.sqrt(1.0 + 4.0 * a * w_f)) / (2.0 * a)
    np.testing.assert_allclose(s.omega_rad_s, w, rtol=1e-12)
    np.testing.assert_allclose(s.torque_nm, c * w**2, rtol=1e-10)
    assert np.all(s.feasible)


def test_load_law_stall_and_overspeed() -> None:
    q_stall = float(stall_torque(PLAIN, 50.0))
    s = operate_on_load_law(PLAIN, 50.0, lambda w: np.full_like(w, 2 * q_stall))
    assert not bool(s.feasible) and str(s.reason).startswith("stalled")
    assert float(s.omega_rad_s) == 0.0
    s = operate_on_load_law(PLAIN, 50.0, lambda w: -1e-3 + 0 * w)
    assert not bool(s.feasible) and str(s.reason).startswith("overspeed")
    s = operate_on_load_law(PLAIN, 50.0, lambda w: 0 * w)  # no load: the free speed
    assert float(s.omega_rad_s) == pytest.approx(float(no_load_speed(PLAIN, 50.0)))
    s = operate_on_load_law(PLAIN, 50.0, lambda w: q_stall + 0 * w)  # exactly the stall torque
    assert bool(s.feasible) and float(s.omega_rad_s) == 0.0


# --------------------------------------------------------------------------- load sharing


def test_two_motors_share_one_load() -> None:
    """Two motors on one shaft, each carrying Q, against one motor carrying 2Q.

    Per motor I = I_f + k Q with k = Kv / (N eta), I_f = I0 + k Q_f: the pair draws
    2 (I_f + k Q), the single motor I_f + 2 k Q; copper 2 R_t (I_f + k Q)^2 against
    R_t (I_f + 2 k Q)^2 (half when I_f = 0); speeds omega_f (1 - Q/Q_s) and omega_f (1 - 2Q/Q_s).
    """
    thr, q = 90.0, 0.04
    k, i_f, r_t = 1000.0 / 8.0, 0.1 + 1000.0 * 0.002 / 8.0, 0.25
    one = operate(PLAIN, thr, load_torque_nm=2 * q)
    each = operate(PLAIN, thr, load_torque_nm=q)
    assert bool(one.feasible) and bool(each.feasible)
    assert float(one.current_a) == pytest.approx(i_f + 2 * k * q, rel=1e-14)
    assert 2 * float(each.current_a) == pytest.approx(2 * (i_f + k * q), rel=1e-14)
    assert 2 * float(each.loss_copper_w) == pytest.approx(2 * r_t * (i_f + k * q) ** 2)
    assert float(one.loss_copper_w) == pytest.approx(r_t * (i_f + 2 * k * q) ** 2)
    w_f, q_s = float(no_load_speed(PLAIN, thr)), float(stall_torque(PLAIN, thr))
    assert float(each.omega_rad_s) == pytest.approx(w_f * (1 - q / q_s), rel=1e-12)
    assert float(one.omega_rad_s) == pytest.approx(w_f * (1 - 2 * q / q_s), rel=1e-12)
    # without drag (I0 = Q_f = 0) the pair's copper loss is exactly half the single motor's
    ideal = DCMotor(kv_rad_s_per_v=1000.0, resistance_ohm=0.2, no_load_current_a=0.0)
    a = operate(ideal, thr, load_torque_nm=2 * q / 10)
    b = operate(ideal, thr, load_torque_nm=q / 10)
    assert bool(a.feasible) and bool(b.feasible)
    assert 2 * float(b.loss_copper_w) == pytest.approx(0.5 * float(a.loss_copper_w), rel=1e-14)
    # on a load law Q(omega) = c omega^2, each of the pair carries half of it
    c = 1e-5
    pair = operate_on_load_law(PLAIN, thr, lambda w: 0.5 * c * w**2)
    aa = c * w_f / (2 * q_s)
    w = (-1.0 + math.sqrt(1.0 + 4.0 * aa * w_f)) / (2.0 * aa)
    assert float(pair.omega_rad_s) == pytest.approx(w, rel=1e-12)
    single = operate_on_load_law(PLAIN, thr, lambda w: c * w**2)
    assert float(single.omega_rad_s) < float(pair.omega_rad_s)


# --------------------------------------------------------------------------- the paper's bench
# (the fits to it: tests/test_calibrate_paper_bench.py)


def test_flap_terminal_current_by_hand() -> None:
    """Thr = 50 %: U = 0.02817 * 50 + 0.1742 = 1.5827 V, f = 10 Hz, omega_m / Kv =
    2 pi 8 10 / (500 pi) = 0.32 V, so I = (U - omega_m / Kv - V_b) / R = 1.2174 / 0.2471."""
    u = A_U * 50 + B_U
    i = (1.5827 - 0.32 - 0.0453) / 0.2471  # 4.92675 A
    assert u == pytest.approx(1.5827, rel=1e-14) and i == pytest.approx(4.92675, abs=1e-5)
    assert i / (A_I * 50 + B_I) - 1 == pytest.approx(-9.1e-5, abs=1e-6)  # Eq 17: 4.9272 A
    s = operate_at_voltage(flap_motor(), u, omega_rad_s=2 * math.pi * 10.0)
    assert float(s.current_a) == pytest.approx(i, rel=1e-13)
    assert float(s.loss_brush_w) == pytest.approx(0.0453 * i, rel=1e-13)
    # motor1 with the former R = 0.25 Ohm: (1.5827 - 0.32) / 0.25 = 5.0508 A, +2.5 %
    bare = DCMotor(gear_ratio=8.0, gear_efficiency=0.9, friction_torque_nm=1.67e-3)
    old = operate_at_voltage(bare, u, omega_rad_s=2 * math.pi * 10.0)
    assert float(old.current_a) == pytest.approx(5.0508, rel=1e-12)


#: per-throttle deviations in docs/motor.md ("Per throttle"), model/bench - 1 [%]
DOC_THR = np.array([10.0, 25.0, 50.0, 75.0, 100.0])
DOC_ROT_SUPPLY_U = [-0.13, -0.15, -0.16, -0.17, -0.17]
DOC_FLAP_TERMINAL_I = [-0.009, -0.009, -0.009, -0.009, -0.009]
DOC_FLAP_SUPPLY_I = [-0.107, -0.122, -0.128, -0.131, -0.132]
DOC_FLAP_SUPPLY_U = [-0.075, -0.086, -0.092, -0.094, -0.095]


def test_bench_supply_by_hand() -> None:
    """The supply chain at the docs' throttles, worked by hand from the equations.

    Rotation: I = I0 + Kv (M + Q_f) / (N eta), U = D V_s - I R_s,
    omega = Kv (D V_s - V_b - I (R + R_s)) / N. Flap: the crank at 2 pi f,
    I = (D V_s - V_b - 2 pi f N / Kv) / (R + R_s), U = D V_s - I R_s.
    D = D0 + (1 - D0) Thr / 100.
    """
    thr = DOC_THR
    d = D0_FIT + (1 - D0_FIT) * thr / 100
    i_bench, u_bench = A_I * thr + B_I, A_U * thr + B_U
    r_t = R_FIT + RS_FIT
    i_rot = 0.15 + KV * (A_M * thr + B_M + 5.92e-3) / (28 * 0.91)
    u_rot = d * V_S - i_rot * RS_FIT
    s = operate(rotation_motor(), thr, load_torque_nm=A_M * thr + B_M)
    np.testing.assert_allclose(s.current_a, i_rot, rtol=1e-13)
    np.testing.assert_allclose(s.voltage_v, u_rot, rtol=1e-13)
    np.testing.assert_allclose(s.duty, d, rtol=1e-15)
    w_rot = KV * (d * V_S - VB_FIT - i_rot * r_t) / 28
    np.testing.assert_allclose(s.omega_rad_s, w_rot, rtol=1e-12)
    assert w_rot[0] == pytest.approx(3.55, abs=0.01) and w_rot[-1] == pytest.approx(35.54, abs=0.01)
    np.testing.assert_allclose(100 * (u_rot / u_bench - 1), DOC_ROT_SUPPLY_U, atol=0.006)
    w = 2 * math.pi * A_F * thr
    i_term = (u_bench - w * 8 / KV - VB_FIT) / R_FIT
    np.testing.assert_allclose(100 * (i_term / i_bench - 1), DOC_FLAP_TERMINAL_I, atol=6e-4)
    i_flap = (d * V_S - VB_FIT - w * 8 / KV) / r_t
    u_flap = d * V_S - i_flap * RS_FIT
    f = operate(flap_motor(), thr, omega_rad_s=w)
    np.testing.assert_allclose(f.current_a, i_flap, rtol=1e-13)
    np.testing.assert_allclose(f.voltage_v, u_flap, rtol=1e-13)
    np.testing.assert_allclose(f.loss_brush_w, VB_FIT * i_flap, rtol=1e-13)
    np.testing.assert_allclose(100 * (i_flap / i_bench - 1), DOC_FLAP_SUPPLY_I, atol=6e-4)
    np.testing.assert_allclose(100 * (u_flap / u_bench - 1), DOC_FLAP_SUPPLY_U, atol=6e-4)


def test_cli_motor_reports_the_duty() -> None:
    """``hfwr motor --json``: ``throttle`` stays in %, ``duty`` is the duty used."""
    runner = CliRunner()
    result = runner.invoke(app, ["motor", "--throttle", "50", "--load-torque", "0.01", "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert set(JSON_KEYS) == set(doc)
    d = D0_FIT + (1 - D0_FIT) * 0.5
    i = 0.15 + KV * (0.01 + 5.92e-3) / (28 * 0.91)
    assert doc["throttle"] == 50.0 and doc["duty"] == pytest.approx(d, rel=1e-15)
    assert doc["current_a"] == pytest.approx(i, rel=1e-12)
    assert doc["voltage_v"] == pytest.approx(d * V_S - i * RS_FIT, rel=1e-12)
    assert doc["power_electrical_w"] == pytest.approx(d * V_S * i, rel=1e-12)
    assert doc["loss_brush_w"] == pytest.approx(VB_FIT * i, rel=1e-12)
    off = runner.invoke(app, ["motor", "--throttle", "0", "--load-torque", "0", "--json"])
    assert off.exit_code == 0, off.stderr
    doc = json.loads(off.stdout)
    assert doc["duty"] == 0.0 and doc["current_a"] == 0.0 and doc["power_electrical_w"] == 0.0


def test_bench_current_and_torque_lines() -> None:
    """Eq 17's I and Eq 18's M from the rotation preset: each within 3 % over 10-100 %."""
    thr = np.linspace(10, 100, 91)
    u, m_bench, i_bench = A_U * thr + B_U, A_M * thr + B_M, A_I * thr + B_I
    s = operate_at_voltage(rotation_motor(), u, load_torque_nm=m_bench)
    assert np.max(np.abs(s.current_a / i_bench - 1)) < 0.03
    back = operate_at_voltage(rotation_motor(), u, omega_rad_s=s.omega_rad_s)
    assert np.max(np.abs(back.torque_nm / m_bench - 1)) < 1e-9
