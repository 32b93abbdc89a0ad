"""Tests of hfwr.physics.power (paper Eqs 17-22): every expected value is computed here by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import Motors, default_config
from hfwr.errors import ConfigError, InputError
from hfwr.physics.power import (
    flapping_frequency,
    idle_power,
    motor_current,
    motor_power,
    motor_voltage,
    power_coefficients,
    rotor_torque,
    split_power,
    split_throttle,
    throttle_for_power,
    total_power,
)

# Paper Eq 17 / Eq 18 coefficients, typed in from the paper (not read from the package).
A_I, B_I = 0.08811, 0.5217
A_U, B_U = 0.02817, 0.1742
A_F, B_F = 0.2, 3.386e-16
A_M, B_M = 0.00143, 0.000108
P_IDLE = 2.0 * B_I * B_U  # 0.18176028 W

MOTORS: Motors = default_config().motors


def hand_abc(ratio: float, power: float) -> tuple[float, float, float]:
    """A, B, C of Eq 20 expanded by hand from Eq 17 and Eq 19."""
    a = A_I * A_U * (ratio**2 + (1.0 - ratio) ** 2)
    b = A_I * B_U + A_U * B_I
    c = 2.0 * B_I * B_U - power
    return a, b, c


def hand_throttle(ratio: float, power: float) -> float:
    """Larger root of Eq 20 by the textbook quadratic formula."""
    a, b, c = hand_abc(ratio, power)
    return (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


def hand_motor_power(thr: float) -> float:
    return (A_I * thr + B_I) * (A_U * thr + B_U)


def scalar(x: object) -> float:
    arr = np.asarray(x)
    assert arr.shape == ()
    return float(arr)


# --------------------------------------------------------------------------- Eq 21 coefficients


@pytest.mark.parametrize("ratio", [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0])
def test_power_coefficients_match_printed_eq21(ratio: float) -> None:
    a, b, c0 = power_coefficients(ratio, MOTORS)
    printed_a = 0.002481 * (1.0 + 2.0 * ratio**2 - 2.0 * ratio)
    assert scalar(a) == pytest.approx(printed_a, rel=1e-3)
    assert scalar(b) == pytest.approx(0.03006, rel=1e-3)
    # C = 0.18188 - P for any P: compare C0 and also C at a sample power
    assert scalar(c0) == pytest.approx(0.18188, rel=1e-3)
    p = 12.0
    assert scalar(c0) - p == pytest.approx(0.18188 - p, rel=1e-3)


@pytest.mark.parametrize("ratio", [0.0, 0.25, 0.5, 0.8, 1.0])
def test_power_coefficients_exact_expansion(ratio: float) -> None:
    a, b, c0 = power_coefficients(ratio, MOTORS)
    ha, hb, hc = hand_abc(ratio, 0.0)
    assert scalar(a) == pytest.approx(ha, rel=1e-13)
    assert scalar(b) == pytest.approx(hb, rel=1e-13)
    assert scalar(c0) == pytest.approx(hc, rel=1e-13)
    # numbers: A(0) = 0.0024820587, B = 0.030045051, C0 = 0.18176028
    if ratio == 0.0:
        assert scalar(a) == pytest.approx(0.0024820587, rel=1e-8)
        assert scalar(b) == pytest.approx(0.030045051, rel=1e-8)
        assert scalar(c0) == pytest.approx(0.18176028, rel=1e-8)


def test_power_coefficients_broadcast_shape() -> None:
    r = np.array([[0.0, 0.5], [0.2, 1.0]])
    a, b, c0 = power_coefficients(r, MOTORS)
    assert np.shape(a) == np.shape(b) == np.shape(c0) == (2, 2)
    np.testing.assert_allclose(a[0, 1], A_I * A_U * 0.5, rtol=1e-13)


def test_idle_power() -> None:
    assert idle_power(MOTORS) == pytest.approx(P_IDLE, rel=1e-14)
    assert P_IDLE == pytest.approx(0.18176028, rel=1e-9)


# --------------------------------------------------------------------------- Eq 22 inversion


@settings(max_examples=150, deadline=None)
@given(
    frac=st.floats(1e-9, 1.0, allow_nan=False),
    ratio=st.floats(0.0, 1.0, allow_nan=False),
)
def test_throttle_for_power_inverts_total_power(frac: float, ratio: float) -> None:
    power = P_IDLE + frac * (60.0 - P_IDLE)  # just above idle .. 60 W
    thr = scalar(throttle_for_power(power, ratio, MOTORS))
    # round trip, with P_total summed by hand from Eq 17 and Eq 19
    assert scalar(total_power(thr, ratio, MOTORS)) == pytest.approx(power, rel=1e-12)
    by_hand = hand_motor_power(ratio * thr) + hand_motor_power((1.0 - ratio) * thr)
    assert by_hand == pytest.approx(power, rel=1e-11)
    # it is the larger (non-negative) of numpy's two roots of the hand-built quadratic
    a, b, c = hand_abc(ratio, power)
    roots = np.roots([a, b, c])
    assert np.all(np.isreal(roots))
    roots = np.sort(roots.real)
    assert roots[0] < 0.0 <= roots[1]
    assert thr >= 0.0
    assert thr == pytest.approx(roots[1], rel=1e-8, abs=1e-9)


@pytest.mark.parametrize(
    ("power", "ratio"), [(1.0, 0.0), (5.0, 0.3), (15.0, 0.7), (30.0, 0.0), (45.0, 1.0)]
)
def test_throttle_for_power_quadratic_formula(power: float, ratio: float) -> None:
    assert scalar(throttle_for_power(power, ratio, MOTORS)) == pytest.approx(
        hand_throttle(ratio, power), rel=1e-12
    )


def test_throttle_for_power_broadcasts() -> None:
    p = np.array([[5.0], [20.0]])
    r = np.array([0.0, 0.5, 1.0])
    thr = throttle_for_power(p, r, MOTORS)
    assert thr.shape == (2, 3)
    for i, pi in enumerate(p[:, 0]):
        for j, rj in enumerate(r):
            assert thr[i, j] == pytest.approx(hand_throttle(rj, pi), rel=1e-12)


# --------------------------------------------------------------------------- split_power


def test_split_power_30w_pure_rotation_is_infeasible() -> None:
    sp = split_power(30.0, 0.0, MOTORS)
    expected = hand_throttle(0.0, 30.0)
    assert expected == pytest.approx(103.72, abs=0.01)  # 103.7 %
    assert scalar(sp.throttle_input) == pytest.approx(expected, rel=1e-12)
    assert scalar(sp.throttle_rot) == pytest.approx(expected, rel=1e-12)
    assert scalar(sp.throttle_flap) == 0.0
    assert scalar(sp.frequency_hz) == 0.0  # flap motor off
    assert not bool(sp.feasible)
    reason = str(sp.reason)
    assert "rotation throttle" in reason
    assert "103.7" in reason
    assert scalar(sp.power_rot_w) == pytest.approx(hand_motor_power(expected), rel=1e-12)
    assert scalar(sp.power_flap_w) == pytest.approx(B_I * B_U, rel=1e-12)
    assert scalar(sp.torque_nm) == pytest.approx(A_M * expected + B_M, rel=1e-12)


def test_split_power_15w_ratio_07_is_feasible() -> None:
    sp = split_power(15.0, 0.7, MOTORS)
    thr = hand_throttle(0.7, 15.0)
    assert thr == pytest.approx(91.556, abs=1e-3)
    assert scalar(sp.throttle_input) == pytest.approx(thr, rel=1e-12)
    assert scalar(sp.throttle_flap) == pytest.approx(0.7 * thr, rel=1e-12)
    assert scalar(sp.throttle_flap) == pytest.approx(0.7 * scalar(sp.throttle_input), rel=1e-15)
    assert scalar(sp.throttle_rot) == pytest.approx(0.3 * thr, rel=1e-12)
    assert bool(sp.feasible)
    assert str(sp.reason) == ""
    assert scalar(sp.frequency_hz) == pytest.approx(A_F * 0.7 * thr, rel=1e-12)
    assert scalar(sp.torque_nm) == pytest.approx(A_M * 0.3 * thr + B_M, rel=1e-12)
    assert scalar(sp.power_flap_w) + scalar(sp.power_rot_w) == pytest.approx(15.0, rel=1e-12)
    assert scalar(sp.power_flap_w) == pytest.approx(hand_motor_power(0.7 * thr), rel=1e-12)


def test_split_power_broadcast_and_flags() -> None:
    p = np.array([15.0, 30.0, 60.0])
    r = np.array([[0.7], [1.0]])
    sp = split_power(p, r, MOTORS)
    assert sp.throttle_input.shape == sp.feasible.shape == sp.reason.shape == (2, 3)
    for i, ri in enumerate(r[:, 0]):
        for j, pj in enumerate(p):
            thr = hand_throttle(ri, pj)
            flap, rot = ri * thr, (1.0 - ri) * thr
            assert sp.throttle_input[i, j] == pytest.approx(thr, rel=1e-12)
            assert bool(sp.feasible[i, j]) == (max(flap, rot) <= 100.0)
            if flap > 100.0:
                assert str(sp.reason[i, j]).startswith("flap throttle")
    # ratio 1: the rotation motor is off, passive rotor: torque exactly 0
    assert np.all(sp.torque_nm[1] == 0.0)


def test_split_throttle_eq19() -> None:
    flap, rot = split_throttle(80.0, 0.25)
    assert scalar(flap) == pytest.approx(20.0, rel=1e-15)
    assert scalar(rot) == pytest.approx(60.0, rel=1e-15)


# --------------------------------------------------------------------------- Eq 18


@pytest.mark.parametrize("thr", [1.0, 12.5, 50.0, 100.0])
def test_flapping_frequency_eq18(thr: float) -> None:
    assert scalar(flapping_frequency(thr, MOTORS)) == pytest.approx(0.2 * thr, rel=1e-14)


@pytest.mark.parametrize("thr", [1.0, 12.5, 50.0, 100.0])
def test_rotor_torque_eq18(thr: float) -> None:
    assert scalar(rotor_torque(thr, MOTORS)) == pytest.approx(0.00143 * thr + 0.000108, rel=1e-14)


def test_motor_off_gives_exact_zero() -> None:
    assert scalar(flapping_frequency(0.0, MOTORS)) == 0.0
    assert scalar(rotor_torque(0.0, MOTORS)) == 0.0


def test_eq18_broadcasts_2d() -> None:
    thr = np.array([[0.0, 10.0, 20.0], [30.0, 0.0, 100.0]])
    f = flapping_frequency(thr, MOTORS)
    m = rotor_torque(thr, MOTORS)
    assert f.shape == m.shape == (2, 3)
    np.testing.assert_allclose(f, np.where(thr > 0, 0.2 * thr, 0.0), rtol=1e-14, atol=0)
    np.testing.assert_allclose(
        m, np.where(thr > 0, 0.00143 * thr + 0.000108, 0.0), rtol=1e-14, atol=0
    )
    assert f[0, 0] == 0.0 and f[1, 1] == 0.0 and m[0, 0] == 0.0 and m[1, 1] == 0.0


# --------------------------------------------------------------------------- Eq 17


def test_motor_power_is_current_times_voltage() -> None:
    thr = 40.0
    current = 0.08811 * 40.0 + 0.5217  # 4.0461 A
    voltage = 0.02817 * 40.0 + 0.1742  # 1.301 V
    assert current == pytest.approx(4.0461, rel=1e-12)
    assert voltage == pytest.approx(1.301, rel=1e-12)
    assert scalar(motor_current(thr, MOTORS)) == pytest.approx(current, rel=1e-14)
    assert scalar(motor_voltage(thr, MOTORS)) == pytest.approx(voltage, rel=1e-14)
    assert scalar(motor_power(thr, MOTORS)) == pytest.approx(4.0461 * 1.301, rel=1e-12)
    assert scalar(motor_power(0.0, MOTORS)) == pytest.approx(0.5217 * 0.1742, rel=1e-14)


def test_motor_power_broadcasts() -> None:
    thr = np.array([[0.0, 25.0], [75.0, 100.0]])
    expected = (A_I * thr + B_I) * (A_U * thr + B_U)
    np.testing.assert_allclose(motor_power(thr, MOTORS), expected, rtol=1e-14)


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("power", "ratio", "field", "allowed"),
    [
        (0.1, 0.5, "power", "0.1818"),  # below the idle draw of both motors
        (P_IDLE, 0.5, "power", "0.1818"),  # exactly idle: no positive throttle
        (-5.0, 0.5, "power", "0.1818"),
        (float("nan"), 0.5, "power", "0.1818"),
        (float("inf"), 0.5, "power", "0.1818"),
        (10.0, -0.1, "ratio", "[0, 1]"),
        (10.0, 1.5, "ratio", "[0, 1]"),
        (10.0, float("nan"), "ratio", "[0, 1]"),
    ],
)
def test_bad_input_raises_input_error(power: float, ratio: float, field: str, allowed: str) -> None:
    for fn in (throttle_for_power, split_power):
        with pytest.raises(InputError) as exc:
            fn(power, ratio, MOTORS)
        err = exc.value
        assert isinstance(err, ConfigError)
        msg = str(err)
        assert field in msg
        assert allowed in msg
        assert len(err.problems) == 1 and "\n" not in msg


def test_bad_power_inside_array_raises() -> None:
    with pytest.raises(InputError, match="power"):
        throttle_for_power(np.array([5.0, 0.05, 10.0]), 0.5, MOTORS)
    with pytest.raises(InputError, match="ratio"):
        throttle_for_power(5.0, np.array([0.0, 1.0000001]), MOTORS)
