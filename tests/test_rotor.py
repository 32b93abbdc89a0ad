"""Tests of hfwr.equilibrium: cycle loads, momentum inflow and the rotation-speed equilibrium.

Expected values are independent of the code under test: classic blade-element/momentum theory
of a hovering rotor (Leishman, Principles of Helicopter Aerodynamics, ch. 3), exact midpoint
sums, scaling laws, and the energy bounds of the motors (hfwr.physics.power only supplies
the inputs).
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import Config, default_config
from hfwr.equilibrium import Drive, Equilibrium, solve_equilibrium, solve_inflow
from hfwr.loads import cycle_detail, cycle_loads
from hfwr.physics.power import split_power
from hfwr.readings import Model, build_model

ALLOWED_CLOSURES = {"torque", "power", "passive", "stalled", "prescribed"}
CFG0 = default_config()


@cache
def _model(updates: tuple[tuple[str, object], ...] = ()) -> Model:
    return build_model(CFG0.with_updates(dict(updates)) if updates else CFG0)


def model(**updates: object) -> Model:
    """Model of the prototype with dotted-key overrides given as ``geometry__chord_m=...``."""
    return _model(tuple(sorted((k.replace("__", "."), v) for k, v in updates.items())))


def _arr(x: object, n: int | None = None) -> np.ndarray:
    a = np.atleast_1d(np.asarray(x, dtype=float))
    return np.broadcast_to(a, (n,)).copy() if n is not None else a


def drive_from_power(power_w, ratio, mu, cfg: Config = CFG0, omega=np.nan):
    """The motors' outputs for (P_total, ratio) as a Drive (Eqs 17-22 via hfwr.physics.power)."""
    sp = split_power(power_w, ratio, cfg.motors)
    f = _arr(sp.frequency_hz)
    n = f.shape[0]
    drive = Drive(
        f=f,
        mu=_arr(mu, n),
        torque_fit_nm=_arr(sp.torque_nm, n),
        power_limit_w=_arr(cfg.motors.efficiency * np.asarray(sp.power_rot_w), n),
        omega_prescribed=_arr(omega, n),
    )
    return sp, drive


def assert_sane(eq: Equilibrium) -> None:
    for name in ("omega", "v_i", "motor_torque_nm", "residual_nm"):
        assert np.all(np.isfinite(getattr(eq, name))), name
    for name in ("thrust_n", "torque_nm", "flap_power_w"):
        assert np.all(np.isfinite(getattr(eq.loads, name))), name
    assert set(eq.closure.tolist()) <= ALLOWED_CLOSURES
    for ok, why in zip(eq.converged, eq.reason, strict=True):
        assert ok or len(str(why)) > 0


# =========================================================================== classic theory
#
# Leishman ch. 3, hover, uniform inflow, linear lift C_L = a alpha, constant profile drag C_D0,
# constant chord, no root cut-out, rectangular untwisted blades at collective theta:
#   C_T = (sigma a / 2) (theta / 3 - lambda / 2),  lambda = sqrt(C_T / 2),
#   C_Q = lambda C_T + sigma C_D0 / 8,
# with sigma = N_b c / (pi R), C_T = T / (rho pi R^2 (Omega R)^2), C_Q = Q / (... R).
# Eliminating C_T: 2 lambda^2 + (sigma a / 4) lambda - sigma a theta / 6 = 0 (positive root).
#
# The closed form takes small inflow angles: phi = atan(lambda / x) ~ lambda / x,
# cos phi ~ 1, sin phi ~ phi, U^2 = U_T^2 + U_P^2 ~ U_T^2, and drops the drag's share of thrust
# (C_D0 sin phi). The model keeps all of them exactly. The neglected terms are O(phi^2)
# relative, weighted by U_T^2 = (Omega r)^2, which makes the inboard region (where phi is
# large) negligible. With theta <= 12 deg, lambda stays <= ~0.09 and the model agrees with the
# closed form to < 1 % in thrust and < 1.5 % in torque (measured below). Larger theta or
# solidity would push lambda up and the small-angle error past the tolerance.

A_LIFT = 2.0 * math.pi
OMEGA_CLASSIC = 200.0  # rad/s
N_EL_CLASSIC = 200  # midpoint rule: relative error of sum r^2 dr is (dr / R)^2 / 4 ~ 6e-6


def classic_model(theta_deg: float, chord: float, n_wings: int, cd0: float, inflow: str) -> Model:
    return model(
        geometry__hinge_offset_m=0.0,
        geometry__chord_m=chord,
        geometry__n_wings=n_wings,
        geometry__n_elements=N_EL_CLASSIC,
        aero__polar="linear",
        aero__lift_slope_per_rad=A_LIFT,
        aero__cd0_linear=cd0,
        pitch__phi_min_deg=theta_deg,
        pitch__phi_max_deg=theta_deg,
        flap__rest_deg=0.0,
        readings__inflow=inflow,
    )


def leishman(
    sigma: float, theta: float, cd0: float, a: float = A_LIFT
) -> tuple[float, float, float]:
    """(C_T, lambda, C_Q) of uniform-inflow BEMT in hover, from the quadratic in lambda."""
    qa, qb, qc = 2.0, sigma * a / 4.0, -sigma * a * theta / 6.0
    lam = (-qb + math.sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa)
    c_t = 2.0 * lam**2
    # the pair of equations holds (guards the algebra above)
    assert c_t == pytest.approx(sigma * a / 2.0 * (theta / 3.0 - lam / 2.0), rel=1e-12)
    return c_t, lam, lam * c_t + sigma * cd0 / 8.0


CLASSIC_CASES = [
    # (theta_deg, chord_m, n_wings): sigma = 0.042, 0.085, 0.170 with R = 0.15 m
    (theta, chord, nw)
    for theta in (4.0, 8.0, 12.0)
    for chord, nw in ((0.01, 2), (0.02, 2), (0.02, 4))
]


@pytest.mark.parametrize(("theta_deg", "chord", "n_wings"), CLASSIC_CASES)
def test_hover_thrust_and_torque_match_classic_bemt(theta_deg, chord, n_wings):
    cd0 = 0.01
    m = classic_model(theta_deg, chord, n_wings, cd0, "momentum")
    big_r = m.cfg.geometry.span_m
    rho = m.cfg.environment.air_density_kg_m3
    drive = Drive(
        f=_arr(0.0),
        mu=_arr(0.5),
        torque_fit_nm=_arr(0.05),
        power_limit_w=_arr(10.0),
        omega_prescribed=_arr(OMEGA_CLASSIC),
    )
    eq = solve_equilibrium(m, drive)
    assert eq.converged[0] and eq.closure[0] == "prescribed"
    tip_speed = OMEGA_CLASSIC * big_r
    norm = rho * math.pi * big_r**2 * tip_speed**2
    c_t = eq.loads.thrust_n[0] / norm
    c_q = eq.loads.torque_nm[0] / (norm * big_r)
    sigma = n_wings * chord / (math.pi * big_r)
    c_t_ref, lam_ref, c_q_ref = leishman(sigma, math.radians(theta_deg), cd0)
    assert c_t == pytest.approx(c_t_ref, rel=0.01)
    assert c_q == pytest.approx(c_q_ref, rel=0.02)
    assert eq.v_i[0] / tip_speed == pytest.approx(lam_ref, rel=0.01)
    # the model's own momentum balance holds exactly: T = 2 rho A v_i^2
    assert eq.loads.thrust_n[0] == pytest.approx(
        2.0 * rho * math.pi * big_r**2 * eq.v_i[0] ** 2, rel=1e-6
    )


@pytest.mark.parametrize("theta_deg", [4.0, 12.0])
def test_no_inflow_thrust_is_exact_midpoint_sum(theta_deg):
    """Without inflow beta* = 0, alpha* = theta: dT = 1/2 rho (Omega r)^2 c a theta dr exactly;
    the midpoint sum of r^2 over n equal elements is R^3 / 3 - R dr^2 / 12."""
    chord, nw, cd0 = 0.02, 3, 0.015
    m = classic_model(theta_deg, chord, nw, cd0, "none")
    big_r, rho = m.cfg.geometry.span_m, m.cfg.environment.air_density_kg_m3
    dr = big_r / N_EL_CLASSIC
    sum_r2 = big_r**3 / 3.0 - big_r * dr**2 / 12.0
    sum_r3 = big_r**4 / 4.0 - big_r**2 * dr**2 / 8.0  # midpoint sum of r^3 dr
    theta = math.radians(theta_deg)
    loads = cycle_loads(m, _arr(0.0), _arr(0.5), _arr(OMEGA_CLASSIC), _arr(0.0))
    k = nw * 0.5 * rho * OMEGA_CLASSIC**2 * chord
    assert loads.thrust_n[0] == pytest.approx(k * A_LIFT * theta * sum_r2, rel=1e-12)
    assert loads.torque_nm[0] == pytest.approx(k * cd0 * sum_r3, rel=1e-12)
    assert loads.flap_power_w[0] == 0.0


# =========================================================================== scaling laws


FLAP_POINT = dict(f=_arr([8.0, 12.0]), mu=_arr([0.5, 0.3]), omega=_arr([60.0, 90.0]))


def _loads_at(m: Model):
    p = FLAP_POINT
    return cycle_loads(m, p["f"], p["mu"], p["omega"], np.zeros(2))


@pytest.mark.parametrize(
    ("key", "base", "factor"),
    [("environment__air_density_kg_m3", 1.225, 2.0), ("geometry__chord_m", 0.055, 3.0)],
)
def test_loads_proportional_to_density_and_chord(key, base, factor):
    """With inflow 'none' at prescribed Omega the angles do not depend on rho or c: every
    load scales with rho c exactly."""
    lo = _loads_at(model(readings__inflow="none", **{key: base}))
    hi = _loads_at(model(readings__inflow="none", **{key: base * factor}))
    for name in ("thrust_n", "torque_nm", "flap_power_w"):
        a, b = getattr(lo, name), getattr(hi, name)
        assert np.all(np.abs(a) > 1e-6), name
        np.testing.assert_allclose(b, factor * a, rtol=1e-12, err_msg=name)

    # the same through solve_equilibrium with a prescribed Omega
    def eq(m: Model) -> Equilibrium:
        p = FLAP_POINT
        d = Drive(p["f"], p["mu"], _arr([0.03, 0.03]), _arr([3.0, 3.0]), p["omega"])
        return solve_equilibrium(m, d)

    e_lo = eq(model(readings__inflow="none", **{key: base}))
    e_hi = eq(model(readings__inflow="none", **{key: base * factor}))
    np.testing.assert_allclose(e_hi.loads.thrust_n, factor * e_lo.loads.thrust_n, rtol=1e-12)
    np.testing.assert_allclose(e_hi.loads.torque_nm, factor * e_lo.loads.torque_nm, rtol=1e-12)


def test_zero_chord_gives_zero_loads_and_zero_inflow():
    m = model(geometry__chord_m=0.0)
    p = FLAP_POINT
    loads = cycle_loads(m, p["f"], p["mu"], p["omega"], np.zeros(2))
    for name in ("thrust_n", "torque_nm", "flap_power_w"):
        np.testing.assert_array_equal(getattr(loads, name), 0.0)
    inflow = solve_inflow(m, p["f"], p["mu"], p["omega"])
    np.testing.assert_array_equal(inflow.v_i, 0.0)
    assert np.all(inflow.converged)


def test_zero_chord_with_driving_torque_reports_runaway_not_nan():
    """No aerodynamic torque resists the motor: no balance below omega_max exists."""
    m = model(geometry__chord_m=0.0)
    d = Drive(
        _arr([10.0, 0.0]),
        _arr([0.5, 0.5]),
        _arr([0.02, 0.02]),
        _arr([2.0, 2.0]),
        _arr([np.nan, np.nan]),
    )
    eq = solve_equilibrium(m, d)
    assert_sane(eq)
    assert not np.any(eq.converged)
    assert all("omega_max" in r for r in eq.reason)
    np.testing.assert_array_equal(eq.loads.thrust_n, 0.0)
    np.testing.assert_array_equal(eq.loads.torque_nm, 0.0)


# =========================================================================== sampling


def _lift(ns: int, ne: int) -> tuple[float, float]:
    _, d = drive_from_power(15.0, 0.7, 0.3)
    eq = solve_equilibrium(model(numerics__samples_per_stroke=ns, geometry__n_elements=ne), d)
    assert eq.converged[0]
    return float(eq.loads.thrust_n[0]), float(eq.omega[0])


def test_mean_lift_independent_of_sampling():
    """Prototype point P = 15 W, ratio 0.7, mu = 0.3. Measured (thrust [N]):
    (24, 12) 0.293105, (48, 24) 0.293145, (96, 48) 0.293185, reference (192, 96) 0.293190.
    Tolerance 1 %; the error against the reference must shrink with each refinement."""
    coarse, mid, fine = _lift(24, 12), _lift(48, 24), _lift(96, 48)
    ref = _lift(192, 96)
    assert coarse[0] == pytest.approx(fine[0], rel=0.01)
    assert coarse[1] == pytest.approx(fine[1], rel=0.01)
    # time sampling alone, and span discretisation alone
    assert _lift(24, 12)[0] == pytest.approx(_lift(96, 12)[0], rel=0.01)
    assert _lift(24, 12)[0] == pytest.approx(_lift(24, 48)[0], rel=0.01)
    errs = [abs(x[0] - ref[0]) for x in (coarse, mid, fine)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-4 * ref[0]


# =========================================================================== energy


@given(
    power=st.floats(5.0, 30.0, allow_nan=False),
    ratio=st.floats(0.0, 1.0, allow_nan=False),
    mu=st.floats(0.1, 0.9, allow_nan=False),
)
@settings(max_examples=25, deadline=None)
def test_energy_bounds_at_any_operating_point(power, ratio, mu):
    sp, d = drive_from_power(power, ratio, mu)
    eq = solve_equilibrium(model(), d)
    assert_sane(eq)
    rotor_power = eq.loads.torque_nm[0] * eq.omega[0]
    assert rotor_power <= d.power_limit_w[0] * (1.0 + 1e-9)
    assert eq.loads.flap_power_w[0] <= float(sp.power_flap_w)
    if eq.closure[0] == "power":
        # on the cap, up to the torque-balance residual the solver reports: where the polar
        # jumps (dickinson "odd" C_L at alpha* = 0) the balance has no exact root and the
        # solver stays on the motor's side; the gap is exactly Omega times that residual
        gap = d.power_limit_w[0] - rotor_power
        assert 0.0 <= gap + 1e-9 * d.power_limit_w[0]
        assert gap <= eq.omega[0] * eq.residual_nm[0] * (1 + 1e-6) + 1e-6 * d.power_limit_w[0]


@pytest.mark.parametrize(
    ("power", "ratio", "mu"),
    [
        (10.595822279199332, 0.5410931315979477, 0.1648814707725931),  # jump: +2.2e-5
        (27.615219681284994, 0.8493529612329521, 0.7983516166480872),  # jump: +3.9e-6
        (14.5829849136958, 0.9558064047948812, 0.15229125398645238),  # tolerance: +2.5e-9
    ],
)
def test_power_closure_never_exceeds_the_cap(power, ratio, mu):
    """First case (measured): Omega = 94.942122 rad/s, converged, residual 1.06e-6 N m,
    Q Omega = 4.545383 W > eta P_rot = 4.545282 W; an element at the 17th sample crosses
    alpha* = 0, where C_L jumps by 2 x 0.027, and the root lands on that jump."""
    _, d = drive_from_power(power, ratio, mu)
    eq = solve_equilibrium(model(), d)
    assert eq.closure[0] == "power"
    assert eq.loads.torque_nm[0] * eq.omega[0] <= d.power_limit_w[0] * (1.0 + 1e-9)


def test_ratio_sweep_converges_and_passive_end_balances():
    powers = np.array([10.0, 15.0, 20.0])
    ratios = np.round(np.linspace(0.0, 1.0, 11), 10)
    pp, rr = (a.ravel() for a in np.meshgrid(powers, ratios, indexing="ij"))
    sp, d = drive_from_power(pp, rr, 0.5)
    eq = solve_equilibrium(model(), d)
    assert_sane(eq)
    assert np.all(eq.converged), eq.reason
    rotor_power = eq.loads.torque_nm * eq.omega
    assert np.all(rotor_power <= d.power_limit_w * (1.0 + 1e-9))
    assert np.all(eq.loads.flap_power_w <= sp.power_flap_w)
    end = rr == 1.0
    assert set(eq.closure[end].tolist()) == {"passive"}
    assert np.all(eq.residual_nm[end] < 1e-6)
    # no friction (prototype): the aerodynamic torque itself vanishes
    assert np.all(np.abs(eq.loads.torque_nm[end]) < 1e-6)
    assert np.all(eq.omega[end] > 0.0)  # flapping alone turns the rotor
    np.testing.assert_array_equal(eq.motor_torque_nm[end], 0.0)
    driven = ~end
    assert set(eq.closure[driven].tolist()) <= {"torque", "power"}
    assert np.all(eq.residual_nm[driven] < 1e-6)


# =========================================================================== prescribed Omega


def test_prescribed_omega_is_kept_and_batch_matches_single_points():
    _, d = drive_from_power(np.array([12.0, 12.0, 18.0]), np.array([0.4, 0.4, 0.8]), 0.5)
    d = Drive(d.f, d.mu, d.torque_fit_nm, d.power_limit_w, _arr([75.0, np.nan, 40.0]))
    m = model()
    eq = solve_equilibrium(m, d)
    assert_sane(eq)
    assert eq.closure.tolist()[0] == "prescribed" and eq.closure.tolist()[2] == "prescribed"
    assert eq.omega[0] == 75.0 and eq.omega[2] == 40.0
    assert eq.closure[1] in {"torque", "power"}
    assert np.all(eq.converged)
    # each point alone gives the same answer as in the batch
    for i in range(3):
        one = Drive(*(getattr(d, k)[i : i + 1] for k in d.__dataclass_fields__))
        e1 = solve_equilibrium(m, one)
        assert e1.omega[0] == pytest.approx(eq.omega[i], rel=1e-9)
        assert e1.loads.thrust_n[0] == pytest.approx(eq.loads.thrust_n[i], rel=1e-9)
    # prescribed Omega gives the loads of the inflow solved at that Omega
    inflow = solve_inflow(m, d.f[:1], d.mu[:1], _arr(75.0))
    assert eq.v_i[0] == pytest.approx(inflow.v_i[0], rel=1e-9)
    loads = cycle_loads(m, d.f[:1], d.mu[:1], _arr(75.0), inflow.v_i)
    assert eq.loads.thrust_n[0] == pytest.approx(loads.thrust_n[0], rel=1e-12)


# =========================================================================== still air


def test_rotor_at_rest_reports_pitch_as_angle_of_attack():
    m = model(aero__polar="linear")
    detail = cycle_detail(m, _arr(0.0), _arr(0.5), _arr(0.0), _arr(0.0))
    assert detail.loads.thrust_n[0] == 0.0
    phi_rest = m.cfg.pitch.phi_rest
    np.testing.assert_allclose(detail.alpha, phi_rest, atol=1e-12)
    np.testing.assert_allclose(detail.c_l, A_LIFT * phi_rest, rtol=1e-12)


def test_newton_that_cannot_settle_is_bracketed_locally_and_matches_the_scan(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Where the Dickinson polar's C_L jump (alpha* = 0) leaves no exact torque balance,
    Newton runs out of iterations near it; the point is then bracketed within +-2 % of
    Newton's last Omega (after the spin-up screen) instead of the full scan. It must land
    where the reference path (cold_start = "bracket": scan from rest) does."""
    import hfwr.solvers.bracket as bracket_mod
    from hfwr.config import default_config
    from hfwr.point import evaluate_points

    widths: list[np.ndarray] = []
    find_root = bracket_mod.chandrupatla  # every refinement (scipy's method, ported)

    def spy(f, a, b, *args, **kw):  # type: ignore[no-untyped-def]
        lo, hi = np.asarray(a, float), np.asarray(b, float)
        widths.append(hi / np.where(lo > 0, lo, np.nan))
        return find_root(f, a, b, *args, **kw)

    cfg = default_config()
    p, r = np.array([12.621, 19.28]), np.array([0.03408, 0.8474])
    monkeypatch.setattr(bracket_mod, "chandrupatla", spy)
    fast = evaluate_points(build_model(cfg), p, r, 0.5)
    monkeypatch.undo()
    # the local bracket (0.98, 1.02) x Omega_Newton was used, for both points
    local = [w for w in widths if np.allclose(w, 1.02 / 0.98, rtol=1e-12)]
    assert local and sum(w.size for w in local) == 2
    ref = evaluate_points(
        build_model(cfg.with_updates({"numerics.cold_start": "bracket"})), p, r, 0.5
    )
    assert np.all(fast.equilibrium.converged) and np.all(ref.equilibrium.converged)
    np.testing.assert_allclose(fast.equilibrium.omega, ref.equilibrium.omega, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.lift_g, ref.lift_g, rtol=1e-7)
