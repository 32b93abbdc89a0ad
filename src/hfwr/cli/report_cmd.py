"""``hfwr report``: a design report for your own rotor (hfwr.output.rotor_report)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, QuietOpt, RatiosOpt
from hfwr.cli.render import Output, fmt, notes_lines, progress_printer, render, table

__all__ = ["report"]


def _view(doc: dict[str, Any]) -> list[Any]:
    """The answers (best ratio per power and per lift), the envelope, what sets Ω."""
    from hfwr.cli.efficiency_cmd import best_ratio_blocks
    from hfwr.cli.sweep_cmd import optimum_blocks

    blocks: list[Any] = [f"Design report — {doc['config']}"]
    blocks += optimum_blocks(doc["at_power"])
    blocks += best_ratio_blocks(doc["at_lift"])
    env = doc["envelope"]
    blocks.append(
        table(
            f"Feasible envelope: {100 * env['feasible_share']:.0f} % of the grid is feasible",
            ["limit that binds", "points", "where"],
            [[x["limit"], x["count"], x["where"]] for x in env["limits"]],
        )
        if env["limits"]
        else "Feasible envelope: no limit binds anywhere on the grid"
    )
    blocks += [
        notes_lines(f"Ω set by {x['closure']} ({x['count']} points): {x['meaning']}")
        for x in doc["omega"]
    ]
    for s in doc["sensitivity"][1:]:
        at = "; ".join(
            f"{lift} g: ϑ {fmt(v['ratio_opt'])}, ε {fmt(v['efficiency_opt_g_per_w'])} g/W"
            for lift, v in s["at_lift"].items()
        )
        blocks.append(notes_lines(f"if {s['change']}: {at}"))
    return blocks


def report(
    config: ConfigOpt = None,
    power_w: Annotated[
        str,
        typer.Option(
            "--power",
            "--powers",
            "-p",
            help="Your total powers P_total [W]: comma list or start:stop:step.",
        ),
    ] = "10,15,20,25,30",
    lift: Annotated[
        str,
        typer.Option(
            "--lift",
            "--lifts",
            "-l",
            help="Your lift targets L [g]: comma list or start:stop:step.",
        ),
    ] = "30,35,40",
    ratios: RatiosOpt = "0:1:0.1",
    out: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="Folder for design_report.html, design.json, figures and data.",
            file_okay=False,
        ),
    ] = Path("report-out"),
    sensitivity: Annotated[
        bool,
        typer.Option(
            "--sensitivity/--no-sensitivity",
            help="Re-solve the best ratio with the rest stop, the motor model and the polar "
            "changed, one at a time.",
        ),
    ] = True,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """A design report for your rotor: lift, ε, best ratio, envelope, what sets Ω.

    At your powers [W] and lift targets [g]: lift and ε per ratio, the best ratio (with a
    warning where it sits on a jump of the model), which throttle or energy limit binds where,
    what sets Ω, and the assumptions that drive the answer (how far the best ratio moves when
    each changes). Writes design_report.html and design.json; --json prints design.json.
    """
    from hfwr.config import load_config
    from hfwr.output.rotor_report import design_report, write_design_report
    from hfwr.ranges import parse_range

    cfg = load_config(config)
    powers = parse_range(power_w, "--power")
    lifts = parse_range(lift, "--lift")
    ratio_values = parse_range(ratios, "--ratios")
    say = progress_printer(quiet or json_out)
    run = design_report(cfg, powers, lifts, ratio_values, sensitivity, progress=say)
    run.doc["config_file"] = None if config is None else str(config)
    files = write_design_report(run, out)
    render(
        Output(
            run.doc,
            view=_view,
            written=files,
            folder=out,
            hint=" (open design_report.html)",
        ),
        json_out,
        quiet,
    )
