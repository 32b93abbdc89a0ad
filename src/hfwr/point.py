"""Operating points: (P_total, ratio, mu) to throttles, f, Omega, v_i, forces, lift and efficiency.

:func:`evaluate_points` is the batch engine every analysis uses; :func:`operating_point` wraps
it for one point and returns a frozen result with time histories. Energy is checked at every
point: the rotation motor's shaft power (Omega times aerodynamic plus friction torque) and the
flapping power put into the air may not exceed eta times each motor's Eq 17 electrical power.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config
from hfwr.equilibrium import (
    CycleDetail,
    Drive,
    Equilibrium,
    cycle_detail,
    solve_equilibrium,
)
from hfwr.errors import InputError
from hfwr.physics.cycle import cycle_lift_coefficient, upstroke_force_coefficient
from hfwr.physics.kinematics import check_mu
from hfwr.physics.power import (
    PowerSplit,
    check_power,
    check_ratio,
    motor_power,
    rotor_torque,
    split_power,
)
from hfwr.readings import Model, build_model

FloatArray = NDArray[np.float64]
G0 = 9.80665  # standard gravity [m/s^2], for lift in grams-force


@dataclass(frozen=True)
class PointBatch:
    """Every quantity of a batch of operating points, 1-D arrays of one length."""

    split: PowerSplit
    mu: FloatArray
    equilibrium: Equilibrium
    detail: CycleDetail
    power_rot_aero_w: FloatArray
    power_flap_aero_w: FloatArray
    feasible: NDArray[np.bool_]
    reason: NDArray[np.str_]
    power_rot_electrical_w: FloatArray
    power_flap_electrical_w: FloatArray
    rotation_motor: Any = None  # hfwr.physics.motor.MotorState under readings.motor_model = "dc"
    # per-point energy flow of the DC motors (keys in MOTOR_LOSS_KEYS), None without them
    motor_losses: dict[str, FloatArray] | None = None

    @property
    def lift_n(self) -> FloatArray:
        """Cycle-mean vertical force of all wings [N] (time-weighted by the kinematic mu)."""
        return self.equilibrium.loads.thrust_n

    @property
    def lift_g(self) -> FloatArray:
        """Mean lift in grams-force [g]."""
        return self.lift_n / G0 * 1000.0

    @property
    def efficiency_g_per_w(self) -> FloatArray:
        """Eq 26: epsilon = L / P_total [g/W]."""
        return self.lift_g / self.split.power_w

    @property
    def cf_up(self) -> FloatArray:
        """Eq 24 at each point."""
        m = self.detail.means
        return upstroke_force_coefficient(m["c_z_up"], m["c_x_up"])


LOSS_PARTS = ("power_shaft_w", "loss_copper_w", "loss_brush_w", "loss_no_load_w", "loss_gear_w")


def _energy_flow(state: Any, use: NDArray[np.bool_]) -> dict[str, FloatArray]:
    """Shaft power and the losses of a MotorState where ``use`` (0 elsewhere: motor off)."""
    return {
        k: np.where(use, np.nan_to_num(np.asarray(getattr(state, k), float)), 0.0)
        for k in LOSS_PARTS
    }


def _over_cap(
    reason: NDArray[Any], need_w: FloatArray, cap_w: FloatArray, head: str, tail: str
) -> NDArray[Any]:
    """Where no reason is set yet and ``need_w`` exceeds ``cap_w`` (beyond 1e-9 relative plus
    1e-9 W), the reason ``head <need> tail= <cap> W``: an energy check of one motor."""
    tol = 1e-9
    over = need_w > cap_w * (1 + tol) + tol
    text = np.char.add(
        np.char.add(head, np.char.mod("%.3g", need_w)),
        np.char.add(tail + "= ", np.char.mod("%.3g W", cap_w)),
    )
    return np.asarray(np.where((reason == "") & over, text, reason))


def _concat(parts: list[Any]) -> Any:
    """Concatenate dataclasses of 1-D (or (P, ...)) arrays, dicts of arrays, recursively."""
    first = parts[0]
    if first is None:
        return None
    if dataclasses.is_dataclass(first) and not isinstance(first, type):
        return type(first)(
            **{
                f.name: _concat([getattr(p, f.name) for p in parts])
                for f in dataclasses.fields(first)
            }
        )
    if isinstance(first, dict):
        return {k: _concat([p[k] for p in parts]) for k in first}
    return np.concatenate([np.atleast_1d(p) for p in parts], axis=0)


def rotation_drive(
    cfg: Config, throttle_rot: ArrayLike, n_motors: int = 1
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(torque at rest [N m], shaft-power limit [W], torque slope [N m s/rad]) of the rotor drive.

    ``n_motors`` identical motors at the same throttle on one rotor gear add their torques.
    readings.motor_model "fit": Eq 18's torque, capped at eta times Eq 17's power, no slope.
    "dc": the [motor] DC model through its gear, a torque line falling with speed,
    T(Omega) = n (N eta (((D V_s - V_b) / R_t - I0) / Kv) - friction) - n N^2 eta / (Kv^2 R_t) Omega
    (D = hfwr.physics.motor.duty of the throttle, V_b the brush drop),
    with no separate cap (the DC model conserves energy). Motor off (throttle 0): no torque.
    """
    thr = np.atleast_1d(np.asarray(throttle_rot, float))
    if cfg.readings.motor_model == "fit":
        m = cfg.motors
        torque = n_motors * rotor_torque(thr, m)
        return torque, n_motors * m.efficiency * motor_power(thr, m), np.zeros_like(thr)
    from hfwr.physics.motor import motors_from_config, torque_speed_line

    rot = motors_from_config(cfg.motor)["rotation"]
    stall, slope = torque_speed_line(rot, throttle_pct=thr)
    stall = np.where(thr > 0, np.maximum(stall, 0.0), 0.0)
    return n_motors * stall, np.full(thr.shape, np.inf), n_motors * slope


def flap_from_load(cfg: Config) -> bool:
    """Whether the flapping frequency follows from the flap motor's load (readings)."""
    mode = cfg.readings.flap_frequency
    return mode == "load" or (mode == "auto" and cfg.readings.motor_model == "dc")


def flap_drive(cfg: Config, throttle_flap: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(torque at rest [N m], torque slope [N m s/rad]) of the DC flap motor at its crank.

    The crank turns once per flapping cycle (omega_c = 2 pi f); its torque line is
    T(omega_c) = N eta (((D V_s - V_b) / R_t - I0) / Kv) - friction - N^2 eta omega_c / (Kv^2 R_t)
    (hfwr.physics.motor.torque_speed_line). Zero outside the throttle range (0, 100] %.
    """
    from hfwr.physics.motor import motors_from_config, torque_speed_line

    fm = motors_from_config(cfg.motor)["flap"]
    in_range = (throttle_flap > 0.0) & (throttle_flap <= 100.0)
    t0, slope = torque_speed_line(fm, throttle_pct=np.where(in_range, throttle_flap, 0.0))
    return np.where(in_range, t0, 0.0), np.where(in_range, slope, 0.0)


def evaluate_points(
    model: Model,
    power_w: ArrayLike,
    ratio: ArrayLike,
    mu: ArrayLike,
    omega: ArrayLike | None = None,
    guess: tuple[FloatArray, ...] | None = None,
) -> PointBatch:
    """Solve each (P_total [W], ratio, mu) point; ``omega`` [rad/s] prescribes Omega (NaN: solve);
    ``guess`` = (Omega, v_i) or (Omega, v_i, f) warm-starts the equilibrium solver.

    Raises InputError for a power at or below the idle draw, a ratio outside [0, 1] or mu
    outside (0, 1). Infeasible points (throttle past its range, no equilibrium, energy above
    the motor's supply) are returned with ``feasible`` False and a reason, never dropped.
    """
    cfg = model.cfg
    p, r, m = (
        np.atleast_1d(np.asarray(a, float)).ravel() for a in np.broadcast_arrays(power_w, ratio, mu)
    )
    check_power(p, cfg.motors)
    check_ratio(r)
    check_mu(m)
    if omega is None:
        om = np.full(p.shape, np.nan)
    else:
        om = np.broadcast_to(np.asarray(omega, float), p.shape).astype(float).ravel()
        bad = np.isfinite(om) & (om < 0)
        if np.any(bad):
            raise InputError(
                f"omega = {om[bad][0]:g} rad/s: a prescribed rotation speed must be >= 0"
            )
    chunk = cfg.numerics.chunk_points
    if p.size > chunk:
        # cache-sized batches are faster than one large batch (numpy temporaries stay in L2)
        parts = [
            evaluate_points(
                model,
                p[s : s + chunk],
                r[s : s + chunk],
                m[s : s + chunk],
                om[s : s + chunk],
                None if guess is None else tuple(g[s : s + chunk] for g in guess),
            )
            for s in range(0, p.size, chunk)
        ]
        return _concat(parts)
    split = split_power(p, r, cfg.motors)
    eta = cfg.motors.efficiency
    dc = cfg.readings.motor_model == "dc"
    torque, limit, slope = rotation_drive(cfg, split.throttle_rot)
    drive = Drive(
        f=split.frequency_hz,
        mu=m,
        torque_fit_nm=torque,
        power_limit_w=limit,
        omega_prescribed=om,
        torque_slope_nm_s=slope,
    )
    p_flap_el = split.power_flap_w
    flap_why = np.full(p.shape, "", dtype=object)
    load_f = flap_from_load(cfg)
    if load_f:
        t0, t_slope = flap_drive(cfg, split.throttle_flap)
        crawl = (split.throttle_flap > 0.0) & (split.throttle_flap <= 100.0) & ~(t0 > 0.0)
        flap_why[crawl] = "flap motor cannot overcome its crank friction at this throttle"
        # Eq 18's f is only the starting value where the load sets f; a stalled crank stands
        f_start = np.where(crawl, 0.0, split.frequency_hz)
        drive = dataclasses.replace(
            drive, f=f_start, flap_torque_nm=np.maximum(t0, 0.0), flap_slope_nm_s=t_slope
        )
    eq = solve_equilibrium(model, drive, guess=guess)
    losses: dict[str, FloatArray] = {}
    if load_f:
        from hfwr.physics.motor import motors_from_config, operate

        split = dataclasses.replace(split, frequency_hz=eq.f)
        fm = motors_from_config(cfg.motor)["flap"]
        in_range = (split.throttle_flap > 0.0) & (split.throttle_flap <= 100.0)
        thr_f = np.where(in_range, split.throttle_flap, 0.0)
        state = operate(fm, thr_f, omega_rad_s=2.0 * np.pi * eq.f)
        p_el = np.where(in_range, np.nan_to_num(np.asarray(state.power_electrical_w, float)), 0.0)
        p_flap_el = np.where(split.throttle_flap > 100.0, split.power_flap_w, p_el)
        on_f = in_range & (eq.f > 0)
        losses.update({f"flap_motor_{k}": v for k, v in _energy_flow(state, on_f).items()})
    rot_state = None
    p_rot_el = split.power_rot_w
    if dc:
        from hfwr.physics.motor import motors_from_config, operate

        rot = motors_from_config(cfg.motor)["rotation"]
        # the DC state only inside the throttle range: a point past it is already infeasible
        # (split.reason) and keeps its Eq 17 power
        in_range = (split.throttle_rot >= 0.0) & (split.throttle_rot <= 100.0)
        on = in_range & (split.throttle_rot > 0)
        # overrun: flapping drives the rotor faster than the motor's torque line reaches zero
        # (or the motor cannot beat its own drag). No regeneration: the drive freewheels
        # (assumption: a one-way clutch), the motor free-runs behind it at its own no-load
        # point and draws that power; it gives the rotor no torque.
        overrun = on & (torque - slope * eq.omega <= 0.0)
        thr_dc = np.where(in_range, split.throttle_rot, 0.0)
        om_dc = np.where(in_range & ~overrun, eq.omega, 0.0)
        rot_state = operate(rot, thr_dc, omega_rad_s=om_dc)
        p_on = np.nan_to_num(np.asarray(rot_state.power_electrical_w, float))
        flow = _energy_flow(rot_state, on)
        if np.any(overrun):
            # the free-running state (zero load torque), needed at the overrun points only
            thr_free = thr_dc[overrun]
            free = operate(rot, thr_free, load_torque_nm=np.zeros_like(thr_free))
            p_on[overrun] = np.nan_to_num(np.asarray(free.power_electrical_w, float))
            for k in LOSS_PARTS:
                flow[k][overrun] = np.nan_to_num(np.asarray(getattr(free, k), float))
        losses.update({f"rot_motor_{k}": v for k, v in flow.items()})
        p_rot_el = np.where(in_range, np.where(on, p_on, 0.0), split.power_rot_w)
        closure = np.where(overrun & (eq.closure != "prescribed"), "overrun", eq.closure)
        eq = dataclasses.replace(eq, closure=closure.astype(str))
    detail = cycle_detail(model, split.frequency_hz, m, eq.omega, eq.v_i)
    p_rot_aero = eq.omega * (eq.loads.torque_nm + cfg.motors.friction_torque_nm)
    p_flap_aero = eq.loads.flap_power_w
    rot_cap = p_rot_el if dc else eta * split.power_rot_w
    flap_cap = p_flap_el if load_f else eta * split.power_flap_w
    # the flap drive must deliver the aerodynamic and (readings.flap_inertia) inertial load
    p_flap_drive = eq.loads.flap_drive_w
    reason = split.reason.astype(object)
    reason = np.where(reason == "", eq.reason, reason)
    reason = np.where(reason == "", flap_why, reason)
    reason = _over_cap(
        reason,
        p_rot_aero,
        rot_cap,
        "rotor needs ",
        " W of shaft power, more than the rotation motor gives, "
        + ("its DC draw " if dc else "eta*P_rot "),
    )
    reason = _over_cap(
        reason,
        p_flap_drive,
        flap_cap,
        "flapping needs ",
        " W, more than the flap motor gives, " + ("its DC draw " if load_f else "eta*P_flap "),
    )
    reason = reason.astype(str)
    return PointBatch(
        split=split,
        mu=m,
        equilibrium=eq,
        detail=detail,
        power_rot_aero_w=p_rot_aero,
        power_flap_aero_w=p_flap_aero,
        feasible=reason == "",
        reason=reason,
        power_rot_electrical_w=np.asarray(p_rot_el, float),
        power_flap_electrical_w=np.asarray(p_flap_el, float),
        rotation_motor=rot_state,
        motor_losses=losses or None,
    )


@dataclass(frozen=True)
class OperatingPoint:
    """One operating point, every value traced to an equation (see docs/model.md).

    Units: power [W], frequency [Hz], omega [rad/s], velocities [m/s], forces [N], lift_g [g],
    torque [N m], angles [rad], time [s]; histories over one cycle at phases ``s`` (t = s / f).
    """

    power_w: float
    ratio: float
    mu: float
    throttle_input: float
    throttle_flap: float
    throttle_rot: float
    frequency_hz: float
    omega_rad_s: float
    induced_velocity_m_s: float
    cz_mean: float
    cx_mean: float
    cz_up: float
    cz_down: float
    cx_up: float
    cx_down: float
    cf_up: float
    lift_n: float
    lift_g: float
    torque_nm: float
    motor_torque_nm: float
    mechanical_power_w: float
    power_flap_w: float
    power_rot_w: float
    power_rot_aero_w: float
    power_flap_aero_w: float
    power_flap_drive_w: float
    power_rot_electrical_w: float
    power_flap_electrical_w: float
    efficiency_g_per_w: float
    closure: str
    feasible: bool
    reason: str
    converged: bool
    iterations: int
    residual_nm: float
    s: FloatArray
    beta: FloatArray
    beta_dot: FloatArray
    phi: FloatArray
    beta_star: FloatArray
    alpha: FloatArray
    c_z: FloatArray
    c_x: FloatArray

    def summary(self) -> dict[str, object]:
        """The scalar results as a JSON-ready dict (issue contract keys first)."""
        keys = [
            "power_w",
            "ratio",
            "mu",
            "frequency_hz",
            "omega_rad_s",
            "induced_velocity_m_s",
            "cz_mean",
            "cx_mean",
            "cz_up",
            "cz_down",
            "cx_up",
            "cx_down",
            "lift_n",
            "lift_g",
            "torque_nm",
            "mechanical_power_w",
            "efficiency_g_per_w",
            "closure",
            "feasible",
            "reason",
            "converged",
            "throttle_input",
            "throttle_flap",
            "throttle_rot",
            "cf_up",
            "motor_torque_nm",
            "power_flap_w",
            "power_rot_w",
            "power_rot_aero_w",
            "power_flap_aero_w",
            "power_flap_drive_w",
            "power_rot_electrical_w",
            "power_flap_electrical_w",
            "iterations",
            "residual_nm",
        ]
        return {k: getattr(self, k) for k in keys}


def operating_point(
    cfg: Config,
    power_w: float,
    ratio: float,
    mu: float | None = None,
    omega: float | None = None,
    model: Model | None = None,
) -> OperatingPoint:
    """Solve one operating point (Eqs 1-24). ``mu`` defaults to ``cycle.mu_fixed``.

    The cycle coefficients use the point's own kinematic mu as Eq 23's weight; Eq 25's mu needs
    a whole ratio sweep (:func:`hfwr.analysis.sweeps.sweep`).
    """
    model = model or build_model(cfg)
    m = cfg.cycle.mu_fixed if mu is None else mu
    b = evaluate_points(model, power_w, ratio, m, omega=np.nan if omega is None else omega)
    d, eq, sp = b.detail, b.equilibrium, b.split
    means = d.means
    cz = cycle_lift_coefficient(means["c_z_up"], means["c_z_down"], b.mu)
    cx = cycle_lift_coefficient(means["c_x_up"], means["c_x_down"], b.mu)
    return OperatingPoint(
        power_w=float(sp.power_w[0]),
        ratio=float(sp.ratio[0]),
        mu=float(b.mu[0]),
        throttle_input=float(sp.throttle_input[0]),
        throttle_flap=float(sp.throttle_flap[0]),
        throttle_rot=float(sp.throttle_rot[0]),
        frequency_hz=float(sp.frequency_hz[0]),
        omega_rad_s=float(eq.omega[0]),
        induced_velocity_m_s=float(eq.v_i[0]),
        cz_mean=float(cz[0]),
        cx_mean=float(cx[0]),
        cz_up=float(means["c_z_up"][0]),
        cz_down=float(means["c_z_down"][0]),
        cx_up=float(means["c_x_up"][0]),
        cx_down=float(means["c_x_down"][0]),
        cf_up=float(b.cf_up[0]),
        lift_n=float(b.lift_n[0]),
        lift_g=float(b.lift_g[0]),
        torque_nm=float(eq.loads.torque_nm[0]),
        motor_torque_nm=float(eq.motor_torque_nm[0]),
        mechanical_power_w=float(b.power_rot_aero_w[0] + b.power_flap_aero_w[0]),
        power_flap_w=float(sp.power_flap_w[0]),
        power_rot_w=float(sp.power_rot_w[0]),
        power_rot_aero_w=float(b.power_rot_aero_w[0]),
        power_flap_aero_w=float(b.power_flap_aero_w[0]),
        power_flap_drive_w=float(eq.loads.flap_drive_w[0]),
        power_rot_electrical_w=float(b.power_rot_electrical_w[0]),
        power_flap_electrical_w=float(b.power_flap_electrical_w[0]),
        efficiency_g_per_w=float(b.efficiency_g_per_w[0]),
        closure=str(eq.closure[0]),
        feasible=bool(b.feasible[0]),
        reason=str(b.reason[0]),
        converged=bool(eq.converged[0]),
        iterations=int(eq.iterations[0]),
        residual_nm=float(eq.residual_nm[0]),
        s=d.s[0],
        beta=d.beta[0],
        beta_dot=d.beta_dot[0],
        phi=d.phi[0],
        beta_star=d.beta_star[0],
        alpha=d.alpha[0],
        c_z=d.c_z[0],
        c_x=d.c_x[0],
    )
