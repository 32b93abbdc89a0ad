"""Constant-lift efficiency, Eq 26 (the experiment of Fig 21): for each lift target and ratio
the total power that makes the lift, epsilon = L / P, and the best ratio."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from hfwr import __version__
from hfwr.analysis.grid import DEFAULT_LIFTS, DEFAULT_RATIOS
from hfwr.analysis.sweeps import solve_sweep
from hfwr.config import Config
from hfwr.equilibrium import WarmStarts
from hfwr.errors import InputError
from hfwr.physics.power import check_ratio, idle_power, total_power
from hfwr.point import (
    EFFICIENCY_POWER,
    PointBatch,
    evaluate_points,
    point_figure_of_merit,
    reynolds_range,
)
from hfwr.readings import Model, build_model
from hfwr.solvers import refine
from hfwr.status import Status, first_failure, reasons, where_failed

__all__ = ["EfficiencySolution", "efficiency", "max_power"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]
MuAt = Callable[[FloatArray, IntArray], FloatArray]


def max_power(ratio: ArrayLike, cfg: Config) -> FloatArray:
    """Largest total power [W] with both motor throttles inside their range (Eqs 17, 19)."""
    r = np.asarray(ratio, float)
    thr = cfg.motors.throttle_max_pct / np.maximum(np.maximum(r, 1.0 - r), 1e-12)
    return np.asarray(total_power(thr, r, cfg.motors))


@dataclass(frozen=True)
class EfficiencySolution:
    """Constant-lift points: for each (lift target, ratio) the power that produces the lift."""

    dataset: xr.Dataset
    targets: list[dict[str, Any]]


@dataclass(frozen=True)
class _MuRule:
    """mu at (P, ratio) of the flat (lift, ratio) points, and the record of how it was got."""

    mu_at: MuAt
    grid_ok: NDArray[np.bool_]
    residual: float
    converged: bool


def _mu_rule(
    model: Model, lift_t: FloatArray, r: FloatArray, p_lo: float, p_hi: FloatArray
) -> _MuRule:
    """One pass: kinematics at cycle.mu_fixed. Self-consistent: the sweep's mu at P, solved
    on a 25-power grid from idle to the largest feasible power and interpolated linearly."""
    cfg = model.cfg
    n = lift_t.size * r.size
    if not model.mu_coupling.self_consistent:

        def fixed(p: FloatArray, idx: IntArray) -> FloatArray:
            return np.full(p.shape, cfg.cycle.mu_fixed)

        return _MuRule(fixed, np.ones(n, bool), 0.0, True)
    if r.size < 2:
        raise InputError("ratios: the kinematic reading needs at least two ratios (Eq 25)")
    p_grid = np.linspace(p_lo * 1.01, float(np.max(p_hi)), 25)
    # its residual is not published and its unconverged powers are flagged: the cheaper
    # continuation that carries each point's Newton Jacobian and screen across solves
    gsol = solve_sweep(model, p_grid, np.sort(r), carry_records=True)
    assert gsol.mu_solution is not None
    order = np.argsort(r)
    mu_grid = np.empty_like(gsol.mu_weight)
    mu_grid[:, order] = gsol.mu_weight
    col = np.tile(np.arange(r.size), lift_t.size)

    def interpolated(p: FloatArray, idx: IntArray) -> FloatArray:
        return np.asarray(
            [np.interp(pi, p_grid, mu_grid[:, col[i]]) for pi, i in zip(p, idx, strict=True)]
        )

    ms = gsol.mu_solution
    return _MuRule(interpolated, np.full(n, ms.converged), ms.residual, ms.converged)


def _power_for_lift(
    model: Model, lf: FloatArray, rf: FloatArray, p_lo: float, p_hi: FloatArray, mu_at: MuAt
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], WarmStarts]:
    """Per flat (lift [g], ratio) point the power [W] in [p_lo, p_hi] whose lift is the
    target (bracketing root find on P), the lift shortfall at p_hi (``top`` = lift(p_hi) -
    target [g]), whether the target is reachable, and each point's last solution. Every solve
    after the first starts each point from its previous solution at the last trial power
    (:class:`hfwr.equilibrium.WarmStarts`: continuation in P)."""
    warm = WarmStarts(lf.size)

    def lift_resid(p: FloatArray, idx_f: FloatArray) -> FloatArray:
        idx = idx_f.astype(int)
        b = evaluate_points(model, p, rf[idx], mu_at(p, idx), guess=warm.get(idx))
        warm.put(idx, b.warm_start())
        return np.asarray(b.lift_g - lf[idx])

    every = np.arange(lf.size)
    top = lift_resid(p_hi, every.astype(float))
    top_state = warm.get(every)  # the solutions at p_hi, every point
    reachable = top >= 0.0
    power = p_hi.copy()
    if np.any(reachable):
        sel = np.flatnonzero(reachable)
        warm = WarmStarts(lf.size)

        def bracket_resid(p: FloatArray, idx_f: FloatArray) -> FloatArray:
            """lift_resid, reusing the residual at p_hi (the bracket's top end) from ``top``."""
            idx = idx_f.astype(int)
            # find_root evaluates the bracket's ends first, p_lo (which fills ``warm``), then
            # p_hi: that one is already solved, and its state warm-starts the next iterate
            if np.all(warm.solved[idx]) and np.array_equal(p, p_hi[idx]):
                assert top_state is not None
                warm.put(idx, top_state.sub(idx))
                return np.asarray(top[idx])
            return lift_resid(p, idx_f)

        root = refine(
            bracket_resid,
            np.full(sel.size, p_lo),
            p_hi[sel],
            (sel.astype(float),),
            xatol=1e-9,
            xrtol=1e-12,
            fatol=1e-6,
        )
        power[sel] = root.x
    last = WarmStarts(lf.size)
    if top_state is not None:
        last.put(every, top_state)
    if np.any(reachable) and np.all(warm.solved[np.flatnonzero(reachable)]):
        sel = np.flatnonzero(reachable)
        start = warm.get(sel)
        assert start is not None
        last.put(sel, start)
    return power, top, reachable, last


def _targets(
    lift_t: FloatArray,
    r: FloatArray,
    power: FloatArray,
    p_el: FloatArray,
    eps: FloatArray,
    reachable: NDArray[np.bool_],
    feasible: NDArray[np.bool_],
    reason: NDArray[np.str_],
) -> list[dict[str, Any]]:
    """The per-target records (JSON): every ratio's power and epsilon, the best ratio and its
    gain over ratio 0. Arrays are (lift, ratio)."""
    targets = []
    for i, lt in enumerate(lift_t):
        e = np.where(feasible[i], eps[i], -np.inf)
        j = int(np.argmax(e))
        ok = np.isfinite(e[j])
        zero = np.flatnonzero(r == 0.0)
        base = float(e[zero[0]]) if zero.size and np.isfinite(e[zero[0]]) else None
        points = []
        for k in range(r.size):
            reach = bool(reachable[i, k])
            points.append(
                {
                    "ratio": float(r[k]),
                    "power_w": float(power[i, k]) if reach else None,
                    "power_electrical_w": float(p_el[i, k]) if reach else None,
                    "efficiency_g_per_w": float(eps[i, k]) if reach else None,
                    "feasible": bool(feasible[i, k]),
                    "reason": str(reason[i, k]),
                }
            )
        targets.append(
            {
                "lift_g": float(lt),
                "points": points,
                "ratio_opt": float(r[j]) if ok else None,
                "efficiency_opt_g_per_w": float(e[j]) if ok else None,
                "efficiency_rotor_g_per_w": base,
                "efficiency_ratio_vs_rotor": float(e[j] / base) if ok and base else None,
                "efficiency_power": EFFICIENCY_POWER,
            }
        )
    return targets


def _dataset(
    model: Model,
    lift_t: FloatArray,
    r: FloatArray,
    final: PointBatch,
    cols: dict[str, NDArray[Any]],
    rule: _MuRule,
) -> xr.Dataset:
    """The (lift, ratio) Dataset of the solved points."""
    shape = (lift_t.size, r.size)
    meta = {
        "power_w": ("W", "total power for the target lift (Eqs 17-22)"),
        "power_electrical_w": ("W", "electrical power drawn under readings.motor_model"),
        "efficiency_g_per_w": ("g/W", "epsilon = L / P (Eq 26), P = power_electrical_w"),
        "lift_g_model": ("g", "model lift at that power"),
        "mu": ("1", "kinematic upstroke fraction"),
        "omega_rad_s": ("rad/s", "rotation speed"),
        "frequency_hz": ("Hz", "flapping frequency"),
        "feasible": ("1", "target reached inside the motors' range, converged"),
        "reason": ("", "why infeasible"),
        "status": ("1", "why infeasible as a code (hfwr.status.Status; 0 = feasible)"),
        # issue 13: the figure of merit and the Reynolds range met at the solved power
        "figure_of_merit": ("1", "figure of merit T^1.5 / sqrt(2 rho A) / P_shaft (shaft power)"),
        "reynolds_min": ("1", "smallest element Reynolds number |W| c / nu over the cycle"),
        "reynolds_max": ("1", "largest element Reynolds number |W| c / nu over the cycle"),
    }
    re_lo, re_hi = reynolds_range(final)
    values = {
        **cols,
        "figure_of_merit": point_figure_of_merit(final, model.cfg),
        "reynolds_min": re_lo,
        "reynolds_max": re_hi,
        "lift_g_model": final.lift_g,
        "mu": final.mu,
        "omega_rad_s": final.equilibrium.omega,
        "frequency_hz": final.split.frequency_hz,
    }
    ds = xr.Dataset(
        {
            k: (
                ("lift", "ratio"),
                np.asarray(values[k]).reshape(shape),
                {"units": u, "long_name": d},
            )
            for k, (u, d) in meta.items()
        },
        coords={
            "lift": ("lift", lift_t, {"units": "g", "long_name": "lift target"}),
            "ratio": ("ratio", r, {"units": "1", "long_name": "hybrid ratio theta"}),
        },
    )
    cfg = model.cfg
    ds.attrs.update(
        {
            "title": "hfwr constant-lift efficiency (Eq 26)",
            "hfwr_version": __version__,
            "config_json": cfg.model_dump_json(),
            "readings_json": cfg.readings.model_dump_json(),
            "mu_rule": model.mu_coupling.efficiency_rule,
            "efficiency_power": EFFICIENCY_POWER,
            "mu_residual": float(rule.residual),
            "mu_converged": int(rule.converged),
        }
    )
    return ds


def efficiency(
    cfg: Config,
    lifts: ArrayLike = DEFAULT_LIFTS,
    ratios: ArrayLike = DEFAULT_RATIOS,
    model: Model | None = None,
) -> EfficiencySolution:
    """Constant-lift efficiency (Eq 26, the experiment of Fig 21).

    For each lift target L [g] and ratio, the total power P with lift(P, ratio) = L (a
    vectorised bracketing root find on P within the motors' throttle range), epsilon = L / P,
    the ratio of maximum epsilon and epsilon(ratio_opt) / epsilon(0).

    mu rule: one pass (readings.mu_coupling = "weight") runs the kinematics at cycle.mu_fixed,
    so lift at (P, ratio) needs no sweep. Self-consistent ("kinematic"): mu at (P, ratio) is
    the self-consistent mu of the full ratio sweep at P, solved on a grid of
    ``numerics``-independent 25 powers from idle to the largest feasible power and
    interpolated linearly in P; the largest fixed-point residual on the grid is recorded
    (``mu_residual``) and points whose grid did not converge are flagged.
    """
    model = model or build_model(cfg)
    lift_t = np.atleast_1d(np.asarray(lifts, float))
    r = np.atleast_1d(np.asarray(ratios, float))
    check_ratio(r)
    bad = ~np.isfinite(lift_t) | (lift_t <= 0)
    if np.any(bad):
        raise InputError(f"lift = {lift_t[bad][0]:g} g: lift targets must be finite and > 0")
    if len(set(r.tolist())) != r.size:
        raise InputError("ratios: values must be distinct")
    ll, rr = np.meshgrid(lift_t, r, indexing="ij")
    lf, rf = ll.ravel(), rr.ravel()
    p_lo = idle_power(cfg.motors) * 1.001
    p_hi = max_power(rf, cfg)
    rule = _mu_rule(model, lift_t, r, p_lo, p_hi)
    power, top, reachable, last = _power_for_lift(model, lf, rf, p_lo, p_hi, rule.mu_at)
    # where the wing dynamics are simulated, the final solve continues the root's last limit
    # cycles (the same orbit, a fraction of the cost); the prescribed readings solve it afresh
    start = last.get(np.arange(lf.size)) if model.wing_dynamics.emergent_mu else None
    final = evaluate_points(model, power, rf, rule.mu_at(power, np.arange(lf.size)), guess=start)
    # an unreachable target overrides every other status; then the mu grid's convergence
    status = np.where(~reachable, Status.LIFT_NOT_REACHED, final.status)
    status = first_failure(status, where_failed(~rule.grid_ok, Status.MU_GRID_DIVERGED))
    reason = reasons(status, **final.reason_values(), lift_max=top + lf, power_max=p_hi)
    feasible = (status == Status.OK) & reachable
    # the electrical power the motor model says is drawn: P_total under the Eq 17 fits; under
    # readings.motor_model = "dc" the DC rotation motor's own draw plus the flap motor's Eq 17
    p_el = final.power_rot_electrical_w + final.power_flap_electrical_w
    eps = np.where(reachable, lf / p_el, 0.0)
    cols = {
        "power_w": power,
        "power_electrical_w": p_el,
        "efficiency_g_per_w": eps,
        "feasible": feasible,
        "reason": reason,
        "status": status,
    }
    ds = _dataset(model, lift_t, r, final, cols, rule)
    shape = ll.shape
    targets = _targets(
        lift_t,
        r,
        power.reshape(shape),
        p_el.reshape(shape),
        eps.reshape(shape),
        reachable.reshape(shape),
        feasible.reshape(shape),
        reason.reshape(shape),
    )
    return EfficiencySolution(dataset=ds, targets=targets)
