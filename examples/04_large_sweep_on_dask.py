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
# # A large sweep on a local dask cluster
#
# `hfwr.analysis.parallel.run_chunked` splits a sweep into chunks (one design case × a block of
# power rows, about 2,000 points each by default), solves them here, in local processes or on
# a dask.distributed cluster, writes each finished chunk into `OUT/sweep.chunks/` with its
# SHA-256 in a manifest, and merges them. The chunks do not depend on where they ran, so the
# result is the same, bit for bit, in one process or on a cluster. `hfwr sweep ... --scheduler
# tcp://host:8786` is the same from the command line.
#
# Here the cluster is a `LocalCluster` of two worker processes on this machine. A cluster runs
# the code it is sent and this process unpickles what it returns: use only your own, over TLS
# (the grids page). With `HFWR_EXAMPLE_SMALL=1` the grid is 6 × 11 points in chunks of 22.

# %%
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from distributed import Client, LocalCluster

import hfwr
from hfwr.analysis.parallel import run_chunked

SMALL = os.environ.get("HFWR_EXAMPLE_SMALL") == "1"
POWERS = np.arange(5.0, 30.1, 5.0 if SMALL else 0.5)  # [W]
RATIOS = np.round(np.linspace(0.0, 1.0, 11 if SMALL else 51), 10)  # [-]
CHUNK_POINTS = 22 if SMALL else 500  # points per chunk (default 2,000)
cfg = hfwr.load_config()
out = Path(tempfile.mkdtemp()) / "big"
print(f"{POWERS.size} powers x {RATIOS.size} ratios = {POWERS.size * RATIOS.size} points")

# %% [markdown]
# ## Start the cluster and run

# %%
cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
client = Client(cluster)
result = run_chunked(cfg, POWERS, RATIOS, out, scheduler=client, chunk_points=CHUNK_POINTS)
print(f"{result.chunks} chunks, {result.computed} computed on the cluster")
result.dataset

# %% [markdown]
# The store holds every chunk and the manifest; `resume=True` (`--resume`) keeps the chunks
# that match it and recomputes only what is missing or damaged:

# %%
print(sorted(p.name for p in (out / "sweep.chunks").iterdir())[:5])
again = run_chunked(cfg, POWERS, RATIOS, out, scheduler=client, resume=True,
                    chunk_points=CHUNK_POINTS)
print(f"resumed: {again.computed} of {again.chunks} chunks computed")

# %%
client.close()
cluster.close()

# %% [markdown]
# ## The same numbers as one process
#
# The cluster's Dataset equals an in-process sweep of the same grid.

# %%
here = hfwr.sweep(cfg, powers=POWERS, ratios=RATIOS)
for name in ("lift_g", "cz_mean", "omega_rad_s"):
    assert np.array_equal(here[name].values, result.dataset[name].values, equal_nan=True), name
print("identical: lift_g, cz_mean, omega_rad_s")

# %% [markdown]
# ## The optimum per power
#
# Each task also returns the refined optimum of its rows:

# %%
pd.DataFrame(result.optimum)[["power_w", "ratio_max_cz", "ratio_max_lift", "lift_max_g"]].round(3)
