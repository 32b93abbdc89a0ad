"""``hfwr sweep``: total power × hybrid ratio (Eqs 17-25) and the best ratio per power.

Small grids are solved in this process; large ones (> :data:`CHUNKED_ABOVE` points), several
workers, a dask scheduler, ``--resume`` or a design grid take the chunked path of
:mod:`hfwr.analysis.parallel`. Both paths print the same tables and write the same files
(sweep.nc, sweep.csv, optimum.json) as one result set under the folder's lock
(:mod:`hfwr.output.results`); a design grid adds a summary per case and the best case.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import (
    MAX_POINTS,
    ConfigOpt,
    CsvOpt,
    DynamicsOpt,
    JsonOpt,
    MaxPointsOpt,
    MotorModelOpt,
    PlotOpt,
    QuietOpt,
    RatiosOpt,
    WideOpt,
    check_count,
    check_out_folder,
    check_output,
    check_powers,
    check_workers,
    output_folder,
    with_dynamics,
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

__all__ = ["CHUNKED_ABOVE", "DEFAULT_POWERS_TEXT", "SWEEP_POINT_KEYS", "best_case", "sweep"]

DEFAULT_POWERS_TEXT = "10,15,20,25,30"
"""``--power``'s default, :data:`hfwr.analysis.grid.DEFAULT_POWERS` as text (a test pins it)."""

CHUNKED_ABOVE = 5000
"""Grids with more points than this take the chunked path."""

CHUNK_POINTS = 2000
"""Points per chunk of the chunked path (:data:`hfwr.analysis.parallel.CHUNK_POINTS`, pinned
by a test): ``--workers N`` on a grid of at most this many points solves it in this process,
as one chunk would."""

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
    "figure_of_merit",
    "reynolds_max",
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


SUMMARY_COLUMNS = (
    ("lift_max_g", "lift [g]"),
    ("lift_power_w", "P [W]"),
    ("ratio_max_lift", "ϑ"),
    ("cz_max", "C_Z max"),
)
"""The columns of the design-grid table after the case's values (the rest: --json)."""


def _best(rows: list[dict[str, Any]], key: str) -> dict[str, Any] | None:
    """The optimum row with the largest ``key`` (None where no power has a feasible one)."""
    usable = [r for r in rows if r.get(key) is not None]
    return max(usable, key=lambda r: r[key]) if usable else None


def case_summary(index: int, updates: dict[str, Any], rows: list[dict[str, Any]]) -> dict:
    """One design case in a line: its largest lift and C_Z over the grid, and where."""
    lift, cz = _best(rows, "lift_max_g"), _best(rows, "cz_max")
    return {
        "case": index,
        "updates": updates,
        "lift_max_g": lift["lift_max_g"] if lift else None,
        "lift_power_w": lift["power_w"] if lift else None,
        "ratio_max_lift": lift["ratio_max_lift"] if lift else None,
        "cz_max": cz["cz_max"] if cz else None,
        "cz_power_w": cz["power_w"] if cz else None,
        "ratio_max_cz": cz["ratio_max_cz"] if cz else None,
        "feasible_powers": sum(r.get("lift_max_g") is not None for r in rows),
    }


def best_case(summary: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The case of the largest feasible lift anywhere on its grid (the first of equals)."""
    usable = [s for s in summary if s["lift_max_g"] is not None]
    if not usable:
        return None
    best = max(usable, key=lambda s: (s["lift_max_g"], -s["case"]))
    return {**best, "criterion": "largest feasible lift over the power x ratio grid"}


def _grid_view(data: dict[str, Any]) -> list[Any]:
    """The design-grid form: a summary row per case and the best case."""
    keys = sorted({k for c in data["cases"] for k in c})
    rows = [
        [s["case"], *(s["updates"].get(k) for k in keys), *(s[c] for c, _ in SUMMARY_COLUMNS)]
        for s in data["summary"]
    ]
    headers = ["case", *(k.rsplit(".", 1)[-1] for k in keys), *(h for _, h in SUMMARY_COLUMNS)]
    blocks: list[Any] = [
        table(
            f"Design grid: {len(rows)} cases, the largest lift of each (at P, ϑ)",
            headers,
            rows,
            left=0,
        )
    ]
    best = data["best_case"]
    if best is None:
        blocks.append("best case: none (no case has a feasible point)")
    else:
        where = ", ".join(
            f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
            for k, v in best["updates"].items()
        )
        blocks.append(
            f"best case: {best['case']} ({where or 'the base configuration'}): "
            f"{fmt(best['lift_max_g'])} g at {fmt(best['lift_power_w'])} W, "
            f"ϑ = {fmt(best['ratio_max_lift'])}"
        )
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
            "--out",
            "-o",
            help="Folder for sweep.nc, sweep.csv and optimum.json (one result set, written "
            "whole, with manifest.json last; locked while the sweep runs).",
            file_okay=False,
        ),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    workers: Annotated[
        int,
        typer.Option(
            "--workers", "-w", help="Local worker processes (chunked sweep; at most the CPUs)."
        ),
    ] = 1,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Address of a dask.distributed scheduler, tls://host:port or tcp://host:port "
            "(chunked sweep). The cluster runs the code it is sent and its results are "
            "unpickled here: use only a cluster you trust.",
        ),
    ] = None,
    scheduler_security: Annotated[
        Path | None,
        typer.Option(
            "--scheduler-security",
            help="TLS settings for --scheduler: a TOML file with ca_file, cert_file, key_file, "
            "require_encryption (docs/grids.md). Default: dask's own configuration.",
            dir_okay=False,
        ),
    ] = None,
    resume: Annotated[
        bool,
        typer.Option(
            "--resume",
            help="Keep the finished chunks in --out whose checksums match, compute the rest.",
        ),
    ] = False,
    grid: Annotated[
        Path | None,
        typer.Option(
            "--grid",
            help="Design-grid TOML ([grid], [montecarlo]): one sweep per case, a summary per "
            "case and the best case (docs/grids.md).",
        ),
    ] = None,
    max_points: MaxPointsOpt = MAX_POINTS,
    motor_model: MotorModelOpt = None,
    plot: PlotOpt = None,
    csv_path: CsvOpt = None,
    wide: WideOpt = False,
    dynamics: DynamicsOpt = None,
) -> None:
    """Sweep power × hybrid ratio (Eqs 17-25) for the best ratio.

    Lift [g] per total power [W] and ratio, and the ratio of largest C_Z and of largest lift
    per power. Optima within a grid step of a jump of the model (ϑ = 0 rest stop, ϑ = 1
    motor off, the polar's C_L jump) carry warnings. --plot: lift, ε and C_Z against ϑ per
    power. More than 5000 points, --workers (on more than 2000 points), --scheduler,
    --resume or --grid: the chunked path (chunks in --out/sweep.chunks), with the same tables
    and files (no --plot or --csv there: use the files in --out).
    """
    from hfwr.config import load_config
    from hfwr.ranges import parse_range

    hint = "; pass --max-points N to allow more"
    cfg = with_dynamics(with_motor_model(load_config(config), motor_model), dynamics)
    powers = parse_range(power_w, "--power", max_points, hint)
    ratio_values = parse_range(ratios, "--ratios", max_points, hint)
    check_output(plot, "--plot", figure=True)
    check_output(csv_path, "--csv")
    n = len(powers) * len(ratio_values)
    check_count(n, max_points, "--power × --ratios")
    check_powers(cfg, powers)
    check_workers(workers)
    # --workers splits a grid into chunks; a grid of one chunk has nothing to split
    chunked = (
        (workers > 1 and n > CHUNK_POINTS) or scheduler is not None or resume or grid is not None
    )
    security = _check_scheduler(scheduler, scheduler_security)
    if resume and out is None:
        from hfwr.errors import InputError

        raise InputError("--resume needs --out DIR (the folder holding the finished chunks)")
    out = check_out_folder(out)
    silent = quiet or json_out
    if chunked or n > CHUNKED_ABOVE:
        _no_figure_on_the_chunked_path(plot, csv_path)
    with output_folder(out):
        if chunked or n > CHUNKED_ABOVE:
            job = _Chunked(cfg, powers, ratio_values, out, workers, scheduler, security, resume)
            result = job.run(grid, max_points, silent)
        else:
            result = _plain_sweep(cfg, powers, ratio_values, out, silent, (plot, csv_path, wide))
    render(result, json_out, quiet)


def _check_scheduler(scheduler: str | None, security_file: Path | None) -> Any:
    """The scheduler address checked and the TLS settings loaded, before anything is solved."""
    from hfwr.errors import InputError

    if scheduler is None:
        if security_file is not None:
            raise InputError("--scheduler-security: only applies with --scheduler")
        return None
    from hfwr.analysis.parallel import check_scheduler_address, load_security

    address = check_scheduler_address(scheduler)
    if security_file is None:
        return None
    if not address.startswith("tls://"):
        raise InputError(f"--scheduler = {address}: --scheduler-security needs a tls:// address")
    return load_security(security_file)


def _publish(out: Path | None, write: Any) -> list[Path]:
    """Write a result set with ``write(folder)`` into ``out``, whole or not at all."""
    if out is None:
        return []
    from hfwr.output.results import result_set

    with result_set(out, "sweep") as rs:
        write(rs.staging)
    return rs.published


def _plain_sweep(
    cfg: Config,
    powers: list[float],
    ratios: list[float],
    out: Path | None,
    silent: bool,
    extras: tuple[Path | None, Path | None, bool],
) -> Output:
    """The in-process path: solve, then publish sweep.nc, sweep.csv, optimum.json; ``extras``
    = (--plot, --csv, --wide)."""
    plot, csv_path, wide = extras
    from hfwr.analysis.optimal_ratio import sweep_with_optimum
    from hfwr.output.caveats import sweep_mu_rule, sweep_warnings
    from hfwr.readings import build_model

    n = len(powers) * len(ratios)
    with delayed_status(f"solving {n} operating points…", enabled=not silent):
        ds, optimum = sweep_with_optimum(cfg, powers, ratios)
        sweep_warnings(build_model(cfg), ds, optimum)

    def write(folder: Path) -> None:
        from hfwr.output.io import write_dataset, write_json

        write_dataset(ds, folder, "sweep")
        write_json(folder / "optimum.json", optimum)

    written = _publish(out, write)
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
    return Output(data, view=view, written=written, csv=csv_out, wide=wide)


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


class _Chunked:
    """The chunked, resumable, parallel path of `hfwr sweep` (hfwr.analysis.parallel)."""

    def __init__(
        self,
        cfg: Config,
        powers: list[float],
        ratios: list[float],
        out: Path | None,
        workers: int,
        scheduler: str | None,
        security: Any,
        resume: bool,
    ) -> None:
        self.cfg, self.powers, self.ratios, self.out = cfg, powers, ratios, out
        self.workers, self.scheduler, self.security, self.resume = (
            workers,
            scheduler,
            security,
            resume,
        )

    def run(self, grid: Path | None, max_points: int, silent: bool) -> Output:
        """Solve the chunks, merge them and publish the files, under one progress bar."""
        import tempfile

        with _ChunkProgress(len(self.powers) * len(self.ratios), silent) as bar:
            cases = None
            if grid is not None:
                from hfwr.analysis import parallel

                bar.stage("reading the design grid")
                cases = parallel.load_grid(grid, self.cfg)
                bar.points *= len(cases)
                check_count(bar.points, max_points, "--grid cases × --power × --ratios")
            with tempfile.TemporaryDirectory(prefix="hfwr-sweep-") as tmp:
                store = self.out if self.out is not None else Path(tmp)
                result = self._solve(store, cases, bar)
                bar.stage("writing files")
                doc, optimum_file = _chunked_document(result, self.cfg)
                written = _publish(self.out, lambda f: _write_chunked(f, result, optimum_file))
                bar.finish()
        view = _view if "cases" not in doc else _grid_view
        return Output(doc, view=view, written=written)

    def _solve(self, store: Path, cases: Any, bar: _ChunkProgress) -> Any:
        from hfwr.analysis import parallel

        bar.stage("solving")
        return parallel.run_chunked(
            self.cfg,
            self.powers,
            self.ratios,
            store,
            cases=cases,
            workers=self.workers,
            scheduler=self.scheduler,
            security=self.security,
            resume=self.resume,
            progress=bar.report,
        )


def _chunked_document(result: Any, cfg: Config) -> tuple[dict[str, Any], Any]:
    """(the JSON document, optimum.json's content) of a merged chunked sweep: the same keys
    as the in-process path (the optimum's warnings, the μ rule, which power ε divides)."""
    from hfwr.output.caveats import sweep_mu_rule, sweep_warnings
    from hfwr.readings import build_model

    ds = result.dataset
    converged = bool(ds.attrs.get("converged", 1))
    if "case" not in ds.dims:
        sweep_warnings(build_model(cfg), ds, result.optimum)
        doc = {
            "points": sweep_points(ds),
            "optimum": result.optimum,
            "converged": converged,
            "efficiency_power": ds.attrs.get("efficiency_power"),
            "mu_rule": sweep_mu_rule(cfg),
        }
        return doc, result.optimum
    summary = [
        case_summary(i, case, rows)
        for i, (case, rows) in enumerate(zip(result.cases, result.optimum, strict=True))
    ]
    best = best_case(summary)
    doc = {
        "cases": result.cases,
        "points": [sweep_points(ds.isel(case=i)) for i in range(ds.sizes["case"])],
        "optimum": result.optimum,
        "summary": summary,
        "best_case": best,
        "converged": converged,
    }
    per_case = [
        {"case": s["case"], "updates": s["updates"], "optimum": rows, "summary": s}
        for s, rows in zip(summary, result.optimum, strict=True)
    ]
    return doc, {"cases": per_case, "best_case": best}


def _write_chunked(folder: Path, result: Any, optimum_file: Any) -> None:
    from hfwr.output.io import write_dataset, write_json

    write_dataset(result.dataset, folder, "sweep")
    write_json(folder / "optimum.json", optimum_file)


class _ChunkProgress:
    """A rich progress bar on stderr over the whole command: the chunks, then the files.

    ``with`` gives the bar; :meth:`report` is the ``progress`` callback of the chunks,
    :meth:`stage` names what runs now.
    """

    def __init__(self, points: int, silent: bool) -> None:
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
        self.points = points  # points of the whole grid
        self._bar = Progress(
            TextColumn("sweep: {task.fields[stage]}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("steps · {task.fields[rate]} points/s"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=stderr_console(),
            disable=silent,
        )
        self._task = self._bar.add_task("sweep", total=None, rate="–", stage="starting")
        self._total = 0

    def __enter__(self) -> _ChunkProgress:
        self._bar.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.__exit__(None, None, None)

    def stage(self, text: str) -> None:
        """Name the stage that runs now."""
        self._bar.update(self._task, stage=text)

    def report(self, done: int, total: int) -> None:
        """``done`` of ``total`` chunks finished; one more step counts the files."""
        if self._start is None:
            self._start = done
        self._total = total
        dt = max(self._clock() - self._t0, 1e-9)
        rate = (done - self._start) * self.points / max(total, 1) / dt
        self._bar.update(self._task, completed=done, total=total + 1, rate=f"{rate:,.0f}")

    def finish(self) -> None:
        """Every step done (the files are written)."""
        self._bar.update(self._task, completed=self._total + 1, total=self._total + 1, stage="done")
