"""The record of every evaluation of a design study, and the cache that makes it resumable.

Each evaluation is one row: its index, the batch (generation) and phase it belongs to, the
search coordinates ``x`` (one column per variable), the record of
:func:`hfwr.analysis.design.evaluate.design_task` (objectives, ``feasible``, ``status``,
``reason``, ``violation``, the operating point) and the penalised value the optimiser saw.
Infeasible candidates are rows like any other.

The optimisers are seeded and the model deterministic, so a rerun of the same problem asks for
the same candidates in the same order. :class:`History` keeps every evaluated ``x`` (exactly,
float64) with its record; ``--resume`` loads the saved history, replays the run and computes
only what was not yet evaluated: the result is the one of an uninterrupted run, bit for bit.
The saved files carry a fingerprint of the problem (configuration, variables, objectives,
budget and seed); a history of another problem is refused.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr.errors import InputError

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["HISTORY", "MANIFEST", "History", "fingerprint"]

HISTORY = "history"
"""Stem of the history files (``history.nc``, ``history.csv``)."""

MANIFEST = "optimize.manifest.json"
"""The fingerprint of the problem a folder's history belongs to."""

_TEXT = ("phase", "reason")


def fingerprint(problem: dict[str, Any]) -> str:
    """sha256 of the problem's JSON (sorted keys): what a saved history must match."""
    blob = json.dumps(problem, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def _xkey(x: Sequence[float]) -> bytes:
    return np.asarray(x, np.float64).tobytes()


class History:
    """Every evaluation so far, in order, and a lookup by exact coordinates."""

    def __init__(self, names: Sequence[str], columns: Sequence[str]) -> None:
        self.names = list(names)
        self.columns = list(columns)
        self.rows: list[dict[str, Any]] = []
        self._cache: dict[bytes, dict[str, Any]] = {}
        self.reused = 0

    def __len__(self) -> int:
        return len(self.rows)

    def lookup(self, x: Sequence[float]) -> dict[str, Any] | None:
        """The record of an earlier evaluation at exactly ``x`` (None if there was none)."""
        return self._cache.get(_xkey(x))

    def add(
        self, x: Sequence[float], record: dict[str, Any], batch: int, phase: str, value: float
    ) -> dict[str, Any]:
        """Append one evaluation (a new row even when ``x`` was seen: the history is the run)."""
        row = {"evaluation": len(self.rows), "batch": batch, "phase": phase}
        row.update({f"x:{n}": float(v) for n, v in zip(self.names, x, strict=True)})
        row.update({k: record.get(k) for k in self.columns})
        row["value"] = float(value)
        self.rows.append(row)
        self._cache.setdefault(_xkey(x), record)
        return row

    def seed_cache(self, other: History) -> None:
        """Take the evaluations of a saved run as known (``--resume``)."""
        for row in other.rows:
            x = [row[f"x:{n}"] for n in self.names]
            self._cache.setdefault(_xkey(x), {k: row.get(k) for k in self.columns})

    # ------------------------------------------------------------------ files

    def header(self) -> list[str]:
        return [
            "evaluation",
            "batch",
            "phase",
            *[f"x:{n}" for n in self.names],
            *self.columns,
            "value",
        ]

    def dataset(self, attrs: dict[str, Any]) -> xr.Dataset:
        """The history as a Dataset with dim ``evaluation`` (text columns as strings)."""
        import xarray as xr

        cols = self.header()
        data: dict[str, Any] = {}
        for c in cols[1:]:
            values = [r.get(c) for r in self.rows]
            if c in _TEXT:
                arr = np.array([str(v or "") for v in values], dtype=str)
            elif c in ("feasible",):
                arr = np.array([bool(v) for v in values], bool)
            elif c in ("batch", "status"):
                arr = np.array([int(v or 0) for v in values], np.int64)
            else:
                arr = np.array([np.nan if v is None else float(v) for v in values], float)
            data[c] = ("evaluation", arr)
        ds = xr.Dataset(data, coords={"evaluation": np.arange(len(self.rows))})
        ds.attrs.update(
            {k: v if isinstance(v, str | int | float) else json.dumps(v) for k, v in attrs.items()}
        )
        return ds

    def write(self, out_dir: Path, attrs: dict[str, Any]) -> list[Path]:
        """``history.nc`` and ``history.csv`` in ``out_dir``, atomically."""
        from hfwr.output.io import write_csv, write_netcdf

        nc = write_netcdf(self.dataset(attrs), out_dir / f"{HISTORY}.nc")
        header = self.header()
        csv = write_csv(
            out_dir / f"{HISTORY}.csv", header, ([r.get(c) for c in header] for r in self.rows)
        )
        return [nc, csv]

    @classmethod
    def load(cls, out_dir: Path, names: Sequence[str], columns: Sequence[str], fp: str) -> History:
        """The saved history of ``out_dir``; InputError unless its fingerprint is ``fp``."""
        from hfwr.output.io import read_dataset

        manifest = out_dir / MANIFEST
        nc = out_dir / f"{HISTORY}.nc"
        if not manifest.is_file() or not nc.is_file():
            raise InputError(f"--resume: {out_dir} holds no saved optimisation ({MANIFEST})")
        saved = json.loads(manifest.read_text("utf-8")).get("fingerprint")
        if saved != fp:
            raise InputError(
                f"--resume: {out_dir} holds an optimisation of another problem "
                "(configuration, bounds, objectives, budget or seed); use another --out"
            )
        ds = read_dataset(nc)
        out = cls(names, columns)
        n = ds.sizes.get("evaluation", 0)
        for i in range(n):
            row: dict[str, Any] = {"evaluation": i}
            for c in out.header()[1:]:
                v = ds[c].values[i].item() if c in ds else None
                row[c] = v
            out.rows.append(row)
        return out
