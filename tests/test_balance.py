"""The balances of hfwr.physics.balance, written once: closed-form values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hfwr.physics.balance import (
    available_torque,
    crank_residual,
    momentum_constant,
    momentum_residual,
    momentum_velocity,
    torque_residual,
)


def test_momentum_balance_vanishes_at_its_velocity() -> None:
    k = momentum_constant(1.225, 0.0314)
    assert k == pytest.approx(2 * 1.225 * 0.0314, rel=1e-15)
    t = np.array([0.3, -0.2, 0.0])
    v = momentum_velocity(t, k)
    np.testing.assert_allclose(v, np.sign(t) * np.sqrt(np.abs(t) / k), rtol=1e-15)
    np.testing.assert_allclose(momentum_residual(t, v, k), 0.0, atol=1e-15)
    assert v[1] < 0  # negative thrust: upward inflow
    # the residual is T - k v |v|, by hand
    assert float(momentum_residual(0.5, 2.0, k)) == pytest.approx(0.5 - 4.0 * k, rel=1e-15)


def test_available_torque_is_the_smaller_of_line_and_cap_less_friction() -> None:
    om = np.array([0.0, 10.0, 100.0, 1000.0])
    # Eq 18 fit: M = 0.02 N m, cap 3 W, no slope
    got = available_torque(0.02, 0.0, 3.0, om, 0.001)
    want = np.minimum(0.02, np.where(om > 0, 3.0 / np.where(om > 0, om, 1.0), np.inf)) - 0.001
    np.testing.assert_allclose(got, want, rtol=1e-15)
    # a DC line falls to zero and never goes negative; motor off gives no torque
    dc = available_torque(0.05, 1e-4, np.inf, om, 0.0)
    np.testing.assert_allclose(dc, np.maximum(0.05 - 1e-4 * om, 0.0), rtol=1e-15)
    assert float(available_torque(0.0, 0.0, 5.0, 50.0, 0.002)) == -0.002
    assert float(torque_residual(0.02, 0.0, 3.0, 10.0, 0.001, 0.004)) == pytest.approx(0.015)


def test_crank_balance_by_hand() -> None:
    f = 8.0
    w = 2 * math.pi * f
    got = float(crank_residual(0.03, 2e-4, f, 0.5))
    assert got == pytest.approx(0.03 - 2e-4 * w - 0.5 / w, rel=1e-15)
    # it vanishes where the load torque P / omega meets the motor's line
    p = (0.03 - 2e-4 * w) * w
    assert float(crank_residual(0.03, 2e-4, f, p)) == pytest.approx(0.0, abs=1e-15)
