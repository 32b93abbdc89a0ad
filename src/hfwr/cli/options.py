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

import os
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.errors import ConfigError, HfwrError, InputError

__all__ = [
    "FIGURE_FORMATS",
    "MAX_POINTS",
    "BaseConfigOpt",
    "ConfigOpt",
    "CsvOpt",
    "DynamicsOpt",
    "JsonOpt",
    "MaxPointsOpt",
    "MotorModelOpt",
    "PlotOpt",
    "QuietOpt",
    "RatiosOpt",
    "WideOpt",
    "check_count",
    "check_out_folder",
    "check_output",
    "check_powers",
    "check_workers",
    "echo_error",
    "error_exit_code",
    "error_text",
    "new_typer",
    "output_folder",
    "with_dynamics",
    "with_motor_model",
]

FIGURE_FORMATS = ("png", "pdf", "svg")
"""The file suffixes ``--plot`` accepts."""

MAX_POINTS = 1_000_000
"""The most points (grid points, combinations, values of one option) a command computes unless
``--max-points`` allows more: a range such as ``0:1:1e-12`` is refused before anything is
allocated."""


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
"""``--json``: print JSON on stdout instead of text."""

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

DynamicsOpt = Annotated[
    str | None,
    typer.Option(
        "--dynamics",
        help="Override readings.wing_dynamics: prescribed (Eqs 3-12, the paper) or simulated "
        "(the crank, the pitch hinge and the rotor under their own torques: f, mu, k emerge).",
    ),
]
"""``--dynamics`` of the model commands (point, sweep, efficiency, reproduce; issue 14)."""


MaxPointsOpt = Annotated[
    int,
    typer.Option(
        "--max-points",
        min=1,
        help=f"Refuse grids of more points than this (default {MAX_POINTS:,}).",
    ),
]
"""``--max-points`` of the commands that compute a grid of points (sweep, efficiency, point)."""


def check_count(count: int, limit: int, what: str, option: bool = True) -> None:
    """InputError when a command would compute more than ``limit`` points."""
    if count > limit:
        hint = "; pass --max-points N to allow more" if option else ""
        raise InputError(f"{what}: {count:,} points, more than the limit of {limit:,}{hint}")


def check_powers(cfg: Any, powers: Any, option: str = "--power") -> None:
    """Total powers within ten times what both motors draw at full throttle (Eq 17).

    Above that every point is infeasible anyway, and the power split's numbers overflow.
    """
    from hfwr.physics.power import motor_power

    limit = 20.0 * float(motor_power(cfg.motors.throttle_max_pct, cfg.motors))
    high = [float(p) for p in powers if float(p) > limit]
    if high:
        raise InputError(
            f"{option} = {high[0]:g} W: the total power must be at most {limit:.4g} W (ten "
            "times what both motors draw at full throttle, Eq 17)"
        )


def check_workers(workers: int) -> None:
    """``--workers`` in [1, the CPUs of this machine] (a sweep starts at most that many)."""
    limit = max(1, os.cpu_count() or 1)
    if not 1 <= workers <= limit:
        raise InputError(
            f"--workers = {workers}: must be in [1, {limit}] (the CPUs of this machine)"
        )


def check_out_folder(out: Path | None, option: str = "--out") -> Path | None:
    """``out`` as an output folder (created), refused if it exists as something else."""
    if out is None:
        return None
    from hfwr.output.results import check_folder

    return check_folder(out, option)


def output_folder(out: Path | None, option: str = "--out") -> Any:
    """The lock of the output folder ``out`` for the command's run (nothing without ``out``)."""
    if out is None:
        return nullcontext(None)
    return _locked(out, option)


@contextmanager
def _locked(out: Path, option: str) -> Iterator[Path]:
    from hfwr.output.results import locked_folder

    with locked_folder(out, option) as folder:
        yield folder


def with_motor_model(cfg: Any, motor_model: str | None) -> Any:
    """``cfg`` with readings.motor_model overridden (validated by the config), or unchanged."""
    return cfg if motor_model is None else cfg.with_updates({"readings.motor_model": motor_model})


def with_dynamics(cfg: Any, dynamics: str | None) -> Any:
    """``cfg`` with readings.wing_dynamics overridden (validated by the config), or unchanged."""
    return cfg if dynamics is None else cfg.with_updates({"readings.wing_dynamics": dynamics})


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

    The path must be missing or a regular file: a symlink, a device node (``/dev/null``), a
    pipe or a folder is refused, never replaced. With ``figure``, the file must also end in one
    of :data:`FIGURE_FORMATS`. ``-`` (stdout) passes for a file that is not a figure.
    """
    if path is None or (str(path) == "-" and not figure):
        return
    from hfwr.output.results import check_output_file

    if path.is_dir() and not path.is_symlink():
        raise InputError(f"{option} = {path}: is a folder, give a file name")
    check_output_file(path, option)
    if not path.parent.is_dir():
        raise InputError(f"{option} = {path}: folder {path.parent} does not exist")
    if figure:
        fmt = path.suffix.lstrip(".").lower()
        if fmt not in FIGURE_FORMATS:
            raise InputError(
                f"{option} = {path}: give a figure file ending in "
                + ", ".join(f".{f}" for f in FIGURE_FORMATS)
            )
