"""File output at the edge of hfwr: JSON without NaN, CSV, netCDF and figures, written atomically.

Every writer puts its bytes into a temporary file in the target's folder and renames it over the
target with :func:`os.replace` only when the whole file is written, so a reader never sees a
half-written file and a writer that fails leaves any previous file untouched. Non-finite floats
become ``null`` in JSON and empty cells in CSV: a value that is undefined is never written as NaN.
"""

from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = [
    "PathLike",
    "atomic_write_bytes",
    "atomic_write_text",
    "dataset_table",
    "dumps_json",
    "netcdf_bytes",
    "read_dataset",
    "save_figure",
    "to_jsonable",
    "toml_lines",
    "write_csv",
    "write_dataset",
    "write_json",
    "write_netcdf",
]

PathLike = str | os.PathLike[str]
"""A path as the writers accept it: ``str`` or :class:`os.PathLike`."""

# --------------------------------------------------------------------------- JSON values


def to_jsonable(obj: Any) -> Any:
    """``obj`` as plain JSON types: numpy scalars and arrays become Python numbers and lists,
    tuples become lists, paths become strings, and every NaN or infinity becomes ``None``."""
    if obj is None or isinstance(obj, bool):
        return obj
    if type(obj) is float:  # the common case first
        return obj if math.isfinite(obj) else None
    if isinstance(obj, str):
        return str(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else None
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind == "f" and bool(np.isfinite(obj).all()):
            return obj.astype(float).tolist()  # finite floats: no per-element work
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, bytes):
        return obj.decode()
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple | set | frozenset):
        return [to_jsonable(x) for x in obj]
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    raise TypeError(f"cannot write a {type(obj).__name__} as JSON")


def dumps_json(obj: Any, indent: int | None = 2) -> str:
    """JSON text of ``obj`` through :func:`to_jsonable` (never NaN: ``allow_nan=False``)."""
    return json.dumps(to_jsonable(obj), indent=indent, allow_nan=False, ensure_ascii=False)


# --------------------------------------------------------------------------- TOML


def _toml_key(key: str) -> str:
    if key and all(c.isalnum() or c in "_-" for c in key):
        return key
    return json.dumps(key, ensure_ascii=False)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"no TOML form for {type(value).__name__}")


def toml_lines(
    data: Mapping[str, Any], comments: Mapping[str, str] | None = None, prefix: str = ""
) -> list[str]:
    """TOML lines of a nested mapping (a configuration dump), tables after plain keys.

    Unset (None) fields appear as comments; ``comments`` maps dotted field names to trailing
    comments. The text loads back with :func:`hfwr.config.load_config`.
    """
    notes = comments or {}
    lines: list[str] = []
    tables: list[tuple[str, Mapping[str, Any]]] = []
    for key, value in data.items():
        if isinstance(value, Mapping):
            tables.append((key, value))
        elif value is None:
            lines.append(f"# {_toml_key(key)} = (unset)")
        else:
            note = notes.get(f"{prefix}{key}")
            lines.append(
                f"{_toml_key(key)} = {_toml_value(value)}" + (f"  # {note}" if note else "")
            )
    for key, table in tables:
        name = f"{prefix}{_toml_key(key)}"
        lines += ["", f"[{name}]", *toml_lines(table, notes, f"{name}.")]
    return lines


# --------------------------------------------------------------------------- atomic writes


def _new_file_mode(target: Path) -> int:
    """Permissions for the renamed file: the target's own if it exists, else 0o666 - umask."""
    try:
        return target.stat().st_mode & 0o777
    except FileNotFoundError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def _refuse_special(target: Path) -> None:
    """Refuse to replace anything but a regular file: a symlink, device node, pipe or folder
    given as an output file stays as it is (InputError, one line)."""
    from hfwr.output.results import check_output_file

    check_output_file(target, "output file")


@contextmanager
def _atomic_path(path: PathLike, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``path``; renamed over ``path`` if the block succeeds, else removed.

    ``suffix`` ends the temporary name (writers that infer a format from it need the real one).
    """
    target = Path(path)
    _refuse_special(target)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=target.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, _new_file_mode(target))
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


@contextmanager
def _atomic_open(path: PathLike, mode: str, **kwargs: Any) -> Iterator[IO[Any]]:
    """An open temporary file beside ``path``, flushed to disk and renamed over it on success."""
    with _atomic_path(path) as tmp, open(tmp, mode, **kwargs) as fh:
        yield fh
        fh.flush()
        os.fsync(fh.fileno())


def atomic_write_text(path: PathLike, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with _atomic_open(path, "w", encoding=encoding, newline="") as fh:
        fh.write(text)
    return Path(path)


def atomic_write_bytes(path: PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with _atomic_open(path, "wb") as fh:
        fh.write(data)
    return Path(path)


def write_json(path: PathLike, obj: Any) -> Path:
    """Write ``obj`` as indented JSON (NaN and infinity as ``null``), atomically."""
    return atomic_write_text(path, dumps_json(obj) + "\n")


def _csv_cell(value: Any) -> Any:
    if type(value) is float:  # the common case first
        return value if math.isfinite(value) else ""
    v = to_jsonable(value)
    return "" if v is None else v


def write_csv(path: PathLike, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Write a CSV table with ``header``, atomically; undefined (NaN, None) cells stay empty.

    Rows are streamed into the temporary file, so a generator of rows keeps memory bounded.
    """
    target = Path(path)
    with _atomic_open(target, "w", encoding="utf-8", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(header)
        for row in rows:
            cells = list(row)
            if len(cells) != len(header):
                raise ValueError(f"CSV row has {len(cells)} cells, the header {len(header)}")
            writer.writerow([_csv_cell(c) for c in cells])
    return target


# --------------------------------------------------------------------------- datasets


def netcdf_bytes(ds: xr.Dataset) -> bytes:
    """``ds`` as the bytes of a netCDF-4 file (h5netcdf engine), built in memory.

    HDF5 never writes to disk itself: a full disk then fails in Python's own write, as a plain
    ``OSError`` (HDF5 left a file it could not flush in a state that crashed the process with
    SIGSEGV on its next call).
    """
    try:  # on a dask worker, xarray would take a cluster-wide lock named after the buffer
        import dask

        scheduler: Any = dask.config.set(scheduler="synchronous")
    except ImportError:  # pragma: no cover - dask is optional
        scheduler = nullcontext()
    with scheduler:
        return bytes(ds.drop_encoding().to_netcdf(engine="h5netcdf"))


def write_netcdf(ds: xr.Dataset, path: PathLike) -> Path:
    """Write ``ds`` as netCDF-4 (h5netcdf engine), atomically (see :func:`netcdf_bytes`).

    Encodings read from other files are dropped, so that strings are written whole (a
    ``reason`` read from a file whose strings were all empty carried a one-character width).
    """
    return atomic_write_bytes(path, netcdf_bytes(ds))


def read_dataset(path: PathLike) -> xr.Dataset:
    """Load a netCDF file written by :func:`write_netcdf` fully into memory (file closed)."""
    import xarray as xr

    return xr.load_dataset(path, engine="h5netcdf")


def dataset_table(ds: xr.Dataset) -> tuple[list[str], list[tuple[Any, ...]]]:
    """``ds`` flattened to a table: one column per dimension (e.g. power, ratio), then one per
    data variable, one row per grid point. Rows are generated one slice of the leading
    dimension at a time, so a large (lazy) Dataset is never materialised whole."""
    dims = list(ds.dims)
    if not dims:
        df = ds.to_dataframe().reset_index()
        return [str(c) for c in df.columns], list(df.itertuples(index=False, name=None))
    lead = dims[0]
    first = ds.isel({lead: slice(0, 1)}).to_dataframe().reset_index()
    header = [str(c) for c in first.columns]

    def rows() -> Iterator[tuple[Any, ...]]:
        for i in range(ds.sizes[lead]):
            df = ds.isel({lead: slice(i, i + 1)}).to_dataframe().reset_index()
            yield from df[header].itertuples(index=False, name=None)

    return header, rows()  # type: ignore[return-value]


def write_dataset(ds: xr.Dataset, out_dir: PathLike, stem: str) -> tuple[Path, Path]:
    """Write ``ds`` as ``out_dir/stem.nc`` and ``out_dir/stem.csv`` (flat table); returns both."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    nc = write_netcdf(ds, out / f"{stem}.nc")
    header, rows = dataset_table(ds)
    csv_path = write_csv(out / f"{stem}.csv", header, rows)
    return nc, csv_path


# --------------------------------------------------------------------------- figures


def save_figure(fig: Figure, path: PathLike, dpi: int = 150) -> Path:
    """Save a matplotlib figure atomically; the format follows the suffix (default png)."""
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    with _atomic_open(path, "wb") as fh:
        fig.savefig(fh, format=fmt, dpi=dpi)
    return Path(path)
