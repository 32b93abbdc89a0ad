"""hfwr.output.io: JSON without NaN, atomic writes, CSV, netCDF round trip, figures."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hfwr.output import io


def _strict_loads(text: str) -> object:
    def reject(name: str) -> object:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=reject)


def _dataset() -> xr.Dataset:
    lift = np.array([[1.0, np.nan, 3.0], [4.0, 5.0, np.inf]])
    return xr.Dataset(
        {
            "lift_g": (("power", "ratio"), lift, {"units": "g"}),
            "feasible": (("power", "ratio"), np.array([[True, False, True], [True, True, False]])),
            "reason": (("power", "ratio"), np.array([["", "no", ""], ["", "", "over"]])),
            "iterations": (("power", "ratio"), np.arange(6).reshape(2, 3)),
        },
        coords={"power": [10.0, 15.0], "ratio": [0.0, 0.5, 1.0]},
        attrs={"title": "test", "converged": 1},
    )


# --------------------------------------------------------------------------- JSON values


def test_to_jsonable_converts_numpy_and_replaces_non_finite() -> None:
    obj = {
        "a": np.float64(1.5),
        "b": np.int32(3),
        "c": np.bool_(True),
        "d": np.array([1.0, np.nan, np.inf, -np.inf]),
        "e": (np.float32(2.0), float("nan")),
        "f": np.str_("x"),
        "g": np.array(7.0),
        "h": [np.array([[1, 2], [3, 4]])],
        "i": Path("/tmp/x"),
        "j": None,
    }
    out = io.to_jsonable(obj)
    assert out == {
        "a": 1.5,
        "b": 3,
        "c": True,
        "d": [1.0, None, None, None],
        "e": [2.0, None],
        "f": "x",
        "g": 7.0,
        "h": [[[1, 2], [3, 4]]],
        "i": "/tmp/x",
        "j": None,
    }
    assert type(out["b"]) is int and type(out["c"]) is bool and type(out["f"]) is str


def test_to_jsonable_rejects_unknown_objects() -> None:
    with pytest.raises(TypeError, match="object"):
        io.to_jsonable(object())


def test_write_json_turns_nan_and_inf_into_null(tmp_path: Path) -> None:
    path = io.write_json(tmp_path / "x.json", {"x": float("nan"), "y": [np.inf, 1.0], "z": np.nan})
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert _strict_loads(text) == {"x": None, "y": [None, 1.0], "z": None}


# --------------------------------------------------------------------------- atomic writes


def test_atomic_write_leaves_no_temporary_file(tmp_path: Path) -> None:
    io.atomic_write_text(tmp_path / "a.txt", "hello\n")
    io.atomic_write_bytes(tmp_path / "b.bin", b"\x00\x01")
    io.write_json(tmp_path / "c.json", [1, 2])
    io.write_csv(tmp_path / "d.csv", ["x"], [[1]])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin", "c.json", "d.csv"]
    assert (tmp_path / "a.txt").read_text() == "hello\n"
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"


def test_atomic_write_replaces_existing_content(tmp_path: Path) -> None:
    target = tmp_path / "t.txt"
    target.write_text("old")
    io.atomic_write_text(target, "new")
    assert target.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["t.txt"]


class _FailingFigure:
    """Writes part of a file, then fails, like a renderer that breaks mid-way."""

    def savefig(self, fh: object, **kwargs: object) -> None:
        fh.write(b"\x89PNG partial")  # type: ignore[attr-defined]
        raise RuntimeError("renderer broke")


def test_failed_write_leaves_the_target_untouched(tmp_path: Path) -> None:
    target = tmp_path / "fig.png"
    target.write_bytes(b"previous figure")
    with pytest.raises(RuntimeError, match="renderer broke"):
        io.save_figure(_FailingFigure(), target)
    assert target.read_bytes() == b"previous figure"
    assert [p.name for p in tmp_path.iterdir()] == ["fig.png"]


def test_failed_write_creates_no_file(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError):
        io.save_figure(_FailingFigure(), tmp_path / "new.png")
    assert list(tmp_path.iterdir()) == []


def test_failed_serialisation_keeps_previous_json(tmp_path: Path) -> None:
    target = tmp_path / "x.json"
    target.write_text('{"kept": true}')
    with pytest.raises(TypeError):
        io.write_json(target, {"bad": object()})
    assert target.read_text() == '{"kept": true}'
    with pytest.raises(ValueError, match="cells"):
        io.write_csv(target, ["a", "b"], [[1, 2], [3]])
    assert target.read_text() == '{"kept": true}'
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]


def test_new_files_get_umask_permissions_and_old_files_keep_theirs(tmp_path: Path) -> None:
    mask = os.umask(0o022)
    try:
        new = io.atomic_write_text(tmp_path / "new.txt", "x")
        assert new.stat().st_mode & 0o777 == 0o644
        old = tmp_path / "old.txt"
        old.write_text("x")
        old.chmod(0o640)
        io.atomic_write_text(old, "y")
        assert old.stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(mask)


# --------------------------------------------------------------------------- CSV and datasets


def test_write_csv_leaves_undefined_cells_empty(tmp_path: Path) -> None:
    path = io.write_csv(
        tmp_path / "t.csv", ["a", "b", "c"], [[1, np.nan, None], [np.float64(2.5), True, "x"]]
    )
    assert path.read_text() == "a,b,c\n1,,\n2.5,True,x\n"


def test_write_dataset_writes_netcdf_and_flat_csv(tmp_path: Path) -> None:
    ds = _dataset()
    nc, csv_path = io.write_dataset(ds, tmp_path / "out", "sweep")
    assert nc == tmp_path / "out" / "sweep.nc" and csv_path == tmp_path / "out" / "sweep.csv"
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["sweep.csv", "sweep.nc"]
    back = io.read_dataset(nc)
    xr.testing.assert_identical(back, ds)
    os.remove(nc)  # read_dataset loaded everything and closed the file
    assert float(back["lift_g"][0, 0]) == 1.0
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "power,ratio,lift_g,feasible,reason,iterations"
    assert len(lines) == 1 + 6
    assert lines[1] == "10.0,0.0,1.0,True,,0"
    assert lines[2] == "10.0,0.5,,False,no,1"  # NaN lift: empty cell
    assert lines[6] == "15.0,1.0,,False,over,5"


def test_write_netcdf_failure_keeps_previous_file(tmp_path: Path) -> None:
    target = tmp_path / "s.nc"
    target.write_bytes(b"previous")
    bad = xr.Dataset({"x": ("n", np.array([object()], dtype=object))})
    with pytest.raises(Exception):  # noqa: B017 - whatever the backend raises
        io.write_netcdf(bad, target)
    assert target.read_bytes() == b"previous"
    assert [p.name for p in tmp_path.iterdir()] == ["s.nc"]


# --------------------------------------------------------------------------- figures


def test_save_figure_writes_png(tmp_path: Path) -> None:
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    ax.plot(np.linspace(0, 1, 50), np.sin(np.linspace(0, 2 * math.pi, 50)))
    path = io.save_figure(fig, tmp_path / "f.png")
    assert path.read_bytes()[:4] == b"\x89PNG"
    svg = io.save_figure(fig, tmp_path / "f.svg")
    assert b"<svg" in svg.read_bytes()[:500]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png", "f.svg"]
