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
# # Simulated wing dynamics
#
# The paper prescribes the motion: the stroke follows the flap motor's Eq 18 frequency, the
# wing sits on a pitch stop for a share k of each half stroke, and the upstroke takes the
# fraction μ of the cycle that Eq 25 fixes. With `readings.wing_dynamics = "simulated"` none of
# that is assumed: the crank (a DC flap motor), the passive pitch hinge between its stops and
# the rotor move under their own torques, and each operating point is the limit cycle found
# by shooting (docs/model.md, "Simulated wing dynamics"). μ, k, the flapping frequency and the
# rotation speed come out of the simulation.
#
# This notebook simulates one point, draws its cycle, and sweeps the hybrid ratio at 15 W to
# put the emergent μ and k beside the prescribed reading. With `HFWR_EXAMPLE_SMALL=1` the
# sweep holds three ratios instead of eleven.

# %%
import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import hfwr
from hfwr.dynamics.history import cycle_history, point_outputs
from hfwr.point import evaluate_points

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
POWER_W = 15.0
RATIOS = np.linspace(0.0, 1.0, 3 if SMALL else 11)

prescribed = hfwr.load_config()
simulated = prescribed.with_updates({"readings.wing_dynamics": "simulated"})

# %% [markdown]
# ## One limit cycle
#
# `hfwr simulate --power 15 --ratio 0.7 --json` gives the same numbers. `energy_balance_rel`
# is the energy the integrator fails to account for over a cycle (motor work in, aerodynamic
# and contact losses out), relative to the work in; `periodic_residual` how far the state
# after one cycle is from where it started. A point without a limit cycle is a valid answer:
# `converged` is false and the reason says why (the crank stalled, the throttle over 100 %).

# %%
model = hfwr.build_model(simulated)
batch = evaluate_points(model, POWER_W, 0.7, simulated.cycle.mu_fixed)
point = point_outputs(batch)
pd.Series({k: f"{v:.4g}" if isinstance(v, float) else v for k, v in point.items()})

# %%
history = cycle_history(batch)
t = np.asarray(history["t_s"]) * 1e3
fig, axes = plt.subplots(3, 1, figsize=(6, 6), sharex=True)
axes[0].plot(t, history["beta_deg"], label="stroke β")
axes[0].plot(t, history["phi_deg"], label="pitch φ")
axes[0].set_ylabel("angle [deg]")
axes[0].legend(fontsize=8)
axes[1].plot(t, history["omega_rad_s"])
axes[1].set_ylabel("Ω [rad/s]")
axes[2].plot(t, np.asarray(history["lift_n"]) / 9.80665 * 1e3)
axes[2].set_ylabel("lift [g]")
axes[2].set_xlabel("time in the cycle [ms]")
fig.suptitle(f"P = {POWER_W:g} W, ϑ = 0.7: μ = {point['mu']:.3f}, k = {point['k_effective']:.2f}")
fig.tight_layout()

# %% [markdown]
# The pitch flips at each stroke reversal and rests on a stop in between; the rotor's speed
# ripples with the stroke (`omega_ripple`, peak to peak over the mean).
#
# ## The hybrid ratio, prescribed and simulated
#
# The same sweep under both readings. Where the simulated crank cannot turn (it stalls at
# small flapping power) the point has no flapping limit cycle; `feasible` and `reason` say so.

# %%
rows = {}
for name, cfg in (("prescribed", prescribed), ("simulated", simulated)):
    ds = hfwr.sweep(cfg, powers=[POWER_W], ratios=RATIOS).isel(power=0)
    rows[name] = ds
table = pd.DataFrame(
    {
        "ratio": RATIOS,
        "lift prescribed [g]": rows["prescribed"]["lift_g"].values,
        "lift simulated [g]": rows["simulated"]["lift_g"].values,
        "μ prescribed (Eq 25)": rows["prescribed"]["mu"].values,
        "μ simulated": rows["simulated"]["mu"].values,
        "k simulated": rows["simulated"]["k_effective"].values,
        "feasible (simulated)": rows["simulated"]["feasible"].values,
    }
)
table.round(3)

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 3.2))
for name, ds in rows.items():
    ok = ds["feasible"].values
    ax1.plot(RATIOS[ok], ds["lift_g"].values[ok], "o-", label=name)
    ax2.plot(RATIOS[ok], ds["mu"].values[ok], "o-", label=name)
ax1.set_xlabel("hybrid ratio ϑ [-]")
ax1.set_ylabel(f"lift at {POWER_W:g} W [g]")
ax2.set_xlabel("hybrid ratio ϑ [-]")
ax2.set_ylabel("upstroke fraction μ [-]")
ax2.axhline(0.5, color="grey", lw=0.8, ls=":")
ax1.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# What the simulation shows (docs/findings.md): the emergent μ stays below 0.5, the share of
# the cycle on a stop falls as the stroke gets faster, and lift falls monotonically with ϑ:
# none of the paper's claims about an optimum near ϑ ≈ 0.7 survives it. From the command line:
#
# ```sh
# hfwr simulate --power 15 --ratio 0.7 --plot cycle.png
# hfwr sweep --dynamics simulated --power 15 --ratio 0:1:0.1 --json
# ```
