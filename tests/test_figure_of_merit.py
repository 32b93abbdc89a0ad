"""Figure of merit (hfwr.physics.aero.figure_of_merit): the ideal rotor check through the
whole model, and the closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hfwr.config import default_config
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.figure_of_merit import figure_of_merit, ideal_power
from hfwr.point import FM_UNDEFINED, operating_point


def test_ideal_power_is_momentum_theory():
    rho, area = 1.225, math.pi * 0.18**2
    t = 2.0
    v_i = math.sqrt(t / (2 * rho * area))
    assert float(ideal_power(t, rho, area)) == pytest.approx(t * v_i, rel=1e-15)
    assert np.isnan(ideal_power(-1.0, rho, area))
    fm = figure_of_merit([t, t, t], [t * v_i, 2 * t * v_i, 0.0], rho, area)
    assert fm[:2] == pytest.approx([1.0, 0.5], rel=1e-15)
    assert np.isnan(fm[2])
    # no thrust, no merit: 0 with or without power; a disc pushing air upwards has a negative
    # FM, the mirror of the positive one (a feasible point's FM stays finite)
    assert np.array_equal(figure_of_merit([0.0, 0.0], [0.0, 3.0], rho, area), [0.0, 0.0])
    assert float(figure_of_merit(-t, 2 * t * v_i, rho, area)) == pytest.approx(-0.5, rel=1e-15)


def test_a_wing_without_chord_or_stroke_has_a_figure_of_merit_of_zero():
    """The property test's case: zero chord and zero stroke amplitude at ϑ = 1 is feasible with
    no thrust and no shaft power; its FM is 0, not null."""
    cfg = default_config().with_updates(
        {
            "geometry.chord_table": {"r_frac": [0.0, 1.0], "chord_m": [0.0, 0.0]},
            "flap.stroke": "custom",
            "flap.beta_init_deg": 27.5,
            "flap.beta_amp_deg": 0.0,
        }
    )
    s = operating_point(cfg, 15.0, 1.0).summary()
    assert s["feasible"] and s["lift_n"] == 0.0
    assert s["power_rot_aero_w"] + s["power_flap_drive_w"] == 0.0
    assert s["figure_of_merit"] == 0.0


def test_a_rotor_the_air_drives_has_no_figure_of_merit_and_says_why():
    """The property test's case (2026-12-25): a 16 m/s edgewise hub inflow windmills the rotor
    at theta = 0 (DC drives, no hinge offset): feasible, thrust != 0, no shaft power into the
    air; the figure of merit is null with a reason, every other number finite."""
    cfg = default_config().with_updates(
        {
            "geometry.hinge_offset_m": 0.0,
            "environment.hub_inflow_m_s": [0.0, 16.0, 0.0],
            "readings.motor_model": "dc",
        }
    )
    s = operating_point(cfg, 15.0, 0.0).summary()
    assert s["feasible"] and s["converged"] and s["lift_n"] != 0.0
    # the torque balances to rounding: the shaft power is zero to rounding, of either sign
    assert abs(s["power_rot_aero_w"] + s["power_flap_drive_w"]) <= 1e-12
    assert s["figure_of_merit"] is None and s["reason"] == FM_UNDEFINED
    others = [v for k, v in s.items() if k not in ("figure_of_merit", "reason", "closure",
                                                     "efficiency_power")]
    assert all(isinstance(v, (bool, str)) or math.isfinite(float(v)) for v in others)


@pytest.mark.parametrize("power", [8.0, 15.0, 25.0])
def test_pure_rotor_with_a_drag_free_linear_polar_has_a_figure_of_merit_of_one(power):
    """Blade elements without profile drag under uniform momentum inflow need exactly T v_i
    (the coned static wing included): FM = 1 (issue 13)."""
    cfg = default_config().with_updates({"aero.polar": "linear", "aero.cd0_linear": 0.0})
    op = operating_point(cfg, power, 0.0)
    assert op.converged and op.frequency_hz == 0.0
    area = discretise(cfg.geometry).disc_area
    fm = figure_of_merit(op.lift_n, op.power_rot_aero_w + op.power_flap_drive_w, 1.225, area)
    assert float(fm) == pytest.approx(1.0, abs=1e-9)


def test_profile_drag_lowers_the_figure_of_merit():
    cfg = default_config().with_updates({"aero.polar": "linear", "aero.cd0_linear": 0.02})
    op = operating_point(cfg, 15.0, 0.0)
    area = discretise(cfg.geometry).disc_area
    fm = float(figure_of_merit(op.lift_n, op.power_rot_aero_w, 1.225, area))
    assert 0.3 < fm < 0.95
