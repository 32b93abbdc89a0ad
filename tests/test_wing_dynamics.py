"""The simulated wing dynamics (issue 14): its limits, its energy balance, its convergence,
its place among the readings and its command line."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from hfwr.cli.app import app
from hfwr.config import default_config
from hfwr.dynamics import kernel as K
from hfwr.dynamics.history import HISTORY_KEYS, POINT_KEYS
from hfwr.dynamics.mass import mass_matrix, mechanical_energy
from hfwr.dynamics.params import pack
from hfwr.point import evaluate_points
from hfwr.readings import WING_DYNAMICS, EmergentCoupling, build_model

SIM = {"readings.wing_dynamics": "simulated"}


@pytest.fixture(scope="module")
def sim_model():  # type: ignore[no-untyped-def]
    return build_model(default_config().with_updates(SIM))


@pytest.fixture(scope="module")
def point_15_07(sim_model):  # type: ignore[no-untyped-def]
    return evaluate_points(sim_model, 15.0, 0.7, 0.5)


def test_registry_and_the_mu_coupling_it_replaces() -> None:
    assert WING_DYNAMICS.names == ("prescribed", "simulated")
    cfg = default_config().with_updates({**SIM, "readings.mu_coupling": "kinematic"})
    model = build_model(cfg)
    assert model.wing_dynamics.emergent_mu
    assert isinstance(model.mu_coupling, EmergentCoupling)
    assert not model.mu_coupling.self_consistent
    assert not build_model(default_config()).wing_dynamics.emergent_mu


def test_point_at_15_w_converges_with_energy_balanced(point_15_07) -> None:  # type: ignore[no-untyped-def]
    b = point_15_07
    d = b.dynamics
    assert bool(b.equilibrium.converged[0]) and int(b.status[0]) == 0
    assert d.energy_balance_rel[0] <= 1e-3
    assert d.periodic_residual[0] <= default_config().dynamics.periodic_tol
    assert 0.0 < b.mu[0] < 1.0 and 0.0 <= d.k_effective[0] <= 1.0
    assert b.split.frequency_hz[0] > 0 and b.lift_g[0] > 0
    # efficiency is the lift over the electrical power both motors draw
    p_el = b.power_rot_electrical_w[0] + b.power_flap_electrical_w[0]
    assert b.efficiency_g_per_w[0] == pytest.approx(b.lift_g[0] / p_el, rel=1e-12)


def test_prescribed_pitch_and_constant_speeds_reproduce_the_prescribed_reading() -> None:
    cfg = default_config().with_updates(
        {
            **SIM,
            "dynamics.hinge": "prescribed",
            "dynamics.crank": "constant_speed",
            "dynamics.rotor": "constant_speed",
        }
    )
    p, r = np.array([15.0, 20.0]), np.array([0.7, 0.5])
    sim = evaluate_points(build_model(cfg), p, r, 0.5)
    ref_model = build_model(cfg.with_updates({"readings.wing_dynamics": "prescribed",
                                              "readings.flap_frequency": "load"}))
    ref = evaluate_points(ref_model, p, r, 0.5)
    np.testing.assert_allclose(sim.split.frequency_hz, ref.split.frequency_hz, rtol=1e-9)
    np.testing.assert_allclose(sim.mu, 0.5, atol=1e-12)
    np.testing.assert_allclose(sim.equilibrium.omega, ref.equilibrium.omega, rtol=1e-9)
    for a, b in (
        (sim.lift_n, ref.lift_n),
        (sim.equilibrium.loads.torque_nm, ref.equilibrium.loads.torque_nm),
        (sim.equilibrium.loads.flap_power_w, ref.equilibrium.loads.flap_power_w),
    ):
        np.testing.assert_allclose(a, b, rtol=5e-3)
    np.testing.assert_allclose(sim.equilibrium.v_i, ref.equilibrium.v_i, rtol=5e-3)


def test_a_rigidly_locked_hinge_keeps_its_pitch() -> None:
    cfg = default_config().with_updates(
        {**SIM, "pitch.phi_min_deg": 15.0, "pitch.phi_max_deg": 15.0}
    )
    b = evaluate_points(build_model(cfg), 15.0, 0.7, 0.5)
    phi = b.dynamics.record[0, :, K.R_PHI]
    np.testing.assert_allclose(np.degrees(phi), 15.0, atol=1e-12)
    assert b.dynamics.k_effective[0] == pytest.approx(1.0)


def test_energy_is_conserved_without_losses() -> None:
    """No air, no damping, elastic stops, a free crank (no motor torque) and rotor: the
    mechanical energy stays constant to the integrator's accuracy, impacts included."""
    cfg = default_config().with_updates(
        {
            "environment.air_density_kg_m3": 1e-12,
            "dynamics.hinge_damping_nm_s": 0.0,
            "dynamics.restitution": 1.0,
            "dynamics.stick_rate_rad_s": 0.0,
        }
    )
    model = build_model(cfg)
    pk = pack(model)
    pp = np.zeros((1, K.NPP))
    pp[0, K.PP_CRANK] = K.CRANK_MOTOR  # a motor at zero voltage, no drag, no friction
    pp[0, K.PP_FKV], pp[0, K.PP_FN], pp[0, K.PP_FETA], pp[0, K.PP_FRT] = 1e3, 8.0, 1.0, 1.0
    pp[0, K.PP_ROT] = K.ROT_OFF
    y0 = np.zeros((1, K.NY))
    y0[0, K.Y_PSID], y0[0, K.Y_PHI], y0[0, K.Y_PHID], y0[0, K.Y_OM] = 300.0, 0.3, 40.0, 10.0
    rec = np.empty((1, 3 * 512 + 1, K.NREC))
    y1, _, flags = K.integrate(
        y0, np.zeros(1, np.int64), np.array([6 * np.pi]), 3 * 512, np.array([True]), pp,
        *pk.kernel_args(), rec, True,
    )
    assert flags[0] == K.F_OK

    def energy(y: np.ndarray) -> float:
        d = pk.d
        beta = d[K.D_B0] - d[K.D_BA] * np.cos(y[K.Y_PSI])
        db = d[K.D_BA] * np.sin(y[K.Y_PSI])
        qd = np.array([y[K.Y_PSID], y[K.Y_PHID], y[K.Y_OM]])
        return float(mechanical_energy(pk.wm, d[K.D_E], d[K.D_NW], d[K.D_JC], d[K.D_JR],
                                       d[K.D_G], beta, db, y[K.Y_PHI], qd))

    e0, e1 = energy(y0[0]), energy(y1[0])
    assert abs(e1 - e0) / e0 < 1e-6
    # the impacts happened: the wing bounced between its stops, elastically
    phi = rec[0, :, K.R_PHI]
    # (sampled at the step boundaries, which the impacts fall between)
    assert phi.max() == pytest.approx(pk.d[K.D_PHMAX], abs=2e-3)
    assert phi.min() == pytest.approx(pk.d[K.D_PHMIN], abs=2e-3)
    assert y1[0, K.Y_CONTACT] == pytest.approx(0.0, abs=1e-9 * e0)


def test_mass_matrix_derivatives_match_finite_differences() -> None:
    pk = pack(build_model(default_config()))
    d = pk.d
    args = (pk.wm, d[K.D_E], d[K.D_NW], d[K.D_JC], d[K.D_JR])

    def at(psi: float, phi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        beta = d[K.D_B0] - d[K.D_BA] * np.cos(psi)
        return mass_matrix(*args, beta, d[K.D_BA] * np.sin(psi), d[K.D_BA] * np.cos(psi), phi)

    psi, phi, h = 1.1, 0.3, 1e-6
    m0, m_psi, m_phi = at(psi, phi)
    fd_psi = (at(psi + h, phi)[0] - at(psi - h, phi)[0]) / (2 * h)
    fd_phi = (at(psi, phi + h)[0] - at(psi, phi - h)[0]) / (2 * h)
    np.testing.assert_allclose(m_psi, fd_psi, atol=1e-9 * np.abs(m0).max())
    np.testing.assert_allclose(m_phi, fd_phi, atol=1e-9 * np.abs(m0).max())
    assert np.all(np.linalg.eigvalsh(m0) > 0)


def test_halving_the_step_or_the_tolerance_moves_lift_below_a_tenth_of_a_percent(
    point_15_07,  # type: ignore[no-untyped-def]
) -> None:
    base = point_15_07.lift_g[0]
    for upd in ({"dynamics.steps_per_cycle": 512}, {"dynamics.periodic_tol": 5e-8}):
        cfg = default_config().with_updates({**SIM, **upd})
        b = evaluate_points(build_model(cfg), 15.0, 0.7, 0.5)
        assert abs(b.lift_g[0] / base - 1.0) < 1e-3, upd


def test_ratio_ends_behave_continuously(sim_model) -> None:  # type: ignore[no-untyped-def]
    b = evaluate_points(sim_model, [15.0] * 4, [0.0, 0.001, 0.999, 1.0], 0.5)
    # a flap throttle of 0.1 % cannot beat the crank's friction: the crank stands as at 0
    assert b.lift_g[1] == pytest.approx(b.lift_g[0], rel=2e-3)
    assert b.dynamics.rest_pitch_deg[0] == pytest.approx(b.dynamics.rest_pitch_deg[1])
    # the rotation motor at 0.1 % throttle barely adds to the passive rotor
    assert b.lift_g[2] == pytest.approx(b.lift_g[3], rel=2e-2)
    assert b.split.frequency_hz[2] == pytest.approx(b.split.frequency_hz[3], rel=2e-2)


def test_cli_point_and_simulate(tmp_path) -> None:  # type: ignore[no-untyped-def]
    runner = CliRunner()
    res = runner.invoke(
        app, ["point", "--power", "15", "--ratio", "0.7", "--dynamics", "simulated", "--json"]
    )
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    for key in POINT_KEYS:
        assert key in data
    assert data["converged"] is True and data["energy_balance_rel"] <= 1e-3
    plot = tmp_path / "cycle.png"
    res = runner.invoke(
        app, ["simulate", "--power", "15", "--ratio", "0.7", "--plot", str(plot), "--json"]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert set(doc) == {"point", "history"}
    assert tuple(doc["point"]) == POINT_KEYS
    assert tuple(doc["history"]) == HISTORY_KEYS
    n = len(doc["history"]["t_s"])
    assert n == default_config().dynamics.steps_per_cycle
    assert all(len(v) == n for v in doc["history"].values())
    assert plot.stat().st_size > 0
    bad = runner.invoke(app, ["point", "--power", "15", "--ratio", "0.7", "--dynamics", "x"])
    assert bad.exit_code == 2


def test_sweep_reports_the_emergent_mu_and_the_new_variables(sim_model) -> None:  # type: ignore[no-untyped-def]
    from hfwr.analysis.sweeps import solve_sweep, sweep_dataset

    sol = solve_sweep(sim_model, np.array([15.0]), np.array([0.0, 0.7]))
    ds = sweep_dataset(sol, sim_model.cfg)
    np.testing.assert_allclose(ds["mu"].values.ravel(), sol.batch.mu)
    for key in ("k_effective", "omega_ripple", "energy_balance_rel", "rest_pitch_deg"):
        assert key in ds
    assert np.isfinite(ds["rest_pitch_deg"].values[0, 0])
    assert np.isnan(ds["rest_pitch_deg"].values[0, 1])


def test_newton_settles_a_wing_stuck_at_the_section(point_15_07) -> None:  # type: ignore[no-untyped-def]
    """At 15 W, theta = 0.7 the wing rests on phi_max at the section: Newton solves the other
    unknowns to the last digits (before, the clipped pitch column made its Jacobian singular
    and the plain revolutions stopped at 8.6e-8 after 25 cycles)."""
    b = point_15_07
    d = b.dynamics
    assert d.state[0, 1] == pytest.approx(default_config().pitch.phi_max, abs=0.0)
    assert d.state[0, 2] == 0.0
    assert d.periodic_residual[0] < 1e-12
    assert d.cycles[0] <= 20  # transient, Newton's evaluations, the recorded cycle


def test_a_standing_crank_settles_to_the_same_state_with_or_without_the_spin_up_tolerance() -> None:
    """settle_tol ends the spin-up of a standing crank early; Newton reaches the steady state
    the whole settle_time_s would have reached, in fewer windows."""
    p, r = np.array([10.0, 30.0]), np.array([0.0, 0.0])
    cfg = default_config().with_updates(SIM)
    early = evaluate_points(build_model(cfg), p, r, 0.5)
    full = evaluate_points(build_model(cfg.with_updates({"dynamics.settle_tol": 0.0})), p, r,
                           0.5)
    for a_, b_ in ((early.lift_g, full.lift_g), (early.equilibrium.omega, full.equilibrium.omega),
                   (early.dynamics.rest_pitch_deg, full.dynamics.rest_pitch_deg)):
        np.testing.assert_allclose(a_, b_, rtol=1e-9)
    assert np.all(early.dynamics.periodic_residual < 1e-10)
    assert np.all(early.dynamics.cycles < full.dynamics.cycles)
