"""Behaviour is unchanged (issue 12): today's outputs equal the fixtures stored before the
refactor (tests/regression/generate.py): numbers within 1e-12 relative, strings, flags and
verdicts identical. claims.json is compared in tests/test_reproduce.py, on its own run."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import pytest

HERE = Path(__file__).resolve().parent / "regression"
sys.path.insert(0, str(HERE))
import generate  # noqa: E402

REL = 1e-12
ABS = 1e-13
# keys added after the fixtures were stored (issue 12: the integer ``status`` of each point
# beside its ``reason``); every stored key must still be there with its stored value
ADDED_KEYS = {"status"}


def assert_same(got: Any, want: Any, where: str = "") -> None:
    """Recursive equality: floats within REL (ABS near zero), everything else exactly."""
    if isinstance(want, dict):
        assert isinstance(got, dict), where
        missing, extra = set(want) - set(got), set(got) - set(want) - ADDED_KEYS
        assert not missing and not extra, f"{where}: keys {sorted(missing | extra)}"
        for k in want:
            assert_same(got[k], want[k], f"{where}.{k}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), where
        for i, (g, w) in enumerate(zip(got, want, strict=True)):
            assert_same(g, w, f"{where}[{i}]")
    elif isinstance(want, bool) or want is None or isinstance(want, str):
        assert got == want, f"{where}: {got!r} != {want!r}"
    elif isinstance(want, int) and isinstance(got, int):
        assert got == want, f"{where}: {got} != {want}"
    else:
        assert isinstance(got, (int, float)) and not isinstance(got, bool), where
        assert math.isclose(got, want, rel_tol=REL, abs_tol=ABS), f"{where}: {got!r} != {want!r}"


def _stored(name: str) -> Any:
    return json.loads((HERE / name).read_text())


def test_the_issue_sweeps_are_unchanged() -> None:
    assert_same(json.loads(json.dumps(generate.cli_sweeps())), _stored("sweeps.json"), "sweeps")


@pytest.fixture(scope="module")
def stored_full() -> dict[str, Any]:
    return dict(_stored("full.json"))


@pytest.mark.parametrize("reading", sorted(generate.READINGS))
def test_every_sweep_variable_and_point_is_unchanged(
    reading: str, stored_full: dict[str, Any]
) -> None:
    import hfwr

    cfg = hfwr.load_config().with_updates(generate.READINGS[reading])
    ds = hfwr.sweep(cfg, powers=generate.POWERS, ratios=generate.RATIOS)
    got = {k: generate._jsonable(ds[k].values) for k in sorted(ds.data_vars)}
    assert_same(got, stored_full["sweeps"][reading], f"sweep[{reading}]")
    pts = [
        {
            k: v
            for k, v in hfwr.operating_point(cfg, p, r).summary().items()
            if not isinstance(v, (list, dict))
        }
        for p, r in generate.POINTS
    ]
    assert_same(json.loads(json.dumps(pts)), stored_full["points"][reading], f"points[{reading}]")


@pytest.mark.parametrize("reading", ["default", "dc"])
def test_efficiency_and_decomposition_are_unchanged(
    reading: str, stored_full: dict[str, Any]
) -> None:
    import hfwr
    from hfwr.analysis import decompose_gain

    cfg = hfwr.load_config().with_updates(generate.READINGS[reading])
    eff = hfwr.efficiency(cfg)
    assert_same(
        json.loads(json.dumps(eff.targets)), stored_full["efficiency"][reading], "efficiency"
    )
    dec = decompose_gain(cfg, eff=eff)
    assert_same(json.loads(json.dumps(dec)), stored_full["decomposition"][reading], "decomposition")


def test_the_comparison_can_fail() -> None:
    with pytest.raises(AssertionError):
        assert_same({"a": [1.0, "x"]}, {"a": [1.0 + 1e-9, "x"]})
    with pytest.raises(AssertionError):
        assert_same({"a": True}, {"a": False})
    # a stored key that disappears, or a new key that is not a known addition, fails
    with pytest.raises(AssertionError):
        assert_same({"a": 1}, {"a": 1, "b": 2})
    with pytest.raises(AssertionError):
        assert_same({"a": 1, "b": 2}, {"a": 1})
    assert_same({"a": 1, "status": 0}, {"a": 1})
