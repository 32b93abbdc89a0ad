"""The flap drive's load (aerodynamic plus wing inertia, readings.flap_inertia) and the
load-driven flapping frequency (readings.flap_frequency = "load" / "auto" under "dc").

Independent references:
- the flap acceleration is the time derivative of the flap rate (central differences);
- with the air taken away (density 1e-12) and the rotor held still, the "dissipated" drive
  power is the positive work of accelerating the wing: per stroke 1/2 I_b beta_dot_max^2,
  so P = n_wings f 1/2 I_b (beta_dot_up,max^2 + beta_dot_down,max^2), I_b = sum m_e r_e^2;
- a static centrifugal check: the inertial moment of a wing held at beta in a rotor turning
  at Omega is Omega^2 sin(beta) (e S_b + I_b cos(beta)) (hand formula of the point masses);
- the three-unknown Newton (Omega, v_i, f) equals the bracketing reference (f by a root find
  around every equilibrium) over a grid that includes passive rotors (ratio 1).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfwr.config import default_config
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.kinematics import flap_acceleration, flap_rate
from hfwr.point import evaluate_points
from hfwr.readings import build_model

CFG = default_config()
DC = CFG.with_updates({"readings.motor_model": "dc"})
BA = math.radians(17.5)


@settings(max_examples=60, deadline=None)
@given(
    mu=st.floats(0.1, 0.9),
    f=st.floats(1.0, 60.0),
    u=st.floats(0.05, 0.95),
    down=st.booleans(),
    reading=st.sampled_from(["periodic", "paper"]),
)
def test_flap_acceleration_is_derivative_of_flap_rate(
    mu: float, f: float, u: float, down: bool, reading: str
) -> None:
    s = mu + u * (1.0 - mu) if down else u * mu
    h = 1e-6
    per = reading == "periodic"
    fd = (
        float(flap_rate(s + h, f, mu, BA, periodic=per))
        - float(flap_rate(s - h, f, mu, BA, periodic=per))
    ) / (2 * h / f)
    acc = float(flap_acceleration(s, f, mu, BA, periodic=per))
    assert acc == pytest.approx(fd, rel=1e-5, abs=1e-6 * f * f)


def test_blade_inertia_by_hand() -> None:
    g = CFG.geometry
    b = discretise(g)
    n, span = g.n_elements, g.span_m
    r = [(i + 0.5) * span / n for i in range(n)]
    m_e = g.wing_mass_kg / n  # constant chord: equal element masses
    assert b.flap_inertia_kg_m2 == pytest.approx(sum(m_e * x * x for x in r), rel=1e-13)
    assert b.flap_first_moment_kg_m == pytest.approx(sum(m_e * x for x in r), rel=1e-13)
    # the continuum limits m L^2 / 3 and m L / 2, to the midpoint rule's 1 / (4 n^2)
    assert b.flap_inertia_kg_m2 == pytest.approx(
        g.wing_mass_kg * span**2 / 3, rel=1.01 / (4 * n * n)
    )
    assert b.flap_first_moment_kg_m == pytest.approx(g.wing_mass_kg * span / 2, rel=1e-14)


def _vacuum(inertia: str, n: int = 400) -> object:
    return build_model(
        CFG.with_updates(
            {
                "environment.air_density_kg_m3": 1e-12,
                "readings.flap_inertia": inertia,
                "readings.inflow": "none",
                "numerics.samples_per_stroke": n,
            }
        )
    )


@pytest.mark.parametrize("mu", [0.3, 0.5, 0.7])
def test_dissipated_inertial_power_in_vacuum_is_the_kinetic_energy_per_stroke(mu: float) -> None:
    from hfwr.loads import cycle_loads

    model = _vacuum("dissipated")
    f = 15.0
    loads = cycle_loads(model, np.array([f]), np.array([mu]), np.array([0.0]), np.array([0.0]))
    i_b = model.blade.flap_inertia_kg_m2  # type: ignore[attr-defined]
    ba = CFG.flap.beta_amp
    up, down = math.pi * ba * f / mu, math.pi * ba * f / (1 - mu)
    hand = CFG.geometry.n_wings * f * 0.5 * i_b * (up**2 + down**2)
    assert float(loads.flap_drive_w[0]) == pytest.approx(hand, rel=2e-4)
    assert abs(float(loads.flap_power_w[0])) < 1e-9 * hand  # no air, no aerodynamic power
    # recovered: the inertia returns its energy, the drive delivers only the air's share
    rec = cycle_loads(
        _vacuum("recovered"), np.array([f]), np.array([mu]), np.array([0.0]), np.array([0.0])
    )
    assert float(rec.flap_drive_w[0]) == float(rec.flap_power_w[0])


def test_centrifugal_moment_by_hand() -> None:
    """A wing held still at beta (f -> 0 is static, so probe through the inertial power at
    low f): compare the drive power's centrifugal part with the point-mass hand formula."""
    from hfwr.loads import cycle_loads

    # no wing acceleration term at this f is negligible against Omega^2: f = 0.01 Hz,
    # Omega = 200 rad/s; the upstroke's positive work is the potential-energy rise
    # U(beta_max) - U(beta_min), U = Omega^2 (1/2 I_b sin^2 beta - e S_b cos beta), per cycle
    model = _vacuum("dissipated", n=800)
    f, om = 0.01, 200.0
    loads = cycle_loads(model, np.array([f]), np.array([0.5]), np.array([om]), np.array([0.0]))
    b = model.blade  # type: ignore[attr-defined]
    e, i_b, s_b = b.hinge_offset, b.flap_inertia_kg_m2, b.flap_first_moment_kg_m

    def u(beta: float) -> float:
        return om**2 * (0.5 * i_b * math.sin(beta) ** 2 - e * s_b * math.cos(beta))

    lo = CFG.flap.beta_init - CFG.flap.beta_amp
    hi = CFG.flap.beta_init + CFG.flap.beta_amp
    # beta from 10 to 45 deg: U rises monotonically, so its positive work is U(hi) - U(lo)
    hand = CFG.geometry.n_wings * f * (u(hi) - u(lo))
    assert float(loads.flap_drive_w[0]) == pytest.approx(hand, rel=1e-3)


# --------------------------------------------------------------------------- load-driven f


def test_auto_follows_the_motor_model() -> None:
    b_fit = evaluate_points(build_model(CFG), 15.0, 0.6, 0.5)
    b_dc = evaluate_points(build_model(DC), 15.0, 0.6, 0.5)
    assert CFG.readings.flap_frequency == "auto"
    assert b_fit.split.frequency_hz[0] == pytest.approx(0.2 * b_fit.split.throttle_flap[0])
    assert b_dc.split.frequency_hz[0] != pytest.approx(b_dc.split.throttle_flap[0] * 0.2, rel=0.05)
    # "dc" with Eq 18's frequency is still available
    b_dc_fit = evaluate_points(
        build_model(DC.with_updates({"readings.flap_frequency": "fit"})), 15.0, 0.6, 0.5
    )
    assert b_dc_fit.split.frequency_hz[0] == pytest.approx(0.2 * b_dc_fit.split.throttle_flap[0])


GRID_P = np.array([3.0, 8.0, 15.0, 15.0, 22.0, 12.0, 18.0, 6.0, 25.0, 10.0])
GRID_R = np.array([0.05, 0.3, 0.5, 1.0, 0.8, 0.95, 1.0, 0.6, 0.2, 0.99])


@pytest.mark.parametrize("inertia", ["dissipated", "recovered"])
def test_newton_on_three_unknowns_equals_the_bracketing_reference(inertia: str) -> None:
    cfg = DC.with_updates({"readings.flap_inertia": inertia})
    newton = evaluate_points(build_model(cfg), GRID_P, GRID_R, 0.5)
    ref = evaluate_points(
        build_model(cfg.with_updates({"numerics.cold_start": "bracket"})), GRID_P, GRID_R, 0.5
    )
    assert np.array_equal(newton.feasible, ref.feasible)
    np.testing.assert_allclose(newton.split.frequency_hz, ref.split.frequency_hz, rtol=1e-8)
    np.testing.assert_allclose(newton.equilibrium.omega, ref.equilibrium.omega, rtol=1e-7)
    np.testing.assert_allclose(newton.lift_g, ref.lift_g, rtol=1e-7)
    # the passive rotors (ratio 1) turn, driven by flapping alone
    passive = GRID_R == 1.0
    assert np.all(newton.equilibrium.closure[passive] == "passive")
    assert np.all(newton.equilibrium.omega[passive] > 1.0)


def test_load_driven_f_balances_the_crank_and_conserves_energy() -> None:
    from hfwr.physics.motor import motors_from_config, operate

    b = evaluate_points(build_model(DC), GRID_P, GRID_R, 0.5)
    ok = b.feasible & (b.split.throttle_flap > 0)
    assert ok.sum() >= 8
    fm = motors_from_config(DC.motor)["flap"]
    w = 2 * np.pi * b.split.frequency_hz[ok]
    st_ = operate(fm, b.split.throttle_flap[ok], omega_rad_s=w)
    # the motor's torque at the crank speed is the cycle-mean load torque
    np.testing.assert_allclose(
        st_.torque_nm, b.equilibrium.loads.flap_drive_w[ok] / w, rtol=1e-7, atol=1e-10
    )
    # energy: air + dissipated inertia <= shaft power = drive load <= electrical draw
    assert np.all(b.power_flap_aero_w[ok] <= b.equilibrium.loads.flap_drive_w[ok] + 1e-12)
    assert np.all(b.equilibrium.loads.flap_drive_w[ok] <= b.power_flap_electrical_w[ok])
    np.testing.assert_allclose(b.power_flap_electrical_w[ok], st_.power_electrical_w, rtol=1e-12)


def test_more_wing_mass_flaps_slower() -> None:
    """Monotone in the inertial load: a heavier wing costs more drive power per cycle, so the
    same flap motor settles at a lower frequency (dissipated reading)."""
    fs = []
    for mass in (0.0, 0.8e-3, 3e-3):
        cfg = DC.with_updates({"geometry.wing_mass_kg": mass})
        fs.append(float(evaluate_points(build_model(cfg), 15.0, 0.8, 0.5).split.frequency_hz[0]))
    assert fs[0] > fs[1] > fs[2] > 0
    # with no mass both readings agree
    rec = DC.with_updates({"geometry.wing_mass_kg": 0.0, "readings.flap_inertia": "recovered"})
    f_rec = float(evaluate_points(build_model(rec), 15.0, 0.8, 0.5).split.frequency_hz[0])
    assert f_rec == pytest.approx(fs[0], rel=0.05)  # clipping negative air power aside


def test_ratio_zero_and_one_under_dc() -> None:
    b = evaluate_points(build_model(DC), [15.0, 15.0], [0.0, 1.0], 0.5)
    assert b.split.frequency_hz[0] == 0.0 and b.power_flap_electrical_w[0] == 0.0
    assert b.power_rot_electrical_w[1] == 0.0 and b.split.frequency_hz[1] > 0
    assert np.all(b.feasible)


def test_energy_flows_electrical_to_losses_to_shaft_to_air_at_every_point() -> None:
    """Under "dc" the sweep reports each motor's shaft power and losses; they add up to its
    electrical draw, the rotation shaft power is the rotor's Omega (Q + friction) (0 when the
    drive freewheels), and the flap shaft power is the flap drive's load."""
    from hfwr.analysis import sweep

    ds = sweep(DC, [6.0, 15.0, 24.0], np.linspace(0.0, 1.0, 6))
    parts = ("power_shaft_w", "loss_copper_w", "loss_brush_w", "loss_no_load_w", "loss_gear_w")
    for m in ("rot", "flap"):
        total = sum(ds[f"{m}_motor_{k}"] for k in parts)
        np.testing.assert_allclose(total, ds[f"power_{m}_electrical_w"], rtol=1e-12, atol=1e-12)
        for k in parts:
            assert float(ds[f"{m}_motor_{k}"].min()) >= 0.0
    driving = ds.closure == "dc"
    assert int(driving.sum()) >= 6
    np.testing.assert_allclose(
        ds.rot_motor_power_shaft_w.where(driving, 0.0),
        ds.power_rot_aero_w.where(driving, 0.0),
        rtol=1e-12,
        atol=1e-12,
    )
    overrun = (ds.closure == "overrun") | (ds.closure == "passive")
    assert float(ds.rot_motor_power_shaft_w.where(overrun, 0.0).max()) == 0.0
    np.testing.assert_allclose(
        ds.flap_motor_power_shaft_w, ds.power_flap_drive_w, rtol=1e-9, atol=1e-12
    )
    # the fit reading carries no DC energy flow (and no NaN columns in its place)
    fit = sweep(CFG, [15.0], [0.0, 0.5])
    assert not any(v.startswith(("rot_motor_", "flap_motor_")) for v in fit.data_vars)


def test_cli_motor_model_option_on_point_and_sweep(tmp_path: object) -> None:
    """--motor-model dc on point and sweep equals a configuration with readings.motor_model dc,
    and a bad value is one line naming the field (exit 2)."""
    import json
    from pathlib import Path

    from typer.testing import CliRunner

    from hfwr.cli import app

    runner = CliRunner()
    cfg_file = Path(str(tmp_path)) / "dc.toml"
    cfg_file.write_text('[readings]\nmotor_model = "dc"\n')
    a = runner.invoke(app, ["point", "-p", "15", "-r", "0.6", "--motor-model", "dc", "--json"])
    b = runner.invoke(app, ["point", "-p", "15", "-r", "0.6", "-c", str(cfg_file), "--json"])
    assert a.exit_code == 0 and b.exit_code == 0, a.stderr + b.stderr
    pa, pb = json.loads(a.stdout), json.loads(b.stdout)
    assert pa == pb
    assert pa["frequency_hz"] != pytest.approx(0.2 * pa["throttle_flap"], rel=0.05)
    assert pa["power_flap_drive_w"] <= pa["power_flap_electrical_w"]
    s = runner.invoke(
        app, ["sweep", "-p", "15", "--ratios", "0,0.6", "--motor-model", "dc", "--json"]
    )
    assert s.exit_code == 0, s.stderr
    pts = json.loads(s.stdout)["points"]
    assert pts[1]["frequency_hz"] == pytest.approx(pa["frequency_hz"], rel=1e-9)
    bad = runner.invoke(app, ["sweep", "-p", "15", "--motor-model", "ac", "--json"])
    assert bad.exit_code == 2
    lines = [ln for ln in bad.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "readings.motor_model" in lines[0]


def test_energy_checks_name_the_motor_and_its_cap() -> None:
    """A shaft or flap load above what the motor gives makes the point infeasible, with the
    need and the cap in the reason: eta*P under the fits, the DC draw under "dc"."""
    cfg = CFG
    b = evaluate_points(build_model(cfg), [5.0, 20.0], [0.2, 0.5], 0.5, omega=[400.0, np.nan])
    assert not b.feasible[0] and b.feasible[1]
    cap = cfg.motors.efficiency * float(b.split.power_rot_w[0])
    assert b.reason[0] == (
        f"rotor needs {float(b.power_rot_aero_w[0]):.3g} W of shaft power, more than the "
        f"rotation motor gives, eta*P_rot = {cap:.3g} W"
    )
    d = evaluate_points(build_model(DC), 5.0, 0.2, 0.5, omega=400.0)
    assert d.reason[0].endswith(f"its DC draw = {float(d.power_rot_electrical_w[0]):.3g} W")
    weak = CFG.with_updates({"motors.efficiency": 0.01})
    w = evaluate_points(build_model(weak), 25.0, 0.99, 0.5)
    cap_f = 0.01 * float(w.split.power_flap_w[0])
    need = float(w.equilibrium.loads.flap_drive_w[0])
    assert need > cap_f
    assert w.reason[0] == (
        f"flapping needs {need:.3g} W, more than the flap motor gives, eta*P_flap = {cap_f:.3g} W"
    )
