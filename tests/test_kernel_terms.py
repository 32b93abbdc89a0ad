"""The cycle kernel with the issue-13 terms (hfwr.physics.aero.kernel).

- The 1-D polars equal the kernel before issue 13 to rounding (tests/data/kernel_reference.json,
  written by tests/data/make_kernel_reference.py from commit a6b5d71; bit for bit until issue
  16's polynomial atan2, sin and cos).
- cycle_sums with every option off is span_sums; asking for the Reynolds range or the extra
  histories changes no sum.
- The Reynolds range, the unsteady forces and the hinge moment against hand computations.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from hfwr.config import default_config
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.hinge_moment import COP_QUARTER_CHORD, hinge_moment
from hfwr.physics.aero.kernel import EXTRA_HISTORY_FIELDS, HISTORY_FIELDS, cycle_sums, span_sums
from hfwr.physics.aero.reynolds_table import PolarTableRe
from hfwr.physics.aero.unsteady import rotational_coefficient
from hfwr.physics.kinematics import cycle_motion, stroke_phases

DATA = Path(__file__).parent / "data"
sys.path.insert(0, str(DATA))
import make_kernel_reference as ref  # noqa: E402

NU = 1.4607e-5
HUB = np.array([0.4, -0.2, 0.3])
PSI = math.radians(30.0)


def _from_hex(values: list[str], shape: tuple[int, ...]) -> np.ndarray:
    return np.array([float.fromhex(v) for v in values]).reshape(shape)


@pytest.fixture(scope="module")
def reference() -> tuple[dict[str, np.ndarray], dict[str, list[np.ndarray]]]:
    doc = json.loads((DATA / "kernel_reference.json").read_text())
    shape = tuple(doc["shape"])
    inputs = {
        k: _from_hex(v, shape if k in ("beta", "beta_dot", "phi") else (shape[0],))
        for k, v in doc["inputs"].items()
    }
    sums = {name: [_from_hex(a, shape) for a in arrays] for name, arrays in doc["sums"].items()}
    return inputs, sums


ONE_D = ["dickinson_odd", "dickinson_raw", "sinusoidal", "linear", "table"]


@pytest.mark.parametrize("name", ONE_D)
def test_one_d_polars_equal_the_kernel_before_issue_13_to_rounding(reference, name):
    """Bit for bit until issue 16 replaced libm's atan2 (Eq 1) and the Dickinson sin/cos by
    the polynomials of hfwr.physics.trig (within 3 and 2 ulp of libm): the sums now differ from
    the stored ones by at most 2.8e-16 of each array's largest value (measured, every polar), so
    1e-15 of it holds them to rounding."""
    inputs, sums = reference
    # the inputs are the stored ones: the kinematics did not move either
    assert all(np.array_equal(inputs[k], v) for k, v in ref.inputs().items())
    got = ref.run(ref.polars()[name], inputs)
    for g, want in zip(got, sums[name], strict=True):
        np.testing.assert_allclose(g, want, rtol=0.0, atol=1e-15 * np.abs(want).max())


def _base(inputs: dict[str, np.ndarray]) -> tuple:
    blade = discretise(default_config().geometry)
    return (
        blade.r, blade.chord, blade.dr, blade.hinge_offset, float(blade.n_wings), 1.225, HUB,
        PSI, inputs["omega"], inputs["v_i"], inputs["beta"], inputs["beta_dot"], inputs["phi"],
    )  # fmt: skip


@pytest.mark.parametrize("name", ["dickinson_odd", "sinusoidal", "table"])
def test_cycle_sums_with_options_off_or_outputs_only_is_span_sums(reference, name):
    inputs, _ = reference
    base = _base(inputs)
    args = ref.polars()[name].kernel_args()
    want = span_sums(*base, *args, False, np.empty((1, 1, 1, 1)))
    for opts in ({}, {"reynolds_range": True, "extra_history": True}):
        got = cycle_sums(*base, args, nu=NU, **opts)
        for g, w in zip(got[:3], want, strict=True):
            assert np.array_equal(g, w)


def test_histories_are_filled_as_before(reference):
    inputs, _ = reference
    base = _base(inputs)
    args = ref.polars()["dickinson_odd"].kernel_args()
    n_e = base[0].size
    shape = (len(HISTORY_FIELDS), *inputs["beta"].shape[:1], n_e, inputs["beta"].shape[1])
    h1, h2 = np.empty(shape), np.empty(shape)
    span_sums(*base, *args, True, h1)
    cycle_sums(*base, args, nu=NU, hist=h2, extra_history=True)
    assert np.array_equal(h1, h2)


def test_reynolds_range_is_the_extreme_element_speed_times_chord_over_nu():
    """Hover, no flapping, no inflow: |W| = Omega (e + r cos beta), so Re runs from the root
    element to the tip element (hand formula)."""
    blade = discretise(default_config().geometry)
    omega, beta = np.array([120.0, 0.0]), np.full((2, 4), 0.2)
    zero = np.zeros((2, 4))
    base = (blade.r, blade.chord, blade.dr, blade.hinge_offset, 2.0, 1.225, np.zeros(3), 0.0,
            omega, np.zeros(2), beta, zero, zero + 0.1)  # fmt: skip
    args = ref.polars()["sinusoidal"].kernel_args()
    out = cycle_sums(*base, args, nu=NU, reynolds_range=True, extra_history=True)
    radius = blade.hinge_offset + blade.r * math.cos(0.2)
    want = 120.0 * radius * blade.chord / NU
    assert out.re_range is not None and out.extra is not None
    assert out.re_range[0] == pytest.approx([want.min(), want.max()], rel=1e-13)
    assert out.re_range[1].tolist() == [0.0, 0.0]  # still air
    assert out.extra[0][0, :, 2] == pytest.approx(want, rel=1e-13)


def _sinusoidal_stroke(n: int = 200, omega: float = 0.0, v_i: float = 1.0):
    """A sinusoidal flapping stroke (mu = 0.5, periodic reading) at constant pitch."""
    cfg = default_config().with_updates({"pitch.phi_min_deg": 17.0, "pitch.phi_max_deg": 17.0})
    f, mu = np.array([12.0]), np.array([0.5])
    s, w = stroke_phases(mu, n)
    mo = cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    assert np.ptp(mo.phi) == 0.0
    blade = discretise(cfg.geometry)
    base = (blade.r, blade.chord, blade.dr, blade.hinge_offset, 2.0, 1.225, np.zeros(3), 0.0,
            np.array([omega]), np.array([v_i]), mo.beta, mo.beta_dot, mo.phi)  # fmt: skip
    rates = np.stack([mo.beta_ddot, np.zeros_like(s), np.zeros_like(s)])
    return base, rates, w, mo


@pytest.mark.parametrize("omega", [0.0, 80.0])
def test_added_mass_force_has_zero_cycle_mean_for_a_sinusoidal_stroke_at_constant_pitch(omega):
    base, rates, w, _ = _sinusoidal_stroke(omega=omega)
    args = ref.polars()["sinusoidal"].kernel_args()
    out = cycle_sums(*base, args, nu=NU, rates=rates, added_mass=True, extra_history=True)
    assert out.extra is not None
    f_am = out.extra[EXTRA_HISTORY_FIELDS.index("f_am")][0]  # (elements, samples)
    peak = np.abs(f_am).max()
    assert peak > 1e-3  # the term is there and sizeable
    assert np.abs(np.sum(w[0] * f_am, axis=-1)).max() < 1e-12 * peak * f_am.shape[0]


def test_added_mass_returns_the_energy_it_takes_in_still_air():
    """Pure flapping in still air: F_am ~ -r beta_ddot, so its flap power ~ r^2 beta_ddot
    beta_dot is a time derivative and averages to zero (with inflow or rotation it need not:
    the blade-frame derivative leaves out the frame's rotation, see hfwr.physics.aero.unsteady)."""
    base, rates, w, _ = _sinusoidal_stroke(omega=0.0, v_i=0.0)
    args = ref.polars()["sinusoidal"].kernel_args()
    out = cycle_sums(*base, args, nu=NU, rates=rates, added_mass=True)
    plain = cycle_sums(*base, args, nu=NU)
    flap_am = out.flap_power - plain.flap_power
    assert np.abs(flap_am).max() > 1e-3
    assert abs(np.sum(w * flap_am)) < 1e-12 * np.abs(flap_am).max()


def test_added_mass_is_zero_without_acceleration():
    """Steady rotation, static wing: nothing accelerates, the term adds exactly nothing."""
    base, rates, _, _ = _sinusoidal_stroke(omega=100.0)
    static = (*base[:10], np.full_like(base[10], 0.2), np.zeros_like(base[11]), base[12])
    args = ref.polars()["sinusoidal"].kernel_args()
    plain = cycle_sums(*static, args, nu=NU)
    am = cycle_sums(*static, args, nu=NU, rates=np.zeros_like(rates), added_mass=True)
    for a, b in zip(plain[:3], am[:3], strict=True):
        assert np.array_equal(a, b)


def test_rotational_force_vanishes_at_zero_pitch_rate_and_flips_with_it():
    base, rates, _, _ = _sinusoidal_stroke(omega=100.0)
    args = ref.polars()["sinusoidal"].kernel_args()
    plain = cycle_sums(*base, args, nu=NU)
    rot0 = cycle_sums(*base, args, nu=NU, rates=rates, rotational=True, extra_history=True)
    assert np.array_equal(plain.thrust, rot0.thrust)
    assert rot0.extra is not None and np.all(rot0.extra[1] == 0.0)
    up, down = rates.copy(), rates.copy()
    up[1], down[1] = 40.0, -40.0
    r_up = cycle_sums(*base, args, nu=NU, rates=up, rotational=True, extra_history=True)
    r_dn = cycle_sums(*base, args, nu=NU, rates=down, rotational=True, extra_history=True)
    assert r_up.extra is not None and r_dn.extra is not None
    assert np.array_equal(r_up.extra[1], -r_dn.extra[1])
    assert np.all(r_up.extra[1] > 0.0)  # nose-up rotation pushes towards the upper surface
    # hand value for one element: C_rot rho |W| phi_dot c^2 dr
    hist = np.empty((len(HISTORY_FIELDS), 1, base[0].size, base[10].shape[1]))
    cycle_sums(*base, args, nu=NU, hist=hist)
    w_abs = math.hypot(hist[0, 0, 5, 7], hist[1, 0, 5, 7])
    want = rotational_coefficient(0.25) * 1.225 * w_abs * 40.0 * base[1][5] ** 2 * base[2][5]
    assert r_up.extra[1][0, 5, 7] == pytest.approx(want, rel=1e-13)
    # and it lifts: normal force with the chord nose-up adds to the thrust
    assert np.all(r_up.thrust > plain.thrust)


def test_kernel_hinge_moment_is_the_array_function_of_its_histories():
    base, rates, _, mo = _sinusoidal_stroke(omega=90.0)
    rates[1] = 25.0
    args = ref.polars()["sinusoidal"].kernel_args()
    n_e, n_t = base[0].size, base[10].shape[1]
    hist = np.empty((len(HISTORY_FIELDS), 1, n_e, n_t))
    opts = {"rates": rates, "rotational": True, "pitch_axis_frac": 0.3}
    out = cycle_sums(*base, args, nu=NU, hist=hist, cop_code=COP_QUARTER_CHORD,
                     extra_history=True, **opts)  # fmt: skip
    assert out.extra is not None
    chord, dr = base[1][:, None], base[2][:, None]
    q_area = 0.5 * 1.225 * (hist[0, 0] ** 2 + hist[1, 0] ** 2) * chord * dr
    ph = mo.phi[0]
    f_n = q_area * (hist[7, 0] * np.sin(ph) + hist[6, 0] * np.cos(ph))
    want = hinge_moment(f_n, hist[3, 0], chord, 0.3, f_rot=out.extra[1, 0], model="quarter_chord")
    assert out.extra[3, 0] == pytest.approx(want, rel=1e-12, abs=1e-18)


def test_re_table_polar_runs_through_span_sums_at_the_element_reynolds_number():
    """An (alpha, Re) table whose C_L is ln(Re) alone: the thrust then follows from the element
    speeds by hand (no flapping, beta = 0, no inflow: beta* = 0, C_z = C_L)."""
    re_nodes = np.geomspace(1e3, 1e6, 7)
    alpha = np.radians(np.linspace(-180, 180, 9))
    cl = np.log(re_nodes)[:, None] * np.ones(alpha.size) / 10.0
    table = PolarTableRe(alpha=alpha, re=re_nodes, cl=cl, cd=np.zeros_like(cl))
    blade = discretise(default_config().geometry)
    zero = np.zeros((1, 2))
    omega = 150.0
    base = (blade.r, blade.chord, blade.dr, blade.hinge_offset, 2.0, 1.225, np.zeros(3), 0.0,
            np.array([omega]), np.zeros(1), zero, zero, zero)  # fmt: skip
    thrust = span_sums(*base, 5, *table.kernel_arrays(NU), False, np.empty((1, 1, 1, 1)))[0]
    speed = omega * (blade.hinge_offset + blade.r)
    re = speed * blade.chord / NU
    want = 2.0 * np.sum(0.5 * 1.225 * speed**2 * blade.chord * blade.dr * np.log(re) / 10.0)
    assert thrust[0] == pytest.approx([want, want], rel=1e-12)


def test_rotational_force_at_a_quarter_chord_axis_leaves_the_hinge_moment_alone():
    """The rotational force acts at the quarter chord: about a quarter-chord axis it adds no
    moment, and (without the added-mass switch) no added pitch inertia either."""
    base, rates, _, _ = _sinusoidal_stroke(omega=90.0)
    rates[1], rates[2] = 30.0, 5e4
    args = ref.polars()["sinusoidal"].kernel_args()
    plain = cycle_sums(*base, args, nu=NU, extra_history=True)
    rot = cycle_sums(*base, args, nu=NU, rates=rates, rotational=True, extra_history=True)
    am = cycle_sums(*base, args, nu=NU, rates=rates, added_mass=True, extra_history=True)
    assert plain.extra is not None and rot.extra is not None and am.extra is not None
    assert np.array_equal(plain.extra[3], rot.extra[3])
    assert not np.allclose(plain.extra[3], am.extra[3])


def test_one_compiled_kernel_serves_the_1d_polars_and_the_reynolds_tables():
    """Every polar passes the kernels the same argument types (the placeholder table column
    read-only like a table's, ``re_table`` always an array): a process that evaluates the 1-D
    polars and an (alpha, Re) table compiles one specialisation of each kernel, not one per
    kind (the first run of hfwr reproduce compiled four of _kernel and three of
    _tangent_kernel before)."""
    from hfwr.physics.aero import kernel as K
    from hfwr.physics.aero.reynolds_table import CODE_TABLE_RE

    base, _, _, _ = _sinusoidal_stroke(n=16, omega=90.0)
    alpha = np.radians(np.linspace(-180, 180, 9))
    re_nodes = np.geomspace(1e3, 1e6, 4)
    table = PolarTableRe(alpha=alpha, re=re_nodes, cl=np.ones((4, 9)), cd=np.ones((4, 9)))
    args = [p.kernel_args() for p in ref.polars().values()]
    args.append((CODE_TABLE_RE, *table.kernel_arrays(NU)))
    before = (len(K._kernel.signatures), len(K._tangent_kernel.signatures))
    sums = [cycle_sums(*base, a, nu=NU).thrust for a in args]
    f = np.array([12.0])
    tangents = [K.cycle_tangents(*base[:10], f, *base[10:], a, nu=NU).d_thrust for a in args]
    assert all(np.isfinite(s).all() for s in sums + tangents)
    assert len(K._kernel.signatures) - before[0] <= 1
    assert len(K._tangent_kernel.signatures) - before[1] <= 1
