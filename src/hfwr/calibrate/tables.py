"""The two CSV formats of the calibration and their validated reading.

Column names carry the unit as a suffix (docs/calibration.md):

- motor bench data (:data:`BENCH_COLUMNS`): ``throttle_pct, current_a, voltage_v`` and
  optionally ``frequency_hz``, ``torque_nm``, ``rpm`` (the motor shaft speed): one row per
  throttle setting of one motor;
- lift tests (:data:`LIFT_COLUMNS`): ``power_w, ratio, lift_g`` and optionally ``rpm``,
  ``frequency_hz``: one row per trial; repeated trials at one (power, ratio) are allowed.

:func:`read_table` validates every cell and raises :class:`hfwr.errors.DataError` with one line
that names the file, the data row (and file line) and the column, never the text of the file
(a file that is not what it should be may hold anything). Every column has a physical range
(:data:`BENCH_COLUMNS`, :data:`LIFT_COLUMNS`, docs/calibration.md); a file holds at most
:data:`MAX_ROWS` data rows. Values are kept in the units of the column names (%, A, V, Hz,
N m, rpm, W, g); the fits convert to SI.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hfwr.errors import DataError

__all__ = [
    "BENCH_COLUMNS",
    "LIFT_COLUMNS",
    "MAX_ROWS",
    "Column",
    "Table",
    "load_bench_csv",
    "load_lift_csv",
    "read_table",
    "schema_text",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]


@dataclass(frozen=True)
class Column:
    """One CSV column: its header ``name`` = ``quantity`` + ``_`` + unit suffix (lower case).

    ``minimum`` / ``maximum`` bound the values in the column's unit (``None``: unbounded);
    ``aliases`` are other words a user may head this quantity with (they get a message naming
    the expected header).
    """

    name: str
    quantity: str
    unit: str  # display unit, e.g. "A"
    required: bool
    minimum: float | None
    maximum: float | None
    description: str
    aliases: tuple[str, ...] = ()  # other words a user may head this quantity with

    @property
    def label(self) -> str:
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def range_text(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        if self.minimum is not None and self.maximum is not None:
            return f"in [{self.minimum:g}, {self.maximum:g}]{unit}"
        if self.minimum is not None:
            return f">= {self.minimum:g}{unit}"
        return "finite"


BENCH_COLUMNS: tuple[Column, ...] = (
    Column("throttle_pct", "throttle", "%", True, 0.0, 100.0, "ESC PWM duty Thr", ("thr", "pwm")),
    Column("current_a", "current", "A", True, 0.0, 1000.0, "motor current I (Eq 17)"),
    Column("voltage_v", "voltage", "V", True, 0.0, 1000.0, "motor voltage U (Eq 17)"),
    Column("frequency_hz", "frequency", "Hz", False, 0.0, 1000.0, "flapping frequency f (Eq 18)"),
    Column("torque_nm", "torque", "N m", False, 0.0, 100.0, "rotation-motor torque M (Eq 18)"),
    Column(
        "rpm",
        "rpm",
        "rpm",
        False,
        0.0,
        1e6,
        "motor shaft speed [rev/min] (DC fit, --dc)",
        ("omega", "speed"),
    ),
)
"""The columns of a motor bench CSV (``hfwr calibrate motor``), with units and physical ranges."""

LIFT_COLUMNS: tuple[Column, ...] = (
    Column("power_w", "power", "W", True, 0.0, 1e4, "total electrical power P_total"),
    Column("ratio", "ratio", "", True, 0.0, 1.0, "hybrid ratio ϑ (Eq 19)", ("theta",)),
    Column("lift_g", "lift", "g", True, 0.0, 1e5, "measured mean lift, grams-force"),
    Column("rpm", "rpm", "rpm", False, 0.0, 1e6, "rotation speed [rev/min]", ("omega", "speed")),
    Column("frequency_hz", "frequency", "Hz", False, 0.0, 1000.0, "flapping frequency f"),
)
"""The columns of a lift-test CSV (``hfwr calibrate model``), with units and physical ranges."""

MAX_ROWS = 1_000_000
"""The most data rows a calibration file may hold (reading 10⁶ rows takes about 10 s)."""


def schema_text(columns: Sequence[Column]) -> str:
    """``a_x, b_y (optional: c_z)`` for messages."""
    req = ", ".join(c.name for c in columns if c.required)
    opt = ", ".join(c.name for c in columns if not c.required)
    return f"{req} (optional: {opt})" if opt else req


@dataclass(frozen=True)
class Table:
    """Validated numeric columns of a CSV file; optional columns hold NaN where a cell is empty.

    ``lines`` are the file lines of the data rows (the header is line 1); row ``i`` (1-based)
    of the data is ``columns[...][i - 1]``.
    """

    path: str
    columns: dict[str, FloatArray]
    lines: IntArray
    ignored: tuple[str, ...] = ()

    @property
    def n_rows(self) -> int:
        return int(self.lines.size)

    def has(self, name: str) -> bool:
        """Whether the optional column ``name`` is present with at least one value."""
        col = self.columns.get(name)
        return col is not None and bool(np.any(np.isfinite(col)))

    def __getitem__(self, name: str) -> FloatArray:
        return self.columns[name]

    def where(self, row: int, column: str | None = None) -> str:
        """``file: row i (line n), column c`` for a 0-based data row index."""
        text = f"{self.path}: row {row + 1} (line {int(self.lines[row])})"
        return f"{text}, column {column}" if column else text


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _header_problem(cell: str, columns: Sequence[Column]) -> str | None:
    """A message if ``cell`` names a known quantity with another unit (or under another name)."""
    if any(cell == col.name for col in columns):
        return None
    words = [w for w in re.split(r"[_\s\[\]()/.-]+", cell) if w]
    if not words:
        return None
    head, unit = words[0], "_".join(words[1:])  # unit: only tested, never quoted
    for col in columns:
        expect = f"{col.name} [{col.unit}]" if col.unit else f"{col.name} (a fraction 0..1)"
        if head == col.quantity:
            got = "wrong unit" if unit else "no unit"
            return f"{got} for the {col.description}: expected the column {expect}"
        if head in col.aliases:
            return f"the {col.description} must be headed {expect}"
    return None


def _read_text(p: Path, name: str, kind: str, schema: str) -> str:
    """The file's text (UTF-8, a BOM dropped); DataError if missing, unreadable or blank."""
    if not p.is_file():
        raise DataError(f"{name}: no such {kind} file")
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise DataError(
            f"{name}: not a UTF-8 text file ({err.reason} at byte {err.start})"
        ) from None
    except OSError as err:
        raise DataError(f"{name}: cannot read: {err.strerror}") from None
    if not text.strip():
        raise DataError(
            f"{name}: line 1 (header): empty file; expected a CSV header with the columns {schema}"
        )
    return text


@dataclass(frozen=True)
class _Rows:
    """The CSV split into its header (as written and lower case) and its non-blank data rows."""

    raw_header: list[str]
    header: list[str]
    header_line: int
    records: list[tuple[int, list[str]]]  # (file line, cells)


def _split_rows(text: str, name: str) -> _Rows:
    """Header and data rows of a non-blank CSV text; fully blank lines are skipped."""
    reader = csv.reader(io.StringIO(text))
    header: list[str] | None = None
    raw_header: list[str] = []
    header_line = 1
    records: list[tuple[int, list[str]]] = []
    try:
        for row in reader:
            if not any(cell.strip() for cell in row):
                continue
            if header is None:
                raw_header = [cell.strip() for cell in row]
                header = [cell.lower() for cell in raw_header]
                header_line = reader.line_num
            else:
                records.append((reader.line_num, row))
    except csv.Error as err:
        raise DataError(f"{name}: line {reader.line_num}: malformed CSV: {err}") from None
    assert header is not None
    return _Rows(raw_header, header, header_line, records)


def _column_index(
    rows: _Rows, columns: Sequence[Column], name: str, schema: str
) -> tuple[dict[str, int], list[str]]:
    """(position of each known column by name, the ignored headers); DataError for a bad header."""
    raw_header, header = rows.raw_header, rows.header
    where_h = f"{name}: header (line {rows.header_line})"
    if all(_is_number(c) for c in header if c):
        raise DataError(
            f"{where_h}: the first line holds numbers, not column names; expected the columns "
            f"{schema}"
        )
    index: dict[str, int] = {}
    ignored: list[str] = []
    for j, cell in enumerate(header):
        if not cell:
            ignored.append(f"(unnamed column {j + 1})")
            continue
        if cell in index:
            raise DataError(
                f"{where_h}, column {j + 1}: duplicate column {cell} (columns {index[cell] + 1}"
                f" and {j + 1})"
            )
        problem = _header_problem(cell, columns)
        if problem:
            raise DataError(f"{where_h}, column {j + 1}: {problem}")
        if any(cell == c.name for c in columns):
            index[cell] = j
        else:
            ignored.append(raw_header[j])
    for col in columns:
        if col.required and col.name not in index:
            raise DataError(
                f"{where_h}, column {col.name}: missing column ({col.description}, "
                f"{col.unit or 'fraction'}); expected the columns {schema}"
            )
    return index, ignored


def _cell_value(cell: str, col: Column, where_c: str) -> float:
    """The number in a non-empty cell, checked finite and within the column's range."""
    try:
        x = float(cell)
    except ValueError:
        raise DataError(f"{where_c}: not a number; {col.name} must be {col.range_text()}") from None
    if not math.isfinite(x):
        raise DataError(f"{where_c}: not a finite number; {col.name} must be {col.range_text()}")
    lo, hi = col.minimum, col.maximum
    if lo is not None and x < lo:
        what = "negative" if lo == 0.0 else f"below {lo:g}"
        raise DataError(f"{where_c}: {x:g} is {what}; {col.name} must be {col.range_text()}")
    if hi is not None and x > hi:
        raise DataError(f"{where_c}: {x:g} is above {hi:g}; {col.name} must be {col.range_text()}")
    return x


def read_table(path: str | Path, columns: Sequence[Column], kind: str) -> Table:
    """Read and validate a CSV file against ``columns``; ``kind`` names the data in messages.

    Header names are matched case-insensitively; unknown columns are ignored (and listed in
    ``Table.ignored``); fully blank lines are skipped. Raises DataError naming row and column.
    """
    name = str(path)
    schema = schema_text(columns)
    rows = _split_rows(_read_text(Path(path), name, kind, schema), name)
    index, ignored = _column_index(rows, columns, name, schema)
    records = rows.records
    if not records:
        raise DataError(
            f"{name}: row 1 (line {rows.header_line + 1}): no data rows below the header; "
            f"expected rows of {schema}"
        )
    if len(records) > MAX_ROWS:
        raise DataError(
            f"{name}: {len(records):,} data rows, more than the {MAX_ROWS:,} a calibration "
            "file may hold"
        )
    values = {c.name: np.full(len(records), np.nan) for c in columns if c.name in index}
    lines = np.array([ln for ln, _ in records], dtype=int)
    for i, (ln, row) in enumerate(records):
        where_r = f"{name}: row {i + 1} (line {ln})"
        if len(row) != len(rows.header):
            raise DataError(
                f"{where_r}: {len(row)} cells but the header has {len(rows.header)} columns"
            )
        for col in columns:
            if col.name not in index:
                continue
            cell = row[index[col.name]].strip()
            where_c = f"{where_r}, column {col.name}"
            if not cell:
                if col.required:
                    raise DataError(f"{where_c}: empty cell (the column is required)")
                continue
            values[col.name][i] = _cell_value(cell, col, where_c)
    return Table(path=name, columns=values, lines=lines, ignored=tuple(ignored))


def load_bench_csv(path: str | Path) -> Table:
    """Motor bench data: ``throttle_pct, current_a, voltage_v[, frequency_hz, torque_nm, rpm]``."""
    return read_table(path, BENCH_COLUMNS, "motor bench data")


def load_lift_csv(path: str | Path) -> Table:
    """Lift tests: ``power_w, ratio, lift_g[, rpm, frequency_hz]``, one row per trial."""
    return read_table(path, LIFT_COLUMNS, "lift-test data")
