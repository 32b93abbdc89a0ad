"""The ``hfwr`` command line: configuration, power split, kinematics, operating points, sweeps.

Every command takes ``--config FILE`` (default: the shipped prototype) and ``--json``. Inputs
and outputs use degrees and grams where the names say so (``beta_deg``, ``lift_g``); the models
underneath are SI. Exit status: 0 on success (an infeasible operating point is a valid answer),
2 for bad input (an :class:`hfwr.errors.ConfigError`, or a usage error) with one line on stderr
and no traceback, 1 for any other :class:`hfwr.errors.HfwrError` or a file that cannot be
written. JSON never holds NaN: undefined values are ``null``.
"""

from __future__ import annotations

import json
import math
import sys
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer
from numpy.typing import NDArray
from rich.console import Console
from rich.table import Table
from typer.core import TyperGroup

from hfwr.analysis import (
    DEFAULT_LIFTS,
    DEFAULT_POWERS,
    VARIABLES,
    decompose_gain,
    parse_range,
    sweep_with_optimum,
)
from hfwr.analysis import efficiency as analysis_efficiency
from hfwr.cli.calibrate import calibrate_app
from hfwr.cli.options import (
    ConfigOpt,
    JsonOpt,
    MotorModelOpt,
    check_output,
    echo_error,
    echo_json,
    error_exit_code,
    error_text,
    plain_console,
    with_motor_model,
)
from hfwr.config import Config, load_config
from hfwr.errors import ConfigError, HfwrError, InputError
from hfwr.output.io import toml_lines, write_csv, write_dataset, write_json
from hfwr.physics.kinematics import check_mu
from hfwr.physics.power import split_power
from hfwr.point import OperatingPoint, operating_point
from hfwr.readings import wing_motion

FloatArray = NDArray[np.float64]


def _click_exception_class() -> type[Exception]:
    """click's ClickException, whether typer vendors click or depends on it."""
    for cls in typer.BadParameter.__mro__:
        if cls.__name__ == "ClickException":
            return cls
    raise ImportError("typer.BadParameter does not derive from ClickException")


_ClickException = _click_exception_class()


class _OneLineErrors(TyperGroup):
    """The root command: turns hfwr errors and usage errors into one line on stderr.

    Used both by the console script and by ``typer.testing.CliRunner``, so tests see exactly
    what a user sees.
    """

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        windows_expand_args: bool = True,
        **extra: Any,
    ) -> Any:
        def run() -> Any:
            return super(_OneLineErrors, self).main(
                args=args,
                prog_name=prog_name,
                complete_var=complete_var,
                standalone_mode=False,
                windows_expand_args=windows_expand_args,
                **extra,
            )

        if not standalone_mode:
            return run()
        try:
            rv = run()
        except HfwrError as err:
            echo_error(error_text(err))
            sys.exit(error_exit_code(err))
        except _ClickException as err:
            code = int(getattr(err, "exit_code", 2))
            if type(err).__name__ == "NoArgsIsHelpError":  # the help is the message
                text = err.format_message()  # type: ignore[attr-defined]
                if text:
                    typer.echo(text)
                sys.exit(code)
            ctx = getattr(err, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            echo_error(err.format_message() + hint)  # type: ignore[attr-defined]
            sys.exit(code)
        except typer.Abort:
            echo_error("aborted")
            sys.exit(1)
        except OSError as err:
            echo_error(str(err))
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    cls=_OneLineErrors,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_show_locals=False,
    help="Model of the Hybrid Flapping Wing Rotor (power split, kinematics, operating points, "
    "hybrid-ratio sweeps). Units: SI, angles in degrees, lift in grams-force.",
)
config_app = typer.Typer(no_args_is_help=True, help="Show or check a configuration file.")
app.add_typer(config_app, name="config")
app.add_typer(calibrate_app, name="calibrate")

RatiosOpt = Annotated[
    str,
    typer.Option(
        "--ratios", "-r", help="Hybrid ratios: comma list or start:stop:step (stop included)."
    ),
]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress indicator.")]


# --------------------------------------------------------------------------- helpers


def _fmt(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):.4g}" if math.isfinite(value) else "—"
    return str(value)


def _values(text: str, option: str) -> tuple[list[float], bool]:
    """Numbers of an option that takes one number, a comma list or start:stop:step; and whether
    it was given as a list."""
    return parse_range(text, option), ("," in text or ":" in text)


def _pair(a: tuple[str, list[float]], b: tuple[str, list[float]]) -> tuple[FloatArray, FloatArray]:
    """Two value lists paired elementwise; a single value is broadcast to the other's length."""
    (name_a, va), (name_b, vb) = a, b
    if len(va) != len(vb) and len(va) != 1 and len(vb) != 1:
        raise InputError(
            f"{name_a} has {len(va)} values and {name_b} has {len(vb)}: give lists of equal "
            "length (paired) or a single value (used for all)"
        )
    x, y = np.broadcast_arrays(np.asarray(va, float), np.asarray(vb, float))
    return np.array(x), np.array(y)


@contextmanager
def _delayed_status(message: str, enabled: bool, delay_s: float = 1.0) -> Iterator[None]:
    """A rich spinner on stderr, shown only once the block has run for ``delay_s`` seconds."""
    if not enabled:
        yield
        return
    status = Console(stderr=True).status(message)
    lock = threading.Lock()
    state = {"done": False, "started": False}

    def start() -> None:
        with lock:
            if not state["done"]:
                status.start()
                state["started"] = True

    timer = threading.Timer(delay_s, start)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        with lock:
            state["done"] = True
            if state["started"]:
                status.stop()


# --------------------------------------------------------------------------- config


@config_app.command("show")
def config_show(config: ConfigOpt = None, json_out: JsonOpt = False) -> None:
    """Print the effective configuration (TOML, or JSON with --json)."""
    data = load_config(config).model_dump()
    if json_out:
        echo_json(data)
    else:
        typer.echo("\n".join(toml_lines(data)))


@config_app.command("check")
def config_check(
    file: Annotated[
        Path | None,
        typer.Argument(help="Configuration to check (default: --config, else the prototype)."),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Validate a configuration: 'FILE: ok', or one line per problem on stderr (exit 2)."""
    path = file if file is not None else config
    label = str(path) if path is not None else "prototype.toml"
    try:
        load_config(path)
    except ConfigError as err:
        if json_out:
            echo_json({"file": label, "ok": False, "problems": err.problems})
        for line in err.problems:
            typer.echo(line, err=True)
        raise typer.Exit(2) from None
    if json_out:
        echo_json({"file": label, "ok": True, "problems": []})
    else:
        typer.echo(f"{label}: ok")


# --------------------------------------------------------------------------- power

POWER_KEYS = (
    "power_w",
    "ratio",
    "throttle_input",
    "throttle_flap",
    "throttle_rot",
    "frequency_hz",
    "torque_nm",
    "power_flap_w",
    "power_rot_w",
    "feasible",
    "reason",
)
_POWER_UNITS = {
    "power_w": "W",
    "ratio": "",
    "throttle_input": "%",
    "throttle_flap": "%",
    "throttle_rot": "%",
    "frequency_hz": "Hz",
    "torque_nm": "N m",
    "power_flap_w": "W",
    "power_rot_w": "W",
    "feasible": "",
    "reason": "",
}


@app.command()
def power(
    power_w: Annotated[
        str,
        typer.Option("--power", "-p", help="Total electrical power [W]: a number or a comma list."),
    ],
    ratio: Annotated[
        str,
        typer.Option("--ratio", "-r", help="Hybrid ratio ϑ in [0, 1]: a number or a comma list."),
    ],
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Split a total power between the flap and rotation motors (Eqs 17-22).

    Lists of equal length are paired; a single value is used for every entry of the other list.
    """
    cfg = load_config(config)
    (pv, p_list), (rv, r_list) = _values(power_w, "--power"), _values(ratio, "--ratio")
    p, r = _pair(("--power", pv), ("--ratio", rv))
    sp = split_power(p, r, cfg.motors)
    records = [{k: getattr(sp, k)[i] for k in POWER_KEYS} for i in range(p.size)]
    if json_out:
        echo_json(records if (p_list or r_list) else records[0])
        return
    table = Table(title=f"Power split ({cfg.name})")
    table.add_column("quantity")
    table.add_column("unit")
    for i in range(len(records)):
        table.add_column(f"#{i + 1}" if len(records) > 1 else "value", justify="right")
    for key in POWER_KEYS:
        table.add_row(key, _POWER_UNITS[key], *(_fmt(rec[key]) for rec in records))
    plain_console().print(table)


# --------------------------------------------------------------------------- kinematics

MAX_SAMPLES = 1_000_000


def _kinematics_record(cfg: Config, f: float, mu: float, k: float, n: int) -> dict[str, Any]:
    """One period sampled at n instants, t = 0 at the start of the upstroke, t_s[-1] = T
    (where the phase wraps to 0); a static wing (f = 0) over a 1 s window."""
    static = f == 0.0
    period = 1.0 if static else 1.0 / f
    t = np.linspace(0.0, period, n)
    s = np.linspace(0.0, 1.0, n) % 1.0
    wm = wing_motion(cfg, f, mu, s, k=k)
    return {
        "frequency_hz": f,
        "mu": mu,
        "k": k,
        "t_s": t,
        "beta_deg": np.degrees(wm.beta),
        "beta_dot_deg_s": np.degrees(wm.beta_dot),
        "phi_deg": np.degrees(wm.phi),
        "static": static,
    }


@app.command()
def kinematics(
    frequency: Annotated[
        str,
        typer.Option(
            "--frequency", "-f", help="Flapping frequency f [Hz] >= 0: a number or a comma list."
        ),
    ],
    mu: Annotated[
        str | None,
        typer.Option(
            "--mu",
            help="Upstroke fraction μ in (0, 1): a number or a comma list "
            "(default: cycle.mu_fixed).",
        ),
    ] = None,
    k: Annotated[
        float | None,
        typer.Option("--k", help="Pitch stepping fraction k in [0, 1] (default: pitch.k)."),
    ] = None,
    samples: Annotated[
        int, typer.Option("--samples", "-n", help="Samples over one period (>= 2).")
    ] = 201,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    csv_path: Annotated[
        Path | None,
        typer.Option("--csv", help="Write t_s, beta_deg, beta_dot_deg_s, phi_deg to this CSV."),
    ] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Write a figure of β, φ, β̇ (e.g. PNG).")
    ] = None,
) -> None:
    """Flap angle β, flap rate β̇ and pitch φ over one period (Eqs 3-12), in degrees."""
    cfg = load_config(config)
    fv, f_list = _values(frequency, "--frequency")
    mv, m_list = _values(mu, "--mu") if mu is not None else ([cfg.cycle.mu_fixed], False)
    f_arr, mu_arr = _pair(("--frequency", fv), ("--mu", mv))
    if np.any(f_arr < 0.0):
        raise InputError(
            f"--frequency = {f_arr[f_arr < 0][0]:g} Hz: the flapping frequency must be >= 0 Hz"
        )
    check_mu(mu_arr)
    kk = cfg.pitch.k if k is None else float(k)
    if not (math.isfinite(kk) and 0.0 <= kk <= 1.0):
        raise InputError(f"--k = {kk:g}: the pitch stepping fraction must be in [0, 1]")
    if not 2 <= samples <= MAX_SAMPLES:
        raise InputError(f"--samples = {samples}: the number of samples must be in [2, 1000000]")
    check_output(csv_path, "--csv")
    check_output(plot, "--plot")
    records = [
        _kinematics_record(cfg, float(f), float(m), kk, samples)
        for f, m in zip(f_arr, mu_arr, strict=True)
    ]
    is_list = f_list or m_list
    written: list[Path] = []
    if csv_path is not None:
        cols = ["t_s", "beta_deg", "beta_dot_deg_s", "phi_deg"]
        header = ["frequency_hz", "mu", *cols] if is_list else cols
        rows = [
            ([rec["frequency_hz"], rec["mu"]] if is_list else []) + [rec[c][i] for c in cols]
            for rec in records
            for i in range(samples)
        ]
        written.append(write_csv(csv_path, header, rows))
    if plot is not None:
        from hfwr.output.plots import plot_kinematics

        written.append(plot_kinematics(records, plot))
    if json_out:
        echo_json(records if is_list else records[0])
        return
    table = Table(title=f"Wing kinematics ({cfg.name}), {samples} samples per series")
    table.add_column("quantity")
    table.add_column("unit")
    for i in range(len(records)):
        table.add_column(f"#{i + 1}" if len(records) > 1 else "value", justify="right")
    summary_rows = (
        ("frequency f", "Hz", lambda rec: rec["frequency_hz"]),
        ("upstroke fraction μ", "", lambda rec: rec["mu"]),
        ("stepping fraction k", "", lambda rec: rec["k"]),
        ("time window", "s", lambda rec: rec["t_s"][-1]),
        ("flap β min", "deg", lambda rec: rec["beta_deg"].min()),
        ("flap β max", "deg", lambda rec: rec["beta_deg"].max()),
        ("pitch φ min", "deg", lambda rec: rec["phi_deg"].min()),
        ("pitch φ max", "deg", lambda rec: rec["phi_deg"].max()),
        ("flap rate |β̇| max", "deg/s", lambda rec: np.abs(rec["beta_dot_deg_s"]).max()),
    )
    for label, unit, get in summary_rows:
        table.add_row(label, unit, *(_fmt(get(rec)) for rec in records))
    console = plain_console()
    console.print(table)
    if any(rec["static"] for rec in records):
        console.print("f = 0: a static wing, shown over a 1 s window.")
    console.print("The time series: --json or --csv FILE.")
    for path in written:
        console.print(f"wrote {path}")


# --------------------------------------------------------------------------- point

_EXTRA_UNITS = {
    "power_w": ("W", "total electrical power P_total"),
    "ratio": ("1", "hybrid ratio ϑ"),
    "mechanical_power_w": ("W", "rotation shaft power plus flapping power into the air"),
}


def _print_point(op: OperatingPoint) -> None:
    units = {**VARIABLES, **_EXTRA_UNITS}
    table = Table(title=f"Operating point: P = {op.power_w:g} W, ϑ = {op.ratio:g}, μ = {op.mu:g}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    table.add_column("meaning")
    for key, value in op.summary().items():
        unit, meaning = units.get(key, ("", ""))
        table.add_row(key, _fmt(value), "" if unit == "1" else unit, meaning)
    console = plain_console()
    console.print(table)
    if not op.feasible:
        console.print(f"infeasible: {op.reason}")


@app.command()
def point(
    power_w: Annotated[float, typer.Option("--power", "-p", help="Total electrical power [W].")],
    ratio: Annotated[float, typer.Option("--ratio", "-r", help="Hybrid ratio ϑ in [0, 1].")],
    mu: Annotated[
        float | None,
        typer.Option("--mu", help="Upstroke fraction μ in (0, 1) (default: cycle.mu_fixed)."),
    ] = None,
    omega: Annotated[
        float | None,
        typer.Option("--omega", help="Prescribed rotation speed Ω [rad/s] (default: solved)."),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Write a figure of one cycle (e.g. PNG).")
    ] = None,
    motor_model: MotorModelOpt = None,
) -> None:
    """Solve one operating point: throttles, f, Ω, v_i, force coefficients, lift, efficiency.

    An infeasible point is a valid answer (feasible: false, with a reason; exit 0).
    """
    cfg = with_motor_model(load_config(config), motor_model)
    check_output(plot, "--plot")
    op = operating_point(cfg, power_w, ratio, mu, omega)
    if plot is not None:
        from hfwr.output.plots import plot_point

        plot_point(op, plot)
    if json_out:
        echo_json(op.summary())
        return
    _print_point(op)
    if plot is not None:
        plain_console().print(f"wrote {plot}")


# --------------------------------------------------------------------------- sweep

SWEEP_POINT_KEYS = (
    "power_w",
    "ratio",
    "mu",
    "cz_mean",
    "lift_g",
    "efficiency_g_per_w",
    "frequency_hz",
    "omega_rad_s",
    "feasible",
    "reason",
    "converged",
    "closure",
)


def _sweep_points(ds: Any) -> list[dict[str, Any]]:
    """One record per (power, ratio) grid point, power-major."""
    out = []
    variables = [k for k in SWEEP_POINT_KEYS if k not in ("power_w", "ratio")]
    values = {k: ds[k].values for k in variables}
    for i, p in enumerate(ds["power"].values):
        for j, r in enumerate(ds["ratio"].values):
            rec: dict[str, Any] = {"power_w": p, "ratio": r}
            rec.update({k: values[k][i, j] for k in variables})
            out.append(rec)
    return out


def _print_sweep(ds: Any, optimum: list[dict[str, Any]], converged: bool) -> None:
    console = plain_console()
    lift = ds["lift_g"].values
    feasible = ds["feasible"].values
    table = Table(title="Lift [g] over total power (rows) and hybrid ratio ϑ (columns)")
    table.add_column("P [W]", justify="right")
    for r in ds["ratio"].values:
        table.add_column(f"{r:g}", justify="right")
    for i, p in enumerate(ds["power"].values):
        cells = [_fmt(v) + ("" if ok else "*") for v, ok in zip(lift[i], feasible[i], strict=True)]
        table.add_row(f"{p:g}", *cells)
    if not feasible.all():
        table.caption = "* infeasible point (see --json for the reason)"
    console.print(table)
    opt = Table(title="Optimum hybrid ratio per power")
    cols = (
        ("power_w", "P [W]"),
        ("ratio_max_cz", "ϑ at max C_Z"),
        ("cz_max", "C_Z max"),
        ("ratio_max_lift", "ϑ at max lift"),
        ("lift_max_g", "lift max [g]"),
        ("cz_gain_vs_rotor", "C_Z gain vs ϑ=0"),
        ("lift_gain_vs_rotor", "lift gain vs ϑ=0"),
    )
    for _, title in cols:
        opt.add_column(title, justify="right")
    for row in optimum:
        opt.add_row(*(_fmt(row.get(key)) for key, _ in cols))
    console.print(opt)
    if not converged:
        console.print("warning: not every point converged (see --json or the netCDF file)")


@app.command()
def sweep(
    power_w: Annotated[
        str,
        typer.Option(
            "--power", "-p", help="Total powers [W]: comma list or start:stop:step (stop included)."
        ),
    ] = ",".join(f"{p:g}" for p in DEFAULT_POWERS),
    ratios: RatiosOpt = "0:1:0.1",
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", "-o", help="Folder for sweep.nc, sweep.csv and optimum.json.", file_okay=False
        ),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    workers: Annotated[
        int, typer.Option("--workers", "-w", help="Local worker processes (chunked sweep).")
    ] = 1,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler", help="Address of a dask.distributed scheduler (chunked sweep)."
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Keep finished chunks in --out and compute the rest.")
    ] = False,
    grid: Annotated[
        Path | None,
        typer.Option("--grid", help="Design-grid TOML ([grid], [montecarlo]): one sweep per case."),
    ] = None,
    motor_model: MotorModelOpt = None,
) -> None:
    """Sweep total power × hybrid ratio (Eqs 17-25) and find the best ratio per power."""
    cfg = with_motor_model(load_config(config), motor_model)
    powers = parse_range(power_w, "--power")
    ratio_values = parse_range(ratios, "--ratios")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    n = len(powers) * len(ratio_values)
    chunked = workers > 1 or scheduler is not None or resume or grid is not None or n > 5000
    if chunked:
        _chunked_sweep(
            cfg,
            powers,
            ratio_values,
            out,
            workers,
            scheduler,
            resume,
            grid,
            quiet or json_out,
            json_out,
        )
        return
    with _delayed_status(f"solving {n} operating points…", enabled=not (quiet or json_out)):
        ds, optimum = sweep_with_optimum(cfg, powers, ratio_values)
    converged = bool(ds.attrs["converged"])
    written: list[Path] = []
    if out is not None:
        written += write_dataset(ds, out, "sweep")
        written.append(write_json(out / "optimum.json", optimum))
    if json_out:
        echo_json({"points": _sweep_points(ds), "optimum": optimum, "converged": converged})
        return
    _print_sweep(ds, optimum, converged)
    for path in written:
        plain_console().print(f"wrote {path}")


def _chunked_sweep(
    cfg: Config,
    powers: list[float],
    ratios: list[float],
    out: Path | None,
    workers: int,
    scheduler: str | None,
    resume: bool,
    grid: Path | None,
    silent: bool,
    json_out: bool,
) -> None:
    """The chunked, resumable, parallel path of `hfwr sweep` (hfwr.analysis.parallel)."""
    import tempfile

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from hfwr.analysis import parallel

    if resume and out is None:
        raise InputError("--resume needs --out DIR (the folder holding the finished chunks)")
    cases = parallel.load_grid(grid, cfg) if grid is not None else None
    n_cases = len(cases) if cases else 1
    per_task = len(ratios)
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="hfwr-sweep-")
        out = Path(tmp.name)
    progress = Progress(
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("chunks · {task.fields[rate]} points/s"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        disable=silent,
    )
    import time as _time

    t0 = _time.perf_counter()
    start_done: list[int] = []
    with progress:
        task = progress.add_task("sweep", total=len(powers) * n_cases, rate="–")

        def report(done: int, total: int) -> None:
            if not start_done:
                start_done.append(done)
            dt = max(_time.perf_counter() - t0, 1e-9)
            rate = (done - start_done[0]) * per_task / dt
            progress.update(task, completed=done, total=total, rate=f"{rate:,.0f}")

        ds = parallel.run_sweep(
            cfg,
            powers,
            ratios,
            out,
            cases=cases,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            progress=report,
        )
    converged = bool(ds.attrs.get("converged", 1))
    written: list[Path] = []
    if tmp is None:
        written += write_dataset(ds, out, "sweep")
    if json_out:
        if "case" in ds.dims:
            echo_json(
                {
                    "cases": json.loads(ds.attrs["cases_json"]),
                    "points": [_sweep_points(ds.isel(case=i)) for i in range(ds.sizes["case"])],
                    "converged": converged,
                }
            )
        else:
            echo_json({"points": _sweep_points(ds), "converged": converged})
    else:
        console = plain_console()
        console.print(f"solved {ds['lift_g'].size} operating points in {n_cases} case(s)")
        for path in written:
            console.print(f"wrote {path}")
    if tmp is not None:
        tmp.cleanup()


# --------------------------------------------------------------------------- motor


@app.command()
def motor(
    throttle: Annotated[
        float,
        typer.Option(
            "--throttle",
            help="Throttle Thr [%], 0-100; the PWM duty is D0 + (1 - D0) Thr/100 (0 at Thr = 0), "
            "D0 = motor.duty_offset.",
        ),
    ],
    load_torque: Annotated[
        float | None, typer.Option("--load-torque", help="Load torque at the gear output [N m].")
    ] = None,
    omega: Annotated[
        float | None, typer.Option("--omega", help="Speed at the gear output [rad/s].")
    ] = None,
    which: Annotated[
        str, typer.Option("--motor", help="Which motor: rotation (rotor gear) or flap (crank).")
    ] = "rotation",
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """DC motor model (QPROP motor1 with source and gear stages): currents, powers, losses.

    The JSON has the throttle in % (``throttle``) and the PWM duty it gives (``duty``).
    """
    from hfwr.physics.motor import motors_from_config, operate, state_as_dict

    cfg = load_config(config)
    motors = motors_from_config(cfg.motor)
    if which not in motors:
        raise InputError(f"--motor = {which!r}: allowed values are rotation, flap")
    if (load_torque is None) == (omega is None):
        raise InputError("give exactly one of --load-torque NM or --omega RAD_S")
    state = operate(motors[which], throttle, load_torque_nm=load_torque, omega_rad_s=omega)
    record = state_as_dict(state)
    if json_out:
        echo_json(record)
        return
    table = Table(title=f"{which} motor at {throttle:g} % throttle")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for key, value in record.items():
        table.add_row(key, _fmt(value))
    plain_console().print(table)


# --------------------------------------------------------------------------- efficiency


@app.command()
def efficiency(
    lift: Annotated[
        str,
        typer.Option("--lift", "-l", help="Lift targets [g]: comma list or start:stop:step."),
    ] = ",".join(f"{v:g}" for v in DEFAULT_LIFTS),
    ratios: RatiosOpt = "0:1:0.1",
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", "-o", help="Folder for efficiency.nc/.csv and targets.json.", file_okay=False
        ),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    decompose: Annotated[
        bool,
        typer.Option(
            "--decompose",
            help="Split each gain over ratio 0 into load sharing (both motors on a "
            "non-flapping rotor) and flapping.",
        ),
    ] = False,
    motor_model: MotorModelOpt = None,
) -> None:
    """Constant-lift efficiency (Eq 26, Fig 21): the power each ratio needs for each lift."""
    cfg = with_motor_model(load_config(config), motor_model)
    lifts = parse_range(lift, "--lift")
    ratio_values = parse_range(ratios, "--ratios")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    n = len(lifts) * len(ratio_values)
    with _delayed_status(f"solving {n} constant-lift points…", enabled=not (quiet or json_out)):
        sol = analysis_efficiency(cfg, lifts, ratio_values)
        decomposition = decompose_gain(cfg, eff=sol) if decompose else None
    written: list[Path] = []
    if out is not None:
        written += write_dataset(sol.dataset, out, "efficiency")
        written.append(write_json(out / "targets.json", sol.targets))
        if decomposition is not None:
            written.append(write_json(out / "decomposition.json", decomposition))
    if json_out:
        doc: dict[str, Any] = {
            "targets": sol.targets,
            "mu_rule": sol.dataset.attrs["mu_rule"],
            "mu_converged": bool(sol.dataset.attrs["mu_converged"]),
            "motor_model": cfg.readings.motor_model,
        }
        if decomposition is not None:
            doc["decomposition"] = decomposition
        echo_json(doc)
        return
    console = plain_console()
    table = Table(title="Constant-lift efficiency ε = L/P [g/W] (Eq 26)")
    table.add_column("lift [g]", justify="right")
    for r in ratio_values:
        table.add_column(f"{r:g}", justify="right")
    table.add_column("ϑ opt", justify="right")
    table.add_column("gain vs ϑ=0", justify="right")
    for t in sol.targets:
        cells = [
            _fmt(p["efficiency_g_per_w"]) + ("" if p["feasible"] else "*") for p in t["points"]
        ]
        table.add_row(
            _fmt(t["lift_g"]), *cells, _fmt(t["ratio_opt"]), _fmt(t["efficiency_ratio_vs_rotor"])
        )
    table.caption = "* infeasible: target not reachable inside the motors' range (see --json)"
    console.print(table)
    if decomposition is not None:
        dec = Table(
            title=f"Gain over ratio 0 = load sharing × flapping ({cfg.readings.motor_model})"
        )
        for col in ("lift [g]", "ϑ opt", "total", "load sharing", "flapping", "share of log-gain"):
            dec.add_column(col, justify="right")
        for d in decomposition:
            dec.add_row(
                *(
                    _fmt(d[k])
                    for k in (
                        "lift_g",
                        "ratio_opt",
                        "gain_total",
                        "gain_load_sharing",
                        "gain_flapping",
                        "share_of_log_gain_load_sharing",
                    )
                )
            )
        console.print(dec)
    for path in written:
        console.print(f"wrote {path}")


# --------------------------------------------------------------------------- reproduce


@app.command()
def reproduce(
    out: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help="Folder for figures, data, claims and the report.", file_okay=False
        ),
    ] = Path("reproduce-out"),
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress messages.")] = False,
) -> None:
    """The paper's analysis in one command: figures 14, 16-19, 21, data, claims, report.html."""
    from hfwr.output.report import reproduce as run_reproduce

    cfg = load_config(config)
    console = Console(stderr=True)
    say = (lambda _m: None) if (quiet or json_out) else (lambda m: console.print(f"[dim]{m}[/dim]"))
    result = run_reproduce(cfg, out, progress=say)
    if json_out:
        echo_json(result.claims)
        return
    if quiet:
        return
    readings = list(dict.fromkeys(k.split(":")[0] for k in result.claims["readings"]))
    table = Table(
        title=f"Claims of the paper, per reading: C_Z criterion / lift criterion "
        f"({result.seconds:.0f} s)",
        caption="✓ holds  ✗ fails  – not evaluable (no self-consistent μ); why: report.html",
    )
    table.add_column("claim", overflow="fold", max_width=34)
    for name in readings:
        table.add_column(name, justify="center", overflow="fold")

    def mark(c: dict[str, Any], key: str) -> str:
        if not c["evaluable"][key]:
            return "–"
        return "✓" if c["holds"][key] else "✗"

    for c in result.claims["claims"]:
        cells = [f"{mark(c, f'{n}:cz')} / {mark(c, f'{n}:lift')}" for n in readings]
        table.add_row(f"{c['id']} {c['text']}", *cells)
    out_console = plain_console()
    out_console.print(table)
    out_console.print(f"wrote {len(result.files)} files to {result.out_dir} (open report.html)")


def main() -> None:
    """Entry point of the ``hfwr`` console script."""
    app(prog_name="hfwr")


if __name__ == "__main__":
    main()
