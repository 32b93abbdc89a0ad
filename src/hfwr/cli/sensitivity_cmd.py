"""``hfwr sensitivity``: global sensitivity (Sobol', Morris) of the model's answers to
uncertain inputs, from the ``[sensitivity]`` section of a study file (docs/optimize.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.optimize_cmd import study_file
from hfwr.cli.options import ConfigOpt, JsonOpt, MotorModelOpt, QuietOpt, with_motor_model
from hfwr.cli.render import Output, render, stderr_console, table

__all__ = ["ISHIGAMI", "ishigami", "sensitivity"]

ISHIGAMI = {"a": 7.0, "b": 0.1}
"""The Ishigami function's constants of the published indices (Sobol' & Levitan 1999)."""


def ishigami(x: Any) -> Any:
    """Ishigami & Homma (1990): sin x1 + a sin^2 x2 + b x3^4 sin x1, x in [-pi, pi]^3."""
    import numpy as np

    a, b = ISHIGAMI["a"], ISHIGAMI["b"]
    return (np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0]))[
        :, None
    ]


def _view(doc: dict[str, Any]) -> list[Any]:
    sobol = doc["method"] == "sobol"
    keys = ("S1", "S1_conf", "ST", "ST_conf") if sobol else ("mu_star", "mu_star_conf", "sigma")
    heads = ("S1", "± (CI)", "ST", "± (CI)") if sobol else ("μ*", "± (CI)", "σ")
    blocks: list[Any] = []
    for out in doc["outputs"]:
        per = doc["indices"][out]
        bad = doc["undefined_samples"][out]
        blocks.append(
            table(
                f"{out}: {doc['method']} indices over {doc['samples']} samples"
                + (f" ({bad} samples undefined: no indices)" if bad else ""),
                ["input", *heads],
                [[name, *(per[name][k] for k in keys)] for name in doc["inputs"]],
            )
        )
    return blocks


def _progress(total: int, silent: bool) -> Any:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    bar = Progress(
        TextColumn("sensitivity"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("samples"),
        console=stderr_console(),
        disable=silent,
        transient=True,
    )
    task = bar.add_task("sensitivity", total=total)

    def report(done: int, n: int) -> None:
        bar.update(task, completed=done, total=n)

    return bar, report


def sensitivity(
    inputs: Annotated[
        Path | None,
        typer.Option(
            "--inputs",
            "-i",
            help="Study TOML with a [sensitivity] section: inputs = {field = [low, high] | "
            "names | {dist = ...}}, outputs, method, samples (default: the shipped one).",
            dir_okay=False,
        ),
    ] = None,
    outputs: Annotated[
        str | None,
        typer.Option(
            "--outputs",
            help="Comma list, e.g. ratio_cz@15,gain@30,gain@40,lift@15 (@ a power [W] or a "
            "lift [g]).",
        ),
    ] = None,
    method: Annotated[
        str | None, typer.Option("--method", help="sobol (S1, ST) or morris (μ*, σ).")
    ] = None,
    samples: Annotated[
        int | None, typer.Option("--samples", help="Sobol' base sample N: N (D + 2) runs.")
    ] = None,
    trajectories: Annotated[
        int | None, typer.Option("--trajectories", help="Morris trajectories r: r (D + 1) runs.")
    ] = None,
    seed: Annotated[int | None, typer.Option("--seed", help="Override the seed.")] = None,
    ratios: Annotated[
        str,
        typer.Option("--ratios", "--ratio", "-r", help="Ratio grid of each sample's sweep."),
    ] = "0:1:0.1",
    reading: Annotated[
        str | None,
        typer.Option(
            "--reading",
            help="One of the readings of hfwr reproduce (one-pass, self-consistent-printed, "
            "one-pass-rest-max, one-pass-dc, ...) applied to the configuration.",
        ),
    ] = None,
    function: Annotated[
        str | None,
        typer.Option(
            "--function",
            help="ishigami: the Ishigami test function instead of the model (a check of the "
            "wiring against the published indices).",
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Folder for sensitivity.json, samples.nc/.csv and sensitivity.png.",
            file_okay=False,
        ),
    ] = None,
    workers: Annotated[int, typer.Option("--workers", "-w", help="Local processes.")] = 1,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Address of a dask.distributed scheduler.")
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    motor_model: MotorModelOpt = None,
) -> None:
    """Global sensitivity of the optimal ratio, the gains and the lift (Sobol', Morris).

    First-order and total Sobol' indices with confidence intervals, or Morris μ* and σ, per
    output and input; seeded. Inputs, outputs and sample sizes from the [sensitivity] section.
    """
    result = _run(
        inputs,
        outputs,
        method,
        samples,
        trajectories,
        seed,
        ratios,
        reading,
        function,
        workers,
        scheduler,
        config,
        motor_model,
        quiet or json_out,
    )
    doc = result.document()
    doc["reading"] = reading
    written: list[Path] = []
    if out is not None:
        written = _write(result, doc, out)
    render(Output(doc, view=_view, written=written), json_out, quiet)


def _settings(inputs: Path | None, outputs: str | None, overrides: dict[str, Any]) -> Any:
    """The [sensitivity] section of the study file with the command line's overrides."""
    from hfwr.config.design import SensitivitySection, validate_design

    section = study_file(inputs).sensitivity or SensitivitySection()
    data = section.model_dump()
    data.update({k: v for k, v in overrides.items() if v is not None})
    if outputs is not None:
        data["outputs"] = [t for t in outputs.split(",") if t.strip()]
    data["inputs"] = {
        k: (v if not isinstance(v, dict) else {a: b for a, b in v.items() if b is not None})
        for k, v in data["inputs"].items()
    }
    settings = validate_design({"sensitivity": data}, "options").sensitivity
    assert settings is not None
    return settings


def _run(
    inputs: Path | None,
    outputs: str | None,
    method: str | None,
    samples: int | None,
    trajectories: int | None,
    seed: int | None,
    ratios: str,
    reading: str | None,
    function: str | None,
    workers: int,
    scheduler: str | None,
    config: Path | None,
    motor_model: str | None,
    silent: bool,
) -> Any:
    """The sensitivity run the options ask for (the model, or the Ishigami check)."""
    import math

    from hfwr.analysis.design.evaluate import Runner
    from hfwr.analysis.design.sensitivity import (
        input_problem,
        model_function,
        parse_outputs,
        problem_from_specs,
        run_sensitivity,
    )
    from hfwr.config import load_config
    from hfwr.errors import InputError
    from hfwr.ranges import parse_range

    settings = _settings(
        inputs,
        outputs,
        {"method": method, "samples": samples, "trajectories": trajectories, "seed": seed},
    )
    if function is not None:
        if function != "ishigami":
            raise InputError(f"--function = {function!r}: the only test function is ishigami")
        problem = problem_from_specs({f"x{i}": [-math.pi, math.pi] for i in (1, 2, 3)})
        return run_sensitivity(problem, ishigami, settings, ["ishigami"])
    cfg = with_motor_model(load_config(config), motor_model)
    if reading is not None:
        from hfwr.output.runs import READINGS

        if reading not in READINGS:
            raise InputError(f"--reading = {reading!r}: one of {', '.join(READINGS)}")
        cfg = cfg.with_updates(READINGS[reading])
    parsed = parse_outputs(settings.outputs or ["ratio_cz@15", "gain@30", "gain@40"])
    names = [f"{n}@{v:g}" for n, v in parsed]
    problem = input_problem(cfg, settings.inputs)
    ratio_values = parse_range(ratios, "--ratios")
    bar, report = _progress(0, silent)
    with bar, Runner(workers, scheduler) as runner:
        f = model_function(cfg, problem, parsed, ratio_values, runner, report)
        return run_sensitivity(problem, f, settings, names)


def _write(result: Any, doc: dict[str, Any], out: Path) -> list[Path]:
    import xarray as xr

    from hfwr.output.design import sensitivity_figure
    from hfwr.output.io import save_figure, write_dataset, write_json

    out.mkdir(parents=True, exist_ok=True)
    ds = xr.Dataset(
        {
            **{f"in:{n}": ("sample", result.x[:, i]) for i, n in enumerate(result.inputs)},
            **{f"out:{n}": ("sample", result.y[:, j]) for j, n in enumerate(result.outputs)},
        },
        attrs={"title": f"hfwr sensitivity samples ({result.method})"},
    )
    written = list(write_dataset(ds, out, "samples"))
    written.append(write_json(out / "sensitivity.json", doc))
    fig = sensitivity_figure(result.indices, result.method, result.inputs)
    written.append(save_figure(fig, out / "sensitivity.png"))
    return written
