"""The worked examples of examples/ run (issue 19): every jupytext notebook is executed in a
Jupyter kernel at reduced size (``HFWR_EXAMPLE_SMALL=1``, which each notebook reads), from the
examples folder, so none of them can rot. Each runs in its own test (xdist spreads them), with a
kernel timeout; together they take well under a minute on 2 cores."""

from __future__ import annotations

import re
from pathlib import Path

import jupytext
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("[0-9][0-9]_*.py"))
TIMEOUT_S = 120  # per cell


def test_the_worked_examples_are_there() -> None:
    """The five examples of issue 19 exist and examples/README.md lists every notebook."""
    assert len(NOTEBOOKS) >= 5, NOTEBOOKS
    index = (EXAMPLES / "README.md").read_text("utf-8")
    for path in NOTEBOOKS:
        assert path.name in index, f"examples/README.md misses {path.name}"
    for path in NOTEBOOKS:
        text = path.read_text("utf-8")
        assert "format_name: percent" in text, f"{path.name}: not a jupytext percent notebook"
        assert re.search(r"^# # ", text, re.M), f"{path.name}: no title cell"
        assert "HFWR_EXAMPLE_SMALL" in text, f"{path.name}: no reduced size for the tests"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_notebook_runs(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HFWR_EXAMPLE_SMALL", "1")
    monkeypatch.setenv("HFWR_EXAMPLES_DIR", str(EXAMPLES))
    before = sorted(p.name for p in EXAMPLES.iterdir())
    nb = jupytext.read(path)
    client = NotebookClient(
        nb,
        timeout=TIMEOUT_S,
        kernel_name="python3",
        resources={"metadata": {"path": str(EXAMPLES)}},
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    errors = [
        out
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out.get("output_type") == "error"
    ]
    assert not errors
    assert sorted(p.name for p in EXAMPLES.iterdir()) == before, "a notebook wrote into examples/"
