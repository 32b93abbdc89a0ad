"""Continuation (issue 16): grids solved wave by wave from solved neighbours, the spin-up
screen skipped only where a neighbour's torque was drag-like, repeated points solved once,
and the readings of `hfwr reproduce` in two processes; results as without them."""

from __future__ import annotations

import numpy as np

from hfwr.analysis.sweeps import MIN_WAVE, solve_grid
from hfwr.config import default_config
from hfwr.equilibrium import Drive, SolveRecord, WarmStarts
from hfwr.equilibrium.screen import SCREEN_EVERY, needs_screen, spin_up_screen
from hfwr.point import evaluate_points, merge_batches
from hfwr.readings import EvaluationCounter, build_model

CFG = default_config()


def _grid() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """8 powers x 5 ratios x 3 mu: waves along mu of 40 points (>= MIN_WAVE)."""
    return np.meshgrid(
        np.linspace(6.0, 27.0, 8),
        np.linspace(0.0, 0.8, 5),
        np.array([0.3, 0.4, 0.5]),
        indexing="ij",
    )


def test_a_grid_by_continuation_equals_its_points_solved_alone_with_fewer_evaluations() -> None:
    count = EvaluationCounter()
    model = build_model(CFG, counter=count)
    gp, gr, gm = _grid()
    assert gp[..., 0].size >= MIN_WAVE
    grid = solve_grid(model, gp, gr, gm, axis=2)
    n_grid = count.point_evaluations
    count.reset()
    alone = evaluate_points(model, gp.ravel(), gr.ravel(), gm.ravel())
    assert count.point_evaluations > n_grid
    np.testing.assert_array_equal(grid.status, alone.status)
    np.testing.assert_array_equal(grid.equilibrium.closure, alone.equilibrium.closure)
    for got, want in (
        (grid.equilibrium.omega, alone.equilibrium.omega),
        (grid.equilibrium.v_i, alone.equilibrium.v_i),
        (grid.lift_g, alone.lift_g),
        (grid.detail.means["c_z_up"], alone.detail.means["c_z_up"]),
    ):
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)
    # the screen ran on fewer points than one per point (the drag-like ones skipped it)
    rec = grid.equilibrium.record
    assert rec is not None and np.any(rec.screen_age > 0) and np.all(rec.screen_age < SCREEN_EVERY)


def test_narrow_waves_and_the_reference_path_are_solved_cold_in_one_batch() -> None:
    model = build_model(CFG)
    pp, rr = np.meshgrid([10.0, 15.0, 20.0], np.round(np.linspace(0, 1, 11), 10), indexing="ij")
    mu = np.full(pp.shape, 0.5)
    grid = solve_grid(model, pp, rr, mu, axis=1)  # waves of 3 points
    alone = evaluate_points(model, pp.ravel(), rr.ravel(), mu.ravel())
    np.testing.assert_array_equal(grid.equilibrium.omega, alone.equilibrium.omega)
    np.testing.assert_array_equal(grid.equilibrium.iterations, alone.equilibrium.iterations)
    ref = build_model(CFG.with_updates({"numerics.cold_start": "bracket"}))
    gp, gr, gm = _grid()
    by_grid = solve_grid(ref, gp, gr, gm, axis=2)
    np.testing.assert_array_equal(
        by_grid.equilibrium.omega,
        evaluate_points(ref, gp.ravel(), gr.ravel(), gm.ravel()).equilibrium.omega,
    )


def _solved(ratio: float) -> tuple[Drive, np.ndarray, np.ndarray]:
    """The drive and the solved (Omega, v_i) of one 15 W point at ``ratio``."""
    model = build_model(CFG)
    b = evaluate_points(model, 15.0, ratio, 0.5)
    rot = model.rotation_drive
    torque, limit, slope = rot.drive(b.split.throttle_rot)
    drive = Drive(
        b.split.frequency_hz, b.mu, torque, limit, np.array([np.nan]), torque_slope_nm_s=slope
    )
    return drive, b.equilibrium.omega, b.equilibrium.v_i


def test_the_screen_finds_a_static_wing_drag_like_and_a_flapping_driven_rotor_not() -> None:
    """A wing that does not flap has Q = q Omega^2 (drag-like: no earlier crossing); the
    passive rotor at ratio 1, turned by flapping alone, has Q < 0 below its root."""
    model = build_model(CFG)
    friction = CFG.motors.friction_torque_nm
    for ratio, drag in ((0.0, True), (1.0, False)):
        drive, om, v = _solved(ratio)
        passes, drag_like = spin_up_screen(model, drive, om, v, friction)
        assert bool(drag_like[0]) is drag
        assert bool(passes[0]) or not drag


def test_a_screen_is_skipped_only_where_the_neighbour_allows_it() -> None:
    n = 5
    drive = Drive(
        f=np.full(n, 10.0),
        mu=np.full(n, 0.5),
        torque_fit_nm=np.array([0.05, 0.05, 0.0, 0.05, 0.05]),
        power_limit_w=np.full(n, np.inf),
        omega_prescribed=np.full(n, np.nan),
        torque_slope_nm_s=np.array([0.0, 0.0, 0.0, 4e-4, 4e-4]),
    )
    omega0 = np.array([100.0, 100.0, 100.0, 50.0, 120.0])  # the DC line: 0.03 and 0.002 N m
    assert np.all(needs_screen(drive, omega0, None))  # cold: every point
    rec = SolveRecord.empty(n)
    rec.drag_like[:] = True
    rec.screen_age[:] = [0, SCREEN_EVERY - 1, 0, 0, 0]
    # fresh drag-like verdict: skip; too old; motor off (passive); DC line within 20 % of 0
    assert needs_screen(drive, omega0, rec).tolist() == [False, True, True, False, True]
    rec.drag_like[0] = False
    assert needs_screen(drive, omega0, rec)[0]


def test_warm_starts_hold_each_points_last_solution() -> None:
    model = build_model(CFG)
    b = evaluate_points(model, [12.0, 18.0, 24.0], [0.2, 0.5, 0.7], 0.5)
    warm = WarmStarts(3)
    assert warm.get(np.arange(3)) is None
    warm.put(np.array([2, 0, 1]), b.warm_start())
    got = warm.get(np.array([1, 2]))
    assert got is not None and got.retry is not None and got.record is not None
    np.testing.assert_array_equal(got.omega, b.equilibrium.omega[[2, 0]])
    # the retry start is the same point without its record (the path without continuation)
    assert got.retry.record is None
    np.testing.assert_array_equal(got.retry.omega, got.omega)


def test_a_repeated_point_is_solved_once_with_the_same_result() -> None:
    count = EvaluationCounter()
    model = build_model(CFG, counter=count)
    p, r = np.array([15.0, 20.0, 15.0, 15.0]), np.array([0.6, 0.3, 0.6, 0.6])
    b = evaluate_points(model, p, r, 0.5)
    n_rep = count.point_evaluations
    count.reset()
    u = evaluate_points(model, p[:2], r[:2], 0.5)
    assert count.point_evaluations == n_rep  # two points' work, not four
    for i, j in ((0, 0), (1, 1), (2, 0), (3, 0)):
        assert b.equilibrium.omega[i] == u.equilibrium.omega[j]
        assert b.lift_g[i] == u.lift_g[j]
        np.testing.assert_array_equal(b.detail.c_z[i], u.detail.c_z[j])


def test_merge_batches_puts_the_waves_back_in_grid_order() -> None:
    model = build_model(CFG)
    p = np.array([10.0, 14.0, 18.0, 22.0])
    b = evaluate_points(model, p, 0.4, 0.5)
    parts = [
        evaluate_points(model, p[[3, 1]], 0.4, 0.5),
        evaluate_points(model, p[[0, 2]], 0.4, 0.5),
    ]
    m = merge_batches(parts, [np.array([3, 1]), np.array([0, 2])])
    np.testing.assert_array_equal(m.split.power_w, p)
    np.testing.assert_array_equal(m.equilibrium.omega, b.equilibrium.omega)
    np.testing.assert_array_equal(m.detail.c_x, b.detail.c_x)
    assert m.rot_cap_name == b.rot_cap_name


def test_readings_in_two_processes_equal_the_readings_in_one() -> None:
    from hfwr.output.runs import READINGS, run_readings

    pick = {k: READINGS[k] for k in ("one-pass-rest-max", "one-pass")}
    one = run_readings(CFG, pick, workers=1)
    two = run_readings(CFG, pick, workers=2)
    assert list(two) == list(pick)
    for k in pick:
        assert one[k].sweep.identical(two[k].sweep)
        assert one[k].optimum == two[k].optimum
        assert one[k].targets == two[k].targets
        assert one[k].decomposition == two[k].decomposition


def test_the_mu_fixed_point_with_records_and_predictor_equals_it_from_bare_starts() -> None:
    """solve_sweep under the self-consistent-printed reading: carrying each point's record,
    the secant start in its own mu and the reused last batch (the default) against bare
    (Omega, v_i) starts: the same mu and equilibria, with fewer evaluations."""
    from hfwr.analysis.sweeps import solve_sweep

    cfg = default_config().with_updates(
        {"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"}
    )
    powers, ratios = np.array([10.0, 20.0]), np.round(np.linspace(0, 1, 11), 10)
    work = {}
    sols = {}
    for carry in (True, False):
        counter = EvaluationCounter()
        sols[carry] = solve_sweep(
            build_model(cfg, counter=counter), powers, ratios, carry_records=carry
        )
        work[carry] = counter.point_evaluations
    new, old = sols[True], sols[False]
    assert new.mu_solution is not None and old.mu_solution is not None
    assert new.mu_solution.converged and old.mu_solution.converged
    np.testing.assert_allclose(new.mu_kinematic, old.mu_kinematic, rtol=1e-12, atol=0)
    # the result's points were solved at the solved mu
    np.testing.assert_array_equal(new.batch.mu, new.mu_kinematic.ravel())
    np.testing.assert_allclose(
        new.batch.equilibrium.omega, old.batch.equilibrium.omega, rtol=1e-9, atol=0
    )
    np.testing.assert_allclose(new.batch.cf_up, old.batch.cf_up, rtol=1e-9, atol=0)
    assert work[True] < 0.8 * work[False], work
