"""Tests of hfwr.physics.aero.blade_element (Eqs 1-2, 13-16).

Every expected value is computed here independently: the relative air velocity from explicit
rotation matrices (hub axes -> blade axes), the force coefficients from the geometric meaning
of lift (normal to W) and drag (along W), and hand-worked numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import Geometry
from hfwr.physics.aero.blade_element import (
    discretise,
    effective_aoa,
    element_forces,
    force_coefficients,
    inflow_angle,
    inflow_velocity,
)

finite = dict(allow_nan=False, allow_infinity=False)
speeds = st.floats(-20.0, 20.0, **finite)
angles = st.floats(-1.5, 1.5, **finite)


def _w_by_rotation(r, e, omega, beta, beta_dot, v_i, hub, psi):
    """W in blade axes from the hub-axes kinematics, by rotation matrices (independent).

    Hub axes X, Y, Z (Z up); the wing at azimuth psi rotates about +Z (counter-clockwise), so
    the radial unit vector is e_r = (cos psi, sin psi, 0) and the direction of travel is
    e_t = (-sin psi, cos psi, 0). Flapped up by beta about e_t, the blade axes are
    x_bl = e_t, y_bl = cos beta e_r + sin beta e_Z, z_bl = -sin beta e_r + cos beta e_Z.
    The element sits at (e + r cos beta) e_r + r sin beta e_Z and moves with
    Omega (e + r cos beta) e_t + r beta_dot z_bl. The air moves with hub - v_i e_Z.
    """
    e_r = np.array([math.cos(psi), math.sin(psi), 0.0])
    e_t = np.array([-math.sin(psi), math.cos(psi), 0.0])
    e_z = np.array([0.0, 0.0, 1.0])
    x_bl = e_t
    y_bl = math.cos(beta) * e_r + math.sin(beta) * e_z
    z_bl = -math.sin(beta) * e_r + math.cos(beta) * e_z
    v_elem = omega * (e + r * math.cos(beta)) * e_t + r * beta_dot * z_bl
    v_air = np.asarray(hub, float) - v_i * e_z
    w = v_air - v_elem
    return float(w @ x_bl), float(w @ y_bl), float(w @ z_bl)


# --------------------------------------------------------------------------- inflow velocity


def test_hover_no_flapping_is_rotation_and_induced_velocity():
    r = np.array([0.01, 0.05, 0.12])
    omega, v_i = 80.0, 1.3
    w_x, w_y, w_z = inflow_velocity(r, 0.0, omega, 0.0, 0.0, v_i)
    np.testing.assert_allclose(w_x, -omega * r, rtol=0, atol=1e-15)
    np.testing.assert_allclose(w_y, 0.0, atol=0)
    np.testing.assert_allclose(w_z, -v_i, rtol=0, atol=1e-15)


def test_hover_with_hinge_offset_adds_offset_radius():
    w_x, _, w_z = inflow_velocity(0.1, 0.03, 50.0, 0.0, 0.0, 0.5)
    assert w_x == pytest.approx(-50.0 * 0.13, rel=1e-15)
    assert w_z == pytest.approx(-0.5, rel=1e-15)


@given(
    r=st.floats(0.0, 0.3, **finite),
    e=st.floats(0.0, 0.1, **finite),
    omega=st.floats(0.0, 300.0, **finite),
    beta=angles,
    beta_dot=st.floats(-50.0, 50.0, **finite),
    v_i=st.floats(-5.0, 5.0, **finite),
    psi=st.floats(-7.0, 7.0, **finite),
)
@settings(max_examples=60, deadline=None)
def test_zero_hub_inflow_equals_omitting_it(r, e, omega, beta, beta_dot, v_i, psi):
    a = inflow_velocity(r, e, omega, beta, beta_dot, v_i, (0.0, 0.0, 0.0), psi)
    b = inflow_velocity(r, e, omega, beta, beta_dot, v_i)
    for x, y in zip(a, b, strict=True):
        assert float(x) == float(y)


def test_hub_inflow_hand_check():
    # psi = 90 deg: the wing points along +Y and travels along -X; beta = 30 deg.
    # hub inflow (V_x, V_y, V_z) = (2, 3, -1): the in-plane radial part is V_y = 3, the
    # tangential part V . e_t = -V_x = -2.
    r, e, omega, beta, beta_dot, v_i = 0.1, 0.02, 40.0, math.radians(30.0), 5.0, 0.5
    w_x, w_y, w_z = inflow_velocity(r, e, omega, beta, beta_dot, v_i, (2.0, 3.0, -1.0), math.pi / 2)
    c = math.sqrt(3.0) / 2.0  # cos 30 deg; sin 30 deg = 0.5
    # W_x = -Omega (e + r cos beta) - V_x = -40 (0.02 + 0.1 c) - 2
    assert w_x == pytest.approx(-40.0 * (0.02 + 0.1 * c) - 2.0, rel=1e-13)
    assert w_x == pytest.approx(-6.264101615137754, rel=1e-13)
    # W_y = V_y cos beta + (V_z - v_i) sin beta = 3 c - 1.5 * 0.5
    assert w_y == pytest.approx(3.0 * c - 0.75, rel=1e-13)
    assert w_y == pytest.approx(1.848076211353316, rel=1e-13)
    # W_z = (V_z - v_i) cos beta - r beta_dot - V_y sin beta = -1.5 c - 0.5 - 1.5
    assert w_z == pytest.approx(-1.5 * c - 0.5 - 1.5, rel=1e-13)
    assert w_z == pytest.approx(-3.299038105676658, rel=1e-13)


@given(
    r=st.floats(0.0, 0.3, **finite),
    e=st.floats(0.0, 0.1, **finite),
    omega=st.floats(-300.0, 300.0, **finite),
    beta=angles,
    beta_dot=st.floats(-50.0, 50.0, **finite),
    v_i=st.floats(-5.0, 5.0, **finite),
    vx=speeds,
    vy=speeds,
    vz=speeds,
    psi=st.floats(-7.0, 7.0, **finite),
)
@settings(max_examples=100, deadline=None)
def test_inflow_velocity_matches_rotation_matrices(
    r, e, omega, beta, beta_dot, v_i, vx, vy, vz, psi
):
    got = inflow_velocity(r, e, omega, beta, beta_dot, v_i, (vx, vy, vz), psi)
    want = _w_by_rotation(r, e, omega, beta, beta_dot, v_i, (vx, vy, vz), psi)
    scale = 1.0 + abs(omega) * (e + r) + abs(r * beta_dot) + abs(vx) + abs(vy) + abs(vz) + abs(v_i)
    for g, w in zip(got, want, strict=True):
        assert float(g) == pytest.approx(w, abs=1e-12 * scale)


def test_inflow_velocity_broadcasts_elements_by_time():
    r = np.array([0.02, 0.07, 0.12])[:, None]
    beta = np.array([0.0, 0.2, 0.4, 0.6])[None, :]
    w_x, w_y, w_z = inflow_velocity(r, 0.03, 60.0, beta, 1.0, 0.8)
    assert w_x.shape == w_z.shape == (3, 4)
    assert np.broadcast_shapes(w_y.shape, (3, 4)) == (3, 4)  # W_y does not depend on r
    assert w_x[2, 3] == pytest.approx(-60.0 * (0.03 + 0.12 * math.cos(0.6)), rel=1e-14)
    assert w_z[1, 2] == pytest.approx(-0.8 * math.cos(0.4) - 0.07, rel=1e-14)


# --------------------------------------------------------------------------- angles


@given(
    w_x=st.floats(-100.0, -1e-3, **finite),
    w_z=st.floats(-100.0, 100.0, **finite),
)
@settings(max_examples=100, deadline=None)
def test_inflow_angle_is_arctan_for_forward_moving_element(w_x, w_z):
    assert float(inflow_angle(w_x, w_z)) == pytest.approx(math.atan(w_z / w_x), abs=1e-14)


def test_inflow_angle_hand_values():
    # element moving forward at 10 m/s through 1 m/s of downwash: beta* = atan(0.1) > 0
    assert float(inflow_angle(-10.0, -1.0)) == pytest.approx(math.atan(0.1), rel=1e-15)
    assert float(inflow_angle(-1.0, -1.0)) == pytest.approx(math.pi / 4, rel=1e-15)
    assert float(inflow_angle(-1.0, 1.0)) == pytest.approx(-math.pi / 4, rel=1e-15)


def test_inflow_angle_finite_at_zero_tangential_velocity():
    # rotor at rest: only the flapping / induced flow, W_x = 0
    down = inflow_angle(0.0, -2.0)  # air coming from above: beta* = +90 deg
    up = inflow_angle(0.0, 3.0)
    still = inflow_angle(0.0, 0.0)
    assert float(down) == pytest.approx(math.pi / 2, rel=1e-15)
    assert float(up) == pytest.approx(-math.pi / 2, rel=1e-15)
    assert np.isfinite(still)
    # continuous through W_x = 0 from the forward-moving side
    assert float(inflow_angle(-1e-12, -2.0)) == pytest.approx(math.pi / 2, abs=1e-11)


def test_inflow_angle_in_still_air_is_zero():
    # W = 0 exactly as inflow_velocity returns it for Omega = 0, beta_dot = 0, v_i = 0,
    # zero hub inflow (all +0.0). The direction is undefined; the only sensible convention
    # (the limit of a forward-moving element, W_x -> 0-, W_z = 0) is beta* = 0, alpha* = phi.
    w_x, _, w_z = inflow_velocity(0.1, 0.03, 0.0, 0.2, 0.0, 0.0)
    assert float(w_x) == 0.0 and float(w_z) == 0.0
    assert float(inflow_angle(w_x, w_z)) == 0.0


def test_effective_aoa_is_pitch_minus_inflow_angle():
    assert float(effective_aoa(math.radians(20.0), math.radians(5.0))) == pytest.approx(
        math.radians(15.0), rel=1e-15
    )
    np.testing.assert_allclose(effective_aoa([0.1, 0.2], [0.3, -0.1]), [-0.2, 0.3], rtol=1e-15)


@given(
    r=st.floats(0.01, 0.2, **finite),
    e=st.floats(0.0, 0.05, **finite),
    omega=st.floats(1.0, 300.0, **finite),
    beta=st.floats(-0.8, 0.8, **finite),
    rate=st.floats(0.1, 100.0, **finite),
    v_i=st.floats(-2.0, 5.0, **finite),
    phi=st.floats(-0.5, 0.5, **finite),
)
@settings(max_examples=100, deadline=None)
def test_upstroke_reduces_and_downstroke_increases_aoa(r, e, omega, beta, rate, v_i, phi):
    """Paper Figs 18-19: the rising wing (beta_dot > 0) sees air from above, lowering alpha*;
    the falling wing sees air from below, raising it."""

    def alpha(beta_dot: float) -> float:
        w_x, _, w_z = inflow_velocity(r, e, omega, beta, beta_dot, v_i)
        return float(effective_aoa(phi, inflow_angle(w_x, w_z)))

    a_up, a_0, a_down = alpha(rate), alpha(0.0), alpha(-rate)
    assert a_up < a_0 < a_down
    # hand value of the shift: beta* = atan((v_i cos beta + r beta_dot) / (Omega (e + r cos beta)))
    u_t = omega * (e + r * math.cos(beta))
    want = phi - math.atan2(v_i * math.cos(beta) + r * rate, u_t)
    assert a_up == pytest.approx(want, abs=1e-12)


# --------------------------------------------------------------------------- coefficients


def test_force_coefficients_at_zero_inflow_angle_are_lift_and_drag():
    c_z, c_x = force_coefficients(1.2, 0.3, 0.0)
    assert float(c_z) == 1.2 and float(c_x) == 0.3
    c_z, c_x = force_coefficients(np.array([0.5, -0.4]), np.array([0.02, 0.1]), np.zeros(2))
    np.testing.assert_array_equal(c_z, [0.5, -0.4])
    np.testing.assert_array_equal(c_x, [0.02, 0.1])


def test_force_coefficients_hand_value_at_90_deg():
    # air from straight above (beta* = 90 deg): W = -|W| z_bl, so the drag (along W) pushes
    # the wing down, C_z = -C_D, and the lift (normal to W) points along -x_bl, against the
    # rotation: C_x = +C_L.
    c_z, c_x = force_coefficients(1.0, 0.5, math.pi / 2)
    assert float(c_z) == pytest.approx(-0.5, abs=1e-15)
    assert float(c_x) == pytest.approx(1.0, abs=1e-15)


@given(
    w_x=st.floats(-100.0, 100.0, **finite),
    w_z=st.floats(-100.0, 100.0, **finite),
    cl=st.floats(-3.0, 3.0, **finite),
    cd=st.floats(0.0, 4.0, **finite),
)
@settings(max_examples=100, deadline=None)
def test_force_coefficients_lift_normal_and_drag_along_relative_wind(w_x, w_z, cl, cd):
    """Drag acts along W (the air pushes the wing downstream), lift normal to W; at W along
    -x_bl (the element moving forward in still air) lift points along +z_bl."""
    speed = math.hypot(w_x, w_z)
    if speed < 1e-6:
        return
    c_z, c_x = force_coefficients(cl, cd, inflow_angle(w_x, w_z))
    force = np.array([-float(c_x), float(c_z)])  # (x_bl, z_bl) components; C_x resists +x_bl
    w_hat = np.array([w_x, w_z]) / speed
    n_hat = np.array([w_z, -w_x]) / speed  # W rotated so that W = -x_bl gives +z_bl
    assert force @ w_hat == pytest.approx(cd, abs=1e-12)
    assert force @ n_hat == pytest.approx(cl, abs=1e-12)


# --------------------------------------------------------------------------- forces


def test_element_forces_hand_value():
    # q = 1/2 1.2 (30^2 + 4^2) = 549.6 Pa; area c dr = 0.05 * 0.01 = 5e-4 m^2
    d_fz, d_fx = element_forces(0.8, 0.1, -30.0, -4.0, 1.2, 0.05, 0.01)
    assert float(d_fz) == pytest.approx(549.6 * 5e-4 * 0.8, rel=1e-14)
    assert float(d_fx) == pytest.approx(549.6 * 5e-4 * 0.1, rel=1e-14)


@given(
    c_z=st.floats(-3.0, 3.0, **finite),
    c_x=st.floats(-3.0, 3.0, **finite),
    w_x=st.floats(-100.0, 100.0, **finite),
    w_z=st.floats(-100.0, 100.0, **finite),
    rho=st.floats(0.1, 2.0, **finite),
    chord=st.floats(0.001, 0.5, **finite),
    dr=st.floats(0.001, 0.1, **finite),
    k=st.floats(0.1, 10.0, **finite),
)
@settings(max_examples=100, deadline=None)
def test_element_forces_proportional_to_density_and_chord(c_z, c_x, w_x, w_z, rho, chord, dr, k):
    base = element_forces(c_z, c_x, w_x, w_z, rho, chord, dr)
    dense = element_forces(c_z, c_x, w_x, w_z, k * rho, chord, dr)
    wide = element_forces(c_z, c_x, w_x, w_z, rho, k * chord, dr)
    for b, d, w in zip(base, dense, wide, strict=True):
        assert float(d) == pytest.approx(k * float(b), rel=1e-13, abs=1e-300)
        assert float(w) == pytest.approx(k * float(b), rel=1e-13, abs=1e-300)


def test_zero_chord_gives_zero_force():
    d_fz, d_fx = element_forces(
        np.array([1.0, -2.0]),
        np.array([0.3, 0.5]),
        np.array([-50.0, -10.0]),
        np.array([-2.0, 4.0]),
        1.225,
        np.zeros(2),
        np.array([0.01, 0.01]),
    )
    np.testing.assert_array_equal(d_fz, 0.0)
    np.testing.assert_array_equal(d_fx, 0.0)


# --------------------------------------------------------------------------- discretisation


def test_discretise_midpoints_and_constant_chord():
    blade = discretise(Geometry(span_m=0.2, chord_m=0.04, hinge_offset_m=0.01, n_elements=4))
    np.testing.assert_allclose(blade.r, [0.025, 0.075, 0.125, 0.175], rtol=1e-14)
    np.testing.assert_allclose(blade.dr, 0.05, rtol=1e-14)
    np.testing.assert_array_equal(blade.chord, 0.04)
    assert blade.disc_area == pytest.approx(math.pi * 0.21**2, rel=1e-14)
    assert blade.hinge_offset == 0.01 and blade.span == 0.2
