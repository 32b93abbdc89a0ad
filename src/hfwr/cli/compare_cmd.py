"""``hfwr compare``: the same analyses under several configurations (hfwr.output.compare)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import JsonOpt, PlotOpt, QuietOpt, RatiosOpt, WideOpt, check_output
from hfwr.cli.render import Output, fmt, grid_tables, progress_printer, render, table

__all__ = ["DIFFERS", "compare", "differs"]

DIFFERS = " •"
"""Appended to a value that differs from the first configuration's (and shown bold)."""


def differs(a: Any, b: Any, rel: float = 0.01) -> bool:
    """Whether ``b`` differs from ``a``: numbers by more than ``rel`` relative, others at all."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        scale = max(abs(a), abs(b), 1e-12)
        return abs(a - b) > rel * scale
    return a != b


def _cells(values: list[Any]) -> list[Any]:
    """Each value as a cell; those that differ from the first bold and marked."""
    from rich.text import Text

    out: list[Any] = [values[0]]
    for v in values[1:]:
        out.append(Text(fmt(v) + DIFFERS, style="bold") if differs(values[0], v) else v)
    return out


def _rows(doc: dict[str, Any]) -> list[list[Any]]:
    """One row per quantity: the optimum per power, the best ratio per lift target."""
    res = doc["results"]
    rows: list[list[Any]] = []
    for i, o in enumerate(res[0]["optimum"]):
        p = f"{o['power_w']:g} W"
        for key, name in (("ratio_max_lift", "ϑ max lift"), ("lift_max_g", "lift max [g]")):
            rows.append([f"{p} {name}", *_cells([r["optimum"][i][key] for r in res])])
    for i, t in enumerate(res[0]["efficiency"]):
        lift = f"{t['lift_g']:g} g"
        for key, name in (
            ("ratio_opt", "best ϑ"),
            ("efficiency_opt_g_per_w", "ε [g/W]"),
            ("efficiency_ratio_vs_rotor", "gain"),
        ):
            rows.append([f"{lift} {name}", *_cells([r["efficiency"][i][key] for r in res])])
    return rows


def _view(doc: dict[str, Any], wide: bool) -> list[Any]:
    names = [f"{k + 1}: {c}" for k, c in enumerate(doc["configs"])]
    headers = [str(k + 1) for k in range(len(names))]
    blocks: list[Any] = [*names]
    blocks += grid_tables(
        "The same analyses per configuration",
        "quantity",
        headers,
        _rows(doc),
        caption="• differs from configuration 1 by more than 1 %",
        wide=wide,
        left=1,
    )
    diff = doc["differences"]
    if diff:
        blocks.append(
            table(
                "Configuration differences",
                ["field", *headers],
                [
                    [k, *(fmt(v) if not isinstance(v, list) else str(v) for v in vals)]
                    for k, vals in diff.items()
                ],
            )
        )
    else:
        blocks.append("The configurations are identical.")
    return blocks


def compare(
    configs: Annotated[
        list[Path],
        typer.Argument(help="Two or more TOML configurations to compare.", dir_okay=False),
    ],
    power_w: Annotated[
        str,
        typer.Option("--power", "--powers", "-p", help="Total powers P_total [W]: list or range."),
    ] = "10,15,20",
    lift: Annotated[
        str,
        typer.Option("--lift", "--lifts", "-l", help="Lift targets L [g]: list or range."),
    ] = "30,40",
    ratios: RatiosOpt = "0:1:0.1",
    plot: PlotOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
    wide: WideOpt = False,
) -> None:
    """Compare configurations: the same analyses side by side, differences marked.

    For each configuration the best ratio and lift at each power [W] and the most efficient
    ratio, ε [g/W] and gain at each lift target [g]; values that differ from the first
    configuration's by more than 1 % are marked, and every configuration field that differs is
    listed. JSON: {"configs", "differences": {field: [values]}, "results": [{"config",
    "optimum", "efficiency", ...}]}.
    """
    from hfwr.config import load_config
    from hfwr.errors import InputError
    from hfwr.output.compare import compare as run_compare
    from hfwr.ranges import parse_range

    if len(configs) < 2:
        raise InputError(f"compare: give at least two configurations ({len(configs)} given)")
    check_output(plot, "--plot", figure=True)
    cfgs = [load_config(c) for c in configs]
    powers = parse_range(power_w, "--power")
    lifts = parse_range(lift, "--lift")
    ratio_values = parse_range(ratios, "--ratios")
    say = progress_printer(quiet or json_out)
    cmp = run_compare(cfgs, [str(c) for c in configs], powers, lifts, ratio_values, progress=say)
    written: list[Path] = []
    if plot is not None:
        from hfwr.output.compare import compare_figure
        from hfwr.output.io import save_figure

        written.append(save_figure(compare_figure(cmp), plot))
    view = lambda d: _view(d, wide)  # noqa: E731
    render(Output(cmp.doc, view=view, written=written, wide=wide), json_out, quiet)
