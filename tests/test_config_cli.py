"""Bad configuration files through the real command line, in a subprocess (issue 17, "Done
when"): ``config check FILE`` and ``point --config FILE`` exit 2 with exactly one line on
stderr naming the field (or the file), no traceback, nothing on stdout, nothing written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

CASES: dict[str, tuple[str | bytes, str]] = {
    "boolean": ("[geometry]\nspan_m = true\n", "geometry.span_m = true: must be a number"),
    "string": ('[geometry]\nspan_m = "0.1"\n', 'geometry.span_m = "0.1": must be a number'),
    "fraction for an integer": ("[geometry]\nn_elements = 12.5\n", "geometry.n_elements = 12.5"),
    "inf": ("[motors]\ncurrent_slope_a_per_pct = inf\n", "motors.current_slope_a_per_pct = inf"),
    "nan entry": ("[environment]\nhub_inflow_m_s = [nan, 0, 0]\n", "hub_inflow_m_s[0] = nan"),
    "nan chord": (
        "[geometry.chord_table]\nr_frac = [0, 0.5, 1]\nchord_m = [0.05, nan, 0.04]\n",
        "geometry.chord_table.chord_m[1] = nan",
    ),
    "typo": (
        "[geometry]\nchrod_m = 0.05\n",
        "geometry.chrod_m: unknown field; did you mean chord_m?",
    ),
    "unknown section": ("[geomtery]\nspan_m = 0.1\n", "geomtery: unknown section; did you mean"),
    "not utf-8": (b"[geometry]\nspan_m = 0.1 \xff\n", "line 2, column 14: not UTF-8 text"),
    "binary": (b"\x00\x01\x02\x03", "line 1, column 1: binary data"),
    "deep": ("a = " + "[" * 3000 + "]" * 3000 + "\n", "nested too deeply"),
    "bad toml": ("[pitch\nk = 0.9\n", "malformed TOML: line 1, column 7"),
}

TABLE_CASES: dict[str, tuple[str | bytes | None, str]] = {
    "table missing": (None, "no such polar table file"),
    "table binary": (b"\x00\x01binary", "binary data"),
    "table passwd": ("s3cr3t:x:0:0:s3cr3t:/s3cr3t:/bin/bash\n", "none of the columns"),
}


def run(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "200", "NO_COLOR": "1"}
    return subprocess.run(
        [sys.executable, "-m", "hfwr.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
        check=False,
    )


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    return {
        str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
    }


def write(folder: Path, name: str, content: str | bytes) -> Path:
    path = folder / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def assert_one_line_exit_2(
    result: subprocess.CompletedProcess[str], expected: str, prefix: str = ""
) -> None:
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr and "Warning" not in result.stderr
    assert lines[0].startswith(prefix), lines[0]
    assert expected in lines[0], lines[0]
    assert result.stdout == ""


# Each run starts the CLI (about 1.5 s of imports, most of the suite's time here): `point`
# reads the file through the same loader as `config check`, so it runs on a sample of the
# cases; every case is also tested in-process (tests/test_config_limits.py, _files.py).
POINT_CASES = ("boolean", "nan entry", "not utf-8", "deep")


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_bad_config_file(tmp_path: Path, case: str) -> None:
    content, expected = CASES[case]
    path = write(tmp_path, "bad.toml", content)
    before = snapshot(tmp_path)
    assert_one_line_exit_2(run(tmp_path, "config", "check", path.name), expected)
    if case in POINT_CASES:
        args = ["point", "--config", path.name, "--power", "15", "--ratio", "0.5"]
        assert_one_line_exit_2(run(tmp_path, *args), expected, "error: ")
    assert snapshot(tmp_path) == before


def _table_config(tmp_path: Path, table: str | bytes | None) -> Path:
    if table is not None:
        write(tmp_path, "polar.csv", table)
    return write(tmp_path, "table.toml", '[aero]\npolar = "table"\ntable_file = "polar.csv"\n')


@pytest.mark.parametrize("case", list(TABLE_CASES), ids=list(TABLE_CASES))
def test_bad_polar_table_through_point(tmp_path: Path, case: str) -> None:
    table, expected = TABLE_CASES[case]
    path = _table_config(tmp_path, table)
    before = snapshot(tmp_path)
    args = ["point", "--config", path.name, "--power", "15", "--ratio", "0.5"]
    result = run(tmp_path, *args)
    assert_one_line_exit_2(result, expected, f"error: {tmp_path / 'polar.csv'}: ")
    assert "s3cr3t" not in result.stderr
    assert snapshot(tmp_path) == before


def test_config_check_reads_the_polar_table(tmp_path: Path) -> None:
    path = _table_config(tmp_path, b"\x00\x01binary")
    result = run(tmp_path, "config", "check", path.name)
    assert_one_line_exit_2(result, "binary data", "aero.table_file: ")


def test_config_check_says_an_empty_file_means_defaults(tmp_path: Path) -> None:
    path = write(tmp_path, "empty.toml", "")
    result = run(tmp_path, "config", "check", path.name)
    assert result.returncode == 0
    assert result.stdout.splitlines()[0] == "empty.toml: ok"
    assert "every field takes its default" in result.stdout
