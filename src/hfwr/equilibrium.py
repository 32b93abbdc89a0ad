"""Rotor equilibrium: cycle-mean loads, induced velocity and rotation speed, for many points.

Every function works on 1-D batches of operating points (one entry per point) and advances
all points together; no Python loop runs over points, elements or time samples. The root
finders are scipy's vectorised bracketing solvers (Chandrupatla), with per-point convergence.

Closures (docs/model.md, "Rotation speed" and "Induced velocity"):

- induced velocity: uniform momentum theory, T = 2 rho A v_i |v_i| with T the cycle-mean
  vertical force of all wings, solved together with the thrust it produces; or none.
- rotation speed: the rotation motor delivers the Eq 18 torque M unless M Omega would exceed
  eta P_rot (Eq 17); then it delivers eta P_rot / Omega ("power" closure). Omega is where this
  equals the cycle-mean aerodynamic torque plus friction. At Thr_rot = 0 the motor is off and
  the rotor turns passively: the aerodynamic torque alone must vanish ("passive").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import elementwise

from hfwr.physics.aero.kernel import HISTORY_FIELDS, span_sums
from hfwr.physics.kinematics import WingMotion, cycle_motion, stroke_phases
from hfwr.readings import Model

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


# Work counter for benchmarks: cycle evaluations of one point, and of one (element, time)
# sample. Read and reset by benchmarks/run.py; never used by the model itself.
WORK: dict[str, int] = {"point_evaluations": 0, "sample_evaluations": 0}


@dataclass(frozen=True)
class CycleLoads:
    """Cycle-mean loads of all wings for a batch of points (shape ``(P,)`` each).

    thrust_n: mean vertical force on the hub [N]; torque_nm: mean aerodynamic torque about the
    rotation axis [N m] (positive resists the rotation); flap_power_w: mean power the flapping
    motion puts into the air [W]. The rotor's aerodynamic power is torque * Omega [W].
    flap_drive_w: mean power the flap drive must deliver [W]: under readings.flap_inertia
    "dissipated" the mean of the positive part of the aerodynamic plus inertial power (wing
    acceleration and centrifugal moment about the flap hinge), under "recovered" the signed
    aerodynamic mean (the inertial part averages to zero over a cycle).
    """

    thrust_n: FloatArray
    torque_nm: FloatArray
    flap_power_w: FloatArray
    flap_drive_w: FloatArray


@dataclass(frozen=True)
class CycleDetail:
    """Time histories and stroke means for a batch of points.

    Histories have shape ``(P, 2n)`` (n samples per stroke, phases ``s``). ``beta_star`` and
    ``alpha`` are taken at the reference element nearest 75 % span; the wing coefficients
    ``c_z``, ``c_x``, ``c_l``, ``c_d`` average the elements (readings.span_weighting);
    ``thrust_t`` and ``torque_t`` sum all elements and wings. Stroke means (``*_up``,
    ``*_down``) are plain means over each stroke's samples, as Eq 23 writes them.
    """

    s: FloatArray
    weight: FloatArray
    beta: FloatArray
    beta_dot: FloatArray
    phi: FloatArray
    beta_star: FloatArray
    alpha: FloatArray
    c_z: FloatArray
    c_x: FloatArray
    c_l: FloatArray
    c_d: FloatArray
    thrust_t: FloatArray
    torque_t: FloatArray
    loads: CycleLoads
    means: dict[str, FloatArray]


def _evaluate(
    model: Model,
    f: FloatArray,
    mu: FloatArray,
    omega: FloatArray,
    v_i: FloatArray,
    detail: bool = False,
) -> tuple[CycleLoads, dict[str, Any]]:
    """Blade-element loads over one cycle for each point (Eqs 1-16); the single code path.

    Kinematics (Eqs 3-12) and Eqs 1-2, 13-16 with the polar and the span sums are compiled
    (:func:`hfwr.physics.kinematics.cycle_motion`, :func:`hfwr.physics.aero.kernel.span_sums`);
    the time means
    and the flap drive's inertial load are numpy over (P, 2n).
    """
    cfg, blade = model.cfg, model.blade
    n = model.n_samples
    WORK["point_evaluations"] += f.size
    WORK["sample_evaluations"] += f.size * blade.r.size * 2 * n
    s, w = stroke_phases(mu, n)  # (P, 2n)
    motion = cycle_motion(cfg, f, mu, s)
    thrust_t, torque_t, flap_power_t, hist = _span_sums(model, omega, v_i, motion, detail)
    nw = blade.n_wings
    flap_power_w = np.sum(w * flap_power_t, axis=-1)
    if cfg.readings.flap_inertia == "dissipated":
        # hinge moment the drive supplies to move the wing's mass: I_b beta'' plus the
        # centrifugal moment Omega^2 sin(beta) (e S_b + I_b cos(beta)) (docs/model.md)
        i_b, s_b = blade.flap_inertia_kg_m2, blade.flap_first_moment_kg_m
        b = motion.beta
        m_in = i_b * motion.beta_ddot + np.square(omega)[:, None] * np.sin(b) * (
            blade.hinge_offset * s_b + i_b * np.cos(b)
        )
        drive_t = flap_power_t + nw * m_in * motion.beta_dot
        flap_drive_w = np.sum(w * np.maximum(drive_t, 0.0), axis=-1)
    else:
        flap_drive_w = flap_power_w
    loads = CycleLoads(
        thrust_n=np.sum(w * thrust_t, axis=-1),
        torque_nm=np.sum(w * torque_t, axis=-1),
        flap_power_w=flap_power_w,
        flap_drive_w=flap_drive_w,
    )
    if not detail:
        return loads, {}
    extra: dict[str, Any] = dict(zip(HISTORY_FIELDS, hist, strict=True))
    extra.update(
        s=s,
        w=w,
        motion=motion,
        thrust_t=thrust_t,
        torque_t=torque_t,
        chord=blade.chord[None, :, None],
        dr=blade.dr[None, :, None],
    )
    return loads, extra


def _span_sums(
    model: Model, omega: FloatArray, v_i: FloatArray, motion: WingMotion, detail: bool
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Thrust [N], torque [N m] and flap power [W] of all wings per time sample, (P, 2n) each,
    from the fused kernel; with ``detail`` also its per-element histories
    (HISTORY_FIELDS x P x n_elements x 2n), else a placeholder."""
    blade, env = model.blade, model.cfg.environment
    shape = (len(HISTORY_FIELDS), *motion.beta.shape[:1], blade.r.size, motion.beta.shape[1])
    hist = np.empty(shape if detail else (1, 1, 1, 1))
    sums = span_sums(
        blade.r,
        blade.chord,
        blade.dr,
        float(blade.hinge_offset),
        float(blade.n_wings),
        float(env.air_density_kg_m3),
        np.asarray(env.hub_inflow_m_s, dtype=np.float64),
        float(np.radians(env.azimuth_deg)),
        np.ascontiguousarray(omega, dtype=np.float64),
        np.ascontiguousarray(v_i, dtype=np.float64),
        np.ascontiguousarray(motion.beta, dtype=np.float64),
        np.ascontiguousarray(motion.beta_dot, dtype=np.float64),
        np.ascontiguousarray(motion.phi, dtype=np.float64),
        *model.polar.kernel_args(),
        detail,
        hist,
    )
    return sums[0], sums[1], sums[2], hist


def cycle_loads(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray
) -> CycleLoads:
    """Cycle-mean loads for each point at given f [Hz], mu, Omega [rad/s], v_i [m/s]."""
    return _evaluate(model, _f64(f), _f64(mu), _f64(omega), _f64(v_i))[0]


def cycle_detail(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray
) -> CycleDetail:
    """Loads plus histories and stroke-mean coefficients for each point (Eqs 13-16, 23)."""
    f, mu, omega, v_i = map(_f64, (f, mu, omega, v_i))
    loads, x = _evaluate(model, f, mu, omega, v_i, detail=True)
    n = model.n_samples
    q = np.square(x["w_x"]) + np.square(x["w_z"])
    if model.cfg.readings.span_weighting == "dynamic_pressure":
        wt = q * x["chord"] * x["dr"]
    else:
        wt = np.broadcast_to(x["chord"] * x["dr"], q.shape)
    tot = np.sum(wt, axis=1, keepdims=True)
    flat = np.broadcast_to(x["dr"] / np.sum(x["dr"]), q.shape)
    wt = np.where(tot > 0, wt / np.where(tot > 0, tot, 1.0), flat)

    def span(a: FloatArray) -> FloatArray:
        return np.asarray(np.sum(wt * a, axis=1))

    c = {name: span(x[name]) for name in ("c_z", "c_x", "c_l", "c_d")}
    ref = int(np.argmin(np.abs(model.blade.r - 0.75 * model.blade.span)))
    means: dict[str, FloatArray] = {}
    for name, arr in c.items():
        means[f"{name}_up"] = np.mean(arr[:, :n], axis=-1)
        means[f"{name}_down"] = np.mean(arr[:, n:], axis=-1)
    alpha_ref = x["alpha"][:, ref, :]
    # time-integral of the reference element's alpha* over the upstroke, in cycle-phase units
    means["alpha_up_integral"] = np.sum(x["w"][:, :n] * alpha_ref[:, :n], axis=-1)
    means["alpha_up_mean"] = np.mean(alpha_ref[:, :n], axis=-1)
    means["alpha_down_mean"] = np.mean(alpha_ref[:, n:], axis=-1)
    motion = x["motion"]
    return CycleDetail(
        s=x["s"],
        weight=x["w"],
        beta=motion.beta,
        beta_dot=motion.beta_dot,
        phi=motion.phi,
        beta_star=x["b_star"][:, ref, :],
        alpha=alpha_ref,
        thrust_t=x["thrust_t"],
        torque_t=x["torque_t"],
        loads=loads,
        means=means,
        **c,
    )


def _f64(a: Any) -> FloatArray:
    return np.atleast_1d(np.asarray(a, dtype=float))


# --------------------------------------------------------------------------- induced velocity


@dataclass(frozen=True)
class InflowSolution:
    """Induced velocity per point and the solver's diagnostics."""

    v_i: FloatArray
    converged: BoolArray
    iterations: NDArray[np.int_]


def solve_inflow(model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray) -> InflowSolution:
    """Uniform momentum inflow: v_i with 2 rho A v_i |v_i| = T(v_i) for each point.

    T is the cycle-mean vertical force the wings produce at that inflow; negative thrust gives
    an upward (negative) v_i. With readings.inflow = "none", v_i = 0.
    """
    f, mu, omega = map(_f64, (f, mu, omega))
    zero = np.zeros_like(omega)
    if model.cfg.readings.inflow == "none":
        return InflowSolution(zero, np.ones(omega.shape, bool), np.zeros(omega.shape, int))
    k_mom = 2.0 * model.cfg.environment.air_density_kg_m3 * model.blade.disc_area

    def residual(v: FloatArray, f_: FloatArray, mu_: FloatArray, om: FloatArray) -> FloatArray:
        t = _evaluate(model, f_, mu_, om, v)[0].thrust_n
        return np.asarray(t - k_mom * v * np.abs(v))

    t0 = _evaluate(model, f, mu, omega, zero)[0].thrust_n
    v_est = np.sign(t0) * np.sqrt(np.abs(t0) / k_mom)
    v = zero.copy()
    conv = np.ones(omega.shape, bool)
    nit = np.zeros(omega.shape, int)
    act = np.abs(t0) > 0.0
    if np.any(act):
        lo = np.where(v_est[act] > 0, 0.0, 1.2 * v_est[act])
        hi = np.where(v_est[act] > 0, 1.2 * v_est[act], 0.0)
        args = (f[act], mu[act], omega[act])
        br = elementwise.bracket_root(residual, lo, hi, args=args, maxiter=60)
        xtol = model.cfg.numerics.inflow_xtol_m_s
        res = elementwise.find_root(
            residual,
            br.bracket,
            args=args,
            tolerances=dict(xatol=xtol, xrtol=4 * np.finfo(float).eps),
            maxiter=100,
        )
        v[act] = res.x
        conv[act] = br.success & res.success
        nit[act] = res.nit
    return InflowSolution(v, conv, nit)


# --------------------------------------------------------------------------- rotation speed


@dataclass(frozen=True)
class Drive:
    """What the motors give each point: f [Hz], mu, torque at rest [N m] (0: motor off), the
    rotation motor's shaft-power limit [W], a prescribed Omega (NaN: solve), and the fall of
    the torque with speed [N m s/rad] (0 for the Eq 18 fit; the DC model's N^2 eta / (Kv^2 R)).
    The motor's torque at speed Omega is torque_fit - torque_slope * Omega.

    Where ``flap_torque_nm`` > 0 the flapping frequency is an unknown: the flap motor's torque
    at the crank, flap_torque - flap_slope * 2 pi f (the DC line; the crank turns once per
    cycle), meets the cycle-mean load torque P_drive / (2 pi f); ``f`` is then only a
    starting value. Elsewhere f is given."""

    f: FloatArray
    mu: FloatArray
    torque_fit_nm: FloatArray
    power_limit_w: FloatArray
    omega_prescribed: FloatArray
    torque_slope_nm_s: FloatArray = None  # type: ignore[assignment]
    flap_torque_nm: FloatArray = None  # type: ignore[assignment]
    flap_slope_nm_s: FloatArray = None  # type: ignore[assignment]

    def __post_init__(self) -> None:
        for name in ("torque_slope_nm_s", "flap_torque_nm", "flap_slope_nm_s"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros_like(self.f))

    @property
    def flap_from_load(self) -> BoolArray:
        """Points whose flapping frequency follows from the flap motor's load."""
        return np.asarray(self.flap_torque_nm > 0.0)

    @property
    def flap_max_hz(self) -> FloatArray:
        """The crank's no-load frequency T0 / (2 pi slope) [Hz] (0 where f is given)."""
        load = self.flap_from_load
        return np.asarray(
            np.where(
                load,
                self.flap_torque_nm / (2.0 * np.pi * np.where(load, self.flap_slope_nm_s, 1.0)),
                0.0,
            )
        )


@dataclass(frozen=True)
class Equilibrium:
    """Omega [rad/s], v_i [m/s], loads, the closure that governed, and solver diagnostics."""

    omega: FloatArray
    v_i: FloatArray
    loads: CycleLoads
    motor_torque_nm: FloatArray
    closure: NDArray[np.str_]
    converged: BoolArray
    iterations: NDArray[np.int_]
    residual_nm: FloatArray
    reason: NDArray[np.str_]
    f: FloatArray = None  # type: ignore[assignment]  # flapping frequency solved with it [Hz]


def available_torque(drive: Drive, omega: FloatArray, friction: float) -> FloatArray:
    """Net driving torque [N m]: min(M - slope Omega, P_limit / Omega) less bearing friction.

    Eq 18 fit: slope 0, P_limit = eta P_rot (the energy cap). DC model: the linear torque-speed
    line of the motor through its gear, P_limit = inf (the model conserves energy itself); the
    torque never goes negative (no regeneration) and is 0 with the motor off.
    """
    om = np.asarray(omega, float)
    cap = np.divide(drive.power_limit_w, om, out=np.full_like(om, np.inf), where=om > 0)
    line = np.where(
        drive.torque_fit_nm > 0,
        np.maximum(drive.torque_fit_nm - drive.torque_slope_nm_s * om, 0.0),
        0.0,
    )
    return np.minimum(line, cap) - friction


def _flap_residual(d: Drive, f: FloatArray, flap_drive_w: FloatArray) -> FloatArray:
    """Flap motor torque at the crank minus the mean load torque [N m], where f follows from
    the load (0 elsewhere): T0 - slope 2 pi f - P_drive / (2 pi f)."""
    load = d.flap_from_load
    w = 2.0 * np.pi * np.where(load, f, 1.0)
    return np.asarray(
        np.where(load, d.flap_torque_nm - d.flap_slope_nm_s * w - flap_drive_w / w, 0.0)
    )


def _newton_equilibrium(
    model: Model,
    drive: Drive,
    omega0: FloatArray,
    v0: FloatArray,
    f0: FloatArray | None = None,
    maxiter: int = 30,
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray, NDArray[np.int_]]:
    """Warm-started Newton on (Omega, v_i, f): torque balance, momentum inflow and, where the
    flapping frequency follows from the flap motor's load (drive.flap_torque_nm > 0), the
    crank's torque balance, all together. Elsewhere f stays drive.f (its row is inert).

    The Jacobian is taken by forward differences at the first iterate (one batch of
    evaluations) and then carried by Broyden's rank-one update (one evaluation per
    iteration); it is refreshed by differences where a step stopped reducing the residual.
    Steps are limited to 30 %, Omega kept in [0, omega_max] and f inside the crank's speed
    range. Returns (omega, v_i, f, converged, iterations); points that fail go back to the
    bracketing solvers.
    """
    cfg = model.cfg
    friction = cfg.motors.friction_torque_nm
    k_mom = 2.0 * cfg.environment.air_density_kg_m3 * model.blade.disc_area
    use_inflow = cfg.readings.inflow == "momentum"
    om_max = cfg.numerics.omega_max_rad_s
    xtol = np.array(
        [cfg.numerics.omega_xtol_rad_s, cfg.numerics.inflow_xtol_m_s, cfg.numerics.flap_xtol_hz]
    )[:, None]
    n = omega0.size
    load = drive.flap_from_load
    f_hi = np.where(load, drive.flap_max_hz * (1.0 - 1e-9), np.inf)
    f_lo = np.where(load, drive.flap_max_hz * 1e-4, 0.0)
    x = np.stack(
        [
            omega0.astype(float),
            (v0 if use_inflow else np.zeros_like(v0)).astype(float),
            np.clip(drive.f if f0 is None else np.where(load, f0, drive.f), f_lo, f_hi),
        ]
    )
    conv = np.zeros(n, bool)
    nit = np.zeros(n, int)
    act = np.ones(n, bool)
    jac = np.zeros((3, 3, n))  # per-point Jacobian d r_i / d x_j (Broyden state)
    fresh = np.ones(n, bool)  # take a finite-difference Jacobian at this iterate
    last_dx = np.zeros((3, n))
    last_r = np.zeros((3, n))
    eye = np.eye(3)[:, :, None]
    for _ in range(maxiter):
        if not np.any(act):
            break
        a = np.flatnonzero(act)
        d = _sub(drive, a)
        xa = x[:, a]
        o, vv, ff = xa
        ld = load[a]
        fd = fresh[a]
        h = np.stack(
            [
                1e-6 * np.maximum(o, 1.0),
                1e-6 * np.maximum(np.abs(vv), 0.1),
                1e-7 * np.maximum(ff, 1.0),
            ]
        )
        # one evaluation per point, more where a fresh Jacobian is needed: one batch.
        # Perturbed columns: Omega always, v_i with momentum inflow, f where it is unknown.
        cols = [
            np.flatnonzero(fd),
            np.flatnonzero(fd) if use_inflow else np.zeros(0, int),
            np.flatnonzero(fd & ld),
        ]
        pts = [np.arange(a.size), *cols]
        xs = [xa]
        for j, idx in enumerate(cols):
            xp = xa[:, idx].copy()
            xp[j] += h[j, idx]
            xs.append(xp)
        xx = np.concatenate(xs, axis=1)
        sel = np.concatenate(pts)
        loads = _evaluate(model, xx[2], d.mu[sel], xx[0], xx[1])[0]
        dd = _sub(d, sel)
        r_all = np.stack(
            [
                available_torque(dd, xx[0], friction) - loads.torque_nm,
                loads.thrust_n - k_mom * xx[1] * np.abs(xx[1])
                if use_inflow
                else np.zeros(sel.size),
                _flap_residual(dd, xx[2], loads.flap_drive_w),
            ]
        )
        na = a.size
        r = r_all[:, :na]
        j_a = jac[:, :, a]
        # Broyden's rank-one update where the Jacobian is carried over
        b_idx = np.flatnonzero(~fd)
        if b_idx.size:
            dx = last_dx[:, a[b_idx]]
            dr = r[:, b_idx] - last_r[:, a[b_idx]]
            jb = j_a[:, :, b_idx]
            pred = np.einsum("ijn,jn->in", jb, dx)
            denom = np.maximum(np.sum(dx * dx, axis=0), 1e-300)
            j_a[:, :, b_idx] = jb + np.einsum("in,jn->ijn", dr - pred, dx) / denom
        if cols[0].size:
            fi = cols[0]
            j_a[:, :, fi] = eye  # inert unknowns keep an identity row and column
            off = na
            for j, idx in enumerate(cols):
                if idx.size:
                    j_a[:, j, idx] = (r_all[:, off : off + idx.size] - r[:, idx]) / h[j, idx]
                off += idx.size
        jm = np.moveaxis(j_a, -1, 0)
        det = np.linalg.det(jm)
        ok = np.isfinite(det) & (det != 0.0)
        step = np.zeros((3, na))
        if np.any(ok):
            step[:, ok] = -np.linalg.solve(jm[ok], r[:, ok].T[:, :, None])[:, :, 0].T
        # inert unknowns (identity rows, zero residuals) stay exactly where they are
        step[1] = step[1] if use_inflow else 0.0
        step[2] = np.where(ld, step[2], 0.0)
        lim = np.stack([0.3 * o + 1.0, 0.3 * np.abs(vv) + 0.1, 0.3 * ff + 0.5])
        scale = np.min(np.minimum(1.0, lim / np.maximum(np.abs(step), 1e-300)), axis=0)
        x_new = xa + scale * step
        x_new[0] = np.clip(x_new[0], 0.0, om_max)
        x_new[2] = np.clip(x_new[2], f_lo[a], f_hi[a])
        nit[a] += 1
        done = ok & (scale == 1.0) & np.all(np.abs(step) <= xtol, axis=0) & (x_new[0] > 0.0)
        # a carried Jacobian that stopped reducing the residual, or a singular one, is
        # refreshed by finite differences at the next iterate; a fresh singular one fails
        t_motor = np.abs(d.flap_torque_nm) + 1e-12
        norm = np.stack(
            [
                np.maximum(
                    np.abs(r_all[0, :na] + loads.torque_nm[:na]) + np.abs(loads.torque_nm[:na]),
                    1e-12,
                ),
                np.maximum(np.abs(loads.thrust_n[:na]), 1e-12),
                t_motor,
            ]
        )
        r_norm = np.sqrt(np.sum(np.square(r / norm), axis=0))
        prev_norm = np.sqrt(np.sum(np.square(last_r[:, a] / norm), axis=0))
        worse = ~fd & (r_norm > prev_norm)
        failed = (~ok & fd) | ((x_new[0] == 0.0) & (o == 0.0))
        jac[:, :, a] = j_a
        fresh[a] = worse | ~ok
        last_dx[:, a] = x_new - xa
        last_r[:, a] = r
        x[:, a] = x_new
        conv[a[done]] = True
        act[a[done | failed]] = False
    return x[0], x[1], x[2], conv, nit


def _no_earlier_crossing(
    model: Model, drive: Drive, omega: FloatArray, v_i: FloatArray, friction: float
) -> BoolArray:
    """True where h = M_avail - Q stays positive at 1/4, 1/2 and 3/4 of a Newton root.

    A cheap screen for the spin-up rule (v_i scaled with Omega, not re-solved): points that
    fail it go to the bracketing path, which scans for the first crossing exactly.
    """
    fr = np.array([0.25, 0.5, 0.75])
    n = omega.size
    om = (omega[:, None] * fr[None, :]).ravel()
    v = (v_i[:, None] * fr[None, :]).ravel()
    rep = Drive(*(np.repeat(getattr(drive, k), fr.size) for k in drive.__dataclass_fields__))
    q = _evaluate(model, rep.f, rep.mu, om, v)[0].torque_nm
    h = (available_torque(rep, om, friction) - q).reshape(n, fr.size)
    return np.asarray(np.all(h > 0.0, axis=1))


def initial_guess(model: Model, drive: Drive) -> tuple[FloatArray, FloatArray]:
    """A cold-start (Omega, v_i) for Newton from one evaluation at a reference speed.

    Aerodynamic torque and thrust scale roughly with Omega^2, so with Q_ref, T_ref at
    Omega_ref: Omega = Omega_ref sqrt(M / Q_ref) under the torque fit, or
    Omega_ref (P / (Q_ref Omega_ref))^(1/3) under the power cap, whichever is smaller;
    v_i from momentum theory at the scaled thrust. Passive points start at a tenth of the
    reference speed.
    """
    cfg = model.cfg
    om_ref = min(100.0, 0.5 * cfg.numerics.omega_max_rad_s)
    n = drive.f.size
    loads = _evaluate(model, drive.f, drive.mu, np.full(n, om_ref), np.zeros(n))[0]
    q = np.maximum(loads.torque_nm, 1e-12)
    m = np.maximum(drive.torque_fit_nm - cfg.motors.friction_torque_nm, 0.0)
    om_t = om_ref * np.sqrt(m / q)
    om_p = om_ref * np.cbrt(np.maximum(drive.power_limit_w, 0.0) / (q * om_ref))
    om = np.where(drive.torque_fit_nm > 0, np.minimum(om_t, om_p), 0.1 * om_ref)
    passive = np.flatnonzero(drive.torque_fit_nm <= 0)
    if passive.size:
        # a passive rotor turns where Q(Omega) = -friction; with Q = Q_0 + (Q_ref - Q_0)
        # (Omega / Omega_ref)^2 from one more evaluation at rest
        q_0 = _evaluate(
            model,
            drive.f[passive],
            drive.mu[passive],
            np.zeros(passive.size),
            np.zeros(passive.size),
        )[0].torque_nm
        gap = loads.torque_nm[passive] - q_0
        frac = (-cfg.motors.friction_torque_nm - q_0) / np.where(gap > 0, gap, 1.0)
        om[passive] = np.where(
            (gap > 0) & (frac > 0), om_ref * np.sqrt(np.maximum(frac, 0.0)), 0.1 * om_ref
        )
    om = np.clip(om, 1e-3 * om_ref, cfg.numerics.omega_max_rad_s)
    k_mom = 2.0 * cfg.environment.air_density_kg_m3 * model.blade.disc_area
    t = loads.thrust_n * (om / om_ref) ** 2
    v = np.sign(t) * np.sqrt(np.abs(t) / k_mom)
    return om, v


Guess = tuple[FloatArray, ...]  # (Omega [rad/s], v_i [m/s]) or (Omega, v_i, f [Hz])


def _flap_reference(d: Drive) -> FloatArray:
    """The reference f [Hz] of a cold start: Eq 18's f (drive.f), inside the crank's range,
    or half the no-load frequency where Eq 18 gives none."""
    f_max = d.flap_max_hz
    return np.asarray(np.where(d.f > 0, np.minimum(d.f, 0.9 * f_max), 0.5 * f_max))


def _flap_guess(model: Model, d: Drive, om: FloatArray, v: FloatArray) -> FloatArray:
    """A starting f [Hz] for a load-driven crank from one evaluation at a reference f.

    The flapping load torque grows about as (2 pi f)^2, so with P_ref at omega_ref the
    balance T0 - slope w = c w^2, c = P_ref / omega_ref^3, is a quadratic in w = 2 pi f.
    """
    f_ref = _flap_reference(d)
    w_ref = 2.0 * np.pi * f_ref
    p_ref = _evaluate(model, f_ref, d.mu, om, v)[0].flap_drive_w
    c = np.maximum(p_ref, 1e-12) / w_ref**3
    s_ = d.flap_slope_nm_s
    w = (-s_ + np.sqrt(s_ * s_ + 4.0 * c * d.flap_torque_nm)) / (2.0 * c)
    f_max = d.flap_max_hz
    return np.asarray(np.clip(w / (2.0 * np.pi), 0.05 * f_max, 0.95 * f_max))


def _sub(d: Drive, m: NDArray[Any]) -> Drive:
    return Drive(*(getattr(d, k)[m] for k in d.__dataclass_fields__))


def _bracket_flap(
    model: Model, drive: Drive, warm: tuple[FloatArray, FloatArray] | None
) -> tuple[FloatArray, NDArray[Any], FloatArray, FloatArray]:
    """f where the flap motor meets its load, by bracketing (the reference path).

    f solves T0 - slope 2 pi f = P_drive(f) / (2 pi f) with the rotor equilibrium (Omega, v_i)
    solved at every trial f, by scipy's bracketing root finder on (0, f_max), f_max the
    crank's no-load frequency. Returns (f [Hz], reason, Omega, v_i) per point.
    """
    n = drive.f.size
    t0, slope, f_max = drive.flap_torque_nm, drive.flap_slope_nm_s, drive.flap_max_hz
    om_w = np.zeros(n) if warm is None else warm[0].copy()
    v_w = np.zeros(n) if warm is None else warm[1].copy()
    have = {"warm": warm is not None}
    zero = np.zeros(n)

    def given(idx: NDArray[np.int_], f: FloatArray) -> Drive:
        d = _sub(drive, idx)
        return dataclasses.replace(d, f=f, flap_torque_nm=zero[idx], flap_slope_nm_s=zero[idx])

    def g(f: FloatArray, idx_f: FloatArray) -> FloatArray:
        idx = idx_f.astype(int)
        w0 = (om_w[idx], v_w[idx]) if have["warm"] else None
        eq = _solve_given_f(model, given(idx, f), guess=w0)
        om_w[idx], v_w[idx] = eq.omega, eq.v_i
        w = 2.0 * np.pi * f
        return np.asarray(t0[idx] - slope[idx] * w - eq.loads.flap_drive_w / w)

    act = np.arange(n)
    g(f_max * 0.5, act.astype(float))  # warm the equilibrium near the answer
    have["warm"] = True
    res = elementwise.find_root(
        g,
        (1e-4 * f_max, f_max * (1.0 - 1e-9)),
        args=(act.astype(float),),
        tolerances=dict(xatol=model.cfg.numerics.flap_xtol_hz, xrtol=1e-12),
    )
    bad = ~res.success
    lo_neg = res.f_bracket[0] < 0
    # flagged points keep definite values: a stalled crank stands (f = 0); a crank the
    # air drives past the motor is reported at the motor's no-load speed
    fallback = np.where(lo_neg, 0.0, f_max)
    f = np.where(res.success & np.isfinite(res.x), res.x, fallback)
    why = np.full(n, "", dtype=object)
    why[bad & lo_neg] = (
        "flap motor stalls: the flapping load exceeds its torque even at crawl speed"
    )
    why[bad & ~lo_neg] = (
        "flapping load never balances the flap motor below its no-load speed (the air drives "
        "the wing)"
    )
    return f, why, om_w, v_w


def solve_equilibrium(model: Model, drive: Drive, guess: Guess | None = None) -> Equilibrium:
    """Rotation speed, inflow and, where it follows from the flap motor's load, the flapping
    frequency, for each point.

    Where drive.flap_torque_nm > 0, f is solved with (Omega, v_i): one Newton on all three
    (warm- or cold-started), bracketing on f around the equilibrium where Newton fails (or
    under numerics.cold_start = "bracket" without a guess). The final state is always the
    given-f equilibrium at that f, so the spin-up rule and every closure apply unchanged.
    ``guess`` is (Omega, v_i) or (Omega, v_i, f).
    """
    load = drive.flap_from_load
    zero = np.zeros_like(drive.f)
    if not np.any(load):
        return _solve_given_f(model, drive, None if guess is None else (guess[0], guess[1]))
    cfg = model.cfg
    n = drive.f.size
    f = drive.f.astype(float).copy()
    why = np.full(n, "", dtype=object)
    om_w, v_w = np.zeros(n), np.zeros(n)
    solved = np.zeros(n, bool)
    newton = guess is not None or cfg.numerics.cold_start == "newton"
    cand = load & ~np.isfinite(drive.omega_prescribed)
    if newton and np.any(cand):
        idx = np.flatnonzero(cand)
        d = _sub(drive, idx)
        if guess is not None:
            o0, v0 = guess[0][idx], guess[1][idx]
            f0 = guess[2][idx] if len(guess) > 2 else _flap_guess(model, d, o0, v0)
            f0 = np.where(np.isfinite(f0) & (f0 > 0), f0, _flap_guess(model, d, o0, v0))
        else:
            o0, v0 = initial_guess(model, dataclasses.replace(d, f=_flap_reference(d)))
            f0 = _flap_guess(model, d, o0, v0)
            o0, v0 = initial_guess(model, dataclasses.replace(d, f=f0))
        o_n, v_n, f_n, c_n, _ = _newton_equilibrium(model, d, o0, v0, f0)
        if not np.all(c_n):
            # once more from the robust given-f equilibrium at Newton's last f (the rotor's
            # balance can be non-monotone, e.g. where flapping drives a passive rotor)
            b = np.flatnonzero(~c_n)
            d_b = _sub(d, b)
            f_b = np.where(np.isfinite(f_n[b]), f_n[b], f0[b])
            z = np.zeros(b.size)
            eq_b = _solve_given_f(
                model, dataclasses.replace(d_b, f=f_b, flap_torque_nm=z, flap_slope_nm_s=z)
            )
            o_b, v_b, f_b2, c_b, _ = _newton_equilibrium(model, d_b, eq_b.omega, eq_b.v_i, f_b)
            o_n[b], v_n[b], f_n[b], c_n[b] = o_b, v_b, f_b2, c_b
        om_w[idx], v_w[idx] = o_n, v_n
        f[idx[c_n]] = f_n[c_n]
        solved[idx[c_n]] = True
    rest = load & ~solved
    if np.any(rest):
        warm = (om_w[rest], v_w[rest]) if newton else None
        f_r, why_r, o_r, v_r = _bracket_flap(model, _sub(drive, rest), warm)
        f[rest], why[rest] = f_r, why_r
        om_w[rest], v_w[rest] = o_r, v_r
    given = dataclasses.replace(drive, f=f, flap_torque_nm=zero, flap_slope_nm_s=zero)
    final: Guess | None = None
    if newton:
        if guess is not None:
            g_o, g_v = guess[0].astype(float).copy(), guess[1].astype(float).copy()
        else:
            g_o, g_v = np.zeros(n), np.zeros(n)
            other = ~load
            if np.any(other):
                g_o[other], g_v[other] = initial_guess(model, _sub(given, other))
        g_o[load], g_v[load] = om_w[load], v_w[load]
        final = (g_o, g_v)
    eq = _solve_given_f(model, given, final)
    reason = np.where((eq.reason == "") & (why != ""), why, eq.reason)
    return dataclasses.replace(eq, reason=reason.astype(str))


def _solve_given_f(model: Model, drive: Drive, guess: Guess | None = None) -> Equilibrium:
    """Rotation speed and inflow for each point at its given f (torque balance with the
    energy cap).

    Omega solves M_avail(Omega) = Q_aero(Omega, v_i(Omega)) on [0, omega_max]. Where flapping
    drives the rotor the balance can have several roots; the rotor spins up from rest, so
    Omega is the first crossing (lowest stable equilibrium), found by a geometric scan and a
    bracketed refinement. If the motor cannot overcome the aerodynamic and friction torque at
    rest, Omega = 0 ("stalled"); if no balance exists below omega_max, the point is reported
    as failed with its reason. ``guess`` (or ``numerics.cold_start = "newton"``) tries a
    warm-started Newton first and keeps its root only if no earlier crossing shows.
    """
    cfg = model.cfg
    friction = cfg.motors.friction_torque_nm
    f, mu = drive.f, drive.mu
    npts = f.shape[0]
    omega = np.zeros(npts)
    conv = np.ones(npts, bool)
    nit = np.zeros(npts, int)
    reason = np.full(npts, "", dtype=object)
    closure = np.full(npts, "", dtype=object)
    passive = drive.torque_fit_nm <= 0.0
    prescribed = np.isfinite(drive.omega_prescribed)
    omega[prescribed] = drive.omega_prescribed[prescribed]

    def h(
        om: FloatArray,
        f_: FloatArray,
        mu_: FloatArray,
        m_: FloatArray,
        p_: FloatArray,
        s_: FloatArray,
    ) -> FloatArray:
        d = Drive(f_, mu_, m_, p_, np.full_like(om, np.nan), s_)
        inflow = solve_inflow(model, f_, mu_, om)
        q = _evaluate(model, f_, mu_, om, inflow.v_i)[0].torque_nm
        return np.asarray(available_torque(d, om, friction) - q)

    free = ~prescribed
    v_newton: FloatArray | None = None
    if guess is None and np.any(free) and cfg.numerics.cold_start == "newton":
        guess = tuple(np.zeros(npts) for _ in range(2))
        assert guess is not None
        fi0 = np.flatnonzero(free)
        g_o, g_v = initial_guess(model, _sub(drive, free))
        guess[0][fi0], guess[1][fi0] = g_o, g_v
    if guess is not None and np.any(free):
        # fast path: Newton from the warm start; points it cannot settle fall back below
        fi = np.flatnonzero(free)
        d_n = _sub(drive, free)
        o_n, v_n, _, c_n, it_n = _newton_equilibrium(model, d_n, guess[0][fi], guess[1][fi])
        screened = _no_earlier_crossing(model, d_n, o_n, v_n, friction)
        c_n &= screened
        omega[fi[c_n]] = o_n[c_n]
        nit[fi] = it_n
        v_newton = np.full(npts, np.nan)
        v_newton[fi[c_n]] = v_n[c_n]
        free = free.copy()
        free[fi[c_n]] = False
        # Newton stopped near a balance it cannot settle (a polar whose C_L jumps leaves no
        # exact root): bracket locally around its last Omega where no earlier crossing shows
        # and h changes sign within +-2 %, instead of the full scan below
        near = np.flatnonzero(~c_n & screened & (o_n > 0.0) & np.isfinite(o_n))
        if near.size:
            d_l = _sub(d_n, near)
            args_l = (d_l.f, d_l.mu, d_l.torque_fit_nm, d_l.power_limit_w, d_l.torque_slope_nm_s)
            lo_l, hi_l = 0.98 * o_n[near], 1.02 * o_n[near]
            both = h(np.concatenate([lo_l, hi_l]), *(np.concatenate([a, a]) for a in args_l))
            ok_l = (both[: near.size] > 0.0) & (both[near.size :] <= 0.0)
            if np.any(ok_l):
                res = elementwise.find_root(
                    h,
                    (lo_l[ok_l], hi_l[ok_l]),
                    args=tuple(a[ok_l] for a in args_l),
                    tolerances=dict(
                        xatol=cfg.numerics.omega_xtol_rad_s, xrtol=4 * np.finfo(float).eps
                    ),
                    maxiter=200,
                )
                safe = np.where(res.f_bracket[0] >= 0.0, res.bracket[0], res.bracket[1])
                took = fi[near[ok_l]][res.success]
                omega[took] = safe[res.success]
                nit[took] += res.nit[res.success]
                free[took] = False
    if np.any(free):
        d = _sub(drive, free)
        args = (d.f, d.mu, d.torque_fit_nm, d.power_limit_w, d.torque_slope_nm_s)
        om_max = cfg.numerics.omega_max_rad_s
        # spin-up rule: the rotor starts from rest and settles at the FIRST crossing of
        # h = M_avail - Q (the lowest stable equilibrium); flapping-driven rotors can have
        # several. A geometric scan from near zero finds the first sign change.
        grid = om_max * cfg.numerics.omega_scan_ratio ** -np.arange(
            cfg.numerics.omega_scan_points - 1, -1, -1, dtype=float
        )
        m_pts = d.f.size
        h0 = h(np.zeros(m_pts), *args)
        rep = tuple(np.repeat(a, grid.size) for a in args)
        hs = h(np.tile(grid, m_pts), *rep).reshape(m_pts, grid.size)
        o = np.zeros(m_pts)
        c = np.ones(m_pts, bool)
        it = np.zeros(m_pts, int)
        why = np.full(m_pts, "", dtype=object)
        stalled = h0 <= 0.0
        neg = hs <= 0.0
        first = np.argmax(neg, axis=1)
        runaway = ~neg.any(axis=1)
        why[runaway & ~stalled] = f"no torque balance below omega_max = {om_max:g} rad/s"
        c[runaway & ~stalled] = False
        o[runaway & ~stalled] = om_max
        go = ~stalled & ~runaway
        if np.any(go):
            lo_b = np.where(first[go] > 0, grid[np.maximum(first[go] - 1, 0)], 0.0)
            hi_b = grid[first[go]]
            res = elementwise.find_root(
                h,
                (lo_b, hi_b),
                args=tuple(a[go] for a in args),
                tolerances=dict(xatol=cfg.numerics.omega_xtol_rad_s, xrtol=4 * np.finfo(float).eps),
                maxiter=200,
            )
            # keep the bracket end on the motor's side (h >= 0): with a polar that jumps
            # (dickinson "odd" at alpha* = 0) the best estimate may sit past the power cap
            safe = np.where(res.f_bracket[0] >= 0.0, res.bracket[0], res.bracket[1])
            o[go] = np.where(res.success, safe, res.x)
            c[go] = res.success
            it[go] = res.nit + grid.size
            ok = np.zeros(go.shape, bool)
            ok[go] = res.success
            why[go & ~ok] = "torque balance did not converge"
        omega[free] = o
        conv[free] = c
        nit[free] = it
        reason[free] = why

    if v_newton is None:
        inflow = solve_inflow(model, f, mu, omega)
    else:
        # Newton's v_i is already consistent where it converged; solve the rest
        need = ~np.isfinite(v_newton)
        v_all = np.where(need, 0.0, v_newton)
        conv_in = np.ones(npts, bool)
        if np.any(need):
            part = solve_inflow(model, f[need], mu[need], omega[need])
            v_all[need] = part.v_i
            conv_in[need] = part.converged
        inflow = InflowSolution(v_all, conv_in, np.zeros(npts, int))
    loads = _evaluate(model, f, mu, omega, inflow.v_i)[0]
    m_fit = drive.torque_fit_nm
    m_motor = np.where(passive, 0.0, np.minimum(m_fit, available_torque(drive, omega, 0.0)))
    line = m_fit - drive.torque_slope_nm_s * omega
    power_bound = (line * omega > drive.power_limit_w) & ~passive
    closure[:] = np.where(passive, "passive", np.where(power_bound, "power", "torque"))
    closure[(drive.torque_slope_nm_s > 0) & ~passive & ~power_bound] = "dc"
    closure[(omega == 0.0) & ~prescribed & conv] = "stalled"
    closure[prescribed] = "prescribed"
    balance = np.where(prescribed, 0.0, available_torque(drive, omega, friction) - loads.torque_nm)
    balance = np.where(closure == "stalled", 0.0, balance)
    conv &= inflow.converged
    reason = np.where(
        ~inflow.converged & (reason == ""), "induced velocity did not converge", reason
    )
    return Equilibrium(
        omega=omega,
        v_i=inflow.v_i,
        loads=loads,
        motor_torque_nm=m_motor,
        closure=closure.astype(str),
        converged=conv,
        iterations=nit,
        residual_nm=np.abs(balance),
        reason=reason.astype(str),
        f=f,
    )
