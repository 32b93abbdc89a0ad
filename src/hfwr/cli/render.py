"""The one renderer of :mod:`hfwr.cli`: what a command prints, and what it shows while it runs.

Every command builds its result once, as an :class:`Output`: the JSON document (``data``), a
view that turns that document into text (rich tables and lines), the files it wrote, and any
lines for stderr. :func:`render` prints it in one of two forms:

- ``--json``: the document on stdout, nothing else (no NaN: undefined values are ``null``);
- text: the view's tables (rich) and lines (printed as written), then, unless ``--quiet``,
  the hints and the "wrote" lines (``wrote PATH`` per file, or ``wrote N files to FOLDER``
  for a folder of results).

Progress (a spinner shown after a second, or a line per step) goes to stderr and is off with
``--quiet`` or ``--json``. rich is imported only when a table or a spinner is drawn.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

if TYPE_CHECKING:
    from rich.console import Console
    from rich.table import Table

__all__ = [
    "Column",
    "Output",
    "delayed_status",
    "echo_json",
    "fmt",
    "plain_console",
    "progress_printer",
    "render",
    "stderr_console",
    "table",
    "wrote_lines",
]

View = Callable[[Any], Sequence[Any]]
"""A function of the JSON document returning the text blocks: rich renderables or strings."""


@dataclass
class Output:
    """What a command produced, built once.

    Attributes
    ----------
    data
        The JSON document printed with ``--json`` (numpy values allowed; NaN becomes null).
    view
        The text form: ``view(data)`` returns the tables and lines to print (essential output:
        printed with ``--quiet`` too). None: the text form is nothing but ``notes`` and files.
    notes
        Hints printed after the view, suppressed by ``--quiet``.
    written
        Files written, reported as ``wrote PATH`` (suppressed by ``--quiet``).
    folder
        When set, the files are reported as one line ``wrote N files to FOLDER`` + ``hint``.
    hint
        Appended to the folder line, e.g. `` (open report.html)``.
    errors
        Lines for stderr, printed in either form (e.g. the problems ``config check`` finds).
    exit_code
        Non-zero: exit with it after printing.
    """

    data: Any
    view: View | None = None
    notes: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    folder: Path | None = None
    hint: str = ""
    errors: list[str] = field(default_factory=list)
    exit_code: int = 0


def render(out: Output, json_out: bool, quiet: bool = False) -> None:
    """Print ``out`` as JSON or as text (see the module docstring); then exit if it says so."""
    if json_out:
        echo_json(out.data)
    else:
        blocks = list(out.view(out.data)) if out.view is not None else []
        if not quiet:
            blocks += out.notes
            blocks += wrote_lines(out.written, out.folder, out.hint)
        console = plain_console() if any(not isinstance(b, str) for b in blocks) else None
        for block in blocks:
            if isinstance(block, str):
                typer.echo(block)  # as written: never wrapped at the terminal width
            else:
                assert console is not None
                console.print(block)
    for line in out.errors:
        typer.echo(line, err=True)
    if out.exit_code:
        raise typer.Exit(out.exit_code)


def wrote_lines(files: Sequence[Path], folder: Path | None = None, hint: str = "") -> list[str]:
    """``wrote PATH`` per file, or one ``wrote N files to FOLDER`` line when a folder is given."""
    if folder is not None:
        return [f"wrote {len(files)} files to {folder}{hint}"] if files else []
    return [f"wrote {path}" for path in files]


def echo_json(obj: Any) -> None:
    """``obj`` as JSON on stdout (no NaN: undefined values are ``null``)."""
    from hfwr.output.io import dumps_json

    typer.echo(dumps_json(obj))


def plain_console() -> Console:
    """A stdout console without syntax highlighting or markup."""
    from rich.console import Console

    return Console(highlight=False, markup=False, emoji=False)


def stderr_console() -> Console:
    """The console of progress output (stderr)."""
    from rich.console import Console

    return Console(stderr=True)


# --------------------------------------------------------------------------- tables


def fmt(value: Any) -> str:
    """A table cell: 4 significant figures, ``—`` for undefined, yes/no for booleans."""
    import numpy as np

    if value is None:
        return "—"
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):.4g}" if math.isfinite(value) else "—"
    return str(value)


Column = str | Mapping[str, Any]
"""A column: its header, or the keyword arguments of ``rich.table.Table.add_column``."""


def table(
    title: str,
    columns: Sequence[Column],
    rows: Iterable[Sequence[Any]],
    *,
    left: int = 1,
    caption: str | None = None,
) -> Table:
    """A rich table; the first ``left`` columns are left-aligned, the rest right-aligned.

    Cells that are not strings go through :func:`fmt`.
    """
    from rich.table import Table

    out = Table(title=title, caption=caption)
    for i, col in enumerate(columns):
        spec = {"header": col} if isinstance(col, str) else dict(col)
        spec.setdefault("justify", "left" if i < left else "right")
        out.add_column(**spec)
    for row in rows:
        out.add_row(*(fmt(cell) for cell in row))
    return out


# --------------------------------------------------------------------------- progress


def progress_printer(quiet: bool) -> Callable[[str], None]:
    """A function that prints one dim progress line on stderr, or does nothing if ``quiet``."""
    if quiet:
        return lambda _message: None
    console = stderr_console()
    return lambda message: console.print(f"[dim]{message}[/dim]")


@contextmanager
def delayed_status(message: str, enabled: bool, delay_s: float = 1.0) -> Iterator[None]:
    """A rich spinner on stderr, shown only once the block has run for ``delay_s`` seconds."""
    if not enabled:
        yield
        return
    status = stderr_console().status(message)
    lock = threading.Lock()
    state = {"done": False, "started": False}

    def start() -> None:
        with lock:
            if not state["done"]:
                status.start()
                state["started"] = True

    timer = threading.Timer(delay_s, start)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        with lock:
            state["done"] = True
            if state["started"]:
                status.stop()
