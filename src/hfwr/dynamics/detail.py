"""Stroke histories of a simulated cycle in the shape of :class:`hfwr.loads.CycleDetail`
(issue 14), so that Eq 23's stroke means, the figures and the sweeps read a simulated point as
they read a prescribed one.

The simulated beta(t), beta_dot(t) and phi(t) are resampled at the stroke midpoints of Eq 23
(n per stroke, uniform in time within each stroke of the emergent mu) and the blade elements
evaluated there by the same fused kernel as the prescribed reading
(:func:`hfwr.physics.aero.kernel.cycle_sums`), at the cycle-mean Omega and the solved v_i:
within-cycle ripple of Omega enters the simulated loads, not these section coefficients, nor
the Reynolds range and the quasi-steady hinge moment this evaluation also records (no
unsteady terms: the simulated hinge moment of the dynamics is the history of
:mod:`hfwr.dynamics.history`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hfwr.dynamics import kernel as K
from hfwr.loads import CycleDetail, CycleLoads
from hfwr.physics.aero.hinge_moment import centre_of_pressure_code
from hfwr.physics.aero.kernel import EXTRA_HISTORY_FIELDS, HISTORY_FIELDS, cycle_sums
from hfwr.readings import Model

__all__ = ["simulated_detail", "stroke_samples"]

FloatArray = NDArray[np.float64]


def stroke_samples(rec: FloatArray, mu: FloatArray, n: int) -> tuple[FloatArray, ...]:
    """(s, weight, t, beta, beta_dot, phi) at Eq 23's stroke midpoints, each (P, 2n), from a
    cycle record (P, steps + 1, NREC) of period rec[:, -1, R_T] and upstroke fraction mu."""
    period = rec[:, -1, K.R_T]
    frac = (np.arange(n) + 0.5) / n
    s = np.concatenate([mu[:, None] * frac, mu[:, None] + (1.0 - mu[:, None]) * frac], axis=1)
    w = np.concatenate([np.repeat(mu[:, None] / n, n, 1), np.repeat((1 - mu[:, None]) / n, n, 1)],
                       axis=1)
    t = s * period[:, None]
    out = [np.empty_like(t) for _ in range(3)]
    for p in range(rec.shape[0]):
        tt = rec[p, :, K.R_T]
        for o, field in zip(out, (K.R_BETA, K.R_BDOT, K.R_PHI), strict=True):
            o[p] = np.interp(t[p], tt, rec[p, :, field])
    return s, w, t, out[0], out[1], out[2]


def simulated_detail(
    model: Model, rec: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray,
    loads: CycleLoads,
) -> CycleDetail:
    """The CycleDetail of simulated cycles (see the module docstring)."""
    n = model.n_samples
    s, w, _, beta, beta_dot, phi = stroke_samples(rec, mu, n)
    blade, env = model.blade, model.cfg.environment
    hist = np.empty((len(HISTORY_FIELDS), s.shape[0], blade.r.size, s.shape[1]))
    sums = cycle_sums(
        blade.r, blade.chord, blade.dr, float(blade.hinge_offset), float(blade.n_wings),
        float(env.air_density_kg_m3), np.asarray(env.hub_inflow_m_s, dtype=np.float64),
        float(np.radians(env.azimuth_deg)), np.ascontiguousarray(omega, dtype=np.float64),
        np.ascontiguousarray(v_i, dtype=np.float64), np.ascontiguousarray(beta),
        np.ascontiguousarray(beta_dot), np.ascontiguousarray(phi), model.polar.kernel_args(),
        nu=env.kinematic_viscosity_m2_s, hist=hist,
        pitch_axis_frac=model.cfg.geometry.pitch_axis_frac,
        cop_code=centre_of_pressure_code(model.cfg.aero.centre_of_pressure),
        reynolds_range=True, extra_history=True,
    )
    thrust_t, torque_t = sums.thrust, sums.torque
    assert sums.re_range is not None and sums.extra is not None
    m_pitch = sums.extra[EXTRA_HISTORY_FIELDS.index("m_pitch")]
    x = dict(zip(HISTORY_FIELDS, hist, strict=True))
    chord, dr = blade.chord[None, :, None], blade.dr[None, :, None]
    q = np.square(x["w_x"]) + np.square(x["w_z"])
    wt = model.span_weighting.weights(q, chord, dr)
    tot = np.sum(wt, axis=1, keepdims=True)
    flat = np.broadcast_to(dr / np.sum(dr), q.shape)
    wt = np.where(tot > 0, wt / np.where(tot > 0, tot, 1.0), flat)
    c = {name: np.asarray(np.sum(wt * x[name], axis=1)) for name in ("c_z", "c_x", "c_l", "c_d")}
    ref = int(np.argmin(np.abs(blade.r - 0.75 * blade.span)))
    means: dict[str, FloatArray] = {}
    for name, arr in c.items():
        means[f"{name}_up"] = np.mean(arr[:, :n], axis=-1)
        means[f"{name}_down"] = np.mean(arr[:, n:], axis=-1)
    alpha_ref = x["alpha"][:, ref, :]
    means["alpha_up_integral"] = np.sum(w[:, :n] * alpha_ref[:, :n], axis=-1)
    means["alpha_up_mean"] = np.mean(alpha_ref[:, :n], axis=-1)
    means["alpha_down_mean"] = np.mean(alpha_ref[:, n:], axis=-1)
    return CycleDetail(
        s=s, weight=w, beta=beta, beta_dot=beta_dot, phi=phi,
        beta_star=x["b_star"][:, ref, :], alpha=alpha_ref, thrust_t=thrust_t, torque_t=torque_t,
        loads=loads, means=means, re_min=sums.re_range[:, 0], re_max=sums.re_range[:, 1],
        hinge_moment=np.sum(m_pitch, axis=1), **c,
    )
