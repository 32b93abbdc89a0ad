"""Calibration against measurements: motor bench fits (Eqs 17-18) and model parameters from lift.

The package, in the order of the data flow (docs/calibration.md):

- :mod:`~hfwr.calibrate.tables`: the two CSV formats (column names carry the unit) and their
  validated reading, :func:`load_bench_csv`, :func:`load_lift_csv`;
- :mod:`~hfwr.calibrate.statistics`: ordinary least squares (once), standard errors, t
  intervals, R²;
- :mod:`~hfwr.calibrate.motor_fit`: the Eq 17-18 lines, :func:`fit_motor`;
- :mod:`~hfwr.calibrate.dc_fit`: the first-order DC motor from bench data with a speed,
  :func:`fit_dc_motor`;
- :mod:`~hfwr.calibrate.paper_bench`: what the paper's own bench lines identify of the DC motor,
  :func:`fit_to_bench`, :func:`fit_source`, :func:`bench_comparison`;
- :mod:`~hfwr.calibrate.parameters` and :mod:`~hfwr.calibrate.model_fit`: the model parameters
  fitted to measured lift, :func:`fit_model`, :func:`predict_lift`;
- :mod:`~hfwr.calibrate.export`: the fitted configuration as TOML that
  :func:`hfwr.config.load_config` reads back;
- :mod:`~hfwr.calibrate.figures`: the figures (matplotlib imported inside the figure functions);
  writing files is left to the caller.

Importing the package imports neither matplotlib, nor scipy, nor the model (and so not
numba): those load when a fit or a figure needs them.
"""

from __future__ import annotations

from hfwr.calibrate.dc_fit import VOLTAGE_AT, DCMotorFit, dc_motor_updates, fit_dc_motor
from hfwr.calibrate.export import config_toml, model_config_toml, motor_config_toml
from hfwr.calibrate.figures import model_fit_figure, motor_fit_figure
from hfwr.calibrate.model_fit import ModelFit, Prediction, fit_model, predict_lift
from hfwr.calibrate.motor_fit import (
    MOTOR_LINES,
    TORQUE_AT,
    LineFit,
    MotorFit,
    fit_line,
    fit_motor,
)
from hfwr.calibrate.paper_bench import (
    BENCH_THROTTLE_PCT,
    PAPER_BENCH,
    BenchFit,
    BenchLike,
    BenchLines,
    bench_comparison,
    fit_source,
    fit_to_bench,
)
from hfwr.calibrate.parameters import (
    PARAMETERS,
    FitParameter,
    parse_assignments,
    parse_parameters,
)
from hfwr.calibrate.statistics import CONFIDENCE, Estimate
from hfwr.calibrate.tables import (
    BENCH_COLUMNS,
    LIFT_COLUMNS,
    Column,
    Table,
    load_bench_csv,
    load_lift_csv,
    read_table,
    schema_text,
)

__all__ = [
    "BENCH_COLUMNS",
    "BENCH_THROTTLE_PCT",
    "CONFIDENCE",
    "LIFT_COLUMNS",
    "MOTOR_LINES",
    "PAPER_BENCH",
    "PARAMETERS",
    "TORQUE_AT",
    "VOLTAGE_AT",
    "BenchFit",
    "BenchLike",
    "BenchLines",
    "Column",
    "DCMotorFit",
    "Estimate",
    "FitParameter",
    "LineFit",
    "ModelFit",
    "MotorFit",
    "Prediction",
    "Table",
    "bench_comparison",
    "config_toml",
    "dc_motor_updates",
    "fit_dc_motor",
    "fit_line",
    "fit_model",
    "fit_motor",
    "fit_source",
    "fit_to_bench",
    "load_bench_csv",
    "load_lift_csv",
    "model_config_toml",
    "model_fit_figure",
    "motor_config_toml",
    "motor_fit_figure",
    "parse_assignments",
    "parse_parameters",
    "predict_lift",
    "read_table",
    "schema_text",
]
