"""``hfwr calibrate``: fit the motor lines (Eqs 17-18) and, with ``--dc`` and a measured speed,
the first-order DC motor (``[motor]``) to bench data, and model parameters to measured lift
(docs/calibration.md).

Mounted in :mod:`hfwr.cli` as ``app.add_typer(calibrate_app, name="calibrate")``. Each command
turns an :class:`hfwr.errors.HfwrError` into one line on stderr (exit 2 for bad input, a
:class:`hfwr.errors.ConfigError` such as a malformed data file; 1 otherwise) and never prints a
traceback, whichever app it is mounted in. ``--json`` prints the fitted values, their
uncertainties and the fit metrics on stdout (no NaN: undefined values are ``null``).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import (
    BaseConfigOpt,
    JsonOpt,
    QuietOpt,
    check_output,
    echo_error,
    error_exit_code,
    error_text,
    new_typer,
)
from hfwr.cli.render import Output, render, table
from hfwr.errors import HfwrError, InputError

if TYPE_CHECKING:
    from rich.table import Table

    from hfwr.calibrate import Estimate, ModelFit, MotorFit

__all__ = ["FIT_PARAMETERS", "calibrate_app", "model", "motor"]

FIT_PARAMETERS = ("k", "mu_factor", "mu_fixed", "cl_max", "cd0", "cd90", "friction", "efficiency")
"""The names of :data:`hfwr.calibrate.PARAMETERS`, for ``--fit``'s help without importing the
fit (a test pins them)."""

calibrate_app = new_typer(
    help="Fit the model to bench data (Eqs 17-18) and to lift tests.",
)
"""The ``hfwr calibrate`` command group (``motor``, ``model``)."""

DataOpt = Annotated[
    Path, typer.Option("--data", "-d", help="CSV data file (see docs/calibration.md).")
]
OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        "-o",
        help="Write the whole effective configuration with the fitted values as TOML "
        "(usable as --config by every command).",
    ),
]
PlotOpt = Annotated[
    Path | None,
    typer.Option("--plot", help="Write a figure of data vs fit (.png, .pdf or .svg)."),
]


@contextmanager
def _one_line_errors() -> Iterator[None]:
    """hfwr errors and unwritable files as one line on stderr; exit 2 (bad input) or 1."""
    try:
        yield
    except HfwrError as err:
        echo_error(error_text(err))
        raise typer.Exit(error_exit_code(err)) from None
    except OSError as err:
        echo_error(str(err))
        raise typer.Exit(1) from None


def _g(value: Any, digits: int = 4) -> str:
    if value is None:
        return "—"
    x = float(value)
    return f"{x:.{digits}g}" if math.isfinite(x) else "—"


def _ci(lo: float, hi: float, value: float, se: float | None) -> str:
    """``[lo, hi]`` with enough digits that the two ends differ."""
    digits = 4
    if se is not None and math.isfinite(se) and se > 0 and value != 0:
        digits = max(4, math.ceil(math.log10(abs(value) / se)) + 2)
    return f"[{_g(lo, digits)}, {_g(hi, digits)}]"


# --------------------------------------------------------------------------- motor

_ESTIMATE_COLUMNS = ("value", "± 1 s.e.", "95 % CI")


def _estimate_table(title: str, first: str) -> Table:
    cols = [{"header": c, "no_wrap": True} for c in (first, *_ESTIMATE_COLUMNS)]
    return table(title, cols, [])


def _motor_view(fit: MotorFit) -> list[Any]:
    lines = _estimate_table(f"Motor fit (Eqs 17-18) of {fit.data.path}", "motors field")
    for f in fit.fits.values():
        lines.add_row(
            f.slope_field,
            f"{f.slope:.6g}",
            _g(f.slope_stderr, 2),
            _ci(*f.slope_ci95, f.slope, f.slope_stderr),
        )
        lines.add_row(
            f.offset_field,
            f"{f.offset:.6g}",
            "fixed at 0" if f.offset_fixed else _g(f.offset_stderr, 2),
            "—" if f.offset_fixed else _ci(*f.offset_ci95, f.offset, f.offset_stderr),
        )
    blocks: list[Any] = [
        lines,
        "R² (rows): " + ", ".join(f"{f.column} {f.r2:.6f} ({f.n})" for f in fit.fits.values()),
    ]
    if fit.kept:
        blocks.append("kept from the base configuration (not measured): " + ", ".join(fit.kept))
    if fit.data.ignored:
        blocks.append("ignored columns: " + ", ".join(fit.data.ignored))
    if fit.dc is not None:
        blocks += _dc_view(fit)
    elif fit.data.has("rpm"):
        blocks.append("rpm measured: add --dc to fit the DC motor parameters ([motor])")
    blocks += [f"warning: {w}" for w in fit.warnings]
    return blocks


def _estimate_row(out: Table, name: str, e: Estimate) -> None:
    out.add_row(name, f"{e.value:.6g}", _g(e.stderr, 2), _ci(*e.ci95, e.value, e.stderr))


def _dc_view(fit: MotorFit) -> list[Any]:
    d = fit.dc
    assert d is not None
    params = _estimate_table("DC motor fit ([motor], first-order model)", "parameter")
    meaning = "winding R" if d.voltage_at == "terminals" else "R + R_s"
    _estimate_row(params, "kv_rpm_per_v (speed)", d.kv)
    _estimate_row(params, f"resistance_ohm ({meaning})", d.resistance)
    if d.kv_torque is not None and d.no_load_current is not None:
        _estimate_row(params, "kv_rpm_per_v (torque)", d.kv_torque)
        _estimate_row(params, "no_load_current_a", d.no_load_current)
    # what fit_dc_motor fits: U - V_b = R I + omega_m/Kv, V_b held at the base brush_drop_v
    r_sym = "R" if d.voltage_at == "terminals" else "(R + R_s)"
    blocks: list[Any] = [
        params,
        f"U − V_b = {r_sym} I + ω_m/Kv (V_b = {d.brush_drop_v:g} V held fixed): "
        f"R² = {d.voltage_r2:.6f}, RMSE {d.voltage_rmse_v:.3g} V, "
        f"n = {d.voltage_n}, correlation(R, 1/Kv) = {d.correlation:+.3f}",
    ]
    if d.kv_consistency is not None:
        c = d.kv_consistency
        blocks.append(
            f"I = I0 + Kv Q_m: R² = {d.current_r2:.6f}, RMSE {d.current_rmse_a:.3g} A, "
            f"n = {d.current_n} (gear N = {d.gear_ratio:g}, eta = {d.gear_efficiency:g}, "
            f"Q_f = {d.friction_torque_nm:g} N m, torque at the {fit.torque_at})"
        )
        blocks.append(
            f"Kv consistency: speed − torque = {c['difference_rpm_per_v']:+.4g} rpm/V "
            f"(z = {c['z']:+.2f}, p = {c['p_value']:.3g}): "
            + ("consistent" if c["consistent"] else "NOT consistent")
            + f"; implied N eta = {c['gear_product_implied']:.4g}"
        )
    blocks.append(
        "written to [motor]: "
        + ", ".join(f"{k.removeprefix('motor.')} = {v:.6g}" for k, v in fit.dc_fields.items())
    )
    blocks += [f"note: {note}" for note in (*d.identifiable, *fit.dc_notes)]
    return blocks


def _check_dc_options(dc: bool, voltage_at: str | None, torque_at: str | None) -> None:
    from hfwr.calibrate import TORQUE_AT, VOLTAGE_AT

    if not dc:
        given = [o for o, v in (("--voltage-at", voltage_at), ("--torque-at", torque_at)) if v]
        if given:
            raise InputError(f"{' and '.join(given)}: only apply with --dc")
    if voltage_at is not None and voltage_at not in VOLTAGE_AT:
        raise InputError(
            f"--voltage-at = {voltage_at!r}: allowed values are {', '.join(VOLTAGE_AT)}"
        )
    if torque_at is not None and torque_at not in TORQUE_AT:
        raise InputError(f"--torque-at = {torque_at!r}: allowed values are {', '.join(TORQUE_AT)}")


def _fit_output(record: dict[str, Any], view: Any, out: Path | None, plot: Path | None) -> Output:
    """The fit's JSON (with the files it wrote) and its text view."""
    record["config_out"] = str(out) if out is not None else None
    record["plot"] = str(plot) if plot is not None else None
    return Output(record, view=view, written=[p for p in (out, plot) if p is not None])


@calibrate_app.command("motor")
def motor(
    data: DataOpt,
    out: OutOpt = None,
    config: BaseConfigOpt = None,
    json_out: JsonOpt = False,
    plot: PlotOpt = None,
    dc: Annotated[
        bool,
        typer.Option(
            "--dc",
            help="Also fit the first-order DC motor (Kv, R, and I0 with torque_nm) from the rpm "
            "column (motor shaft speed [rpm]) into [motor].",
        ),
    ] = False,
    voltage_at: Annotated[
        str | None,
        typer.Option(
            "--voltage-at",
            help="With --dc: voltage_v is read at the motor 'terminals' (default; fits the "
            "winding R) or is the averaged 'source' voltage D*V_s (fits R + R_s; "
            "resistance_ohm = fit - source_resistance_ohm).",
        ),
    ] = None,
    torque_at: Annotated[
        str | None,
        typer.Option(
            "--torque-at",
            help="With --dc: torque_nm at the 'rotor' (default, Eq 18's torque, through the "
            "[motor] rotation gear) or at the 'motor' shaft.",
        ),
    ] = None,
    rows: Annotated[
        bool,
        typer.Option(
            "--rows",
            help="With --json: every row's residual too (residual_rows); by default each fit's "
            "residuals are a summary (n, rms, max_abs, max_abs_line).",
        ),
    ] = False,
    quiet: QuietOpt = False,
) -> None:
    """Fit Eq 17 (I, U vs throttle) and Eq 18 (f, M vs throttle).

    Least squares.
    CSV columns: throttle_pct, current_a, voltage_v, optionally frequency_hz, torque_nm, rpm.
    Lines that are not measured keep the base configuration's coefficients. With --dc (needs
    rpm, the motor shaft speed) also U - V_b = R I + omega_m/Kv (V_b = motor.brush_drop_v
    held fixed) and, with torque_nm, I = I0 + Kv Q_m for the DC parameters of the 'motor'
    section.
    """
    with _one_line_errors():
        from hfwr.calibrate import fit_motor, load_bench_csv, motor_config_toml, motor_fit_figure
        from hfwr.config import load_config
        from hfwr.output.io import atomic_write_text, save_figure

        _check_dc_options(dc, voltage_at, torque_at)
        check_output(out, "--out")
        check_output(plot, "--plot", figure=True)
        cfg = load_config(config)
        bench = load_bench_csv(data)
        if dc and not bench.has("rpm"):
            raise InputError(
                f"--dc: {data} has no rpm column with values (the motor shaft speed [rpm]); the "
                "DC motor fit needs it"
            )
        fit = fit_motor(
            bench,
            cfg,
            dc=dc,
            torque_at=torque_at or "rotor",
            voltage_at=voltage_at or "terminals",
        )
        if out is not None:
            atomic_write_text(out, motor_config_toml(fit))
        if plot is not None:
            save_figure(motor_fit_figure(fit), plot)
        result = _fit_output(fit.to_dict(rows), lambda _d: _motor_view(fit), out, plot)
        render(result, json_out, quiet)


# --------------------------------------------------------------------------- model


def _residual_table(fit: ModelFit) -> Table:
    d = fit.data
    rows = [
        (
            str(i + 1),
            f"{d['power_w'][i]:g}",
            f"{d['ratio'][i]:g}",
            f"{d['lift_g'][i]:.2f}",
            f"{fit.prediction.lift_g[i]:.2f}" + ("" if fit.prediction.feasible[i] else " *"),
            f"{fit.residuals_g[i]:+.2f}",
        )
        for i in range(d.n_rows)
    ]
    caption = None
    if not fit.prediction.feasible.all():
        caption = "* the fitted model calls the point infeasible (see --json for why)"
    return table(
        "Residuals per trial (predicted − measured)",
        ["row", "P [W]", "ϑ", "lift [g]", "predicted [g]", "residual [g]"],
        rows,
        left=0,
        caption=caption,
    )


def _model_view(fit: ModelFit, residual_rows: bool) -> list[Any]:
    import numpy as np

    cols = [
        {"header": c, "no_wrap": True}
        for c in ("parameter", "start", "fitted", "± 1 s.e.", "95 % CI", "bounds")
    ]
    rows = [
        (
            name,
            _g(fit.start[i]),
            _g(fit.values[i], 5) + (" (at bound)" if fit.at_bound[i] else ""),
            _g(fit.stderr[i], 2),
            _ci(fit.ci_low[i], fit.ci_high[i], fit.values[i], fit.stderr[i]),
            f"[{fit.lower[i]:g}, {fit.upper[i]:g}]",
        )
        for i, name in enumerate(fit.names)
    ]
    start_rmse = float(np.sqrt(np.mean((fit.start_prediction.lift_g - fit.data["lift_g"]) ** 2)))
    rep = fit.replicate_std_g
    blocks: list[Any] = [
        table(f"Model fit of {fit.data.path} ({fit.data.n_rows} trials)", cols, rows),
        "config fields: "
        + ", ".join(f"{n} = {f}" for n, f in zip(fit.names, fit.fields, strict=True)),
        f"RMSE {fit.rmse_g:.3g} g (start {start_rmse:.3g} g), R² = {fit.r2:.5f}, "
        f"residual s.d. {fit.residual_std_g:.3g} g ({fit.dof} dof)"
        + (f", repeat-trial s.d. {rep:.3g} g" if rep is not None else "")
        + f", {fit.nfev} evaluations",
    ]
    if len(fit.names) > 1 and np.all(np.isfinite(fit.correlation)):
        pairs = [
            f"{fit.names[i]}/{fit.names[j]} {fit.correlation[i, j]:+.3f}"
            for i in range(len(fit.names))
            for j in range(i + 1, len(fit.names))
        ]
        blocks.append("correlation: " + ", ".join(pairs))
    if residual_rows:
        blocks.append(_residual_table(fit))
    if fit.data.ignored:
        blocks.append("ignored columns: " + ", ".join(fit.data.ignored))
    blocks += [f"warning: {w}" for w in fit.warnings]
    return blocks


@calibrate_app.command("model")
def model(
    data: DataOpt,
    fit: Annotated[
        str,
        typer.Option(
            "--fit",
            "-f",
            help="Comma list of parameters to fit: " + ", ".join(FIT_PARAMETERS) + ".",
        ),
    ],
    out: OutOpt = None,
    config: BaseConfigOpt = None,
    json_out: JsonOpt = False,
    plot: PlotOpt = None,
    start: Annotated[
        str | None,
        typer.Option("--start", help="Start values, e.g. k=0.8,mu_fixed=0.4 (default: config)."),
    ] = None,
    bounds: Annotated[
        str | None,
        typer.Option("--bounds", help="Bounds, e.g. k=0.5:0.99 (default: per parameter)."),
    ] = None,
    max_nfev: Annotated[
        int, typer.Option("--max-evaluations", min=1, help="Most model evaluations.")
    ] = 200,
    residuals: Annotated[
        bool,
        typer.Option("--residuals/--no-residuals", help="Print the residual of every trial."),
    ] = True,
    quiet: QuietOpt = False,
) -> None:
    """Fit model parameters to measured lift (least squares).

    Bounded least squares with 95 % intervals.
    CSV columns: power_w [W], ratio, lift_g [g], optionally rpm, frequency_hz [Hz]; repeated
    trials allowed. Parameters: k (pitch.k), mu_fixed, mu_factor (cycle.*), cl_max, cd0, cd90
    (aero.*, sinusoidal polar), friction (motors.friction_torque_nm [N m]), efficiency
    (motors.efficiency).
    """
    with _one_line_errors():
        from hfwr.calibrate import (
            fit_model,
            load_lift_csv,
            model_config_toml,
            model_fit_figure,
            parse_assignments,
            parse_parameters,
        )
        from hfwr.config import load_config
        from hfwr.output.io import atomic_write_text, save_figure

        check_output(out, "--out")
        check_output(plot, "--plot", figure=True)
        names = parse_parameters(fit)
        starts = parse_assignments(start, "--start")
        ranges = parse_assignments(bounds, "--bounds", ranges=True)
        cfg = load_config(config)
        trials = load_lift_csv(data)
        result = fit_model(cfg, trials, names, start=starts, bounds=ranges, max_nfev=max_nfev)
        if out is not None:
            atomic_write_text(out, model_config_toml(result))
        if plot is not None:
            save_figure(model_fit_figure(result), plot)
        output = _fit_output(result.to_dict(), lambda _d: _model_view(result, residuals), out, plot)
        render(output, json_out, quiet)
