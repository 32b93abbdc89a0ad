"""``hfwr explore``: one self-contained HTML page over a precomputed sweep (Bokeh, offline)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import (
    ConfigOpt,
    JsonOpt,
    MotorModelOpt,
    QuietOpt,
    RatiosOpt,
    check_output,
    with_motor_model,
)
from hfwr.cli.render import Output, delayed_status, render

__all__ = ["DEFAULT_CASES", "explore"]

DEFAULT_CASES = {"geometry.span_m": [0.12, 0.15, 0.18]}
"""The design cases without ``--grid``: the prototype's span and 20 % either side."""


def explore(
    out: Annotated[
        Path, typer.Option("--out", "-o", help="The HTML file to write.", dir_okay=False)
    ] = Path("explore.html"),
    power_w: Annotated[
        str,
        typer.Option(
            "--power", "--powers", "-p", help="Total powers P [W] of the sweep (the slider)."
        ),
    ] = "5:30:5",
    ratios: RatiosOpt = "0:1:0.05",
    grid: Annotated[
        Path | None,
        typer.Option(
            "--grid",
            help="Design-grid TOML ([grid], [montecarlo]) of the cases (default: span 0.12, "
            "0.15, 0.18 m).",
            dir_okay=False,
        ),
    ] = None,
    workers: Annotated[int, typer.Option("--workers", "-w", help="Local processes.")] = 1,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    motor_model: MotorModelOpt = None,
) -> None:
    """Write an interactive page: lift, ε, μ and Ω against ϑ, sliders for power and case.

    One self-contained HTML file (BokehJS inlined): no server, no network.
    """
    import tempfile

    from hfwr.analysis import parallel
    from hfwr.config import load_config
    from hfwr.output.explore import write_explore
    from hfwr.ranges import parse_range

    check_output(out, "--out")
    cfg = with_motor_model(load_config(config), motor_model)
    powers = parse_range(power_w, "--power")
    ratio_values = parse_range(ratios, "--ratios")
    if grid is not None:
        cases = parallel.load_grid(grid, cfg)
    else:
        cases = [{"geometry.span_m": v} for v in DEFAULT_CASES["geometry.span_m"]]
    n = len(cases) * len(powers) * len(ratio_values)
    with (
        delayed_status(f"solving {n} operating points…", enabled=not (quiet or json_out)),
        tempfile.TemporaryDirectory(prefix="hfwr-explore-") as tmp,
    ):
        ds = parallel.run_sweep(cfg, powers, ratio_values, tmp, cases=cases, workers=workers)
        ds = ds.load()
        path = write_explore(ds, cases, out, title=f"hfwr explore: {cfg.name}")
    doc: dict[str, Any] = {
        "path": str(path),
        "cases": cases,
        "powers": powers,
        "ratios": ratio_values,
        "points": n,
        "bytes": path.stat().st_size,
    }
    render(Output(doc, written=[path]), json_out, quiet)
