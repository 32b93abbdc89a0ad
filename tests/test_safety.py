"""What hfwr guarantees about its output folders (issue 17, items 1-6): a result set is never
mixed, cut or lost, and nothing outside ``--out`` is touched.

Each test here failed on the code before this change (the cause in its docstring).
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import stat
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from hfwr.analysis.parallel import run_sweep

try:
    from hfwr.analysis.sweeps import sweep_with_optimum
except ImportError:  # after the split of hfwr.analysis.sweeps
    from hfwr.analysis.optimal_ratio import sweep_with_optimum  # type: ignore[no-redef]
from hfwr.cli import app
from hfwr.config import default_config
from hfwr.output.io import read_dataset

runner = CliRunner()
SRC = str(Path(__file__).resolve().parents[1] / "src")
PROTOTYPE = Path(SRC) / "hfwr" / "data" / "prototype.toml"
# hfwr.output.results' names, as literals: the tests also run (and fail) on the older code
LOCK_NAME, MANIFEST_NAME, STAGING_PREFIX = ".hfwr.lock", "manifest.json", ".hfwr-staging-"

# 10 W: every point feasible (reason ''); 30 W: the ends infeasible (reasons of 30+ characters)
GRID = ["--power", "10,20,30", "--ratios", "0:1:0.5"]


def _sweep(*args: str) -> Any:
    return runner.invoke(app, ["sweep", *args])


def _one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), stderr
    assert "Traceback" not in stderr
    return lines[0]


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": SRC}


def verify_result_set(folder: Path) -> dict[str, Path]:
    from hfwr.output.results import verify_result_set as verify

    return verify(folder)


# --------------------------------------------------------------------------- item 1


def test_chunked_sweep_writes_what_the_plain_sweep_writes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 1: the merged chunks kept the first chunk's string width ('r' for a reason), the
    chunked path wrote no optimum.json and printed no tables."""
    monkeypatch.setenv("HFWR_CHUNK_POINTS", "3")  # one power row per chunk
    plain = _sweep(*GRID, "--out", str(tmp_path / "plain"), "-q")
    chunked = _sweep(*GRID, "--out", str(tmp_path / "chunked"), "--resume", "-q")
    assert plain.exit_code == 0 and chunked.exit_code == 0, chunked.stderr
    assert chunked.stdout == plain.stdout  # the same tables
    a = read_dataset(tmp_path / "plain" / "sweep.nc")
    b = read_dataset(tmp_path / "chunked" / "sweep.nc")
    assert max(len(r) for r in a["reason"].values.ravel()) > 20
    np.testing.assert_array_equal(b["reason"].values, a["reason"].values)
    xr.testing.assert_identical(b.drop_attrs(), a.drop_attrs())
    for name in ("sweep.csv", "optimum.json"):
        assert (tmp_path / "chunked" / name).read_text() == (tmp_path / "plain" / name).read_text()


def test_design_grid_gives_a_summary_per_case_and_the_best_case(tmp_path: Path) -> None:
    """Item 1 / issue 18 item 9: --grid printed one line and wrote no optimum.json."""
    grid = tmp_path / "grid.toml"
    grid.write_text('[grid]\n"geometry.chord_m" = [0.05, 0.06]\n', encoding="utf-8")
    args = ["--power", "10,20", "--ratios", "0:1:0.5", "--grid", str(grid)]
    res = _sweep(*args, "--out", str(tmp_path / "out"), "--json")
    assert res.exit_code == 0, res.stderr
    doc = json.loads(res.stdout)
    assert {"cases", "points", "optimum", "summary", "best_case", "converged"} <= set(doc)
    saved = json.loads((tmp_path / "out" / "optimum.json").read_text())
    assert [c["updates"] for c in saved["cases"]] == doc["cases"]
    cfg = default_config()
    for case, rows in zip(doc["cases"], doc["optimum"], strict=True):
        _, expected = sweep_with_optimum(cfg.with_updates(case), [10.0, 20.0], [0.0, 0.5, 1.0])
        assert json.loads(json.dumps(expected)) == rows
    best = max(doc["summary"], key=lambda s: s["lift_max_g"])
    assert doc["best_case"]["case"] == best["case"] == saved["best_case"]["case"]
    text = _sweep(*args, "-q")
    assert text.exit_code == 0 and "best case: " in text.stdout and "Design grid" in text.stdout


# --------------------------------------------------------------------------- item 2

_HOLD = """
import sys
from filelock import FileLock
lock = FileLock(sys.argv[1])
lock.acquire()
print("locked", flush=True)
sys.stdin.read()
"""


def test_a_second_writer_is_refused_while_the_folder_is_locked(tmp_path: Path) -> None:
    """Item 2: two sweeps into one --out both ran and mixed their files."""
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", _HOLD, str(out / LOCK_NAME)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == b"locked"
        res = _sweep("--power", "10", "--ratios", "0,1", "--out", str(out), "-q")
    finally:
        assert holder.stdin is not None
        holder.stdin.close()
        holder.wait(timeout=30)
    assert res.exit_code == 1
    assert "another hfwr command is writing there" in _one_line(res.stderr)
    assert [p.name for p in out.iterdir()] == [LOCK_NAME]


# --------------------------------------------------------------------------- item 3


def test_dask_keys_are_unique_to_the_configuration_and_the_run(tmp_path: Path) -> None:
    """Item 3: keys hfwr-{index}-{pid} were equal for two clients in one process (or two
    containers with the same PID): the second sweep got the first's numbers."""
    distributed = pytest.importorskip("distributed")
    powers, ratios = [8.0, 12.0, 16.0], [0.0, 0.5, 1.0]
    cfg_a = default_config()
    cfg_b = cfg_a.with_updates({"geometry.chord_m": 0.065})
    ref_a = run_sweep(cfg_a, powers, ratios, tmp_path / "ref_a")
    ref_b = run_sweep(cfg_b, powers, ratios, tmp_path / "ref_b")
    gate, first = threading.Event(), threading.Event()
    got: dict[str, xr.Dataset] = {}

    def hold(done: int, _total: int) -> None:  # sweep A keeps its futures while B runs
        if done >= 1:
            first.set()
            gate.wait(120)

    def sweep_a(client: Any) -> None:
        got["a"] = run_sweep(cfg_a, powers, ratios, tmp_path / "a", scheduler=client, progress=hold)

    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client_a,
        distributed.Client(cluster) as client_b,
    ):
        thread = threading.Thread(target=sweep_a, args=(client_a,))
        thread.start()
        try:
            assert first.wait(120)
            got["b"] = run_sweep(cfg_b, powers, ratios, tmp_path / "b", scheduler=client_b)
        finally:
            gate.set()
            thread.join(120)
    xr.testing.assert_identical(got["b"].drop_attrs(), ref_b.drop_attrs())
    xr.testing.assert_identical(got["a"].drop_attrs(), ref_a.drop_attrs())


# --------------------------------------------------------------------------- item 4

_FULL_DISK = """
import resource, signal, sys
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
limit = int(sys.argv[1])
resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
sys.argv = ["hfwr", *sys.argv[2:]]
from hfwr.cli import main
main()
"""


@pytest.mark.skipif(not hasattr(os, "setrlimit") and sys.platform == "win32", reason="POSIX")
def test_a_write_that_runs_out_of_space_keeps_the_previous_result_set(tmp_path: Path) -> None:
    """Item 4: HDF5 failing to write crashed the process (SIGSEGV) and a result set could be
    left half replaced. Files over 30 kB fail here as on a full disk (RLIMIT_FSIZE)."""
    out = tmp_path / "out"
    first = _sweep("--power", "10,20", "--ratios", "0,1", "--out", str(out), "-q")
    assert first.exit_code == 0, first.stderr
    before = _files(out)
    res = subprocess.run(
        [sys.executable, "-c", _FULL_DISK, "30000", "sweep", "--out", str(out), "-q"],
        env=_env(),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 1, (res.returncode, res.stderr[-2000:])
    assert "too large" in _one_line(res.stderr).lower()
    assert _files(out) == before  # the previous set, whole
    assert set(verify_result_set(out)) == {"sweep.nc", "sweep.csv", "optimum.json"}
    leftovers = [p.name for p in out.iterdir() if p.name.startswith((".", STAGING_PREFIX))]
    assert leftovers == [LOCK_NAME]


def test_no_space_left_publishes_nothing_and_says_so_in_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 4: one line on stderr, the old files untouched, no temporary left behind."""
    import hfwr.output.io as io

    out = tmp_path / "out"
    assert _sweep("--power", "10,20", "--ratios", "0,1", "--out", str(out), "-q").exit_code == 0
    before = _files(out)

    def full(path: Any, data: bytes) -> Path:
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(io, "atomic_write_bytes", full)
    res = _sweep("--power", "10,25", "--ratios", "0,1", "--out", str(out), "-q")
    assert res.exit_code == 1
    assert "No space left on device" in _one_line(res.stderr)
    assert _files(out) == before
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == []


def test_a_new_result_set_replaces_the_old_one_whole(tmp_path: Path) -> None:
    """Item 4: files of an older set that the new one does not write are removed with it."""
    out = tmp_path / "out"
    args = ["efficiency", "--lift", "30", "--ratios", "0,0.5,1", "--out", str(out), "-q"]
    assert runner.invoke(app, [*args, "--decompose"]).exit_code == 0
    assert "decomposition.json" in verify_result_set(out)
    assert runner.invoke(app, args).exit_code == 0
    files = verify_result_set(out)
    assert set(files) == {"efficiency.nc", "efficiency.csv", "targets.json"}
    assert not (out / "decomposition.json").exists()
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    assert manifest["command"] == "efficiency" and set(manifest["files"]) == set(files)


# --------------------------------------------------------------------------- item 5


def test_resume_recomputes_a_chunk_altered_on_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 5: any readable chunk was trusted, e.g. another chunk's copy."""
    monkeypatch.setenv("HFWR_CHUNK_POINTS", "3")
    out = tmp_path / "out"
    args = [*GRID, "--out", str(out), "--resume", "-q"]
    assert _sweep(*args).exit_code == 0
    ref = read_dataset(out / "sweep.nc")
    store = out / "sweep.chunks"
    shutil.copyfile(store / "chunk_000000.nc", store / "chunk_000001.nc")  # valid, but wrong
    kept = (store / "chunk_000002.nc").stat().st_mtime_ns
    res = _sweep(*args)
    assert res.exit_code == 0, res.stderr
    xr.testing.assert_identical(read_dataset(out / "sweep.nc").drop_attrs(), ref.drop_attrs())
    assert (store / "chunk_000002.nc").stat().st_mtime_ns == kept  # the good ones are kept


def test_resume_accepts_an_identical_copy_of_the_configuration(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 5: the fingerprint held the folder the configuration was read from."""
    monkeypatch.setenv("HFWR_CHUNK_POINTS", "3")
    copies = []
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        copies.append(shutil.copy(PROTOTYPE, tmp_path / name / "rotor.toml"))
    out = tmp_path / "out"
    args = [*GRID, "--out", str(out), "--resume", "-q"]
    assert _sweep(*args, "--config", str(copies[0])).exit_code == 0
    store = out / "sweep.chunks"
    stamps = {p.name: p.stat().st_mtime_ns for p in store.glob("chunk_*.nc")}
    res = _sweep(*args, "--config", str(copies[1]))
    assert res.exit_code == 0, res.stderr
    assert {p.name: p.stat().st_mtime_ns for p in store.glob("chunk_*.nc")} == stamps


# --------------------------------------------------------------------------- item 6


def test_a_chunk_store_that_is_a_link_is_refused(tmp_path: Path) -> None:
    """Item 6: --out/sweep.chunks as a link made the sweep replace files in another folder."""
    outside = tmp_path / "outside"
    outside.mkdir()
    victim = outside / "chunk_000000.nc"
    victim.write_bytes(b"not yours")
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.chunks").symlink_to(outside, target_is_directory=True)
    res = _sweep("--power", "10", "--ratios", "0,1", "--out", str(out), "--resume", "-q")
    assert res.exit_code == 2
    assert "symbolic link" in _one_line(res.stderr)
    assert victim.read_bytes() == b"not yours"
    assert sorted(p.name for p in outside.iterdir()) == ["chunk_000000.nc"]


def test_output_files_that_are_links_or_pipes_are_refused(tmp_path: Path) -> None:
    """Item 6: a link or a device node given as an output file was replaced by a file."""
    target = tmp_path / "target.txt"
    target.write_text("precious")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    pipe = tmp_path / "pipe.csv"
    os.mkfifo(pipe)
    for path in (link, pipe):
        res = runner.invoke(app, ["kinematics", "-f", "5", "-n", "3", "--csv", str(path)])
        assert res.exit_code == 2
        assert "--csv" in _one_line(res.stderr)
    assert link.is_symlink() and target.read_text() == "precious"
    assert stat.S_ISFIFO(os.lstat(pipe).st_mode)


def test_result_files_that_are_links_are_refused(tmp_path: Path) -> None:
    """Item 6: --out/sweep.nc as a link was replaced (the link followed or lost)."""
    target = tmp_path / "elsewhere.nc"
    target.write_bytes(b"precious")
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.nc").symlink_to(target)
    res = _sweep("--power", "10", "--ratios", "0,1", "--out", str(out), "-q")
    assert res.exit_code == 2
    assert "sweep.nc" in _one_line(res.stderr)
    assert (out / "sweep.nc").is_symlink() and target.read_bytes() == b"precious"
    assert not (out / "sweep.csv").exists()
