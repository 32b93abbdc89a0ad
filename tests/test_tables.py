"""Tables fit 80 columns and never cut a cell (issue 18 item 6): numbers keep every character
and the infeasible `*`, grids wider than the terminal are split (`--wide`: one table), the
claims table has short labels with one line per claim below it, and `--csv` writes the
records instead."""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console
from typer.testing import CliRunner

from hfwr import cli
from hfwr.cli import render
from hfwr.cli.render import fmt

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[1]
WIDTH = 80


def invoke(*args: str) -> Any:
    result = runner.invoke(cli.app, list(args), env={"COLUMNS": str(WIDTH)})
    assert result.exit_code == 0, result.stderr
    return result


def assert_fits(text: str, width: int = WIDTH) -> None:
    for line in text.splitlines():
        assert len(line) <= width, (len(line), line)
    assert not re.search(r"…\s*[│┃]", text)  # rich's ellipsis closing a cell: it was cut


def rendered(blocks: list[Any], width: int = WIDTH) -> str:
    console = Console(width=width, record=True, highlight=False, markup=False, emoji=False)
    for b in blocks:
        console.print(b)
    return console.export_text()


@pytest.fixture(scope="module")
def wide_sweep() -> tuple[str, dict[str, Any]]:
    """Nine powers × eleven ratios: wider than 80 columns as one table."""
    args = ("sweep", "--power", "10:30:2.5", "--ratios", "0:1:0.1")
    text = invoke(*args, "--quiet").stdout
    data = json.loads(invoke(*args, "--json").stdout)
    return text, data


def test_the_sweep_tables_fit_80_columns_and_keep_every_cell(
    wide_sweep: tuple[str, dict[str, Any]],
) -> None:
    text, data = wide_sweep
    assert_fits(text)
    cells = re.findall(r"[\d.e+-]+\*?", text)
    for p in data["points"]:
        want = fmt(p["lift_g"]) + ("" if p["feasible"] else "*")
        assert want in cells, want
    assert any(not p["feasible"] for p in data["points"])  # the * is exercised
    flat = " ".join(text.split())
    assert flat.count("Lift [g] per ϑ (rows) and P (columns) (") >= 2  # split into blocks
    for o in data["optimum"]:
        assert fmt(o["lift_max_g"]) in text


def test_wide_prints_one_table(wide_sweep: tuple[str, dict[str, Any]]) -> None:
    from hfwr.cli.sweep_cmd import _view

    _, data = wide_sweep
    blocks = _view(data, wide=True)
    text = rendered(blocks, width=render.table_width(blocks[0]))
    assert text.count("Lift [g] per ϑ") == 1
    assert max(len(line) for line in text.splitlines()) > WIDTH


def test_grid_tables_split_at_the_width() -> None:
    rows = [[f"{r / 10:g}", *(f"{100 + i + r:.4g}*" for i in range(14))] for r in range(3)]
    headers = [f"{10 + i} W" for i in range(14)]
    tables = render.grid_tables("T", "ϑ", headers, rows, width=WIDTH)
    assert len(tables) >= 2
    text = rendered(tables)
    assert_fits(text)
    for row in rows:
        for cell in row[1:]:
            assert cell in text
    assert len(render.grid_tables("T", "ϑ", headers, rows, width=WIDTH, wide=True)) == 1


def test_efficiency_and_point_tables_fit() -> None:
    eff = invoke("efficiency", "--lift", "30,35,40", "--ratios", "0:1:0.1", "--quiet").stdout
    assert_fits(eff)
    assert "—*" in eff  # unreachable targets keep their mark
    one = invoke("point", "--power", "15", "--ratio", "0.7", "--quiet").stdout
    assert_fits(one)
    many = invoke("point", "--power", "10,30", "--ratio", "0,0.7", "--quiet").stdout
    assert_fits(many)
    assert "no" in many  # the infeasible 30 W, ϑ = 0 point


def test_the_claims_table_is_short_and_fits() -> None:
    from hfwr.cli.reproduce_cmd import claims_view

    doc = json.loads((ROOT / "tests" / "regression" / "claims.json").read_text())
    text = rendered(claims_view(20.0, doc))
    assert_fits(text)
    grid = text.split("\nC1  ")[0]
    rows = [ln for ln in grid.splitlines() if re.match(r"│ C\d", ln)]
    assert len(rows) == 9  # one line per claim, no wrapping
    for c in doc["claims"]:
        assert re.search(rf"^{c['id']}  \S", text, re.M)  # its label on a line below


def test_csv_to_stdout_and_to_a_file(tmp_path: Path) -> None:
    from hfwr.cli.sweep_cmd import SWEEP_POINT_KEYS

    out = invoke("sweep", "--power", "10,15", "--ratios", "0,0.5,1", "--csv", "-").stdout
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == list(SWEEP_POINT_KEYS) and len(rows) == 1 + 6
    assert "Lift [g]" not in out  # the tables are not printed with --csv -
    f = tmp_path / "eff.csv"
    res = invoke("efficiency", "--lift", "30", "--ratios", "0,0.5", "--csv", str(f))
    assert f"wrote {f}" in res.stdout
    lines = f.read_text().splitlines()
    assert lines[0].startswith("lift_g,ratio,power_w,power_electrical_w,efficiency_g_per_w")
    assert len(lines) == 1 + 2


def test_wide_is_an_option_of_the_grid_commands() -> None:
    for args in (["sweep", "--power", "10"], ["efficiency", "--lift", "30"]):
        res = invoke(*args, "--ratios", "0,1", "--wide", "--quiet")
        assert "[g]" in res.stdout
