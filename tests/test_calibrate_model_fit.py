"""Tests of hfwr.calibrate.model_fit and hfwr.calibrate.parameters: predictions at a lift
file's rows, and known parameters plus seeded noise fitted back within their intervals."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from calibrate_data import (
    CFG,
    GOOD_LIFT,
    TRUE,
    lift_file,
    one_line,
    strict_json,
    write,
    write_rows,
)
from hfwr.calibrate import (
    PARAMETERS,
    fit_model,
    load_lift_csv,
    model_config_toml,
    parse_assignments,
    parse_parameters,
    predict_lift,
)
from hfwr.config import load_config
from hfwr.errors import DataError, InputError
from hfwr.output.io import dumps_json
from hfwr.point import evaluate_points
from hfwr.readings import build_model


def test_predict_lift_is_the_point_lift_at_mu_fixed(tmp_path: Path) -> None:
    data = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    pred = predict_lift(CFG, data)
    b = evaluate_points(build_model(CFG), data["power_w"], data["ratio"], CFG.cycle.mu_fixed)
    np.testing.assert_allclose(pred.lift_g, b.lift_g, rtol=1e-12)
    assert pred.lift_g[0] == pred.lift_g[1]  # repeated trials share one prediction


def test_noiseless_synthetic_lift_recovers_k_and_mu_fixed(tmp_path: Path) -> None:
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.0, 0, trials=1))
    fit = fit_model(CFG, data, ["k", "mu_fixed"])
    assert fit.values == pytest.approx([0.85, 0.45], abs=1e-6)
    assert fit.rmse_g < 1e-6
    assert fit.start.tolist() == [0.9, 0.5]


def test_noisy_synthetic_lift_is_fitted_back_within_its_confidence_intervals(
    tmp_path: Path,
) -> None:
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.5, seed=20261214))
    fit = fit_model(CFG, data, ["k", "mu_fixed"])
    for i, field in enumerate(fit.fields):
        assert fit.ci_low[i] <= TRUE[field] <= fit.ci_high[i], (field, fit.values, fit.stderr)
        assert fit.ci_low[i] < fit.values[i] < fit.ci_high[i]
    assert fit.stderr[1] < 0.03  # mu_fixed is well determined
    assert fit.residual_std_g == pytest.approx(0.5, rel=0.5)
    assert fit.dof == data.n_rows - 2
    assert fit.correlation.shape == (2, 2) and fit.correlation[0, 1] > 0.5
    assert fit.config.pitch.k == pytest.approx(fit.values[0])
    assert fit.config.cycle.mu_fixed == pytest.approx(fit.values[1])
    # the written configuration carries the fitted values and loads
    cfg = load_config(write(tmp_path / "fitted.toml", model_config_toml(fit)))
    assert cfg.pitch.k == pytest.approx(fit.values[0], rel=1e-9)
    d = fit.to_dict()
    assert set(d["parameters"]) == {"k", "mu_fixed"}
    assert len(d["residuals"]) == data.n_rows
    strict_json(dumps_json(d))


@pytest.mark.parametrize(
    ("name", "updates", "true_value"),
    [
        ("friction", {}, 0.002),
        ("cl_max", {"aero.polar": "sinusoidal"}, 1.5),
    ],
)
def test_single_parameter_fits_recover_truth(
    tmp_path: Path, name: str, updates: dict[str, Any], true_value: float
) -> None:
    base = CFG.with_updates(updates)
    truth = base.with_updates({PARAMETERS[name].field: true_value})
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.5, seed=7, trials=2))
    fit = fit_model(base, data, [name])
    assert fit.ci_low[0] <= true_value <= fit.ci_high[0], (fit.values, fit.stderr)
    assert fit.stderr[0] < 0.2 * true_value


def test_model_fit_input_errors(tmp_path: Path) -> None:
    data = load_lift_csv(write(tmp_path / "l.csv", GOOD_LIFT))
    with pytest.raises(InputError, match="unknown parameter"):
        parse_parameters("k,flux")
    with pytest.raises(InputError, match="twice"):
        parse_parameters("k,pitch.k")
    assert parse_parameters("pitch.k, mu_fixed") == ["k", "mu_fixed"]
    assert parse_assignments("k=0.8,mu_fixed=0.4", "--start") == {"k": 0.8, "mu_fixed": 0.4}
    assert parse_assignments("k=0.5:0.9", "--bounds", ranges=True) == {"k": (0.5, 0.9)}
    with pytest.raises(InputError, match="name=low:high"):
        parse_assignments("k=0.5", "--bounds", ranges=True)
    with pytest.raises(InputError, match="mu_factor"):
        fit_model(CFG, data, ["mu_factor"])  # weight reading: does not change lift
    with pytest.raises(InputError, match="sinusoidal"):
        fit_model(CFG, data, ["cl_max"])
    with pytest.raises(InputError, match="bounds"):
        fit_model(CFG, data, ["k"], start={"k": 0.995})
    with pytest.raises(InputError, match="within"):
        fit_model(CFG, data, ["k"], bounds={"k": (0.5, 1.5)})
    with pytest.raises(InputError, match="low < high"):
        fit_model(CFG, data, ["k"], bounds={"k": (0.9, 0.5)})
    with pytest.raises(DataError, match="more rows than parameters"):
        fit_model(CFG, data, ["k", "mu_fixed", "friction"])
    low = load_lift_csv(write(tmp_path / "low.csv", "power_w,ratio,lift_g\n10,0.5,4\n0.1,0.5,1\n"))
    with pytest.raises(DataError) as err:
        fit_model(CFG, low, ["k"])
    assert "row 2 (line 3), column power_w" in one_line(err)


def test_kinematic_reading_fits_the_eq25_factor(tmp_path: Path) -> None:
    """Under the kinematic reading mu comes from Eq 25's fixed point over the file's ratios,
    so the Eq 25 factor changes the lift and can be fitted; mu_fixed cannot."""
    cfg = CFG.with_updates({"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"})
    grid = [(p, r) for p in (10.0, 15.0) for r in (0.0, 0.5, 1.0)]
    probe = load_lift_csv(
        write_rows(
            tmp_path / "p.csv", ["power_w", "ratio", "lift_g"], [[p, r, 1.0] for p, r in grid]
        )
    )
    lift = predict_lift(cfg.with_updates({"cycle.mu_factor": 0.55}), probe)
    assert lift.mu_converged and np.all(np.isfinite(lift.lift_g))
    assert not np.allclose(lift.lift_g, predict_lift(cfg, probe).lift_g)
    rng = np.random.default_rng(1)
    rows = [
        [p, r, lift.lift_g[i] + rng.normal(0.0, 0.3)]
        for i, (p, r) in enumerate(grid)
        for _ in range(2)
    ]
    data = load_lift_csv(write_rows(tmp_path / "l.csv", ["power_w", "ratio", "lift_g"], rows))
    fit = fit_model(cfg, data, ["mu_factor"])
    assert fit.ci_low[0] <= 0.55 <= fit.ci_high[0], (fit.values, fit.stderr)
    assert fit.ci_high[0] - fit.ci_low[0] < 0.2
    with pytest.raises(InputError, match="mu_fixed"):
        fit_model(cfg, data, ["mu_fixed"])
