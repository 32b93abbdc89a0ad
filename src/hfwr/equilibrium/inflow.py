"""Uniform momentum inflow at a given rotation speed, for many points.

v_i solves T(v_i) = 2 rho A v_i |v_i| with T the cycle-mean vertical force of all wings at
that inflow (docs/model.md, "Induced velocity"); negative thrust gives an upward (negative)
v_i. Two solvers of the same root:

- :func:`solve_inflow`: scipy's bracket expansion and Chandrupatla refinement (the reference
  path, ``numerics.cold_start = "bracket"``, and the final inflow of a point not solved
  otherwise);
- :func:`newton_inflow`: Newton with the exact dT/dv_i (:func:`hfwr.loads.evaluate_cycle_tangents`)
  from the root of the balance linearised at v_i = 0, three to four evaluations where the
  bracketing takes about eleven; it returns the loads at its root with it (the rotation-speed
  scans need the torque there). Points where it does not settle are solved by
  :func:`solve_inflow`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.loads import CycleLoads, evaluate_cycle, evaluate_cycle_tangents
from hfwr.readings import Model
from hfwr.solvers import bracket_and_refine

__all__ = [
    "NEWTON_INFLOW_MAXITER",
    "NEWTON_INFLOW_TOL_FRACTION",
    "InflowSolution",
    "newton_inflow",
    "solve_inflow",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int_]

#: iterations of :func:`newton_inflow` before a point goes to the bracketing solver
NEWTON_INFLOW_MAXITER = 12

#: :func:`newton_inflow` stops where its step is below this fraction of
#: ``numerics.inflow_xtol_m_s`` (the bracketing solver's tolerance) and returns the iterate it
#: evaluated: its error is that step's size (quadratic convergence)
NEWTON_INFLOW_TOL_FRACTION = 1e-3


def _f64(a: Any) -> FloatArray:
    return np.atleast_1d(np.asarray(a, dtype=float))


@dataclass(frozen=True)
class InflowSolution:
    """Induced velocity per point and the solver's diagnostics."""

    v_i: FloatArray
    converged: BoolArray
    iterations: IntArray


def solve_inflow(model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray) -> InflowSolution:
    """Uniform momentum inflow: v_i with 2 rho A v_i |v_i| = T(v_i) for each point.

    T is the cycle-mean vertical force the wings produce at that inflow; negative thrust gives
    an upward (negative) v_i. Where the inflow is not solved (readings.inflow = "none"),
    v_i = 0.
    """
    f, mu, omega = map(_f64, (f, mu, omega))
    zero = np.zeros_like(omega)
    if not model.inflow.solved:
        return InflowSolution(zero, np.ones(omega.shape, bool), np.zeros(omega.shape, int))

    def residual(v: FloatArray, f_: FloatArray, mu_: FloatArray, om: FloatArray) -> FloatArray:
        return model.inflow.residual(evaluate_cycle(model, f_, mu_, om, v)[0].thrust_n, v)

    t0 = evaluate_cycle(model, f, mu, omega, zero)[0].thrust_n
    v_est = model.inflow.velocity(t0)
    v = zero.copy()
    conv = np.ones(omega.shape, bool)
    nit = np.zeros(omega.shape, int)
    act = np.abs(t0) > 0.0
    if np.any(act):
        lo = np.where(v_est[act] > 0, 0.0, 1.2 * v_est[act])
        hi = np.where(v_est[act] > 0, 1.2 * v_est[act], 0.0)
        root = bracket_and_refine(
            residual,
            lo,
            hi,
            (f[act], mu[act], omega[act]),
            xatol=model.cfg.numerics.inflow_xtol_m_s,
        )
        v[act] = root.x
        conv[act] = root.converged
        nit[act] = root.iterations
    return InflowSolution(v, conv, nit)


def _linearised_start(thrust: FloatArray, slope: FloatArray, k_mom: float) -> FloatArray:
    """The root of T0 + T' v = k v |v| [m/s] (thrust T0 [N] and its slope T' = dT/dv_i
    [N s/m] at v_i = 0, ``k_mom`` = 2 rho A [kg/m]), on the side of T0's sign; where T' does
    not decrease the thrust, the momentum velocity of T0."""
    t0, s = thrust, np.minimum(slope, 0.0)
    pos = (s + np.sqrt(s * s + 4.0 * k_mom * np.maximum(t0, 0.0))) / (2.0 * k_mom)
    neg = (-s - np.sqrt(s * s - 4.0 * k_mom * np.minimum(t0, 0.0))) / (2.0 * k_mom)
    return np.asarray(np.where(t0 > 0.0, pos, np.where(t0 < 0.0, neg, 0.0)))


def newton_inflow(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray
) -> tuple[InflowSolution, CycleLoads]:
    """v_i [m/s] and the cycle loads there, at each point (f [Hz], mu, Omega [rad/s]), by
    Newton on T(v_i) - 2 rho A v_i |v_i| with its exact derivative.

    The start is the root of the balance linearised at v_i = 0 (one evaluation with
    derivatives); each iteration is one more. A point stops where its Newton step is below
    :data:`NEWTON_INFLOW_TOL_FRACTION` of ``numerics.inflow_xtol_m_s`` and keeps the iterate
    it evaluated (and its loads). Points where the derivative does not decrease or that have
    not settled in :data:`NEWTON_INFLOW_MAXITER` iterations are solved by :func:`solve_inflow`
    (then their loads are evaluated once more). Without a solved inflow (readings.inflow =
    "none") v_i = 0.
    """
    f, mu, omega = map(_f64, (f, mu, omega))
    n = omega.size
    zero = np.zeros(n)
    if not model.inflow.solved:
        loads = evaluate_cycle(model, f, mu, omega, zero)[0]
        return InflowSolution(zero, np.ones(n, bool), np.zeros(n, int)), loads
    tol = NEWTON_INFLOW_TOL_FRACTION * model.cfg.numerics.inflow_xtol_m_s
    out = {k: np.zeros(n) for k in ("thrust_n", "torque_nm", "flap_power_w", "flap_drive_w")}
    v_out = np.zeros(n)
    nit = np.zeros(n, int)
    loads, tan = evaluate_cycle_tangents(model, f, mu, omega, zero)
    v = _linearised_start(loads.thrust_n, tan.thrust_n[1], model.inflow.k_mom)
    act = np.arange(n)
    done_zero = loads.thrust_n == 0.0  # no thrust: v_i = 0 exactly (as the bracketing)
    for name in out:
        out[name][done_zero] = getattr(loads, name)[done_zero]
    act = act[~done_zero]
    v = v[~done_zero]
    failed: list[IntArray] = []
    for it in range(1, NEWTON_INFLOW_MAXITER + 1):
        if act.size == 0:
            break
        loads, tan = evaluate_cycle_tangents(model, f[act], mu[act], omega[act], v)
        g = model.inflow.residual(loads.thrust_n, v)
        dg = model.inflow.residual_tangents(tan.thrust_n, v)[1]
        ok = np.isfinite(g) & np.isfinite(dg) & (dg < 0.0)
        step = np.where(ok, -g / np.where(ok, dg, -1.0), 0.0)
        done = ok & (np.abs(step) <= tol)
        i = act[done]
        v_out[i], nit[i] = v[done], it
        for name in out:
            out[name][i] = getattr(loads, name)[done]
        failed.append(act[~ok])
        keep = ok & ~done
        act, v = act[keep], (v + step)[keep]
    bad = np.concatenate([*failed, act]).astype(int)
    conv = np.ones(n, bool)
    if bad.size:
        ref = solve_inflow(model, f[bad], mu[bad], omega[bad])
        v_out[bad], conv[bad], nit[bad] = ref.v_i, ref.converged, ref.iterations
        again = evaluate_cycle(model, f[bad], mu[bad], omega[bad], ref.v_i)[0]
        for name in out:
            out[name][bad] = getattr(again, name)
    return InflowSolution(v_out, conv, nit), CycleLoads(**out)
