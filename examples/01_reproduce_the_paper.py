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
# # Reproduce the paper in Python
#
# The paper's prototype is the default configuration. This notebook sweeps power × hybrid
# ratio (Fig 16), finds the optimal ratio per power, solves the constant-lift experiment of
# Fig 21 (Eq 26) and draws both, next to the paper's numbers. `hfwr reproduce` does all of this
# and more (every reading, the claims table, `report.html`); here each step is one call.
#
# With `HFWR_EXAMPLE_SMALL=1` (the test suite and the documentation build set it) the grids are
# coarser; the numbers below the tables say which grid ran.

# %%
import os

import numpy as np
import pandas as pd

import hfwr
from hfwr.analysis.optimal_ratio import sweep_with_optimum
from hfwr.output.plots import efficiency_figure, sweep_figure

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
POWERS = [10.0, 15.0, 20.0] if SMALL else [10.0, 15.0, 20.0, 25.0, 30.0]  # [W], Fig 16
RATIOS = np.round(np.linspace(0.0, 1.0, 11 if SMALL else 21), 10)  # hybrid ratio ϑ [-]
LIFTS = [30.0, 40.0] if SMALL else [30.0, 35.0, 40.0]  # [g], Fig 21

cfg = hfwr.load_config()  # the paper's prototype (src/hfwr/data/prototype.toml)
print(cfg.name, "|", len(POWERS), "powers x", len(RATIOS), "ratios")

# %% [markdown]
# ## The sweep and the optimum (Figs 16 and 17)
#
# `sweep_with_optimum` solves the grid once and refines the optimum between grid points:
# the ratio of maximum C̄_Z (Eq 23, the paper's criterion) and of maximum lift, with the gains
# over the plain rotor (ϑ = 0). The paper puts the C̄_Z optimum at ϑ = 0.7–0.8.

# %%
ds, optimum = sweep_with_optimum(cfg, POWERS, RATIOS)
columns = ["power_w", "ratio_max_cz", "cz_gain_vs_rotor", "ratio_max_lift", "lift_max_g",
           "lift_gain_vs_rotor"]
pd.DataFrame(optimum)[columns].round(3)

# %% [markdown]
# The Dataset has dimensions (power, ratio) and units in its attributes; every variable of
# `hfwr.analysis.VARIABLES` is there. Lift [g] at 15 W:

# %%
ds["lift_g"].sel(power=15.0).to_series().round(1)

# %%
sweep_figure(ds, optimum)

# %% [markdown]
# ## Constant-lift efficiency (Eq 26, Fig 21)
#
# For each lift target and ratio, the power that makes the lift, ε = L/P and the ratio of
# maximum ε. The paper measured ε(ϑ_opt)/ε(0) = 1.743 at 30 g and 2.148 at 40 g, with the
# optimum at ϑ = 0.5–0.7.

# %%
eff = hfwr.efficiency(cfg, lifts=LIFTS, ratios=RATIOS)
paper = {30.0: 1.743, 35.0: None, 40.0: 2.148}
pd.DataFrame(
    [
        {
            "lift_g": t["lift_g"],
            "ratio_opt": t["ratio_opt"],
            "ε(ϑ_opt) [g/W]": t["efficiency_opt_g_per_w"],
            "ε(0) [g/W]": t["efficiency_rotor_g_per_w"],
            "gain (model)": t["efficiency_ratio_vs_rotor"],
            "gain (paper)": paper[t["lift_g"]],
        }
        for t in eff.targets
    ]
).round(3)

# %%
efficiency_figure(eff.dataset, eff.targets)

# %% [markdown]
# The model's gain is about 2×, the size of the paper's, but at ϑ ≈ 0.1, not 0.5–0.7; and
# ϑ ≈ 0.1 lies within one grid step of the ϑ = 0 rest-stop jump (`hfwr efficiency --json`
# says so in each target's `warnings`). The findings page of the documentation explains why;
# `hfwr reproduce` judges every claim.
#
# ## Where the gain comes from
#
# `hfwr.decompose_gain` splits each gain into load sharing (both motors geared onto a
# non-flapping rotor at the same lift, computed) and flapping aerodynamics:

# %%
dec = hfwr.decompose_gain(cfg, eff=eff)
columns = ["lift_g", "ratio_opt", "gain_total", "gain_load_sharing", "gain_flapping"]
pd.DataFrame(dec)[columns].round(3)
