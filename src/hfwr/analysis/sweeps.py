"""Hybrid-ratio analyses: power x ratio sweeps (Eqs 23-25), the optimal ratio, and the
constant-lift efficiency of Eq 26 (the experiment of Fig 21).

Sweeps return an ``xarray.Dataset`` with dims ``(power, ratio)``; units are in each variable's
``attrs``, the configuration, the readings and the package version in the Dataset's ``attrs``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import elementwise

from hfwr import __version__
from hfwr.config import Config
from hfwr.errors import InputError
from hfwr.physics.cycle import (
    MuSolution,
    cycle_lift_coefficient,
    solve_mu_fixed_point,
    upstroke_force_coefficient,
    upstroke_fraction,
)
from hfwr.physics.power import check_power, check_ratio, idle_power, motor_throttle_for_power
from hfwr.point import PointBatch, evaluate_points
from hfwr.readings import Model, build_model

FloatArray = NDArray[np.float64]

DEFAULT_POWERS = (10.0, 15.0, 20.0, 25.0, 30.0)
DEFAULT_RATIOS = tuple(np.round(np.linspace(0.0, 1.0, 11), 10))
DEFAULT_LIFTS = (30.0, 35.0, 40.0)

VARIABLES: dict[str, tuple[str, str]] = {
    # name: (units, description)
    "throttle_input": ("%", "input throttle Thr_input (Eq 22)"),
    "throttle_flap": ("%", "flap-motor throttle (Eq 19)"),
    "throttle_rot": ("%", "rotation-motor throttle (Eq 19)"),
    "frequency_hz": ("Hz", "flapping frequency (Eq 18)"),
    "omega_rad_s": ("rad/s", "rotation speed from the torque balance"),
    "induced_velocity_m_s": ("m/s", "uniform momentum induced velocity"),
    "mu": ("1", "upstroke fraction used as Eq 23's weight (Eq 25)"),
    "mu_kinematic": ("1", "upstroke fraction of the kinematics (Eqs 3-12)"),
    "cz_mean": ("1", "cycle-averaged lift coefficient C_Z (Eq 23)"),
    "cx_mean": ("1", "cycle-averaged in-plane force coefficient C_X (Eq 23 form)"),
    "cz_up": ("1", "upstroke mean C_z"),
    "cz_down": ("1", "downstroke mean C_z"),
    "cx_up": ("1", "upstroke mean C_x"),
    "cx_down": ("1", "downstroke mean C_x"),
    "cl_up": ("1", "upstroke mean C_L"),
    "cl_down": ("1", "downstroke mean C_L"),
    "cd_up": ("1", "upstroke mean C_D"),
    "cd_down": ("1", "downstroke mean C_D"),
    "cl_mean": ("1", "mu-weighted C_L (Eq 23 form)"),
    "cd_mean": ("1", "mu-weighted C_D (Eq 23 form)"),
    "cf_up": ("1", "upstroke force coefficient C_f,up (Eq 24)"),
    "alpha_up_integral_deg": (
        "deg",
        "time integral of alpha* over the upstroke, in cycle units, 75 % span",
    ),
    "alpha_up_mean_deg": ("deg", "upstroke mean alpha* at 75 % span"),
    "alpha_down_mean_deg": ("deg", "downstroke mean alpha* at 75 % span"),
    "lift_n": ("N", "cycle-mean vertical force of all wings"),
    "lift_g": ("g", "cycle-mean lift in grams-force"),
    "efficiency_g_per_w": ("g/W", "power efficiency epsilon = L / P_total (Eq 26)"),
    "torque_nm": ("N m", "cycle-mean aerodynamic torque about the rotation axis"),
    "motor_torque_nm": ("N m", "torque the rotation motor delivers"),
    "power_flap_w": ("W", "flap-motor electrical power (Eq 17)"),
    "power_rot_w": ("W", "rotation-motor electrical power (Eq 17)"),
    "power_rot_aero_w": ("W", "rotation shaft power Omega (Q + friction)"),
    "power_rot_electrical_w": ("W", "rotation motor's electrical power under readings.motor_model"),
    "power_flap_electrical_w": (
        "W",
        "flap motor's electrical power (Eq 17, or DC with flap_frequency load)",
    ),
    "power_flap_aero_w": ("W", "mean flapping power put into the air"),
    "power_flap_drive_w": (
        "W",
        "mean power the flap drive delivers: air plus wing inertia (readings.flap_inertia)",
    ),
    **{
        f"{m}_motor_{k}": ("W", f"{name} DC motor: {what} (readings.motor_model dc)")
        for m, name in (("rot", "rotation"), ("flap", "flap"))
        for k, what in (
            ("power_shaft_w", "shaft power at the gear output"),
            ("loss_copper_w", "copper loss I^2 (R + R_s)"),
            ("loss_brush_w", "brush contact loss V_b I"),
            ("loss_no_load_w", "no-load loss I0 E"),
            ("loss_gear_w", "gear mesh and friction loss"),
        )
    },
    "iterations": ("1", "torque-balance iterations"),
    "residual_nm": ("N m", "torque-balance residual"),
    "converged": ("1", "the point's equilibrium converged"),
    "feasible": ("1", "throttles in range, equilibrium found, energy within supply"),
    "closure": (
        "",
        "what set Omega: torque, power, dc, overrun, passive, stalled or prescribed",
    ),
    "reason": ("", "why the point is infeasible ('' if feasible)"),
}


def parse_range(text: str, name: str) -> list[float]:
    """Parse ``"a,b,c"`` or ``"start:stop:step"`` (stop included) into floats."""
    try:
        if ":" in text:
            parts = [float(x) for x in text.split(":")]
            if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
                raise ValueError
            n = int(np.floor((parts[1] - parts[0]) / parts[2] + 1e-9)) + 1
            vals = [round(parts[0] + i * parts[2], 12) for i in range(n)]
        else:
            vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise InputError(
            f"{name} = {text!r}: give a comma list (10,15,20) or start:stop:step (0:1:0.1)"
        ) from None
    if not vals or not all(np.isfinite(vals)):
        raise InputError(f"{name} = {text!r}: no finite values")
    return vals


def _grid(powers: ArrayLike, ratios: ArrayLike, cfg: Config) -> tuple[FloatArray, FloatArray]:
    p = np.atleast_1d(np.asarray(powers, float))
    r = np.atleast_1d(np.asarray(ratios, float))
    check_power(p, cfg.motors)
    check_ratio(r)
    if len(set(p.tolist())) != p.size:
        raise InputError("power: values must be distinct")
    if len(set(r.tolist())) != r.size:
        raise InputError("ratios: values must be distinct")
    if r.size < 2:
        raise InputError(
            "ratios: a sweep needs at least two hybrid ratios (Eq 25 normalises over them)"
        )
    return p, r


@dataclass(frozen=True)
class SweepSolution:
    """A solved (power, ratio) grid: the batch of points, Eq 25's mu and the solver record."""

    powers: FloatArray
    ratios: FloatArray
    batch: PointBatch
    mu_weight: FloatArray  # (P, R): Eq 23's weight
    mu_kinematic: FloatArray  # (P, R)
    mu_solution: MuSolution | None


def solve_sweep(model: Model, powers: FloatArray, ratios: FloatArray) -> SweepSolution:
    """Solve a (power, ratio) grid under the configured mu coupling (Eqs 3-25)."""
    cfg = model.cfg
    pp, rr = np.meshgrid(powers, ratios, indexing="ij")
    shape = pp.shape
    c = cfg.cycle
    if cfg.readings.mu_coupling == "weight":
        mu_k = np.full(shape, c.mu_fixed)
        batch = evaluate_points(model, pp.ravel(), rr.ravel(), mu_k.ravel())
        mu_w = upstroke_fraction(batch.cf_up.reshape(shape), c.mu_factor)
        return SweepSolution(powers, ratios, batch, mu_w, mu_k, None)

    p_flat, r_flat = pp.ravel(), rr.ravel()
    warm: dict[str, FloatArray] = {}

    def cf_at(mu: FloatArray, idx: NDArray[np.int_]) -> FloatArray:
        guess = (warm["omega"][idx], warm["v_i"][idx]) if warm else None
        b = evaluate_points(model, p_flat[idx], r_flat[idx], mu, guess=guess)
        if not warm:
            warm["omega"], warm["v_i"] = b.equilibrium.omega.copy(), b.equilibrium.v_i.copy()
        else:
            warm["omega"][idx], warm["v_i"][idx] = b.equilibrium.omega, b.equilibrium.v_i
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
    batch = evaluate_points(
        model, p_flat, r_flat, sol.mu.ravel(), guess=(warm["omega"], warm["v_i"])
    )
    return SweepSolution(powers, ratios, batch, sol.mu, sol.mu, sol)


def _dataset(sol: SweepSolution, cfg: Config) -> xr.Dataset:
    b = sol.batch
    shape = sol.mu_weight.shape
    m = b.detail.means
    mu = sol.mu_weight
    data: dict[str, NDArray[Any]] = {
        "throttle_input": b.split.throttle_input,
        "throttle_flap": b.split.throttle_flap,
        "throttle_rot": b.split.throttle_rot,
        "frequency_hz": b.split.frequency_hz,
        "omega_rad_s": b.equilibrium.omega,
        "induced_velocity_m_s": b.equilibrium.v_i,
        "mu": mu,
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
        "torque_nm": b.equilibrium.loads.torque_nm,
        "motor_torque_nm": b.equilibrium.motor_torque_nm,
        "power_flap_w": b.split.power_flap_w,
        "power_rot_w": b.split.power_rot_w,
        "power_rot_aero_w": b.power_rot_aero_w,
        "power_rot_electrical_w": b.power_rot_electrical_w,
        "power_flap_electrical_w": b.power_flap_electrical_w,
        "power_flap_aero_w": b.power_flap_aero_w,
        "power_flap_drive_w": b.equilibrium.loads.flap_drive_w,
        "iterations": b.equilibrium.iterations,
        "residual_nm": b.equilibrium.residual_nm,
        "converged": b.equilibrium.converged,
        "feasible": b.feasible,
        "closure": b.equilibrium.closure,
        "reason": b.reason,
    }
    data.update(b.motor_losses or {})
    arrays = {k: np.asarray(v).reshape(shape) for k, v in data.items()}
    ms0 = sol.mu_solution
    if ms0 is not None:
        # per power row: does mu satisfy its fixed point? (never an unconverged mu as a result)
        c_ = cfg.cycle
        g = np.maximum(c_.mu_floor, upstroke_fraction(arrays["cf_up"], c_.mu_factor))
        row_res = np.max(np.abs(g - arrays["mu"]), axis=1)
        bad_row = row_res > cfg.numerics.mu_tol
        if np.any(bad_row):
            msg = np.char.add(
                "self-consistent mu did not converge (row residual ",
                np.char.add(np.char.mod("%.3g", row_res), ")"),
            )
            why = np.broadcast_to(msg[:, None], shape)
            arrays["reason"] = np.where(
                bad_row[:, None] & (arrays["reason"] == ""), why, arrays["reason"]
            ).astype(str)
            arrays["converged"] = arrays["converged"] & ~bad_row[:, None]
            arrays["feasible"] = arrays["feasible"] & ~bad_row[:, None]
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
    ms = sol.mu_solution
    ds.attrs.update(
        {
            "title": "hfwr power x hybrid-ratio sweep",
            "hfwr_version": __version__,
            "config_json": cfg.model_dump_json(),
            "readings_json": cfg.readings.model_dump_json(),
            "mu_coupling": cfg.readings.mu_coupling,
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
    Infeasible points are kept, flagged by ``feasible`` with a ``reason``.
    """
    model = model or build_model(cfg)
    p, r = _grid(powers, ratios, cfg)
    return _dataset(solve_sweep(model, p, r), cfg)


# --------------------------------------------------------------------------- optimum


def _ratio_values(
    model: Model, sol: SweepSolution, power: FloatArray, ratio: FloatArray
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """(C_Z, lift [g], usable) at off-grid ratios, one per power row, mu from the solved sweep.

    ``usable``: the candidate is feasible (throttles, equilibrium, energy) and, in the
    kinematic reading, its own mu converged.

    The candidate's Eq 25 mu is normalised by the sweep's C_f,up range extended by the
    candidate itself (Eq 25 over the grid plus this point); in the kinematic reading the
    candidate's mu is its own scalar fixed point with the rest of the sweep held at its
    solution. See docs/model.md, "Optimum".
    """
    cfg = model.cfg
    c = cfg.cycle
    cf_grid = upstroke_force_coefficient(
        sol.batch.detail.means["c_z_up"], sol.batch.detail.means["c_x_up"]
    ).reshape(sol.mu_weight.shape)
    row = np.array([int(np.flatnonzero(sol.powers == p_)[0]) for p_ in power], dtype=int)
    lo = cf_grid.min(axis=1)[row]
    hi = cf_grid.max(axis=1)[row]

    def eq25(cf: FloatArray, floor: float) -> FloatArray:
        lo_, hi_ = np.minimum(lo, cf), np.maximum(hi, cf)
        return np.maximum(floor, c.mu_factor * (cf - lo_) / (hi_ - lo_))

    if cfg.readings.mu_coupling == "weight":
        b = evaluate_points(model, power, ratio, np.full(power.shape, c.mu_fixed))
        mu_w = eq25(b.cf_up, 0.0)
    else:

        def resid(
            mu: FloatArray, p_: FloatArray, r_: FloatArray, lo_: FloatArray, hi_: FloatArray
        ) -> FloatArray:
            bb = evaluate_points(model, p_, r_, mu)
            cf = bb.cf_up
            l2, h2 = np.minimum(lo_, cf), np.maximum(hi_, cf)
            return np.maximum(c.mu_floor, c.mu_factor * (cf - l2) / (h2 - l2)) - mu

        res = elementwise.find_root(
            resid,
            (np.full(power.shape, c.mu_floor), np.full(power.shape, c.mu_factor)),
            args=(power, ratio, lo, hi),
            tolerances=dict(xatol=cfg.numerics.mu_tol),
        )
        mu_w = res.x
        b = evaluate_points(model, power, ratio, mu_w)
        mu_ok = res.success
    m = b.detail.means
    cz = cycle_lift_coefficient(m["c_z_up"], m["c_z_down"], mu_w)
    usable = b.feasible & (mu_ok if cfg.readings.mu_coupling != "weight" else True)
    return np.asarray(cz), np.asarray(b.lift_g), np.asarray(usable, bool)


def optimum(
    cfg: Config, ds: xr.Dataset, model: Model | None = None, sol: SweepSolution | None = None
) -> list[dict[str, Any]]:
    """Per power: the ratio of maximum C_Z (the paper's criterion) and of maximum lift, refined
    between the neighbouring grid points by scipy's bracketing minimiser (x tolerance 0.002),
    among feasible candidates only, and the gains over ratio 0 (value at the refined optimum
    divided by the ratio-0 value; None where ratio 0 is infeasible)."""
    model = model or build_model(cfg)
    if sol is None:
        sol = solve_sweep(model, ds["power"].values, ds["ratio"].values)
    ratios = sol.ratios
    out: list[dict[str, Any]] = []
    order = np.argsort(ratios)
    rs = ratios[order]
    results: dict[str, tuple[FloatArray, FloatArray]] = {}
    for key, var in (("cz", "cz_mean"), ("lift", "lift_g")):
        vals = ds[var].values[:, order]
        feas = ds["feasible"].values[:, order]
        masked = np.where(feas, vals, -np.inf)
        ib = np.argmax(masked, axis=1)
        best_r = rs[ib]
        best_v = masked[np.arange(len(ib)), ib]
        left = rs[np.maximum(ib - 1, 0)]
        right = rs[np.minimum(ib + 1, rs.size - 1)]
        index = 0 if key == "cz" else 1

        def neg(x: FloatArray, p_: FloatArray, key_index: int = index) -> FloatArray:
            cz_c, lift_c, usable = _ratio_values(model, sol, p_, x)
            value = cz_c if key_index == 0 else lift_c
            # an infeasible candidate can never be the optimum: a value worse than any grid one
            return np.asarray(np.where(usable, -value, 1e30))

        interior = (ib > 0) & (ib < rs.size - 1) & np.isfinite(best_v)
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
        results[key] = (ref_r, ref_v)
    base_cz = (
        ds["cz_mean"].sel(ratio=rs[0]).values
        if rs[0] == 0.0
        else np.full(ds.sizes["power"], np.nan)
    )
    base_l = (
        ds["lift_g"].sel(ratio=rs[0]).values if rs[0] == 0.0 else np.full(ds.sizes["power"], np.nan)
    )
    base_ok = (
        ds["feasible"].sel(ratio=rs[0]).values
        if rs[0] == 0.0
        else np.zeros(ds.sizes["power"], bool)
    )
    for i, p in enumerate(sol.powers):
        rc, vc = results["cz"][0][i], results["cz"][1][i]
        rl, vl = results["lift"][0][i], results["lift"][1][i]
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


def _gain(value: float, base: float, ok: bool) -> float | None:
    if not ok or not np.isfinite(value) or not np.isfinite(base) or base <= 0:
        return None
    return float(value / base)


def sweep_with_optimum(
    cfg: Config, powers: ArrayLike = DEFAULT_POWERS, ratios: ArrayLike = DEFAULT_RATIOS
) -> tuple[xr.Dataset, list[dict[str, Any]]]:
    """Sweep and optimum in one pass (the sweep is solved once)."""
    model = build_model(cfg)
    p, r = _grid(powers, ratios, cfg)
    sol = solve_sweep(model, p, r)
    ds = _dataset(sol, cfg)
    return ds, optimum(cfg, ds, model=model, sol=sol)


def config_from_attrs(ds: xr.Dataset) -> dict[str, Any]:
    """The configuration recorded in a sweep Dataset."""
    return dict(json.loads(ds.attrs["config_json"]))


# --------------------------------------------------------------------------- Eq 26


def max_power(ratio: ArrayLike, cfg: Config) -> FloatArray:
    """Largest total power [W] with both motor throttles inside their range (Eqs 17, 19)."""
    from hfwr.physics.power import total_power

    r = np.asarray(ratio, float)
    thr = cfg.motors.throttle_max_pct / np.maximum(np.maximum(r, 1.0 - r), 1e-12)
    return np.asarray(total_power(thr, r, cfg.motors))


@dataclass(frozen=True)
class EfficiencySolution:
    """Constant-lift points: for each (lift target, ratio) the power that produces the lift."""

    dataset: xr.Dataset
    targets: list[dict[str, Any]]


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

    mu rule: readings.mu_coupling = "weight" runs the kinematics at cycle.mu_fixed, so lift at
    (P, ratio) needs no sweep. "kinematic": mu at (P, ratio) is the self-consistent mu of the
    full ratio sweep at P, solved on a grid of ``numerics``-independent 25 powers from idle to the
    largest feasible power and interpolated linearly in P; the largest fixed-point residual on
    the grid is recorded (``mu_residual``) and points whose grid did not converge are flagged.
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
    mu_residual = 0.0
    mu_converged = True
    if cfg.readings.mu_coupling == "weight":

        def mu_at(p: FloatArray, idx: NDArray[np.int_]) -> FloatArray:
            return np.full(p.shape, cfg.cycle.mu_fixed)

        grid_ok = np.ones(lf.shape, bool)
    else:
        if r.size < 2:
            raise InputError("ratios: the kinematic reading needs at least two ratios (Eq 25)")
        p_grid = np.linspace(p_lo * 1.01, float(np.max(p_hi)), 25)
        gsol = solve_sweep(model, p_grid, np.sort(r))
        assert gsol.mu_solution is not None
        mu_residual = gsol.mu_solution.residual
        mu_converged = gsol.mu_solution.converged
        order = np.argsort(r)
        mu_grid = np.empty_like(gsol.mu_weight)
        mu_grid[:, order] = gsol.mu_weight
        col = np.tile(np.arange(r.size), lift_t.size)

        def mu_at(p: FloatArray, idx: NDArray[np.int_]) -> FloatArray:
            return np.asarray(
                [np.interp(pi, p_grid, mu_grid[:, col[i]]) for pi, i in zip(p, idx, strict=True)]
            )

        grid_ok = np.full(lf.shape, mu_converged)

    warm: dict[str, FloatArray] = {}

    def lift_resid(p: FloatArray, idx_f: FloatArray) -> FloatArray:
        idx = idx_f.astype(int)
        guess = (warm["omega"][idx], warm["v_i"][idx]) if warm else None
        b = evaluate_points(model, p, rf[idx], mu_at(p, idx), guess=guess)
        if not warm:
            warm["omega"] = np.zeros(lf.size)
            warm["v_i"] = np.zeros(lf.size)
        warm["omega"][idx], warm["v_i"][idx] = b.equilibrium.omega, b.equilibrium.v_i
        return np.asarray(b.lift_g - lf[idx])

    idx_all = np.arange(lf.size).astype(float)
    top = lift_resid(p_hi, idx_all)
    top_state = {k: v.copy() for k, v in warm.items()}  # (Omega, v_i) at p_hi, every point
    reachable = top >= 0.0
    power = p_hi.copy()
    if np.any(reachable):
        sel = np.flatnonzero(reachable)
        warm.clear()

        def bracket_resid(p: FloatArray, idx_f: FloatArray) -> FloatArray:
            """lift_resid, reusing the residual at p_hi (the bracket's top end) from ``top``."""
            idx = idx_f.astype(int)
            # find_root evaluates the bracket's ends first, p_lo (which fills ``warm``), then
            # p_hi: that one is already solved, and its state warm-starts the next iterate
            if warm and np.array_equal(p, p_hi[idx]):
                for k in warm:
                    warm[k][idx] = top_state[k][idx]
                return np.asarray(top[idx])
            return lift_resid(p, idx_f)

        res = elementwise.find_root(
            bracket_resid,
            (np.full(sel.size, p_lo), p_hi[sel]),
            args=(sel.astype(float),),
            tolerances=dict(xatol=1e-9, xrtol=1e-12, fatol=1e-6),
        )
        power[sel] = res.x
    warm.clear()
    final = evaluate_points(model, power, rf, mu_at(power, np.arange(lf.size)))
    reason = final.reason.astype(object)
    top_lift = top + lf
    unreachable_msg = np.char.add(
        np.char.add("lift target not reached: at most ", np.char.mod("%.1f g", top_lift)),
        np.char.add(" at the largest feasible power ", np.char.mod("%.1f W", p_hi)),
    )
    reason = np.where(~reachable, unreachable_msg, reason)
    reason = np.where(
        (reason == "") & ~grid_ok, "self-consistent mu did not converge on the power grid", reason
    )
    feasible = (reason == "") & reachable
    # the electrical power the motor model says is drawn: P_total under the Eq 17 fits; under
    # readings.motor_model = "dc" the DC rotation motor's own draw plus the flap motor's Eq 17
    p_el = final.power_rot_electrical_w + final.power_flap_electrical_w
    eps = np.where(reachable, lf / p_el, 0.0)
    shape = ll.shape
    ds = xr.Dataset(
        {
            "power_w": (
                ("lift", "ratio"),
                power.reshape(shape),
                {"units": "W", "long_name": "total power for the target lift (Eqs 17-22)"},
            ),
            "power_electrical_w": (
                ("lift", "ratio"),
                p_el.reshape(shape),
                {"units": "W", "long_name": "electrical power drawn under readings.motor_model"},
            ),
            "efficiency_g_per_w": (
                ("lift", "ratio"),
                eps.reshape(shape),
                {"units": "g/W", "long_name": "epsilon = L / P (Eq 26), P = power_electrical_w"},
            ),
            "lift_g_model": (
                ("lift", "ratio"),
                final.lift_g.reshape(shape),
                {"units": "g", "long_name": "model lift at that power"},
            ),
            "mu": (
                ("lift", "ratio"),
                final.mu.reshape(shape),
                {"units": "1", "long_name": "kinematic upstroke fraction"},
            ),
            "omega_rad_s": (
                ("lift", "ratio"),
                final.equilibrium.omega.reshape(shape),
                {"units": "rad/s", "long_name": "rotation speed"},
            ),
            "frequency_hz": (
                ("lift", "ratio"),
                final.split.frequency_hz.reshape(shape),
                {"units": "Hz", "long_name": "flapping frequency"},
            ),
            "feasible": (
                ("lift", "ratio"),
                feasible.reshape(shape),
                {"units": "1", "long_name": "target reached inside the motors' range, converged"},
            ),
            "reason": (
                ("lift", "ratio"),
                reason.astype(str).reshape(shape),
                {"units": "", "long_name": "why infeasible"},
            ),
        },
        coords={
            "lift": ("lift", lift_t, {"units": "g", "long_name": "lift target"}),
            "ratio": ("ratio", r, {"units": "1", "long_name": "hybrid ratio theta"}),
        },
    )
    ds.attrs.update(
        {
            "title": "hfwr constant-lift efficiency (Eq 26)",
            "hfwr_version": __version__,
            "config_json": cfg.model_dump_json(),
            "readings_json": cfg.readings.model_dump_json(),
            "mu_rule": (
                "kinematics at cycle.mu_fixed"
                if cfg.readings.mu_coupling == "weight"
                else "self-consistent mu of the full ratio sweep at P, on a 25-power grid, "
                "linear in P"
            ),
            "mu_residual": float(mu_residual),
            "mu_converged": int(mu_converged),
        }
    )
    targets = []
    for i, lt in enumerate(lift_t):
        e = np.where(feasible.reshape(shape)[i], eps.reshape(shape)[i], -np.inf)
        j = int(np.argmax(e))
        ok = np.isfinite(e[j])
        zero = np.flatnonzero(r == 0.0)
        base = float(e[zero[0]]) if zero.size and np.isfinite(e[zero[0]]) else None
        targets.append(
            {
                "lift_g": float(lt),
                "points": [
                    {
                        "ratio": float(r[k]),
                        "power_w": float(power.reshape(shape)[i, k])
                        if reachable.reshape(shape)[i, k]
                        else None,
                        "power_electrical_w": float(p_el.reshape(shape)[i, k])
                        if reachable.reshape(shape)[i, k]
                        else None,
                        "efficiency_g_per_w": float(eps.reshape(shape)[i, k])
                        if reachable.reshape(shape)[i, k]
                        else None,
                        "feasible": bool(feasible.reshape(shape)[i, k]),
                        "reason": str(reason.reshape(shape)[i, k]),
                    }
                    for k in range(r.size)
                ],
                "ratio_opt": float(r[j]) if ok else None,
                "efficiency_opt_g_per_w": float(e[j]) if ok else None,
                "efficiency_rotor_g_per_w": base,
                "efficiency_ratio_vs_rotor": float(e[j] / base) if ok and base else None,
            }
        )
    return EfficiencySolution(dataset=ds, targets=targets)


# --------------------------------------------------------------------------- gain decomposition


def shared_rotor(
    model: Model, power_w: ArrayLike
) -> tuple[FloatArray, NDArray[np.bool_], FloatArray]:
    """Counterfactual: both motors geared onto the rotor, no flapping (issue: load sharing).

    Each motor runs at the throttle where it draws P_total / 2 (Eq 17 solved per motor); the
    rotor gets the sum of their torques (:func:`hfwr.point.rotation_drive` with two motors,
    under readings.motor_model); the wing is static (f = 0) as at ratio 0.
    Returns (lift [g], feasible, electrical power drawn [W]: P_total under the fits, the two
    DC motors' draw under "dc").
    """
    from hfwr.equilibrium import Drive, solve_equilibrium
    from hfwr.point import G0, rotation_drive

    cfg = model.cfg
    m = cfg.motors
    p = np.atleast_1d(np.asarray(power_w, float))
    check_power(p, m)
    thr = motor_throttle_for_power(p / 2.0, m)
    torque, limit, slope = rotation_drive(cfg, thr, n_motors=2)
    drive = Drive(
        f=np.zeros_like(p),
        mu=np.full_like(p, cfg.cycle.mu_fixed),
        torque_fit_nm=torque,
        power_limit_w=limit,
        omega_prescribed=np.full_like(p, np.nan),
        torque_slope_nm_s=slope,
    )
    eq = solve_equilibrium(model, drive)
    feasible = (thr <= m.throttle_max_pct) & eq.converged
    if cfg.readings.motor_model == "dc":
        from hfwr.physics.motor import motors_from_config, operate

        rot = motors_from_config(cfg.motor)["rotation"]
        in_range = thr <= 100.0  # past it the point is infeasible (flagged below)
        st = operate(
            rot, np.where(in_range, thr, 0.0), omega_rad_s=np.where(in_range, eq.omega, 0.0)
        )
        p_el = np.where(in_range, 2.0 * np.nan_to_num(np.asarray(st.power_electrical_w, float)), p)
    else:
        p_el = p.copy()
    return eq.loads.thrust_n / G0 * 1000.0, feasible, p_el


def decompose_gain(
    cfg: Config,
    lifts: ArrayLike = DEFAULT_LIFTS,
    ratios: ArrayLike = DEFAULT_RATIOS,
    model: Model | None = None,
    eff: EfficiencySolution | None = None,
) -> list[dict[str, Any]]:
    """Split each lift target's efficiency gain eps(ratio_opt) / eps(0) into load sharing and
    flapping aerodynamics.

    At constant lift eps = L / P, so the gain is P_0 / P_opt = (P_0 / P_shared) (P_shared / P_opt)
    with P_shared the power at which the shared-rotor counterfactual (:func:`shared_rotor`)
    makes the same lift: the first factor is what two motors sharing the rotor's load gain
    without any flapping, the second what flapping adds beyond it. Every P is the electrical
    power the motor model says is drawn (readings.motor_model: Eq 17, or the DC model for the
    rotation motor plus Eq 17 for the flap motor).
    """
    model = model or build_model(cfg)
    eff = eff or efficiency(cfg, lifts, ratios, model=model)
    lift_t = np.array([t["lift_g"] for t in eff.targets])
    p_lo = idle_power(cfg.motors) * 1.001
    p_hi = 2.0 * float(_motor_power_max(cfg))

    def resid(p: FloatArray, target: FloatArray) -> FloatArray:
        return np.asarray(shared_rotor(model, p)[0] - target)

    top = resid(np.full(lift_t.shape, p_hi), lift_t)
    ok = top >= 0
    p_shared = np.full(lift_t.shape, np.nan)
    if np.any(ok):
        res = elementwise.find_root(
            resid,
            (np.full(int(ok.sum()), p_lo), np.full(int(ok.sum()), p_hi)),
            args=(lift_t[ok],),
            tolerances=dict(xatol=1e-9, xrtol=1e-12, fatol=1e-6),
        )
        p_shared[ok] = np.where(res.success, res.x, np.nan)
    # every power in the decomposition is the electrical draw of the motor model in use
    p_shared_el = np.full(lift_t.shape, np.nan)
    if np.any(np.isfinite(p_shared)):
        fin = np.isfinite(p_shared)
        p_shared_el[fin] = shared_rotor(model, p_shared[fin])[2]
    out = []
    for i, t in enumerate(eff.targets):
        pts = {pt["ratio"]: pt for pt in t["points"]}
        key = "power_electrical_w"
        p0 = pts.get(0.0, {}).get(key) if pts.get(0.0, {}).get("feasible") else None
        ro = t["ratio_opt"]
        popt = pts[ro][key] if ro is not None else None
        ps = float(p_shared_el[i]) if np.isfinite(p_shared_el[i]) else None
        total = p0 / popt if p0 and popt else None
        share = p0 / ps if p0 and ps else None
        flap = ps / popt if ps and popt else None
        out.append(
            {
                "lift_g": t["lift_g"],
                "ratio_opt": ro,
                "power_rotor_w": p0,
                "power_shared_rotor_w": ps,
                "power_opt_w": popt,
                "gain_total": total,
                "gain_load_sharing": share,
                "gain_flapping": flap,
                "share_of_log_gain_load_sharing": (
                    float(np.log(share) / np.log(total))
                    if share and total and total != 1.0
                    else None
                ),
            }
        )
    return out


def _motor_power_max(cfg: Config) -> float:
    from hfwr.physics.power import motor_power

    return float(motor_power(cfg.motors.throttle_max_pct, cfg.motors))
