"""The one renderer of :mod:`hfwr.cli`: what a command prints, and what it shows while it runs.

Every command builds its result once, as an :class:`Output`: the JSON document (``data``), a
view that turns that document into text (rich tables and lines), the files it wrote, and any
lines for stderr. :func:`render` prints it in one of two forms:

- ``--json``: the document on stdout, nothing else (no NaN: undefined values are ``null``);
- text: the view's tables (rich) and lines (printed as written), then, unless ``--quiet``,
  the hints and the "wrote" lines (``wrote PATH`` per file, or ``wrote N files to FOLDER``
  for a folder of results).

Tables fit the terminal (80 columns on a default terminal): numbers never wrap or lose a
character (the infeasible ``*`` included), text columns wrap at words, and a grid wider than
the terminal is printed as several tables of fewer columns (:func:`grid_tables`); ``--wide``
prints each grid as one table at its full width. ``--csv FILE`` (``-``: stdout) writes the
table's records instead (:class:`Csv`).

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
    "Csv",
    "Output",
    "delayed_status",
    "echo_json",
    "fmt",
    "grid_tables",
    "notes_lines",
    "plain_console",
    "progress_printer",
    "render",
    "stderr_console",
    "table",
    "table_width",
    "warning_lines",
    "wrote_lines",
]

View = Callable[[Any], Sequence[Any]]
"""A function of the JSON document returning the text blocks: rich renderables or strings."""

DEFAULT_WIDTH = 80
"""The width tables fit when the terminal's is unknown [characters]."""


@dataclass
class Csv:
    """Records written as CSV by ``--csv``: to ``path``, or to stdout when ``path`` is ``-``
    (then nothing else is printed on stdout)."""

    path: Path
    header: Sequence[str]
    rows: Sequence[Sequence[Any]]

    @property
    def to_stdout(self) -> bool:
        return str(self.path) == "-"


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
    csv
        ``--csv``: the records to write as CSV (a file, listed with the written files, or
        stdout instead of the view).
    wide
        ``--wide``: print every table at its full width (the view builds unsplit grids).
    """

    data: Any
    view: View | None = None
    notes: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    folder: Path | None = None
    hint: str = ""
    errors: list[str] = field(default_factory=list)
    exit_code: int = 0
    csv: Csv | None = None
    wide: bool = False


def render(out: Output, json_out: bool, quiet: bool = False) -> None:
    """Print ``out`` as JSON or as text (see the module docstring); then exit if it says so."""
    written = list(out.written)
    if out.csv is not None:
        csv_text = _csv_text(out.csv)
        if not out.csv.to_stdout:
            from hfwr.output.io import atomic_write_text

            written.append(atomic_write_text(out.csv.path, csv_text))
    if json_out:
        echo_json(out.data)
    elif out.csv is not None and out.csv.to_stdout:
        typer.echo(csv_text, nl=False)
        if not quiet:
            for line in wrote_lines(written, out.folder, out.hint):
                typer.echo(line, err=True)
    else:
        blocks = list(out.view(out.data)) if out.view is not None else []
        if not quiet:
            blocks += out.notes
            blocks += wrote_lines(written, out.folder, out.hint)
        tables = [b for b in blocks if not isinstance(b, str)]
        console = plain_console(_full_width(tables) if out.wide else None) if tables else None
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


def plain_console(width: int | None = None) -> Console:
    """A stdout console without syntax highlighting or markup (``width``: at least this wide,
    for ``--wide``; else the terminal's)."""
    from rich.console import Console

    console = Console(highlight=False, markup=False, emoji=False)
    if width is not None and width > console.width:
        console = Console(highlight=False, markup=False, emoji=False, width=width)
    return console


def _csv_text(csv_out: Csv) -> str:
    """The records as CSV text (undefined values empty)."""
    import csv
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(csv_out.header)
    for row in csv_out.rows:
        writer.writerow(["" if _undefined(v) else v for v in row])
    return buf.getvalue()


def _undefined(value: Any) -> bool:
    return value is None or (isinstance(value, float) and not math.isfinite(value))


def _full_width(tables: Sequence[Any]) -> int:
    """The width the widest of ``tables`` needs unsplit [characters]."""
    from rich.console import Console

    probe = Console(width=10_000)
    return max(probe.measure(t).maximum for t in tables)


def table_width(renderable: Any) -> int:
    """The width a table needs to show every cell on one line [characters]."""
    return _full_width([renderable])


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

    Cells that are not strings go through :func:`fmt`; rich renderables are kept.
    """
    from rich.table import Table

    out = Table(title=title, caption=caption)
    for i, col in enumerate(columns):
        spec: dict[str, Any] = {"header": col} if isinstance(col, str) else dict(col)
        spec.setdefault("justify", "left" if i < left else "right")
        # numbers never wrap or lose a character; text wraps at words, folds if it must
        if spec["justify"] == "right":
            spec.setdefault("no_wrap", True)
        spec.setdefault("overflow", "fold")
        out.add_column(**spec)
    for row in rows:
        # rich renderables (a styled Text) are kept as they are
        out.add_row(*(cell if hasattr(cell, "__rich_console__") else fmt(cell) for cell in row))
    return out


def grid_tables(
    title: str,
    corner: str,
    headers: Sequence[str],
    rows: Sequence[Sequence[Any]],
    *,
    caption: str | None = None,
    width: int | None = None,
    wide: bool = False,
    left: int = 0,
) -> list[Table]:
    """A grid (a label per row, then one column per ``headers``) as tables that each fit
    ``width`` (default: the terminal's): the columns split into consecutive blocks, the row
    labels repeated in each; one table when it fits or ``wide``. ``caption`` goes under the
    last block; the first ``left`` columns are left-aligned."""
    width = width or plain_console().width or DEFAULT_WIDTH

    def build(cols: range, part: str, last: bool) -> Table:
        return table(
            title + part,
            [corner, *(headers[j] for j in cols)],
            [[r[0], *(r[1 + j] for j in cols)] for r in rows],
            left=left,
            caption=caption if last else None,
        )

    n = len(headers)
    if wide or n == 0 or table_width(build(range(n), "", True)) <= width:
        return [build(range(n), "", True)]
    blocks: list[range] = []
    start = 0
    while start < n:
        stop = start + 1
        while stop < n and table_width(build(range(start, stop + 1), "", False)) <= width:
            stop += 1
        blocks.append(range(start, stop))
        start = stop
    def part(b: range) -> str:
        return f" ({headers[b[0]]})" if len(b) == 1 else f" ({headers[b[0]]} to {headers[b[-1]]})"

    return [build(b, part(b), i == len(blocks) - 1) for i, b in enumerate(blocks)]


def notes_lines(text: str, width: int | None = None, indent: str = "  ") -> str:
    """``text`` wrapped at words to ``width`` (default: the terminal's) with a hanging indent."""
    import textwrap

    width = width or plain_console().width or DEFAULT_WIDTH
    return textwrap.fill(
        text, width=width, subsequent_indent=indent, break_long_words=False, break_on_hyphens=False
    )


def warning_lines(items: Sequence[tuple[str, Mapping[str, Any]]]) -> list[str]:
    """The optimum warnings (:mod:`hfwr.output.caveats`) as wrapped ``! WHERE: message``
    paragraphs, one per distinct message: ``items`` are (where, warning) pairs, and the
    places that share a message are listed together (with the range of ``frequency_hz``)."""
    groups: dict[str, list[tuple[str, Mapping[str, Any]]]] = {}
    for where, w in items:
        groups.setdefault(w["message"], []).append((where, w))
    out = []
    for message, members in groups.items():
        where = "; ".join(dict.fromkeys(m[0] for m in members))
        f = [float(w["frequency_hz"]) for _, w in members if w.get("frequency_hz") is not None]
        at_f = ""
        if f:
            lo, hi = f"{min(f):.3g}", f"{max(f):.3g}"
            at_f = f" (there f = {lo} Hz)" if lo == hi else f" (there f = {lo}–{hi} Hz)"
        out.append(notes_lines(f"! {where}: {message}{at_f}"))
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
