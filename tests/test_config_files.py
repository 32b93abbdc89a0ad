"""Configuration files that cannot be read, and what ``config check`` reads besides the file
(issue 17 items 9, 12 and 16): one line naming the file (and line, column), never its content."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from hfwr.config import MAX_CONFIG_BYTES, CheckResult, check_file, load_config
from hfwr.config.loading import MAX_DEPTH
from hfwr.errors import ConfigError, DataError
from hfwr.physics.aero.polar_table import TABLE_MAX_BYTES, load_polar_table

SECRET = "s3cr3t:x:0:0:s3cr3t:/s3cr3t:/bin/bash"  # a passwd-like line
GOOD_TABLE = "alpha_deg,cl,cd\n" + "".join(f"{a},0.1,1.0\n" for a in range(-180, 181, 10))


def one_line(path: Path) -> str:
    with pytest.raises(ConfigError) as exc:
        load_config(path)
    (line,) = exc.value.problems
    assert "\n" not in line
    return line


def write(tmp_path: Path, content: str | bytes, name: str = "cfg.toml") -> Path:
    p = tmp_path / name
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content, encoding="utf-8")
    return p


# --------------------------------------------------------------------------- unreadable files


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (b"name = 'x'\n[geometry]\nspan_m = 0.1 \xff\xfe\n", "line 3, column 14: not UTF-8 text"),
        (b"\xff" * 10, "line 1, column 1: not UTF-8 text"),
        (b"name = 'x'\n\x00\x01\x02", "line 2, column 1: binary data (a NUL byte)"),
        ("a = " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
        ("a = " + "{b = " * 3000 + "1" + "}" * 3000 + "\n", "nested too deeply"),
        ("[" + ".".join(["a"] * 3000) + "]\n", f"nested more than {MAX_DEPTH} levels deep"),
        ("a = " + "9" * 5000 + "\n", "a number with too many digits"),
        ("[pitch\nk = 0.9\n", "malformed TOML: line 1, column 7: Expected ']'"),
    ],
)
def test_malformed_file_is_one_line_naming_it(
    tmp_path: Path, content: str | bytes, expected: str
) -> None:
    path = write(tmp_path, content)
    line = one_line(path)
    assert line.startswith(f"{path}: "), line
    assert expected in line, line


def test_toml_errors_do_not_quote_the_file(tmp_path: Path) -> None:
    for text in (
        f"[{SECRET.replace(':', '_')}]\n[{SECRET.replace(':', '_')}]\n",
        f"{SECRET}\n",
        "a = 1\n\x07\n",
        "a = { s3cr3t = 1, s3cr3t = 2 }\n",
    ):
        line = one_line(write(tmp_path, text))
        assert "s3cr3t" not in line and "\x07" not in line, line
        assert "line " in line or "end of document" in line, line


def test_huge_file(tmp_path: Path) -> None:
    path = write(tmp_path, "# " + "x" * MAX_CONFIG_BYTES + "\n")
    line = one_line(path)
    assert "too large for a configuration file" in line and "1024 KiB" in line


@pytest.mark.parametrize("kind", ["folder", "device", "fifo", "missing"])
def test_not_a_regular_file(tmp_path: Path, kind: str) -> None:
    if kind == "folder":
        path, expected = tmp_path, "not a file but a folder"
    elif kind == "device":
        path, expected = Path(os.devnull), "not a regular file but a device, pipe or socket"
    elif kind == "fifo":
        path = tmp_path / "pipe.toml"
        os.mkfifo(path)  # opening it would block: it must be refused before
        expected = "not a regular file but a device, pipe or socket"
    else:
        path, expected = tmp_path / "absent.toml", "no such configuration file"
    assert one_line(path) == f"{path}: {expected}" + (
        " (a configuration file is expected)" if kind != "missing" else ""
    )


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root reads any file")
def test_unreadable_file(tmp_path: Path) -> None:
    path = write(tmp_path, "name = 'x'\n")
    path.chmod(0)
    try:
        assert "permission denied" in one_line(path)
    finally:
        path.chmod(stat.S_IRUSR | stat.S_IWUSR)


def test_byte_order_mark_is_accepted(tmp_path: Path) -> None:
    path = write(tmp_path, "\ufeffname = 'bom'\n")
    assert load_config(path).name == "bom"


# --------------------------------------------------------------------------- config check


def test_check_prototype() -> None:
    result = check_file(None)
    assert result == CheckResult("prototype.toml")
    assert result.ok and result.config is not None
    assert result.as_dict() == {"file": "prototype.toml", "ok": True, "problems": [], "notes": []}


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n"])
def test_empty_file_means_all_defaults(tmp_path: Path, text: str) -> None:
    path = write(tmp_path, text)
    result = check_file(path)
    assert result.ok
    (note,) = result.notes
    assert note.startswith(f"{path} sets no values: every field takes its default")


def test_a_setting_is_not_empty(tmp_path: Path) -> None:
    assert check_file(write(tmp_path, "[pitch]\nk = 0.8\n")).notes == []


def test_check_reports_config_problems(tmp_path: Path) -> None:
    result = check_file(write(tmp_path, "[geometry]\nchrod_m = 0.05\n"))
    assert not result.ok and result.config is None
    assert result.problems == ["geometry.chrod_m: unknown field; did you mean chord_m?"]
    assert check_file(tmp_path / "nope.toml").problems == [
        f"{tmp_path / 'nope.toml'}: no such configuration file"
    ]


def table_config(tmp_path: Path, table: str | bytes | None, table_file: str = "polar.csv") -> Path:
    if table is not None:
        write(tmp_path, table, "polar.csv")
    return write(tmp_path, f'[aero]\npolar = "table"\ntable_file = "{table_file}"\n')


def test_check_reads_a_good_table(tmp_path: Path) -> None:
    result = check_file(table_config(tmp_path, GOOD_TABLE))
    assert result.ok, result.problems
    assert result.notes == [f"aero.table_file: {tmp_path / 'polar.csv'}: 37 angles read"]


def test_table_file_set_but_not_used(tmp_path: Path) -> None:
    result = check_file(write(tmp_path, '[aero]\ntable_file = "polar.csv"\n'))
    assert result.ok
    assert result.notes == ["aero.table_file is not read: aero.polar = 'dickinson'"]


BIG_CELL = "alpha_deg,cl,cd\n-180,0,1\n0," + "1" * (200 * 1024) + ",1\n180,0,1\n"


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        (None, "no such polar table file"),
        ("", "empty file"),
        (b"\x00\x01\x02\x03binary", "line 1, column 1: binary data (a NUL byte)"),
        (b"alpha_deg,cl,cd\n-180,0,1\n0,\xe9,1\n", "line 3, column 3: not UTF-8 text"),
        ("alpha_deg,cl\n-180,0\n180,0\n", "header (line 1): missing column 'cd'"),
        (BIG_CELL, "line 3: not CSV: a cell longer than 128 KiB"),
        ("alpha_deg,cl,cd\n-180,0,1\n0,nan,1\n180,0,1\n", "row 2, column cl (line 3): not finite"),
        (
            "alpha_deg,cl,cd\n-180,0,1\n0,1e999,1\n180,0,1\n",
            "row 2, column cl (line 3): not finite",
        ),
        (f"{SECRET}\n", "header (line 1): none of the columns alpha_deg, cl, cd"),
        (
            f"alpha_deg,cl,cd\n-180,0,1\n0,{SECRET.replace(':', ',')},1\n180,0,1\n",
            "row 2 (line 3): 9 cells, expected 3",
        ),
        (f"alpha_deg,cl,cd,{SECRET}\n", "header (line 1), column 4: unexpected column name"),
        (
            f"alpha_deg,cl,cd\n-180,0,1\n0,{SECRET[:4]},1\n180,0,1\n",
            "row 2, column cl (line 3): not a number",
        ),
    ],
)
def test_check_reads_the_table(tmp_path: Path, table: str | bytes | None, expected: str) -> None:
    result = check_file(table_config(tmp_path, table))
    assert result.config is None or not result.ok
    (line,) = result.problems
    assert line.startswith(f"aero.table_file: {tmp_path / 'polar.csv'}: "), line
    assert expected in line, line
    assert "s3cr3t" not in line and "/bin" not in line and "1111" not in line, line  # no content


def test_etc_passwd_is_not_echoed(tmp_path: Path) -> None:
    """The issue's case: table_file = "/etc/passwd" printed root's line."""
    passwd = Path("/etc/passwd")
    if not passwd.is_file():
        pytest.skip("no /etc/passwd")
    result = check_file(table_config(tmp_path, None, str(passwd)))
    (line,) = result.problems
    assert line == (
        "aero.table_file: /etc/passwd: header (line 1): none of the columns alpha_deg, cl, cd "
        "(not a polar table?)"
    )


def test_table_in_a_folder_or_device(tmp_path: Path) -> None:
    (tmp_path / "polar.csv").mkdir()
    (line,) = check_file(table_config(tmp_path, None)).problems
    assert line.endswith("not a file but a folder (a polar table file is expected)")
    (line,) = check_file(table_config(tmp_path, None, os.devnull)).problems
    assert "not a regular file" in line


def test_huge_table(tmp_path: Path) -> None:
    path = write(tmp_path, "alpha_deg,cl,cd\n" + "#" * TABLE_MAX_BYTES, "big.csv")
    with pytest.raises(DataError, match="too large for a polar table file"):
        load_polar_table(path)


def test_table_lines_count_quoted_newlines(tmp_path: Path) -> None:
    path = write(tmp_path, 'alpha_deg,cl,cd\n-180,"x\ny",1\n\n0,x,1\n180,0,1\n', "q.csv")
    with pytest.raises(DataError) as exc:
        load_polar_table(path)
    problems = exc.value.problems
    assert any("row 1, column cl (line 2): not a number" in p for p in problems), problems
    assert any("row 3, column cl (line 5): not a number" in p for p in problems), problems
