"""Release hygiene (issue 19): the licence pyproject names, a changelog with a section for the
version being built, and one version number (hfwr.__version__, which the package metadata and
``hfwr --version`` read)."""

from __future__ import annotations

import tomllib
from importlib.metadata import version
from pathlib import Path

import hfwr

ROOT = Path(__file__).resolve().parents[1]


def test_the_version_is_written_once() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]
    assert "version" not in project and "version" in project["dynamic"]
    assert version("hfwr") == hfwr.__version__


def test_license_is_mit_by_the_hfwr_developers() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]
    assert project["license"] == "MIT"
    text = (ROOT / "LICENSE").read_text("utf-8")
    assert text.startswith("MIT License")
    assert "Copyright (c) 2026 the hfwr developers" in text


def test_the_changelog_has_the_unreleased_work_and_this_version() -> None:
    text = (ROOT / "CHANGELOG.md").read_text("utf-8")
    assert "## Unreleased" in text
    assert f"## {hfwr.__version__} - " in text
    for issue in ("issue 12", "issue 13", "issue 17", "issue 18"):
        assert issue in text, issue
