"""Readings as strategies (hfwr.readings): one registry per family, resolved once by
build_model, and no reading string compared anywhere else."""

from __future__ import annotations

import re
import typing
from pathlib import Path

import numpy as np
import pytest

from hfwr.config import Readings, default_config
from hfwr.errors import ConfigError
from hfwr.physics import kinematics
from hfwr.point import evaluate_points
from hfwr.readings import (
    AUTO,
    REGISTRIES,
    DCRotationDrive,
    Eq18Flapping,
    EvaluationCounter,
    FitRotationDrive,
    KinematicCoupling,
    LoadFlapping,
    MomentumInflow,
    NoInflow,
    WeightCoupling,
    build_model,
    resolve_readings,
    wing_motion,
)

SRC = Path(__file__).resolve().parents[1] / "src" / "hfwr"
# families whose field on the Model differs from the config field's name
MODEL_FIELD = {"readings.motor_model": "rotation_drive"}


@pytest.mark.parametrize("field", sorted(REGISTRIES))
def test_each_registry_rejects_unknown_names(field: str) -> None:
    with pytest.raises(ConfigError) as err:
        REGISTRIES[field].get("no-such-reading")
    msg = str(err.value)
    assert msg.startswith(f"{field} = 'no-such-reading': must be one of ")
    assert all(repr(n) in msg for n in REGISTRIES[field].names)


@pytest.mark.parametrize("field", sorted(REGISTRIES))
def test_every_configurable_name_has_a_strategy(field: str) -> None:
    """Each value the config accepts resolves (``auto`` through the rotation drive)."""
    options = set(typing.get_args(Readings.model_fields[field.split(".")[1]].annotation))
    assert options - {AUTO} == set(REGISTRIES[field].names)


@pytest.mark.parametrize("field", sorted(REGISTRIES))
def test_build_model_resolves_each_reading(field: str) -> None:
    for name in REGISTRIES[field].names:
        model = build_model(default_config().with_updates({field: name}))
        attr = MODEL_FIELD.get(field, field.split(".")[1])
        strategy = getattr(model, attr)
        assert type(strategy) is REGISTRIES[field].get(name)
        assert strategy.name == name


@pytest.mark.parametrize(
    ("motor", "flap", "want"),
    [
        ("fit", "auto", Eq18Flapping),
        ("dc", "auto", LoadFlapping),
        ("dc", "fit", Eq18Flapping),
        ("fit", "load", LoadFlapping),
    ],
)
def test_building_the_model_resolves_auto(motor: str, flap: str, want: type) -> None:
    cfg = default_config().with_updates(
        {"readings.motor_model": motor, "readings.flap_frequency": flap}
    )
    model = build_model(cfg)
    assert type(model.flap_frequency) is want
    assert model.flap_frequency.from_load is (want is LoadFlapping)
    assert type(resolve_readings(cfg).flap_frequency) is want


def test_capabilities_replace_the_strings() -> None:
    m = build_model(default_config())
    assert isinstance(m.rotation_drive, FitRotationDrive)
    assert not m.rotation_drive.conserves_energy and m.rotation_drive.cap_name == "eta*P_rot"
    assert isinstance(m.mu_coupling, WeightCoupling) and not m.mu_coupling.self_consistent
    assert isinstance(m.inflow, MomentumInflow) and m.inflow.solved
    dc = build_model(
        default_config().with_updates(
            {
                "readings.motor_model": "dc",
                "readings.mu_coupling": "kinematic",
                "readings.inflow": "none",
            }
        )
    )
    assert isinstance(dc.rotation_drive, DCRotationDrive) and dc.rotation_drive.conserves_energy
    assert dc.rotation_drive.cap_name == dc.flap_frequency.cap_name == "its DC draw"
    assert isinstance(dc.mu_coupling, KinematicCoupling) and dc.mu_coupling.self_consistent
    assert isinstance(dc.inflow, NoInflow) and not dc.inflow.solved
    np.testing.assert_array_equal(dc.inflow.residual(np.array([1.0, 2.0]), np.ones(2)), 0.0)
    # the two couplings name the [cycle] parameter lift data cannot fit, each the other's
    assert {m.mu_coupling.unfittable_parameter, dc.mu_coupling.unfittable_parameter} == {
        "mu_factor",
        "mu_fixed",
    }


def test_the_counter_is_passed_in_and_counts_the_cycle_evaluations() -> None:
    cfg = default_config()
    counter = EvaluationCounter()
    model = build_model(cfg, counter=counter)
    evaluate_points(model, [12.0, 15.0], [0.3, 0.7], 0.5)
    n_el, n_t = model.blade.r.size, 2 * model.n_samples
    assert counter.point_evaluations > 2
    assert counter.sample_evaluations == counter.point_evaluations * n_el * n_t
    # evaluations with exact derivatives (Newton) count as one each, and are tallied apart
    assert 0 < counter.tangent_point_evaluations < counter.point_evaluations
    assert counter.tangent_sample_evaluations == counter.tangent_point_evaluations * n_el * n_t
    counter.reset()
    assert counter.as_dict() == {
        "point_evaluations": 0,
        "sample_evaluations": 0,
        "tangent_point_evaluations": 0,
        "tangent_sample_evaluations": 0,
    }
    # a model without a counter evaluates the same numbers
    plain = evaluate_points(build_model(cfg), [12.0, 15.0], [0.3, 0.7], 0.5)
    again = evaluate_points(model, [12.0, 15.0], [0.3, 0.7], 0.5)
    np.testing.assert_array_equal(plain.lift_g, again.lift_g)
    assert counter.point_evaluations > 0


@pytest.mark.parametrize("reading", ["periodic", "paper"])
def test_config_wing_motion_is_the_physics_under_its_reading(reading: str) -> None:
    cfg = default_config().with_updates({"readings.kinematics": reading})
    s = np.linspace(0.0, 1.0, 41)[:-1]
    got = wing_motion(cfg, 12.0, 0.3, s, k=0.9)
    want = kinematics.wing_motion(
        cfg.flap, cfg.pitch, 12.0, 0.3, s, periodic=reading == "periodic", k=0.9
    )
    for name in ("beta", "beta_dot", "phi", "beta_ddot"):
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name))
    other = kinematics.wing_motion(
        cfg.flap, cfg.pitch, 12.0, 0.3, s, periodic=reading != "periodic", k=0.9
    )
    assert not np.array_equal(got.beta, other.beta)


# modules other issue-12 helpers own, whose comparisons the lead replaces by the strategies'
# attributes when merging (see the core branch's report); nothing else may compare
PENDING: set[str] = set()
COMPARISON = re.compile(r"readings\.[a-z_]+ *(==|!=| in )")
# ... nor through a strategy's name (``model.rotation_drive.name == "dc"``)
BY_NAME = re.compile(
    r"\.(rotation_drive|flap_frequency|mu_coupling|inflow|span_weighting|flap_inertia"
    r"|kinematics|wing_dynamics)\.name *(==|!=| in )"
)


def test_no_reading_string_is_compared_outside_the_readings_package() -> None:
    hits = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel.startswith("readings/") or rel in PENDING:
            continue
        for i, line in enumerate(path.read_text("utf-8").splitlines(), 1):
            if COMPARISON.search(line) or BY_NAME.search(line):
                hits.append(f"{rel}:{i}: {line.strip()}")
    assert not hits, "\n".join(hits)
    # the pattern itself finds what it must
    assert COMPARISON.search('if cfg.readings.motor_model == "dc":')
    assert BY_NAME.search('if model.rotation_drive.name == "dc":')
