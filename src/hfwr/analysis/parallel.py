"""Chunked, resumable, parallel sweeps: local processes or a dask.distributed cluster.

A sweep is split into tasks of one design case and one power row each (the mu coupling of
Eq 25 never crosses power rows, so rows are independent problems). Each finished task is
written to the store ``OUT/sweep.chunks/`` as its own netCDF file (atomically), next to a
manifest that pins the configuration and the grid; ``resume=True`` skips finished tasks. The
same task always runs the same code on the same inputs, so the merged result is identical
whether it ran in this process, in N local processes, or on a cluster.

Design grids (``grid.toml``)::

    [grid]                        # Cartesian product of config fields (dotted names)
    "geometry.chord_m" = [0.04, 0.055, 0.07]
    "pitch.phi_max_deg" = "20:30:2.5"          # start:stop:step, stop included
    [montecarlo]                  # optional: n random cases per grid case
    n = 20
    seed = 1
    "pitch.k" = { dist = "uniform", low = 0.8, high = 0.95 }
    "cycle.mu_factor" = { dist = "normal", mean = 0.65, sd = 0.03 }
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import tomllib
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr.analysis.grid import check_grid as _grid
from hfwr.analysis.grid import parse_range
from hfwr.analysis.sweeps import solve_sweep
from hfwr.analysis.sweeps import sweep_dataset as _dataset
from hfwr.config import Config, validate_config
from hfwr.errors import ConfigError, HfwrError, InputError
from hfwr.output.io import read_dataset, write_json, write_netcdf
from hfwr.readings import build_model

STORE = "sweep.chunks"


@dataclass(frozen=True)
class Task:
    """One unit of work: a design case (config updates) and one total power."""

    index: int
    case: int
    power: float
    updates: tuple[tuple[str, Any], ...]

    @property
    def name(self) -> str:
        return f"chunk_{self.index:06d}.nc"


# --------------------------------------------------------------------------- design grids


def load_grid(path: str | Path, base: Config) -> list[dict[str, Any]]:
    """Design cases from a grid TOML: a list of dotted-key updates, validated against ``base``."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{p}: no such grid file")
    try:
        data = tomllib.loads(p.read_text("utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{p}: malformed TOML: {err}") from None
    unknown = set(data) - {"grid", "montecarlo"}
    if unknown:
        raise ConfigError(f"{p}: unknown section(s) {sorted(unknown)}; allowed: grid, montecarlo")
    axes: list[tuple[str, list[Any]]] = []
    for key, value in data.get("grid", {}).items():
        if isinstance(value, str):
            vals: list[Any] = list(parse_range(value, f"grid.{key}"))
        elif isinstance(value, list) and value:
            vals = list(value)
        else:
            raise ConfigError(f"grid.{key} = {value!r}: give a non-empty list or 'start:stop:step'")
        axes.append((key, vals))
    cases = [
        dict(zip([k for k, _ in axes], combo, strict=True))
        for combo in itertools.product(*[v for _, v in axes])
    ]
    mc = data.get("montecarlo")
    if mc:
        n = mc.get("n")
        seed = mc.get("seed", 0)
        if not isinstance(n, int) or n < 1:
            raise ConfigError(f"montecarlo.n = {n!r}: must be an integer >= 1")
        rng = np.random.default_rng(seed)
        dists = {k: v for k, v in mc.items() if k not in ("n", "seed")}
        expanded = []
        for case in cases:
            for _ in range(n):
                c = dict(case)
                for key, spec in dists.items():
                    c[key] = _draw(rng, key, spec)
                expanded.append(c)
        cases = expanded
    for c in cases:  # validate every case now, one clear error
        base.with_updates(c)
    return cases


def _draw(rng: np.random.Generator, key: str, spec: Any) -> float:
    if not isinstance(spec, dict) or "dist" not in spec:
        raise ConfigError(f"montecarlo.{key}: give {{dist = 'uniform'|'normal', ...}}")
    if spec["dist"] == "uniform":
        return float(rng.uniform(spec["low"], spec["high"]))
    if spec["dist"] == "normal":
        return float(rng.normal(spec["mean"], spec["sd"]))
    raise ConfigError(f"montecarlo.{key}.dist = {spec['dist']!r}: allowed 'uniform', 'normal'")


# --------------------------------------------------------------------------- tasks


def solve_task(
    cfg_json: str, updates: Sequence[tuple[str, Any]], power: float, ratios: Sequence[float]
) -> xr.Dataset:
    """Solve one task (a picklable function: it runs in workers too)."""
    cfg = validate_config(json.loads(cfg_json))
    if updates:
        cfg = cfg.with_updates(dict(updates))
    model = build_model(cfg)
    p, r = _grid([power], ratios, cfg)
    ds = _dataset(solve_sweep(model, p, r), cfg)
    ds.attrs["mu_converged"] = int(ds.attrs["mu_converged"])
    return ds


def _fingerprint(
    cfg: Config, powers: Sequence[float], ratios: Sequence[float], cases: Sequence[dict[str, Any]]
) -> str:
    blob = json.dumps(
        {
            "config": cfg.model_dump(mode="json"),
            "powers": list(powers),
            "ratios": list(ratios),
            "cases": cases,
        },
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(blob.encode()).hexdigest()


def plan(powers: Sequence[float], cases: Sequence[dict[str, Any]]) -> list[Task]:
    """Tasks in a fixed order: case-major, then power."""
    out: list[Task] = []
    for ci, case in enumerate(cases):
        for p in powers:
            out.append(Task(len(out), ci, float(p), tuple(sorted(case.items()))))
    return out


def _abort_hook(done: int) -> None:
    """Testing aid: HFWR_ABORT_AFTER_CHUNKS=N kills the process after N new chunks."""
    limit = os.environ.get("HFWR_ABORT_AFTER_CHUNKS")
    if limit is not None and done >= int(limit):
        os._exit(17)


def run_sweep(
    cfg: Config,
    powers: Sequence[float],
    ratios: Sequence[float],
    out_dir: str | Path,
    *,
    cases: Sequence[dict[str, Any]] | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    retries: int = 2,
) -> xr.Dataset:
    """Run a chunked sweep into ``out_dir/sweep.chunks`` and return the merged Dataset.

    ``workers`` > 1 runs local processes; ``scheduler`` the address of a dask.distributed
    scheduler (``"tcp://host:8786"``) or an existing ``distributed.Client``. With
    ``resume=True`` finished chunks are kept; a store made for another configuration or grid is
    refused. A task whose worker dies is retried ``retries`` times.
    """
    if workers < 1:
        raise InputError(f"workers = {workers}: must be >= 1")
    p_arr, r_arr = _grid(powers, ratios, cfg)
    cases = list(cases) if cases else [{}]
    store = Path(out_dir) / STORE
    store.mkdir(parents=True, exist_ok=True)
    fp = _fingerprint(cfg, list(p_arr), list(r_arr), cases)
    manifest = store / "manifest.json"
    if manifest.exists():
        old = json.loads(manifest.read_text("utf-8"))
        if old.get("fingerprint") != fp:
            if resume:
                raise InputError(
                    f"--resume: {store} holds a sweep of another configuration or grid; "
                    "use another --out or remove it"
                )
            for f in store.glob("chunk_*.nc"):
                f.unlink()
        elif not resume:
            for f in store.glob("chunk_*.nc"):
                f.unlink()
    write_json(
        manifest, {"fingerprint": fp, "powers": list(p_arr), "ratios": list(r_arr), "cases": cases}
    )
    tasks = plan(list(p_arr), cases)
    todo = [t for t in tasks if not _valid_chunk(store / t.name)]
    done_count = len(tasks) - len(todo)
    if progress:
        progress(done_count, len(tasks))
    cfg_json = cfg.model_dump_json()
    new = 0

    def finished(t: Task, ds: xr.Dataset) -> None:
        nonlocal done_count, new
        write_netcdf(ds, store / t.name)
        done_count += 1
        new += 1
        if progress:
            progress(done_count, len(tasks))
        _abort_hook(new)

    if scheduler is not None:
        _run_dask(scheduler, todo, cfg_json, list(r_arr), finished, retries)
    elif workers > 1:
        _run_pool(workers, todo, cfg_json, list(r_arr), finished, retries)
    else:
        for t in todo:
            finished(t, solve_task(cfg_json, t.updates, t.power, list(r_arr)))
    return merge(store, tasks, cases, cfg)


def _valid_chunk(path: Path) -> bool:
    if not path.exists():
        return False
    try:
        read_dataset(path).close()
    except Exception:  # a damaged chunk is recomputed
        return False
    return True


def _run_pool(
    workers: int,
    todo: list[Task],
    cfg_json: str,
    ratios: list[float],
    finished: Callable[[Task, xr.Dataset], None],
    retries: int,
) -> None:
    pending = list(todo)
    attempts: dict[int, int] = {}
    while pending:
        try:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                futs: dict[Future[xr.Dataset], Task] = {
                    pool.submit(solve_task, cfg_json, t.updates, t.power, ratios): t
                    for t in pending
                }
                while futs:
                    done, _ = wait(futs, return_when=FIRST_COMPLETED)
                    for fu in done:
                        t = futs.pop(fu)
                        finished(t, fu.result())
                        pending.remove(t)
        except BrokenProcessPool:
            for t in pending:
                attempts[t.index] = attempts.get(t.index, 0) + 1
                if attempts[t.index] > retries:
                    raise HfwrError(
                        f"task {t.index} (power {t.power:g} W): "
                        f"worker lost {attempts[t.index]} times"
                    ) from None


def _run_dask(
    scheduler: Any,
    todo: list[Task],
    cfg_json: str,
    ratios: list[float],
    finished: Callable[[Task, xr.Dataset], None],
    retries: int,
) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise InputError(
            "--scheduler needs dask.distributed: pip install 'dask[distributed]'"
        ) from None
    own = isinstance(scheduler, str)
    client = Client(scheduler) if own else scheduler
    try:
        futs = {
            client.submit(
                solve_task,
                cfg_json,
                t.updates,
                t.power,
                ratios,
                retries=retries,
                pure=False,
                key=f"hfwr-{t.index}-{os.getpid()}",
            ): t
            for t in todo
        }
        for fu in as_completed(list(futs)):
            finished(futs[fu], fu.result())
    finally:
        if own:
            client.close()


def _lazy_merge(store: Path, tasks: list[Task]) -> xr.Dataset | None:
    """Open the chunks lazily (dask) so memory stays bounded; None without dask."""
    try:
        import dask  # noqa: F401
    except ImportError:
        return None
    paths = [str(store / t.name) for t in tasks]
    ds = xr.open_mfdataset(
        paths, combine="nested", concat_dim="power", engine="h5netcdf", combine_attrs="override"
    )
    conv, res, allc = 1, 0.0, 1
    for t in tasks:
        with xr.open_dataset(store / t.name, engine="h5netcdf") as part:
            conv &= int(part.attrs["mu_converged"])
            res = max(res, float(part.attrs["mu_residual"]))
            allc &= int(part.attrs["converged"])
    ds.attrs["mu_converged"] = conv
    ds.attrs["mu_residual"] = res
    ds.attrs["converged"] = allc
    return ds


def merge(
    store: Path, tasks: Iterable[Task], cases: Sequence[dict[str, Any]], cfg: Config
) -> xr.Dataset:
    """Merge chunk files into one Dataset: dims (power, ratio), or (case, power, ratio)."""
    tasks = list(tasks)
    if len(cases) == 1 and not cases[0]:
        lazy = _lazy_merge(store, tasks)
        if lazy is not None:
            return lazy
    by_case: dict[int, list[xr.Dataset]] = {}
    for t in tasks:
        ds = read_dataset(store / t.name)
        by_case.setdefault(t.case, []).append(ds)
    merged = []
    for ci in sorted(by_case):
        parts = by_case[ci]
        attrs = dict(parts[0].attrs)
        ds = xr.concat(parts, dim="power", combine_attrs="drop")
        ds.attrs = attrs
        ds.attrs["mu_converged"] = int(all(int(p.attrs["mu_converged"]) for p in parts))
        ds.attrs["mu_residual"] = float(max(float(p.attrs["mu_residual"]) for p in parts))
        ds.attrs["converged"] = int(all(int(p.attrs["converged"]) for p in parts))
        merged.append(ds)
    if len(cases) == 1 and not cases[0]:
        return merged[0]
    out = xr.concat(merged, dim="case", combine_attrs="drop_conflicts")
    keys = sorted({k for c in cases for k in c})
    for k in keys:
        out = out.assign_coords({k: ("case", [c.get(k) for c in cases])})
    out.attrs["config_json"] = cfg.model_dump_json()
    out.attrs["cases_json"] = json.dumps(list(cases), default=str)
    out.attrs["converged"] = int(all(int(d.attrs["converged"]) for d in merged))
    return out
