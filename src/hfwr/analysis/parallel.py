"""Chunked, resumable, parallel sweeps: in this process, in local processes or on a dask cluster.

A sweep is split into chunks of one design case and a block of power rows each (the mu
coupling of Eq 25 never crosses power rows, so blocks are independent problems); a chunk holds
about :data:`CHUNK_POINTS` points, whatever the number of workers, so the result does not
depend on where it ran. A task solves its chunk and the optimum of its rows and returns the
chunk as the bytes of a netCDF file, which this process writes to the store
``OUT/sweep.chunks/`` (atomically). The store's manifest pins what the chunks belong to (a
fingerprint of the configuration's *content*, the grid, the cases and the hfwr version) and the
SHA-256 of every finished chunk; ``resume=True`` keeps the chunks that match it and recomputes
the others (missing, damaged or altered).

Work runs in this process when there is one chunk to do or ``workers == 1``; ``workers > 1``
starts at most ``min(workers, chunks to do)`` processes (forkserver, the model imported once);
``scheduler`` sends the chunks to a dask.distributed cluster, with task keys unique to the
configuration, the grid chunk and the run. A dask cluster runs the code it is sent and returns
pickled results: use only a cluster you trust (``security``: TLS, see :func:`load_security`).

The design-grid format (``--grid FILE``) is documented in docs/grids.md.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import re
import secrets
import tomllib
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr import __version__
from hfwr.analysis.grid import check_grid as _grid
from hfwr.analysis.optimal_ratio import optimum
from hfwr.analysis.sweeps import solve_sweep
from hfwr.analysis.sweeps import sweep_dataset as _dataset
from hfwr.config import Config, validate_config
from hfwr.errors import ConfigError, HfwrError, InputError
from hfwr.output.io import atomic_write_bytes, dumps_json, netcdf_bytes, read_dataset, write_json
from hfwr.output.results import check_folder, check_output_file, file_sha256
from hfwr.ranges import parse_range
from hfwr.readings import build_model

__all__ = [
    "CHUNK_POINTS",
    "STORE",
    "ChunkedSweep",
    "Task",
    "check_scheduler_address",
    "check_workers",
    "load_grid",
    "load_security",
    "max_workers",
    "plan",
    "rows_per_chunk",
    "run_chunked",
    "run_sweep",
    "solve_task",
]

STORE = "sweep.chunks"
"""The folder, inside ``--out``, that holds a chunked sweep's chunks and manifest."""
MANIFEST = "manifest.json"
CHUNK_POINTS = 2000
"""Points per chunk (about 2-4 s of solving): large enough that writing a chunk costs little
next to solving it, small enough for a fine-grained resume and for several workers."""

CONNECT_TIMEOUT_S = 10.0
"""How long to wait for a dask scheduler to answer [s]."""

_SCHEDULER_RE = re.compile(
    r"^(?:(?P<scheme>tcp|tls|ws|wss|ucx)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+)"
    r":(?P<port>[0-9]{1,5})$"
)


@dataclass(frozen=True)
class Task:
    """One unit of work: a design case (config updates) and a block of total powers."""

    index: int
    case: int
    powers: tuple[float, ...]
    updates: tuple[tuple[str, Any], ...]

    @property
    def name(self) -> str:
        return f"chunk_{self.index:06d}.nc"


@dataclass(frozen=True)
class ChunkedSweep:
    """A merged chunked sweep: the Dataset, the optimum per power and what ran.

    ``optimum`` is the list of :func:`hfwr.analysis.optimal_ratio.optimum` rows (power order), or
    with design cases one such list per case. ``computed`` counts the chunks solved by this run
    (the others were resumed).
    """

    dataset: xr.Dataset
    optimum: list[Any]
    cases: list[dict[str, Any]]
    chunks: int
    computed: int


# --------------------------------------------------------------------------- design grids


def load_grid(path: str | Path, base: Config) -> list[dict[str, Any]]:
    """Design cases from a grid TOML (docs/grids.md): dotted-key updates, validated on ``base``."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{p}: no such grid file")
    try:
        data = tomllib.loads(p.read_text("utf-8"))
    except UnicodeDecodeError as err:
        raise ConfigError(f"{p}: not a UTF-8 text file (byte {err.start})") from None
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
        if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 100_000:
            raise ConfigError(f"montecarlo.n = {n!r}: must be an integer in [1, 100000]")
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
    try:
        if spec["dist"] == "uniform":
            return float(rng.uniform(spec["low"], spec["high"]))
        if spec["dist"] == "normal":
            return float(rng.normal(spec["mean"], spec["sd"]))
    except KeyError as err:
        raise ConfigError(f"montecarlo.{key}: missing {err.args[0]!r}") from None
    raise ConfigError(f"montecarlo.{key}.dist = {spec['dist']!r}: allowed 'uniform', 'normal'")


# --------------------------------------------------------------------------- tasks


def solve_task(
    cfg_json: str,
    updates: Sequence[tuple[str, Any]],
    powers: Sequence[float],
    ratios: Sequence[float],
) -> bytes:
    """Solve one chunk and the optimum of its rows; the chunk as netCDF bytes.

    A picklable function of plain values: it runs in worker processes and on dask workers too.
    The optimum rows are stored in the chunk's ``optimum_json`` attribute.
    """
    cfg = validate_config(json.loads(cfg_json))
    if updates:
        cfg = cfg.with_updates(dict(updates))
    model = build_model(cfg)
    p, r = _grid(list(powers), list(ratios), cfg)
    sol = solve_sweep(model, p, r)
    ds = _dataset(sol, cfg)
    ds.attrs["mu_converged"] = int(ds.attrs["mu_converged"])
    ds.attrs["optimum_json"] = dumps_json(optimum(cfg, ds, model=model, sol=sol), indent=None)
    return netcdf_bytes(ds)


def rows_per_chunk(n_powers: int, n_ratios: int, chunk_points: int = CHUNK_POINTS) -> int:
    """Power rows per chunk: chunks of at most about ``chunk_points`` points, equal in size."""
    n_chunks = max(1, math.ceil(n_powers * n_ratios / max(1, chunk_points)))
    return max(1, math.ceil(n_powers / n_chunks))


def plan(powers: Sequence[float], cases: Sequence[dict[str, Any]], rows: int = 1) -> list[Task]:
    """Tasks in a fixed order: case-major, then blocks of ``rows`` powers."""
    out: list[Task] = []
    ps = [float(p) for p in powers]
    for ci, case in enumerate(cases):
        for start in range(0, len(ps), rows):
            block = tuple(ps[start : start + rows])
            out.append(Task(len(out), ci, block, tuple(sorted(case.items()))))
    return out


def max_workers() -> int:
    """The most local worker processes a sweep may start: the CPUs of this machine."""
    return max(1, os.cpu_count() or 1)


def check_workers(workers: int, option: str = "workers") -> None:
    """InputError unless ``1 <= workers <= max_workers()``."""
    limit = max_workers()
    if isinstance(workers, bool) or not 1 <= workers <= limit:
        raise InputError(
            f"{option} = {workers}: must be an integer in [1, {limit}] (the CPUs of this machine)"
        )


def _config_identity(cfg: Config) -> dict[str, Any]:
    """The configuration's content: without the folder it was loaded from, a polar table by
    its bytes' SHA-256 rather than its path."""
    dump = cfg.model_dump(mode="json")
    dump.pop("source_dir", None)
    aero = dump.get("aero")
    table = aero.get("table_file") if isinstance(aero, dict) else None
    if isinstance(aero, dict) and table:
        path = cfg.resolve_path(table)
        aero["table_file"] = {"sha256": file_sha256(path) if path.is_file() else None}
    return dump


def _fingerprint(cfg: Config, powers: Any, ratios: Any, cases: Sequence[dict[str, Any]]) -> str:
    blob = json.dumps(
        {
            "hfwr_version": __version__,
            "config": _config_identity(cfg),
            "powers": [float(p) for p in powers],
            "ratios": [float(r) for r in ratios],
            "cases": list(cases),
        },
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(blob.encode()).hexdigest()


def _abort_hook(done: int) -> None:
    """Testing aid: HFWR_ABORT_AFTER_CHUNKS=N kills the process after N new chunks."""
    limit = os.environ.get("HFWR_ABORT_AFTER_CHUNKS")
    if limit is not None and done >= int(limit):
        os._exit(17)


# --------------------------------------------------------------------------- the store


class _Store:
    """``OUT/sweep.chunks``: chunk files and a manifest with their SHA-256 (never a symlink)."""

    def __init__(self, out_dir: Path) -> None:
        self.path = check_folder(out_dir / STORE, f"--out {STORE}", inside=out_dir)
        self.manifest = self.path / MANIFEST
        check_output_file(self.manifest, f"--out {STORE}/{MANIFEST}")
        self.doc: dict[str, Any] = {}

    def _read(self) -> dict[str, Any] | None:
        try:
            doc = json.loads(self.manifest.read_text("utf-8"))
        except (OSError, ValueError):
            return None
        return doc if isinstance(doc, dict) else None

    def _wipe(self) -> None:
        """Remove chunk files and temporaries (links themselves, never what they point to)."""
        with os.scandir(self.path) as entries:
            for entry in entries:
                name = entry.name
                if (name.startswith("chunk_") and name.endswith(".nc")) or (
                    name.startswith(".chunk_") and name.endswith(".tmp")
                ):
                    if entry.is_symlink() or entry.is_file(follow_symlinks=False):
                        os.unlink(entry.path)

    def open(self, fp: str, rows: int, resume: bool, grid: dict[str, Any]) -> int:
        """Start or resume the store for fingerprint ``fp``; the rows per chunk to use."""
        old = self._read()
        if resume and old is not None and old.get("fingerprint") != fp:
            raise InputError(
                f"--resume: {self.path} holds a sweep of another configuration or grid; "
                "use another --out or remove it"
            )
        if resume and old is not None and isinstance(old.get("checksums"), dict):
            rows = int(old.get("rows_per_chunk", rows))
            checksums = {str(k): str(v) for k, v in old["checksums"].items()}
        else:
            self._wipe()
            checksums = {}
        self.doc = {"fingerprint": fp, "rows_per_chunk": rows, **grid, "checksums": checksums}
        write_json(self.manifest, self.doc)
        return rows

    def valid(self, task: Task) -> bool:
        """The chunk exists as a regular file whose SHA-256 is the manifest's."""
        path = self.path / task.name
        expected = self.doc["checksums"].get(task.name)
        if expected is None or path.is_symlink() or not path.is_file():
            return False
        return file_sha256(path) == expected

    def add(self, task: Task, data: bytes) -> None:
        """Write a finished chunk, then record its checksum in the manifest."""
        path = self.path / task.name
        if path.is_symlink():
            path.unlink()
        atomic_write_bytes(path, data)
        self.doc["checksums"][task.name] = hashlib.sha256(data).hexdigest()
        write_json(self.manifest, self.doc)


# --------------------------------------------------------------------------- running


def run_sweep(
    cfg: Config,
    powers: Sequence[float],
    ratios: Sequence[float],
    out_dir: str | Path,
    **kwargs: Any,
) -> xr.Dataset:
    """:func:`run_chunked`'s merged Dataset: dims (power, ratio), or (case, power, ratio)."""
    return run_chunked(cfg, powers, ratios, out_dir, **kwargs).dataset


def run_chunked(
    cfg: Config,
    powers: Sequence[float],
    ratios: Sequence[float],
    out_dir: str | Path,
    *,
    cases: Sequence[dict[str, Any]] | None = None,
    workers: int = 1,
    scheduler: Any = None,
    security: Any = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    retries: int = 2,
    chunk_points: int | None = None,
) -> ChunkedSweep:
    """Run a chunked sweep into ``out_dir/sweep.chunks``; the merged result and its optimum.

    ``workers`` > 1 runs local processes (at most one per CPU); ``scheduler`` the address of a
    dask.distributed scheduler (``"tls://host:8786"``) or a ``distributed.Client``, with
    ``security`` a ``distributed.Security`` (:func:`load_security`; default: dask's own
    configuration). With ``resume=True`` the chunks that match the manifest are kept; a store
    made for another configuration or grid is refused. A task whose worker dies is retried
    ``retries`` times. ``chunk_points`` (default :data:`CHUNK_POINTS`, or the environment's
    ``HFWR_CHUNK_POINTS``) sets the chunk size of a new store.
    """
    check_workers(workers)
    p_arr, r_arr = _grid(powers, ratios, cfg)
    case_list = list(cases) if cases else [{}]
    store = _Store(check_folder(Path(out_dir), "--out"))
    points = chunk_points or int(os.environ.get("HFWR_CHUNK_POINTS", CHUNK_POINTS))
    grid = {"powers": list(p_arr), "ratios": list(r_arr), "cases": case_list}
    fp = _fingerprint(cfg, p_arr, r_arr, case_list)
    rows = store.open(fp, rows_per_chunk(p_arr.size, r_arr.size, points), resume, grid)
    tasks = plan(list(p_arr), case_list, rows)
    todo = [t for t in tasks if not store.valid(t)]
    done_count = len(tasks) - len(todo)
    if progress:
        progress(done_count, len(tasks))
    cfg_json = cfg.model_dump_json()
    new = 0

    def finished(t: Task, data: bytes) -> None:
        nonlocal done_count, new
        store.add(t, data)
        done_count += 1
        new += 1
        if progress:
            progress(done_count, len(tasks))
        _abort_hook(new)

    ratio_list = [float(r) for r in r_arr]
    if scheduler is not None:
        _run_dask(scheduler, security, todo, cfg_json, fp, ratio_list, finished, retries)
    elif workers > 1 and len(todo) > 1:
        _run_pool(min(workers, len(todo)), todo, cfg_json, ratio_list, finished, retries)
    else:
        for t in todo:
            finished(t, solve_task(cfg_json, t.updates, t.powers, ratio_list))
    ds, opt = _merge(store.path, tasks, case_list, cfg)
    return ChunkedSweep(ds, opt, case_list, len(tasks), new)


def _mp_context() -> Any:
    """forkserver (hfwr imported once, in the server) where available, else spawn."""
    import multiprocessing as mp

    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["hfwr.analysis.parallel"])
        return ctx
    return mp.get_context("spawn")


def _run_pool(
    workers: int,
    todo: list[Task],
    cfg_json: str,
    ratios: list[float],
    finished: Callable[[Task, bytes], None],
    retries: int,
) -> None:
    pending = list(todo)
    attempts: dict[int, int] = {}
    while pending:
        try:
            with ProcessPoolExecutor(max_workers=workers, mp_context=_mp_context()) as pool:
                futs: dict[Future[bytes], Task] = {
                    pool.submit(solve_task, cfg_json, t.updates, t.powers, ratios): t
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
                        f"task {t.index} (powers {t.powers[0]:g}-{t.powers[-1]:g} W): "
                        f"worker lost {attempts[t.index]} times"
                    ) from None


# --------------------------------------------------------------------------- dask


def check_scheduler_address(address: str) -> str:
    """``address`` if it reads ``[tcp|tls|ws|wss|ucx://]host:port``, else InputError."""
    m = _SCHEDULER_RE.match(address.strip())
    if m is None or not 1 <= int(m["port"]) <= 65535:
        raise InputError(
            f"--scheduler = {address!r}: give a dask scheduler address such as "
            "tls://host:8786 or tcp://host:8786"
        )
    return address.strip()


_SECURITY_KEYS = {
    "ca_file": "tls_ca_file",
    "cert_file": "tls_client_cert",
    "key_file": "tls_client_key",
}


def load_security(path: str | Path) -> Any:
    """A ``distributed.Security`` from a TOML file (docs/grids.md, "Clusters")::

        ca_file = "ca.pem"            # the CA that signed the scheduler's certificate
        cert_file = "client.pem"      # this client's certificate (may hold the key too)
        key_file = "client-key.pem"   # optional
        require_encryption = true     # default true

    Relative paths are read from the file's folder.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"--scheduler-security = {p}: no such file")
    try:
        data = tomllib.loads(p.read_text("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as err:
        where = f"byte {err.start}" if isinstance(err, UnicodeDecodeError) else str(err)
        raise InputError(f"--scheduler-security = {p}: not a valid TOML file ({where})") from None
    allowed = {*_SECURITY_KEYS, "require_encryption"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise InputError(
            f"--scheduler-security = {p}: unknown key(s) {', '.join(unknown)}; allowed: "
            + ", ".join(sorted(allowed))
        )
    kwargs: dict[str, Any] = {}
    for key, arg in _SECURITY_KEYS.items():
        if key in data:
            value = data[key]
            file = p.parent / value if isinstance(value, str) else None
            if file is None or not file.is_file():
                raise InputError(f"--scheduler-security: {key} = {value!r}: no such file")
            kwargs[arg] = str(file)
    if "ca_file" not in data or "cert_file" not in data:
        raise InputError(f"--scheduler-security = {p}: give ca_file and cert_file (TLS)")
    encrypt = data.get("require_encryption", True)
    if not isinstance(encrypt, bool):
        raise InputError(f"--scheduler-security: require_encryption = {encrypt!r}: true or false")
    from distributed import Security

    return Security(require_encryption=encrypt, **kwargs)


def _client(scheduler: Any, security: Any) -> tuple[Any, bool]:
    """(a Client, whether it is ours to close) for an address or a given Client."""
    if not isinstance(scheduler, str):
        return scheduler, False
    address = check_scheduler_address(scheduler)
    if security is not None and not address.startswith("tls://"):
        raise InputError(f"--scheduler = {address}: --scheduler-security needs a tls:// address")
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - depends on the environment
        raise InputError(
            "--scheduler needs dask.distributed: pip install 'dask[distributed]'"
        ) from None
    try:
        return Client(address, security=security, timeout=CONNECT_TIMEOUT_S), True
    except (OSError, TimeoutError, ValueError, TypeError, RuntimeError) as err:
        raise HfwrError(
            f"--scheduler = {address}: cannot connect ({type(err).__name__}: {err})"
        ) from None


def _run_dask(
    scheduler: Any,
    security: Any,
    todo: list[Task],
    cfg_json: str,
    fingerprint: str,
    ratios: list[float],
    finished: Callable[[Task, bytes], None],
    retries: int,
) -> None:
    """Send the chunks to a dask cluster; keys name the configuration, the chunk and the run."""
    client, own = _client(scheduler, security)
    run = secrets.token_hex(8)
    try:
        from distributed import as_completed

        futs = {
            client.submit(
                solve_task,
                cfg_json,
                t.updates,
                t.powers,
                ratios,
                retries=retries,
                pure=False,
                key=f"hfwr-{fingerprint[:16]}-{run}-{t.index:06d}",
            ): t
            for t in todo
        }
        for fu in as_completed(list(futs), loop=client.loop):
            t = futs[fu]
            try:
                data = fu.result()
            except HfwrError:
                raise
            except Exception as err:
                raise HfwrError(
                    f"--scheduler: chunk {t.index} failed on the cluster "
                    f"({type(err).__name__}: {err})"
                ) from None
            finished(t, data)
    finally:
        if own:
            client.close()


# --------------------------------------------------------------------------- merging


def _merge_case(parts: list[xr.Dataset], cfg_json: str) -> xr.Dataset:
    attrs = dict(parts[0].attrs)
    ds = xr.concat(parts, dim="power", combine_attrs="drop") if len(parts) > 1 else parts[0]
    ds.attrs = attrs
    ds.attrs["config_json"] = cfg_json
    ds.attrs["mu_converged"] = int(all(int(p.attrs["mu_converged"]) for p in parts))
    ds.attrs["mu_residual"] = float(max(float(p.attrs["mu_residual"]) for p in parts))
    ds.attrs["converged"] = int(all(int(p.attrs["converged"]) for p in parts))
    return ds


def _merge(
    store: Path, tasks: list[Task], cases: Sequence[dict[str, Any]], cfg: Config
) -> tuple[xr.Dataset, list[Any]]:
    """Read the chunks one by one and join them: (Dataset, optimum rows per case)."""
    parts: dict[int, list[xr.Dataset]] = {}
    optima: dict[int, list[Any]] = {}
    for t in tasks:
        ds = read_dataset(store / t.name)
        optima.setdefault(t.case, []).extend(json.loads(ds.attrs.pop("optimum_json")))
        parts.setdefault(t.case, []).append(ds)
    single = len(cases) == 1 and not cases[0]
    merged = [
        _merge_case(
            parts[ci], (cfg if single else cfg.with_updates(cases[ci])).model_dump_json()
        ).drop_encoding()
        for ci in sorted(parts)
    ]
    if single:
        return merged[0], optima[0]
    out = xr.concat(merged, dim="case", combine_attrs="drop_conflicts")
    for k in sorted({k for c in cases for k in c}):
        out = out.assign_coords({k: ("case", [c.get(k) for c in cases])})
    out.attrs["config_json"] = cfg.model_dump_json()
    out.attrs["cases_json"] = json.dumps(list(cases), default=str)
    out.attrs["converged"] = int(all(int(d.attrs["converged"]) for d in merged))
    return out.drop_encoding(), [optima[ci] for ci in sorted(optima)]
