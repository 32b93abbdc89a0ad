"""Model parameters fitted to measured lift, and the model's predictions at a lift file's rows.

:func:`predict_lift` evaluates the model at each trial's (power [W], hybrid ratio ϑ) and gives
the lift [g]; :func:`fit_model` fits chosen :data:`~hfwr.calibrate.parameters.PARAMETERS` to the
measured lift with :func:`scipy.optimize.least_squares` within bounds, its covariance from the
Jacobian at the solution, ``s² (JᵀJ)⁻¹`` (:func:`hfwr.calibrate.statistics.covariance`).

The model (:mod:`hfwr.readings`, :mod:`hfwr.point`) and :mod:`scipy.optimize` are imported
inside the functions that run them, so that importing the calibration package stays fast.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.calibrate.parameters import PARAMETERS, FitParameter, parse_parameters
from hfwr.calibrate.statistics import CONFIDENCE, covariance, r_squared, t_quantile
from hfwr.calibrate.tables import Table
from hfwr.config import Config
from hfwr.errors import DataError, InputError
from hfwr.physics.power import idle_power

__all__ = ["ModelFit", "Prediction", "fit_model", "predict_lift"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Prediction:
    """Model predictions at the rows of a lift file: lift [g], rotation speed [rpm], flapping
    frequency [Hz], feasibility and its reason per row."""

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
    from hfwr.point import evaluate_points
    from hfwr.readings import build_model

    _check_powers(cfg, data)
    model = build_model(cfg)
    power, ratio = data["power_w"], data["ratio"]
    if not model.mu_coupling.self_consistent:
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
    """Fitted model parameters with 95 % confidence intervals, and the per-row residuals.

    ``values``, ``stderr``, ``ci_low``/``ci_high``, ``lower``/``upper`` are in each parameter's
    unit (:data:`~hfwr.calibrate.parameters.PARAMETERS`); lifts and residuals in g.
    """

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

    def _row_dict(self, i: int) -> dict[str, Any]:
        d, pred = self.data, self.prediction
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
        return rec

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
            "residuals": [self._row_dict(i) for i in range(d.n_rows)],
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
    from hfwr.readings import resolve_readings

    coupling = resolve_readings(cfg).mu_coupling
    why: list[str] = []
    for name in names:
        if name == coupling.unfittable_parameter:
            why.append(f"{name}: {coupling.unfittable_reason}")
        if name in ("cl_max", "cd0", "cd90") and cfg.aero.polar != "sinusoidal":
            why.append(
                f"{name}: only the sinusoidal polar uses it, the configuration has aero.polar = "
                f"{cfg.aero.polar!r}; set aero.polar = 'sinusoidal' in --config"
            )
    if why:
        raise InputError(why)


def _config_value(cfg: Config, dotted: str) -> float:
    obj: Any = cfg
    for part in dotted.split("."):
        obj = getattr(obj, part)
    return float(obj)


def _bounds(
    specs: Sequence[FitParameter], bounds: Mapping[str, tuple[float, float]]
) -> tuple[FloatArray, FloatArray]:
    """(lower, upper) per parameter: ``bounds`` or the defaults, checked within the limits."""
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
    return lo, hi


def _start_values(
    cfg: Config,
    specs: Sequence[FitParameter],
    start: Mapping[str, float],
    lo: FloatArray,
    hi: FloatArray,
) -> FloatArray:
    """Start values: ``start`` (checked within the bounds), else the configuration's, clipped."""
    x0 = np.array([start.get(s.name, _config_value(cfg, s.field)) for s in specs], float)
    for i, s in enumerate(specs):
        if s.name in start and not lo[i] <= x0[i] <= hi[i]:
            raise InputError(
                f"--start: {s.name} = {x0[i]:g} is outside its bounds [{lo[i]:g}, {hi[i]:g}]"
            )
    return np.asarray(np.clip(x0, lo, hi), dtype=float)


class _LiftProblem:
    """The lift residuals in scaled coordinates ``u`` in [0, 1]: ``x = lo + u (hi - lo)``.

    Every evaluation warm-starts from ``guess`` (set once, from the start values' equilibrium:
    a fixed guess keeps the residuals a deterministic function of the parameters). A row the
    model gives no lift costs ``penalty`` [g].
    """

    def __init__(
        self, cfg: Config, data: Table, fields: tuple[str, ...], lo: FloatArray, hi: FloatArray
    ) -> None:
        self.cfg, self.data, self.fields = cfg, data, fields
        self.lo, self.width = lo, hi - lo
        self.measured = data["lift_g"]
        self.guess: tuple[FloatArray, FloatArray] | None = None
        self.penalty = 10.0 * float(np.max(np.abs(self.measured))) + 100.0

    def config_at(self, x: FloatArray) -> Config:
        return self.cfg.with_updates({f: float(v) for f, v in zip(self.fields, x, strict=True)})

    def predict_at(self, u: FloatArray) -> Prediction:
        x = self.lo + np.clip(u, 0.0, 1.0) * self.width
        return predict_lift(self.config_at(x), self.data, self.guess)

    def residuals(self, u: FloatArray) -> FloatArray:
        r = self.predict_at(u).lift_g - self.measured
        return np.where(np.isfinite(r), r, self.penalty)

    def jacobian(self, u: FloatArray, step: float) -> FloatArray:
        """Central-difference Jacobian of the residuals [g per unit u] (one-sided at a bound)."""
        jac = np.empty((self.measured.size, u.size))
        for j in range(u.size):
            up, dn = u.copy(), u.copy()
            up[j] = min(1.0, u[j] + step)
            dn[j] = max(0.0, u[j] - step)
            jac[:, j] = (self.residuals(up) - self.residuals(dn)) / (up[j] - dn[j])
        return jac


def _check_sensitive(
    problem: _LiftProblem,
    u0: FloatArray,
    r0: FloatArray,
    specs: Sequence[FitParameter],
    x0: FloatArray,
    step: float,
) -> None:
    """InputError for a parameter whose change moves no row's predicted lift."""
    for j, s in enumerate(specs):
        u1 = u0.copy()
        u1[j] = u0[j] + step if u0[j] + step <= 1.0 else u0[j] - step
        d = problem.residuals(u1) - r0
        if np.all(np.abs(d) < 1e-12):
            raise InputError(
                f"{s.name}: changing {s.field} does not change the predicted lift at any row of "
                f"{problem.data.path} (at {x0[j]:g}); it cannot be fitted from these data"
            )


def _uncertainty(
    jac: FloatArray, s2: float, width: FloatArray, names: list[str]
) -> tuple[FloatArray, FloatArray, list[str]]:
    """(standard errors, correlation matrix, warnings) from ``s² (JᵀJ)⁻¹``; NaN where the
    Jacobian is singular (parameters not separately identifiable)."""
    p_count = len(names)
    _, sing, vt = np.linalg.svd(jac, full_matrices=False)
    tol = sing[0] * 1e-8 if sing.size and sing[0] > 0 else 1.0
    identifiable = sing > tol
    if np.all(identifiable):
        cov = covariance(jac, s2) * np.outer(width, width)
        se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov / np.outer(se, se)
        return se, corr, []
    weak = vt[~identifiable]
    involved = sorted({names[j] for row in weak for j in np.flatnonzero(np.abs(row) > 0.1)})
    warning = (
        "parameters " + ", ".join(involved) + " are not separately identifiable from these "
        "data (singular Jacobian); their uncertainties are undefined"
    )
    return np.full(p_count, np.nan), np.full((p_count, p_count), np.nan), [warning]


def _solution_warnings(
    names: Sequence[str],
    u: FloatArray,
    x: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    pred: Prediction,
) -> tuple[NDArray[np.bool_], list[str]]:
    """(which parameters sit at a bound, warnings on bounds, Eq 25's mu and infeasible rows)."""
    warnings: list[str] = []
    at_bound = (u <= 1e-6) | (u >= 1.0 - 1e-6)
    for j in (int(i) for i in np.flatnonzero(at_bound)):
        side = lo[j] if u[j] <= 0.5 else hi[j]
        warnings.append(
            f"{names[j]} = {x[j]:.4g} is at its bound {side:g}; its interval assumes an interior "
            "optimum (widen --bounds if the bound is not physical)"
        )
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
    return at_bound, warnings


def _check_request(
    cfg: Config,
    data: Table,
    names: list[str],
    start: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]],
) -> None:
    """InputError/DataError for start values or bounds of other parameters, a parameter the
    lift cannot fit under the configuration, or no more rows than parameters."""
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
    from scipy import optimize

    names = parse_parameters(list(names))
    start = dict(start or {})
    bounds = dict(bounds or {})
    _check_request(cfg, data, names, start, bounds)
    n, p_count = data.n_rows, len(names)
    specs = [PARAMETERS[nm] for nm in names]
    lo, hi = _bounds(specs, bounds)
    x0 = _start_values(cfg, specs, start, lo, hi)
    problem = _LiftProblem(cfg, data, tuple(s.field for s in specs), lo, hi)
    measured = problem.measured
    u0 = (x0 - lo) / problem.width
    pred0 = problem.predict_at(u0)
    if np.all(np.isfinite(pred0.guess[0])) if pred0.guess is not None else False:
        problem.guess = pred0.guess
    bad = np.flatnonzero(~np.isfinite(pred0.lift_g))
    if bad.size:
        i = int(bad[0])
        raise DataError(
            f"{data.where(i, 'power_w')}: the model gives no lift at {data['power_w'][i]:g} W, "
            f"ratio {data['ratio'][i]:g} with the start values ({pred0.reason[i] or 'undefined'})"
        )
    _check_sensitive(problem, u0, pred0.lift_g - measured, specs, x0, diff_step)
    res = optimize.least_squares(
        problem.residuals,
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
    r = problem.residuals(u)
    dof = n - p_count
    ssr = float(r @ r)
    s2 = ssr / dof
    x = lo + u * problem.width
    se, corr, warnings = _uncertainty(problem.jacobian(u, diff_step), s2, problem.width, names)
    tq = t_quantile(dof)
    pred = problem.predict_at(u)
    at_bound, more = _solution_warnings(names, u, x, lo, hi, pred)
    warnings += more
    if not res.success:
        warnings.append(f"least_squares stopped: {res.message}")
    return ModelFit(
        data=data,
        names=tuple(names),
        fields=problem.fields,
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
        r2=r_squared(measured, r),
        dof=dof,
        nfev=int(res.nfev),
        success=bool(res.success),
        message=str(res.message),
        replicate_std_g=_replicate_std(data),
        config=problem.config_at(x),
        warnings=tuple(warnings),
    )
