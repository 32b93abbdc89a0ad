"""Status codes (hfwr.status): one table of messages, formatted from the numbers."""

from __future__ import annotations

import numpy as np
import pytest

import hfwr
from hfwr.status import MESSAGES, Status, first_failure, reasons, where_failed


def test_every_status_has_a_message_and_only_ok_is_empty() -> None:
    assert set(MESSAGES) == set(Status)
    assert MESSAGES[Status.OK] == ""
    assert all(MESSAGES[s] for s in Status if s != Status.OK)


def test_reasons_format_each_code_from_its_numbers() -> None:
    st = np.array([0, Status.ROTATION_THROTTLE_HIGH, Status.ROTOR_OVER_SUPPLY, 0])
    got = reasons(
        st,
        throttle_rot=np.array([0.0, 103.71, 50.0, 0.0]),
        throttle_max=100.0,
        rot_need=np.array([0.0, 0.0, 12.3456, 0.0]),
        rot_cap=np.array([0.0, 0.0, 11.0, 0.0]),
        rot_cap_name="eta*P_rot",
    )
    assert list(got) == [
        "",
        "rotation throttle 103.7 % > 100 %",
        "rotor needs 12.3 W of shaft power, more than the rotation motor gives, eta*P_rot = 11 W",
        "",
    ]


@pytest.mark.parametrize("x", [1.23456e-5, 0.0, 1500.0, 12345.678, np.inf, -2.5e7])
def test_format_specs_match_printf_style(x: float) -> None:
    """The messages were formatted by np.char.mod before status codes; str.format gives the
    same text."""
    for spec in ("%.3g", "%g", "%.1f"):
        assert format(np.float64(x), spec[1:]) == str(np.char.mod(spec, np.float64(x)))


def test_first_failure_keeps_the_first_in_order() -> None:
    a = where_failed([True, False, False], Status.FLAP_THROTTLE_HIGH)
    b = where_failed([True, True, False], Status.INFLOW_DIVERGED)
    out = first_failure(a, b)
    assert list(out) == [Status.FLAP_THROTTLE_HIGH, Status.INFLOW_DIVERGED, Status.OK]
    assert out.dtype == np.int8


def test_sweep_and_point_carry_the_status_of_their_reason() -> None:
    cfg = hfwr.load_config()
    ds = hfwr.sweep(cfg, powers=[10.0, 30.0], ratios=[0.0, 0.5, 1.0])
    st, why, feas = ds["status"].values, ds["reason"].values, ds["feasible"].values
    assert st.dtype.kind == "i"
    np.testing.assert_array_equal(st == Status.OK, feas)
    np.testing.assert_array_equal(why == "", feas)
    # 30 W at ratio 0 puts the rotation throttle past 100 %
    assert st[1, 0] == Status.ROTATION_THROTTLE_HIGH and why[1, 0].startswith("rotation throttle")
    assert st[1, 2] == Status.FLAP_THROTTLE_HIGH
    bad = hfwr.operating_point(cfg, 30.0, 0.0).summary()
    assert bad["status"] == Status.ROTATION_THROTTLE_HIGH and bad["reason"] == why[1, 0]
    assert hfwr.operating_point(cfg, 15.0, 0.5).summary()["status"] == Status.OK
