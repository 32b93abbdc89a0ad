"""The limits ratio -> 0 and ratio -> 1, and the two documented discontinuities there.

- ratio -> 1: the rotation throttle -> 0 and the Eq 18 torque -> its offset b_M, which the model
  drops at Thr_rot = 0 (motor off, passive rotor). With b_M = 0 the limit is continuous; with
  the printed b_M the jump equals what b_M does to the torque balance.
- ratio -> 0: the flap frequency -> 0, but the passive pitch of Eqs 5-12 keeps flipping between
  the stops at any f > 0, while a static wing (ratio 0) rests on one stop. The limit from the
  right exists and differs from the ratio-0 value; which side is larger depends on the rest
  stop (docs/model.md, "Eq 5-12" and the reproduce readings).
"""

from __future__ import annotations

import numpy as np
import pytest

from hfwr.config import default_config
from hfwr.point import evaluate_points
from hfwr.readings import build_model

P = 12.0
MU = 0.5


def _pt(cfg, ratios):
    return evaluate_points(build_model(cfg), P, np.asarray(ratios, float), MU)


def test_ratio_one_is_the_limit_when_the_torque_offset_is_zero() -> None:
    cfg = default_config().with_updates({"motors.torque_offset_nm": 0.0})
    b = _pt(cfg, [1.0 - 1e-4, 1.0 - 1e-6, 1.0])
    assert list(b.equilibrium.closure[2:]) == ["passive"]
    # converging: the gap shrinks with the distance to 1 and is small at 1e-6
    gaps = np.abs(b.equilibrium.omega[:2] - b.equilibrium.omega[2])
    assert gaps[1] < gaps[0]
    assert gaps[1] / b.equilibrium.omega[2] < 1e-3
    np.testing.assert_allclose(b.lift_g[1], b.lift_g[2], rtol=1e-3)


def test_ratio_one_jump_comes_from_the_printed_torque_offset() -> None:
    cfg = default_config()
    b = _pt(cfg, [1.0 - 1e-6, 1.0])
    # just below 1 the motor still gives b_M = 0.000108 N m; at 1 it is off
    assert b.equilibrium.motor_torque_nm[0] == pytest.approx(cfg.motors.torque_offset_nm, rel=1e-3)
    assert b.equilibrium.motor_torque_nm[1] == 0.0
    assert b.equilibrium.omega[0] > b.equilibrium.omega[1]  # the offset drives the rotor a bit
    # without the offset the jump disappears (previous test), so it is the offset's doing
    no_offset = _pt(cfg.with_updates({"motors.torque_offset_nm": 0.0}), [1.0 - 1e-6])
    assert abs(no_offset.equilibrium.omega[0] - b.equilibrium.omega[1]) < 0.1 * abs(
        b.equilibrium.omega[0] - b.equilibrium.omega[1]
    )


@pytest.mark.parametrize("rest", ["min", "max"])
def test_ratio_zero_limit_from_the_right_exists_and_jumps(rest: str) -> None:
    cfg = default_config().with_updates({"pitch.rest_stop": rest})
    b = _pt(cfg, [1e-4, 1e-5, 1e-6, 0.0])
    lift = b.lift_g
    # f -> 0: the right-hand limit exists (successive values converge)
    assert abs(lift[2] - lift[1]) < abs(lift[1] - lift[0]) + 1e-9
    assert abs(lift[2] - lift[1]) / lift[2] < 1e-3
    assert b.split.frequency_hz[3] == 0.0 and b.split.frequency_hz[2] > 0.0
    # the static wing differs from the limit: resting on phi_min it lifts less, on phi_max more
    # than a wing whose pitch flips between the stops
    if rest == "min":
        assert lift[3] < 0.8 * lift[2]
    else:
        assert lift[3] > lift[2]
    assert np.all(np.isfinite(b.lift_g)) and np.all(b.feasible)
