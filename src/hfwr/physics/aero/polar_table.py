"""A tabulated polar: :class:`PolarTable` and its CSV file, read by :func:`load_polar_table`.

The file is read safely (a regular UTF-8 file of at most :data:`TABLE_MAX_BYTES`, through
:func:`hfwr.config.loading.read_text_file`) and every problem is one line naming the file, the
row, the line and the column, never quoting the file's text (a configuration may point
``aero.table_file`` at any file, ``/etc/passwd`` included). :mod:`hfwr.physics.aero.coefficients`
interpolates the table (``tabulated``) and re-exports these names.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hfwr.config.loading import read_text_file
from hfwr.errors import ConfigError, DataError

__all__ = ["TABLE_COLUMNS", "TABLE_MAX_ABS", "TABLE_MAX_BYTES", "PolarTable", "load_polar_table"]

FloatArray = NDArray[np.float64]

TABLE_COLUMNS: tuple[str, str, str] = ("alpha_deg", "cl", "cd")
"""Required (and only allowed) CSV header columns of a polar table, in any order."""

TABLE_MAX_ABS = 10.0
"""Largest |cl| and |cd| accepted in a polar table [-]."""

_TABLE_ALPHA_TOL_DEG = 1e-9
_MAX_REPORTED_PROBLEMS = 25


@dataclass(frozen=True, eq=False)
class PolarTable:
    """A tabulated polar over -180..180 deg.

    Attributes
    ----------
    alpha : ndarray of float64
        Angle of attack [rad], 1-D, strictly increasing.
    cl : ndarray of float64
        Lift coefficient at each ``alpha`` [-].
    cd : ndarray of float64
        Drag coefficient at each ``alpha`` [-].
    source : str
        Where the table came from (file name), for messages; empty if built in code.

    The arrays are stored as read-only copies. Building one directly checks the shapes and
    the ordering only; :func:`load_polar_table` checks everything.
    """

    alpha: FloatArray
    cl: FloatArray
    cd: FloatArray
    source: str = field(default="")

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("alpha", "cl", "cd"):
            arr = np.array(getattr(self, name), dtype=np.float64, copy=True)
            arr.setflags(write=False)
            arrays[name] = arr
            object.__setattr__(self, name, arr)
        where = self.source or "polar table"
        problems = [
            f"{where}: {name} must be 1-D with at least 2 entries, got shape {arr.shape}"
            for name, arr in arrays.items()
            if arr.ndim != 1 or arr.size < 2
        ]
        if not problems:
            n = arrays["alpha"].size
            problems += [
                f"{where}: {name} has {arr.size} entries but alpha has {n}"
                for name, arr in arrays.items()
                if arr.size != n
            ]
        if not problems and not np.all(np.diff(arrays["alpha"]) > 0):
            problems.append(f"{where}: alpha must be strictly increasing")
        if problems:
            raise DataError(problems)


def _fmt(value: float) -> str:
    return f"{value:.10g}"


TABLE_MAX_BYTES = 8 << 20
"""Largest polar table file read [bytes]: 8 MiB holds about 360,000 rows, a step of 0.001 deg
over -180..180 (a table at 1 deg is 10 KB)."""


@dataclass
class _TableRows:
    """Parsed cells of a polar table: values per column, and each row's number and line."""

    values: dict[str, list[float]] = field(default_factory=lambda: {c: [] for c in TABLE_COLUMNS})
    rows: list[tuple[int, int]] = field(default_factory=list)  # (row number, line number)

    def where(self, k: int, col: str) -> str:
        """``row N, column col (line L)`` of the k-th parsed row."""
        row, line = self.rows[k]
        return _cell(row, col, line)


def _cell(row: int, col: str, line: int) -> str:
    return f"row {row}, column {col} (line {line})"


def _read_polar_text(p: Path) -> str:
    """The table's text (a regular UTF-8 file of at most TABLE_MAX_BYTES), or a DataError."""
    try:
        return read_text_file(p, "polar table file", TABLE_MAX_BYTES)
    except ConfigError as err:
        raise DataError(err.problems) from None


def _check_header(p: Path, header: list[str], line: int) -> list[str]:
    """Problems of the header row (at ``line``); a column's name is never quoted unless it is
    one of TABLE_COLUMNS (the file's text stays out of messages)."""
    if not any(col in header for col in TABLE_COLUMNS):
        return [
            f"{p}: header (line {line}): none of the columns {', '.join(TABLE_COLUMNS)} "
            "(not a polar table?)"
        ]
    problems: list[str] = []
    for col in TABLE_COLUMNS:
        if col not in header:
            problems.append(f"{p}: header (line {line}): missing column {col!r}")
        elif header.count(col) > 1:
            problems.append(
                f"{p}: header (line {line}): column {col!r} appears {header.count(col)} times"
            )
    for i, name in enumerate(header):
        if name not in TABLE_COLUMNS:
            problems.append(
                f"{p}: header (line {line}), column {i + 1}: unexpected column name; "
                f"allowed columns are {', '.join(TABLE_COLUMNS)}"
            )
    return problems


def _parse_cells(
    p: Path, row: list[str], index: dict[str, int], row_no: int, line: int
) -> tuple[dict[str, float], list[str]]:
    """The numbers of one data row by column, and the row's problems (no cell text quoted)."""
    parsed: dict[str, float] = {}
    problems: list[str] = []
    for col in TABLE_COLUMNS:
        cell = row[index[col]].strip()
        try:
            value = float(cell)
        except ValueError:
            what = "empty, not a number" if not cell else "not a number"
            problems.append(f"{p}: {_cell(row_no, col, line)}: {what}")
            continue
        if not math.isfinite(value):
            problems.append(f"{p}: {_cell(row_no, col, line)}: not finite (nan or inf)")
            continue
        parsed[col] = value
    for col in ("cl", "cd"):
        if col in parsed and abs(parsed[col]) > TABLE_MAX_ABS:
            problems.append(
                f"{p}: {_cell(row_no, col, line)}: {_fmt(parsed[col])} is outside "
                f"[-{_fmt(TABLE_MAX_ABS)}, {_fmt(TABLE_MAX_ABS)}]"
            )
    if "cd" in parsed and parsed["cd"] < 0.0:
        problems.append(f"{p}: {_cell(row_no, 'cd', line)}: {_fmt(parsed['cd'])} must be >= 0")
    return parsed, problems


def _read_rows(p: Path, text: str) -> tuple[_TableRows, list[str]]:
    """Parsed rows of the table text and its problems."""
    reader = csv.reader(io.StringIO(text, newline=""))
    header: list[str] | None = None
    table = _TableRows()
    problems: list[str] = []
    index: dict[str, int] = {}
    row_no, next_line = 0, 1
    try:
        for row in reader:
            line, next_line = next_line, reader.line_num + 1  # the row's first line
            blank = not "".join(row).strip()
            if header is None:
                if blank:
                    continue
                header = [h.strip() for h in row]
                problems += _check_header(p, header, line)
                if problems:
                    return table, problems
                index = {col: header.index(col) for col in TABLE_COLUMNS}
                continue
            row_no += 1
            if blank:
                continue
            where = f"row {row_no} (line {line})"
            if len(row) != len(header):
                problems.append(
                    f"{p}: {where}: {len(row)} cells, expected {len(header)} ({','.join(header)})"
                )
                continue
            parsed, bad = _parse_cells(p, row, index, row_no, line)
            problems += bad
            if "alpha_deg" in parsed:  # keep checking alpha's order even when cl/cd are bad
                for col in TABLE_COLUMNS:
                    table.values[col].append(parsed.get(col, math.nan))
                table.rows.append((row_no, line))
    except csv.Error as err:
        reason = str(err)
        if "field larger than field limit" in reason:
            reason = f"a cell longer than {csv.field_size_limit() >> 10} KiB"
        problems.append(f"{p}: line {reader.line_num}: not CSV: {reason}")
        table = _TableRows()  # read no further: the rows after it are unknown
    if header is None:
        problems.append(f"{p}: empty file (expected header {','.join(TABLE_COLUMNS)})")
    return table, problems


def _check_alpha(p: Path, table: _TableRows) -> list[str]:
    """alpha_deg strictly increasing and covering -180..180 deg."""
    alpha_deg = table.values["alpha_deg"]
    problems = [
        f"{p}: {table.where(k, 'alpha_deg')}: {_fmt(alpha_deg[k])} is not "
        f"greater than {_fmt(alpha_deg[k - 1])} (row {table.rows[k - 1][0]}); "
        "alpha_deg must be strictly increasing"
        for k in range(1, len(alpha_deg))
        if not alpha_deg[k] > alpha_deg[k - 1]
    ]
    if alpha_deg and alpha_deg[0] > -180.0 + _TABLE_ALPHA_TOL_DEG:
        problems.append(
            f"{p}: {table.where(0, 'alpha_deg')}: first value "
            f"{_fmt(alpha_deg[0])} must be <= -180 (the table must cover -180..180 deg)"
        )
    if alpha_deg and alpha_deg[-1] < 180.0 - _TABLE_ALPHA_TOL_DEG:
        problems.append(
            f"{p}: {table.where(-1, 'alpha_deg')}: last value "
            f"{_fmt(alpha_deg[-1])} must be >= 180 (the table must cover -180..180 deg)"
        )
    return problems


def load_polar_table(path: str | Path) -> PolarTable:
    """Read a CSV polar table.

    The file is comma-separated, UTF-8 (a BOM is accepted), with a header row naming exactly
    the columns ``alpha_deg``, ``cl`` and ``cd`` in any order, then one row of numbers per
    angle. Blank lines are skipped. Messages name a cell as ``row N, column C (line L)``: rows
    count after the header (header = row 0, first data row = row 1), L is the line in the file.

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    PolarTable
        With ``alpha`` converted to radians.

    Raises
    ------
    DataError
        With one line per problem, naming the file, the row and line, and the column; the
        file's text is never quoted (a header name only when it is one of the columns above):
        missing file, a folder, device or pipe, a file over 8 MiB, binary or not UTF-8 (line
        and column of the first bad byte); empty file; header with a missing, duplicated or
        extra column; not CSV (a cell over 128 KiB, a bad quote); a row with the wrong number
        of cells; a cell that is not a number or not finite; ``alpha_deg`` not strictly
        increasing or not covering -180..180 (first <= -180, last >= 180, within 1e-9 deg);
        ``|cl|`` or ``|cd|`` above 10; ``cd`` below 0. At most 25 problems are listed, then a
        count of the rest.
    """
    p = Path(path)
    text = _read_polar_text(p)
    table, problems = _read_rows(p, text)
    if not problems and not table.rows:
        problems.append(f"{p}: no data rows after the header")
    if not problems or table.rows:
        problems += _check_alpha(p, table)
    if problems:
        extra = len(problems) - _MAX_REPORTED_PROBLEMS
        if extra > 0:
            problems = [*problems[:_MAX_REPORTED_PROBLEMS], f"{p}: ... and {extra} more problems"]
        raise DataError(problems)
    return PolarTable(
        alpha=np.radians(np.asarray(table.values["alpha_deg"], dtype=np.float64)),
        cl=np.asarray(table.values["cl"], dtype=np.float64),
        cd=np.asarray(table.values["cd"], dtype=np.float64),
        source=str(p),
    )
