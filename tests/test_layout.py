"""The tree stays a place a newcomer can find their way (issue 12): module and function size
limits hold, and the README's Layout and docs/architecture.md name every top-level piece."""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "hfwr"


def _top_level() -> set[str]:
    names = {p.stem for p in SRC.glob("*.py") if not p.stem.startswith("_")}  # private: no room
    names |= {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    return names


def test_no_module_or_function_over_the_limits(capsys: pytest.CaptureFixture[str]) -> None:
    size_report = runpy.run_path(str(ROOT / "tools" / "size_report.py"))
    assert size_report["main"](["--check", "--top", "3"]) == 0, capsys.readouterr().out


def test_the_size_report_finds_what_is_over(tmp_path: Path) -> None:
    size_report = runpy.run_path(str(ROOT / "tools" / "size_report.py"))
    body = "\n".join(f"    x{i} = {i}" for i in range(120))
    src = tmp_path / "m.py"
    src.write_text(f'def big():\n    """doc\n\n    more doc"""\n{body}\n    # comment\n\n')
    ((n, name),) = size_report["functions"](src)
    assert (n, name) == (121, "big")  # the def line and 120 statements, no docstring/comment


def test_readme_layout_and_architecture_name_every_top_level_piece() -> None:
    readme = (ROOT / "README.md").read_text("utf-8")
    layout = readme[readme.index("## Layout") :]
    layout = layout[: layout.index("```", layout.index("```") + 3)]
    arch = (ROOT / "docs" / "architecture.md").read_text("utf-8")
    for name in sorted(_top_level()):
        assert re.search(rf"\b{re.escape(name)}\b", layout), f"README Layout misses {name}"
        assert re.search(rf"\b{re.escape(name)}\b", arch), f"architecture.md misses {name}"
