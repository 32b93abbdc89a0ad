"""Coupling of the DC motor model (hfwr.physics.motor) to the rotor: rotation_drive, evaluate_points
under readings.motor_model = "dc", the gain decomposition, and the ``motor`` / ``efficiency``
commands.

Expected numbers are computed here by hand from the equations (docs/motor.md, Eqs 17-18):

    DC:  T(Omega) = N eta (((D V_s - V_b) / (R + R_s) - I0) / Kv) - Q_f
                    -  N^2 eta Omega / (Kv^2 (R + R_s))
         Kv [rad/s/V] = kv_rpm_per_v * pi / 30, D = D0 + (1 - D0) Thr / 100 (D = 0 at Thr = 0),
         V_b the brush contact drop (U = I R + V_b + omega_m / Kv while current flows)
    fit: M = 0.00143 Thr + 0.000108 (Eq 18), cap eta P(Thr), P = (a_I Thr + b_I)(a_U Thr + b_U)
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

from hfwr.analysis import decompose_gain, efficiency, shared_rotor
from hfwr.cli import app
from hfwr.config import Config, default_config
from hfwr.equilibrium import Drive, solve_equilibrium
from hfwr.physics.motor import motors_from_config, operate
from hfwr.point import G0, PointBatch, evaluate_points, flap_from_load, rotation_drive
from hfwr.readings import Model, build_model

# Eq 17 / Eq 18, typed in from the paper
A_I, B_I = 0.08811, 0.5217
A_U, B_U = 0.02817, 0.1742
A_M, B_M = 0.00143, 0.000108

CFG_FIT = default_config()
CFG_DC = CFG_FIT.with_updates({"readings.motor_model": "dc"})
THROTTLES = np.array([0.0, 5.0, 10.0, 37.5, 60.0, 85.0, 100.0])

# a [motor] section far from the presets, so the test sees what rotation_drive reads
CUSTOM_MOTOR = {
    "motor.kv_rpm_per_v": 12000.0,
    "motor.resistance_ohm": 0.3,
    "motor.no_load_current_a": 0.2,
    "motor.supply_voltage_v": 3.7,
    "motor.source_resistance_ohm": 0.1,
    "motor.rotation_gear_ratio": 20.0,
    "motor.rotation_gear_efficiency": 0.8,
    "motor.rotation_friction_torque_nm": 2e-3,
    "motor.brush_drop_v": 0.1,
}
# the [motor] defaults, typed in (docs/motor.md, Parameters): R = 0.2471 ohm, V_b = 0.0453 V,
# R_s = 0.13 ohm, so R_t = 0.3771 ohm
R_T, V_B = 0.2471 + 0.13, 0.0453


def eq17_power(thr: np.ndarray | float) -> np.ndarray:
    """One motor's Eq 17 electrical power [W]."""
    t = np.asarray(thr, float)
    return (A_I * t + B_I) * (A_U * t + B_U)


def duty_by_hand(cfg: Config, thr: np.ndarray | float) -> np.ndarray:
    """PWM duty D = D0 + (1 - D0) Thr / 100, 0 at Thr = 0 (docs/motor.md, source stage)."""
    t = np.asarray(thr, float)
    d0 = cfg.motor.duty_offset
    return np.where(t > 0, d0 + (1.0 - d0) * t / 100.0, 0.0)


def dc_line_by_hand(cfg: Config, thr: np.ndarray) -> tuple[np.ndarray, float]:
    """(torque at rest [N m], slope [N m s/rad]) of one DC rotation motor, by hand."""
    p = cfg.motor
    kv = p.kv_rpm_per_v * math.pi / 30.0
    r_t = p.resistance_ohm + p.source_resistance_ohm
    n, eta = p.rotation_gear_ratio, p.rotation_gear_efficiency
    d = duty_by_hand(cfg, thr)
    stall = n * eta * (((d * p.supply_voltage_v - p.brush_drop_v) / r_t - p.no_load_current_a) / kv)
    stall = stall - p.rotation_friction_torque_nm
    # the motor off, or too weak to beat its own drag and friction: no torque
    stall = np.where(thr > 0, np.maximum(stall, 0.0), 0.0)
    return stall, n**2 * eta / (kv**2 * r_t)


def dc_current_by_hand(cfg: Config, thr: float, omega: float) -> float:
    """Motor current [A] at an output speed: I = (D V_s - V_b - Omega N / Kv) / (R + R_s)."""
    p = cfg.motor
    kv = p.kv_rpm_per_v * math.pi / 30.0
    r_t = p.resistance_ohm + p.source_resistance_ohm
    d = float(duty_by_hand(cfg, thr))
    return (d * p.supply_voltage_v - p.brush_drop_v - omega * p.rotation_gear_ratio / kv) / r_t


def throttle_for_half_power(p_total: np.ndarray) -> np.ndarray:
    """Throttle t with (a_I t + b_I)(a_U t + b_U) = P / 2 (the larger root)."""
    a = A_I * A_U
    b = A_I * B_U + A_U * B_I
    c = B_I * B_U - np.asarray(p_total, float) / 2.0
    return (-b + np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


@pytest.fixture(scope="module")
def model_fit() -> Model:
    return build_model(CFG_FIT)


@pytest.fixture(scope="module")
def model_dc() -> Model:
    return build_model(CFG_DC)


# --------------------------------------------------------------------------- 1. rotation_drive


@pytest.mark.parametrize("updates", [{}, CUSTOM_MOTOR], ids=["default", "custom"])
def test_rotation_drive_dc_closed_form(updates: dict[str, float]) -> None:
    cfg = CFG_DC.with_updates(updates)
    stall, slope = dc_line_by_hand(cfg, THROTTLES)
    assert np.all(stall[THROTTLES >= 10.0] > 0)  # the hand line is not trivially zero
    torque, limit, got_slope = rotation_drive(cfg, THROTTLES)
    np.testing.assert_allclose(torque, stall, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(got_slope, slope, rtol=1e-12)
    assert np.all(np.isinf(limit))  # no separate cap: the DC model conserves energy
    # two motors on one gear: exactly twice the torque and the slope
    t2, l2, s2 = rotation_drive(cfg, THROTTLES, n_motors=2)
    np.testing.assert_allclose(t2, 2.0 * stall, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(s2, 2.0 * slope, rtol=1e-12)
    np.testing.assert_array_equal(t2, 2.0 * torque)
    np.testing.assert_array_equal(s2, 2.0 * got_slope)
    assert np.all(np.isinf(l2))
    # throttle 0: motor off, no torque (one or two motors)
    assert torque[0] == 0.0 and t2[0] == 0.0


def test_rotation_drive_dc_default_numbers() -> None:
    # 60 %: D = 0.0576 + 0.9424 * 0.6 = 0.62304; (D V_s - V_b) / R_t = (2.616768 - 0.0453)
    # / 0.3771 = 6.81906 A; N eta / Kv = 25.48 / 1570.796 N m/A
    kv = 15000.0 * math.pi / 30.0
    stall = 28.0 * 0.91 * ((0.62304 * 4.2 - 0.0453) / 0.3771 - 0.15) / kv - 5.92e-3
    slope = 28.0**2 * 0.91 / (kv**2 * 0.3771)
    torque, _, got_slope = rotation_drive(CFG_DC, [60.0])
    assert torque[0] == pytest.approx(stall, rel=1e-12)
    assert torque[0] == pytest.approx(0.102259, rel=1e-5)
    assert got_slope[0] == pytest.approx(slope, rel=1e-12)
    assert got_slope[0] == pytest.approx(0.00076675, rel=1e-4)


@pytest.mark.parametrize("eta", [1.0, 0.8])
def test_rotation_drive_fit_is_eq18_with_eq17_cap(eta: float) -> None:
    cfg = CFG_FIT.with_updates({"motors.efficiency": eta})
    on = THROTTLES > 0
    for n in (1, 2):
        torque, limit, slope = rotation_drive(cfg, THROTTLES, n_motors=n)
        expected = np.where(on, n * (A_M * THROTTLES + B_M), 0.0)
        np.testing.assert_allclose(torque, expected, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(limit, n * eta * eq17_power(THROTTLES), rtol=1e-12)
        np.testing.assert_array_equal(slope, 0.0)
        assert torque[0] == 0.0


# --------------------------------------------------------------------------- 2. DC operating point


@pytest.fixture(scope="module")
def dc_point(model_dc: Model) -> PointBatch:
    return evaluate_points(model_dc, 15.0, 0.3, CFG_DC.cycle.mu_fixed)


def test_dc_point_torque_balance_in_dc_terms(dc_point: PointBatch) -> None:
    b = dc_point
    eq = b.equilibrium
    assert b.feasible[0], b.reason[0]
    assert eq.closure[0] == "dc"
    assert eq.converged[0]
    thr = float(b.split.throttle_rot[0])
    omega = float(eq.omega[0])
    assert 0.0 < thr < 100.0 and omega > 0.0
    rot = motors_from_config(CFG_DC.motor)["rotation"]
    st = operate(rot, thr, omega_rad_s=omega)
    assert bool(st.feasible)
    q_load = float(eq.loads.torque_nm[0]) + CFG_DC.motors.friction_torque_nm
    assert q_load > 0.0
    # the motor's output torque at the solved speed balances aero + bearing friction
    assert float(st.torque_nm) == pytest.approx(q_load, rel=1e-9, abs=1e-10)
    # and equals the line rotation_drive handed the solver, T0 - slope * Omega, by hand
    stall, slope = dc_line_by_hand(CFG_DC, np.array([thr]))
    assert float(st.torque_nm) == pytest.approx(stall[0] - slope * omega, rel=1e-10)
    # the batch carries that very state
    assert float(b.rotation_motor.torque_nm[0]) == pytest.approx(float(st.torque_nm), rel=1e-15)


def test_dc_point_energy(dc_point: PointBatch) -> None:
    b = dc_point
    thr = float(b.split.throttle_rot[0])
    omega = float(b.equilibrium.omega[0])
    rot = motors_from_config(CFG_DC.motor)["rotation"]
    st = operate(rot, thr, omega_rad_s=omega)
    # electrical power by hand: P = D V_s I, I = (D V_s - Omega N / Kv) / R_t
    i = dc_current_by_hand(CFG_DC, thr, omega)
    p_el = float(duty_by_hand(CFG_DC, thr)) * CFG_DC.motor.supply_voltage_v * i
    assert float(st.current_a) == pytest.approx(i, rel=1e-12)
    assert float(b.power_rot_electrical_w[0]) == pytest.approx(p_el, rel=1e-12)
    assert float(b.power_rot_electrical_w[0]) == pytest.approx(float(st.power_electrical_w))
    # not the Eq 17 power at that throttle: the DC model's own draw
    assert abs(p_el - float(eq17_power(thr))) > 0.5
    # energy: the shaft power at the rotor cannot exceed the electrical power
    shaft = omega * (float(b.equilibrium.loads.torque_nm[0]) + CFG_DC.motors.friction_torque_nm)
    assert float(b.power_rot_aero_w[0]) == pytest.approx(shaft, rel=1e-12)
    assert 0.0 < shaft <= p_el
    assert float(st.power_shaft_w) == pytest.approx(shaft, rel=1e-9)
    # the DC losses add up
    parts = (
        float(st.power_shaft_w)
        + float(st.loss_copper_w)
        + float(st.loss_brush_w)
        + float(st.loss_no_load_w)
        + float(st.loss_gear_w)
    )
    assert parts == pytest.approx(float(st.power_electrical_w), rel=1e-9)
    assert float(st.loss_copper_w) == pytest.approx(i * i * R_T, rel=1e-12)
    assert float(st.loss_brush_w) == pytest.approx(V_B * i, rel=1e-12)


# --------------------------------------------------------------------------- 3. ratio 1


def test_ratio_one_is_passive_under_dc(model_fit: Model) -> None:
    # the rotation motor is off at ratio 1, so its model must not matter: hold the flapping
    # frequency at Eq 18 in both (under "dc" it would otherwise follow the flap motor's load)
    cfg = CFG_DC.with_updates({"readings.flap_frequency": "fit"})
    model_dc = build_model(cfg)
    mu = CFG_DC.cycle.mu_fixed
    bd = evaluate_points(model_dc, [10.0, 15.0], [1.0, 1.0], mu)
    bf = evaluate_points(model_fit, [10.0, 15.0], [1.0, 1.0], mu)
    np.testing.assert_array_equal(bd.split.throttle_rot, 0.0)
    assert list(bd.equilibrium.closure) == ["passive", "passive"]
    assert list(bf.equilibrium.closure) == ["passive", "passive"]
    np.testing.assert_array_equal(bd.power_rot_electrical_w, 0.0)
    assert np.all(bd.feasible)
    assert np.all(bd.equilibrium.omega > 0.0)  # flapping spins the rotor
    np.testing.assert_allclose(bd.equilibrium.omega, bf.equilibrium.omega, rtol=1e-12)
    np.testing.assert_allclose(bd.lift_g, bf.lift_g, rtol=1e-12)


# --------------------------------------------------------------------------- 4. infeasible throttle


def test_infeasible_throttle_under_dc(model_dc: Model) -> None:
    mu = CFG_DC.cycle.mu_fixed
    b = evaluate_points(model_dc, [30.0, 15.0], [0.0, 0.3], mu)  # no raise
    assert b.split.throttle_rot[0] == pytest.approx(103.72, abs=0.01)
    assert not b.feasible[0]
    assert "rotation throttle" in b.reason[0] and "103.7" in b.reason[0]
    assert b.feasible[1]  # the neighbour in the batch is untouched
    assert np.all(np.isfinite(b.power_rot_electrical_w))
    # past the range the point keeps its Eq 17 power (point.py)
    assert b.power_rot_electrical_w[0] == pytest.approx(
        float(eq17_power(b.split.throttle_rot[0])), rel=1e-12
    )


def test_dc_closure_points_have_a_valid_motor_state(model_dc: Model) -> None:
    b = evaluate_points(model_dc, 15.0, 0.95, CFG_DC.cycle.mu_fixed)
    assert b.split.throttle_rot[0] > 0.0
    if b.feasible[0] and b.equilibrium.closure[0] == "dc":
        assert bool(b.rotation_motor.feasible[0]), b.rotation_motor.reason[0]
        assert b.power_rot_electrical_w[0] > 0.0


# --------------------------------------------------------------------------- 5. decomposition

LIFTS = [30.0]
RATIOS = [0.0, 0.1, 0.5]
#: per motor model: (config, model, efficiency solution, decompose_gain rows)
Decomposed = dict[str, tuple[Config, Model, Any, list[dict[str, Any]]]]


@pytest.fixture(scope="module")
def decomposed(model_fit: Model, model_dc: Model) -> Decomposed:
    out: Decomposed = {}
    for name, cfg, model in (("fit", CFG_FIT, model_fit), ("dc", CFG_DC, model_dc)):
        eff = efficiency(cfg, LIFTS, RATIOS, model=model)
        out[name] = (cfg, model, eff, decompose_gain(cfg, model=model, eff=eff))
    return out


@pytest.mark.parametrize("name", ["fit", "dc"])
def test_decompose_gain_identities(decomposed: Decomposed, name: str) -> None:
    _, model, eff, dec = decomposed[name]
    assert len(dec) == len(eff.targets) == len(LIFTS)
    for d, t in zip(dec, eff.targets, strict=True):
        assert d["lift_g"] == t["lift_g"]
        assert d["ratio_opt"] == t["ratio_opt"] is not None
        for key in ("gain_total", "gain_load_sharing", "gain_flapping"):
            assert d[key] is not None and d[key] > 0.0
        assert d["gain_total"] == pytest.approx(
            d["gain_load_sharing"] * d["gain_flapping"], rel=1e-12
        )
        assert d["gain_total"] == pytest.approx(t["efficiency_ratio_vs_rotor"], rel=1e-12)
        pts = {p["ratio"]: p for p in t["points"]}
        assert d["power_rotor_w"] == pts[0.0]["power_electrical_w"]
        assert d["power_opt_w"] == pts[t["ratio_opt"]]["power_electrical_w"]
        assert d["gain_total"] == pytest.approx(d["power_rotor_w"] / d["power_opt_w"], rel=1e-12)
        assert d["gain_load_sharing"] == pytest.approx(
            d["power_rotor_w"] / d["power_shared_rotor_w"], rel=1e-12
        )
        assert d["share_of_log_gain_load_sharing"] == pytest.approx(
            math.log(d["gain_load_sharing"]) / math.log(d["gain_total"]), rel=1e-12
        )
        # power_shared_rotor_w: the draw at the P_total where shared_rotor lifts the target
        target = d["lift_g"]

        def lift_gap(p: float, target: float = target) -> float:
            return float(shared_rotor(model, p)[0][0]) - target

        p_total = brentq(
            lift_gap,
            0.2,
            2.0 * float(eq17_power(100.0)),
            xtol=1e-12,
        )
        lift, feasible, draw = shared_rotor(model, p_total)
        assert feasible[0]
        assert float(lift[0]) == pytest.approx(target, rel=1e-9)
        assert d["power_shared_rotor_w"] == pytest.approx(float(draw[0]), rel=1e-6)
        if name == "fit":
            assert float(draw[0]) == pytest.approx(p_total, rel=1e-15)
            lift_at, _, _ = shared_rotor(model, d["power_shared_rotor_w"])
            assert float(lift_at[0]) == pytest.approx(target, abs=1e-5)
        else:
            # the DC draw of two motors, not the Eq 17 axis
            assert abs(float(draw[0]) - p_total) > 0.1


def test_decompose_power_electrical_under_dc(decomposed: Decomposed) -> None:
    cfg, model, eff, _ = decomposed["dc"]
    ds = eff.dataset
    for t in eff.targets:
        for p in t["points"]:
            b = evaluate_points(model, p["power_w"], p["ratio"], cfg.cycle.mu_fixed)
            thr_f = float(b.split.throttle_flap[0])
            thr_r = float(b.split.throttle_rot[0])
            i = dc_current_by_hand(cfg, thr_r, float(b.equilibrium.omega[0]))
            mp = cfg.motor
            if flap_from_load(cfg):
                # the flap motor is the DC model too, turning the crank at 2 pi f
                r_t = mp.resistance_ohm + mp.source_resistance_ohm
                kv = mp.kv_rpm_per_v * np.pi / 30.0
                w_m = mp.flap_gear_ratio * 2.0 * np.pi * float(b.split.frequency_hz[0])
                d_f = float(duty_by_hand(cfg, thr_f))
                i_f = (d_f * mp.supply_voltage_v - mp.brush_drop_v - w_m / kv) / r_t
                p_flap = d_f * mp.supply_voltage_v * i_f if thr_f > 0 else 0.0
            else:
                p_flap = float(eq17_power(thr_f))
            by_hand = float(duty_by_hand(cfg, thr_r)) * mp.supply_voltage_v * i + p_flap
            assert p["power_electrical_w"] == pytest.approx(by_hand, rel=1e-9)
            assert p["efficiency_g_per_w"] == pytest.approx(t["lift_g"] / by_hand, rel=1e-9)
    np.testing.assert_allclose(
        ds["efficiency_g_per_w"].values, ds["lift"].values[:, None] / ds["power_electrical_w"]
    )


@pytest.mark.parametrize("power", [4.0, 12.0, 25.0])
def test_shared_rotor_fit_by_hand(model_fit: Model, power: float) -> None:
    t = float(throttle_for_half_power(np.array(power)))
    assert 2.0 * float(eq17_power(t)) == pytest.approx(power, rel=1e-12)
    eta = CFG_FIT.motors.efficiency
    drive = Drive(
        f=np.zeros(1),
        mu=np.full(1, CFG_FIT.cycle.mu_fixed),
        torque_fit_nm=np.full(1, 2.0 * (A_M * t + B_M)),
        power_limit_w=np.full(1, eta * power),
        omega_prescribed=np.full(1, np.nan),
    )
    eq = solve_equilibrium(model_fit, drive)
    assert eq.converged[0] and eq.omega[0] > 0.0
    lift, feasible, draw = shared_rotor(model_fit, power)
    assert feasible[0]
    assert float(draw[0]) == power
    assert float(lift[0]) == pytest.approx(float(eq.loads.thrust_n[0]) / G0 * 1000.0, rel=1e-9)


@pytest.mark.parametrize("power", [6.0, 20.0])
def test_shared_rotor_dc_by_hand(model_dc: Model, power: float) -> None:
    t = float(throttle_for_half_power(np.array(power)))
    stall, slope = dc_line_by_hand(CFG_DC, np.array([t]))
    drive = Drive(
        f=np.zeros(1),
        mu=np.full(1, CFG_DC.cycle.mu_fixed),
        torque_fit_nm=2.0 * stall,
        power_limit_w=np.full(1, np.inf),
        omega_prescribed=np.full(1, np.nan),
        torque_slope_nm_s=np.full(1, 2.0 * slope),
    )
    eq = solve_equilibrium(model_dc, drive)
    assert eq.converged[0] and eq.omega[0] > 0.0
    assert eq.closure[0] == "dc"
    i = dc_current_by_hand(CFG_DC, t, float(eq.omega[0]))
    draw_by_hand = 2.0 * float(duty_by_hand(CFG_DC, t)) * CFG_DC.motor.supply_voltage_v * i
    lift, feasible, draw = shared_rotor(model_dc, power)
    assert feasible[0]
    assert float(lift[0]) == pytest.approx(float(eq.loads.thrust_n[0]) / G0 * 1000.0, rel=1e-9)
    assert float(draw[0]) == pytest.approx(draw_by_hand, rel=1e-9)
    # each motor's output torque (half the load) balances the aero torque at that speed
    assert 2.0 * (stall[0] - slope * eq.omega[0]) == pytest.approx(
        float(eq.loads.torque_nm[0]), rel=1e-9, abs=1e-10
    )


# --------------------------------------------------------------------------- 6. CLI

runner = CliRunner()
ISSUE_KEYS = [
    "throttle",
    "current_a",
    "voltage_v",
    "omega_rad_s",
    "torque_nm",
    "power_electrical_w",
    "power_shaft_w",
    "efficiency",
    "loss_copper_w",
    "loss_no_load_w",
    "loss_gear_w",
    "feasible",
    "reason",
]


def _one_line_error(args: list[str]) -> str:
    result = runner.invoke(app, args)
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_cli_motor_json() -> None:
    result = runner.invoke(app, ["motor", "--throttle", "60", "--load-torque", "0.05", "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert set(ISSUE_KEYS) <= set(doc)
    # the keys added to the issue's list: the duty and the brush loss
    assert set(doc) - set(ISSUE_KEYS) == {"duty", "loss_brush_w"}
    # by hand: D = 0.0576 + 0.9424 * 0.6, I = I0 + Kv (Q + Q_f) / (N eta),
    # omega = Kv (D V_s - V_b - I R_t) / N, R_t = 0.2471 + 0.13, V_b = 0.0453
    d = 0.0576 + 0.9424 * 0.6
    assert doc["duty"] == pytest.approx(d, rel=1e-12)
    kv = 15000.0 * math.pi / 30.0
    i = 0.15 + kv * (0.05 + 5.92e-3) / (28.0 * 0.91)
    omega = kv * (d * 4.2 - 0.0453 - i * 0.3771) / 28.0
    assert doc["throttle"] == 60.0
    assert doc["feasible"] is True and doc["reason"] == ""
    assert doc["torque_nm"] == pytest.approx(0.05, rel=1e-12)
    assert doc["current_a"] == pytest.approx(i, rel=1e-12)
    assert doc["voltage_v"] == pytest.approx(d * 4.2 - i * 0.13, rel=1e-12)
    assert doc["omega_rad_s"] == pytest.approx(omega, rel=1e-12)
    assert doc["power_electrical_w"] == pytest.approx(d * 4.2 * i, rel=1e-12)
    assert doc["power_shaft_w"] == pytest.approx(0.05 * omega, rel=1e-12)
    assert doc["efficiency"] == pytest.approx(0.05 * omega / (d * 4.2 * i), rel=1e-12)
    assert doc["loss_brush_w"] == pytest.approx(0.0453 * i, rel=1e-12)
    assert doc["loss_copper_w"] == pytest.approx(i * i * 0.3771, rel=1e-12)
    losses = doc["loss_copper_w"] + doc["loss_brush_w"] + doc["loss_no_load_w"]
    losses += doc["loss_gear_w"]
    assert losses + doc["power_shaft_w"] == pytest.approx(doc["power_electrical_w"], rel=1e-12)


def test_cli_motor_stalled() -> None:
    result = runner.invoke(app, ["motor", "--throttle", "60", "--load-torque", "1", "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    kv = 15000.0 * math.pi / 30.0
    d = 0.0576 + 0.9424 * 0.6
    i_stall = (d * 4.2 - 0.0453) / 0.3771  # the brush drop takes 0.0453 V off D V_s
    stall = (i_stall - 0.15) * 28.0 * 0.91 / kv - 5.92e-3
    assert doc["feasible"] is False
    assert doc["reason"].startswith("stalled")
    assert doc["omega_rad_s"] == 0.0
    assert doc["current_a"] == pytest.approx(i_stall, rel=1e-12)
    assert doc["torque_nm"] == pytest.approx(stall, rel=1e-12)
    # at stall the supply's power is all copper and brush loss
    assert doc["loss_copper_w"] == pytest.approx(i_stall**2 * 0.3771, rel=1e-12)
    assert doc["loss_brush_w"] == pytest.approx(0.0453 * i_stall, rel=1e-12)
    assert doc["loss_copper_w"] + doc["loss_brush_w"] == pytest.approx(
        doc["power_electrical_w"], rel=1e-12
    )


@pytest.mark.parametrize(
    "args",
    [
        ["motor", "--throttle", "60"],
        ["motor", "--throttle", "60", "--load-torque", "1", "--omega", "2"],
        ["motor", "--throttle", "60", "--load-torque", "0.05", "--motor", "bogus"],
        ["efficiency", "--lift", "30", "--ratios", "0,0.1,0.5", "--motor-model", "bogus"],
    ],
    ids=["no-load", "both-loads", "bad-motor", "bad-motor-model"],
)
def test_cli_bad_input_exits_2(args: list[str]) -> None:
    line = _one_line_error(args)
    assert line.startswith("error:")


@pytest.mark.parametrize("model_name", ["fit", "dc"])
def test_cli_efficiency_decompose(decomposed: Decomposed, model_name: str) -> None:
    args = ["efficiency", "--decompose", "--lift", "30", "--ratios", "0,0.1,0.5", "--json"]
    if model_name == "dc":
        args += ["--motor-model", "dc"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["motor_model"] == model_name
    dec = doc["decomposition"]
    assert len(dec) == 1
    expected = decomposed[model_name][3][0]
    for key in ("gain_total", "gain_load_sharing", "gain_flapping"):
        assert dec[0][key] is not None
        assert dec[0][key] == pytest.approx(expected[key], rel=1e-12)
    assert dec[0]["gain_total"] == pytest.approx(
        dec[0]["gain_load_sharing"] * dec[0]["gain_flapping"], rel=1e-12
    )
    assert dec[0]["gain_total"] == pytest.approx(
        doc["targets"][0]["efficiency_ratio_vs_rotor"], rel=1e-12
    )


# --------------------------------------------------------------------------- load-driven flapping


def test_flap_frequency_balances_the_flap_motor_against_its_load() -> None:
    """With readings.flap_frequency = "load" the DC flap motor's torque at the crank speed
    2 pi f equals the mean load of the flap drive P_drive / (2 pi f) (air plus the wing's
    dissipated inertia), computed here by hand."""
    model_load = build_model(CFG_DC.with_updates({"readings.flap_frequency": "load"}))
    b = evaluate_points(model_load, [10.0, 15.0, 20.0], [0.3, 0.6, 1.0], CFG_DC.cycle.mu_fixed)
    assert np.all(b.feasible), b.reason
    fm = motors_from_config(CFG_DC.motor)["flap"]
    f = b.split.frequency_hz
    w = 2.0 * np.pi * f
    thr = b.split.throttle_flap
    r_t = fm.resistance_ohm + fm.source_resistance_ohm
    kv = fm.kv_rad_s_per_v
    t_motor = (
        fm.gear_ratio
        * fm.gear_efficiency
        * ((duty_by_hand(CFG_DC, thr) * fm.supply_voltage_v - V_B) / r_t - fm.no_load_current_a)
        / kv
        - fm.friction_torque_nm
        - fm.gear_ratio**2 * fm.gear_efficiency * w / (kv**2 * r_t)
    )
    load = b.equilibrium.loads.flap_drive_w / w
    np.testing.assert_allclose(t_motor, load, rtol=1e-6, atol=1e-9)
    # the same through the motor model, and energy: shaft power <= its electrical draw
    st = operate(fm, thr, omega_rad_s=w)
    np.testing.assert_allclose(st.torque_nm, load, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(b.power_flap_electrical_w, st.power_electrical_w, rtol=1e-12)
    assert np.all(b.power_flap_aero_w <= b.equilibrium.loads.flap_drive_w)
    assert np.all(b.equilibrium.loads.flap_drive_w <= b.power_flap_electrical_w)
    # and not the Eq 18 frequency
    assert not np.allclose(f, 0.2 * thr, rtol=1e-3)


def test_flap_frequency_modes() -> None:
    fit = CFG_FIT.with_updates({"readings.flap_frequency": "fit"})
    load = CFG_FIT.with_updates({"readings.flap_frequency": "load"})
    bf = evaluate_points(build_model(fit), 15.0, 0.5, 0.5)
    bl = evaluate_points(build_model(load), 15.0, 0.5, 0.5)
    assert bf.split.frequency_hz[0] == pytest.approx(0.2 * bf.split.throttle_flap[0], rel=1e-12)
    assert bl.split.frequency_hz[0] != pytest.approx(bf.split.frequency_hz[0], rel=1e-3)
    # ratio 0: the flap motor is off, f = 0 and it draws nothing under the DC model
    b0 = evaluate_points(build_model(load), 15.0, 0.0, 0.5)
    assert b0.split.frequency_hz[0] == 0.0 and b0.power_flap_electrical_w[0] == 0.0
