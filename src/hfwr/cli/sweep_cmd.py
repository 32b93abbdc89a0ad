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
    JsonOpt,
    MotorModelOpt,
    QuietOpt,
    RatiosOpt,
    with_motor_model,
)
from hfwr.cli.render import Output, delayed_status, fmt, render, stderr_console, table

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
    ("ratio_max_cz", "ϑ at max C_Z"),
    ("cz_max", "C_Z max"),
    ("ratio_max_lift", "ϑ at max lift"),
    ("lift_max_g", "lift max [g]"),
    ("cz_gain_vs_rotor", "C_Z gain vs ϑ=0"),
    ("lift_gain_vs_rotor", "lift gain vs ϑ=0"),
)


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


def _view(data: dict[str, Any]) -> list[Any]:
    """The lift grid (rows: power, columns: ratio) and the optimum per power."""
    points = data["points"]
    powers = list(dict.fromkeys(p["power_w"] for p in points))
    ratios = list(dict.fromkeys(p["ratio"] for p in points))
    n = len(ratios)
    rows = [
        [f"{power:g}", *(_marked(p["lift_g"], p["feasible"]) for p in points[i * n : (i + 1) * n])]
        for i, power in enumerate(powers)
    ]
    all_feasible = all(p["feasible"] for p in points)
    lift = table(
        "Lift [g] over total power (rows) and hybrid ratio ϑ (columns)",
        ["P [W]", *(f"{r:g}" for r in ratios)],
        rows,
        left=0,
        caption=None if all_feasible else "* infeasible point (see --json for the reason)",
    )
    opt = table(
        "Optimum hybrid ratio per power",
        [h for _, h in OPTIMUM_COLUMNS],
        [[row.get(key) for key, _ in OPTIMUM_COLUMNS] for row in data["optimum"]],
        left=0,
    )
    blocks: list[Any] = [lift, opt]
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
) -> None:
    """Sweep power × hybrid ratio (Eqs 17-25) for the best ratio.

    Lift [g] per total power [W] and ratio, and the ratio of largest C_Z and of largest lift
    per power. More than 5000 points, --workers, --scheduler, --resume or --grid: the chunked
    path (files in --out).
    """
    from hfwr.config import load_config
    from hfwr.ranges import parse_range

    cfg = with_motor_model(load_config(config), motor_model)
    powers = parse_range(power_w, "--power")
    ratio_values = parse_range(ratios, "--ratios")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    n = len(powers) * len(ratio_values)
    silent = quiet or json_out
    if workers > 1 or scheduler is not None or resume or grid is not None or n > CHUNKED_ABOVE:
        result = _chunked_sweep(
            cfg, powers, ratio_values, out, workers, scheduler, resume, grid, silent
        )
        render(result, json_out, quiet)
        return
    from hfwr.analysis.optimal_ratio import sweep_with_optimum

    with delayed_status(f"solving {n} operating points…", enabled=not silent):
        ds, optimum = sweep_with_optimum(cfg, powers, ratio_values)
    written: list[Path] = []
    if out is not None:
        from hfwr.output.io import write_dataset, write_json

        written += write_dataset(ds, out, "sweep")
        written.append(write_json(out / "optimum.json", optimum))
    data = {
        "points": sweep_points(ds),
        "optimum": optimum,
        "converged": bool(ds.attrs["converged"]),
        "efficiency_power": ds.attrs["efficiency_power"],
    }
    render(Output(data, view=_view, written=written), json_out, quiet)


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
