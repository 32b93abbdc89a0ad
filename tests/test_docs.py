"""The documentation is generated from the code and checked (issue 19): every public name has a
docstring (tools/check_docstrings.py, which ``make docs`` runs too), the configuration page
lists every field of the prototype with its unit, range and source, the CLI page every command
and option. The site itself is built by ``make docs`` (zero warnings)."""

from __future__ import annotations

import importlib.util
import re
import runpy
import sys
import tomllib
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
import typer.main

ROOT = Path(__file__).resolve().parents[1]
PROTOTYPE = ROOT / "src" / "hfwr" / "data" / "prototype.toml"


def _checker() -> dict[str, Any]:
    return runpy.run_path(str(ROOT / "tools" / "check_docstrings.py"))


def _extension() -> ModuleType:
    path = ROOT / "docs" / "_ext" / "hfwr_docs.py"
    spec = importlib.util.spec_from_file_location("hfwr_docs", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("hfwr_docs", module)
    spec.loader.exec_module(module)
    return module


def _fields(table: dict[str, Any], prefix: str = "") -> list[str]:
    out = []
    for key, value in table.items():
        if isinstance(value, dict):
            out += _fields(value, f"{prefix}{key}.")
        else:
            out.append(f"{prefix}{key}")
    return out


# --------------------------------------------------------------------------- docstrings


def test_every_public_name_has_a_docstring() -> None:
    problems = _checker()["inventory"]().problems
    assert not problems, "\n".join(["public names without a docstring:", *problems])


def test_the_docstring_check_names_what_is_missing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On a package made to fail it lists each kind of gap, by name."""
    pkg = tmp_path / "demo_pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text(
        '"""Demo."""\nfrom demo_pkg._private import HIDDEN, Thing\n'
        '__all__ = ["HIDDEN", "Thing", "documented", "undocumented", "LIMIT", "NOTE", "Point"]\n'
        "from dataclasses import dataclass\n"
        'def documented():\n    """Has one."""\n'
        "def undocumented():\n    pass\n"
        "LIMIT = 3\n"
        'NOTE = 4\n"""A constant with its docstring."""\n'
        "@dataclass\nclass Point:\n    x: float\n"
    )
    (pkg / "_private.py").write_text(
        '"""Private."""\nHIDDEN = 1\nclass Thing:\n    """A thing."""\n'
    )
    (pkg / "sub" / "__init__.py").write_text("X = 1\n__all__ = []\n__all__ = ['X']\n")
    (pkg / "nodoc.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path))
    problems = _checker()["inventory"]("demo_pkg").problems
    assert sorted(problems) == sorted(
        [
            "demo_pkg.HIDDEN: data without a docstring (assigned in demo_pkg._private)",
            "demo_pkg.LIMIT: data without a docstring",
            "demo_pkg.Point: class without a docstring",
            "demo_pkg.undocumented: function without a docstring",
            "demo_pkg.nodoc: module docstring",
            "demo_pkg.nodoc: no __all__",
            "demo_pkg.sub: module docstring",
            "demo_pkg.sub: __all__ assigned 2 times",
            "demo_pkg.sub.X: data without a docstring",
        ]
    )
    for name in [m for m in sys.modules if m.startswith("demo_pkg")]:
        del sys.modules[name]


def test_names_are_documented_once_where_they_live() -> None:
    """A private module's names are documented in the package that exports them; a name a
    package re-exports from a public module is documented there, and a reference by either
    path finds it."""
    inv = _checker()["inventory"]()
    assert inv.homes[("hfwr.readings", "Crank")] == "hfwr.readings"
    assert inv.homes[("hfwr.config", "Config")] == "hfwr.config.schema"
    assert inv.homes[("hfwr", "sweep")] == "hfwr.analysis.sweeps"
    assert inv.canonical["hfwr.readings._motors.Crank"] == "hfwr.readings.Crank"
    assert inv.homes[("hfwr.analysis", "DEFAULT_LIFTS")] == "hfwr.analysis.grid"


# --------------------------------------------------------------------------- generated pages


def test_the_configuration_page_lists_every_prototype_field_with_unit_range_and_source() -> None:
    from hfwr.config.reference import NOT_IN_PROTOTYPE, markdown

    source = ["(whatever the file holds)"]
    _extension().source_read(None, "configuration", source)
    page = source[0]
    assert page == markdown()
    assert (ROOT / "docs" / "configuration.md").read_text("utf-8") == page
    fields = _fields(tomllib.loads(PROTOTYPE.read_text("utf-8")))
    assert len(fields) > 40  # the prototype sets 46 values
    for path in fields:
        rows = [r for r in page.splitlines() if r.startswith(f"| `{path}` |")]
        assert len(rows) == 1, f"{path}: {len(rows)} rows on the configuration page"
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", rows[0])[1:-1]]
        _, default, unit, allowed, where, meaning = cells
        assert default and unit and allowed and meaning, (path, cells)
        assert where and where != NOT_IN_PROTOTYPE and "no comment" not in where, (path, where)


def test_the_cli_reference_lists_every_command_and_option() -> None:
    from hfwr.cli.app import app

    page = _extension().cli_markdown()
    root = typer.main.get_command(app)

    def walk(path: list[str], cmd: Any) -> None:
        assert f"`{' '.join(path)}`" in page, " ".join(path)
        for param in cmd.params:
            for opt in param.opts:
                if opt.startswith("--"):
                    assert opt in page, (path, opt)
        for name, sub in getattr(cmd, "commands", {}).items():
            walk([*path, name], sub)

    walk(["hfwr"], root)


def test_benchmark_headings_are_made_consecutive() -> None:
    text = "# A\n### B\n```\n### not a heading\n```\n## C\n#### D\n"
    out = _extension().consecutive_headings(text)
    assert out == "# A\n## B\n```\n### not a heading\n```\n## C\n### D\n"


def test_bars_in_docstrings_are_absolute_values() -> None:
    escape = _extension().escape_bars
    assert escape("Re = |W| c rho / mu") == r"Re = \|W\| c rho / mu"
    assert escape("``|x|`` and :math:`|y|`") == "``|x|`` and :math:`|y|`"
    assert escape("   | a line block") == "   | a line block"
