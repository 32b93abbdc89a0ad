"""``hfwr reproduce``: the paper's analysis in one command (hfwr.output.reproduce)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import (
    ConfigOpt,
    DynamicsOpt,
    JsonOpt,
    QuietOpt,
    check_out_folder,
    output_folder,
    with_dynamics,
)
from hfwr.cli.render import Output, progress_printer, render, table

__all__ = ["reproduce"]


def _mark(claim: dict[str, Any], key: str) -> str:
    if not claim["evaluable"][key]:
        return "–"
    return "✓" if claim["holds"][key] else "✗"


def _view(seconds: float, doc: dict[str, Any]) -> list[Any]:
    """The claims grid: one row per claim, one column per reading, C_Z / lift criterion."""
    readings = list(dict.fromkeys(k.split(":")[0] for k in doc["readings"]))
    columns: list[Any] = [{"header": "claim", "overflow": "fold", "max_width": 34}]
    columns += [{"header": n, "justify": "center", "overflow": "fold"} for n in readings]
    rows = [
        [
            f"{c['id']} {c['text']}",
            *(f"{_mark(c, f'{n}:cz')} / {_mark(c, f'{n}:lift')}" for n in readings),
        ]
        for c in doc["claims"]
    ]
    return [
        table(
            f"Claims of the paper, per reading: C_Z criterion / lift criterion ({seconds:.0f} s)",
            columns,
            rows,
            caption="✓ holds  ✗ fails  – not evaluable (no self-consistent μ); why: report.html",
        )
    ]


def reproduce(
    out: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="Folder for figures, data, claims and the report (one result set, written "
            "whole; locked while the command runs).",
            file_okay=False,
        ),
    ] = Path("reproduce-out"),
    config: ConfigOpt = None,
    dynamics: DynamicsOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """The paper's analysis: figures, data, claims and report.html.

    Figures 14, 16-19 and 21 with their data, the claims checked under each reading.
    JSON: the claims document (claims.json).
    """
    from hfwr.config import load_config
    from hfwr.output.reproduce import reproduce as run_reproduce
    from hfwr.output.results import result_set

    cfg = with_dynamics(load_config(config), dynamics)
    folder = check_out_folder(out)
    assert folder is not None
    with output_folder(folder), result_set(folder, "reproduce") as rs:
        result = run_reproduce(cfg, rs.staging, progress=progress_printer(quiet or json_out))
    render(
        Output(
            result.claims,
            view=lambda doc: _view(result.seconds, doc),
            written=[rs.final(p) for p in result.files],
            folder=folder,
            hint=" (open report.html)",
        ),
        json_out,
        quiet,
    )
