"""Issue 13 phase 2: the new physics in every output.

- the figure of merit and the Reynolds range are keys of ``hfwr point --json`` and sweep
  variables (FM = 1 for the ideal rotor through those keys);
- with ``[aero] rotational_circulation`` / ``added_mass`` on the unsteady forces enter the
  cycle loads (and vanish where the wing does not pitch);
- the cycle detail holds the Reynolds range and the hinge moment, under both wing dynamics;
- the simulated reading continues a limit cycle from a solved neighbour (WarmStart.state).
"""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hfwr
from hfwr.cli import app
from hfwr.config import default_config
from hfwr.equilibrium import WarmStart, WarmStarts
from hfwr.loads import cycle_detail, cycle_loads
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.figure_of_merit import figure_of_merit
from hfwr.point import evaluate_points
from hfwr.readings import build_model

PROTOTYPE = Path(str(resources.files("hfwr") / "data" / "prototype.toml"))


def _config_file(tmp_path: Path, polar: str) -> Path:
    text = PROTOTYPE.read_text("utf-8").replace('polar = "dickinson"', f'polar = "{polar}"', 1)
    assert f'polar = "{polar}"' in text
    path = tmp_path / f"{polar}.toml"
    path.write_text(text, "utf-8")
    return path


def _point_json(*args: str) -> dict:
    res = CliRunner().invoke(app, ["point", *args, "--json"])
    assert res.exit_code == 0, res.output
    return dict(json.loads(res.stdout))


def test_the_ideal_rotor_has_a_figure_of_merit_of_one_through_the_point_json(tmp_path):
    """Issue 13's done-when, now through the JSON key: the linear polar without drag (the
    prototype's cd0_linear = 0), a pure rotor."""
    out = _point_json("--power", "15", "--ratio", "0", "--config", str(_config_file(tmp_path,
                                                                                    "linear")))
    assert out["converged"] and out["frequency_hz"] == 0.0
    assert out["figure_of_merit"] == pytest.approx(1.0, abs=1e-9)
    assert 0.0 < out["reynolds_min"] < out["reynolds_max"]
    # the JSON's FM is the physics function of the point's own lift and shaft powers
    cfg = default_config()
    area = discretise(cfg.geometry).disc_area
    shaft = out["power_rot_aero_w"] + out["power_flap_drive_w"]
    assert out["figure_of_merit"] == pytest.approx(
        float(figure_of_merit(out["lift_n"], shaft, 1.225, area)), rel=1e-12
    )


def test_neuralfoil_point_reports_figure_of_merit_and_reynolds_range(tmp_path):
    """Issue 13's done-when on the prototype with the NeuralFoil flat plate (phase 1
    measured FM = 0.477 over Re 3.2e4-1.41e5, 237 g at 15 W)."""
    out = _point_json("--power", "15", "--ratio", "0", "--config",
                      str(_config_file(tmp_path, "neuralfoil")))
    assert 0.2 < out["figure_of_merit"] < 0.8
    assert out["figure_of_merit"] == pytest.approx(0.477, abs=0.005)
    assert out["reynolds_min"] == pytest.approx(3.2e4, rel=0.02)
    assert out["reynolds_max"] == pytest.approx(1.41e5, rel=0.02)
    assert out["lift_g"] == pytest.approx(237.3, rel=0.005)


def test_sweeps_carry_the_figure_of_merit_and_the_reynolds_range():
    cfg = default_config().with_updates({"aero.polar": "linear"})
    ds = hfwr.sweep(cfg, powers=[10.0, 20.0], ratios=[0.0, 0.5])
    for name in ("figure_of_merit", "reynolds_min", "reynolds_max"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
    assert np.allclose(ds["figure_of_merit"].sel(ratio=0.0).values, 1.0, atol=1e-9)
    assert np.all(ds["figure_of_merit"].sel(ratio=0.5).values < 1.0)
    assert np.all(ds["reynolds_min"].values < ds["reynolds_max"].values)
    assert "shaft-power based" in ds["figure_of_merit"].attrs["long_name"]


def _state(model, ratio: float):
    b = evaluate_points(model, 15.0, ratio, 0.5)
    return b.split.frequency_hz, b.mu, b.equilibrium.omega, b.equilibrium.v_i


@pytest.mark.parametrize("switch", ["aero.rotational_circulation", "aero.added_mass"])
def test_the_unsteady_terms_enter_the_cycle_loads(switch):
    base = build_model(default_config())
    on = build_model(default_config().with_updates({switch: True}))
    f, mu, om, vi = _state(base, 0.5)
    off_l, on_l = cycle_loads(base, f, mu, om, vi), cycle_loads(on, f, mu, om, vi)
    for name in ("thrust_n", "torque_nm", "flap_power_w"):
        assert not np.allclose(getattr(on_l, name), getattr(off_l, name), rtol=1e-6), name
    # a static wing (f = 0) neither pitches nor flaps: nothing changes, bit for bit
    f0, mu0, om0, vi0 = _state(base, 0.0)
    a, b = cycle_loads(base, f0, mu0, om0, vi0), cycle_loads(on, f0, mu0, om0, vi0)
    assert np.array_equal(a.thrust_n, b.thrust_n) and np.array_equal(a.torque_nm, b.torque_nm)


def test_the_rotational_force_follows_the_pitch_axis():
    """C_rot = pi (0.75 - x0): the rotational term vanishes for an axis at 3/4 chord."""
    cfg = default_config().with_updates({"geometry.pitch_axis_frac": 0.75})
    base, on = build_model(cfg), build_model(cfg.with_updates({"aero.rotational_circulation":
                                                               True}))
    f, mu, om, vi = _state(base, 0.5)
    a, b = cycle_loads(base, f, mu, om, vi), cycle_loads(on, f, mu, om, vi)
    assert np.allclose(a.thrust_n, b.thrust_n, rtol=1e-13, atol=0.0)


def test_the_detail_holds_the_reynolds_range_and_the_hinge_moment():
    model = build_model(default_config())
    f, mu, om, vi = _state(model, 0.5)
    d = cycle_detail(model, f, mu, om, vi)
    n = model.n_samples
    assert d.hinge_moment is not None and d.hinge_moment.shape == (1, 2 * n)
    assert d.re_min is not None and d.re_max is not None and d.re_min[0] < d.re_max[0]
    # Re = |W| c / nu over elements and samples, from the detail's own velocities
    nu = model.cfg.environment.kinematic_viscosity_m2_s
    op = hfwr.operating_point(model.cfg, 15.0, 0.5)
    assert op.reynolds_max == pytest.approx(float(d.re_max[0]), rel=1e-12)
    assert op.hinge_moment_nm is not None
    assert np.allclose(op.hinge_moment_nm, d.hinge_moment[0], rtol=1e-12)
    assert nu == pytest.approx(1.7894e-5 / 1.225)
    # the Dickinson centre of pressure lies ahead of the quarter-chord axis below 44 deg, so
    # the static wing's moment about it is nose-up (docs/model.md, "Centre of pressure")
    f0, mu0, om0, vi0 = _state(model, 0.0)
    assert np.all(cycle_detail(model, f0, mu0, om0, vi0).hinge_moment > 0.0)


def test_warm_starts_carry_a_readings_own_state():
    ws = WarmStarts(4)
    state = np.arange(12.0).reshape(4, 3)
    ws.put(np.arange(4), WarmStart(np.ones(4), np.ones(4), np.ones(4), state=state))
    got = ws.get(np.array([3, 1]))
    assert got is not None and got.state is not None
    assert np.array_equal(got.state, state[[3, 1]])
    assert got.retry is not None and np.array_equal(got.retry.state, state[[3, 1]])
    assert np.array_equal(got.sub(np.array([1])).state, state[[1]])
    assert WarmStarts(2).get(np.arange(2)) is None


@pytest.fixture(scope="module")
def simulated():
    return build_model(default_config().with_updates({"readings.wing_dynamics": "simulated"}))


def test_simulated_points_report_the_figure_of_merit_and_the_reynolds_range(simulated):
    op = hfwr.operating_point(simulated.cfg, 15.0, 0.7, model=simulated)
    s = op.summary()
    assert s["converged"] and 0.0 < s["figure_of_merit"] < 1.0
    assert 0.0 < s["reynolds_min"] < s["reynolds_max"]
    assert op.hinge_moment_nm is not None and op.hinge_moment_nm.shape == op.s.shape


def test_a_simulated_point_continues_its_neighbours_limit_cycle(simulated):
    """From a neighbour's WarmStart (its state) the point at a nearby power finds the same
    limit cycle as from rest, with fewer revolutions (no transient)."""
    near = evaluate_points(simulated, 15.0, 0.6, 0.5)
    cold = evaluate_points(simulated, 15.5, 0.6, 0.5)
    warm = evaluate_points(simulated, 15.5, 0.6, 0.5, guess=near.warm_start())
    assert near.dynamics.state is not None and near.dynamics.state[0, 5] == 1.0
    assert bool(warm.equilibrium.converged[0]) and bool(cold.equilibrium.converged[0])
    assert float(warm.lift_g[0]) == pytest.approx(float(cold.lift_g[0]), rel=1e-5)
    assert float(warm.mu[0]) == pytest.approx(float(cold.mu[0]), abs=1e-5)
    assert int(warm.dynamics.cycles[0]) < int(cold.dynamics.cycles[0])
    assert math.isfinite(float(warm.efficiency_g_per_w[0]))


def test_the_constant_lift_efficiency_carries_the_figure_of_merit_and_the_reynolds_range():
    """Eq 26's dataset records FM and the Reynolds range at each solved power: the ideal
    rotor (linear polar without drag) has FM = 1 at every lift target, a flapping one less."""
    cfg = default_config().with_updates({"aero.polar": "linear"})
    ds = hfwr.efficiency(cfg, lifts=[30.0, 40.0], ratios=[0.0, 0.5]).dataset
    for name in ("figure_of_merit", "reynolds_min", "reynolds_max"):
        assert ds[name].attrs["units"] == "1" and ds[name].dims == ("lift", "ratio")
    assert np.allclose(ds["figure_of_merit"].sel(ratio=0.0).values, 1.0, rtol=0, atol=1e-9)
    assert np.all(ds["figure_of_merit"].sel(ratio=0.5).values < 0.95)
    assert np.all(0.0 < ds["reynolds_min"].values)
    assert np.all(ds["reynolds_min"].values < ds["reynolds_max"].values)
    # more lift needs a faster rotor: the largest Reynolds number grows with the target
    re = ds["reynolds_max"].sel(ratio=0.0).values
    assert re[1] > re[0]
