"""Tests of hfwr.calibrate.tables: the CSV schemas and their validation (one line naming the
file, the row and the column)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from calibrate_data import BAD_BENCH, BAD_LIFT, GOOD_LIFT, one_line, write
from hfwr.calibrate import BENCH_COLUMNS, LIFT_COLUMNS, load_bench_csv, load_lift_csv
from hfwr.errors import DataError


@pytest.mark.parametrize("case", list(BAD_BENCH))
def test_malformed_bench_file_names_row_and_column(tmp_path: Path, case: str) -> None:
    text, words = BAD_BENCH[case]
    path = write(tmp_path / "bench.csv", text)
    with pytest.raises(DataError) as err:
        load_bench_csv(path)
    msg = one_line(err)
    assert msg.startswith(str(path)), msg
    for w in words:
        assert w in msg, (w, msg)
    assert "row" in msg or "line" in msg


@pytest.mark.parametrize("case", list(BAD_LIFT))
def test_malformed_lift_file_names_row_and_column(tmp_path: Path, case: str) -> None:
    text, words = BAD_LIFT[case]
    path = write(tmp_path / "lift.csv", text)
    with pytest.raises(DataError) as err:
        load_lift_csv(path)
    msg = one_line(err)
    for w in words:
        assert w in msg, (w, msg)


def test_missing_file_and_binary_file(tmp_path: Path) -> None:
    with pytest.raises(DataError, match="no such"):
        load_bench_csv(tmp_path / "nope.csv")
    p = tmp_path / "bin.csv"
    p.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(DataError, match="UTF-8"):
        load_bench_csv(p)


def test_valid_files_load_with_bom_case_blank_lines_and_extra_columns(tmp_path: Path) -> None:
    text = (
        "\ufeffThrottle_PCT, Current_A ,voltage_v,frequency_hz,notes\n"
        "10,1.4,0.46,,first\n\n20,2.3,0.73,4.0,\n30,3.2,1.02,6.1,x\n"
    )
    t = load_bench_csv(write(tmp_path / "b.csv", text))
    assert t.n_rows == 3
    assert t.lines.tolist() == [2, 4, 5]
    np.testing.assert_array_equal(t["throttle_pct"], [10, 20, 30])
    np.testing.assert_array_equal(t["current_a"], [1.4, 2.3, 3.2])
    assert math.isnan(t["frequency_hz"][0]) and t["frequency_hz"][2] == 6.1
    assert t.has("frequency_hz") and not t.has("torque_nm")
    assert t.ignored == ("notes",)
    lift = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    assert lift.n_rows == 3 and not lift.has("rpm")


def test_schemas_carry_units_in_names() -> None:
    names = {c.name for c in BENCH_COLUMNS} | {c.name for c in LIFT_COLUMNS}
    assert names == {
        "throttle_pct",
        "current_a",
        "voltage_v",
        "frequency_hz",
        "torque_nm",
        "power_w",
        "ratio",
        "lift_g",
        "rpm",
    }
    assert [c.name for c in BENCH_COLUMNS if c.required] == [
        "throttle_pct",
        "current_a",
        "voltage_v",
    ]
    assert [c.name for c in LIFT_COLUMNS if c.required] == ["power_w", "ratio", "lift_g"]
    assert [c.name for c in BENCH_COLUMNS if not c.required] == ["frequency_hz", "torque_nm", "rpm"]
