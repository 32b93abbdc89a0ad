# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]

# %% [markdown]
# # Calibrate from bench data, then predict
#
# Two fits, in the order of the data flow (the calibration page has the formats and the
# statistics):
#
# 1. the motor lines of Eqs 17–18 (current, voltage, flapping frequency, rotor torque against
#    throttle) from a motor bench file, `bench_motor.csv`;
# 2. model parameters (here the pitch stepping fraction `k` and the kinematic upstroke fraction
#    `mu_fixed`) from measured lift, `lift_trials.csv`, starting from the fitted motors.
#
# The example files are **synthetic**: `make_examples.py` made them from the model itself with
# k = 0.85 and mu_fixed = 0.45 (the prototype has 0.9 and 0.5) plus noise, so the fit should
# find those values. With `HFWR_EXAMPLE_SMALL=1` the lift fit names only `mu_fixed` (k held at
# the prototype's 0.9): one parameter takes about 1 s, the two about 10 s.

# %%
import os
from pathlib import Path

import pandas as pd

import hfwr
from hfwr.calibrate import (
    fit_model,
    fit_motor,
    load_bench_csv,
    load_lift_csv,
    model_config_toml,
    model_fit_figure,
    motor_fit_figure,
)

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
DATA = Path(os.environ.get("HFWR_EXAMPLES_DIR", "."))  # the folder of the example CSV files
prototype = hfwr.load_config()

# %% [markdown]
# ## The motor lines (Eqs 17–18)

# %%
motor = fit_motor(load_bench_csv(DATA / "bench_motor.csv"), prototype)
pd.DataFrame(
    [
        {
            "line": f.quantity,
            "unit": f.unit,
            "slope [unit/%]": f.slope,
            "± (1 s.e.)": f.slope_stderr,
            "offset [unit]": f.offset,
            "paper slope": getattr(prototype.motors, f.slope_field),
            "R²": f.r2,
        }
        for f in motor.fits.values()
    ]
)

# %%
motor_fit_figure(motor)

# %% [markdown]
# ## Model parameters from lift
#
# `fit_model` solves the model at every trial's (power, ratio) and fits the named parameters
# by bounded least squares, with standard errors and 95 % intervals.

# %%
NAMES = ["mu_fixed"] if SMALL else ["k", "mu_fixed"]
TRUE = {"k": 0.85, "mu_fixed": 0.45}  # what make_examples.py used
trials = load_lift_csv(DATA / "lift_trials.csv")
fit = fit_model(motor.config, trials, NAMES)
pd.DataFrame(
    {
        "fitted": fit.values,
        "± (1 s.e.)": fit.stderr,
        "95 % low": fit.ci_low,
        "95 % high": fit.ci_high,
        "true (synthetic)": [TRUE[n] for n in fit.names],
    },
    index=list(fit.names),
).round(4)

# %%
print(f"{trials.n_rows} trials, R² = {fit.r2:.4f}, residual s.d. = {fit.residual_std_g:.2f} g")
if len(fit.names) == 2:
    print(f"correlation of k and mu_fixed: {fit.correlation[0, 1]:+.2f}")

# %% [markdown]
# k and mu_fixed trade off (fitted together, their estimates correlate at about +0.98), so
# lift data alone pin k down only weakly.

# %%
model_fit_figure(fit)

# %% [markdown]
# ## Predict with the calibrated model
#
# `fit.config` is the whole configuration with the fitted motors and parameters; as TOML
# (`model_config_toml`) it is what `hfwr calibrate model --out fitted.toml` writes, and every
# command takes it as `--config`.

# %%
calibrated = fit.config
for name, cfg in {"prototype": prototype, "calibrated": calibrated}.items():
    op = hfwr.operating_point(cfg, power_w=15.0, ratio=0.5)
    print(f"{name:>10}: 15 W, ϑ = 0.5: lift {op.lift_g:.1f} g, Ω {op.omega_rad_s:.1f} rad/s")
toml_text = model_config_toml(fit)
print(toml_text.splitlines()[0])
