"""``hfwr config show|check``: the effective configuration, and its validation."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, QuietOpt, new_typer
from hfwr.cli.render import Output, render

__all__ = ["config_app", "config_check", "config_show"]

config_app = new_typer(help="Show or check a configuration file.")
"""The ``hfwr config`` command group (``show``, ``check``)."""


def _toml_view(data: dict[str, Any]) -> list[str]:
    from hfwr.output.io import toml_lines

    return ["\n".join(toml_lines(data))]


@config_app.command("show")
def config_show(
    config: ConfigOpt = None, json_out: JsonOpt = False, quiet: QuietOpt = False
) -> None:
    """Print the effective configuration (TOML, or JSON with --json)."""
    from hfwr.config import load_config

    render(Output(load_config(config).model_dump(), view=_toml_view), json_out, quiet)


@config_app.command("check")
def config_check(
    file: Annotated[
        Path | None,
        typer.Argument(help="Configuration to check (default: --config, else the prototype)."),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Validate a configuration: 'FILE: ok' (and notes), or one line per problem on stderr
    (exit 2). A polar table the configuration uses is read and checked too."""
    from hfwr.config import check_file

    result = check_file(file if file is not None else config)
    doc = result.as_dict()
    if not result.ok:
        render(Output(doc, errors=list(result.problems), exit_code=2), json_out, quiet)
        return

    def view(d: dict[str, Any]) -> list[str]:
        return [f"{d['file']}: ok", *(f"note: {n}" for n in d["notes"])]

    render(Output(doc, view=view), json_out, quiet)
