"""``hfwr sweep``: total power × hybrid ratio (Eqs 17-25) and the best ratio per power.

Small grids are solved in this process; large ones (> :data:`CHUNKED_ABOVE` points), several
workers, a dask scheduler, ``--resume`` or a design grid take the chunked path of
:mod:`hfwr.analysis.parallel`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import (
    ConfigOpt,
    CsvOpt,
    JsonOpt,
    MotorModelOpt,
    PlotOpt,
    QuietOpt,
    RatiosOpt,
    WideOpt,
    check_output,
    with_motor_model,
)
from hfwr.cli.render import (
    Csv,
    Output,
    delayed_status,
    fmt,
    grid_tables,
    notes_lines,
    render,
    stderr_console,
    table,
    warning_lines,
)

if TYPE_CHECKING:
    import xarray as xr

    from hfwr.config import Config

__all__ = ["CHUNKED_ABOVE", "DEFAULT_POWERS_TEXT", "SWEEP_POINT_KEYS", "sweep"]

DEFAULT_POWERS_TEXT = "10,15,20,25,30"
"""``--power``'s default, :data:`hfwr.analysis.sweeps.DEFAULT_POWERS` as text (a test pins it)."""

CHUNKED_ABOVE = 5000
"""Grids with more points than this take the chunked path."""

SWEEP_POINT_KEYS = (
    "power_w",
    "ratio",
    "mu",
    "cz_mean",
    "lift_g",
    "efficiency_g_per_w",
    "power_electrical_w",
    "frequency_hz",
    "omega_rad_s",
    "feasible",
    "reason",
    "converged",
    "closure",
)
"""The keys of each record under ``"points"`` (a contract)."""

OPTIMUM_COLUMNS = (
    ("power_w", "P [W]"),
    ("ratio_max_cz", "ϑ max C_Z"),
    ("cz_max", "C_Z max"),
    ("ratio_max_lift", "ϑ max lift"),
    ("lift_max_g", "lift [g]"),
    ("cz_gain_vs_rotor", "C_Z gain"),
    ("lift_gain_vs_rotor", "lift gain"),
)
"""The optimum table's columns: (JSON key, header); gains are over ϑ = 0 (the caption)."""

WARNED = " !"
"""Appended to an optimum that carries a warning (the notes below the table say why)."""


def sweep_points(ds: xr.Dataset) -> list[dict[str, Any]]:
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


def lift_grid(data: dict[str, Any], wide: bool = False) -> list[Any]:
    """Lift [g] per power and ratio, the longer of the two axes down the rows; split into
    tables that fit the terminal unless ``wide``."""
    points = data["points"]
    powers = list(dict.fromkeys(p["power_w"] for p in points))
    ratios = list(dict.fromkeys(p["ratio"] for p in points))
    cell = {(p["power_w"], p["ratio"]): _marked(p["lift_g"], p["feasible"]) for p in points}
    all_feasible = all(p["feasible"] for p in points)
    caption = None if all_feasible else "* infeasible (why: --json)"
    if len(ratios) >= len(powers):
        title = "Lift [g] per ϑ (rows) and P (columns)"
        rows = [[f"{r:g}", *(cell[(p, r)] for p in powers)] for r in ratios]
        return grid_tables(
            title, "ϑ", [f"{p:g} W" for p in powers], rows, caption=caption, wide=wide
        )
    title = "Lift [g] per P [W] (rows) and ϑ (columns)"
    rows = [[f"{p:g}", *(cell[(p, r)] for r in ratios)] for p in powers]
    return grid_tables(title, "P [W]", [f"{r:g}" for r in ratios], rows, caption=caption, wide=wide)


def optimum_blocks(optimum: list[dict[str, Any]]) -> list[Any]:
    """The optimum per power (``!``: see the warnings printed below it)."""

    def cell(row: dict[str, Any], key: str) -> Any:
        warned = any(w["of"] == key for w in row.get("warnings", []))
        return fmt(row.get(key)) + WARNED if warned else row.get(key)

    opt = table(
        "Optimum hybrid ratio per power",
        [h for _, h in OPTIMUM_COLUMNS],
        [[cell(row, key) for key, _ in OPTIMUM_COLUMNS] for row in optimum],
        left=0,
        caption="gain: value at the optimum / value at ϑ = 0"
        + ("; ! see below" if any(row.get("warnings") for row in optimum) else ""),
    )
    names = {"ratio_max_cz": "ϑ max C_Z", "ratio_max_lift": "ϑ max lift"}
    items = [
        (f"{row['power_w']:g} W {names.get(w['of'], w['of'])} {fmt(row[w['of']])}", w)
        for row in optimum
        for w in row.get("warnings", [])
    ]
    return [opt, *warning_lines(items)]


def _view(data: dict[str, Any], wide: bool = False) -> list[Any]:
    """The lift grid, the optimum per power with its warnings, and the μ rule."""
    blocks: list[Any] = [*lift_grid(data, wide), *optimum_blocks(data["optimum"])]
    if "mu_rule" in data:
        blocks.append(notes_lines(f"μ rule: {data['mu_rule']}"))
    if not data["converged"]:
        blocks.append("warning: not every point converged (see --json or the netCDF file)")
    return blocks


def _marked(value: Any, feasible: bool) -> str:
    return fmt(value) + ("" if feasible else "*")


def sweep(
    power_w: Annotated[
        str,
        typer.Option(
            "--power",
            "--powers",
            "-p",
            help="Total powers P_total [W]: comma list or start:stop:step (stop included).",
        ),
    ] = DEFAULT_POWERS_TEXT,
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
    plot: PlotOpt = None,
    csv_path: CsvOpt = None,
    wide: WideOpt = False,
) -> None:
    """Sweep power × hybrid ratio (Eqs 17-25) for the best ratio.

    Lift [g] per total power [W] and ratio, and the ratio of largest C_Z and of largest lift
    per power. Optima within a grid step of a jump of the model (ϑ = 0 rest stop, ϑ = 1
    motor off, the polar's C_L jump) carry warnings. --plot: lift, ε and C_Z against ϑ per
    power. More than 5000 points, --workers, --scheduler, --resume or --grid: the chunked
    path (files in --out).
    """
    from hfwr.config import load_config
    from hfwr.ranges import parse_range

    cfg = with_motor_model(load_config(config), motor_model)
    powers = parse_range(power_w, "--power")
    ratio_values = parse_range(ratios, "--ratios")
    check_output(plot, "--plot", figure=True)
    check_output(csv_path, "--csv")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    n = len(powers) * len(ratio_values)
    silent = quiet or json_out
    if workers > 1 or scheduler is not None or resume or grid is not None or n > CHUNKED_ABOVE:
        _no_figure_on_the_chunked_path(plot, csv_path)
        result = _chunked_sweep(
            cfg, powers, ratio_values, out, workers, scheduler, resume, grid, silent
        )
        render(result, json_out, quiet)
        return
    from hfwr.analysis.optimal_ratio import sweep_with_optimum
    from hfwr.output.caveats import sweep_mu_rule, sweep_warnings
    from hfwr.readings import build_model

    with delayed_status(f"solving {n} operating points…", enabled=not silent):
        ds, optimum = sweep_with_optimum(cfg, powers, ratio_values)
        sweep_warnings(build_model(cfg), ds, optimum)
    written: list[Path] = []
    if out is not None:
        from hfwr.output.io import write_dataset, write_json

        written += write_dataset(ds, out, "sweep")
        written.append(write_json(out / "optimum.json", optimum))
    if plot is not None:
        from hfwr.output.plots import plot_sweep

        written.append(plot_sweep(ds, optimum, plot))
    data = {
        "points": sweep_points(ds),
        "optimum": optimum,
        "converged": bool(ds.attrs["converged"]),
        "efficiency_power": ds.attrs["efficiency_power"],
        "mu_rule": sweep_mu_rule(cfg),
    }
    csv_out = None
    if csv_path is not None:
        rows = [[p[k] for k in SWEEP_POINT_KEYS] for p in data["points"]]
        csv_out = Csv(csv_path, SWEEP_POINT_KEYS, rows)
    view = lambda d: _view(d, wide)  # noqa: E731
    render(Output(data, view=view, written=written, csv=csv_out, wide=wide), json_out, quiet)


def _no_figure_on_the_chunked_path(plot: Path | None, csv_path: Path | None) -> None:
    """--plot and --csv draw from one in-process sweep; the chunked path writes its files to
    --out (sweep.nc, sweep.csv) instead."""
    from hfwr.errors import InputError

    for value, option in ((plot, "--plot"), (csv_path, "--csv")):
        if value is not None:
            raise InputError(
                f"{option}: not on the chunked path (--workers, --scheduler, --resume, --grid or "
                f"more than {CHUNKED_ABOVE} points); use --out DIR for sweep.nc and sweep.csv"
            )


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
) -> Output:
    """The chunked, resumable, parallel path of `hfwr sweep` (hfwr.analysis.parallel)."""
    import json
    import tempfile

    from hfwr.analysis import parallel
    from hfwr.errors import InputError
    from hfwr.output.io import write_dataset

    if resume and out is None:
        raise InputError("--resume needs --out DIR (the folder holding the finished chunks)")
    cases = parallel.load_grid(grid, cfg) if grid is not None else None
    n_cases = len(cases) if cases else 1
    with tempfile.TemporaryDirectory(prefix="hfwr-sweep-") as tmp:
        store = out if out is not None else Path(tmp)
        with _ChunkProgress(len(powers) * n_cases, len(ratios), silent) as report:
            ds = parallel.run_sweep(
                cfg,
                powers,
                ratios,
                store,
                cases=cases,
                workers=workers,
                scheduler=scheduler,
                resume=resume,
                progress=report,
            )
        written = list(write_dataset(ds, out, "sweep")) if out is not None else []
        converged = bool(ds.attrs.get("converged", 1))
        if "case" in ds.dims:
            data: dict[str, Any] = {
                "cases": json.loads(ds.attrs["cases_json"]),
                "points": [sweep_points(ds.isel(case=i)) for i in range(ds.sizes["case"])],
                "converged": converged,
            }
        else:
            data = {"points": sweep_points(ds), "converged": converged}
        solved = f"solved {ds['lift_g'].size} operating points in {n_cases} case(s)"
    return Output(data, view=lambda _d: [solved], written=written)


class _ChunkProgress:
    """A rich progress bar over the chunks on stderr; ``with`` gives the ``progress`` callback."""

    def __init__(self, total: int, per_task: int, silent: bool) -> None:
        import time

        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self._clock = time.perf_counter
        self._t0 = self._clock()
        self._start: int | None = None
        self._per_task = per_task
        self._bar = Progress(
            TextColumn("sweep"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("chunks · {task.fields[rate]} points/s"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=stderr_console(),
            disable=silent,
        )
        self._task = self._bar.add_task("sweep", total=total, rate="–")

    def __enter__(self) -> Any:
        self._bar.__enter__()
        return self.report

    def __exit__(self, *exc: object) -> None:
        self._bar.__exit__(None, None, None)

    def report(self, done: int, total: int) -> None:
        """Move the bar to ``done`` of ``total`` chunks, with the rate since the first call."""
        if self._start is None:
            self._start = done
        dt = max(self._clock() - self._t0, 1e-9)
        rate = (done - self._start) * self._per_task / dt
        self._bar.update(self._task, completed=done, total=total, rate=f"{rate:,.0f}")
