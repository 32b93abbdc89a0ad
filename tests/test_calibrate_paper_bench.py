"""Tests of hfwr.calibrate.paper_bench: what the paper's bench lines (Eqs 17-18) identify of the
DC motor, the source fit, and how closely the presets reproduce the lines.

Expected values are computed here from the equations (or typed in from the paper), not read
back from the module.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hfwr.calibrate.paper_bench import bench_comparison, fit_source, fit_to_bench
from hfwr.config import default_config
from hfwr.physics.motor import flap_motor, rotation_motor

# Paper Eq 17 / Eq 18 coefficients, typed in from the paper.
A_I, B_I = 0.08811, 0.5217
A_U, B_U = 0.02817, 0.1742
A_F = 0.2
A_M, B_M = 0.00143, 0.000108
KV = 15000.0 * math.pi / 30.0  # rad/s/V
V_S = 4.2  # supply [V] (Table 2's maximum voltage)


def test_fit_identifies_what_eq17_fixes() -> None:
    fit = fit_to_bench()
    assert fit.apparent_resistance_ohm == pytest.approx(A_U / A_I, rel=1e-12)  # 0.3197 Ohm
    assert fit.apparent_offset_v == pytest.approx(B_U - B_I * A_U / A_I)  # 7.4 mV
    thr = np.linspace(10, 100, 91)
    ui = (A_U * thr + B_U) / (A_I * thr + B_I)
    assert fit.ui_ratio_min_ohm == pytest.approx(ui.min()) and 0.320 < ui.min()
    assert fit.ui_ratio_max_ohm == pytest.approx(ui.max()) and ui.max() < 0.326
    r_slope = (A_U - 2 * math.pi * 8 * A_F / KV) / A_I
    assert fit.resistance_slope_ohm == pytest.approx(r_slope) and r_slope == pytest.approx(
        0.2471, abs=1e-4
    )
    # with the brush drop, U - omega_m / Kv = I R + V_b is one straight line in I: R from the
    # slopes, V_b from the offsets (Eq 18's f offset, 3.4e-16 Hz, is nil), exact
    v_b = B_U - B_I * r_slope
    assert v_b == pytest.approx(0.0453, abs=1e-4)
    assert fit.resistance_ohm == pytest.approx(r_slope, rel=1e-9)
    assert fit.brush_drop_v == pytest.approx(v_b, rel=1e-9)
    assert fit.resistance_max_error < 1e-9
    # motor1 (no drop): least squares of the relative current error, 0.258 Ohm, 8.2 % worst
    x = (A_U * thr + B_U - 2 * math.pi * 8 * A_F * thr / KV) / (A_I * thr + B_I)
    r1 = float(np.sum(x * x) / np.sum(x))
    assert fit.resistance_motor1_ohm == pytest.approx(r1, rel=1e-9) and 0.257 < r1 < 0.259
    assert fit.resistance_motor1_max_error == pytest.approx(np.max(np.abs(x / r1 - 1)), rel=1e-9)
    assert 0.08 < fit.resistance_motor1_max_error < 0.085
    assert fit.gear_ratio_times_efficiency == pytest.approx(KV * A_M / A_I)  # 25.49
    i_free = B_I - A_I * B_M / A_M
    assert fit.free_current_a == pytest.approx(i_free)  # 0.515 A
    assert fit.friction_torque_nm == pytest.approx((i_free - 0.15) * KV * A_M / A_I / KV)
    u100, i100 = 100 * A_U + B_U, 100 * A_I + B_I
    assert fit.full_throttle_source_resistance_ohm == pytest.approx((4.2 - u100) / i100)
    # the duty offset: D0 V_s - R_s B_I = B_U and (1 - D0) V_s / 100 - R_s A_I = A_U, solved
    r_s = (V_S / 100 - B_U / 100 - A_U) / (A_I + B_I / 100)
    d0 = (B_U + r_s * B_I) / V_S
    assert r_s == pytest.approx(0.1295, abs=1e-4) and d0 == pytest.approx(0.05756, abs=1e-5)
    assert fit.source_resistance_ohm == pytest.approx(r_s, rel=1e-9)
    assert fit.duty_offset == pytest.approx(d0, rel=1e-9)
    assert fit.source_voltage_max_error < 1e-9  # two lines, two parameters: exact
    # at 100 % the duty is 1 whatever D0, so full throttle alone gives the same R_s
    assert fit.source_resistance_ohm == pytest.approx(fit.full_throttle_source_resistance_ohm)
    assert fit.unexplained_offset_v == pytest.approx(v_b)  # 45 mV: the brush drop
    # the config's Motors carries the same lines
    assert fit_to_bench(default_config().motors) == fit


def test_presets_match_the_fit() -> None:
    fit, rot = fit_to_bench(), rotation_motor()
    assert rot.gear_ratio * rot.gear_efficiency == pytest.approx(
        fit.gear_ratio_times_efficiency, rel=1e-3
    )
    assert rot.friction_torque_nm == pytest.approx(fit.friction_torque_nm, rel=2e-3)
    for m in (rot, flap_motor()):
        assert m.resistance_ohm == pytest.approx(fit.resistance_ohm, rel=1e-3)  # 0.24708
        assert abs(m.brush_drop_v - fit.brush_drop_v) < 1e-4  # 0.04530
    # the source: the fit rounded (0.05756 -> 0.0576, 0.1295 -> 0.13 Ohm)
    assert abs(rot.duty_offset - fit.duty_offset) < 1e-4
    assert abs(rot.source_resistance_ohm - fit.source_resistance_ohm) < 1e-3
    assert rot.supply_voltage_v == fit.supply_voltage_v == V_S


def test_fit_source_bounds() -> None:
    """A supply below U_100 = 2.99 V would need R_s < 0: the bound holds, the fit is inexact."""
    d0, r_s, err = fit_source(supply_voltage_v=2.8)
    assert r_s == pytest.approx(0.0, abs=1e-12) and 0.0 <= d0 < 1.0 and err > 0.01
    # with D = Thr/100 forced, the best R_s at 4.2 V misses Eq 17's U by far (item 4)
    thr = np.linspace(10, 100, 91)
    u, i = A_U * thr + B_U, A_I * thr + B_I
    x = i / u  # (D V_s - I R_s) / U - 1 = (D V_s / U - 1) - R_s I / U, least squares in R_s
    y = thr / 100 * V_S / u - 1
    best = float(x @ y / (x @ x))
    assert np.max(np.abs(y - best * x)) > 0.1


def test_bench_comparison() -> None:
    """What the defaults achieve against Eqs 17-18 over 10-100 % (numbers in docs/motor.md)."""
    r = bench_comparison()
    # rotation motor, terminals at Eq 17's U, output torque Eq 18's M: the current line
    rt = r["rotation_terminal"]
    assert rt["current"] < 1e-3 and rt["torque"] == 0.0 and rt["feasible_fraction"] == 1.0
    assert rt["omega_min_rad_s"] == pytest.approx(3.58, abs=0.01)
    assert rt["omega_max_rad_s"] == pytest.approx(35.83, abs=0.01)
    # flap motor, terminals at Eq 17's U, crank at Eq 18's f: with the brush drop the fitted
    # line is exact, only the rounding of R and V_b is left (0.009 %)
    ft = r["flap_terminal"]
    assert ft["current"] < 2e-4 and ft["frequency"] < 1e-12 and ft["feasible_fraction"] == 1.0
    assert ft["torque_min_nm"] == pytest.approx(4.07e-3, abs=1e-5)
    assert ft["torque_max_nm"] == pytest.approx(0.0404, abs=1e-4)
    # the full chain from the fitted source (4.2 V behind 0.13 Ohm, D0 = 0.0576)
    rs, fs = r["rotation_supply"], r["flap_supply"]
    assert rs["current"] < 1e-3 and rs["torque"] == 0.0
    assert rs["voltage"] == pytest.approx(0.0017, abs=1e-4)
    assert rs["feasible_fraction"] == 1.0  # no stall at 10 %
    assert rs["omega_min_rad_s"] == pytest.approx(3.55, abs=0.01)
    assert rs["omega_max_rad_s"] == pytest.approx(35.54, abs=0.01)
    assert fs["current"] == pytest.approx(0.00132, abs=5e-5)
    assert fs["current_worst_throttle_pct"] == 100.0
    assert fs["voltage"] == pytest.approx(0.00095, abs=5e-5)
    assert fs["frequency"] < 1e-12 and fs["feasible_fraction"] == 1.0
    # the 3 % target: every line of every case at every throttle of 10-100 % (was missed by
    # the flap motor below 29 % without the brush drop: 7.6 % current at 10 %)
    for case in r.values():
        assert case["feasible_fraction"] == 1.0
        for line in ("current", "voltage", "torque", "frequency"):
            assert case.get(line, 0.0) < 0.03
