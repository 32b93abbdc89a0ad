"""Tests of hfwr.calibrate.tables: the CSV schemas and their validation (one line naming the
file, the row and the column)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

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


# --------------------------------------------------------------------------- issue 17


@pytest.mark.parametrize(
    ("loader", "header", "column", "value"),
    [
        (load_bench_csv, "throttle_pct,current_a,voltage_v", "current_a", "1e300"),
        (load_bench_csv, "throttle_pct,current_a,voltage_v", "voltage_v", "5000"),
        (load_bench_csv, "throttle_pct,current_a,voltage_v,torque_nm", "torque_nm", "1e3"),
        (load_bench_csv, "throttle_pct,current_a,voltage_v,rpm", "rpm", "2e6"),
        (load_bench_csv, "throttle_pct,current_a,voltage_v,frequency_hz", "frequency_hz", "1e4"),
        (load_lift_csv, "power_w,ratio,lift_g", "power_w", "1e300"),
        (load_lift_csv, "power_w,ratio,lift_g", "lift_g", "1e7"),
    ],
)
def test_columns_have_physical_ranges(
    tmp_path: Path, loader: Any, header: str, column: str, value: str
) -> None:
    """Item 11: every current at 1e300 A fitted a slope of 1.8e282 A/% (ranges: docs)."""
    names = header.split(",")
    good = {"throttle_pct": "10", "current_a": "1", "voltage_v": "3", "power_w": "10",
            "ratio": "0.5", "lift_g": "40"}
    cells = [value if n == column else good.get(n, "1") for n in names]
    path = write(tmp_path / "d.csv", f"{header}\n{','.join(cells)}\n")
    with pytest.raises(DataError, match=f"column {column}: .* is above") as err:
        loader(path)
    assert "must be in [0, " in one_line(err)


def test_errors_name_the_position_not_the_text(tmp_path: Path) -> None:
    """Item 16: an error quoted the file's text (a password file's first line)."""
    path = write(tmp_path / "p.csv", "throttle_pct,current_a,voltage_v\n10,s3cr3t-token,1\n")
    with pytest.raises(DataError) as err:
        load_bench_csv(path)
    text = one_line(err)
    assert "row 1 (line 2), column current_a: not a number" in text and "s3cr3t" not in text
    path = write(tmp_path / "h.csv", "throttle_pct,current_private-key,voltage_v\n10,1,1\n")
    with pytest.raises(DataError) as err:
        load_bench_csv(path)
    assert "column 2" in one_line(err) and "private" not in one_line(err)


def test_a_file_of_too_many_rows_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 14: the documented limit of data rows (10^6) is enforced."""
    import hfwr.calibrate.tables as tables

    monkeypatch.setattr(tables, "MAX_ROWS", 3)
    rows = "".join(f"{t},1,1\n" for t in (10, 20, 30, 40))
    path = write(tmp_path / "d.csv", "throttle_pct,current_a,voltage_v\n" + rows)
    with pytest.raises(DataError, match="4 data rows, more than the 3"):
        load_bench_csv(path)


def test_reading_is_linear_in_the_rows(tmp_path: Path) -> None:
    """Item 14: the reader's work per row does not grow with the file (linear time). Counted,
    not timed (a timed ratio failed under load): every Python and C call the reader makes,
    traced with sys.setprofile, is an affine function of the rows, the same number per row
    from 800 to 8,000 as from 8,000 to 80,000 rows. A reader that re-scanned earlier rows per
    row (a quadratic one) makes ten times more calls per row in the second step."""
    import sys

    def calls(n: int) -> int:
        rows = "".join(f"{10 + i % 80},{1 + i % 7},{3 + i % 5}\n" for i in range(n))
        path = write(tmp_path / f"d{n}.csv", "throttle_pct,current_a,voltage_v\n" + rows)
        count = 0

        def profile(frame: object, event: str, arg: object) -> None:
            nonlocal count
            if event in ("call", "c_call"):
                count += 1

        sys.setprofile(profile)
        try:
            table = load_bench_csv(path)
        finally:
            sys.setprofile(None)
        assert table.n_rows == n
        return count

    c1, c2, c3 = calls(800), calls(8_000), calls(80_000)
    per_row_low, per_row_high = (c2 - c1) / 7_200, (c3 - c2) / 72_000
    assert per_row_low > 1  # the counter sees the per-row work
    assert per_row_high == pytest.approx(per_row_low, rel=0.01)
