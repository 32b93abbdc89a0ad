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
# # Model your own rotor
#
# A rotor is a configuration: the prototype with your changes, made in Python with
# `Config.with_updates` (dotted field names, validated) or written as a TOML file that every
# command reads with `--config`. This notebook makes a smaller rotor with steeper pitch stops,
# writes and reads it back as TOML, and compares it with the paper's prototype: lift over the
# hybrid ratio, the best ratio, and the constant-lift efficiency ε (Eq 26).

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import hfwr
from hfwr.analysis.optimal_ratio import sweep_with_optimum
from hfwr.calibrate import config_toml
from hfwr.config import check_file
from hfwr.errors import ConfigError

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
POWERS = [5.0, 10.0] if SMALL else [5.0, 10.0, 15.0]  # [W]
RATIOS = np.round(np.linspace(0.0, 1.0, 6 if SMALL else 21), 10)  # [-]
LIFTS = [20.0] if SMALL else [20.0, 25.0]  # [g]

prototype = hfwr.load_config()

# %% [markdown]
# ## A configuration in Python
#
# Every field, with its unit, range and source, is on the configuration reference page. A
# value outside its range raises `hfwr.errors.ConfigError` naming the field and the range.

# %%
mine = prototype.with_updates(
    {
        "name": "my rotor",
        "geometry.span_m": 0.12,  # [m], from the flap hinge to the tip
        "geometry.chord_m": 0.045,  # [m]
        "pitch.phi_min_deg": 12.0,  # the downstroke stop [deg]
        "pitch.phi_max_deg": 30.0,  # the upstroke stop [deg]
    }
)
try:
    prototype.with_updates({"geometry.span_m": 5.0})
except ConfigError as err:
    print(err)

# %% [markdown]
# ## The same rotor as a TOML file
#
# `config_toml` writes the whole effective configuration; `load_config` reads it back, and
# `check_file` is what `hfwr config check` runs.

# %%
folder = Path(tempfile.mkdtemp())
path = folder / "my_rotor.toml"
path.write_text(config_toml(mine, header=["my rotor: the prototype, smaller, steeper stops"]))
print(path.read_text().split("[flap]")[0])
assert hfwr.load_config(path).model_dump(exclude={"source_dir"}) == mine.model_dump(
    exclude={"source_dir"}
)
print(check_file(path).as_dict())

# %% [markdown]
# ## Sweep both rotors
#
# Lift over the hybrid ratio at each power, and the refined optimum of each.

# %%
rotors = {"prototype": prototype, "my rotor": mine}
sweeps = {name: sweep_with_optimum(cfg, POWERS, RATIOS) for name, cfg in rotors.items()}
pd.DataFrame(
    [
        {"rotor": name, **{k: row[k] for k in ("power_w", "ratio_max_lift", "lift_max_g")}}
        for name, (_, optimum) in sweeps.items()
        for row in optimum
    ]
).round(3)

# %%
fig, axes = plt.subplots(1, len(POWERS), figsize=(4 * len(POWERS), 3.2), sharey=True)
for ax, power in zip(np.atleast_1d(axes), POWERS, strict=True):
    for name, (ds, _) in sweeps.items():
        lift = ds["lift_g"].sel(power=power).where(ds["feasible"].sel(power=power))
        ax.plot(ds["ratio"], lift, marker="o", label=name)
    ax.set_title(f"{power:g} W")
    ax.set_xlabel("hybrid ratio ϑ [-]")
np.atleast_1d(axes)[0].set_ylabel("lift [g]")
np.atleast_1d(axes)[0].legend()
fig.tight_layout()

# %% [markdown]
# ## Constant-lift efficiency
#
# At each lift target: the ratio of maximum ε = L/P, the power drawn there and the gain over
# the plain rotor (ϑ = 0).

# %%
rows = []
for name, cfg in rotors.items():
    for t in hfwr.efficiency(cfg, lifts=LIFTS, ratios=RATIOS).targets:
        best = next((p for p in t["points"] if p["ratio"] == t["ratio_opt"]), {})
        rows.append(
            {
                "rotor": name,
                "lift_g": t["lift_g"],
                "ratio_opt": t["ratio_opt"],
                "power_w": best.get("power_w"),
                "ε [g/W]": t["efficiency_opt_g_per_w"],
                "gain vs ϑ = 0": t["efficiency_ratio_vs_rotor"],
            }
        )
pd.DataFrame(rows).round(3)

# %% [markdown]
# `hfwr report --config my_rotor.toml` writes the same answers as a design report, with the
# limits that bind and the assumptions that drive them; `hfwr compare prototype.toml
# my_rotor.toml` puts rotors side by side.
