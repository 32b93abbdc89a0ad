"""The first-order DC motor (:mod:`hfwr.physics.motor`) fitted to bench data with a speed.

Two linear least-squares fits (:func:`hfwr.calibrate.statistics.ols`) over the rows of a bench
file (:func:`hfwr.calibrate.tables.load_bench_csv`):

- the voltage equation over the rows with ``rpm``: ``U - V_b = R I + omega_m / Kv``, linear in
  (R [ohm], 1/Kv [V s/rad]), ``omega_m = rpm * pi / 30`` [rad/s], the brush drop V_b [V] an
  input;
- the current equation over the rows with ``torque_nm`` (if any): ``I = I0 + Kv Q_m`` with the
  motor shaft torque ``Q_m = (torque + Q_f) / (N eta)`` [N m], giving the no-load current I0 [A]
  and a second Kv.

:func:`dc_motor_updates` turns a fit into the ``[motor]`` fields of a configuration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.calibrate.statistics import (
    CONFIDENCE,
    Estimate,
    normal_quantile,
    normal_two_sided_p,
    ols,
    r_squared,
    residual_summary,
    significant,
    t_interval,
    t_quantile,
)
from hfwr.calibrate.tables import Table
from hfwr.config import Config
from hfwr.errors import DataError, InputError
from hfwr.physics.motor import RPM_PER_RAD_S

__all__ = ["VOLTAGE_AT", "DCMotorFit", "dc_motor_updates", "fit_dc_motor"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

#: how ``voltage_v`` is read by the DC fit: at the motor terminals (the fitted resistance is the
#: winding's), or as the averaged source voltage D V_s ahead of the source/ESC resistance R_s
#: (the fitted resistance is R + R_s).
VOLTAGE_AT = ("terminals", "source")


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

    def _parameters_dict(self) -> dict[str, Any]:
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
        return params

    def _voltage_fit_dict(self, with_rows: bool) -> dict[str, Any]:
        rows = (
            [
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
            if with_rows
            else []
        )
        record: dict[str, Any] = {
            "equation": "U - V_b = R I + omega_m / Kv, omega_m = rpm * pi / 30, "
            f"V_b = {self.brush_drop_v:g} V fixed",
            "r2": self.voltage_r2,
            "rmse_v": self.voltage_rmse_v,
            "n": self.voltage_n,
            "dof": self.voltage_dof,
            "correlation_r_inv_kv": self.correlation,
            "residuals": residual_summary(
                self.voltage_fitted_v - self.voltage_v, self.voltage_lines, "V"
            ),
        }
        if with_rows:
            record["residual_rows"] = rows
        return record

    def _current_fit_dict(self, with_rows: bool) -> dict[str, Any] | None:
        if (
            self.torque_nm is None
            or self.motor_torque_nm is None
            or self.measured_current_a is None
            or self.current_lines is None
            or self.current_fitted_a is None
        ):
            return None
        rows = (
            [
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
            ]
            if with_rows
            else []
        )
        record: dict[str, Any] = {
            "equation": "I = I0 + Kv Q_m, Q_m = (torque_nm + Q_f) / (N eta)",
            "r2": self.current_r2,
            "rmse_a": self.current_rmse_a,
            "n": self.current_n,
            "dof": self.current_dof,
            "residuals": residual_summary(
                self.current_fitted_a - self.measured_current_a, self.current_lines, "A"
            ),
        }
        if with_rows:
            record["residual_rows"] = rows
        return record

    def to_dict(self, rows: bool = False) -> dict[str, Any]:
        """The DC fit as JSON; ``residuals`` are summaries, ``rows`` adds ``residual_rows``."""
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
            "parameters": self._parameters_dict(),
            "voltage_fit": self._voltage_fit_dict(rows),
            "current_fit": self._current_fit_dict(rows),
            "kv_consistency": self.kv_consistency,
            "identifiable": list(self.identifiable),
            "confidence": CONFIDENCE,
            "warnings": list(self.warnings),
        }


def _check_dc_inputs(
    gear_ratio: float,
    gear_efficiency: float,
    friction_torque_nm: float,
    voltage_at: str,
    brush_drop_v: float,
) -> None:
    """InputError naming every gear, voltage or brush-drop input out of its range."""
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


def _voltage_equation(data: Table, v_b: float) -> dict[str, Any]:
    """Fit ``U - V_b = R I + omega_m / Kv`` over the rows with ``rpm``: the DCMotorFit fields
    ``kv``, ``resistance``, ``correlation``, ``voltage_*``, ``current_a``,
    ``motor_omega_rad_s`` and ``brush_sensitivity``."""
    where = f"{data.path}, column rpm"
    if not data.has("rpm"):
        raise DataError(
            f"{where}: no motor shaft speed; the DC motor fit needs an rpm column with values"
        )
    ok = np.isfinite(data["rpm"])
    current, voltage = data["current_a"][ok], data["voltage_v"][ok]
    omega_m = data["rpm"][ok] / RPM_PER_RAD_S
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
    fit = ols(design, voltage - v_b)
    # the fit is linear in U - V_b: d(R, b)/d(V_b) = -(X^T X)^-1 X^T 1, exactly
    sens = -np.linalg.lstsq(design, np.ones(n), rcond=None)[0]
    r_fit, b = float(fit.coef[0]), float(fit.coef[1])
    se_r, se_b = fit.stderr(0), fit.stderr(1)
    tq = t_quantile(fit.dof)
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
    b_lo, b_hi = t_interval(b, se_b, tq)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = float(fit.cov[0, 1] / (se_r * se_b)) if se_r > 0 and se_b > 0 else float("nan")
    return {
        "kv": Estimate(
            value=RPM_PER_RAD_S / b,
            stderr=RPM_PER_RAD_S * se_b / b**2,
            ci95=(RPM_PER_RAD_S / b_hi, RPM_PER_RAD_S / b_lo if b_lo > 0 else math.inf),
            unit="rpm/V",
        ),
        "resistance": Estimate(r_fit, se_r, t_interval(r_fit, se_r, tq), "ohm"),
        "correlation": corr,
        "voltage_r2": r_squared(voltage, fit.resid),
        "voltage_rmse_v": fit.rmse(),
        "voltage_n": n,
        "voltage_dof": fit.dof,
        "current_a": current,
        "motor_omega_rad_s": omega_m,
        "voltage_v": voltage,
        "voltage_lines": data.lines[ok],
        "voltage_fitted_v": design @ fit.coef + v_b,
        "brush_sensitivity": (float(sens[0]), float(-RPM_PER_RAD_S * sens[1] / b**2)),
    }


def _voltage_notes(
    voltage_at: str, r_fit: float, v_b: float, sensitivity: tuple[float, float]
) -> list[str]:
    """What the voltage equation identifies: the resistance's meaning, V_s, the brush drop."""
    if voltage_at == "terminals":
        first = (
            "resistance_ohm: the winding resistance R (voltage_v read at the motor terminals); "
            "the source/ESC resistance R_s lies outside the terminals and is not identifiable "
            "from these data"
        )
    else:
        first = (
            "resistance_ohm: the data give the winding plus source resistance R + R_s "
            f"= {r_fit:.4g} ohm (voltage_v read as the averaged source voltage D V_s ahead of "
            "R_s); winding and source cannot be separated"
        )
    return [
        first,
        "supply_voltage_v is not identified (the fit uses the measured voltage, not the throttle)",
        f"brush_drop_v: held at V_b = {v_b:g} V, not fitted (U - V_b = R I + omega_m/Kv): along "
        "one load line the current is a straight line in the speed, and V_b then trades off "
        "exactly against R and Kv; R and V_b separate only with a current that varies at a "
        "given speed (or a speed at a given current). Each +0.01 V of V_b moves the fitted R by "
        f"{0.01 * sensitivity[0]:+.4g} ohm and Kv by {0.01 * sensitivity[1]:+.4g} "
        "rpm/V on these rows",
    ]


def _kv_consistency(kv: Estimate, kv_torque: Estimate, n_eta: float) -> dict[str, Any]:
    """The two Kv estimates compared: difference, z score, p-value, implied gear product."""
    diff = kv.value - kv_torque.value
    se_diff = math.hypot(kv.stderr, kv_torque.stderr)
    z = diff / se_diff if se_diff > 0 else (0.0 if diff == 0 else math.inf)
    # agreement within the combined 95 % normal interval (or to rounding, for exact data)
    consistent = bool(abs(z) <= normal_quantile() or abs(diff) <= 1e-9 * kv.value)
    implied = n_eta * kv.value / kv_torque.value if kv_torque.value > 0 else math.nan
    return {
        "kv_rpm_per_v": kv.value,
        "kv_torque_rpm_per_v": kv_torque.value,
        "difference_rpm_per_v": diff,
        "difference_stderr_rpm_per_v": se_diff,
        "relative_difference": diff / kv.value,
        "z": z,
        "p_value": normal_two_sided_p(z),
        "consistent": consistent,
        "gear_product_assumed": n_eta,
        "gear_product_implied": implied,
    }


def _current_equation(
    data: Table, kv: Estimate, gear: tuple[float, float, float], v_b: float
) -> tuple[dict[str, Any], list[str], list[str]]:
    """Fit ``I = I0 + Kv Q_m`` over the rows with ``torque_nm``, ``gear`` = (N, eta, Q_f [N m]):
    (the DCMotorFit fields ``kv_torque``, ``no_load_current``, ``current_*``,
    ``kv_consistency`` ..., notes, warnings)."""
    gear_ratio, gear_efficiency, friction_torque_nm = gear
    n_eta = gear_ratio * gear_efficiency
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
            f"{where_q}: every row has torque_nm = {torque[0]:g}; I = I0 + Kv Q_m needs two torques"
        )
    design_q = np.column_stack([q_m, np.ones(nq)])
    fit = ols(design_q, i_meas)
    k, i0 = float(fit.coef[0]), float(fit.coef[1])
    se_k, se_i0 = fit.stderr(0), fit.stderr(1)
    tq_q = t_quantile(fit.dof)
    kv_torque = Estimate(
        k * RPM_PER_RAD_S,
        se_k * RPM_PER_RAD_S,
        ((k - tq_q * se_k) * RPM_PER_RAD_S, (k + tq_q * se_k) * RPM_PER_RAD_S),
        "rpm/V",
    )
    consistency = _kv_consistency(kv, kv_torque, n_eta)
    warnings: list[str] = []
    if not consistency["consistent"]:
        warnings.append(
            f"the two Kv estimates differ: {kv.value:.5g} rpm/V from the speed, "
            f"{kv_torque.value:.5g} rpm/V from the torque (z = {consistency['z']:.3g}, "
            f"p = {consistency['p_value']:.2g}); the torque line implies a gear product N eta = "
            f"{consistency['gear_product_implied']:.4g} instead of {n_eta:.4g} (check the gear "
            "ratio and efficiency, where torque_nm is measured, and the assumed brush drop "
            f"V_b = {v_b:g} V, which moves the speed's Kv)"
        )
    notes = [
        "no_load_current_a: the intercept of I = I0 + Kv Q_m with Q_m = (torque_nm + "
        f"{friction_torque_nm:g} N m) / ({gear_ratio:g} * {gear_efficiency:g}); it is I0 "
        "only if the gear ratio, efficiency and friction are right (the data fix the free "
        "current I0 + Kv Q_f / (N eta), not I0 and Q_f apart)"
    ]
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
    fields = {
        "kv_torque": kv_torque,
        "no_load_current": Estimate(i0, se_i0, t_interval(i0, se_i0, tq_q), "A"),
        "current_r2": r_squared(i_meas, fit.resid),
        "current_rmse_a": math.sqrt(fit.ssr / nq),
        "current_n": nq,
        "current_dof": fit.dof,
        "torque_nm": torque,
        "motor_torque_nm": q_m,
        "measured_current_a": i_meas,
        "current_lines": data.lines[okq],
        "current_fitted_a": design_q @ fit.coef,
        "kv_consistency": consistency,
    }
    return fields, notes, warnings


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
    _check_dc_inputs(gear_ratio, gear_efficiency, friction_torque_nm, voltage_at, brush_drop_v)
    v_b = float(brush_drop_v)
    voltage = _voltage_equation(data, v_b)
    notes = _voltage_notes(
        voltage_at, voltage["resistance"].value, v_b, voltage["brush_sensitivity"]
    )
    warnings: list[str] = []
    current: dict[str, Any] = {}
    if data.has("torque_nm"):
        gear = (gear_ratio, gear_efficiency, friction_torque_nm)
        current, more_notes, warnings = _current_equation(data, voltage["kv"], gear, v_b)
        notes += more_notes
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
        identifiable=tuple(notes),
        warnings=tuple(warnings),
        brush_drop_v=v_b,
        **voltage,
        **current,
    )


def _resistance_update(fit: DCMotorFit, base: Config) -> tuple[float, dict[str, str], str]:
    """``motor.resistance_ohm`` to write, the comments on it and on R_s, and a note."""
    m = base.motor
    r = fit.resistance
    if fit.voltage_at == "terminals":
        comments = {
            "motor.resistance_ohm": (
                f"fitted winding resistance (DC), ± {r.stderr:.3g} (1 s.e.), 95 % CI "
                f"[{r.ci95[0]:.4g}, {r.ci95[1]:.4g}]"
            ),
            "motor.source_resistance_ohm": (
                "not identified by terminal-voltage data: kept from the base configuration"
            ),
        }
        note = (
            f"source_resistance_ohm kept from the base configuration ({m.source_resistance_ohm:g} "
            "ohm)"
        )
        return significant(r.value), comments, note
    winding = r.value - m.source_resistance_ohm
    if winding <= 0.0:
        raise DataError(
            f"{fit.data.path}: the fitted R + R_s = {r.value:.4g} ohm is not above the base "
            f"configuration's motor.source_resistance_ohm = {m.source_resistance_ohm:g} ohm; "
            "lower it in --config, or read voltage_v at the motor terminals"
        )
    comments = {
        "motor.resistance_ohm": (
            f"fitted R + R_s = {r.value:.6g} ± {r.stderr:.3g} ohm (1 s.e.) minus "
            f"source_resistance_ohm {m.source_resistance_ohm:g} (base configuration; winding and "
            "source not separable)"
        ),
        "motor.source_resistance_ohm": (
            "not identified: kept from the base configuration, subtracted from the fitted total"
        ),
    }
    note = (
        f"resistance_ohm = fitted R + R_s {r.value:.6g} ohm - source_resistance_ohm "
        f"{m.source_resistance_ohm:g} ohm of the base configuration = {winding:.6g} ohm"
    )
    return significant(winding), comments, note


def _no_load_update(fit: DCMotorFit, base: Config) -> tuple[float | None, str, str | None]:
    """``motor.no_load_current_a`` to write (None: kept), its comment and a note (or None)."""
    kept = base.motor.no_load_current_a
    i0 = fit.no_load_current
    if i0 is None:
        return (
            None,
            "not identifiable without torque_nm: kept from the base configuration",
            f"no_load_current_a kept from the base configuration ({kept:g} A): "
            "not identifiable without torque_nm",
        )
    if fit.kv_consistency is not None and not fit.kv_consistency["consistent"]:
        return (
            None,
            f"fitted I0 = {i0.value:.4g} A not used (the two Kv estimates disagree): kept from "
            "the base configuration",
            f"no_load_current_a kept from the base configuration ({kept:g} A): "
            "the Kv from the torque disagrees with the Kv from the speed, so the torque's "
            "referral to the motor shaft (gear ratio, efficiency, friction) or the assumed "
            "brush_drop_v is in doubt",
        )
    if i0.value >= 0.0 or i0.covers(0.0):
        return (
            significant(max(i0.value, 0.0)),
            f"fitted (DC, from the torque), ± {i0.stderr:.3g} (1 s.e.), 95 % CI "
            f"[{i0.ci95[0]:.4g}, {i0.ci95[1]:.4g}]"
            + (", negative value written as 0" if i0.value < 0.0 else ""),
            None,
        )
    return (
        None,
        f"fitted I0 = {i0.value:.4g} A is significantly negative: kept from the base configuration",
        f"no_load_current_a kept from the base configuration ({kept:g} A): "
        f"the fitted I0 = {i0.value:.4g} A is significantly negative",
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
    kv = fit.kv
    updates: dict[str, float] = {"motor.kv_rpm_per_v": significant(kv.value)}
    comments = {
        "motor.kv_rpm_per_v": f"fitted (DC, from the speed), ± {kv.stderr:.3g} (1 s.e.), 95 % CI "
        f"[{kv.ci95[0]:.6g}, {kv.ci95[1]:.6g}], R² = {fit.voltage_r2:.6f}, n = {fit.voltage_n}"
    }
    resistance, r_comments, r_note = _resistance_update(fit, base)
    updates["motor.resistance_ohm"] = resistance
    comments.update(r_comments)
    notes = [r_note]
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
    i0, i0_comment, i0_note = _no_load_update(fit, base)
    if i0 is not None:
        updates["motor.no_load_current_a"] = i0
    comments["motor.no_load_current_a"] = i0_comment
    if i0_note is not None:
        notes.append(i0_note)
    return updates, comments, tuple(notes)
