"""``hfwr efficiency``: constant-lift efficiency (Eq 26, Fig 21) and its decomposition."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import (
    MAX_POINTS,
    ConfigOpt,
    DynamicsOpt,
    JsonOpt,
    MaxPointsOpt,
    MotorModelOpt,
    QuietOpt,
    RatiosOpt,
    check_count,
    check_out_folder,
    output_folder,
    with_dynamics,
    with_motor_model,
)
from hfwr.cli.render import Output, delayed_status, fmt, render, table

__all__ = ["DEFAULT_LIFTS_TEXT", "efficiency"]

DEFAULT_LIFTS_TEXT = "30,35,40"
"""``--lift``'s default, :data:`hfwr.analysis.grid.DEFAULT_LIFTS` as text (a test pins it)."""

DECOMPOSITION_COLUMNS = (
    ("lift_g", "lift [g]"),
    ("ratio_opt", "ϑ opt"),
    ("gain_total", "total"),
    ("gain_load_sharing", "load sharing"),
    ("gain_flapping", "flapping"),
    ("share_of_log_gain_load_sharing", "share of log-gain"),
)


def _marked(value: Any, feasible: bool) -> str:
    return fmt(value) + ("" if feasible else "*")


def _power_opt(target: dict[str, Any]) -> Any:
    """The electrical power at the target's best ratio (ε's denominator), or None."""
    best = [p for p in target["points"] if p["ratio"] == target["ratio_opt"]]
    return best[0]["power_electrical_w"] if best else None


def _view(data: dict[str, Any]) -> list[Any]:
    """The power each ratio needs, ε = L/P per lift target, and the decomposition if asked."""
    targets = data["targets"]
    ratios = [f"{p['ratio']:g}" for p in targets[0]["points"]] if targets else []
    caption = "* infeasible: target not reachable inside the motors' range (see --json)"
    power = table(
        "Electrical power needed P [W] per lift target (rows) and hybrid ratio ϑ (columns)",
        ["lift [g]", *ratios],
        [
            [t["lift_g"], *(_marked(p["power_electrical_w"], p["feasible"]) for p in t["points"])]
            for t in targets
        ],
        left=0,
        caption=caption,
    )
    eps = table(
        "Constant-lift efficiency ε = L/P [g/W] (Eq 26)",
        ["lift [g]", *ratios, "ϑ opt", "P opt [W]", "gain vs ϑ=0"],
        [
            [
                t["lift_g"],
                *(_marked(p["efficiency_g_per_w"], p["feasible"]) for p in t["points"]),
                t["ratio_opt"],
                _power_opt(t),
                t["efficiency_ratio_vs_rotor"],
            ]
            for t in targets
        ],
        left=0,
        caption=caption,
    )
    blocks: list[Any] = [power, eps]
    if data.get("decomposition") is not None:
        blocks.append(
            table(
                f"Gain over ratio 0 = load sharing × flapping ({data['motor_model']})",
                [h for _, h in DECOMPOSITION_COLUMNS],
                [[d[k] for k, _ in DECOMPOSITION_COLUMNS] for d in data["decomposition"]],
                left=0,
            )
        )
    return blocks


def efficiency(
    lift: Annotated[
        str,
        typer.Option(
            "--lift",
            "--lifts",
            "-l",
            help="Lift targets L [g]: comma list or start:stop:step (stop included).",
        ),
    ] = DEFAULT_LIFTS_TEXT,
    ratios: RatiosOpt = "0:1:0.1",
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Folder for efficiency.nc/.csv and targets.json (one result set, written "
            "whole; locked while the command runs).",
            file_okay=False,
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
    dynamics: DynamicsOpt = None,
    max_points: MaxPointsOpt = MAX_POINTS,
) -> None:
    """Constant-lift efficiency ε and power per ratio (Eq 26).

    The experiment of Fig 21.
    The tables show the electrical power needed [W] and ε = L/P [g/W] per lift and ratio.
    """
    from hfwr.analysis.constant_lift import efficiency as analysis_efficiency
    from hfwr.analysis.decomposition import decompose_gain
    from hfwr.config import load_config
    from hfwr.ranges import parse_range

    hint = "; pass --max-points N to allow more"
    cfg = with_dynamics(with_motor_model(load_config(config), motor_model), dynamics)
    lifts = parse_range(lift, "--lift", max_points, hint)
    ratio_values = parse_range(ratios, "--ratios", max_points, hint)
    n = len(lifts) * len(ratio_values)
    check_count(n, max_points, "--lift × --ratios")
    out = check_out_folder(out)
    with output_folder(out):
        with delayed_status(f"solving {n} constant-lift points…", enabled=not (quiet or json_out)):
            sol = analysis_efficiency(cfg, lifts, ratio_values)
            decomposition = decompose_gain(cfg, eff=sol) if decompose else None
        written: list[Path] = []
        if out is not None:
            from hfwr.output.io import write_dataset, write_json
            from hfwr.output.results import result_set

            with result_set(out, "efficiency") as rs:
                write_dataset(sol.dataset, rs.staging, "efficiency")
                write_json(rs.staging / "targets.json", sol.targets)
                if decomposition is not None:
                    write_json(rs.staging / "decomposition.json", decomposition)
            written = rs.published
    doc: dict[str, Any] = {
        "targets": sol.targets,
        "mu_rule": sol.dataset.attrs["mu_rule"],
        "mu_converged": bool(sol.dataset.attrs["mu_converged"]),
        "motor_model": cfg.readings.motor_model,
    }
    if decomposition is not None:
        doc["decomposition"] = decomposition
    render(Output(doc, view=_view, written=written), json_out, quiet)
