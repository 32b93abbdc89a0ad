"""The motor lines of Eq 17 (I, U of one motor) and Eq 18 (f of the flap motor, M of the rotation
motor) fitted to bench data, and the configuration with the fitted ``[motors]``.

Each line ``y = slope * Thr + offset`` (Thr the throttle [%]) is an ordinary least-squares fit
(:func:`hfwr.calibrate.statistics.ols`) with standard errors, 95 % t intervals and R²;
:func:`fit_motor` fits every measured line and, with ``dc=True``, the first-order DC motor
(:func:`hfwr.calibrate.dc_fit.fit_dc_motor`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.calibrate.dc_fit import VOLTAGE_AT, DCMotorFit, dc_motor_updates, fit_dc_motor
from hfwr.calibrate.statistics import (
    CONFIDENCE,
    ols,
    r_squared,
    residual_summary,
    t_interval,
    t_quantile,
)
from hfwr.calibrate.tables import Table
from hfwr.config import Config
from hfwr.errors import ConfigError, DataError, InputError
from hfwr.physics.power import idle_power

__all__ = ["MOTOR_LINES", "TORQUE_AT", "LineFit", "MotorFit", "fit_line", "fit_motor"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

#: where ``torque_nm`` is measured: at the rotation motor's gear output (Eq 18's rotor torque M;
#: referred to the motor shaft through the ``[motor]`` rotation gear), or at the motor shaft.
TORQUE_AT = ("rotor", "motor")

# quantity -> (column, unit, slope field, offset field)
MOTOR_LINES: dict[str, tuple[str, str, str, str]] = {
    "current": ("current_a", "A", "current_slope_a_per_pct", "current_offset_a"),
    "voltage": ("voltage_v", "V", "voltage_slope_v_per_pct", "voltage_offset_v"),
    "frequency": ("frequency_hz", "Hz", "frequency_slope_hz_per_pct", "frequency_offset_hz"),
    "torque": ("torque_nm", "N m", "torque_slope_nm_per_pct", "torque_offset_nm"),
}
"""The Eq 17-18 lines a bench fit can give: ``{quantity: (column, unit, slope field, offset
field)}`` of ``[motors]``."""


@dataclass(frozen=True)
class LineFit:
    """Least-squares line ``y = slope * throttle + offset`` with its uncertainties.

    ``unit`` is y's (A, V, Hz, N m): the slope is in ``unit`` per %, the offset in ``unit``.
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

    def residual_rows(self) -> list[dict[str, Any]]:
        """One record per row: file line, throttle, measured, fitted, residual (fit - data)."""
        return [
            {"line": int(ln), "throttle_pct": t, "measured": m, "fitted": f, "residual": r}
            for ln, t, m, f, r in zip(
                self.lines,
                self.throttle.tolist(),
                self.measured.tolist(),
                self.fitted.tolist(),
                self.residuals.tolist(),
                strict=True,
            )
        ]

    def to_dict(self, rows: bool = False) -> dict[str, Any]:
        """The fit as JSON; ``residuals`` is a summary, ``rows`` adds ``residual_rows``."""
        record = {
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
            "residuals": residual_summary(self.residuals, self.lines, self.unit),
        }
        if rows:
            record["residual_rows"] = self.residual_rows()
        return record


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
    if np.ptp(y) <= 0.0:
        raise DataError(
            f"{where}: every row has {column} = {y[0]:g} {unit}; the line of Eq 17/18 needs "
            "values that change with the throttle"
        )
    line = ols(np.column_stack([x, np.ones(n)]), y)
    slope, offset = float(line.coef[0]), float(line.coef[1])
    se_slope, se_offset = line.stderr(0), line.stderr(1)
    dof = line.dof
    tq = t_quantile(dof)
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
        origin = ols(x[:, np.newaxis], y)
        slope, offset, se_slope, dof = float(origin.coef[0]), 0.0, origin.stderr(0), origin.dof
        tq = t_quantile(dof)
    if slope <= 0.0:
        raise DataError(
            f"{where}: fitted slope {slope:.4g} {unit}/% is not positive; the model needs "
            f"motors.{slope_field} > 0"
        )
    resid = y - (slope * x + offset)
    stats = (slope, offset, se_slope, se_offset, r_squared(y, resid))
    if not all(math.isfinite(v) for v in stats):
        raise DataError(
            f"{where}: the fit's statistics are not finite numbers; check the column's values"
        )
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
        slope_ci95=t_interval(slope, se_slope, tq),
        offset_ci95=(0.0, 0.0) if offset_fixed else t_interval(offset, se_offset, tq),
        r2=r_squared(y, resid),
        rmse=math.sqrt(float(resid @ resid) / n),
        n=n,
        dof=dof,
        offset_fixed=offset_fixed,
        throttle=x,
        measured=y,
        lines=lines,
    )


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

    def dc_dict(self, rows: bool = False) -> dict[str, Any] | None:
        """The ``"dc"`` record of the JSON: the DC fit, what it wrote and what it kept."""
        if self.dc is None:
            return None
        record = self.dc.to_dict(rows)
        written = {k.removeprefix("motor."): v for k, v in self.dc_fields.items()}
        section = self.config.motor.model_dump()
        record["torque_at"] = self.torque_at
        record["identifiable"] = [*record["identifiable"], *self.dc_notes]
        record["config_fields"] = written
        record["kept_from_config"] = [k for k in section if k not in written]
        record["motor"] = section
        return record

    def to_dict(self, rows: bool = False) -> dict[str, Any]:
        """The fit as JSON (docs/calibration.md); ``rows``: every row's residual as well."""
        m = self.config.motors
        fields = [f for q in MOTOR_LINES.values() for f in q[2:]]
        record = {
            "data": self.data.path,
            "n_rows": self.data.n_rows,
            "ignored_columns": list(self.data.ignored),
            "fits": {q: f.to_dict(rows) for q, f in self.fits.items()},
            "motors": {f: getattr(m, f) for f in fields},
            "kept_from_config": list(self.kept),
            "idle_power_w": idle_power(m),
            "confidence": CONFIDENCE,
            "warnings": list(self.warnings),
        }
        if self.dc is not None:
            record["dc"] = self.dc_dict(rows)
        return record


def _fit_lines(
    data: Table, dc: bool, torque_at: str
) -> tuple[dict[str, LineFit], list[str], list[str]]:
    """Every measured Eq 17-18 line: (fits by quantity, Motors fields kept, warnings)."""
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
    return fits, kept, warnings


def fit_motor(
    data: Table,
    base: Config,
    dc: bool = False,
    torque_at: str = "rotor",
    voltage_at: str = "terminals",
) -> MotorFit:
    """Fit I(Thr), U(Thr) (Eq 17) and, if measured, f(Thr), M(Thr) (Eq 18); the fitted
    coefficients replace ``base.motors``' (unmeasured lines keep the base values).

    ``dc``: also fit the first-order DC motor (:func:`hfwr.calibrate.dc_fit.fit_dc_motor`,
    needs ``rpm``) and set ``motor.kv_rpm_per_v``, ``motor.resistance_ohm`` and, when
    identified, ``motor.no_load_current_a`` (:func:`hfwr.calibrate.dc_fit.dc_motor_updates`).
    ``torque_at = "rotor"``: torque_nm is Eq 18's rotor torque, referred to the motor shaft
    through the base ``[motor]`` rotation gear (ratio, efficiency, friction); ``"motor"``:
    measured at the motor shaft (no gear), and then not Eq 18's torque, so the Eq 18 torque
    line is not fitted.
    """
    if torque_at not in TORQUE_AT:
        raise InputError(f"--torque-at = {torque_at!r}: allowed values are {', '.join(TORQUE_AT)}")
    if voltage_at not in VOLTAGE_AT:
        raise InputError(
            f"--voltage-at = {voltage_at!r}: allowed values are {', '.join(VOLTAGE_AT)}"
        )
    fits, kept, warnings = _fit_lines(data, dc, torque_at)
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
