"""Behaviour is unchanged (issue 12): today's outputs equal the fixtures stored before the
refactor (tests/regression/generate.py): numbers within 1e-12 relative, strings, flags and
verdicts identical. claims.json is compared in tests/test_reproduce.py, on its own run."""

from __future__ import annotations

import json
import math
import re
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
# beside its ``reason``; issue 13: each point's figure of merit and the Reynolds range it
# meets); every stored key must still be there with its stored value
ADDED_KEYS = {"status", "figure_of_merit", "reynolds_min", "reynolds_max"}

# Issue 16 (continuation): where a root find or minimiser now starts each trial from its
# previous trial's solution (with its Newton Jacobian), the equilibria it sees differ in
# their last digits (about 1e-11), and these variables, the roots and optima found from them,
# move by up to 4e-10 (measured): the constant-lift power search (efficiency), the
# shared-rotor power search (decomposition), the optimum's bracketing minimiser over the
# ratio (sweeps' ``optimum``), and the claim values computed from them. They are compared
# within 1e-9 relative (the issue's allowance where the solver path changed); every other
# number stays within REL, and every string, flag and verdict exact.
REL_SOLVER_PATH = 1e-9
SOLVER_PATH_CHANGED = (
    re.compile(r"^efficiency\b.*\.(power_w|power_electrical_w|efficiency_\w+)$"),
    re.compile(r"^decomposition\b.*\.(power_\w+|gain_\w+|share_of_log_gain_\w+)$"),
    re.compile(r"^sweeps\.\w+\.optimum\[\d+\]\.(ratio_max_\w+|cz_max|lift_max_g|\w+_gain_\w+)$"),
    # the flapping frequency at the refined optimum a warning names (follows ratio_max_*)
    re.compile(r"^sweeps\.\w+\.optimum\[\d+\]\.warnings\[\d+\]\.frequency_hz$"),
    re.compile(r"^claims\.claims\[\d+\]\.model\."),
    # Issue 16 phase B (exact derivatives): Newton takes the residuals' exact Jacobian, so it
    # converges to the root to machine precision where finite differences and Broyden updates
    # stopped within their tolerances (about 1e-11 relative, 2e-10 at points they converged
    # slowly); the scans solve v_i at each trial Omega by Newton with the exact dT/dv_i instead
    # of bracketing (v_i to 1e-12 m/s instead of 1e-9). These variables, everything computed
    # from the solved (Omega, v_i, f), move by up to 3e-10 (measured); the points Newton
    # cannot settle (C_L jumps) keep their earlier path and do not move. Every string, flag,
    # closure and verdict stays exact.
    re.compile(
        r"^sweep\[\w+\]\.(alpha_(down_mean|up_integral|up_mean)_deg|c[dlxz]_(down|mean|up)"
        r"|cf_up|efficiency_g_per_w|frequency_hz|induced_velocity_m_s|lift_[gn]|mu"
        r"|omega_rad_s"
        r"|power_(electrical|flap_aero|flap_drive|flap_electrical|rot_aero|rot_electrical)_w"
        r"|(flap|rot)_motor_(loss_(brush|copper|gear|no_load)|power_shaft)_w)\[\d+\]$"
    ),
    re.compile(
        r"^points\[\w+\]\[\d+\]\.(cf_up|cx_(mean|up)|cz_(down|mean|up)|efficiency_g_per_w"
        r"|induced_velocity_m_s|lift_[gn]|omega_rad_s)$"
    ),
    re.compile(
        r"^sweeps\.\w+\.points\[\d+\]\.(cz_mean|efficiency_g_per_w|frequency_hz|lift_g|mu"
        r"|power_electrical_w)$"
    ),
    # the mu fixed point's published residual (its iterates follow the solves above)
    re.compile(r"^claims\.readings\.[\w:-]+\.mu_residual$"),
)

# Issue 16 phase B: the solvers' iteration counts (a diagnostic of the path, not a result)
# fall with exact derivatives (3566 -> 2805 over full.json); each may not rise.
ITERATION_COUNTS = re.compile(r"\.iterations(\[\d+\])?$")


def _rel(where: str) -> float:
    """The relative tolerance of the number at ``where``."""
    return REL_SOLVER_PATH if any(p.search(where) for p in SOLVER_PATH_CHANGED) else REL


def assert_same(got: Any, want: Any, where: str = "") -> None:
    """Recursive equality: floats within REL (ABS near zero; REL_SOLVER_PATH where the
    solver path changed, see SOLVER_PATH_CHANGED), everything else exactly."""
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
    elif isinstance(want, int) and isinstance(got, int) and ITERATION_COUNTS.search(where):
        assert 0 <= got <= want, f"{where}: {got} iterations, more than the stored {want}"
    elif isinstance(want, int) and isinstance(got, int):
        assert got == want, f"{where}: {got} != {want}"
    else:
        assert isinstance(got, (int, float)) and not isinstance(got, bool), where
        rel = _rel(where)
        assert math.isclose(got, want, rel_tol=rel, abs_tol=ABS), f"{where}: {got!r} != {want!r}"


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
    # the solver-path tolerance is 1e-9 for exactly the named variables, REL elsewhere
    assert_same({"x": [{"power_w": 1.0 + 5e-10}]}, {"x": [{"power_w": 1.0}]}, "efficiency")
    with pytest.raises(AssertionError):
        assert_same({"x": [{"power_w": 1.0 + 2e-9}]}, {"x": [{"power_w": 1.0}]}, "efficiency")
    with pytest.raises(AssertionError):
        assert_same({"throttle_rot": [1.0 + 5e-10]}, {"throttle_rot": [1.0]}, "sweep[default]")
    with pytest.raises(AssertionError):
        assert_same({"torque_nm": [1.0 + 5e-10]}, {"torque_nm": [1.0]}, "sweep[default]")
    with pytest.raises(AssertionError):
        assert_same({"power_w": 1.0 + 5e-10}, {"power_w": 1.0}, "sweeps.default.points[0]")
    # issue 16 phase B: the solved state within 1e-9, never beyond
    assert_same({"omega_rad_s": [1.0 + 5e-10]}, {"omega_rad_s": [1.0]}, "sweep[default]")
    with pytest.raises(AssertionError):
        assert_same({"omega_rad_s": [1.0 + 2e-9]}, {"omega_rad_s": [1.0]}, "sweep[default]")
    with pytest.raises(AssertionError):
        assert_same({"closure": ["torque"]}, {"closure": ["power"]}, "sweep[default]")
    # iteration counts may fall, never rise; other integers stay exact
    assert_same({"iterations": [3, 5]}, {"iterations": [7, 5]}, "sweep[default]")
    assert_same([{"iterations": 2}], [{"iterations": 4}], "points[default]")
    with pytest.raises(AssertionError):
        assert_same({"iterations": [8]}, {"iterations": [7]}, "sweep[default]")
    with pytest.raises(AssertionError):
        assert_same({"status": [1]}, {"status": [0]}, "sweep[default]")
