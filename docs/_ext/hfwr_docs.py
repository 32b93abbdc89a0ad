"""Sphinx extension of the hfwr site: what is generated at build time, and the checks.

- **API pages**: one page per public module (``docs/api/``, git-ignored), from its ``__all__``.
  Each name is documented once, in its *home* (``tools/check_docstrings.py``: the module that
  defines it, or the shallowest public module that exports it); a package that re-exports a
  name lists it with a link to its home. A reference to a re-exported or private path
  (``hfwr.config.Config``, ``hfwr.readings._motors.Crank``) resolves to the home.
- **Undocumented public names** fail the build: one warning listing every name without a
  docstring (and every public module without one or without ``__all__``).
- **Configuration reference**: ``configuration.md`` is replaced, as it is read, by
  :func:`hfwr.config.reference.markdown` (so the page is the schema's, whatever the file).
- **CLI reference**: ``cli-reference.md`` is replaced, as it is read, by :func:`cli_markdown`,
  a walk over the typer app's command tree (every command, its help and every option).
- **Benchmarks**: ``benchmarks.md`` is ``benchmarks/RESULTS.md``, headings made consecutive.
- **Examples**: the jupytext notebooks of ``examples/`` (and the data they read) are copied into
  ``docs/examples/`` (git-ignored) for myst-nb.
- A displayed equation with the paper's number (``\\tag{N}``) goes to MathJax unwrapped.
- Long values of module constants (the claims list, the variables registry) are not printed
  in the data's header (``:no-value:``): their docstrings say what they hold; a configuration
  section (a pydantic model) is shown without its long constructor signature.
"""

from __future__ import annotations

import enum
import importlib
import importlib.util
import inspect
import re
import shutil
import sys
import typing
from pathlib import Path
from types import ModuleType
from typing import Any

import typer.main
from docutils import nodes
from sphinx.addnodes import pending_xref
from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment
from sphinx.util import logging

from hfwr.cli.app import app

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
API = DOCS / "api"
EXAMPLES_OUT = DOCS / "examples"
NOTEBOOKS = "[0-9][0-9]_*.py"
EXAMPLE_DATA = ("*.csv", "*.toml")
MAX_VALUE_CHARS = 80

logger = logging.getLogger(__name__)



def _load_checker() -> ModuleType:
    path = ROOT / "tools" / "check_docstrings.py"
    spec = importlib.util.spec_from_file_location("hfwr_check_docstrings", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


_checker = _load_checker()
_inventory: Any = None


def inventory() -> Any:
    """The public API inventory (computed once per build)."""
    global _inventory
    if _inventory is None:
        _inventory = _checker.inventory()
    return _inventory


# --------------------------------------------------------------------------- API pages

_DIRECTIVE = {
    "function": "autofunction",
    "class": "autoclass",
    "exception": "autoexception",
    "data": "autodata",
}
_HEADING = {
    "function": "Functions",
    "class": "Classes",
    "exception": "Exceptions",
    "data": "Data",
}


def _children(modname: str, modules: list[str]) -> list[str]:
    depth = modname.count(".") + 1
    return [m for m in modules if m.startswith(modname + ".") and m.count(".") == depth]


_ROLE = re.compile(r":[a-z:]+:`~?([^`<]*?)(?:\s*<[^>]*>)?`")


def plain_summary(modname: str, name: str | None = None) -> str:
    """The first sentence of the docstring of ``modname`` (or of its ``name``) as plain text
    (roles become literals), for a table on another module's page, where its references would
    not resolve."""
    module = importlib.import_module(modname)
    if name is None:
        doc = module.__doc__ or ""
    elif _checker._is_data(getattr(module, name)):
        doc = _checker.data_docstrings(_checker.data_origin(modname, name)).get(name, "")
    else:
        doc = inspect.getdoc(getattr(module, name)) or ""
    para = " ".join(doc.strip().split("\n\n")[0].split())
    first = re.split(r"(?<=[.!?])\s", para, maxsplit=1)[0]
    first = _ROLE.sub(lambda m: f"``{m.group(1).lstrip('.')}``", first)
    return escape_bars(first)


def _table(rows: list[tuple[str, str]]) -> list[str]:
    lines = [".. list-table::", "   :widths: 40 60", ""]
    for link, summary in rows:
        lines += [f"   * - {link}", f"     - {summary or ' '}"]
    return [*lines, ""]


def _alias_data(modname: str, name: str) -> list[str]:
    """A typing alias (``tuple[...]``, ``Literal[...]``), which autodata cannot import."""
    origin = _checker.data_origin(modname, name)
    doc = _checker.data_docstrings(origin).get(name, "")
    value = repr(getattr(importlib.import_module(modname), name))
    lines = [f".. py:data:: {name}"]  # in the module automodule set
    if len(value) <= MAX_VALUE_CHARS:
        lines.append(f"   :value: {value}")
    lines.append("")
    return [*lines, *(f"   {line}" for line in doc.splitlines()), ""]


def module_page(modname: str) -> str:
    """The reStructuredText of one public module's API page."""
    inv = inventory()
    module = importlib.import_module(modname)
    title = f"``{modname}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {modname}", ""]
    own = [(n, k) for n, k in inv.exports[modname] if inv.homes.get((modname, n)) == modname]
    elsewhere = [
        (n, inv.homes[(modname, n)])
        for n, k in inv.exports[modname]
        if k != "module" and inv.homes.get((modname, n)) not in (None, modname)
    ]
    # autosummary cannot import a typing alias; those are listed under Data only
    summarised = [n for n, _ in own if typing.get_origin(getattr(module, n)) is None]
    if summarised:
        lines += [".. rubric:: Summary", "", ".. autosummary::", "   :nosignatures:", ""]
        lines += [f"   {n}" for n in summarised]
        lines.append("")
    if elsewhere:
        lines += [".. rubric:: Re-exported here", ""]
        lines += ["Documented where they are defined; importable from here as well.", ""]
        lines += _table(
            [(f":obj:`{home}.{n}`", plain_summary(modname, n)) for n, home in elsewhere]
        )
    children = _children(modname, inv.modules)
    if children:
        lines += [".. rubric:: Modules", ""]
        lines += _table([(f":mod:`{c}`", plain_summary(c)) for c in children])
        lines += [".. toctree::", "   :hidden:", ""]
        lines += [f"   {c}" for c in children]
        lines.append("")
    for kind in ("function", "class", "exception", "data"):
        names = [n for n, k in own if k == kind]
        if not names:
            continue
        heading = _HEADING[kind]
        lines += [heading, "-" * len(heading), ""]
        for n in names:
            obj = getattr(module, n)
            if kind == "data" and typing.get_origin(obj) is not None:
                lines += _alias_data(modname, n)
                continue
            lines.append(f".. {_DIRECTIVE[kind]}:: {modname}.{n}")
            if kind == "data" and len(repr(obj)) > MAX_VALUE_CHARS:
                lines.append("   :no-value:")
            if kind in ("class", "exception"):
                lines.append("   :members:")
                if isinstance(obj, type) and issubclass(obj, enum.Enum):
                    lines.append("   :undoc-members:")
            lines.append("")
    return "\n".join(lines)


def _write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text("utf-8") != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, "utf-8")


def write_api_pages(app_: Sphinx) -> None:
    """One page per public module under docs/api/, and the index that starts the tree."""
    inv = inventory()
    API.mkdir(exist_ok=True)
    wanted = {f"{m}.rst" for m in inv.modules} | {"index.rst"}
    for stale in API.glob("*.rst"):
        if stale.name not in wanted:
            stale.unlink()
    for modname in inv.modules:
        _write_if_changed(API / f"{modname}.rst", module_page(modname))
    index = [
        "Python API reference",
        "====================",
        "",
        "Generated from the docstrings: one page per public module, every name of its",
        "``__all__``. Start at :mod:`hfwr` (the seven entry points), then the packages in the",
        "order of the data flow (docs: :doc:`../architecture`).",
        "",
        ".. toctree::",
        "   :maxdepth: 2",
        "",
        "   hfwr",
        "",
    ]
    _write_if_changed(API / "index.rst", "\n".join(index))


def check_docstrings(app_: Sphinx) -> None:
    """One warning listing every public name without a docstring (fails a -W build)."""
    problems = inventory().problems
    if problems:
        logger.warning(
            "%d public names need a docstring (tools/check_docstrings.py):\n  %s",
            len(problems),
            "\n  ".join(problems),
            type="hfwr",
            subtype="docstring",
        )


def copy_examples(app_: Sphinx) -> None:
    """The notebooks of examples/ and the files they read, into docs/examples/."""
    EXAMPLES_OUT.mkdir(exist_ok=True)
    sources = sorted((ROOT / "examples").glob(NOTEBOOKS))
    for pattern in EXAMPLE_DATA:
        sources += sorted((ROOT / "examples").glob(pattern))
    names = {p.name for p in sources}
    for stale in EXAMPLES_OUT.iterdir():
        if stale.is_file() and stale.name not in names:
            stale.unlink()
    for src in sources:
        dst = EXAMPLES_OUT / src.name
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copyfile(src, dst)


_generated: dict[str, str] = {}


def builder_inited(app_: Sphinx) -> None:
    """Generate the API pages and the example copies; run the docstring check. The CLI page is
    made now, before autodoc has touched the command functions (``autodoc_preserve_defaults``
    rewrites their defaults, which typer reads)."""
    _generated["cli-reference"] = cli_markdown()
    check_docstrings(app_)
    write_api_pages(app_)
    copy_examples(app_)


# --------------------------------------------------------------------------- generated pages


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _command_section(path: list[str], cmd: Any, ctx: Any) -> list[str]:
    name = " ".join(path)
    level = "#" * min(len(path) + 1, 4)
    usage = " ".join([name, *cmd.collect_usage_pieces(ctx)])
    lines = [f"{level} `{name}`", "", "```text", usage, "```", ""]
    help_text = inspect.cleandoc(cmd.help or "")
    if help_text:
        lines += ["```text", help_text, "```", ""]
    records = [p.get_help_record(ctx) for p in cmd.params]
    records = [r for r in records if r is not None]
    if records:
        lines += ["| option | meaning |", "|---|---|"]
        lines += [f"| `{_cell(opt)}` | {_cell(text)} |" for opt, text in records]
        lines.append("")
    return lines


def cli_markdown() -> str:
    """The command-line reference: every command of the ``hfwr`` app, its help and options."""
    root = typer.main.get_command(app)
    context_type = type(root).context_class
    lines = [
        "# Command-line reference",
        "",
        "Generated at build time from the typer app (`hfwr.cli.app.app`): every command,",
        "its help text and every option, as `hfwr COMMAND --help` prints them. The guide with",
        "examples is [the command line](cli.md).",
        "",
    ]

    def walk(path: list[str], cmd: Any, parent: Any) -> None:
        ctx = context_type(cmd, info_name=path[-1], parent=parent)
        lines.extend(_command_section(path, cmd, ctx))
        for sub_name in sorted(getattr(cmd, "commands", {})):
            walk([*path, sub_name], cmd.commands[sub_name], ctx)

    walk(["hfwr"], root, None)
    return "\n".join(lines)


def consecutive_headings(text: str) -> str:
    """Markdown whose headings never skip a level (``#`` then ``###`` becomes ``#``, ``##``),
    code blocks left alone: benchmarks/RESULTS.md is a log that nests runs freely."""
    out, fence, last = [], False, 0
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fence = not fence
        match = None if fence else re.match(r"^(#{1,6}) ", line)
        if match:
            level = min(len(match.group(1)), last + 1)
            line = "#" * level + line[len(match.group(1)) :]
            last = level
        out.append(line)
    return "\n".join(out) + "\n"


GENERATED_PAGES = ("benchmarks", "cli-reference", "configuration")


def always_reread(
    app_: Sphinx, env: BuildEnvironment, added: set[str], changed: set[str], removed: set[str]
) -> list[str]:
    """The generated pages depend on code, not on their files: read them in every build."""
    return [d for d in GENERATED_PAGES if d in env.found_docs]


def source_read(app_: Sphinx, docname: str, source: list[str]) -> None:
    """``configuration``, ``cli-reference`` and ``benchmarks`` are generated now: from the
    schema, the typer app and benchmarks/RESULTS.md."""
    if docname == "benchmarks":
        source[0] = consecutive_headings((ROOT / "benchmarks" / "RESULTS.md").read_text("utf-8"))
    elif docname == "configuration":
        from hfwr.config.reference import markdown

        source[0] = markdown()
    elif docname == "cli-reference":
        source[0] = _generated.get("cli-reference") or cli_markdown()


# --------------------------------------------------------------------------- references


def _home_target(target: str, modname: str | None) -> str | None:
    """The documented name of ``target`` (re-exported, private or imported), or None."""
    inv = inventory()
    if target in inv.canonical:
        return inv.canonical[target]
    parts = target.split(".")
    for cut in range(len(parts) - 1, 0, -1):
        module, rest = ".".join(parts[:cut]), parts[cut:]
        if module in inv.exports and (module, rest[0]) in inv.homes:
            return ".".join([inv.homes[(module, rest[0])], *rest])
        if (
            module.startswith("hfwr")
            and not _checker.is_public(module)
            and f"{module}.{rest[0]}" in inv.canonical
        ):
            return ".".join([inv.canonical[f"{module}.{rest[0]}"], *rest[1:]])
    if modname:
        imported = _imports(modname).get(parts[0])
        if imported and imported != target:
            full = ".".join([imported, *parts[1:]])
            return _home_target(full, None) or full
    return None


def _local_alias(target: str, modname: str | None) -> bool:
    """``target`` is a typing alias a module assigns for its annotations (``FloatArray``), not
    exported: shown as its name, since it is no part of the API."""
    if not modname or "." in target or not modname.startswith("hfwr"):
        return False
    try:
        value = getattr(importlib.import_module(modname), target, None)
    except ImportError:
        return False
    exported = target in getattr(importlib.import_module(modname), "__all__", ())
    return value is not None and typing.get_origin(value) is not None and not exported


def _imports(modname: str) -> dict[str, str]:
    try:
        return _checker.module_imports(modname)
    except (ImportError, ValueError):
        return {}


def missing_reference(
    app_: Sphinx, env: BuildEnvironment, node: pending_xref, contnode: nodes.Element
) -> nodes.Element | None:
    """Resolve a reference to a re-exported, private or imported hfwr name to its home."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    home = _home_target(target, node.get("py:module"))
    if home is None and _local_alias(target, node.get("py:module")):
        return contnode  # a module's own array alias (FloatArray = NDArray[...]): its name
    if home is None or home == target:
        return None
    domain = env.get_domain("py")
    return domain.resolve_xref(
        env, node["refdoc"], app_.builder, node["reftype"], home, node, contnode
    )


# --------------------------------------------------------------------------- docstrings

_LITERAL = re.compile(r"(`+)(?:.+?)\1")


def escape_bars(line: str) -> str:
    """``|x|`` in a docstring is an absolute value, never a reStructuredText substitution:
    escape every bar outside backquotes, except one that starts a line (a line block or a grid
    table)."""
    lead = len(line) - len(line.lstrip())
    if line[lead:].startswith("|"):
        return line
    out, pos = [], 0
    for match in _LITERAL.finditer(line):
        out.append(line[pos : match.start()].replace("|", "\\|"))
        out.append(match.group(0))
        pos = match.end()
    out.append(line[pos:].replace("|", "\\|"))
    return "".join(out)


def process_docstring(
    app_: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]
) -> None:
    """Every docstring line through :func:`escape_bars`."""
    lines[:] = [escape_bars(line) for line in lines]


# --------------------------------------------------------------------------- maths


def tagged_equations(app_: Sphinx, doctree: nodes.document) -> None:
    """A displayed equation numbered as the paper numbers it (``\\tag{3}``) is passed to
    MathJax whole, in an ``equation*``: Sphinx would wrap a multi-line one in ``split``, where
    a tag is not allowed."""
    for node in doctree.findall(nodes.math_block):
        latex = node.astext()
        if "\\tag{" in latex and not node.get("nowrap"):
            node["nowrap"] = True
            node.children = [nodes.Text(f"\\begin{{equation*}}{latex}\\end{{equation*}}")]


# --------------------------------------------------------------------------- signatures


def process_signature(
    app_: Sphinx,
    what: str,
    name: str,
    obj: Any,
    options: Any,
    signature: str | None,
    return_annotation: str | None,
) -> tuple[str, str | None] | None:
    """A configuration section (a pydantic model) is shown without its constructor signature:
    its fields, units and ranges are the configuration reference's."""
    from pydantic import BaseModel

    if what == "class" and isinstance(obj, type) and issubclass(obj, BaseModel):
        return "", return_annotation
    return None


def setup(app_: Sphinx) -> dict[str, Any]:
    """Register the hooks."""
    app_.setup_extension("sphinx.ext.autodoc")
    app_.connect("autodoc-process-signature", process_signature)
    app_.connect("autodoc-process-docstring", process_docstring)
    app_.connect("builder-inited", builder_inited)
    app_.connect("source-read", source_read)
    app_.connect("env-get-outdated", always_reread)
    app_.connect("doctree-read", tagged_equations)
    app_.connect("missing-reference", missing_reference)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
