"""The optimal hybrid ratio of a sweep: per power, the ratio of maximum C_Z (the paper's
criterion) and of maximum lift, refined between grid points (docs/model.md, "Optimum")."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise

from hfwr.analysis.grid import DEFAULT_POWERS, DEFAULT_RATIOS, check_grid
from hfwr.analysis.sweeps import SweepSolution, solve_sweep, sweep_dataset
from hfwr.config import Config
from hfwr.equilibrium import WarmStart, WarmStarts
from hfwr.physics.cycle import (
    cycle_lift_coefficient,
    upstroke_force_coefficient,
    upstroke_fraction,
)
from hfwr.point import evaluate_points
from hfwr.readings import Model, build_model
from hfwr.solvers import refine

__all__ = ["optimum", "sweep_with_optimum"]

FloatArray = NDArray[np.float64]


def _ratio_values(
    model: Model,
    sol: SweepSolution,
    power: FloatArray,
    ratio: FloatArray,
    start: WarmStart | None = None,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], WarmStart]:
    """(C_Z, lift [g], usable, the solved points as a start) at off-grid ratios, one per power
    row, mu from the solved sweep; ``start`` warm-starts the equilibria (e.g. the nearest
    solved ratio of the same power: continuation in the ratio).

    ``usable``: the candidate is feasible (throttles, equilibrium, energy) and, where mu is
    self-consistent, its own mu converged.

    The candidate's Eq 25 mu is normalised by the sweep's C_f,up range extended by the
    candidate itself (:func:`hfwr.physics.cycle.upstroke_fraction` with ``candidates``); where
    mu is self-consistent the candidate's mu is its own scalar fixed point with the rest of the
    sweep held at its solution. See docs/model.md, "Optimum".
    """
    c = model.cfg.cycle
    cf_grid = upstroke_force_coefficient(
        sol.batch.detail.means["c_z_up"], sol.batch.detail.means["c_x_up"]
    ).reshape(sol.mu_weight.shape)
    row = np.array([int(np.flatnonzero(sol.powers == p_)[0]) for p_ in power], dtype=int)
    rows = cf_grid[row]  # each candidate's sweep row

    def eq25(cf: FloatArray, floor: float, at: NDArray[np.int_]) -> FloatArray:
        return upstroke_fraction(rows[at], c.mu_factor, floor=floor, strict=False, candidates=cf)

    mu_ok: NDArray[np.bool_] | bool = True
    if not model.mu_coupling.self_consistent:
        b = evaluate_points(model, power, ratio, np.full(power.shape, c.mu_fixed), guess=start)
        # Eq 23's weight as the sweep's: Eq 25's mu, or the simulated limit cycle's own mu
        mu_w = model.wing_dynamics.weight_mu(
            b, power.shape, lambda: eq25(b.cf_up, 0.0, np.arange(power.size))
        )
    else:
        warm = WarmStarts(power.size)
        if start is not None:
            warm.put(np.arange(power.size), start)

        def resid(mu: FloatArray, p_: FloatArray, r_: FloatArray, at: FloatArray) -> FloatArray:
            idx = at.astype(int)
            b_ = evaluate_points(model, p_, r_, mu, guess=warm.get(idx))
            warm.put(idx, b_.warm_start())
            return np.asarray(eq25(b_.cf_up, c.mu_floor, idx) - mu)

        root = refine(
            resid,
            np.full(power.shape, c.mu_floor),
            np.full(power.shape, c.mu_factor),
            (power, ratio, np.arange(power.size).astype(float)),
            xatol=model.cfg.numerics.mu_tol,
        )
        mu_w = root.x
        b = evaluate_points(model, power, ratio, mu_w, guess=warm.get(np.arange(power.size)))
        mu_ok = root.converged
    m = b.detail.means
    cz = cycle_lift_coefficient(m["c_z_up"], m["c_z_down"], mu_w)
    usable = b.feasible & mu_ok
    return np.asarray(cz), np.asarray(b.lift_g), np.asarray(usable, bool), b.warm_start()


def _refined_best(
    model: Model, sol: SweepSolution, ds: xr.Dataset, var: str, index: int, refine: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Per power: (ratio, value) of the best feasible grid point of ``var``, refined between
    its neighbours by scipy's bracketing minimiser (x tolerance 0.002) over feasible
    candidates (``index`` 0: C_Z, 1: lift of :func:`_ratio_values`); without ``refine`` the
    best grid point itself."""
    order = np.argsort(sol.ratios)
    rs = sol.ratios[order]
    vals = ds[var].values[:, order]
    feas = ds["feasible"].values[:, order]
    masked = np.where(feas, vals, -np.inf)
    ib = np.argmax(masked, axis=1)
    best_r = rs[ib]
    best_v = masked[np.arange(len(ib)), ib]
    left = rs[np.maximum(ib - 1, 0)]
    right = rs[np.minimum(ib + 1, rs.size - 1)]
    # each power's candidates start from its last candidate, the first from the best grid point
    n_r = sol.ratios.size
    warm = WarmStarts(sol.powers.size)
    rows = np.arange(sol.powers.size)
    warm.put(rows, sol.batch.warm_start().sub(rows * n_r + order[ib]))

    def neg(x: FloatArray, p_: FloatArray) -> FloatArray:
        at = np.array([int(np.flatnonzero(sol.powers == q)[0]) for q in p_], dtype=int)
        cz_c, lift_c, usable, solved = _ratio_values(model, sol, p_, x, warm.get(at))
        warm.put(at, solved)
        value = cz_c if index == 0 else lift_c
        # an infeasible candidate can never be the optimum: a value worse than any grid one
        return np.asarray(np.where(usable, -value, 1e30))

    interior = (ib > 0) & (ib < rs.size - 1) & np.isfinite(best_v) & refine
    ref_r, ref_v = best_r.copy(), best_v.copy()
    if np.any(interior):
        res = elementwise.find_minimum(
            neg,
            (left[interior], best_r[interior], right[interior]),
            args=(sol.powers[interior],),
            tolerances=dict(xatol=0.002, xrtol=0.0),
        )
        better = res.success & (res.f_x < 1e29) & (-res.f_x >= best_v[interior])
        ref_r[interior] = np.where(better, res.x, best_r[interior])
        ref_v[interior] = np.where(better, -res.f_x, best_v[interior])
    return ref_r, ref_v


def _gain(value: float, base: float, ok: bool) -> float | None:
    if not ok or not np.isfinite(value) or not np.isfinite(base) or base <= 0:
        return None
    return float(value / base)


def optimum(
    cfg: Config,
    ds: xr.Dataset,
    model: Model | None = None,
    sol: SweepSolution | None = None,
    refine: bool = True,
) -> list[dict[str, Any]]:
    """Per power: the ratio of maximum C_Z (the paper's criterion) and of maximum lift, refined
    between the neighbouring grid points by scipy's bracketing minimiser (x tolerance 0.002),
    among feasible candidates only, and the gains over ratio 0 (value at the refined optimum
    divided by the ratio-0 value; None where ratio 0 is infeasible). ``refine = False``: the
    best feasible grid point, not refined (no point off the grid is solved)."""
    model = model or build_model(cfg)
    if sol is None:
        sol = solve_sweep(model, ds["power"].values, ds["ratio"].values)
    rc_, vc_ = _refined_best(model, sol, ds, "cz_mean", 0, refine)
    rl_, vl_ = _refined_best(model, sol, ds, "lift_g", 1, refine)
    r0 = float(np.min(sol.ratios))
    n_p = ds.sizes["power"]
    at_zero = r0 == 0.0
    base_cz = ds["cz_mean"].sel(ratio=r0).values if at_zero else np.full(n_p, np.nan)
    base_l = ds["lift_g"].sel(ratio=r0).values if at_zero else np.full(n_p, np.nan)
    base_ok = ds["feasible"].sel(ratio=r0).values if at_zero else np.zeros(n_p, bool)
    out: list[dict[str, Any]] = []
    for i, p in enumerate(sol.powers):
        rc, vc, rl, vl = rc_[i], vc_[i], rl_[i], vl_[i]
        out.append(
            {
                "power_w": float(p),
                "ratio_max_cz": float(rc) if np.isfinite(vc) else None,
                "ratio_max_lift": float(rl) if np.isfinite(vl) else None,
                "cz_max": float(vc) if np.isfinite(vc) else None,
                "lift_max_g": float(vl) if np.isfinite(vl) else None,
                "cz_gain_vs_rotor": _gain(vc, base_cz[i], base_ok[i]),
                "lift_gain_vs_rotor": _gain(vl, base_l[i], base_ok[i]),
                "rotor_feasible": bool(base_ok[i]),
            }
        )
    return out


def sweep_with_optimum(
    cfg: Config,
    powers: ArrayLike = DEFAULT_POWERS,
    ratios: ArrayLike = DEFAULT_RATIOS,
    refine: bool = True,
) -> tuple[xr.Dataset, list[dict[str, Any]]]:
    """Sweep and optimum in one pass (the sweep is solved once); ``refine`` as
    :func:`optimum`'s."""
    model = build_model(cfg)
    p, r = check_grid(powers, ratios, cfg)
    sol = solve_sweep(model, p, r)
    ds = sweep_dataset(sol, cfg)
    return ds, optimum(cfg, ds, model=model, sol=sol, refine=refine)
