"""One simulated cycle as time histories and the point's item-3 outputs (issue 14), the data
of ``hfwr simulate`` and of its figure."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hfwr.dynamics import kernel as K
from hfwr.dynamics.points import DYNAMICS_KEYS, SimulatedPointBatch

__all__ = ["HISTORY_KEYS", "POINT_KEYS", "cycle_history", "point_outputs"]

#: the history entries of ``hfwr simulate --json`` (each a list over one cycle)
HISTORY_KEYS = (
    "t_s",
    "beta_deg",
    "beta_dot_deg_s",
    "crank_rate_rad_s",
    "phi_deg",
    "omega_rad_s",
    "lift_n",
    "hinge_moment_nm",
    "current_flap_a",
    "current_rot_a",
)

#: the point keys of ``hfwr simulate --json`` (issue 14, item 3)
POINT_KEYS = (
    "mu",
    "k_effective",
    "frequency_hz",
    "omega_rad_s",
    "omega_ripple",
    "lift_g",
    "efficiency_g_per_w",
    "energy_balance_rel",
    "periodic_residual",
    "converged",
    "rest_pitch_deg",
)


def _plain(v: Any) -> Any:
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    x = float(v)
    return x if math.isfinite(x) else None


def point_outputs(batch: SimulatedPointBatch, i: int = 0) -> dict[str, Any]:
    """The item-3 outputs of point ``i`` (NaN as None): the cycle means and the checks."""
    extra = batch.extra_variables()
    values: dict[str, Any] = {
        "mu": batch.mu[i],
        "frequency_hz": batch.split.frequency_hz[i],
        "omega_rad_s": batch.equilibrium.omega[i],
        "lift_g": batch.lift_g[i],
        "efficiency_g_per_w": batch.efficiency_g_per_w[i],
        "converged": bool(batch.equilibrium.converged[i]),
        **{k: extra[k][i] for k in DYNAMICS_KEYS},
    }
    return {k: _plain(values[k]) for k in POINT_KEYS}


def cycle_history(batch: SimulatedPointBatch, i: int = 0) -> dict[str, list[float]]:
    """The recorded cycle of point ``i`` at its step boundaries (the last, a repeat of the
    first, left out): time [s] from the section, flap angle [deg] and rate [deg/s], crank rate
    [rad/s], pitch [deg], Omega [rad/s], lift of all wings [N], one wing's aerodynamic hinge
    moment [N m] (nose up), the flap and rotation motor currents [A] (0 for the Eq 18 fit)."""
    assert batch.dynamics is not None
    rec = batch.dynamics.record[i]
    period = float(rec[:, K.R_T].max())
    n = int(np.searchsorted(rec[:, K.R_T], period))  # the cycle's samples (then padding)
    rec = rec[: max(n, 1)]
    cols = {
        "t_s": rec[:, K.R_T],
        "beta_deg": np.degrees(rec[:, K.R_BETA]),
        "beta_dot_deg_s": np.degrees(rec[:, K.R_BDOT]),
        "crank_rate_rad_s": rec[:, K.R_PSID],
        "phi_deg": np.degrees(rec[:, K.R_PHI]),
        "omega_rad_s": rec[:, K.R_OM],
        "lift_n": rec[:, K.R_THRUST],
        "hinge_moment_nm": rec[:, K.R_HINGE],
        "current_flap_a": rec[:, K.R_IF],
        "current_rot_a": rec[:, K.R_IR],
    }
    return {k: [float(x) for x in cols[k]] for k in HISTORY_KEYS}
