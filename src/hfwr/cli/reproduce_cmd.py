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
from hfwr.cli.render import Output, notes_lines, progress_printer, render, table

__all__ = ["CLI_LABELS", "claims_view", "reproduce"]

CLI_LABELS = {"one-pass-neuralfoil": "NF", "simulated": "sim"}
"""Column headers of the terminal's claims grid where the report's (READING_LABELS) would
not fit 80 columns beside the others."""


def _two_lines(label: str) -> str:
    """A long header broken after its first hyphen ('self-' / 'consistent')."""
    return label.replace("-", "-\n", 1) if len(label) > 9 and "-" in label else label


def _mark(claim: dict[str, Any], key: str) -> str:
    if not claim["evaluable"][key]:
        return "–"
    return "✓" if claim["holds"][key] else "✗"


def claims_view(seconds: float | None, doc: dict[str, Any]) -> list[Any]:
    """The claims grid (one row per claim id, one column per reading, C_Z / lift criterion)
    and one line per claim naming it; fits 80 columns."""
    from hfwr.output.claims import LABELS, READING_LABELS

    readings = list(dict.fromkeys(k.split(":")[0] for k in doc["readings"]))
    labels = {n: CLI_LABELS.get(n, READING_LABELS.get(n, n)) for n in readings}
    columns: list[Any] = ["claim"]
    columns += [
        {"header": _two_lines(labels[n]) if len(readings) > 5 else labels[n], "justify": "center"}
        for n in readings
    ]
    rows = [
        [c["id"], *(f"{_mark(c, f'{n}:cz')} / {_mark(c, f'{n}:lift')}" for n in readings)]
        for c in doc["claims"]
    ]
    took = "" if seconds is None else f" ({seconds:.0f} s)"
    grid = table(
        f"Claims of the paper: C_Z criterion / lift criterion{took}",
        columns,
        rows,
        caption="✓ holds  ✗ fails  – not evaluable; why: report.html",
    )
    lines = [f"{c['id']}  {LABELS.get(c['id'], c['text'])}" for c in doc["claims"]]
    full = {n: labels[n] for n in readings if labels[n] != n}
    if full:
        lines.append(notes_lines("readings: " + "; ".join(f"{v} = {k}" for k, v in full.items())))
    return [grid, *lines]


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
            view=lambda doc: claims_view(result.seconds, doc),
            written=[rs.final(p) for p in result.files],
            folder=folder,
            hint=" (open report.html)",
        ),
        json_out,
        quiet,
    )
