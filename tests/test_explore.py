"""hfwr explore (issue 15): one self-contained page (BokehJS inlined, no script from the
network) that opens in headless Chromium with no console error and working sliders. The
browser test skips where Chromium is not installed (apt-get install -y chromium)."""

from __future__ import annotations

import json
import re
import runpy
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hfwr import cli

ROOT = Path(__file__).resolve().parents[1]
CHECK = runpy.run_path(str(ROOT / "tools" / "check_explore.py"))
runner = CliRunner()


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("explore")
    grid = tmp / "grid.toml"
    grid.write_text('[grid]\n"geometry.span_m" = [0.13, 0.15]\n', "utf-8")
    out = tmp / "explore.html"
    result = runner.invoke(
        cli.app,
        [
            "explore",
            "--out",
            str(out),
            "--power",
            "10,15",
            "--ratios",
            "0,0.5,1",
            "--grid",
            str(grid),
            "--json",
        ],
    )
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["points"] == 2 * 2 * 3 and Path(doc["path"]) == out
    return out


def test_the_page_is_self_contained(page: Path) -> None:
    html = page.read_text("utf-8")
    assert not re.search(r"<script[^>]*\bsrc=", html)  # BokehJS inlined
    assert not re.search(r"<link[^>]*\bhref=\"?https?:", html)
    assert "power_slider" in html and "case_slider" in html
    assert "geometry.span_m = 0.13" in html


needs_chromium = pytest.mark.skipif(CHECK["chromium"]() is None, reason="chromium not installed")


@needs_chromium
def test_the_page_opens_in_headless_chromium_without_console_errors(
    page: Path, tmp_path: Path
) -> None:
    shot = tmp_path / "shot.png"
    errors, marker = CHECK["check_page"](page, shot)
    assert errors == []
    assert "total power P = 15 W" in marker and "design case 2 of 2" in marker
    assert shot.stat().st_size > 10_000


@needs_chromium
def test_the_check_sees_a_console_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.html"
    bad.write_text("<html><body><script>undefinedFn();</script></body></html>", "utf-8")
    errors, marker = CHECK["check_page"](bad, tmp_path / "bad.png")
    assert errors and "Uncaught" in errors[0] and marker == ""
