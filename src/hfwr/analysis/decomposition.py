"""Where the hybrid gain comes from: each lift target's efficiency gain eps(ratio_opt) /
eps(0) split into load sharing (both motors on the rotor, no flapping) and flapping
aerodynamics."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.analysis.constant_lift import EfficiencySolution, efficiency
from hfwr.analysis.grid import DEFAULT_LIFTS, DEFAULT_RATIOS
from hfwr.config import Config
from hfwr.equilibrium import Drive, WarmStart, WarmStarts, solve_equilibrium
from hfwr.physics.power import check_power, idle_power, motor_power, motor_throttle_for_power
from hfwr.point import G0
from hfwr.readings import Model, build_model
from hfwr.solvers import refine

__all__ = ["decompose_gain", "shared_rotor"]

FloatArray = NDArray[np.float64]

SHARED_MOTORS = 2  # both motors geared onto the rotor


def shared_rotor(
    model: Model, power_w: ArrayLike, guess: WarmStart | None = None
) -> tuple[FloatArray, NDArray[np.bool_], FloatArray]:
    """Counterfactual: both motors geared onto the rotor, no flapping (issue: load sharing).

    Each motor runs at the throttle where it draws P_total / 2 (Eq 17 solved per motor); the
    rotor gets the sum of their torques (``model.rotation_drive`` with two motors); the wing
    is static (f = 0) as at ratio 0.
    Returns (lift [g], feasible, electrical power drawn [W]: P_total under the fits, the two
    DC motors' draw under "dc"). ``guess`` warm-starts the equilibria.
    """
    lift, feasible, p_el, _ = _shared_rotor(model, power_w, guess)
    return lift, feasible, p_el


def _shared_rotor(
    model: Model, power_w: ArrayLike, guess: WarmStart | None
) -> tuple[FloatArray, NDArray[np.bool_], FloatArray, WarmStart]:
    """:func:`shared_rotor`, and the solved equilibria as the next solve's start."""
    cfg = model.cfg
    m = cfg.motors
    p = np.atleast_1d(np.asarray(power_w, float))
    check_power(p, m)
    thr = motor_throttle_for_power(p / 2.0, m)
    torque, limit, slope = model.rotation_drive.drive(thr, n_motors=SHARED_MOTORS)
    drive = Drive(
        f=np.zeros_like(p),
        mu=np.full_like(p, cfg.cycle.mu_fixed),
        torque_fit_nm=torque,
        power_limit_w=limit,
        omega_prescribed=np.full_like(p, np.nan),
        torque_slope_nm_s=slope,
    )
    eq = solve_equilibrium(model, drive, guess)
    feasible = (thr <= m.throttle_max_pct) & eq.converged
    p_el = model.rotation_drive.shared_draw(thr, eq.omega, p, SHARED_MOTORS)
    return eq.loads.thrust_n / G0 * 1000.0, feasible, p_el, eq.warm_start()


def _motor_power_max(cfg: Config) -> float:
    """One motor's Eq 17 power at the largest throttle [W]."""
    return float(motor_power(cfg.motors.throttle_max_pct, cfg.motors))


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
    p_hi = 2.0 * _motor_power_max(cfg)

    warm = WarmStarts(lift_t.size)

    def resid(p: FloatArray, target: FloatArray, at: FloatArray) -> FloatArray:
        # each target's equilibrium starts from its solution at the last trial power
        idx = at.astype(int)
        lift, _, _, start = _shared_rotor(model, p, warm.get(idx))
        warm.put(idx, start)
        return np.asarray(lift - target)

    every = np.arange(lift_t.size)
    top = resid(np.full(lift_t.shape, p_hi), lift_t, every.astype(float))
    ok = top >= 0
    p_shared = np.full(lift_t.shape, np.nan)
    if np.any(ok):
        n_ok = int(ok.sum())
        root = refine(
            resid,
            np.full(n_ok, p_lo),
            np.full(n_ok, p_hi),
            (lift_t[ok], every[ok].astype(float)),
            xatol=1e-9,
            xrtol=1e-12,
            fatol=1e-6,
        )
        p_shared[ok] = np.where(root.converged, root.x, np.nan)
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
