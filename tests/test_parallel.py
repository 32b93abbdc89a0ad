"""Chunked sweeps: identical results in-process, in local workers and on a dask cluster;
an interrupted sweep resumes without duplicated or missing chunks; design grids."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hfwr.analysis import sweep
from hfwr.analysis.parallel import STORE, load_grid, run_sweep
from hfwr.config import default_config
from hfwr.errors import ConfigError, InputError

POWERS = [8.0, 12.0, 16.0]
RATIOS = [0.0, 0.5, 1.0]
SRC = str(Path(__file__).resolve().parents[1] / "src")


def _identical(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory) -> xr.Dataset:
    return run_sweep(default_config(), POWERS, RATIOS, tmp_path_factory.mktemp("serial"))


def test_chunked_equals_plain_sweep(serial: xr.Dataset) -> None:
    plain = sweep(default_config(), POWERS, RATIOS)
    for v in ("lift_g", "omega_rad_s", "mu", "cz_mean"):
        np.testing.assert_allclose(serial[v].values, plain[v].values, rtol=1e-12, atol=0)


def test_local_workers_identical(serial: xr.Dataset, tmp_path: Path) -> None:
    ds = run_sweep(default_config(), POWERS, RATIOS, tmp_path, workers=2, chunk_points=3)
    _identical(ds, serial)  # three chunks, two processes


def test_dask_local_cluster_identical(serial: xr.Dataset, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ds = run_sweep(default_config(), POWERS, RATIOS, tmp_path, scheduler=client, chunk_points=3)
    _identical(ds, serial)


def test_killed_sweep_resumes_to_the_same_result(tmp_path: Path) -> None:
    powers = "6,8,10,12,14,16"
    cmd = [
        sys.executable,
        "-m",
        "hfwr.cli",
        "sweep",
        "--power",
        powers,
        "--ratios",
        "0:1:0.5",
        "--out",
        str(tmp_path),
        "--quiet",
    ]
    # one power row (3 ratios) per chunk, so that the sweep has six chunks
    env = {
        **os.environ,
        "PYTHONPATH": SRC,
        "HFWR_ABORT_AFTER_CHUNKS": "2",
        "HFWR_CHUNK_POINTS": "3",
    }
    # run until the process is killed after two chunks (the hook ends it with os._exit)
    # (--resume on an empty store starts fresh; it also selects the chunked path)
    proc = subprocess.Popen(
        [*cmd, "--resume"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    proc.wait(timeout=300)
    assert proc.returncode == 17, proc.stderr.read() if proc.stderr else ""
    store = tmp_path / STORE
    done = sorted(p.name for p in store.glob("chunk_*.nc"))
    assert done == ["chunk_000000.nc", "chunk_000001.nc"]
    stamps = {p: (store / p).stat().st_mtime_ns for p in done}
    time.sleep(0.05)
    env.pop("HFWR_ABORT_AFTER_CHUNKS")
    res = subprocess.run([*cmd, "--resume"], env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    after = sorted(p.name for p in store.glob("chunk_*.nc"))
    assert after == [f"chunk_{i:06d}.nc" for i in range(6)]  # none missing, none duplicated
    assert {p: (store / p).stat().st_mtime_ns for p in done} == stamps  # finished chunks kept
    resumed = xr.open_dataset(tmp_path / "sweep.nc", engine="h5netcdf")
    full = run_sweep(default_config(), [6, 8, 10, 12, 14, 16], [0, 0.5, 1.0], tmp_path / "ref")
    _identical(resumed.load(), full)
    assert list(resumed["power"].values) == [6, 8, 10, 12, 14, 16]
    resumed.close()


def test_resume_refuses_a_store_of_another_grid(tmp_path: Path) -> None:
    run_sweep(default_config(), [8.0], RATIOS, tmp_path)
    with pytest.raises(InputError, match="another configuration or grid"):
        run_sweep(default_config(), [9.0], RATIOS, tmp_path, resume=True)


def test_design_grid_and_monte_carlo(tmp_path: Path) -> None:
    g = tmp_path / "grid.toml"
    g.write_text(
        '[grid]\n"pitch.phi_max_deg" = "20:25:5"\n"geometry.chord_m" = [0.05, 0.06]\n'
        '[montecarlo]\nn = 2\nseed = 3\n"pitch.k" = { dist = "uniform", low = 0.8, high = 0.95 }\n'
    )
    cfg = default_config()
    cases = load_grid(g, cfg)
    assert len(cases) == 2 * 2 * 2
    assert {c["pitch.phi_max_deg"] for c in cases} == {20.0, 25.0}
    assert all(0.8 <= c["pitch.k"] <= 0.95 for c in cases)
    assert load_grid(g, cfg) == cases  # seeded
    ds = run_sweep(cfg, [10.0], [0.0, 0.5], tmp_path / "out", cases=cases[:3])
    assert ds.sizes == {"case": 3, "power": 1, "ratio": 2}
    one = sweep(cfg.with_updates(cases[1]), [10.0], [0.0, 0.5])
    np.testing.assert_allclose(ds["lift_g"].isel(case=1).values, one["lift_g"].values, rtol=1e-12)
    assert list(ds["pitch.k"].values) == [c["pitch.k"] for c in cases[:3]]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ('[grid]\n"pitch.k" = 2.0\n', "non-empty list"),
        ('[grid]\n"pitch.k" = [1.5]\n', "pitch.k"),
        ('[grid]\n"nope.field" = [1]\n', "no such configuration field"),
        ("[bogus]\nx = 1\n", "unknown section"),
        ("[grid\n", "malformed TOML"),
    ],
)
def test_bad_grid_files(tmp_path: Path, text: str, match: str) -> None:
    g = tmp_path / "g.toml"
    g.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_grid(g, default_config())
