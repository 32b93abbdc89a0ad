"""Rotational and added-mass forces, pitch rates and the hinge moment (issue 13), against closed
forms: Sane & Dickinson (2002), Theodorsen (1935), finite differences of Eqs 5-10."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import default_config
from hfwr.errors import ConfigError
from hfwr.physics.aero.blade_element import velocity_scalar
from hfwr.physics.aero.hinge_moment import (
    COP_DICKINSON,
    centre_of_pressure,
    centre_of_pressure_scalar,
    element_hinge_moment_scalar,
    hinge_moment,
    moment_about_axis_scalar,
)
from hfwr.physics.aero.pitch_rates import pitch_rate, pitch_rates
from hfwr.physics.aero.unsteady import (
    added_mass_force,
    added_mass_force_scalar,
    inflow_rate_scalar,
    midchord_normal_acceleration_scalar,
    normal_force_components_scalar,
    rotational_coefficient,
    rotational_force,
)
from hfwr.physics.kinematics import pitch_angle

RHO = 1.225
D = math.radians


# --------------------------------------------------------------------------- rotational force


def test_rotational_coefficient_is_sane_dickinson():
    assert rotational_coefficient(0.25) == pytest.approx(math.pi / 2, abs=1e-15)
    assert rotational_coefficient(0.75) == 0.0  # axis at 3/4 chord: no rotational circulation
    assert rotational_coefficient(1.0) == pytest.approx(-math.pi / 4, abs=1e-15)


def test_rotational_force_is_zero_at_zero_rate_and_odd_in_it():
    w, c, dr = 12.0, 0.055, 0.0125
    f = rotational_force(w, np.array([-30.0, 0.0, 30.0]), c, dr, RHO, 0.25)
    assert f[1] == 0.0
    assert f[0] == -f[2]
    assert f[2] == pytest.approx(math.pi * 0.5 * RHO * w * 30.0 * c * c * dr, rel=1e-14)


def test_normal_force_components_turn_with_the_pitch():
    fz, fx = normal_force_components_scalar(2.0, math.cos(D(30)), math.sin(D(30)))
    assert (fz, fx) == pytest.approx((2.0 * math.cos(D(30)), 2.0 * math.sin(D(30))), abs=1e-15)


# --------------------------------------------------------------------------- added mass


def _theodorsen_lift(h_ddot: float, u: float, a_dot: float, a_ddot: float, x0: float, c: float):
    """Theodorsen's non-circulatory lift per unit span, pi rho b^2 (h_ddot + U alpha_dot -
    b a alpha_ddot), h positive down, pitch axis at a = 2 x0 - 1 semichords from mid-chord."""
    b, a = c / 2.0, 2.0 * x0 - 1.0
    return math.pi * RHO * b * b * (h_ddot + u * a_dot - b * a * a_ddot)


@pytest.mark.parametrize(
    ("h_ddot", "a_dot", "a_ddot", "x0"),
    [
        (3.0, 0.0, 0.0, 0.25),
        (0.0, 20.0, 0.0, 0.25),
        (0.0, 0.0, 900.0, 0.25),
        (1.5, -8.0, 400.0, 0.1),
    ],
)
def test_added_mass_is_theodorsens_noncirculatory_lift_at_small_pitch(h_ddot, a_dot, a_ddot, x0):
    """A plate at phi = 0 in a uniform stream U (air along -x_bl): plunging down with h_ddot
    (the air accelerates upwards relative to it, W_z_dot = +h_ddot) and pitching."""
    c, u = 0.055, 10.0
    a_n = midchord_normal_acceleration_scalar(
        -u, 0.0, 0.0, h_ddot, 1.0, 0.0, a_dot, a_ddot, (0.5 - x0) * c
    )
    got = added_mass_force_scalar(a_n, c, 1.0, RHO)
    assert got == pytest.approx(_theodorsen_lift(h_ddot, u, a_dot, a_ddot, x0, c), rel=1e-13)


def test_added_mass_is_zero_without_acceleration():
    f = added_mass_force(-8.0, -1.0, 0.0, 0.0, D(20), 0.0, 0.0, 0.055, 0.01, RHO, 0.25)
    assert float(f) == 0.0


def test_inflow_rate_is_the_time_derivative_of_the_inflow_velocity():
    """W along a flapping motion beta(t) = 0.3 + 0.2 sin(40 t): central differences."""
    r, e, om, vi = 0.11, 0.03, 90.0, 1.3
    vx, vy, vz, psi = 0.4, -0.3, 0.2, 0.7

    def w_at(t: float) -> tuple[float, float]:
        b, b_dot = 0.3 + 0.2 * math.sin(40 * t), 8.0 * math.cos(40 * t)
        w = velocity_scalar(r, e, om, math.cos(b), math.sin(b), b_dot, vi, vx, vy, vz,
                            math.sin(psi), math.cos(psi))  # fmt: skip
        return w[0], w[2]

    t, h = 0.013, 1e-6
    b, b_dot, b_ddot = 0.3 + 0.2 * math.sin(40 * t), 8.0 * math.cos(40 * t), -320 * math.sin(40 * t)
    got = inflow_rate_scalar(r, om, math.cos(b), math.sin(b), b_dot, b_ddot, vi, vx, vy, vz,
                             math.sin(psi), math.cos(psi))  # fmt: skip
    fd = [(a - b_) / (2 * h) for a, b_ in zip(w_at(t + h), w_at(t - h), strict=True)]
    assert got == pytest.approx(fd, rel=1e-7, abs=1e-7)


# --------------------------------------------------------------------------- pitch rates


@settings(max_examples=60, deadline=None)
@given(
    mu=st.floats(0.15, 0.85),
    k=st.floats(0.0, 0.95),
    s=st.floats(0.0, 0.999),
    periodic=st.booleans(),
)
def test_pitch_rate_is_the_derivative_of_eqs_5_to_10(mu, k, s, periodic):
    f, lo, hi = 13.0, D(10), D(25)
    d_up, d_down = (1 - k) * mu, (1 - k) * (1 - mu)
    edges = [0.5 * d_up, mu - 0.5 * d_up, mu, mu + 0.5 * d_down, 1 - 0.5 * d_down, 1.0]
    h1, h2 = 1e-7, 1e-5
    if any(abs(s - x) < 10 * h2 for x in [0.0, *edges]):
        return  # a piece boundary: the rate is one-sided there
    d1, d2 = pitch_rate(s, f, mu, k, lo, hi, periodic=periodic)

    def phi(x: float) -> float:
        return float(pitch_angle(x, mu, k, lo, hi, periodic=periodic))

    fd1 = f * (phi(s + h1) - phi(s - h1)) / (2 * h1)
    fd2 = f * f * (phi(s + h2) - 2 * phi(s) + phi(s - h2)) / (h2 * h2)
    w = math.pi / min(d_up, d_down)
    peak1, peak2 = f * 0.5 * (hi - lo) * w, f * f * 0.5 * (hi - lo) * w * w  # closed-form peaks
    assert float(d1) == pytest.approx(fd1, abs=1e-6 * peak1)
    assert float(d2) == pytest.approx(fd2, abs=1e-4 * peak2)


def test_pitch_rate_shape_peaks_and_stops():
    f, mu, k, lo, hi = 15.0, 0.5, 0.9, D(10), D(25)
    d_up = (1 - k) * mu
    peak = f * 0.5 * (hi - lo) * math.pi / d_up
    d1, d2 = pitch_rate(np.array([0.0, 0.2, 0.5 - 1e-12, 0.5]), f, mu, k, lo, hi)
    assert d1[0] == pytest.approx(peak, rel=1e-12)  # rising onto phi_max at s = 0
    assert peak == pytest.approx(123.37, abs=0.01)
    assert d1[1] == 0.0 and d2[1] == 0.0  # on the stop
    assert d1[2] == pytest.approx(-peak, rel=1e-9)  # leaving phi_max towards mid at s = mu
    assert d1[3] == pytest.approx(-peak, rel=1e-12)  # and on down towards phi_min


def test_pitch_rate_of_a_static_wing_or_an_instant_flip_is_zero():
    assert pitch_rate(0.1, 0.0, 0.5, 0.9, 0.1, 0.4) == (0.0, 0.0)
    d1, d2 = pitch_rate(np.linspace(0, 0.999, 50), 10.0, 0.5, 1.0, 0.1, 0.4)
    assert np.all(d1 == 0.0) and np.all(d2 == 0.0)


def test_pitch_rates_grid_matches_the_array_function():
    cfg = default_config()
    f, mu = np.array([0.0, 9.0, 15.0]), np.array([0.5, 0.3, 0.6])
    s = np.stack([np.linspace(0.01, 0.99, 20)] * 3)
    g1, g2 = pitch_rates(cfg.pitch, f, mu, s)
    a1, a2 = pitch_rate(s, f[:, None], mu[:, None], cfg.pitch.k, cfg.pitch.phi_min,
                        cfg.pitch.phi_max)  # fmt: skip
    assert np.array_equal(g1, a1) and np.array_equal(g2, a2)
    assert np.all(g1[0] == 0.0)


# --------------------------------------------------------------------------- hinge moment


def test_flat_plate_at_90_deg_with_centre_of_pressure_at_mid_chord_has_no_moment_about_it():
    """At 90 deg a flat plate is symmetric fore and aft: its whole force is normal (the
    post-stall model's C_L = 0, C_D = C_N,90), x_cp = 0.5, and the moment about mid-chord
    vanishes. The same force about a quarter-chord axis pitches the nose down by F c / 4; the
    Dickinson fit puts x_cp(90 deg) at 0.46, a small nose-up moment about mid-chord."""
    from hfwr.physics.aero.post_stall import flat_plate

    cl, cd = flat_plate(D(90), 3e4)
    assert float(cl) == pytest.approx(0.0, abs=1e-15)
    q_area, c = 0.5 * RHO * 10.0**2 * 0.055 * 0.01, 0.055
    f_n = q_area * float(cd)  # drag along the flow = normal force at 90 deg
    assert moment_about_axis_scalar(f_n, 0.5, 0.5, c) == 0.0
    assert moment_about_axis_scalar(f_n, 0.5, 0.25, c) == pytest.approx(-0.25 * f_n * c)
    m = float(hinge_moment(f_n, D(90), c, 0.5))
    assert m == pytest.approx(f_n * (0.5 - 0.46) * c, rel=1e-13)


def test_dickinson_centre_of_pressure_fit_and_its_mirror():
    a = np.radians([0.0, 45.0, 90.0, 135.0, 180.0, -45.0])
    x = centre_of_pressure(a)
    want = [0.05, 0.82 * 0.25 + 0.05, 0.46, 1 - (0.82 * 0.25 + 0.05), 0.95, 0.82 * 0.25 + 0.05]
    assert x == pytest.approx(want, abs=1e-15)
    assert centre_of_pressure(a, "quarter_chord").tolist() == [0.25, 0.25, 0.25, 0.75, 0.75, 0.25]
    with pytest.raises(ConfigError, match="centre_of_pressure"):
        centre_of_pressure(0.1, "half")


def test_hinge_moment_sign_convention_lift_aft_of_the_axis_pitches_nose_down():
    m = hinge_moment(1.0, D(60), 0.055, 0.25)  # Dickinson x_cp(60 deg) = 0.323 > 0.25
    assert float(m) == pytest.approx((0.25 - (0.82 / 3 + 0.05)) * 0.055, rel=1e-14)
    assert float(m) < 0.0


def test_hinge_moment_terms_and_added_inertia_closed_form():
    c, dr, x0 = 0.05, 0.01, 0.25
    # rotational force at the quarter chord: no moment about a quarter-chord axis
    assert element_hinge_moment_scalar(0.0, 3.0, 0.0, 0.0, 0.0, D(10), x0, c, dr, RHO, 0) == 0.0
    # added mass at mid-chord, its coupling at 3/4 chord
    m = element_hinge_moment_scalar(0.0, 0.0, 2.0, 1.0, 0.0, D(10), x0, c, dr, RHO, 0)
    assert m == pytest.approx(2.0 * (x0 - 0.5) * c + 1.0 * (x0 - 0.75) * c, rel=1e-14)
    # added pitch inertia about mid-chord: Theodorsen's pi rho b^4 / 8, b = c / 2
    m = element_hinge_moment_scalar(0.0, 0.0, 0.0, 0.0, 500.0, D(10), 0.5, c, dr, RHO, 0)
    assert m == pytest.approx(-math.pi * RHO * (c / 2) ** 4 / 8 * 500.0 * dr, rel=1e-14)


def test_trailing_edge_first_mirrors_the_points_of_action():
    c = 0.05
    x_cp = centre_of_pressure_scalar(D(170), COP_DICKINSON)
    assert x_cp == pytest.approx(1 - (0.82 * 10 / 180 + 0.05), abs=1e-15)
    m = element_hinge_moment_scalar(0.0, 1.0, 0.0, 0.0, 0.0, D(170), 0.25, c, 0.01, RHO, 0)
    assert m == pytest.approx((0.25 - 0.75) * c, rel=1e-14)  # rotational force at 3/4 now
