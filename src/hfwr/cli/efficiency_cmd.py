"""``hfwr efficiency``: constant-lift efficiency (Eq 26, Fig 21) and its decomposition."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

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
    table,
    warning_lines,
)

__all__ = ["CSV_KEYS", "DEFAULT_LIFTS_TEXT", "best_ratio_blocks", "efficiency"]

DEFAULT_LIFTS_TEXT = "30,35,40"
"""``--lift``'s default, :data:`hfwr.analysis.grid.DEFAULT_LIFTS` as text (a test pins it)."""

CSV_KEYS = (
    "lift_g",
    "ratio",
    "power_w",
    "power_electrical_w",
    "efficiency_g_per_w",
    "feasible",
    "reason",
)
"""The columns of ``--csv``: one row per (lift target, ratio)."""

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


def _grid(targets: list[dict[str, Any]], key: str, title: str, wide: bool) -> list[Any]:
    """One value per lift target and ratio: ratios down the rows, targets across."""
    if not targets:
        return []
    ratios = [p["ratio"] for p in targets[0]["points"]]
    rows = [
        [f"{r:g}", *(_marked(t["points"][j][key], t["points"][j]["feasible"]) for t in targets)]
        for j, r in enumerate(ratios)
    ]
    caption = (
        None
        if all(p["feasible"] for t in targets for p in t["points"])
        else "* infeasible: not reachable in the motors' range (why: --json)"
    )
    headers = [f"{t['lift_g']:g} g" for t in targets]
    return grid_tables(title, "ϑ", headers, rows, caption=caption, wide=wide)


def best_ratio_blocks(targets: list[dict[str, Any]]) -> list[Any]:
    """The best ratio per lift target (``!``: see the warnings printed below it)."""
    rows = []
    items = []
    for t in targets:
        warned = bool(t.get("warnings"))
        ratio = fmt(t["ratio_opt"]) + (" !" if warned else "")
        rows.append(
            [
                t["lift_g"],
                ratio,
                t["efficiency_opt_g_per_w"],
                _power_opt(t),
                t["efficiency_rotor_g_per_w"],
                t["efficiency_ratio_vs_rotor"],
            ]
        )
        where = f"{t['lift_g']:g} g ϑ opt {fmt(t['ratio_opt'])}"
        items += [(where, w) for w in t.get("warnings", [])]
    best = table(
        "Best ratio per lift target (Eq 26)",
        ["lift [g]", "ϑ opt", "ε opt [g/W]", "P opt [W]", "ε(ϑ=0) [g/W]", "gain"],
        rows,
        left=0,
        caption="P: electrical power drawn; gain = ε(ϑ opt) / ε(0)"
        + ("; ! see below" if items else ""),
    )
    return [best, *warning_lines(items)]


def _view(data: dict[str, Any], wide: bool = False, mu_note: str = "") -> list[Any]:
    """The power each ratio needs, ε = L/P per lift target, the best ratio with its warnings,
    and the decomposition if asked."""
    targets = data["targets"]
    blocks: list[Any] = [
        *_grid(
            targets, "power_electrical_w", "Electrical power needed P [W] per lift target", wide
        ),
        *_grid(targets, "efficiency_g_per_w", "Efficiency ε = L/P [g/W]", wide),
        *best_ratio_blocks(targets),
    ]
    if data.get("decomposition") is not None:
        blocks.append(
            table(
                f"Gain over ϑ = 0 = load sharing × flapping ({data['motor_model']})",
                [h for _, h in DECOMPOSITION_COLUMNS],
                [[d[k] for k, _ in DECOMPOSITION_COLUMNS] for d in data["decomposition"]],
                left=0,
            )
        )
    blocks.append(notes_lines(f"μ rule: {data['mu_rule']}{mu_note}"))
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
    plot: PlotOpt = None,
    csv_path: CsvOpt = None,
    wide: WideOpt = False,
) -> None:
    """Constant-lift efficiency ε and power per ratio (Eq 26).

    The experiment of Fig 21.
    The tables show the electrical power needed [W] and ε = L/P [g/W] per lift and ratio,
    P the electrical power drawn, and the best ratio per lift; a best ratio within a grid
    step of a jump of the model (ϑ = 0 rest stop, ϑ = 1 motor off, the polar's C_L jump)
    carries warnings. --plot: ε and power against ϑ per lift target.
    """
    from hfwr.analysis.constant_lift import efficiency as analysis_efficiency
    from hfwr.analysis.decomposition import decompose_gain
    from hfwr.config import load_config
    from hfwr.output.caveats import efficiency_warnings
    from hfwr.ranges import parse_range
    from hfwr.readings import build_model

    hint = "; pass --max-points N to allow more"
    cfg = with_dynamics(with_motor_model(load_config(config), motor_model), dynamics)
    lifts = parse_range(lift, "--lift", max_points, hint)
    ratio_values = parse_range(ratios, "--ratios", max_points, hint)
    check_output(plot, "--plot", figure=True)
    check_output(csv_path, "--csv")
    n = len(lifts) * len(ratio_values)
    check_count(n, max_points, "--lift × --ratios")
    out = check_out_folder(out)
    with output_folder(out):
        with delayed_status(f"solving {n} constant-lift points…", enabled=not (quiet or json_out)):
            model = build_model(cfg)
            sol = analysis_efficiency(cfg, lifts, ratio_values, model=model)
            efficiency_warnings(model, sol.dataset, sol.targets)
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
        "efficiency_power": sol.dataset.attrs["efficiency_power"],
    }
    if decomposition is not None:
        doc["decomposition"] = decomposition
    if plot is not None:
        from hfwr.output.plots import plot_efficiency

        written.append(plot_efficiency(sol.dataset, sol.targets, plot))
    csv_out = None
    if csv_path is not None:
        rows = [
            [t["lift_g"], *(p[k] for k in CSV_KEYS[1:])] for t in sol.targets for p in t["points"]
        ]
        csv_out = Csv(csv_path, CSV_KEYS, rows)
    mu_note = f" (cycle.mu_fixed = {cfg.cycle.mu_fixed:g})"
    view = lambda d: _view(d, wide, mu_note)  # noqa: E731
    render(Output(doc, view=view, written=written, csv=csv_out, wide=wide), json_out, quiet)
