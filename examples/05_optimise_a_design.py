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
# # Optimise a design
#
# Which wing, pitch stops and hybrid ratio need the least power for 35 g? `hfwr optimize
# --lift 35` answers with scipy's differential evolution and a local polish over the design
# space of a study file (`src/hfwr/data/optimize.toml`: span, chord, hinge offset, both stops,
# k and the ratio), maximising ε = L/P (Eq 26) at the lift target. This notebook builds the same
# problem in Python (`hfwr.analysis.design`) on a tiny budget: two variables, a few
# generations. The full study (528 evaluations, about a minute) is the optimisation page's.
#
# With `HFWR_EXAMPLE_SMALL=1` the budget is 4 candidates × 2 generations without the polish.

# %%
import os

import matplotlib.pyplot as plt
import pandas as pd

import hfwr
from hfwr.analysis.design.evaluate import parse_objectives
from hfwr.analysis.design.optimize import Problem, config_of, optimize
from hfwr.analysis.design.space import space_from_bounds
from hfwr.config.design import OptimizeSection

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
LIFT_G = 35.0
cfg = hfwr.load_config()

# %% [markdown]
# ## The problem
#
# A study section as `hfwr optimize --bounds FILE` reads it from `[optimize]`: the variables
# with their bounds (in each field's unit; `ratio` is the hybrid ratio), the seed and the
# budget.

# %%
settings = OptimizeSection(
    seed=1,
    population=4 if SMALL else 12,
    generations=2 if SMALL else 6,
    polish=not SMALL,
    polish_evaluations=20,
    variables={"pitch.phi_max_deg": [15.0, 40.0], "ratio": [0.05, 1.0]},
)
space = space_from_bounds(cfg, settings.variables)
problem = Problem(cfg, space, tuple(parse_objectives([f"efficiency@{LIFT_G:g}"])), settings)
[(v.name, v.lower, v.upper) for v in space.variables]

# %% [markdown]
# ## Run it

# %%
result = optimize(problem)
best = result.best[0]
print(f"{result.evaluations} evaluations, {result.rate:.1f} per second; {result.message}")
{name: best[f"x:{name}"] for name in space.names} | {
    "efficiency_g_per_w": best["efficiency_g_per_w"],
    "power_w": best["power_w"],
    "feasible": best["feasible"],
}

# %% [markdown]
# ## Compare with the prototype
#
# The prototype's best ratio at the same lift, from the constant-lift analysis, and the
# optimum's configuration (`config_of`: a complete configuration, what `best.toml` holds):

# %%
reference = hfwr.efficiency(cfg, lifts=[LIFT_G]).targets[0]
optimised = config_of(problem, best)
pd.DataFrame(
    [
        {"design": "prototype", "phi_max_deg": cfg.pitch.phi_max_deg,
         "ratio": reference["ratio_opt"], "ε [g/W]": reference["efficiency_opt_g_per_w"]},
        {"design": "optimised", "phi_max_deg": optimised.pitch.phi_max_deg,
         "ratio": best["x:ratio"], "ε [g/W]": best["efficiency_g_per_w"]},
    ]
).round(3)

# %% [markdown]
# Every evaluation is in the history (feasible or not, with its status and reason):

# %%
history = pd.DataFrame(result.history.rows)
fig, ax = plt.subplots(figsize=(5, 3.2))
ok = history["feasible"].astype(bool)
ax.scatter(history["x:ratio"][ok], history["x:pitch.phi_max_deg"][ok],
           c=history["efficiency_g_per_w"][ok], cmap="viridis", label="feasible")
ax.scatter(history["x:ratio"][~ok], history["x:pitch.phi_max_deg"][~ok], marker="x",
           color="grey", label="infeasible")
ax.scatter([best["x:ratio"]], [best["x:pitch.phi_max_deg"]], marker="*", s=200, color="red",
           label="best")
ax.set_xlabel("hybrid ratio ϑ [-]")
ax.set_ylabel("φ_max [deg]")
ax.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# From the command line, with the study file's variables and budget:
#
# ```sh
# hfwr optimize --lift 35 --bounds study.toml --out optimize-out/ --json
# hfwr point --config optimize-out/best.toml --power P --ratio R    # check the optimum
# ```
