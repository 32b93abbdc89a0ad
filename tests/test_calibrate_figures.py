"""Tests of hfwr.calibrate.figures: the motor and model fit figures build."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from calibrate_data import CFG, TRUE, bench_file, lift_file
from hfwr.calibrate import (
    fit_model,
    fit_motor,
    load_bench_csv,
    load_lift_csv,
    model_fit_figure,
    motor_fit_figure,
)


def test_figures_build(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 10.0), {"current": 0.01})
    table = load_bench_csv(path)
    fig = motor_fit_figure(fit_motor(table, CFG))
    assert len(fig.axes) == 8
    truth = CFG.with_updates(TRUE)
    data = load_lift_csv(lift_file(tmp_path / "l.csv", truth, 0.0, 0, trials=1))
    fit = fit_model(CFG, data, ["mu_fixed"])
    fig = model_fit_figure(fit, n_ratios=5)
    assert len(fig.axes) == 3
