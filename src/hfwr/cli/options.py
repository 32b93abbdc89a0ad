"""Option types and small helpers shared by every command module of :mod:`hfwr.cli`.

What every command needs lives here: the typer factory (plain help text, so that units in
square brackets such as ``[W]`` are printed as written), the ``--config``, ``--json``,
``--quiet`` and ``--motor-model`` option types, the one-line error format (``error: ...`` on
stderr; exit 2 for a :class:`hfwr.errors.ConfigError`, 1 for any other
:class:`hfwr.errors.HfwrError`) and the output-path check.

This module is imported when the app is built, so it imports nothing heavy: the commands
import the model inside their bodies.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.errors import ConfigError, HfwrError, InputError

__all__ = [
    "FIGURE_FORMATS",
    "BaseConfigOpt",
    "ConfigOpt",
    "CsvOpt",
    "JsonOpt",
    "MotorModelOpt",
    "PlotOpt",
    "QuietOpt",
    "RatiosOpt",
    "WideOpt",
    "check_output",
    "echo_error",
    "error_exit_code",
    "error_text",
    "new_typer",
    "with_motor_model",
]

FIGURE_FORMATS = ("png", "pdf", "svg")


def new_typer(**kwargs: Any) -> typer.Typer:
    """A :class:`typer.Typer` whose help is plain text (``rich_markup_mode=None``).

    Under typer's default rich markup, ``[W]``, ``[motor]`` or ``[grid]`` in a help text are
    read as style tags and vanish; every app and sub-app of hfwr is made here, so no help text
    needs escaping.
    """
    kwargs.setdefault("no_args_is_help", True)
    return typer.Typer(rich_markup_mode=None, **kwargs)


def _config_option(help_text: str) -> Any:
    """The ``--config``/``-c`` option (a file, not a folder) with a command's own help text."""
    return typer.Option("--config", "-c", help=help_text, dir_okay=False)


ConfigOpt = Annotated[
    Path | None,
    _config_option("TOML configuration file (default: the shipped paper prototype)."),
]
"""``--config`` of the model commands: the configuration to run."""

BaseConfigOpt = Annotated[
    Path | None,
    _config_option("Base TOML configuration (default: the shipped paper prototype)."),
]
"""``--config`` of the calibrate commands: the configuration the fit starts from."""

JsonOpt = Annotated[
    bool,
    typer.Option("--json", help="Print JSON on stdout instead of text (undefined values: null)."),
]

QuietOpt = Annotated[
    bool,
    typer.Option(
        "--quiet",
        "-q",
        help="No progress, hints or 'wrote' lines (results, warnings and --json unchanged).",
    ),
]
"""``--quiet`` of every command."""

RatiosOpt = Annotated[
    str,
    typer.Option(
        "--ratios",
        "--ratio",
        "-r",
        help="Hybrid ratios ϑ in [0, 1]: comma list or start:stop:step (stop included).",
    ),
]
"""``--ratios`` (alias ``--ratio``) of the grid commands (sweep, efficiency)."""

WideOpt = Annotated[
    bool,
    typer.Option(
        "--wide",
        help="Print every table at its full width (default: split to fit the terminal).",
    ),
]
"""``--wide`` of the commands that print grids."""

CsvOpt = Annotated[
    Path | None,
    typer.Option(
        "--csv",
        help="Write the table's records as CSV to FILE ('-': stdout, instead of the tables).",
        dir_okay=False,
    ),
]
"""``--csv`` of the commands whose output is a table."""

PlotOpt = Annotated[
    Path | None,
    typer.Option(
        "--plot",
        help="Write the figure a user would draw next to FILE (.png, .pdf or .svg).",
        dir_okay=False,
    ),
]
"""``--plot`` of the grid commands (checked before anything is solved)."""

MotorModelOpt = Annotated[
    str | None,
    typer.Option(
        "--motor-model",
        help="Override readings.motor_model: fit (Eqs 17-18) or dc (both motors DC; the "
        "flapping frequency then follows the flap motor's load).",
    ),
]
"""``--motor-model`` of the model commands (point, sweep, efficiency)."""


def with_motor_model(cfg: Any, motor_model: str | None) -> Any:
    """``cfg`` with readings.motor_model overridden (validated by the config), or unchanged."""
    return cfg if motor_model is None else cfg.with_updates({"readings.motor_model": motor_model})


def error_text(err: HfwrError) -> str:
    """The message of an hfwr error: a ConfigError's problems joined by '; '."""
    return "; ".join(err.problems) if isinstance(err, ConfigError) else str(err)


def error_exit_code(err: HfwrError) -> int:
    """2 for bad input (a ConfigError), 1 for any other hfwr error."""
    return 2 if isinstance(err, ConfigError) else 1


def echo_error(line: str) -> None:
    """``error: line`` on stderr, whitespace (newlines included) collapsed to single spaces."""
    typer.echo(f"error: {' '.join(line.split())}", err=True)


def check_output(path: Path | None, option: str, figure: bool = False) -> None:
    """Fail before any computation if an output file cannot be written where asked.

    With ``figure``, the file must also end in one of :data:`FIGURE_FORMATS`. ``-`` (stdout)
    passes for a file that is not a figure.
    """
    if path is None or (str(path) == "-" and not figure):
        return
    if path.is_dir():
        raise InputError(f"{option} = {path}: is a folder, give a file name")
    if not path.parent.is_dir():
        raise InputError(f"{option} = {path}: folder {path.parent} does not exist")
    if figure:
        fmt = path.suffix.lstrip(".").lower()
        if fmt not in FIGURE_FORMATS:
            raise InputError(
                f"{option} = {path}: give a figure file ending in "
                + ", ".join(f".{f}" for f in FIGURE_FORMATS)
            )
