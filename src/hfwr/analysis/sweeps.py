"""Power x ratio sweeps (Eqs 17-25): the solved grid and its ``xarray.Dataset``.

Sweeps return an ``xarray.Dataset`` with dims ``(power, ratio)``; units are in each variable's
``attrs`` (:data:`hfwr.analysis.variables.VARIABLES`), the configuration, the readings and the
package version in the Dataset's ``attrs``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from hfwr import __version__
from hfwr.analysis.grid import DEFAULT_POWERS, DEFAULT_RATIOS, check_grid
from hfwr.analysis.variables import VARIABLES
from hfwr.config import Config
from hfwr.equilibrium import WarmStart, WarmStarts
from hfwr.physics.cycle import (
    MuSolution,
    cycle_lift_coefficient,
    solve_mu_fixed_point,
    upstroke_force_coefficient,
    upstroke_fraction,
)
from hfwr.point import (
    EFFICIENCY_POWER,
    PointBatch,
    evaluate_points,
    merge_batches,
    point_figure_of_merit,
    reynolds_range,
)
from hfwr.readings import Model, build_model
from hfwr.solvers import waves
from hfwr.status import Status, first_failure, reasons, where_failed

__all__ = [
    "SweepSolution",
    "config_from_attrs",
    "solve_grid",
    "solve_sweep",
    "sweep",
    "sweep_dataset",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SweepSolution:
    """A solved (power, ratio) grid: the batch of points, Eq 25's mu and the solver record."""

    powers: FloatArray
    ratios: FloatArray
    batch: PointBatch
    mu_weight: FloatArray  # (P, R): Eq 23's weight
    mu_kinematic: FloatArray  # (P, R)
    mu_solution: MuSolution | None


#: the fewest points a continuation's wave must hold: each wave costs a batch per Newton
#: iteration, so narrower waves (a 5 x 11 sweep) are slower than one batch of every point
MIN_WAVE = 32


def solve_grid(
    model: Model,
    power: ArrayLike,
    ratio: ArrayLike,
    mu: ArrayLike,
    axis: int,
    order: ArrayLike | None = None,
) -> PointBatch:
    """Every point of a grid (``power`` [W], ``ratio``, ``mu`` broadcast to one shape), solved
    by continuation along ``axis``: the slices along it in ``order`` (default: by increasing
    ``ratio``, else index order), the first cold, each next one from the solved points at the
    same place in the previous slice (:class:`hfwr.equilibrium.WarmStart`: their (Omega, v_i,
    f), Newton's Jacobian and the spin-up screen's verdict; :func:`hfwr.solvers.waves`). The
    points of a slice are solved together. Returns the points in flat (C) order of the grid.
    Under ``numerics.cold_start = "bracket"`` (the reference path), or where a wave would hold
    fewer than ``MIN_WAVE`` points, every point is solved cold in one batch.
    """
    p, r, m = np.broadcast_arrays(*(np.asarray(a, float) for a in (power, ratio, mu)))
    shape = p.shape
    if order is None:
        along = np.moveaxis(r, axis, 0).reshape(shape[axis], -1)[:, 0]
        order = np.argsort(along, kind="stable")
    order = [int(i) for i in np.asarray(order)]
    pf, rf, mf = p.ravel(), r.ravel(), m.ravel()
    if model.cfg.numerics.cold_start == "bracket" or pf.size < MIN_WAVE * shape[axis]:
        # the reference path (every point from rest), or waves too narrow to pay
        return evaluate_points(model, pf, rf, mf)
    # each point's distance from its predecessor, in power / max power, ratio and mu
    coords = np.stack([pf / max(float(np.max(np.abs(pf))), 1e-300), rf, mf])
    parts: list[PointBatch] = []
    index: list[NDArray[np.int_]] = []
    starts: list[WarmStart] = []
    steps: list[FloatArray] = []
    for cur, before in waves(shape, axis if axis >= 0 else len(shape) + axis, list(order)):
        step = np.zeros(cur.size) if before is None else _distance(coords, cur, before)
        guess = starts[-1] if starts else None
        if len(starts) > 1 and guess is not None:
            guess = guess.extrapolated(
                starts[-2], step / np.where(steps[-1] > 0, steps[-1], np.nan)
            )
        b = evaluate_points(model, pf[cur], rf[cur], mf[cur], guess=guess)
        starts.append(b.warm_start())
        steps.append(step)
        parts.append(b)
        index.append(cur)
    return merge_batches(parts, index)


def _distance(coords: FloatArray, a: NDArray[np.int_], b: NDArray[np.int_]) -> FloatArray:
    """Euclidean distance between the points ``a`` and ``b`` of ``coords`` (3, n)."""
    return np.asarray(np.sqrt(np.sum(np.square(coords[:, a] - coords[:, b]), axis=0)))


def solve_sweep(
    model: Model, powers: FloatArray, ratios: FloatArray, *, carry_records: bool = True
) -> SweepSolution:
    """Solve a (power, ratio) grid under the model's mu coupling (Eqs 3-25): one pass at
    ``cycle.mu_fixed`` with Eq 25's mu as Eq 23's weight, or the self-consistent mu
    (:func:`hfwr.physics.cycle.solve_mu_fixed_point`). The grid is solved by continuation
    along the ratio (:func:`solve_grid`); every solve of the fixed point then starts each point
    from its own previous (Omega, v_i), and with ``carry_records`` (the default) from its
    whole previous solution (:class:`hfwr.equilibrium.WarmStarts`: Newton's Jacobian and the
    spin-up screen too, about a third fewer evaluations per solve)."""
    cfg = model.cfg
    pp, rr = np.meshgrid(powers, ratios, indexing="ij")
    shape = pp.shape
    c = cfg.cycle
    if not model.mu_coupling.self_consistent:
        mu_k = np.full(shape, c.mu_fixed)
        batch = solve_grid(model, pp, rr, mu_k, axis=1)
        # issue 14 hook: Eq 25's mu, or the simulated dynamics' emergent mu
        mu_w = model.wing_dynamics.weight_mu(
            batch, shape, lambda: upstroke_fraction(batch.cf_up.reshape(shape), c.mu_factor)
        )
        mu_k = np.asarray(batch.mu, float).reshape(shape)
        return SweepSolution(powers, ratios, batch, mu_w, mu_k, None)

    p_flat, r_flat = pp.ravel(), rr.ravel()
    # Without carry_records each solve starts from the last one's (Omega, v_i) only. Where the
    # fixed point has no solution its last iterate follows every bit of the equilibria, and
    # the sweep's fixed-point residual is published (claims); with exact derivatives the
    # records no longer move it (measured, issue 16: the periodic reading's unconverged
    # residual is the same to the last digit with and without them, the paper's 5 x 11 sweep
    # costs 109 instead of 150 evaluations per point), so they are carried by default.
    warm = WarmStarts(p_flat.size)
    last: dict[str, Any] = {}

    def cf_at(mu: FloatArray, idx: NDArray[np.int_]) -> FloatArray:
        start = warm.get(idx)
        if start is not None and not carry_records:
            start = WarmStart(start.omega, start.v_i)
        elif start is not None and idx.size == p_flat.size and last.get("mu") is not None:
            solved, solved_mu = start, last["mu"]
            if "older" in last:
                start = _predicted(solved, last["older"], mu, solved_mu, last["older_mu"])
            last["older"], last["older_mu"] = solved, solved_mu
        if start is None and idx.size == p_flat.size:
            b = solve_grid(model, pp, rr, mu.reshape(shape), axis=1)
        else:
            b = evaluate_points(model, p_flat[idx], r_flat[idx], mu, guess=start)
        warm.put(idx, b.warm_start())
        last["mu"], last["batch"] = (mu.copy(), b) if idx.size == p_flat.size else (None, None)
        return b.cf_up

    sol = solve_mu_fixed_point(
        cf_at,
        shape,
        factor=c.mu_factor,
        floor=c.mu_floor,
        tol=cfg.numerics.mu_tol,
        maxiter=cfg.numerics.mu_maxiter,
        damped_steps=cfg.numerics.mu_damped_steps,
        mu0=c.mu_fixed,
    )
    if last.get("mu") is not None and np.array_equal(last["mu"], sol.mu.ravel()):
        # the fixed point's last map evaluation was at the solved mu: its points are the result
        return SweepSolution(powers, ratios, last["batch"], sol.mu, sol.mu, sol)
    final = warm.get(np.arange(p_flat.size))
    assert final is not None
    if not carry_records:
        final = WarmStart(final.omega, final.v_i)
    batch = evaluate_points(model, p_flat, r_flat, sol.mu.ravel(), guess=final)
    return SweepSolution(powers, ratios, batch, sol.mu, sol.mu, sol)


def _predicted(
    solved: WarmStart, older: WarmStart, mu: FloatArray, mu_solved: FloatArray, mu_older: FloatArray
) -> WarmStart:
    """A start at ``mu`` from each point's last two solutions along the fixed point's
    iterates (at ``mu_solved`` and ``mu_older``): the secant in its own mu
    (:meth:`hfwr.equilibrium.WarmStart.extrapolated`; a point depends on its own mu only).
    ``retry`` stays the last solution, so a point Newton cannot settle keeps its path."""
    step = mu_solved - mu_older
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(step != 0.0, (mu - mu_solved) / step, np.nan)
    return solved.extrapolated(older, ratio)


def _point_arrays(sol: SweepSolution, cfg: Config) -> dict[str, NDArray[Any]]:
    """Every per-point variable of the solved grid, flat (before the mu check)."""
    b = sol.batch
    m = b.detail.means
    re_lo, re_hi = reynolds_range(b)
    data: dict[str, NDArray[Any]] = {
        "throttle_input": b.split.throttle_input,
        "throttle_flap": b.split.throttle_flap,
        "throttle_rot": b.split.throttle_rot,
        "frequency_hz": b.split.frequency_hz,
        "omega_rad_s": b.equilibrium.omega,
        "induced_velocity_m_s": b.equilibrium.v_i,
        "mu": sol.mu_weight,
        "mu_kinematic": sol.mu_kinematic,
        "cz_up": m["c_z_up"],
        "cz_down": m["c_z_down"],
        "cx_up": m["c_x_up"],
        "cx_down": m["c_x_down"],
        "cl_up": m["c_l_up"],
        "cl_down": m["c_l_down"],
        "cd_up": m["c_d_up"],
        "cd_down": m["c_d_down"],
        "cf_up": upstroke_force_coefficient(m["c_z_up"], m["c_x_up"]),
        "alpha_up_integral_deg": np.degrees(m["alpha_up_integral"]),
        "alpha_up_mean_deg": np.degrees(m["alpha_up_mean"]),
        "alpha_down_mean_deg": np.degrees(m["alpha_down_mean"]),
        "lift_n": b.lift_n,
        "lift_g": b.lift_g,
        "efficiency_g_per_w": b.efficiency_g_per_w,
        "figure_of_merit": point_figure_of_merit(b, cfg),
        "reynolds_min": re_lo,
        "reynolds_max": re_hi,
        "torque_nm": b.equilibrium.loads.torque_nm,
        "motor_torque_nm": b.equilibrium.motor_torque_nm,
        "power_flap_w": b.split.power_flap_w,
        "power_rot_w": b.split.power_rot_w,
        "power_rot_aero_w": b.power_rot_aero_w,
        "power_rot_electrical_w": b.power_rot_electrical_w,
        "power_flap_electrical_w": b.power_flap_electrical_w,
        "power_electrical_w": b.power_electrical_w,
        "power_flap_aero_w": b.power_flap_aero_w,
        "power_flap_drive_w": b.equilibrium.loads.flap_drive_w,
        "iterations": b.equilibrium.iterations,
        "residual_nm": b.equilibrium.residual_nm,
        "converged": b.equilibrium.converged,
        "closure": b.equilibrium.closure,
        "status": b.status,
    }
    data.update(b.motor_losses or {})
    data.update(getattr(b, "extra_variables", dict)())  # issue 14 hook: simulated outputs
    return data


def sweep_dataset(sol: SweepSolution, cfg: Config) -> xr.Dataset:
    """The Dataset of a solved sweep: every variable of :data:`VARIABLES` the readings
    produce, mu's fixed-point check per power row, and the record of configuration, readings
    and solver in ``attrs``."""
    b = sol.batch
    shape = sol.mu_weight.shape
    mu = sol.mu_weight
    arrays = {k: np.asarray(v).reshape(shape) for k, v in _point_arrays(sol, cfg).items()}
    extra: dict[str, Any] = {}
    ms = sol.mu_solution
    if ms is not None:
        # per power row: does mu satisfy its fixed point? (never an unconverged mu as a result)
        c_ = cfg.cycle
        g = upstroke_fraction(arrays["cf_up"], c_.mu_factor, floor=c_.mu_floor)
        row_res = np.max(np.abs(g - arrays["mu"]), axis=1)
        bad_row = np.broadcast_to((row_res > cfg.numerics.mu_tol)[:, None], shape)
        arrays["status"] = first_failure(
            arrays["status"], where_failed(bad_row, Status.MU_DIVERGED)
        )
        arrays["converged"] = arrays["converged"] & ~bad_row
        extra["mu_residual"] = np.broadcast_to(row_res[:, None], shape).ravel()
    arrays["feasible"] = arrays["status"] == Status.OK
    arrays["reason"] = reasons(arrays["status"].ravel(), **b.reason_values(), **extra).reshape(
        shape
    )
    for up, down, name in (
        ("cz_up", "cz_down", "cz_mean"),
        ("cx_up", "cx_down", "cx_mean"),
        ("cl_up", "cl_down", "cl_mean"),
        ("cd_up", "cd_down", "cd_mean"),
    ):
        arrays[name] = cycle_lift_coefficient(arrays[up], arrays[down], mu)
    ds = xr.Dataset(
        {
            k: (("power", "ratio"), arrays[k], {"units": u, "long_name": d})
            for k, (u, d) in VARIABLES.items()
            if k in arrays  # the DC motors' energy flow exists only under their reading
        },
        coords={
            "power": (
                "power",
                sol.powers,
                {"units": "W", "long_name": "total electrical power P_total"},
            ),
            "ratio": ("ratio", sol.ratios, {"units": "1", "long_name": "hybrid ratio theta"}),
        },
    )
    ds.attrs.update(
        {
            "title": "hfwr power x hybrid-ratio sweep",
            "hfwr_version": __version__,
            "config_json": cfg.model_dump_json(),
            "readings_json": cfg.readings.model_dump_json(),
            "mu_coupling": cfg.readings.mu_coupling,
            "efficiency_power": EFFICIENCY_POWER,
            "mu_converged": int(ms.converged if ms else True),
            "mu_residual": float(ms.residual if ms else 0.0),
            "mu_iterations": int(ms.iterations if ms else 0),
            "mu_method": ms.method if ms else "one pass (Eq 25 weights only)",
            "converged": int(bool(ds["converged"].all()) and (ms.converged if ms else True)),
        }
    )
    return ds


def sweep(
    cfg: Config,
    powers: ArrayLike = DEFAULT_POWERS,
    ratios: ArrayLike = DEFAULT_RATIOS,
    model: Model | None = None,
) -> xr.Dataset:
    """Power x ratio sweep under the configured readings (Eqs 17-25).

    Returns an xarray.Dataset with dims (power, ratio); every variable carries ``units``.
    Infeasible points are kept, flagged by ``feasible`` with a ``reason`` and a ``status``.
    """
    model = model or build_model(cfg)
    p, r = check_grid(powers, ratios, cfg)
    return sweep_dataset(solve_sweep(model, p, r), cfg)


def config_from_attrs(ds: xr.Dataset) -> dict[str, Any]:
    """The configuration recorded in a sweep Dataset."""
    return dict(json.loads(ds.attrs["config_json"]))
