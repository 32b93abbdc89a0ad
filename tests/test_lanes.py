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
from hfwr.physics.aero.tangents import dickinson_tangent_lanes, dickinson_tangent_scalar
from hfwr.physics.trig import atan2_lanes, atan2_scalar, sincos_lanes, sincos_scalar

DATA = Path(__file__).parent / "data"
sys.path.insert(0, str(DATA))
import make_kernel_reference as ref  # noqa: E402

NU = 1.4607e-5
HUB = np.array([0.4, -0.2, 0.3])
PSI = math.radians(30.0)
POLARS = ["dickinson_odd", "dickinson_raw"]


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


def _compare(x: dict[str, np.ndarray], name: str, hub: np.ndarray = HUB) -> None:
    """lanes=True against lanes=False: sums and tangents; with histories asked for, the
    scalar kernel serves both (the lanes serve only the plain evaluations)."""
    base = _base(x, hub)
    args = ref.polars()[name].kernel_args()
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
    odd=st.booleans(),
)
def test_lanes_equal_the_scalar_kernels_on_random_batches(n_p, n_t, seed, hub, odd):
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
    _compare(x, "dickinson_odd" if odd else "dickinson_raw", hub)


@pytest.mark.parametrize(
    ("field", "value", "flagged"),
    [("omega", math.nan, True), ("omega", math.inf, True), ("v_i", -math.inf, True),
     ("phi", 1e4, True), ("phi", math.nan, True),
     ("beta", 1e5, False), ("beta_dot", 1e308, False)],
)  # fmt: skip
def test_points_outside_the_branch_free_range_take_the_scalar_kernel(field, value, flagged):
    """One point of three out of range: the flag sends it to the scalar kernel, whose result
    (NaN where NaN) it then carries; its neighbours stay on the lanes. beta enters through
    libm's cos and sin, and a huge beta_dot overflows only the forces (the same infinity on
    either path): neither is out of range."""
    x = {k: v[:3].copy() for k, v in ref.inputs().items()}
    if x[field].ndim == 1:
        x[field][1] = value
    else:
        x[field][1, 2] = value
    _compare(x, "dickinson_odd")
    base = _base(x)
    *_, in_range = sums_lanes(*base[:7], float(base[7]), *base[8:], True)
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


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86-64 assembly")
def test_the_inner_loop_is_vectorised():
    """Packed-double division (divpd: SSE2, on every x86-64) appears only where LLVM
    vectorised the element loop's divisions (atan2's and the inflow direction's): the scalar
    kernel's compiled code has none (measured)."""
    fresh = numba.njit(error_model="numpy")(sums_lanes.py_func)  # cached code has no assembly
    base = _base(ref.inputs())
    fresh(*base[:7], float(base[7]), *base[8:], True)
    asm = "\n".join(fresh.inspect_asm().values())
    assert "divpd" in asm
