"""The release installs anywhere (issue 19): the wheel built from the tracked sources, installed
with its dependencies into a fresh virtual environment outside the tree, runs ``hfwr
reproduce`` from an unrelated folder and writes claims.json; what it imports is the installed
package, not the source tree; numba's cache goes to the user's cache folder, not into the
installation.

The dependencies come from pip's cache (about 35 s on 2 cores; the index when the cache is
cold), so the test installs exactly what the wheel declares. ``make release-check``
(``HFWR_RELEASE_CHECK=1``) also builds the sdist and installs each with pip's cache off, as a
new user would. The test runs on one xdist worker (``xdist_group``; ``--dist loadgroup``).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import hfwr

ROOT = Path(__file__).resolve().parents[1]
RELEASE_CHECK = os.environ.get("HFWR_RELEASE_CHECK") == "1"
BUILD_INPUTS = ("pyproject.toml", "README.md", "LICENSE", "src")

pytestmark = pytest.mark.xdist_group("wheel")


def _run(cmd: list[str | Path], cwd: Path, env: dict[str, str], timeout: int = 600) -> str:
    result = subprocess.run(
        [str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )
    assert result.returncode == 0, f"{cmd}: exit {result.returncode}\n{result.stderr[-3000:]}"
    return result.stdout


def _clean_env(cache: Path) -> dict[str, str]:
    """The environment of a user's shell: nothing pointing into this tree or this venv."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    env.pop("NUMBA_CACHE_DIR", None)
    env["XDG_CACHE_HOME"] = str(cache)  # the user's cache folder (platformdirs), empty
    env["MPLBACKEND"] = "Agg"
    return env


def _copy_sources(dest: Path) -> Path:
    """What the build reads, copied out of the tree (no caches, no egg-info)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "*.pyc")
    dest.mkdir()
    for name in BUILD_INPUTS:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        else:
            shutil.copy2(src, dest / name)
    return dest


def _build(sources: Path, out: Path, kind: str, env: dict[str, str]) -> Path:
    out.mkdir()
    _run([sys.executable, "-m", "build", f"--{kind}", "--outdir", out, sources], out.parent, env)
    (artifact,) = out.glob("*.whl" if kind == "wheel" else "*.tar.gz")
    return artifact


def _check_wheel_contents(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        dist = next(n.split("/")[0] for n in names if n.endswith(".dist-info/METADATA"))
        metadata = zf.read(f"{dist}/METADATA").decode()
        entry_points = zf.read(f"{dist}/entry_points.txt").decode()
    for data in ("hfwr/data/prototype.toml", "hfwr/data/optimize.toml", "hfwr/py.typed"):
        assert data in names, f"the wheel lacks {data}"
    assert f"{dist}/licenses/LICENSE" in names, "the wheel lacks LICENSE"
    assert f"Version: {hfwr.__version__}\n" in metadata
    assert "License-Expression: MIT" in metadata
    assert "hfwr = hfwr.cli:main" in entry_points
    assert not [n for n in names if n.startswith(("tests/", "docs/", "examples/"))]


def _install_and_run(artifact: Path, work: Path, env: dict[str, str]) -> None:
    venv = work / "venv"
    _run([sys.executable, "-m", "venv", venv], work, env)
    python, hfwr_exe = venv / "bin" / "python", venv / "bin" / "hfwr"
    pip = [python, "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    _run([*pip, *(["--no-cache-dir"] if RELEASE_CHECK else []), artifact], work, env)
    run = work / "elsewhere"  # a folder unrelated to the tree: nothing to import from
    run.mkdir()
    where = _run([python, "-c", "import hfwr; print(hfwr.__file__)"], run, env).strip()
    assert Path(where).resolve().is_relative_to(venv.resolve()), where
    assert _run([hfwr_exe, "--version"], run, env).strip() == f"hfwr {hfwr.__version__}"
    _run([hfwr_exe, "reproduce", "--out", run / "out", "--quiet"], run, env)
    claims = json.loads((run / "out" / "claims.json").read_text("utf-8"))
    assert {c["id"] for c in claims["claims"]} >= {f"C{i}" for i in range(1, 10)}
    assert (run / "out" / "manifest.json").is_file() and (run / "out" / "report.html").is_file()
    installed = [p for p in venv.rglob("*") if p.suffix in (".nbi", ".nbc")]
    assert not installed, f"numba wrote into the installation: {installed[:3]}"
    cached = list((Path(env["XDG_CACHE_HOME"]) / "hfwr" / "numba").rglob("*.nbi"))
    assert cached, "numba's cache is not in the user's cache folder"


def test_the_wheel_installs_in_a_fresh_venv_and_reproduces(tmp_path: Path) -> None:
    assert not tmp_path.resolve().is_relative_to(ROOT)
    env = _clean_env(tmp_path / "user-cache")
    sources = _copy_sources(tmp_path / "sources")
    wheel = _build(sources, tmp_path / "dist", "wheel", env)
    _check_wheel_contents(wheel)
    (tmp_path / "wheel").mkdir()
    _install_and_run(wheel, tmp_path / "wheel", env)
    if RELEASE_CHECK:  # the sdist too, each with pip's cache off
        sdist = _build(sources, tmp_path / "dist-sdist", "sdist", env)
        (tmp_path / "sdist").mkdir()
        _install_and_run(sdist, tmp_path / "sdist", _clean_env(tmp_path / "user-cache-2"))
