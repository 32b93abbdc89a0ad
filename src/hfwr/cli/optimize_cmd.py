"""``hfwr optimize``: the best design and hybrid ratio for a lift target (Eq 26) or a power.

The variables and their bounds come from the ``[optimize]`` section of a study file
(``--bounds``, default: the shipped ``hfwr/data/optimize.toml``); see docs/optimize.md.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, MotorModelOpt, QuietOpt, with_motor_model
from hfwr.cli.render import Output, fmt, render, stderr_console, table

if TYPE_CHECKING:
    from hfwr.config import Config
    from hfwr.config.design import OptimizeSection

__all__ = ["DEFAULT_OUT", "design_progress", "optimize", "study_file"]

DEFAULT_OUT = "optimize-out"
"""``--out``'s default folder."""

BoundsOpt = Annotated[
    Path | None,
    typer.Option(
        "--bounds",
        "-b",
        help="Study TOML with an [optimize] section: variables = {field = [lower, upper]}, "
        "choices, seed, population, generations (default: the shipped design space).",
        dir_okay=False,
    ),
]


def study_file(path: Path | None) -> Any:
    """The study file at ``path`` (None: the shipped ``data/optimize.toml``)."""
    from importlib import resources

    from hfwr.config.design import load_design_file

    if path is None:
        with resources.as_file(resources.files("hfwr").joinpath("data/optimize.toml")) as p:
            return load_design_file(p)
    return load_design_file(path)


def _objective_texts(
    lift: str | None, power: str | None, objectives: str | None, section: OptimizeSection
) -> list[str]:
    from hfwr.errors import InputError
    from hfwr.ranges import parse_range

    given = [o for o in (lift, power, objectives) if o is not None]
    if len(given) > 1:
        raise InputError("give one of --lift, --power or --objectives")
    if lift is not None:
        return [f"efficiency@{v:g}" for v in parse_range(lift, "--lift")]
    if power is not None:
        return [f"lift@{v:g}" for v in parse_range(power, "--power")]
    if objectives is not None:
        return [t for t in objectives.split(",") if t.strip()]
    if section.objectives:
        return list(section.objectives)
    raise InputError(
        "give --lift L [g], --power P [W] or --objectives (or objectives in the [optimize] section)"
    )


def _settings(
    section: OptimizeSection,
    seed: int | None,
    population: int | None,
    generations: int | None,
    polish: bool | None,
) -> OptimizeSection:
    from hfwr.config.design import validate_design

    data = section.model_dump()
    for key, value in (
        ("seed", seed),
        ("population", population),
        ("generations", generations),
        ("polish", polish),
    ):
        if value is not None:
            data[key] = value
    out = validate_design({"optimize": data}, "options").optimize
    assert out is not None
    return out


def design_progress(total: int, label: str, unit: str, silent: bool) -> Any:
    """A rich progress bar on stderr over evaluations, with the best value so far."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    bar = Progress(
        TextColumn(label),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("evaluations · best {task.fields[best]}"),
        console=stderr_console(),
        disable=silent,
        transient=True,
    )
    task = bar.add_task(label, total=total, best="–")

    def report(done: int, _batch: int, best: float | None) -> None:
        shown = "–" if best is None else f"{best:.4g} {unit}"
        bar.update(task, completed=min(done, total), total=max(total, done), best=shown)

    return bar, report


def _expected(n_free: int, s: OptimizeSection, multi: bool) -> int:
    import math

    if multi:
        return s.population * s.generations
    pop = max(1, math.ceil(s.population / n_free)) * n_free
    return pop * (s.generations + 1) + (s.polish_evaluations if s.polish else 0)


def _reference(cfg: Config, result: Any) -> dict[str, Any] | None:
    """The base configuration's best epsilon over the ratio grid 0:1:0.1 at the (first) lift
    target, as ``hfwr efficiency`` gives it: what the optimum is compared with."""
    from hfwr.analysis.constant_lift import efficiency

    o = result.problem.objectives[0]
    if o.kind != "efficiency_at":
        return None
    t = efficiency(cfg, [o.value]).targets[0]
    best = result.best[0]
    gain = (
        best[o.name] / t["efficiency_opt_g_per_w"]
        if best["feasible"] and t["efficiency_opt_g_per_w"]
        else None
    )
    return {
        "what": "the base configuration's best ratio on 0:1:0.1 (hfwr efficiency)",
        "lift_g": o.value,
        "ratio": t["ratio_opt"],
        "efficiency_g_per_w": t["efficiency_opt_g_per_w"],
        "gain": gain,
    }


def _view(doc: dict[str, Any]) -> list[Any]:
    members = doc.get("front", [doc])
    names = sorted({k for m in members for k in m["design"]})
    title = "Optimum" if "front" not in doc else f"Pareto front ({len(members)} members)"
    objs = list(members[0]["objectives"]) if members else []
    rows = [
        [
            *(m["objectives"][o] for o in objs),
            m["lift_g"],
            m["power_w"],
            m["efficiency_g_per_w"],
            *(m["design"].get(n) for n in names),
        ]
        for m in members
    ]
    blocks: list[Any] = [
        table(
            f"{title}: {doc['evaluations']} evaluations, "
            f"{fmt(doc['evaluations_per_s'])} evaluations/s"
            + ("" if doc["converged"] else " (not converged: see --json 'message')"),
            [*objs, "lift [g]", "P total [W]", "ε [g/W]", *names],
            rows,
            left=0,
        )
    ]
    ref = doc.get("reference")
    if ref:
        blocks.append(
            f"base configuration at {ref['lift_g']:g} g: ε = "
            f"{fmt(ref['efficiency_g_per_w'])} g/W at ϑ = {fmt(ref['ratio'])}; "
            f"optimum/base = {fmt(ref['gain'])}"
        )
    return blocks


def load_config_of(path: Path | None) -> Any:
    """:func:`hfwr.config.load_config` (imported when a command runs)."""
    from hfwr.config import load_config

    return load_config(path)


def _problem(
    cfg: Config,
    bounds: Path | None,
    lift: str | None,
    power: str | None,
    objectives: str | None,
    seed: int | None,
    population: int | None,
    generations: int | None,
    polish: bool | None,
) -> Any:
    """The optimisation problem the options and the study file describe (checked)."""
    from hfwr.analysis.design.evaluate import parse_objectives
    from hfwr.analysis.design.optimize import Problem
    from hfwr.analysis.design.space import space_from_bounds
    from hfwr.config.design import OptimizeSection

    section = study_file(bounds).optimize or OptimizeSection()
    settings = _settings(section, seed, population, generations, polish)
    objs = parse_objectives(_objective_texts(lift, power, objectives, settings), "--objectives")
    variables = dict(settings.variables)
    variables.setdefault("ratio", [0.0, 1.0])
    space = space_from_bounds(cfg, variables, settings.choices)
    return Problem(cfg, space, tuple(objs), settings)


def optimize(
    lift: Annotated[
        str | None,
        typer.Option(
            "--lift",
            "--lifts",
            "-l",
            help="Lift target(s) L [g]: maximise ε = L/P (Eq 26); two or more: a Pareto front.",
        ),
    ] = None,
    power: Annotated[
        str | None,
        typer.Option(
            "--power",
            "--powers",
            "-p",
            help="Total power(s) P [W]: maximise the lift at P.",
        ),
    ] = None,
    objectives: Annotated[
        str | None,
        typer.Option(
            "--objectives",
            help="Comma list of objectives, e.g. efficiency,lift,wing_area (with a power variable) "
            "or efficiency@30,efficiency@40.",
        ),
    ] = None,
    bounds: BoundsOpt = None,
    out: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="Folder for best.toml, history.nc/.csv, optimize.json/.png.",
            file_okay=False,
        ),
    ] = Path(DEFAULT_OUT),
    seed: Annotated[int | None, typer.Option("--seed", help="Override [optimize] seed.")] = None,
    population: Annotated[
        int | None,
        typer.Option(
            "--population",
            help="Override [optimize] population (candidates per generation).",
        ),
    ] = None,
    generations: Annotated[
        int | None,
        typer.Option(
            "--generations",
            help="Override [optimize] generations.",
        ),
    ] = None,
    polish: Annotated[
        bool | None,
        typer.Option(
            "--polish/--no-polish",
            help="Override [optimize] polish (a local search at the end).",
        ),
    ] = None,
    workers: Annotated[
        int, typer.Option("--workers", "-w", help="Local worker processes (one design per task).")
    ] = 1,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Address of a dask.distributed scheduler.")
    ] = None,
    resume: Annotated[
        bool,
        typer.Option(
            "--resume", help="Replay the saved run in --out, computing only what it lacks."
        ),
    ] = False,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    motor_model: MotorModelOpt = None,
) -> None:
    """Optimise the design and hybrid ratio: ε at a lift (Eq 26) or lift at a power.

    Differential evolution then a local polish (one objective), NSGA-II (several). Writes
    best.toml, a complete configuration for --config, the history and a plot to --out.
    """
    from hfwr.analysis.design.evaluate import Runner
    from hfwr.analysis.design.optimize import optimize as run_optimize
    from hfwr.errors import InputError
    from hfwr.output.design import optimize_document, write_optimize_files

    cfg = with_motor_model(load_config_of(config), motor_model)
    problem = _problem(cfg, bounds, lift, power, objectives, seed, population, generations, polish)
    objs, space, settings = problem.objectives, problem.space, problem.settings
    if out.exists() and not out.is_dir():
        raise InputError(f"--out = {out}: is a file, give a folder")
    silent = quiet or json_out
    bar, report = design_progress(
        _expected(len(space.free), settings, problem.multi), "optimize", objs[0].unit, silent
    )
    with bar:
        result = run_optimize(
            problem, runner=Runner(workers, scheduler), out_dir=out, resume=resume, progress=report
        )
    doc = optimize_document(result, None if problem.multi else _reference(cfg, result))
    written = [out / "history.nc", out / "history.csv", *write_optimize_files(result, out, doc)]
    render(Output(doc, view=_view, written=written), json_out, quiet)
