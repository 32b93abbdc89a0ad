"""Calibration against measurements: motor bench fits (Eqs 17-18) and model parameters from lift.

Two CSV formats, their column names carrying the unit as a suffix (docs/calibration.md):

- motor bench data: ``throttle_pct, current_a, voltage_v`` and optionally ``frequency_hz``,
  ``torque_nm``, ``rpm`` (the motor shaft speed): one row per throttle setting of one motor.
- lift tests: ``power_w, ratio, lift_g`` and optionally ``rpm``, ``frequency_hz``: one row per
  trial; repeated trials at one (power, ratio) are allowed.

Loading validates every cell and raises :class:`hfwr.errors.DataError` with one line that names
the file, the data row (and file line) and the column. :func:`fit_motor` fits the Eq 17 and
Eq 18 lines by ordinary least squares with standard errors, 95 % confidence intervals (t
distribution) and R²; with a measured speed, :func:`fit_dc_motor` fits the first-order DC motor
(Kv, R and, with a torque, I0; the brush drop V_b is an input) by linear least squares;
:func:`fit_model` fits chosen model parameters (``k``, ``mu_fixed``, ``mu_factor``, polar
parameters, friction, efficiency) to the measured lift with
:func:`scipy.optimize.least_squares` within bounds, its covariance from the Jacobian at the
solution, ``s² (JᵀJ)⁻¹``. :func:`config_toml` writes a whole configuration as TOML that
:func:`hfwr.config.load_config` reads back. Figures are built lazily (matplotlib imported
inside the figure functions); writing files is left to the caller.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray
from scipy import optimize, stats

from hfwr.config import Config
from hfwr.errors import ConfigError, DataError, InputError
from hfwr.output.io import toml_lines
from hfwr.physics.motor import RPM_PER_RAD_S
from hfwr.physics.power import idle_power
from hfwr.point import evaluate_points
from hfwr.readings import build_model

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

CONFIDENCE = 0.95

# --------------------------------------------------------------------------- CSV schemas


@dataclass(frozen=True)
class Column:
    """One CSV column: its header ``name`` = ``quantity`` + ``_`` + unit suffix (lower case)."""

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
    Column("current_a", "current", "A", True, 0.0, None, "motor current I (Eq 17)"),
    Column("voltage_v", "voltage", "V", True, 0.0, None, "motor voltage U (Eq 17)"),
    Column("frequency_hz", "frequency", "Hz", False, 0.0, None, "flapping frequency f (Eq 18)"),
    Column("torque_nm", "torque", "N m", False, 0.0, None, "rotation-motor torque M (Eq 18)"),
    Column(
        "rpm",
        "rpm",
        "rpm",
        False,
        0.0,
        None,
        "motor shaft speed [rev/min] (DC fit, --dc)",
        ("omega", "speed"),
    ),
)

LIFT_COLUMNS: tuple[Column, ...] = (
    Column("power_w", "power", "W", True, 0.0, None, "total electrical power P_total"),
    Column("ratio", "ratio", "", True, 0.0, 1.0, "hybrid ratio ϑ (Eq 19)", ("theta",)),
    Column("lift_g", "lift", "g", True, 0.0, None, "measured mean lift, grams-force"),
    Column("rpm", "rpm", "rpm", False, 0.0, None, "rotation speed [rev/min]", ("omega", "speed")),
    Column("frequency_hz", "frequency", "Hz", False, 0.0, None, "flapping frequency f"),
)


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
    head, unit = words[0], "_".join(words[1:])
    for col in columns:
        expect = f"{col.name} [{col.unit}]" if col.unit else f"{col.name} (a fraction 0..1)"
        if head == col.quantity:
            got = f"wrong unit {unit!r}" if unit else "no unit"
            return f"{got} for the {col.description}: expected the column {expect}"
        if head in col.aliases:
            return f"the {col.description} must be headed {expect}"
    return None


def read_table(path: str | Path, columns: Sequence[Column], kind: str) -> Table:
    """Read and validate a CSV file against ``columns``; ``kind`` names the data in messages.

    Header names are matched case-insensitively; unknown columns are ignored (and listed in
    ``Table.ignored``); fully blank lines are skipped. Raises DataError naming row and column.
    """
    p = Path(path)
    name = str(path)
    schema = schema_text(columns)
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
    where_h = f"{name}: header (line {header_line})"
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
                f"{where_h}, column {raw_header[j]}: duplicate column (columns {index[cell] + 1}"
                f" and {j + 1})"
            )
        problem = _header_problem(cell, columns)
        if problem:
            raise DataError(f"{where_h}, column {raw_header[j]}: {problem}")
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
    if not records:
        raise DataError(
            f"{name}: row 1 (line {header_line + 1}): no data rows below the header (columns "
            f"{', '.join(raw_header)})"
        )
    values = {c.name: np.full(len(records), np.nan) for c in columns if c.name in index}
    lines = np.array([ln for ln, _ in records], dtype=int)
    for i, (ln, row) in enumerate(records):
        where_r = f"{name}: row {i + 1} (line {ln})"
        if len(row) != len(header):
            raise DataError(f"{where_r}: {len(row)} cells but the header has {len(header)} columns")
        for col in columns:
            if col.name not in index:
                continue
            cell = row[index[col.name]].strip()
            where_c = f"{where_r}, column {col.name}"
            if not cell:
                if col.required:
                    raise DataError(f"{where_c}: empty cell (the column is required)")
                continue
            try:
                x = float(cell)
            except ValueError:
                raise DataError(f"{where_c}: {cell!r} is not a number") from None
            if not math.isfinite(x):
                raise DataError(f"{where_c}: {cell!r} is not a finite number")
            lo, hi = col.minimum, col.maximum
            if lo is not None and x < lo:
                what = "negative" if lo == 0.0 else f"below {lo:g}"
                raise DataError(
                    f"{where_c}: {cell} is {what}; {col.name} must be {col.range_text()}"
                )
            if hi is not None and x > hi:
                raise DataError(
                    f"{where_c}: {cell} is above {hi:g}; {col.name} must be {col.range_text()}"
                )
            values[col.name][i] = x
    return Table(path=name, columns=values, lines=lines, ignored=tuple(ignored))


def load_bench_csv(path: str | Path) -> Table:
    """Motor bench data: ``throttle_pct, current_a, voltage_v[, frequency_hz, torque_nm, rpm]``."""
    return read_table(path, BENCH_COLUMNS, "motor bench data")


def load_lift_csv(path: str | Path) -> Table:
    """Lift tests: ``power_w, ratio, lift_g[, rpm, frequency_hz]``, one row per trial."""
    return read_table(path, LIFT_COLUMNS, "lift-test data")


# --------------------------------------------------------------------------- motor fit


def _t_quantile(dof: int, confidence: float = CONFIDENCE) -> float:
    return float(stats.t.ppf(0.5 + confidence / 2.0, dof))


@dataclass(frozen=True)
class LineFit:
    """Least-squares line ``y = slope * throttle + offset`` with its uncertainties.

    ``offset_fixed``: the unconstrained offset came out negative but consistent with zero, so
    the line was refitted through the origin (offset 0, no standard error).
    """

    quantity: str
    column: str
    unit: str
    slope_field: str
    offset_field: str
    slope: float
    offset: float
    slope_stderr: float
    offset_stderr: float | None
    slope_ci95: tuple[float, float]
    offset_ci95: tuple[float, float]
    r2: float
    rmse: float
    n: int
    dof: int
    offset_fixed: bool
    throttle: FloatArray
    measured: FloatArray
    lines: IntArray

    @property
    def fitted(self) -> FloatArray:
        return self.slope * self.throttle + self.offset

    @property
    def residuals(self) -> FloatArray:
        """fitted - measured, per row."""
        return self.fitted - self.measured

    def to_dict(self) -> dict[str, Any]:
        return {
            "column": self.column,
            "unit": self.unit,
            "slope": self.slope,
            "slope_stderr": self.slope_stderr,
            "slope_ci95": list(self.slope_ci95),
            "offset": self.offset,
            "offset_stderr": self.offset_stderr,
            "offset_ci95": list(self.offset_ci95),
            "offset_fixed_at_zero": self.offset_fixed,
            "r2": self.r2,
            "rmse": self.rmse,
            "n": self.n,
            "dof": self.dof,
            "fields": {self.slope_field: self.slope, self.offset_field: self.offset},
            "residuals": [
                {"line": int(ln), "throttle_pct": t, "measured": m, "fitted": f, "residual": r}
                for ln, t, m, f, r in zip(
                    self.lines,
                    self.throttle,
                    self.measured,
                    self.fitted,
                    self.residuals,
                    strict=True,
                )
            ],
        }


# quantity -> (column, unit, slope field, offset field)
MOTOR_LINES: dict[str, tuple[str, str, str, str]] = {
    "current": ("current_a", "A", "current_slope_a_per_pct", "current_offset_a"),
    "voltage": ("voltage_v", "V", "voltage_slope_v_per_pct", "voltage_offset_v"),
    "frequency": ("frequency_hz", "Hz", "frequency_slope_hz_per_pct", "frequency_offset_hz"),
    "torque": ("torque_nm", "N m", "torque_slope_nm_per_pct", "torque_offset_nm"),
}


def fit_line(data: Table, quantity: str) -> LineFit:
    """Fit Eq 17/18's line for ``quantity`` (current, voltage, frequency, torque) to ``data``.

    Rows with an empty cell in the quantity's column are left out. Raises DataError for fewer
    than 3 rows or fewer than 2 distinct throttles, a slope <= 0, or an offset significantly
    below zero (the model needs ``offset >= 0``); a negative offset within its 95 % interval of
    zero is refitted through the origin.
    """
    column, unit, slope_field, offset_field = MOTOR_LINES[quantity]
    y_all = data[column]
    ok = np.isfinite(y_all)
    x, y, lines = data["throttle_pct"][ok], y_all[ok], data.lines[ok]
    n = int(x.size)
    where = f"{data.path}, column {column}"
    if n < 3:
        raise DataError(
            f"{where}: {n} rows with a value, a line fit with standard errors needs at least 3"
        )
    if np.ptp(x) <= 0.0:
        raise DataError(
            f"{where}: every row has throttle_pct = {x[0]:g}; a line needs two throttles"
        )
    design = np.column_stack([x, np.ones(n)])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    slope, offset = float(coef[0]), float(coef[1])
    dof = n - 2
    resid = y - design @ coef
    s2 = float(resid @ resid) / dof
    cov = s2 * np.linalg.inv(design.T @ design)
    se_slope, se_offset = math.sqrt(max(cov[0, 0], 0.0)), math.sqrt(max(cov[1, 1], 0.0))
    tq = _t_quantile(dof)
    offset_fixed = False
    scale = float(np.max(np.abs(y))) or 1.0
    if offset < 0.0:
        if -offset > max(tq * se_offset, 1e-9 * scale):
            raise DataError(
                f"{where}: fitted offset {offset:.4g} {unit} (± {se_offset:.2g}) at throttle 0 "
                f"is negative; the model needs motors.{offset_field} >= 0 (check the data or "
                "the throttle calibration)"
            )
        # consistent with zero: the least-squares line with offset >= 0 goes through the origin
        offset_fixed = True
        slope = float(x @ y / (x @ x))
        offset = 0.0
        dof = n - 1
        resid = y - slope * x
        s2 = float(resid @ resid) / dof
        se_slope = math.sqrt(s2 / float(x @ x))
        tq = _t_quantile(dof)
    if slope <= 0.0:
        raise DataError(
            f"{where}: fitted slope {slope:.4g} {unit}/% is not positive; the model needs "
            f"motors.{slope_field} > 0"
        )
    resid = y - (slope * x + offset)
    ssr = float(resid @ resid)
    sst = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - ssr / sst if sst > 0 else float("nan")
    return LineFit(
        quantity=quantity,
        column=column,
        unit=unit,
        slope_field=slope_field,
        offset_field=offset_field,
        slope=slope,
        offset=offset,
        slope_stderr=se_slope,
        offset_stderr=None if offset_fixed else se_offset,
        slope_ci95=(slope - tq * se_slope, slope + tq * se_slope),
        offset_ci95=(0.0, 0.0)
        if offset_fixed
        else (offset - tq * se_offset, offset + tq * se_offset),
        r2=r2,
        rmse=math.sqrt(ssr / n),
        n=n,
        dof=dof,
        offset_fixed=offset_fixed,
        throttle=x,
        measured=y,
        lines=lines,
    )


# --------------------------------------------------------------------------- DC motor fit

#: how ``voltage_v`` is read by the DC fit: at the motor terminals (the fitted resistance is the
#: winding's), or as the averaged source voltage D V_s ahead of the source/ESC resistance R_s
#: (the fitted resistance is R + R_s).
VOLTAGE_AT = ("terminals", "source")
#: where ``torque_nm`` is measured: at the rotation motor's gear output (Eq 18's rotor torque M;
#: referred to the motor shaft through the ``[motor]`` rotation gear), or at the motor shaft.
TORQUE_AT = ("rotor", "motor")


@dataclass(frozen=True)
class Estimate:
    """A fitted value with its standard error (1 s.e.) and 95 % confidence interval."""

    value: float
    stderr: float
    ci95: tuple[float, float]
    unit: str

    def covers(self, x: float) -> bool:
        return self.ci95[0] <= x <= self.ci95[1]

    def to_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "stderr": self.stderr,
            "ci95": list(self.ci95),
            "unit": self.unit,
        }


def _ols(design: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, int]:
    """Least squares ``y = design @ coef``: (coef, covariance s² (XᵀX)⁻¹, residuals y - Xc, dof)."""
    coef = np.asarray(np.linalg.lstsq(design, y, rcond=None)[0], dtype=float)
    resid = np.asarray(y - design @ coef, dtype=float)
    dof = int(y.size - design.shape[1])
    s2 = float(resid @ resid) / dof
    cov = np.asarray(s2 * np.linalg.inv(design.T @ design), dtype=float)
    return coef, cov, resid, dof


def _r2(y: FloatArray, resid: FloatArray) -> float:
    sst = float(np.sum((y - y.mean()) ** 2))
    return 1.0 - float(resid @ resid) / sst if sst > 0 else float("nan")


@dataclass(frozen=True)
class DCMotorFit:
    """First-order DC motor (Drela's motor1 with a brush drop,
    :mod:`hfwr.physics.motor`) fitted to bench
    data with speed.

    Voltage equation, rows with ``rpm``: ``U - V_b = R I + omega_m / Kv`` (no intercept), linear
    in (R, 1/Kv), ``omega_m = rpm * pi / 30`` the motor shaft speed, V_b the brush contact drop
    (``brush_drop_v``, an input, not fitted: on a throttle sweep along one load the current and
    the speed lie on one straight line, so V_b cannot be told from R and Kv;
    ``brush_sensitivity`` gives how the fitted R and Kv move with it). ``resistance`` is the winding
    resistance if ``voltage_at == "terminals"``, winding plus source (R + R_s) if ``"source"``.
    ``kv`` [rpm/V] is ``30 / (pi b)`` for the fitted ``b = 1/Kv`` [V s/rad]; its interval is
    ``b``'s t interval mapped through ``1/b`` (exact, not symmetric), its standard error the
    delta-method ``30 se_b / (pi b²)``.

    Current equation, rows with ``torque_nm`` (if any): ``I = I0 + Kv Q_m`` with the motor
    shaft torque ``Q_m = (torque + Q_f) / (N eta)``: its slope is a second Kv estimate
    (``kv_torque``), its intercept the no-load current ``no_load_current``. ``kv_consistency``
    compares the two Kv estimates.
    """

    data: Table
    voltage_at: str
    gear_ratio: float
    gear_efficiency: float
    friction_torque_nm: float
    kv: Estimate  # rpm/V, from the voltage equation (the speed)
    resistance: Estimate  # ohm
    correlation: float  # between R and 1/Kv in the voltage fit
    voltage_r2: float
    voltage_rmse_v: float
    voltage_n: int
    voltage_dof: int
    current_a: FloatArray  # rows of the voltage fit
    motor_omega_rad_s: FloatArray
    voltage_v: FloatArray
    voltage_lines: IntArray
    voltage_fitted_v: FloatArray
    kv_torque: Estimate | None = None  # rpm/V, from the current-torque line
    no_load_current: Estimate | None = None  # A
    current_r2: float | None = None
    current_rmse_a: float | None = None
    current_n: int = 0
    current_dof: int = 0
    torque_nm: FloatArray | None = None  # rows of the current fit (as measured)
    motor_torque_nm: FloatArray | None = None  # Q_m = (torque + Q_f) / (N eta)
    measured_current_a: FloatArray | None = None
    current_lines: IntArray | None = None
    current_fitted_a: FloatArray | None = None
    kv_consistency: dict[str, Any] | None = None
    identifiable: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    brush_drop_v: float = 0.0  # V, assumed (not fitted)
    #: d(R)/d(V_b) [ohm/V] and d(Kv)/d(V_b) [rpm/V per V] of the voltage fit (exact: linear)
    brush_sensitivity: tuple[float, float] = (0.0, 0.0)

    @property
    def kv_rad_s_per_v(self) -> float:
        """The voltage-equation Kv in rad/s/V (what :class:`hfwr.physics.motor.DCMotor` takes)."""
        return self.kv.value / RPM_PER_RAD_S

    def to_dict(self) -> dict[str, Any]:
        params: dict[str, Any] = {
            "kv_rpm_per_v": {
                **self.kv.to_dict(),
                "from": "voltage equation U = R I + V_b + omega_m/Kv (speed)",
            },
            "resistance_ohm": {
                **self.resistance.to_dict(),
                "from": "voltage equation U = R I + V_b + omega_m/Kv",
                "meaning": "winding resistance R"
                if self.voltage_at == "terminals"
                else "winding + source resistance R + R_s",
            },
            "kv_torque_rpm_per_v": None,
            "no_load_current_a": None,
        }
        if self.kv_torque is not None and self.no_load_current is not None:
            params["kv_torque_rpm_per_v"] = {
                **self.kv_torque.to_dict(),
                "from": "current equation I = I0 + Kv Q_m (torque)",
            }
            params["no_load_current_a"] = {
                **self.no_load_current.to_dict(),
                "from": "current equation I = I0 + Kv Q_m (torque)",
            }
        voltage_rows = [
            {
                "line": int(ln),
                "current_a": i,
                "rpm": w * RPM_PER_RAD_S,
                "measured_voltage_v": u,
                "fitted_voltage_v": f,
                "residual_v": f - u,
            }
            for ln, i, w, u, f in zip(
                self.voltage_lines,
                self.current_a,
                self.motor_omega_rad_s,
                self.voltage_v,
                self.voltage_fitted_v,
                strict=True,
            )
        ]
        current_fit: dict[str, Any] | None = None
        if (
            self.torque_nm is not None
            and self.motor_torque_nm is not None
            and self.measured_current_a is not None
            and self.current_lines is not None
            and self.current_fitted_a is not None
        ):
            current_fit = {
                "equation": "I = I0 + Kv Q_m, Q_m = (torque_nm + Q_f) / (N eta)",
                "r2": self.current_r2,
                "rmse_a": self.current_rmse_a,
                "n": self.current_n,
                "dof": self.current_dof,
                "residuals": [
                    {
                        "line": int(ln),
                        "torque_nm": q,
                        "motor_torque_nm": qm,
                        "measured_current_a": i,
                        "fitted_current_a": f,
                        "residual_a": f - i,
                    }
                    for ln, q, qm, i, f in zip(
                        self.current_lines,
                        self.torque_nm,
                        self.motor_torque_nm,
                        self.measured_current_a,
                        self.current_fitted_a,
                        strict=True,
                    )
                ],
            }
        return {
            "model": "first-order DC motor (motor1 with a brush drop): U = R I + V_b + omega_m/Kv, "
            "I = I0 + Kv Q_m",
            "voltage_at": self.voltage_at,
            "brush_drop_v": {
                "value": self.brush_drop_v,
                "fitted": False,
                "from": "assumed (motor.brush_drop_v of the base configuration): not identified "
                "by a throttle sweep along one load",
                "d_resistance_ohm_per_v": self.brush_sensitivity[0],
                "d_kv_rpm_per_v_per_v": self.brush_sensitivity[1],
            },
            "gear": {
                "ratio": self.gear_ratio,
                "efficiency": self.gear_efficiency,
                "friction_torque_nm": self.friction_torque_nm,
            },
            "parameters": params,
            "voltage_fit": {
                "equation": "U - V_b = R I + omega_m / Kv, omega_m = rpm * pi / 30, "
                f"V_b = {self.brush_drop_v:g} V fixed",
                "r2": self.voltage_r2,
                "rmse_v": self.voltage_rmse_v,
                "n": self.voltage_n,
                "dof": self.voltage_dof,
                "correlation_r_inv_kv": self.correlation,
                "residuals": voltage_rows,
            },
            "current_fit": current_fit,
            "kv_consistency": self.kv_consistency,
            "identifiable": list(self.identifiable),
            "confidence": CONFIDENCE,
            "warnings": list(self.warnings),
        }


def fit_dc_motor(
    data: Table,
    gear_ratio: float = 1.0,
    gear_efficiency: float = 1.0,
    friction_torque_nm: float = 0.0,
    voltage_at: str = "terminals",
    brush_drop_v: float = 0.0,
) -> DCMotorFit:
    """Fit the first-order DC motor to bench rows with ``rpm`` (the motor shaft speed).

    ``U - V_b = R I + omega_m / Kv`` over the rows with ``rpm`` gives R and Kv
    (``U = voltage_v``, ``I = current_a``, ``omega_m = rpm * pi / 30``, V_b = ``brush_drop_v``
    the brush contact drop, held fixed: a bench sweeping the throttle along one load puts the
    current and the speed on one straight line, I = alpha + beta omega_m, and then
    (R, V_b, 1/Kv) and (R - c/alpha, V_b + c, 1/Kv + c beta/alpha) fit the voltage equally
    well for any c; R and V_b separate only with a current that varies at a given speed, or a
    speed that varies at a given current. The fit reports the exact sensitivity of R and Kv to
    the assumed V_b instead); if ``torque_nm`` is measured,
    ``I = I0 + Kv Q_m`` over its rows, with ``Q_m = (torque_nm + friction_torque_nm) /
    (gear_ratio * gear_efficiency)`` (the torque referred to the motor shaft; the defaults take
    it as measured at the motor shaft), gives I0 and a second Kv. Without a torque I0 is not
    identifiable and is not fitted (``identifiable`` says so). Ordinary least squares with
    standard errors ``s² (XᵀX)⁻¹``, 95 % t intervals and R² (``1 - SSR / SST``, SST about the
    mean). Raises DataError for fewer than 3 rows, a current proportional to the speed (R and
    Kv then cannot be separated), or a non-positive R or 1/Kv.
    """
    if voltage_at not in VOLTAGE_AT:
        raise InputError(f"voltage_at = {voltage_at!r}: allowed values are {', '.join(VOLTAGE_AT)}")
    bad_gear = [
        f"{name} = {value!r} must be {rule}"
        for name, value, ok, rule in (
            ("gear_ratio", gear_ratio, math.isfinite(gear_ratio) and gear_ratio > 0, "> 0"),
            (
                "gear_efficiency",
                gear_efficiency,
                math.isfinite(gear_efficiency) and 0 < gear_efficiency <= 1,
                "in (0, 1]",
            ),
            (
                "friction_torque_nm",
                friction_torque_nm,
                math.isfinite(friction_torque_nm) and friction_torque_nm >= 0,
                ">= 0",
            ),
        )
        if not ok
    ]
    if not (math.isfinite(brush_drop_v) and brush_drop_v >= 0):
        bad_gear.append(f"brush_drop_v = {brush_drop_v!r} must be >= 0")
    if bad_gear:
        raise InputError(bad_gear)
    where = f"{data.path}, column rpm"
    if not data.has("rpm"):
        raise DataError(
            f"{where}: no motor shaft speed; the DC motor fit needs an rpm column with values"
        )
    ok = np.isfinite(data["rpm"])
    current, voltage = data["current_a"][ok], data["voltage_v"][ok]
    omega_m = data["rpm"][ok] / RPM_PER_RAD_S
    lines = data.lines[ok]
    n = int(ok.sum())
    if n < 3:
        raise DataError(
            f"{where}: {n} rows with a value; U = R I + omega_m/Kv with standard errors needs at "
            "least 3"
        )
    design = np.column_stack([current, omega_m])
    norms = np.linalg.norm(design, axis=0)
    if np.any(norms == 0.0):
        what = "current_a" if norms[0] == 0.0 else "rpm"
        raise DataError(f"{data.path}, column {what}: every row is 0; R and Kv cannot be fitted")
    sing = np.linalg.svd(design / norms, compute_uv=False)
    if sing[-1] < 1e-9 * sing[0]:
        raise DataError(
            f"{where}: rpm is proportional to current_a over the {n} rows, so U = R I + "
            "omega_m/Kv cannot separate R from Kv; vary the load at a fixed voltage (or the "
            "voltage at a fixed load)"
        )
    v_b = float(brush_drop_v)
    coef, cov, resid, dof = _ols(design, voltage - v_b)
    # the fit is linear in U - V_b: d(R, b)/d(V_b) = -(X^T X)^-1 X^T 1, exactly
    sens = -np.linalg.lstsq(design, np.ones(n), rcond=None)[0]
    r_fit, b = float(coef[0]), float(coef[1])
    se_r, se_b = math.sqrt(max(cov[0, 0], 0.0)), math.sqrt(max(cov[1, 1], 0.0))
    tq = _t_quantile(dof)
    if b <= 0.0:
        raise DataError(
            f"{where}: the fitted back-emf per speed 1/Kv = {b:.4g} V s/rad (± {se_b:.2g}) is not "
            "positive; check that rpm is the motor shaft speed and voltage_v the motor voltage"
        )
    if r_fit <= 0.0:
        raise DataError(
            f"{data.path}, column current_a: the fitted resistance {r_fit:.4g} ohm (± "
            f"{se_r:.2g}) is not positive; check that voltage_v and current_a are the motor's"
        )
    b_lo, b_hi = b - tq * se_b, b + tq * se_b
    kv = Estimate(
        value=RPM_PER_RAD_S / b,
        stderr=RPM_PER_RAD_S * se_b / b**2,
        ci95=(RPM_PER_RAD_S / b_hi, RPM_PER_RAD_S / b_lo if b_lo > 0 else math.inf),
        unit="rpm/V",
    )
    resistance = Estimate(r_fit, se_r, (r_fit - tq * se_r, r_fit + tq * se_r), "ohm")
    brush_sensitivity = (float(sens[0]), float(-RPM_PER_RAD_S * sens[1] / b**2))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = float(cov[0, 1] / (se_r * se_b)) if se_r > 0 and se_b > 0 else float("nan")
    notes: list[str] = []
    warnings: list[str] = []
    if voltage_at == "terminals":
        notes.append(
            "resistance_ohm: the winding resistance R (voltage_v read at the motor terminals); "
            "the source/ESC resistance R_s lies outside the terminals and is not identifiable "
            "from these data"
        )
    else:
        notes.append(
            "resistance_ohm: the data give the winding plus source resistance R + R_s "
            f"= {r_fit:.4g} ohm (voltage_v read as the averaged source voltage D V_s ahead of "
            "R_s); winding and source cannot be separated"
        )
    notes.append(
        "supply_voltage_v is not identified (the fit uses the measured voltage, not the throttle)"
    )
    notes.append(
        f"brush_drop_v: held at V_b = {v_b:g} V, not fitted (U - V_b = R I + omega_m/Kv): along "
        "one load line the current is a straight line in the speed, and V_b then trades off "
        "exactly against R and Kv; R and V_b separate only with a current that varies at a "
        "given speed (or a speed at a given current). Each +0.01 V of V_b moves the fitted R by "
        f"{0.01 * brush_sensitivity[0]:+.4g} ohm and Kv by {0.01 * brush_sensitivity[1]:+.4g} "
        "rpm/V on these rows"
    )
    n_eta = gear_ratio * gear_efficiency
    extra: dict[str, Any] = {}
    consistency: dict[str, Any] | None = None
    if data.has("torque_nm"):
        okq = np.isfinite(data["torque_nm"])
        torque = data["torque_nm"][okq]
        q_m = (torque + friction_torque_nm) / n_eta
        i_meas = data["current_a"][okq]
        nq = int(okq.sum())
        where_q = f"{data.path}, column torque_nm"
        if nq < 3:
            raise DataError(
                f"{where_q}: {nq} rows with a value; I = I0 + Kv Q_m with standard errors needs "
                "at least 3"
            )
        if np.ptp(torque) <= 0.0:
            raise DataError(
                f"{where_q}: every row has torque_nm = {torque[0]:g}; I = I0 + Kv Q_m needs two "
                "torques"
            )
        design_q = np.column_stack([q_m, np.ones(nq)])
        coef_q, cov_q, resid_q, dof_q = _ols(design_q, i_meas)
        k, i0 = float(coef_q[0]), float(coef_q[1])
        se_k, se_i0 = math.sqrt(max(cov_q[0, 0], 0.0)), math.sqrt(max(cov_q[1, 1], 0.0))
        tq_q = _t_quantile(dof_q)
        kv_torque = Estimate(
            k * RPM_PER_RAD_S,
            se_k * RPM_PER_RAD_S,
            ((k - tq_q * se_k) * RPM_PER_RAD_S, (k + tq_q * se_k) * RPM_PER_RAD_S),
            "rpm/V",
        )
        no_load = Estimate(i0, se_i0, (i0 - tq_q * se_i0, i0 + tq_q * se_i0), "A")
        diff = kv.value - kv_torque.value
        se_diff = math.hypot(kv.stderr, kv_torque.stderr)
        z = diff / se_diff if se_diff > 0 else (0.0 if diff == 0 else math.inf)
        p_value = float(2.0 * stats.norm.sf(abs(z)))
        # agreement within the combined 95 % normal interval (or to rounding, for exact data)
        consistent = bool(
            abs(z) <= stats.norm.ppf(0.5 + CONFIDENCE / 2.0) or abs(diff) <= 1e-9 * kv.value
        )
        implied = n_eta * kv.value / kv_torque.value if kv_torque.value > 0 else math.nan
        consistency = {
            "kv_rpm_per_v": kv.value,
            "kv_torque_rpm_per_v": kv_torque.value,
            "difference_rpm_per_v": diff,
            "difference_stderr_rpm_per_v": se_diff,
            "relative_difference": diff / kv.value,
            "z": z,
            "p_value": p_value,
            "consistent": consistent,
            "gear_product_assumed": n_eta,
            "gear_product_implied": implied,
        }
        if not consistent:
            warnings.append(
                f"the two Kv estimates differ: {kv.value:.5g} rpm/V from the speed, "
                f"{kv_torque.value:.5g} rpm/V from the torque (z = {z:.3g}, p = {p_value:.2g}); "
                f"the torque line implies a gear product N eta = {implied:.4g} instead of "
                f"{n_eta:.4g} (check the gear ratio and efficiency, where torque_nm is "
                f"measured, and the assumed brush drop V_b = {v_b:g} V, which moves the speed's "
                "Kv)"
            )
        notes.append(
            "no_load_current_a: the intercept of I = I0 + Kv Q_m with Q_m = (torque_nm + "
            f"{friction_torque_nm:g} N m) / ({gear_ratio:g} * {gear_efficiency:g}); it is I0 "
            "only if the gear ratio, efficiency and friction are right (the data fix the free "
            "current I0 + Kv Q_f / (N eta), not I0 and Q_f apart)"
        )
        if n_eta != 1.0 or friction_torque_nm != 0.0:
            notes.append(
                "gear: N, eta and Q_f are inputs, not fitted; the data test only N eta, through "
                "the agreement of the two Kv estimates (kv_consistency)"
            )
        if i0 < 0.0:
            warnings.append(
                f"no_load_current_a: fitted I0 = {i0:.4g} A (± {se_i0:.2g}) is negative"
                + (
                    ", consistent with zero"
                    if i0 >= -tq_q * se_i0
                    else "; check the gear efficiency and friction"
                )
            )
        extra = {
            "kv_torque": kv_torque,
            "no_load_current": no_load,
            "current_r2": _r2(i_meas, resid_q),
            "current_rmse_a": math.sqrt(float(resid_q @ resid_q) / nq),
            "current_n": nq,
            "current_dof": dof_q,
            "torque_nm": torque,
            "motor_torque_nm": q_m,
            "measured_current_a": i_meas,
            "current_lines": data.lines[okq],
            "current_fitted_a": design_q @ coef_q,
        }
    else:
        notes.append(
            "no_load_current_a: not identifiable without torque_nm (I0 does not enter "
            "U = R I + omega_m/Kv); not fitted"
        )
    return DCMotorFit(
        data=data,
        voltage_at=voltage_at,
        gear_ratio=float(gear_ratio),
        gear_efficiency=float(gear_efficiency),
        friction_torque_nm=float(friction_torque_nm),
        kv=kv,
        resistance=resistance,
        correlation=corr,
        voltage_r2=_r2(voltage, resid),
        voltage_rmse_v=math.sqrt(float(resid @ resid) / n),
        voltage_n=n,
        voltage_dof=dof,
        current_a=current,
        motor_omega_rad_s=omega_m,
        voltage_v=voltage,
        voltage_lines=lines,
        voltage_fitted_v=design @ coef + v_b,
        kv_consistency=consistency,
        identifiable=tuple(notes),
        warnings=tuple(warnings),
        brush_drop_v=v_b,
        brush_sensitivity=brush_sensitivity,
        **extra,
    )


def dc_motor_updates(
    fit: DCMotorFit, base: Config
) -> tuple[dict[str, float], dict[str, str], tuple[str, ...]]:
    """The ``[motor]`` fields the DC fit sets: (updates by dotted field, TOML comments, notes).

    ``motor.kv_rpm_per_v`` (the voltage-equation Kv); ``motor.resistance_ohm`` = the fitted R
    (terminal voltage) or the fitted R + R_s minus the base ``motor.source_resistance_ohm``
    (source voltage); ``motor.no_load_current_a`` when a torque identifies it and its Kv agrees
    with the speed's (a negative I0 consistent with zero is written as 0; a significantly
    negative one, or one from a torque line whose Kv disagrees, is not written).
    ``motor.duty_offset`` is never fitted (the fit does not use the throttle): it stays at the
    base configuration's value, and a comment and a note say so. So does ``motor.brush_drop_v``
    (the fit holds it at the base value, :func:`fit_dc_motor`).
    """
    m = base.motor
    kv, r = fit.kv, fit.resistance
    updates: dict[str, float] = {"motor.kv_rpm_per_v": _sig(kv.value)}
    comments = {
        "motor.kv_rpm_per_v": f"fitted (DC, from the speed), ± {kv.stderr:.3g} (1 s.e.), 95 % CI "
        f"[{kv.ci95[0]:.6g}, {kv.ci95[1]:.6g}], R² = {fit.voltage_r2:.6f}, n = {fit.voltage_n}"
    }
    notes: list[str] = []
    if fit.voltage_at == "terminals":
        updates["motor.resistance_ohm"] = _sig(r.value)
        comments["motor.resistance_ohm"] = (
            f"fitted winding resistance (DC), ± {r.stderr:.3g} (1 s.e.), 95 % CI "
            f"[{r.ci95[0]:.4g}, {r.ci95[1]:.4g}]"
        )
        comments["motor.source_resistance_ohm"] = (
            "not identified by terminal-voltage data: kept from the base configuration"
        )
        notes.append(
            f"source_resistance_ohm kept from the base configuration ({m.source_resistance_ohm:g} "
            "ohm)"
        )
    else:
        winding = r.value - m.source_resistance_ohm
        if winding <= 0.0:
            raise DataError(
                f"{fit.data.path}: the fitted R + R_s = {r.value:.4g} ohm is not above the base "
                f"configuration's motor.source_resistance_ohm = {m.source_resistance_ohm:g} ohm; "
                "lower it in --config, or read voltage_v at the motor terminals"
            )
        updates["motor.resistance_ohm"] = _sig(winding)
        comments["motor.resistance_ohm"] = (
            f"fitted R + R_s = {r.value:.6g} ± {r.stderr:.3g} ohm (1 s.e.) minus "
            f"source_resistance_ohm {m.source_resistance_ohm:g} (base configuration; winding and "
            "source not separable)"
        )
        comments["motor.source_resistance_ohm"] = (
            "not identified: kept from the base configuration, subtracted from the fitted total"
        )
        notes.append(
            f"resistance_ohm = fitted R + R_s {r.value:.6g} ohm - source_resistance_ohm "
            f"{m.source_resistance_ohm:g} ohm of the base configuration = {winding:.6g} ohm"
        )
    comments["motor.duty_offset"] = (
        "not identified (the DC fit uses the measured voltage, not the throttle): kept from the "
        "base configuration"
    )
    notes.append(
        f"duty_offset kept from the base configuration (D0 = {m.duty_offset:g}): the DC fit "
        "uses the measured voltage, not the throttle, so the throttle-to-duty map "
        "D = D0 + (1 - D0) Thr/100 is not identified"
    )
    comments["motor.brush_drop_v"] = (
        "not identified by a throttle sweep along one load (it trades off against R and Kv): "
        "kept from the base configuration; the fitted R and Kv assume it"
    )
    notes.append(
        f"brush_drop_v kept from the base configuration (V_b = {m.brush_drop_v:g} V): the DC fit "
        "holds it fixed, and the fitted resistance_ohm and kv_rpm_per_v are for that V_b"
    )
    i0 = fit.no_load_current
    if i0 is None:
        comments["motor.no_load_current_a"] = (
            "not identifiable without torque_nm: kept from the base configuration"
        )
        notes.append(
            f"no_load_current_a kept from the base configuration ({m.no_load_current_a:g} A): "
            "not identifiable without torque_nm"
        )
    elif fit.kv_consistency is not None and not fit.kv_consistency["consistent"]:
        comments["motor.no_load_current_a"] = (
            f"fitted I0 = {i0.value:.4g} A not used (the two Kv estimates disagree): kept from "
            "the base configuration"
        )
        notes.append(
            f"no_load_current_a kept from the base configuration ({m.no_load_current_a:g} A): "
            "the Kv from the torque disagrees with the Kv from the speed, so the torque's "
            "referral to the motor shaft (gear ratio, efficiency, friction) or the assumed "
            "brush_drop_v is in doubt"
        )
    elif i0.value >= 0.0 or i0.covers(0.0):
        updates["motor.no_load_current_a"] = _sig(max(i0.value, 0.0))
        comments["motor.no_load_current_a"] = (
            f"fitted (DC, from the torque), ± {i0.stderr:.3g} (1 s.e.), 95 % CI "
            f"[{i0.ci95[0]:.4g}, {i0.ci95[1]:.4g}]"
            + (", negative value written as 0" if i0.value < 0.0 else "")
        )
    else:
        comments["motor.no_load_current_a"] = (
            f"fitted I0 = {i0.value:.4g} A is significantly negative: kept from the base "
            "configuration"
        )
        notes.append(
            f"no_load_current_a kept from the base configuration ({m.no_load_current_a:g} A): "
            f"the fitted I0 = {i0.value:.4g} A is significantly negative"
        )
    return updates, comments, tuple(notes)


@dataclass(frozen=True)
class MotorFit:
    """Eq 17/18 line fits of a bench file and the configuration with the fitted motors.

    With a DC fit (``fit_motor(..., dc=True)``): ``dc`` holds it, ``dc_fields`` the ``[motor]``
    fields it set in ``config``, ``dc_comments`` their TOML comments and ``dc_notes`` what was
    derived from or kept at the base configuration.
    """

    data: Table
    fits: dict[str, LineFit]
    config: Config
    kept: tuple[str, ...]  # Motors fields left at the base configuration's values
    warnings: tuple[str, ...]
    dc: DCMotorFit | None = None
    torque_at: str = "rotor"
    dc_fields: dict[str, float] = field(default_factory=dict)
    dc_comments: dict[str, str] = field(default_factory=dict)
    dc_notes: tuple[str, ...] = ()

    def dc_dict(self) -> dict[str, Any] | None:
        """The ``"dc"`` record of the JSON: the DC fit, what it wrote and what it kept."""
        if self.dc is None:
            return None
        record = self.dc.to_dict()
        written = {k.removeprefix("motor."): v for k, v in self.dc_fields.items()}
        section = self.config.motor.model_dump()
        record["torque_at"] = self.torque_at
        record["identifiable"] = [*record["identifiable"], *self.dc_notes]
        record["config_fields"] = written
        record["kept_from_config"] = [k for k in section if k not in written]
        record["motor"] = section
        return record

    def to_dict(self) -> dict[str, Any]:
        m = self.config.motors
        fields = [f for q in MOTOR_LINES.values() for f in q[2:]]
        record = {
            "data": self.data.path,
            "n_rows": self.data.n_rows,
            "ignored_columns": list(self.data.ignored),
            "fits": {q: f.to_dict() for q, f in self.fits.items()},
            "motors": {f: getattr(m, f) for f in fields},
            "kept_from_config": list(self.kept),
            "idle_power_w": idle_power(m),
            "confidence": CONFIDENCE,
            "warnings": list(self.warnings),
        }
        if self.dc is not None:
            record["dc"] = self.dc_dict()
        return record


def fit_motor(
    data: Table,
    base: Config,
    dc: bool = False,
    torque_at: str = "rotor",
    voltage_at: str = "terminals",
) -> MotorFit:
    """Fit I(Thr), U(Thr) (Eq 17) and, if measured, f(Thr), M(Thr) (Eq 18); the fitted
    coefficients replace ``base.motors``' (unmeasured lines keep the base values).

    ``dc``: also fit the first-order DC motor (:func:`fit_dc_motor`, needs ``rpm``) and set
    ``motor.kv_rpm_per_v``, ``motor.resistance_ohm`` and, when identified,
    ``motor.no_load_current_a`` (:func:`dc_motor_updates`). ``torque_at = "rotor"``: torque_nm
    is Eq 18's rotor torque, referred to the motor shaft through the base ``[motor]`` rotation
    gear (ratio, efficiency, friction); ``"motor"``: measured at the motor shaft (no gear), and
    then not Eq 18's torque, so the Eq 18 torque line is not fitted.
    """
    if torque_at not in TORQUE_AT:
        raise InputError(f"--torque-at = {torque_at!r}: allowed values are {', '.join(TORQUE_AT)}")
    if voltage_at not in VOLTAGE_AT:
        raise InputError(
            f"--voltage-at = {voltage_at!r}: allowed values are {', '.join(VOLTAGE_AT)}"
        )
    fits: dict[str, LineFit] = {}
    kept: list[str] = []
    warnings: list[str] = []
    for quantity, (column, _unit, slope_field, offset_field) in MOTOR_LINES.items():
        if quantity == "torque" and dc and torque_at == "motor" and data.has(column):
            kept += [slope_field, offset_field]
            warnings.append(
                "torque_nm is the motor shaft torque (--torque-at motor), not Eq 18's rotor "
                "torque: the Eq 18 torque line is not fitted (kept from the base configuration)"
            )
        elif quantity in ("current", "voltage") or data.has(column):
            fit = fit_line(data, quantity)
            fits[quantity] = fit
            if fit.offset_fixed:
                warnings.append(
                    f"{column}: the fitted offset was negative but within its 95 % interval of "
                    f"zero; refitted through the origin ({offset_field} = 0)"
                )
        else:
            kept += [slope_field, offset_field]
    updates: dict[str, Any] = {f"motors.{f.slope_field}": f.slope for f in fits.values()}
    updates.update({f"motors.{f.offset_field}": f.offset for f in fits.values()})
    dc_fit: DCMotorFit | None = None
    dc_fields: dict[str, float] = {}
    dc_comments: dict[str, str] = {}
    dc_notes: tuple[str, ...] = ()
    if dc:
        gear = (
            (
                base.motor.rotation_gear_ratio,
                base.motor.rotation_gear_efficiency,
                base.motor.rotation_friction_torque_nm,
            )
            if torque_at == "rotor"
            else (1.0, 1.0, 0.0)
        )
        dc_fit = fit_dc_motor(
            data, *gear, voltage_at=voltage_at, brush_drop_v=base.motor.brush_drop_v
        )
        dc_fields, dc_comments, dc_notes = dc_motor_updates(dc_fit, base)
        updates.update(dc_fields)
        warnings += [f"DC fit: {w}" for w in dc_fit.warnings]
    try:
        cfg = base.with_updates(updates)
    except ConfigError as err:
        raise DataError(
            [
                f"{data.path}: the fitted motors are not a valid configuration: {p}"
                for p in err.problems
            ]
        ) from None
    return MotorFit(
        data=data,
        fits=fits,
        config=cfg,
        kept=tuple(kept),
        warnings=tuple(warnings),
        dc=dc_fit,
        torque_at=torque_at,
        dc_fields=dc_fields,
        dc_comments=dc_comments,
        dc_notes=dc_notes,
    )


# --------------------------------------------------------------------------- model fit


@dataclass(frozen=True)
class FitParameter:
    """A fittable model parameter: its config field, default bounds and hard limits."""

    name: str
    field: str
    lower: float
    upper: float
    limit_lower: float
    limit_upper: float
    unit: str
    description: str


PARAMETERS: dict[str, FitParameter] = {
    p.name: p
    for p in (
        FitParameter("k", "pitch.k", 0.0, 0.99, 0.0, 1.0, "1", "pitch stepping fraction (Eq 12)"),
        FitParameter(
            "mu_factor", "cycle.mu_factor", 0.05, 0.95, 0.01, 0.99, "1", "Eq 25 empirical factor"
        ),
        FitParameter(
            "mu_fixed",
            "cycle.mu_fixed",
            0.05,
            0.95,
            0.01,
            0.99,
            "1",
            "kinematic upstroke fraction (weight reading)",
        ),
        FitParameter(
            "cl_max", "aero.cl_max", 0.1, 5.0, 0.01, 10.0, "1", "sinusoidal polar C_L max"
        ),
        FitParameter("cd0", "aero.cd0", 0.0, 2.0, 0.0, 10.0, "1", "sinusoidal polar C_D at 0 deg"),
        FitParameter(
            "cd90", "aero.cd90", 0.5, 6.0, 0.0, 10.0, "1", "sinusoidal polar C_D at 90 deg"
        ),
        FitParameter(
            "friction",
            "motors.friction_torque_nm",
            0.0,
            0.05,
            0.0,
            1.0,
            "N m",
            "bearing friction torque",
        ),
        FitParameter(
            "efficiency",
            "motors.efficiency",
            0.05,
            1.0,
            0.01,
            1.0,
            "1",
            "motor efficiency eta (shaft <= eta * electrical power)",
        ),
    )
}


def _config_value(cfg: Config, dotted: str) -> float:
    obj: Any = cfg
    for part in dotted.split("."):
        obj = getattr(obj, part)
    return float(obj)


def parse_parameters(text: str | Sequence[str]) -> list[str]:
    """Parameter names from ``"k,mu_fixed"`` (or a list); config field names are accepted too."""
    items = [s.strip() for s in text.split(",")] if isinstance(text, str) else list(text)
    items = [s for s in items if s]
    by_field = {p.field: p.name for p in PARAMETERS.values()}
    names: list[str] = []
    for item in items:
        key = item.lower()
        name = key if key in PARAMETERS else by_field.get(key)
        if name is None:
            raise InputError(
                f"--fit: unknown parameter {item!r}; choose from {', '.join(PARAMETERS)}"
            )
        if name in names:
            raise InputError(f"--fit: parameter {name!r} given twice")
        names.append(name)
    if not names:
        raise InputError(f"--fit: no parameters given; choose from {', '.join(PARAMETERS)}")
    return names


def parse_assignments(text: str | None, option: str, ranges: bool = False) -> dict[str, Any]:
    """``"k=0.8,mu_fixed=0.4"`` (or with ``ranges``: ``"k=0.5:0.99"``) to a dict by name."""
    out: dict[str, Any] = {}
    if not text:
        return out
    for item in text.split(","):
        if not item.strip():
            continue
        key, sep, value = item.partition("=")
        if not sep:
            form = "name=low:high" if ranges else "name=value"
            raise InputError(f"{option}: {item.strip()!r} is not {form}")
        name = parse_parameters([key.strip()])[0]
        try:
            if ranges:
                lo, colon, hi = value.partition(":")
                if not colon:
                    raise ValueError
                out[name] = (float(lo), float(hi))
            else:
                out[name] = float(value)
        except ValueError:
            form = "name=low:high" if ranges else "name=value"
            raise InputError(f"{option}: {item.strip()!r} is not {form} with numbers") from None
    return out


@dataclass(frozen=True)
class Prediction:
    """Model predictions at the rows of a lift file."""

    lift_g: FloatArray
    feasible: NDArray[np.bool_]
    reason: NDArray[np.str_]
    rpm: FloatArray
    frequency_hz: FloatArray
    mu_converged: bool = True
    guess: tuple[FloatArray, FloatArray] | None = None  # (Omega, v_i) of the unique points


def _check_powers(cfg: Config, data: Table) -> None:
    p_idle = idle_power(cfg.motors)
    bad = np.flatnonzero(data["power_w"] <= p_idle)
    if bad.size:
        i = int(bad[0])
        raise DataError(
            f"{data.where(i, 'power_w')}: {data['power_w'][i]:g} W does not exceed {p_idle:.4g} W, "
            "what both motors draw at zero throttle (Eq 17)"
        )


def predict_lift(
    cfg: Config, data: Table, guess: tuple[FloatArray, FloatArray] | None = None
) -> Prediction:
    """Predicted lift [g] at each row's (power_w, ratio), one model build and one batch.

    Weight reading: :func:`hfwr.point.evaluate_points` at ``mu = cycle.mu_fixed`` (the sweep's
    physical lift), warm-started from ``guess`` (a previous Prediction's ``guess``) if given.
    Kinematic reading: the Eq 25 fixed point over the grid of the file's powers x ratios
    (:func:`hfwr.analysis.sweeps.solve_sweep`), Eq 25 normalising over the file's ratios.
    """
    _check_powers(cfg, data)
    model = build_model(cfg)
    power, ratio = data["power_w"], data["ratio"]
    if cfg.readings.mu_coupling == "weight":
        pairs = np.column_stack([power, ratio])
        uniq, inverse = np.unique(pairs, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        b = evaluate_points(model, uniq[:, 0], uniq[:, 1], cfg.cycle.mu_fixed, guess=guess)
        mu_ok = True
    else:
        from hfwr.analysis.sweeps import solve_sweep

        pu, pi = np.unique(power, return_inverse=True)
        ru, ri = np.unique(ratio, return_inverse=True)
        if ru.size < 2:
            raise DataError(
                f"{data.path}, column ratio: the kinematic reading needs at least two hybrid "
                "ratios (Eq 25 normalises over them)"
            )
        sol = solve_sweep(model, pu, ru)
        b = sol.batch
        inverse = pi.ravel() * ru.size + ri.ravel()
        mu_ok = sol.mu_solution.converged if sol.mu_solution is not None else True
    omega = b.equilibrium.omega
    return Prediction(
        lift_g=np.asarray(b.lift_g, float)[inverse],
        feasible=np.asarray(b.feasible)[inverse],
        reason=np.asarray(b.reason)[inverse],
        rpm=np.asarray(omega * 60.0 / (2.0 * math.pi), float)[inverse],
        frequency_hz=np.asarray(b.split.frequency_hz, float)[inverse],
        mu_converged=mu_ok,
        guess=(b.equilibrium.omega.copy(), b.equilibrium.v_i.copy()),
    )


@dataclass(frozen=True)
class ModelFit:
    """Fitted model parameters with 95 % confidence intervals, and the per-row residuals."""

    data: Table
    names: tuple[str, ...]
    fields: tuple[str, ...]
    start: FloatArray
    values: FloatArray
    stderr: FloatArray  # NaN where not identifiable
    ci_low: FloatArray
    ci_high: FloatArray
    lower: FloatArray
    upper: FloatArray
    at_bound: NDArray[np.bool_]
    correlation: FloatArray
    prediction: Prediction
    start_prediction: Prediction
    residual_std_g: float
    rmse_g: float
    r2: float
    dof: int
    nfev: int
    success: bool
    message: str
    replicate_std_g: float | None
    config: Config
    warnings: tuple[str, ...] = field(default_factory=tuple)

    @property
    def residuals_g(self) -> FloatArray:
        """predicted - measured lift per row [g]."""
        return self.prediction.lift_g - self.data["lift_g"]

    def to_dict(self) -> dict[str, Any]:
        d = self.data
        params = {}
        for i, name in enumerate(self.names):
            params[name] = {
                "field": self.fields[i],
                "value": self.values[i],
                "start": self.start[i],
                "stderr": self.stderr[i],
                "ci95": [self.ci_low[i], self.ci_high[i]],
                "bounds": [self.lower[i], self.upper[i]],
                "at_bound": bool(self.at_bound[i]),
            }
        rows = []
        pred = self.prediction
        for i in range(d.n_rows):
            rec: dict[str, Any] = {
                "row": i + 1,
                "line": int(d.lines[i]),
                "power_w": d["power_w"][i],
                "ratio": d["ratio"][i],
                "lift_g": d["lift_g"][i],
                "predicted_lift_g": pred.lift_g[i],
                "residual_g": self.residuals_g[i],
                "efficiency_g_per_w": d["lift_g"][i] / d["power_w"][i],
                "predicted_efficiency_g_per_w": pred.lift_g[i] / d["power_w"][i],
                "feasible": bool(pred.feasible[i]),
                "reason": str(pred.reason[i]),
            }
            if d.has("rpm"):
                rec["rpm"] = d["rpm"][i]
                rec["predicted_rpm"] = pred.rpm[i]
            if d.has("frequency_hz"):
                rec["frequency_hz"] = d["frequency_hz"][i]
                rec["predicted_frequency_hz"] = pred.frequency_hz[i]
            rows.append(rec)
        return {
            "data": d.path,
            "n_rows": d.n_rows,
            "n_points": int(
                np.unique(np.column_stack([d["power_w"], d["ratio"]]), axis=0).shape[0]
            ),
            "ignored_columns": list(d.ignored),
            "readings": self.config.readings.model_dump(),
            "parameters": params,
            "correlation": {
                "names": list(self.names),
                "matrix": self.correlation,
            },
            "metrics": {
                "rmse_g": self.rmse_g,
                "r2": self.r2,
                "residual_std_g": self.residual_std_g,
                "start_rmse_g": float(
                    np.sqrt(np.mean((self.start_prediction.lift_g - d["lift_g"]) ** 2))
                ),
                "replicate_std_g": self.replicate_std_g,
                "dof": self.dof,
                "nfev": self.nfev,
                "success": self.success,
                "message": self.message,
                "confidence": CONFIDENCE,
            },
            "residuals": rows,
            "warnings": list(self.warnings),
        }


def _replicate_std(data: Table) -> float | None:
    """Pooled standard deviation of repeated trials at one (power, ratio) [g], if any repeat."""
    pairs = np.column_stack([data["power_w"], data["ratio"]])
    _, inv, counts = np.unique(pairs, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    dof = int(np.sum(counts - 1))
    if dof == 0:
        return None
    y = data["lift_g"]
    means = np.bincount(inv, weights=y) / counts
    ss = float(np.sum((y - means[inv]) ** 2))
    return math.sqrt(ss / dof)


def _check_identifiable(cfg: Config, names: Sequence[str]) -> None:
    why: list[str] = []
    for name in names:
        if name == "mu_factor" and cfg.readings.mu_coupling == "weight":
            why.append(
                "mu_factor: under readings.mu_coupling = 'weight' Eq 25's mu only weights Eq 23's "
                "coefficient C_Z, not the physical lift, so lift data cannot fit it; fit mu_fixed, "
                "or use mu_coupling = 'kinematic' in --config"
            )
        if name == "mu_fixed" and cfg.readings.mu_coupling == "kinematic":
            why.append(
                "mu_fixed: under readings.mu_coupling = 'kinematic' mu comes from Eq 25's fixed "
                "point, mu_fixed is only its start; fit mu_factor instead"
            )
        if name in ("cl_max", "cd0", "cd90") and cfg.aero.polar != "sinusoidal":
            why.append(
                f"{name}: only the sinusoidal polar uses it, the configuration has aero.polar = "
                f"{cfg.aero.polar!r}; set aero.polar = 'sinusoidal' in --config"
            )
    if why:
        raise InputError(why)


def fit_model(
    cfg: Config,
    data: Table,
    names: Sequence[str],
    start: Mapping[str, float] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    max_nfev: int = 200,
    diff_step: float = 1e-3,
) -> ModelFit:
    """Fit ``names`` (keys of :data:`PARAMETERS`) to the measured lift by bounded least squares.

    Residual per row: predicted lift at (power_w, ratio) minus measured lift [g]. Parameters are
    scaled to [0, 1] over their bounds, so ``diff_step`` is a fraction of each bound interval
    (the model's lift has small kinks from its time sampling; a step of 1e-3 of the range steps
    over them). Start values: ``start``, else the configuration's values (clipped into the
    bounds). The covariance is ``s² (JᵀJ)⁻¹`` with a central-difference Jacobian at the solution,
    ``s² = SSR / (n - p)``; 95 % intervals use the t distribution with n - p degrees of freedom
    and are clipped to the bounds.
    """
    names = parse_parameters(list(names))
    start = dict(start or {})
    bounds = dict(bounds or {})
    for key in list(start) + list(bounds):
        if key not in names:
            raise InputError(f"{key}: start value or bounds given for a parameter not in --fit")
    _check_identifiable(cfg, names)
    n, p_count = data.n_rows, len(names)
    if n <= p_count:
        raise DataError(
            f"{data.path}: {n} rows for {p_count} parameters; a fit with uncertainties needs more "
            "rows than parameters"
        )
    specs = [PARAMETERS[nm] for nm in names]
    lo = np.array([bounds.get(s.name, (s.lower, s.upper))[0] for s in specs], float)
    hi = np.array([bounds.get(s.name, (s.lower, s.upper))[1] for s in specs], float)
    for s, a, b in zip(specs, lo, hi, strict=True):
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise InputError(f"--bounds: {s.name} = {a:g}:{b:g} must have low < high")
        if a < s.limit_lower or b > s.limit_upper:
            raise InputError(
                f"--bounds: {s.name} = {a:g}:{b:g} must lie within "
                f"[{s.limit_lower:g}, {s.limit_upper:g}] ({s.field})"
            )
    x0 = np.array([start.get(s.name, _config_value(cfg, s.field)) for s in specs], float)
    for i, s in enumerate(specs):
        if s.name in start and not lo[i] <= x0[i] <= hi[i]:
            raise InputError(
                f"--start: {s.name} = {x0[i]:g} is outside its bounds [{lo[i]:g}, {hi[i]:g}]"
            )
    x0 = np.clip(x0, lo, hi)
    width = hi - lo
    measured = data["lift_g"]
    fields = tuple(s.field for s in specs)

    def config_at(x: FloatArray) -> Config:
        return cfg.with_updates({f: float(v) for f, v in zip(fields, x, strict=True)})

    warm: dict[str, tuple[FloatArray, FloatArray] | None] = {"guess": None}

    def predict_at(u: FloatArray) -> Prediction:
        # every evaluation warm-starts from the start values' equilibrium (a fixed guess keeps
        # the residuals a deterministic function of the parameters)
        return predict_lift(config_at(lo + np.clip(u, 0.0, 1.0) * width), data, warm["guess"])

    penalty = 10.0 * float(np.max(np.abs(measured))) + 100.0

    def residuals(u: FloatArray) -> FloatArray:
        r = predict_at(u).lift_g - measured
        return np.where(np.isfinite(r), r, penalty)

    u0 = (x0 - lo) / width
    pred0 = predict_at(u0)
    if np.all(np.isfinite(pred0.guess[0])) if pred0.guess is not None else False:
        warm["guess"] = pred0.guess
    bad = np.flatnonzero(~np.isfinite(pred0.lift_g))
    if bad.size:
        i = int(bad[0])
        raise DataError(
            f"{data.where(i, 'power_w')}: the model gives no lift at {data['power_w'][i]:g} W, "
            f"ratio {data['ratio'][i]:g} with the start values ({pred0.reason[i] or 'undefined'})"
        )
    warnings: list[str] = []
    r0 = pred0.lift_g - measured
    for j, s in enumerate(specs):
        u1 = u0.copy()
        u1[j] = u0[j] + diff_step if u0[j] + diff_step <= 1.0 else u0[j] - diff_step
        d = residuals(u1) - r0
        if np.all(np.abs(d) < 1e-12):
            raise InputError(
                f"{s.name}: changing {s.field} does not change the predicted lift at any row of "
                f"{data.path} (at {x0[j]:g}); it cannot be fitted from these data"
            )
    res = optimize.least_squares(
        residuals,
        u0,
        bounds=(0.0, 1.0),
        method="trf",
        jac="3-point",
        diff_step=diff_step,
        x_scale=1.0,
        max_nfev=max_nfev,
        xtol=1e-10,
        ftol=1e-10,
        gtol=1e-10,
    )
    u = np.clip(res.x, 0.0, 1.0)
    r = residuals(u)
    # central-difference Jacobian at the solution (one-sided at a bound)
    jac = np.empty((n, p_count))
    for j in range(p_count):
        up, dn = u.copy(), u.copy()
        up[j] = min(1.0, u[j] + diff_step)
        dn[j] = max(0.0, u[j] - diff_step)
        jac[:, j] = (residuals(up) - residuals(dn)) / (up[j] - dn[j])
    dof = n - p_count
    ssr = float(r @ r)
    s2 = ssr / dof
    x = lo + u * width
    _, sing, vt = np.linalg.svd(jac, full_matrices=False)
    tol = sing[0] * 1e-8 if sing.size and sing[0] > 0 else 1.0
    identifiable = sing > tol
    if np.all(identifiable):
        cov_u = s2 * np.linalg.inv(jac.T @ jac)
        cov = cov_u * np.outer(width, width)
        se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov / np.outer(se, se)
    else:
        weak = vt[~identifiable]
        involved = sorted({names[j] for row in weak for j in np.flatnonzero(np.abs(row) > 0.1)})
        warnings.append(
            "parameters " + ", ".join(involved) + " are not separately identifiable from these "
            "data (singular Jacobian); their uncertainties are undefined"
        )
        se = np.full(p_count, np.nan)
        corr = np.full((p_count, p_count), np.nan)
    tq = _t_quantile(dof)
    at_bound = (u <= 1e-6) | (u >= 1.0 - 1e-6)
    for j in (int(i) for i in np.flatnonzero(at_bound)):
        side = lo[j] if u[j] <= 0.5 else hi[j]
        warnings.append(
            f"{names[j]} = {x[j]:.4g} is at its bound {side:g}; its interval assumes an interior "
            "optimum (widen --bounds if the bound is not physical)"
        )
    pred = predict_at(u)
    if not pred.mu_converged:
        warnings.append("Eq 25's mu fixed point did not converge at the fitted parameters")
    infeasible = np.flatnonzero(~pred.feasible)
    if infeasible.size:
        rows = ", ".join(str(i + 1) for i in infeasible[:8]) + (
            " ..." if infeasible.size > 8 else ""
        )
        warnings.append(
            f"rows {rows}: the fitted model calls these points infeasible "
            f"({pred.reason[infeasible[0]]})"
        )
    if not res.success:
        warnings.append(f"least_squares stopped: {res.message}")
    sst = float(np.sum((measured - measured.mean()) ** 2))
    fitted_cfg = config_at(x)
    return ModelFit(
        data=data,
        names=tuple(names),
        fields=fields,
        start=x0,
        values=x,
        stderr=se,
        ci_low=np.maximum(lo, x - tq * se),
        ci_high=np.minimum(hi, x + tq * se),
        lower=lo,
        upper=hi,
        at_bound=at_bound,
        correlation=corr,
        prediction=pred,
        start_prediction=pred0,
        residual_std_g=math.sqrt(s2),
        rmse_g=math.sqrt(ssr / n),
        r2=1.0 - ssr / sst if sst > 0 else float("nan"),
        dof=dof,
        nfev=int(res.nfev),
        success=bool(res.success),
        message=str(res.message),
        replicate_std_g=_replicate_std(data),
        config=fitted_cfg,
        warnings=tuple(warnings),
    )


# --------------------------------------------------------------------------- TOML output


def config_toml(
    cfg: Config, header: Sequence[str] = (), comments: Mapping[str, str] | None = None
) -> str:
    """The whole configuration as TOML that :func:`hfwr.config.load_config` accepts.

    ``header`` lines become leading comments; ``comments`` maps dotted field names to trailing
    comments. ``source_dir`` is dropped and a relative ``aero.table_file`` made absolute, so the
    file may be written to any folder.
    """
    data = cfg.model_dump()
    data.pop("source_dir", None)
    table_file = data.get("aero", {}).get("table_file")
    if table_file:
        data["aero"]["table_file"] = str(cfg.resolve_path(table_file).resolve())
    lines = [f"# {h}" if h else "#" for h in header]
    lines += toml_lines(data, comments or {})
    return "\n".join(lines).strip("\n") + "\n"


def _sig(x: float, digits: int = 10) -> float:
    return float(f"{x:.{digits}g}")


def motor_config_toml(fit: MotorFit) -> str:
    """The base configuration with the fitted motors, the fit summarised in comments."""
    header = [
        f"hfwr calibrate motor: Eq 17-18 lines fitted to {fit.data.path} ({fit.data.n_rows} rows)",
        "by ordinary least squares; 95 % intervals from the t distribution.",
    ]
    updates: dict[str, Any] = {}
    comments: dict[str, str] = {}
    for f in fit.fits.values():
        updates[f"motors.{f.slope_field}"] = _sig(f.slope)
        updates[f"motors.{f.offset_field}"] = _sig(f.offset)
        comments[f"motors.{f.slope_field}"] = (
            f"fitted, ± {f.slope_stderr:.3g} (1 s.e.), R² = {f.r2:.6f}, n = {f.n}"
        )
        comments[f"motors.{f.offset_field}"] = (
            "fitted, fixed at 0 (negative offset consistent with zero)"
            if f.offset_fixed
            else f"fitted, ± {f.offset_stderr:.3g} (1 s.e.)"
        )
    for k in fit.kept:
        comments[f"motors.{k}"] = "not measured: kept from the base configuration"
    if fit.dc is not None:
        d = fit.dc
        where_u = "motor terminals" if d.voltage_at == "terminals" else "source"
        header.append(
            f"DC motor [motor]: U = R I + V_b + omega_m/Kv (V_b = {d.brush_drop_v:g} V fixed) "
            f"over {d.voltage_n} rows with rpm"
            + (f", I = I0 + Kv Q_m over {d.current_n} rows with torque_nm" if d.current_n else "")
            + f" (voltage_v read at the {where_u})."
        )
        header += [f"  {note}" for note in fit.dc_notes]
        updates.update(fit.dc_fields)
        comments.update(fit.dc_comments)
    cfg = fit.config.with_updates(updates)
    return config_toml(cfg, header, comments)


def model_config_toml(fit: ModelFit) -> str:
    """The configuration with the fitted model parameters, the fit summarised in comments."""
    header = [
        f"hfwr calibrate model: {', '.join(fit.names)} fitted to the lift in {fit.data.path} "
        f"({fit.data.n_rows} rows)",
        f"by bounded least squares (scipy.optimize.least_squares); RMSE {fit.rmse_g:.3g} g, "
        f"R² = {fit.r2:.4f}; 95 % intervals from the t distribution ({fit.dof} dof).",
    ]
    updates: dict[str, Any] = {}
    comments: dict[str, str] = {}
    for i, name in enumerate(fit.names):
        updates[fit.fields[i]] = _sig(float(fit.values[i]))
        se = fit.stderr[i]
        ci = (
            f", 95 % CI [{fit.ci_low[i]:.4g}, {fit.ci_high[i]:.4g}]"
            if math.isfinite(se)
            else ", not identifiable"
        )
        comments[fit.fields[i]] = f"fitted ({name}), ± {se:.3g} (1 s.e.){ci}"
    cfg = fit.config.with_updates(updates)
    return config_toml(cfg, header, comments)


# --------------------------------------------------------------------------- figures


def motor_fit_figure(fit: MotorFit) -> Figure:
    """Bench data vs fitted lines (I, U, f, M against throttle), each with its residuals."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 8.5), layout="constrained")
    grid = fig.add_gridspec(4, 2, height_ratios=[3, 1, 3, 1])
    labels = {
        "current": ("current I [A]", "Eq 17"),
        "voltage": ("voltage U [V]", "Eq 17"),
        "frequency": ("flapping frequency f [Hz]", "Eq 18"),
        "torque": ("torque M [N m]", "Eq 18"),
    }
    for k, (quantity, (ylabel, eq)) in enumerate(labels.items()):
        row, col = 2 * (k // 2), k % 2
        ax = fig.add_subplot(grid[row, col])
        ax_r = fig.add_subplot(grid[row + 1, col], sharex=ax)
        ax.set_ylabel(ylabel)
        ax_r.set_ylabel("fit − data")
        ax_r.set_xlabel("throttle Thr [%]")
        for a in (ax, ax_r):
            a.grid(True, alpha=0.3)
        f = fit.fits.get(quantity)
        if f is None:
            ax.text(
                0.5,
                0.5,
                "not measured\n(kept from the configuration)",
                ha="center",
                va="center",
                transform=ax.transAxes,
                color="0.4",
            )
            continue
        ax.plot(f.throttle, f.measured, "o", ms=4, label="bench data")
        t = np.linspace(0.0, max(100.0, float(f.throttle.max())), 101)
        ax.plot(
            t,
            f.slope * t + f.offset,
            "-",
            label=f"{eq} fit: {f.slope:.5g} Thr + {f.offset:.4g}\nR² = {f.r2:.5f}",
        )
        ax.legend(loc="upper left", fontsize="small")
        ax_r.axhline(0.0, color="k", lw=0.8)
        ax_r.plot(f.throttle, f.residuals, "o", ms=3, color="C3")
    fig.suptitle(f"Motor bench fit: {Path(fit.data.path).name}")
    return fig


def model_fit_figure(fit: ModelFit, n_ratios: int = 41) -> Figure:
    """Measured vs predicted lift (with the 1:1 line) and efficiency vs hybrid ratio ϑ
    (measured trials and the fitted model's curve per power)."""
    from matplotlib.figure import Figure

    d = fit.data
    fig = Figure(figsize=(12.0, 4.6), layout="constrained")
    ax_par, ax_res, ax_eff = fig.subplots(1, 3)
    y, yhat = d["lift_g"], fit.prediction.lift_g
    powers = np.unique(d["power_w"])
    for i, p in enumerate(powers):
        sel = d["power_w"] == p
        c = f"C{i % 10}"
        ax_par.plot(y[sel], yhat[sel], "o", color=c, ms=4, label=f"{p:g} W")
        ax_res.plot(d["ratio"][sel], fit.residuals_g[sel], "o", color=c, ms=4)
        ax_eff.plot(d["ratio"][sel], y[sel] / p, "o", color=c, ms=4, alpha=0.7)
    finite = np.concatenate([y, yhat[np.isfinite(yhat)]])
    lim = (0.0, 1.05 * float(finite.max()))
    ax_par.plot(lim, lim, "k--", lw=0.8, label="1:1")
    ax_par.set(
        xlim=lim,
        ylim=lim,
        xlabel="measured lift [g]",
        ylabel="predicted lift [g]",
        title=f"RMSE {fit.rmse_g:.3g} g, R² = {fit.r2:.4f}",
    )
    ax_par.legend(fontsize="small", loc="upper left")
    ax_res.axhline(0.0, color="k", lw=0.8)
    ax_res.set(
        xlabel="hybrid ratio ϑ", ylabel="predicted − measured lift [g]", title="residuals per trial"
    )
    # fitted model efficiency over ϑ, one curve per power
    if fit.config.readings.mu_coupling == "weight":
        ratios = np.linspace(0.0, 1.0, n_ratios)
        pp, rr = np.meshgrid(powers, ratios, indexing="ij")
        b = evaluate_points(
            build_model(fit.config), pp.ravel(), rr.ravel(), fit.config.cycle.mu_fixed
        )
        eff = np.where(b.feasible, b.efficiency_g_per_w, np.nan).reshape(pp.shape)
        for i, p in enumerate(powers):
            ax_eff.plot(ratios, eff[i], "-", color=f"C{i % 10}", label=f"model {p:g} W")
    else:
        for i, p in enumerate(powers):
            sel = d["power_w"] == p
            order = np.argsort(d["ratio"][sel])
            ax_eff.plot(
                d["ratio"][sel][order],
                yhat[sel][order] / p,
                "-",
                color=f"C{i % 10}",
                label=f"model {p:g} W",
            )
    fitted = ", ".join(
        f"{n} = {v:.4g} ± {se:.2g}"
        for n, v, se in zip(fit.names, fit.values, fit.stderr, strict=True)
    )
    ax_eff.set(
        xlabel="hybrid ratio ϑ",
        ylabel="efficiency ε = L / P [g/W]",
        title="Eq 26 efficiency (points: trials, lines: fit)",
    )
    fig.suptitle(f"Model fit to {Path(d.path).name}: {fitted} (± 1 s.e.)")
    ax_eff.legend(fontsize="small")
    for ax in (ax_par, ax_res, ax_eff):
        ax.grid(True, alpha=0.3)
    return fig
