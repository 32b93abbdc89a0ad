"""The vectorised cycle kernels (hfwr.physics.aero.lanes) against the scalar ones.

- Bit for bit: the sums and tangents of ``lanes=True`` equal ``lanes=False`` (the scalar
  kernels) on the stored reference inputs and on random batches (hypothesis), including
  points outside the branch-free range (NaN or infinite speeds, alpha beyond 180 deg), which
  the scalar kernel recomputes.
- The branch-free atan2, sin and cos equal the scalar ones bit for bit on their range.
- The inner loop is vectorised (packed-double division in the compiled code, x86-64 only):
  the kernels' reason to exist, checked without timing anything.
"""

from __future__ import annotations

import math
import platform
import sys
from pathlib import Path

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import default_config
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.coefficients import dickinson_lanes, dickinson_scalar
from hfwr.physics.aero.kernel import HISTORY_FIELDS, cycle_sums, cycle_tangents
from hfwr.physics.aero.lanes import sums_lanes
from hfwr.physics.aero.reynolds_table import (
    CODE_TABLE_RE,
    PolarTableRe,
    tabulated_re_lanes,
    tabulated_re_scalar,
)
from hfwr.physics.aero.tangents import (
    dickinson_tangent_lanes,
    dickinson_tangent_scalar,
    tabulated_re_tangent_lanes,
    tabulated_re_tangent_scalar,
)
from hfwr.physics.trig import atan2_lanes, atan2_scalar, sincos_lanes, sincos_scalar

DATA = Path(__file__).parent / "data"
sys.path.insert(0, str(DATA))
import make_kernel_reference as ref  # noqa: E402

NU = 1.4607e-5
HUB = np.array([0.4, -0.2, 0.3])
PSI = math.radians(30.0)
POLARS = ["dickinson_odd", "dickinson_raw", "table_re", "table_re_non_uniform"]


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, the signs of zeros included, NaN where NaN (of any sign and
    payload: those depend on the order LLVM gives a commutative operation's operands)."""
    if a.shape != b.shape or not np.array_equal(a, b, equal_nan=True):
        return False
    num = ~np.isnan(a)
    return bool(np.array_equal(np.signbit(a[num]), np.signbit(b[num])))


def _base(x: dict[str, np.ndarray], hub: np.ndarray = HUB) -> tuple:
    blade = discretise(default_config().geometry)
    return (
        blade.r, blade.chord, blade.dr, blade.hinge_offset, float(blade.n_wings), 1.225, hub,
        PSI, x["omega"], x["v_i"], x["beta"], x["beta_dot"], x["phi"],
    )  # fmt: skip


def _table_re(uniform: bool = True) -> tuple:
    """An (alpha, Re) polar's kernel arguments: 5 deg and a uniform ln Re grid from 2e3 to
    5e4 (the kernels' speeds cover it and both sides), or non-uniform nodes."""
    alpha = np.linspace(-180.0, 180.0, 73) if uniform else np.r_[-180, -90, -10, 0, 5, 90, 180.0]
    re = np.geomspace(2e3, 5e4, 5) if uniform else np.array([2e3, 3e3, 5e4])
    a, lr = np.radians(alpha), np.log(re)[:, None]
    table = PolarTableRe(alpha=a, re=re, cl=np.sin(2 * a) * lr / 9, cd=1.0 + np.cos(a) ** 2 / lr)
    return (CODE_TABLE_RE, *table.kernel_arrays(NU))


def _polar(name: str) -> tuple:
    if name == "table_re":
        return _table_re()
    if name == "table_re_non_uniform":
        return _table_re(uniform=False)
    return ref.polars()[name].kernel_args()


def _compare(x: dict[str, np.ndarray], name: str, hub: np.ndarray = HUB) -> None:
    """lanes=True against lanes=False: sums and tangents; with histories asked for, the
    scalar kernel serves both (the lanes serve only the plain evaluations)."""
    base = _base(x, hub)
    args = _polar(name)
    fast = cycle_sums(*base, args, nu=NU)
    slow = cycle_sums(*base, args, nu=NU, lanes=False)
    assert all(_same(a, b) for a, b in zip(fast[:3], slow[:3], strict=True))
    shape = (len(HISTORY_FIELDS), x["beta"].shape[0], base[0].size, x["beta"].shape[1])
    detail = cycle_sums(*base, args, nu=NU, hist=np.empty(shape), extra_history=True)
    assert all(_same(a, b) for a, b in zip(detail[:3], slow[:3], strict=True))
    f = np.linspace(5.0, 30.0, x["omega"].size)
    t_base = (*base[:10], f, *base[10:])
    t_fast = cycle_tangents(*t_base, args, nu=NU)
    t_slow = cycle_tangents(*t_base, args, nu=NU, lanes=False)
    assert all(_same(a, b) for a, b in zip(t_fast, t_slow, strict=True))


@pytest.mark.parametrize("name", POLARS)
def test_lanes_equal_the_scalar_kernels_on_the_reference_inputs(name):
    _compare(ref.inputs(), name)


@settings(max_examples=40, deadline=None)
@given(
    n_p=st.integers(1, 9),
    n_t=st.integers(1, 19),
    seed=st.integers(0, 2**32 - 1),
    hub=st.sampled_from([np.zeros(3), HUB]),
    name=st.sampled_from(POLARS),
)
def test_lanes_equal_the_scalar_kernels_on_random_batches(n_p, n_t, seed, hub, name):
    """Any batch shape (remainder lanes included), speeds from windmilling to overspeed,
    flap angles and pitch beyond +-180 deg (the fold's wrap)."""
    rng = np.random.default_rng(seed)
    x = {
        "omega": rng.uniform(-50.0, 400.0, n_p),
        "v_i": rng.uniform(-3.0, 6.0, n_p),
        "beta": rng.uniform(-1.5, 1.5, (n_p, n_t)),
        "beta_dot": rng.uniform(-300.0, 300.0, (n_p, n_t)),
        "phi": rng.uniform(-4.0, 4.0, (n_p, n_t)),
    }
    _compare(x, name, hub)


@pytest.mark.parametrize("name", ["dickinson_odd", "table_re"])
@pytest.mark.parametrize(
    ("field", "value", "flagged"),
    [("omega", math.nan, True), ("omega", math.inf, True), ("v_i", -math.inf, True),
     ("phi", 1e4, True), ("phi", math.nan, True),
     ("beta", 1e5, False), ("beta_dot", 1e308, False)],
)  # fmt: skip
def test_points_outside_the_branch_free_range_take_the_scalar_kernel(name, field, value, flagged):
    """One point of three out of range: the flag sends it to the scalar kernel, whose result
    (NaN where NaN) it then carries; its neighbours stay on the lanes. beta enters through
    libm's cos and sin, and a huge beta_dot overflows only the forces (the same infinity on
    either path): neither is out of range."""
    x = {k: v[:3].copy() for k, v in ref.inputs().items()}
    if x[field].ndim == 1:
        x[field][1] = value
    else:
        x[field][1, 2] = value
    _compare(x, name)
    base = _base(x)
    _, params, *cols = _polar(name)
    table = None if name != "table_re" else (params[1:].copy(), *cols, NU)
    *_, in_range = sums_lanes(*base[:7], float(base[7]), *base[8:], True, table)
    assert in_range.tolist() == [True, not flagged, True]


SPECIAL = [0.0, -0.0, 5e-324, -5e-324, 1e-300, math.pi, -math.pi / 2, 0.25, 99999.0]


@settings(max_examples=300, deadline=None)
@given(
    y=st.one_of(st.floats(-1e6, 1e6), st.sampled_from(SPECIAL)),
    x=st.one_of(st.floats(-1e6, 1e6), st.sampled_from(SPECIAL)),
)
def test_branch_free_trig_equals_the_scalar_trig_bit_for_bit(y, x):
    assert _same(np.array(atan2_lanes(y, x)), np.array(atan2_scalar(y, x)))
    if abs(x) < 1e5:
        assert _same(np.array(sincos_lanes(x)), np.array(sincos_scalar(x)))


@settings(max_examples=300, deadline=None)
@given(alpha=st.floats(-math.pi + 1e-12, math.pi - 1e-12), odd=st.booleans())
def test_branch_free_dickinson_equals_the_scalar_polar_in_range(alpha, odd):
    cl, cd, ok = dickinson_lanes(alpha, odd)
    assert ok
    assert _same(np.array([cl, cd]), np.array(dickinson_scalar(alpha, odd)))
    *values, ok_t = dickinson_tangent_lanes(alpha, odd)
    assert ok_t
    assert _same(np.array(values), np.array(dickinson_tangent_scalar(alpha, odd)))


@pytest.mark.parametrize("alpha", [4.0, -4.0, 1e6, math.nan, math.inf])
def test_branch_free_dickinson_flags_what_it_cannot_fold(alpha):
    """Beyond (-180, 180] deg of the odd extension, or arguments past the sine's range."""
    assert not dickinson_lanes(alpha, True)[2]
    assert not dickinson_tangent_lanes(alpha, True)[4]


def test_branch_free_table_equals_the_scalar_table_on_its_nodes_and_beyond():
    """Every alpha node and every Re node (where the cell search must land exactly), cell
    midpoints, and both sides of both ends: values and slopes bit for bit."""
    _, params, t_alpha, t_cl, t_cd = _table_re()
    re_table = params[1:].copy()
    re_nodes = np.exp(re_table[2:])
    alphas = np.r_[t_alpha[:-1], 0.5 * (t_alpha[1:] + t_alpha[:-1]), -math.pi]
    res = np.r_[re_nodes, np.sqrt(re_nodes[1:] * re_nodes[:-1]), 10.0, 1e7, 0.0]
    cols = (re_table, t_alpha, t_cl, t_cd)
    for a in alphas:
        for re in res:
            cl, cd, ok = tabulated_re_lanes(a, re, *cols)
            assert ok
            assert _same(np.array([cl, cd]), np.array(tabulated_re_scalar(a, re, *cols)))
            *values, ok_t = tabulated_re_tangent_lanes(a, re, *cols)
            assert ok_t
            want = np.array(tabulated_re_tangent_scalar(a, re, *cols))
            assert _same(np.array(values), want)
    assert not tabulated_re_lanes(math.pi, 1e4, *cols)[2]  # the wrap: the scalar path's
    assert not tabulated_re_lanes(0.1, math.nan, *cols)[2]


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86-64 assembly")
def test_the_inner_loop_is_vectorised():
    """Packed-double division (divpd: SSE2, on every x86-64) appears only where LLVM
    vectorised the element loop's divisions (atan2's and the inflow direction's): the scalar
    kernel's compiled code has none (measured)."""
    fresh = numba.njit(error_model="numpy")(sums_lanes.py_func)  # cached code has no assembly
    base = _base(ref.inputs())
    fresh(*base[:7], float(base[7]), *base[8:], True, None)
    asm = "\n".join(fresh.inspect_asm().values())
    assert "divpd" in asm
