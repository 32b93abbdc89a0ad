"""Tests of hfwr.physics.kinematics (paper Eqs 3-12): expected values computed here by hand.

The functions take the cycle phase s = t f in [0, 1); t = 0 is the upstroke start (beta minimum).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import default_config
from hfwr.physics.kinematics import (
    WingMotion,
    flap_angle,
    flap_rate,
    pitch_angle,
    stroke_phases,
)
from hfwr.readings import wing_motion

D = math.radians
B0 = D(27.5)  # printed beta_INIT
BA = D(17.5)  # printed beta_AMP
PHI_MIN = D(10.0)
PHI_MAX = D(25.0)
MID = 0.5 * (PHI_MAX + PHI_MIN)
HALF = 0.5 * (PHI_MAX - PHI_MIN)
CFG = default_config()

mus = st.floats(0.05, 0.95, allow_nan=False)
ks = st.floats(0.0, 0.99, allow_nan=False)
freqs = st.floats(0.5, 30.0, allow_nan=False)


def left(x: float) -> float:
    """The float just below x (the left limit)."""
    return float(np.nextafter(x, -np.inf))


def val(x: object) -> float:
    arr = np.asarray(x)
    assert arr.shape == ()
    return float(arr)


# =========================================================================== flap, periodic


@settings(max_examples=80, deadline=None)
@given(mu=mus)
def test_flap_periodic_is_periodic_and_continuous(mu: float) -> None:
    at0 = val(flap_angle(0.0, mu, B0, BA))
    at1 = val(flap_angle(left(1.0), mu, B0, BA))
    assert abs(at0 - at1) < 1e-9
    before = val(flap_angle(left(mu), mu, B0, BA))
    at_mu = val(flap_angle(mu, mu, B0, BA))
    assert abs(before - at_mu) < 1e-9
    # ends exactly on the stroke limits
    assert at0 == pytest.approx(B0 - BA, abs=1e-15)
    assert at_mu == pytest.approx(B0 + BA, abs=1e-15)


@settings(max_examples=40, deadline=None)
@given(mu=mus)
def test_flap_periodic_spans_exactly_the_stroke(mu: float) -> None:
    s = np.linspace(0.0, 1.0, 20001)[:-1]
    beta = flap_angle(s, mu, B0, BA)
    assert beta.min() >= B0 - BA - 1e-14
    assert beta.max() <= B0 + BA + 1e-14
    assert beta.min() == pytest.approx(B0 - BA, abs=1e-15)  # s = 0
    assert beta.max() == pytest.approx(B0 + BA, abs=1e-7)  # grid point near s = mu
    # hand formula on a few points of each stroke
    for si in (0.2 * mu, 0.5 * mu, 0.9 * mu):
        assert val(flap_angle(si, mu, B0, BA)) == pytest.approx(
            B0 - BA * math.cos(math.pi * si / mu), abs=1e-14
        )
    for frac in (0.1, 0.5, 0.8):
        si = mu + frac * (1.0 - mu)
        assert val(flap_angle(si, mu, B0, BA)) == pytest.approx(
            B0 + BA * math.cos(math.pi * frac), abs=1e-14
        )


@settings(max_examples=80, deadline=None)
@given(mu=mus, f=freqs, u=st.floats(0.1, 0.9), down=st.booleans())
def test_flap_rate_is_time_derivative_of_flap_angle(
    mu: float, f: float, u: float, down: bool
) -> None:
    s = mu + u * (1.0 - mu) if down else u * mu
    h = 1e-6  # in phase; dt = h / f
    fd = (val(flap_angle(s + h, mu, B0, BA)) - val(flap_angle(s - h, mu, B0, BA))) / (2 * h / f)
    rate = val(flap_rate(s, f, mu, BA))
    assert rate == pytest.approx(fd, rel=1e-5)
    # and the hand formula
    if down:
        hand = -math.pi * BA * f / (1 - mu) * math.sin(math.pi * (s - mu) / (1 - mu))
    else:
        hand = math.pi * BA * f / mu * math.sin(math.pi * s / mu)
    assert rate == pytest.approx(hand, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(mu=mus, f=freqs)
def test_flap_rate_integrates_to_full_stroke(mu: float, f: float) -> None:
    x, w = np.polynomial.legendre.leggauss(40)
    # upstroke: t in [0, mu/f]
    t_up = 0.5 * (mu / f) * (x + 1.0)
    up = 0.5 * (mu / f) * np.sum(w * flap_rate(t_up * f, f, mu, BA))
    assert up == pytest.approx(2.0 * BA, rel=1e-10)
    t_dn = mu / f + 0.5 * ((1.0 - mu) / f) * (x + 1.0)
    dn = 0.5 * ((1.0 - mu) / f) * np.sum(w * flap_rate(t_dn * f, f, mu, BA))
    assert dn == pytest.approx(-2.0 * BA, rel=1e-10)


# =========================================================================== flap, paper


@pytest.mark.parametrize(
    ("mu", "s"), [(0.3, 0.1), (0.3, 0.25), (0.3, 0.5), (0.3, 0.9), (0.6, 0.2), (0.6, 0.8)]
)
def test_flap_paper_reading_is_printed_eq4(mu: float, s: float) -> None:
    f = 4.0
    T = 1.0 / f
    t = s * T
    if t < mu * T:
        beta = B0 - BA * f * mu * T * math.cos(math.pi * t / (mu * T))
        rate = math.pi * BA * f * math.sin(math.pi * t / (mu * T))
    else:
        arg = math.pi * (t - mu * T) / ((1 - mu) * T)
        beta = B0 + BA * f * (1 - mu) * T * math.cos(arg)
        rate = -math.pi * BA * f * math.sin(arg)
    assert val(flap_angle(s, mu, B0, BA, periodic=False)) == pytest.approx(beta, abs=1e-14)
    assert val(flap_rate(s, f, mu, BA, periodic=False)) == pytest.approx(rate, rel=1e-12)


def test_flap_paper_reading_hand_point() -> None:
    # mu = 0.3, s = 0.1: beta = beta_INIT - beta_AMP * 0.3 * cos(pi/3) = 27.5 - 17.5*0.15 deg
    got = val(flap_angle(0.1, 0.3, B0, BA, periodic=False))
    assert got == pytest.approx(D(27.5 - 17.5 * 0.15), abs=1e-14)
    assert math.degrees(got) == pytest.approx(24.875, abs=1e-12)


@pytest.mark.parametrize("mu", [0.2, 0.3, 0.45, 0.7])
def test_flap_paper_reading_is_not_periodic(mu: float) -> None:
    before = val(flap_angle(left(mu), mu, B0, BA, periodic=False))
    after = val(flap_angle(mu, mu, B0, BA, periodic=False))
    # up ends at beta_INIT + beta_AMP mu, down starts at beta_INIT + beta_AMP (1 - mu)
    assert before == pytest.approx(B0 + BA * mu, abs=1e-12)
    assert after == pytest.approx(B0 + BA * (1 - mu), abs=1e-14)
    assert after - before == pytest.approx(BA * (1.0 - 2.0 * mu), abs=1e-12)
    # and at the cycle end: beta_INIT - beta_AMP (1 - mu) vs beta(0) = beta_INIT - beta_AMP mu
    end = val(flap_angle(left(1.0), mu, B0, BA, periodic=False))
    start = val(flap_angle(0.0, mu, B0, BA, periodic=False))
    assert start - end == pytest.approx(BA * (1.0 - 2.0 * mu), abs=1e-12)


def test_flap_paper_reading_periodic_at_half() -> None:
    before = val(flap_angle(left(0.5), 0.5, B0, BA, periodic=False))
    after = val(flap_angle(0.5, 0.5, B0, BA, periodic=False))
    assert abs(after - before) < 1e-12


# =========================================================================== pitch, periodic


def max_jump(mu: float, k: float, n: int, periodic: bool = True) -> float:
    s = np.arange(n) / n
    phi = pitch_angle(s, mu, k, PHI_MIN, PHI_MAX, periodic=periodic)
    wrap = np.append(phi, phi[0])  # phi(1) = phi(0)
    return float(np.max(np.abs(np.diff(wrap))))


@settings(max_examples=30, deadline=None)
@given(mu=mus, k=ks)
def test_pitch_periodic_is_continuous(mu: float, k: float) -> None:
    n = 20000
    d_min = (1 - k) * min(mu, 1 - mu)
    slope_max = HALF * math.pi / d_min  # steepest slope of Eqs 5, 7, 8, 10 [rad per phase]
    j1 = max_jump(mu, k, n)
    j2 = max_jump(mu, k, 10 * n)
    assert j1 <= slope_max / n * 1.000001 + 1e-12
    assert j2 <= slope_max / (10 * n) * 1.000001 + 1e-12
    assert j2 < j1 / 5 or j1 < 1e-12


@settings(max_examples=30, deadline=None)
@given(mu=mus, k=ks)
def test_pitch_within_stops_and_dwell_measures(mu: float, k: float) -> None:
    n = 200000
    s = (np.arange(n) + 0.5) / n
    phi = pitch_angle(s, mu, k, PHI_MIN, PHI_MAX)
    assert phi.min() >= PHI_MIN - 1e-15
    assert phi.max() <= PHI_MAX + 1e-15
    on_max = np.abs(phi - PHI_MAX) <= 1e-13
    on_min = np.abs(phi - PHI_MIN) <= 1e-13
    tol = 3.0 / n  # grid resolution, plus the few points where sin rounds to 1
    assert np.mean(on_max) == pytest.approx(k * mu, abs=tol)
    assert np.mean(on_min) == pytest.approx(k * (1 - mu), abs=tol)
    assert np.all(s[on_max] < mu)  # phi_max only in the upstroke
    assert np.all(s[on_min] > mu)  # phi_min only in the downstroke
    # mid pitch at both stroke reversals
    assert val(pitch_angle(0.0, mu, k, PHI_MIN, PHI_MAX)) == pytest.approx(MID, abs=1e-15)
    assert val(pitch_angle(mu, mu, k, PHI_MIN, PHI_MAX)) == pytest.approx(MID, abs=1e-15)


@pytest.mark.parametrize(("mu", "k"), [(0.3, 0.9), (0.5, 0.8), (0.7, 0.5)])
def test_pitch_periodic_hand_values(mu: float, k: float) -> None:
    du, dd = (1 - k) * mu, (1 - k) * (1 - mu)
    pts = {
        0.25 * du: MID + HALF * math.sin(math.pi * 0.25),  # Eq 5
        0.5 * mu: PHI_MAX,  # Eq 6
        mu - 0.25 * du: MID + HALF * math.sin(math.pi * 0.25),  # Eq 7
        mu + 0.25 * dd: MID - HALF * math.sin(math.pi * 0.25),  # Eq 8
        0.5 * (1 + mu): PHI_MIN,  # Eq 9
        1 - 0.25 * dd: MID - HALF * math.sin(math.pi * 0.25),  # Eq 10 with Delta T_down
    }
    for s, expected in pts.items():
        assert val(pitch_angle(s, mu, k, PHI_MIN, PHI_MAX)) == pytest.approx(expected, abs=1e-14)


# =========================================================================== pitch, paper


@pytest.mark.parametrize(("mu", "k"), [(0.3, 0.9), (0.5, 0.9), (0.6, 0.7)])
def test_pitch_paper_reading_jumps_before_cycle_end(mu: float, k: float) -> None:
    dd = (1 - k) * (1 - mu)
    s_j = 1.0 - 0.5 * dd
    before = val(pitch_angle(left(s_j), mu, k, PHI_MIN, PHI_MAX, periodic=False))
    at = val(pitch_angle(s_j, mu, k, PHI_MIN, PHI_MAX, periodic=False))
    assert before == PHI_MIN
    # Eq 10 as printed: sin(pi (T_p - t) / T_down) = sin(pi (1 - k) / 2) at t = T_p - dT_down/2
    expected_at = MID - HALF * math.sin(math.pi * (1 - k) / 2)
    assert at == pytest.approx(expected_at, abs=1e-12)
    jump = HALF * (1.0 - math.sin(math.pi * (1 - k) / 2))
    assert at - before == pytest.approx(jump, abs=1e-12)
    if (mu, k) == (0.3, 0.9):
        assert math.degrees(jump) == pytest.approx(7.5 * (1 - math.sin(0.05 * math.pi)), abs=1e-9)
        assert math.degrees(jump) == pytest.approx(6.3268, abs=1e-4)
    # elsewhere (Eqs 5-9) the paper reading equals the periodic one
    s = np.linspace(0.0, s_j, 5000, endpoint=False)
    np.testing.assert_allclose(
        pitch_angle(s, mu, k, PHI_MIN, PHI_MAX, periodic=False),
        pitch_angle(s, mu, k, PHI_MIN, PHI_MAX, periodic=True),
        rtol=0,
        atol=1e-15,
    )
    # the jump is the only one: dense sampling stays small except there
    assert max_jump(mu, k, 100000, periodic=False) == pytest.approx(jump, abs=1e-3)


# =========================================================================== Figure 14


def test_figure_14_turning_points() -> None:
    f, mu, k = 4.0, 0.3, 0.9
    T = 1 / f
    assert CFG.flap.beta_init == pytest.approx(B0, abs=1e-15)
    assert CFG.flap.beta_amp == pytest.approx(BA, abs=1e-15)

    def motion(t: float | np.ndarray) -> WingMotion:
        return wing_motion(CFG, f, mu, np.asarray(t) * f, k=k)

    # beta minimum 10 deg at t = 0, maximum 45 deg at t = mu T = 0.075 s
    assert mu * T == pytest.approx(0.075, abs=1e-15)
    assert val(motion(0.0).beta) == pytest.approx(D(10.0), abs=1e-14)
    assert val(motion(0.075).beta) == pytest.approx(D(45.0), abs=1e-14)
    t = np.linspace(0.0, T, 4001)[:-1]
    m = motion(t)
    assert int(np.argmin(m.beta)) == 0
    assert t[int(np.argmax(m.beta))] == pytest.approx(0.075, abs=T / 4000)
    # beta_dot peak at t = mu T / 2, value pi beta_AMP f / mu [rad/s]
    peak = math.pi * BA * f / mu
    assert peak == pytest.approx(12.7939, abs=1e-4)
    assert val(motion(0.0375).beta_dot) == pytest.approx(peak, rel=1e-12)
    assert m.beta_dot.max() <= peak * (1 + 1e-12)
    assert t[int(np.argmax(m.beta_dot))] == pytest.approx(0.0375, abs=T / 4000)
    # downstroke peak rate pi beta_AMP f / (1 - mu) at t = (mu + (1 - mu)/2) T, negative
    assert val(motion((mu + 0.5 * (1 - mu)) * T).beta_dot) == pytest.approx(
        -math.pi * BA * f / (1 - mu), rel=1e-12
    )
    # pitch: reaches 25 deg at dT_up/2, leaves at T_up - dT_up/2, reaches 10 deg at T_up + dT_down/2
    du, dd = (1 - k) * mu, (1 - k) * (1 - mu)  # 0.03, 0.07 in phase
    t_reach_max = du / 2 / f  # 0.00375 s
    t_leave_max = (mu - du / 2) / f  # 0.07125 s
    t_reach_min = (mu + dd / 2) / f  # 0.08375 s
    assert (t_reach_max, t_leave_max, t_reach_min) == pytest.approx(
        (0.00375, 0.07125, 0.08375), abs=1e-15
    )
    eps = 1e-4  # s
    assert val(motion(0.0).phi) == pytest.approx(D(17.5), abs=1e-14)
    assert val(motion(t_reach_max).phi) == pytest.approx(D(25.0), abs=1e-12)
    below = MID + HALF * math.sin(math.pi * (t_reach_max - eps) * f / du)
    assert val(motion(t_reach_max - eps).phi) == pytest.approx(below, abs=1e-12)
    assert below < D(25.0) - 1e-5
    assert val(motion(t_leave_max - eps).phi) == D(25.0)
    after = MID + HALF * math.sin(math.pi * (mu - (t_leave_max + eps) * f) / du)
    assert val(motion(t_leave_max + eps).phi) == pytest.approx(after, abs=1e-12)
    assert after < D(25.0) - 1e-5
    assert val(motion(t_reach_min).phi) == pytest.approx(D(10.0), abs=1e-12)
    assert val(motion(t_reach_min + eps).phi) == D(10.0)
    assert val(motion(mu * T).phi) == pytest.approx(D(17.5), abs=1e-14)
    # time on each stop
    on_max = np.isclose(m.phi, D(25.0), rtol=0, atol=1e-13)
    assert np.mean(on_max) * T == pytest.approx(k * mu * T, abs=2 * T / 4000)


# =========================================================================== static wing


def test_static_wing_f0_no_warnings() -> None:
    s = np.linspace(0.0, 1.0, 101)[:-1]
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        m = wing_motion(CFG, 0.0, 0.5, s)
        m_mu0 = wing_motion(CFG, 0.0, CFG.cycle.mu_fixed, s)
    assert m.beta.shape == m.beta_dot.shape == m.phi.shape == s.shape
    assert np.all(m.beta == CFG.flap.beta_init - CFG.flap.beta_amp)
    np.testing.assert_allclose(m.beta, D(10.0), rtol=0, atol=1e-15)
    assert np.all(m.beta_dot == 0.0)
    assert np.all(m.phi == CFG.pitch.phi_min)
    np.testing.assert_allclose(m.phi, D(10.0), rtol=0, atol=1e-15)
    assert np.all(m_mu0.beta_dot == 0.0)


def test_static_wing_rest_options() -> None:
    cfg = CFG.with_updates({"pitch.rest_stop": "max", "flap.rest_deg": 20.0})
    m = wing_motion(cfg, 0.0, 0.4, np.array([0.0, 0.3, 0.7]))
    np.testing.assert_allclose(m.beta, D(20.0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.phi, D(25.0), rtol=0, atol=1e-15)
    assert np.all(m.beta_dot == 0.0)


def test_wing_motion_mixed_static_and_flapping_batch() -> None:
    s = np.array([0.0, 0.15, 0.3, 0.65])
    f = np.array([[0.0], [4.0]])
    m = wing_motion(CFG, f, 0.3, s, k=0.9)
    assert m.beta.shape == (2, 4)
    assert np.all(m.beta_dot[0] == 0.0)
    np.testing.assert_allclose(m.beta[0], D(10.0), atol=1e-15)
    expected_beta = [D(10.0), D(27.5), D(45.0), B0 + BA * math.cos(math.pi * 0.35 / 0.7)]
    np.testing.assert_allclose(m.beta[1], expected_beta, atol=1e-14)
    assert m.beta_dot[1, 1] == pytest.approx(math.pi * BA * 4.0 / 0.3, rel=1e-12)
    assert m.beta_dot[1, 3] == pytest.approx(-math.pi * BA * 4.0 / 0.7, rel=1e-12)
    np.testing.assert_allclose(m.phi[1], [MID, PHI_MAX, MID, PHI_MIN], atol=1e-14)


# =========================================================================== stroke_phases


@settings(max_examples=60, deadline=None)
@given(mu=mus, n=st.integers(1, 64))
def test_stroke_phases(mu: float, n: int) -> None:
    s, w = stroke_phases(mu, n)
    assert s.shape == w.shape == (2 * n,)
    assert float(np.sum(w)) == pytest.approx(1.0, abs=1e-13)
    assert np.all((s > 0.0) & (s < 1.0))
    assert np.sum(s < mu) == n
    assert np.sum(s > mu) == n
    assert np.all(s[:n] < mu) and np.all(s[n:] > mu)
    np.testing.assert_allclose(w[:n], mu / n, rtol=1e-14)
    np.testing.assert_allclose(w[n:], (1 - mu) / n, rtol=1e-14)
    # weighted mean of the flap angle is a cycle time-mean: for beta it is beta_INIT exactly
    # (each stroke's cosine averages to zero over midpoints)
    mean_beta = float(np.sum(w * flap_angle(s, mu, B0, BA)))
    assert mean_beta == pytest.approx(B0, abs=1e-12)


def test_stroke_phases_batch() -> None:
    mu = np.array([0.2, 0.5, 0.8])
    s, w = stroke_phases(mu, 5)
    assert s.shape == w.shape == (3, 10)
    np.testing.assert_allclose(w.sum(axis=-1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(s[:, 0], mu * 0.1, rtol=1e-14)
    np.testing.assert_allclose(s[:, -1], mu + (1 - mu) * 0.9, rtol=1e-14)


# =========================================================================== edge cases


@pytest.mark.parametrize("reading", ["periodic", "paper"])
def test_instant_flips_k1(reading: str) -> None:
    mu = 0.3
    s = np.linspace(0.0, 1.0, 1001)[:-1]
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        phi = pitch_angle(s, mu, 1.0, PHI_MIN, PHI_MAX, periodic=reading == "periodic")
    assert not np.any(np.isnan(phi))
    inner_up = (s > 0) & (s < mu)
    inner_dn = s > mu
    assert np.all(phi[inner_up] == PHI_MAX)
    assert np.all(phi[inner_dn] == PHI_MIN)
    assert phi[0] == pytest.approx(MID, abs=1e-15)


@pytest.mark.parametrize("k", [0.0, 0.5, 0.9, 1.0])
def test_fixed_pitch(k: float) -> None:
    s = np.linspace(0.0, 1.0, 1001)[:-1]
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        phi = pitch_angle(s, 0.4, k, D(15.0), D(15.0))
    assert not np.any(np.isnan(phi))
    np.testing.assert_allclose(phi, D(15.0), rtol=0, atol=1e-15)


def test_wing_motion_k1_and_fixed_pitch_config() -> None:
    cfg = CFG.with_updates({"pitch.k": 1.0, "pitch.phi_min_deg": 15.0, "pitch.phi_max_deg": 15.0})
    s = np.linspace(0.0, 1.0, 201)[:-1]
    m = wing_motion(cfg, 5.0, 0.45, s)
    for arr in (m.beta, m.beta_dot, m.phi):
        assert np.all(np.isfinite(arr))
    np.testing.assert_allclose(m.phi, D(15.0), rtol=0, atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(mu=mus, f=freqs, u=st.floats(0.1, 0.9), down=st.booleans())
def test_paper_flap_rate_is_derivative_of_paper_flap_angle(
    mu: float, f: float, u: float, down: bool
) -> None:
    # the printed Eq 3 is the exact time derivative of the printed Eq 4 inside each stroke
    s = mu + u * (1.0 - mu) if down else u * mu
    h = 1e-6
    lo = val(flap_angle(s - h, mu, B0, BA, periodic=False))
    hi = val(flap_angle(s + h, mu, B0, BA, periodic=False))
    rate = val(flap_rate(s, f, mu, BA, periodic=False))
    assert rate == pytest.approx((hi - lo) / (2 * h / f), rel=1e-5)


def test_flap_broadcasts_batch_first_time_last() -> None:
    mu = np.array([[0.3], [0.5]])
    s = np.array([0.1, 0.4, 0.9])
    beta = flap_angle(s, mu, B0, BA)
    rate = flap_rate(s, 2.0, mu, BA)
    assert beta.shape == rate.shape == (2, 3)
    assert beta[0, 0] == pytest.approx(B0 - BA * math.cos(math.pi / 3), abs=1e-14)
    assert beta[1, 1] == pytest.approx(B0 - BA * math.cos(0.8 * math.pi), abs=1e-14)
    assert rate[1, 2] == pytest.approx(
        -math.pi * BA * 2.0 / 0.5 * math.sin(0.8 * math.pi), rel=1e-12
    )
