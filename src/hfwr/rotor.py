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

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import elementwise

from hfwr.aero.blade_element import (
    Blade,
    discretise,
    effective_aoa,
    element_forces,
    force_coefficients,
    inflow_angle,
    inflow_velocity,
)
from hfwr.aero.coefficients import Polar, make_polar
from hfwr.config import Config
from hfwr.kinematics import stroke_phases, wing_motion

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


# Work counter for benchmarks: cycle evaluations of one point, and of one (element, time)
# sample. Read and reset by benchmarks/run.py; never used by the model itself.
WORK: dict[str, int] = {"point_evaluations": 0, "sample_evaluations": 0}


@dataclass(frozen=True)
class Model:
    """A configuration made ready to evaluate: the discretised wing and the loaded polar."""

    cfg: Config
    blade: Blade
    polar: Polar

    @property
    def n_samples(self) -> int:
        """Time samples per stroke."""
        return self.cfg.numerics.samples_per_stroke


def build_model(cfg: Config) -> Model:
    """Discretise the wing and load the polar once for a configuration."""
    return Model(
        cfg=cfg, blade=discretise(cfg.geometry), polar=make_polar(cfg.aero, cfg.resolve_path)
    )


@dataclass(frozen=True)
class CycleLoads:
    """Cycle-mean loads of all wings for a batch of points (shape ``(P,)`` each).

    thrust_n: mean vertical force on the hub [N]; torque_nm: mean aerodynamic torque about the
    rotation axis [N m] (positive resists the rotation); flap_power_w: mean power the flapping
    motion puts into the air [W]. The rotor's aerodynamic power is torque * Omega [W].
    """

    thrust_n: FloatArray
    torque_nm: FloatArray
    flap_power_w: FloatArray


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
    """Blade-element loads over one cycle for each point (Eqs 1-16); the single code path."""
    cfg, blade = model.cfg, model.blade
    n = model.n_samples
    WORK["point_evaluations"] += f.size
    WORK["sample_evaluations"] += f.size * blade.r.size * 2 * n
    s, w = stroke_phases(mu, n)  # (P, 2n)
    motion = wing_motion(cfg, f[:, None], mu[:, None], s)
    beta = motion.beta[:, None, :]
    beta_dot = motion.beta_dot[:, None, :]
    phi = motion.phi[:, None, :]
    r = blade.r[None, :, None]
    w_x, _, w_z = inflow_velocity(
        r,
        blade.hinge_offset,
        omega[:, None, None],
        beta,
        beta_dot,
        v_i[:, None, None],
        cfg.environment.hub_inflow_m_s,
        np.radians(cfg.environment.azimuth_deg),
    )
    b_star = inflow_angle(w_x, w_z)
    alpha = effective_aoa(phi, b_star)
    c_l, c_d = model.polar(alpha)
    c_z, c_x = force_coefficients(c_l, c_d, b_star)
    rho = cfg.environment.air_density_kg_m3
    chord = blade.chord[None, :, None]
    dr = blade.dr[None, :, None]
    d_fz, d_fx = element_forces(c_z, c_x, w_x, w_z, rho, chord, dr)
    cos_b = np.cos(beta)
    nw = blade.n_wings
    thrust_t = nw * np.sum(d_fz * cos_b, axis=1)
    torque_t = nw * np.sum(d_fx * (blade.hinge_offset + r * cos_b), axis=1)
    flap_power_t = nw * np.sum(-d_fz * r * beta_dot, axis=1)
    loads = CycleLoads(
        thrust_n=np.sum(w * thrust_t, axis=-1),
        torque_nm=np.sum(w * torque_t, axis=-1),
        flap_power_w=np.sum(w * flap_power_t, axis=-1),
    )
    if not detail:
        return loads, {}
    extra = dict(
        s=s,
        w=w,
        motion=motion,
        alpha=alpha,
        b_star=b_star,
        c_l=c_l,
        c_d=c_d,
        c_z=c_z,
        c_x=c_x,
        w_x=w_x,
        w_z=w_z,
        thrust_t=thrust_t,
        torque_t=torque_t,
        chord=chord,
        dr=dr,
    )
    return loads, extra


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
    The motor's torque at speed Omega is torque_fit - torque_slope * Omega."""

    f: FloatArray
    mu: FloatArray
    torque_fit_nm: FloatArray
    power_limit_w: FloatArray
    omega_prescribed: FloatArray
    torque_slope_nm_s: FloatArray = None  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if self.torque_slope_nm_s is None:
            object.__setattr__(self, "torque_slope_nm_s", np.zeros_like(self.f))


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


def _newton_equilibrium(
    model: Model, drive: Drive, omega0: FloatArray, v0: FloatArray, maxiter: int = 30
) -> tuple[FloatArray, FloatArray, BoolArray, NDArray[np.int_]]:
    """Warm-started Newton on (Omega, v_i) for the torque balance and momentum inflow together.

    The 2x2 Jacobian is taken by forward differences at the first iterate (three evaluations
    in one batch) and then carried by Broyden's rank-one update (one evaluation per
    iteration); it is refreshed by differences where a step stopped reducing the residual.
    Steps are limited to 30 % and Omega kept in [0, omega_max]. Returns (omega, v_i,
    converged, iterations); points that fail go back to the bracketing solver.
    """
    cfg = model.cfg
    friction = cfg.motors.friction_torque_nm
    k_mom = 2.0 * cfg.environment.air_density_kg_m3 * model.blade.disc_area
    use_inflow = cfg.readings.inflow == "momentum"
    om_max = cfg.numerics.omega_max_rad_s
    xt_o, xt_v = cfg.numerics.omega_xtol_rad_s, cfg.numerics.inflow_xtol_m_s
    om, v = (
        omega0.astype(float).copy(),
        (v0 if use_inflow else np.zeros_like(v0)).astype(float).copy(),
    )
    n = om.size
    conv = np.zeros(n, bool)
    nit = np.zeros(n, int)
    act = np.ones(n, bool)
    # per-point Jacobian [[j11, j12], [j21, j22]], last step and residual (Broyden state)
    jac = np.zeros((4, n))
    fresh = np.ones(n, bool)  # take a finite-difference Jacobian at this iterate
    last_dx = np.zeros((2, n))
    last_r = np.zeros((2, n))
    for _ in range(maxiter):
        if not np.any(act):
            break
        a = np.flatnonzero(act)
        d = Drive(*(getattr(drive, k)[a] for k in drive.__dataclass_fields__))
        o, vv = om[a], v[a]
        fd = fresh[a]
        ho = 1e-6 * np.maximum(o, 1.0)
        hv = 1e-6 * np.maximum(np.abs(vv), 0.1)
        # one evaluation per point, two more where a fresh Jacobian is needed: one batch
        f_idx = np.flatnonzero(fd)
        o3 = np.concatenate([o, o[f_idx] + ho[f_idx], o[f_idx]])
        v3 = np.concatenate([vv, vv[f_idx], vv[f_idx] + hv[f_idx]])
        ff = np.concatenate([d.f, d.f[f_idx], d.f[f_idx]])
        mm = np.concatenate([d.mu, d.mu[f_idx], d.mu[f_idx]])
        loads = _evaluate(model, ff, mm, o3, v3)[0]
        na, nf = a.size, f_idx.size
        q0, t0 = loads.torque_nm[:na], loads.thrust_n[:na]
        avail0 = available_torque(d, o, friction)
        r1 = avail0 - q0
        r2 = t0 - k_mom * vv * np.abs(vv) if use_inflow else np.zeros_like(r1)
        j = jac[:, a]
        # Broyden's rank-one update where the Jacobian is carried over
        b_idx = np.flatnonzero(~fd)
        if b_idx.size:
            dx = last_dx[:, a[b_idx]]
            dr = np.stack([r1[b_idx], r2[b_idx]]) - last_r[:, a[b_idx]]
            jb = j[:, b_idx].reshape(2, 2, -1)
            pred = np.einsum("ijn,jn->in", jb, dx)
            denom = np.maximum(np.sum(dx * dx, axis=0), 1e-300)
            jb = jb + np.einsum("in,jn->ijn", dr - pred, dx) / denom
            j[:, b_idx] = jb.reshape(4, -1)
        if nf:
            q1, q2 = loads.torque_nm[na : na + nf], loads.torque_nm[na + nf :]
            t1, t2 = loads.thrust_n[na : na + nf], loads.thrust_n[na + nf :]
            df = Drive(*(getattr(d, k)[f_idx] for k in d.__dataclass_fields__))
            avail1 = available_torque(df, o[f_idx] + ho[f_idx], friction)
            j[0, f_idx] = (avail1 - avail0[f_idx] - (q1 - q0[f_idx])) / ho[f_idx]
            j[1, f_idx] = -(q2 - q0[f_idx]) / hv[f_idx]
            if use_inflow:
                j[2, f_idx] = (t1 - t0[f_idx]) / ho[f_idx]
                j[3, f_idx] = (t2 - t0[f_idx]) / hv[f_idx] - 2.0 * k_mom * np.abs(vv[f_idx])
            else:
                j[2, f_idx], j[3, f_idx] = 0.0, 1.0
        j11, j12, j21, j22 = j
        det = j11 * j22 - j12 * j21
        ok = np.isfinite(det) & (det != 0.0)
        sdet = np.where(ok, det, 1.0)
        d_o = np.where(ok, -(r1 * j22 - j12 * r2) / sdet, 0.0)
        d_v = np.where(ok, -(j11 * r2 - j21 * r1) / sdet, 0.0)
        lim_o = 0.3 * o + 1.0
        lim_v = 0.3 * np.abs(vv) + 0.1
        scale = np.minimum(
            1.0,
            np.minimum(
                lim_o / np.maximum(np.abs(d_o), 1e-300), lim_v / np.maximum(np.abs(d_v), 1e-300)
            ),
        )
        o_new = np.clip(o + scale * d_o, 0.0, om_max)
        v_new = vv + scale * d_v
        nit[a] += 1
        done = ok & (scale == 1.0) & (np.abs(d_o) <= xt_o) & (np.abs(d_v) <= xt_v) & (o_new > 0.0)
        # a carried Jacobian that stopped reducing the residual, or a singular one, is
        # refreshed by finite differences at the next iterate; a fresh singular one fails
        r_norm = np.hypot(
            r1 / np.maximum(np.abs(avail0) + np.abs(q0), 1e-12), r2 / np.maximum(np.abs(t0), 1e-12)
        )
        prev = last_r[:, a]
        prev_norm = np.hypot(
            prev[0] / np.maximum(np.abs(avail0) + np.abs(q0), 1e-12),
            prev[1] / np.maximum(np.abs(t0), 1e-12),
        )
        worse = ~fd & (r_norm > prev_norm)
        failed = (~ok & fd) | ((o_new == 0.0) & (o == 0.0))
        jac[:, a] = j
        fresh[a] = worse | ~ok
        last_dx[:, a] = np.stack([o_new - o, v_new - vv])
        last_r[:, a] = np.stack([r1, r2])
        om[a], v[a] = o_new, v_new
        conv[a[done]] = True
        act[a[done | failed]] = False
    return om, v, conv, nit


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
    om = np.clip(om, 1e-3 * om_ref, cfg.numerics.omega_max_rad_s)
    k_mom = 2.0 * cfg.environment.air_density_kg_m3 * model.blade.disc_area
    t = loads.thrust_n * (om / om_ref) ** 2
    v = np.sign(t) * np.sqrt(np.abs(t) / k_mom)
    return om, v


def solve_equilibrium(
    model: Model, drive: Drive, guess: tuple[FloatArray, FloatArray] | None = None
) -> Equilibrium:
    """Rotation speed and inflow for each point (torque balance with the energy cap).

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

    def sub(d: Drive, m: BoolArray) -> Drive:
        return Drive(*(getattr(d, k)[m] for k in d.__dataclass_fields__))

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
        guess = tuple(np.zeros(npts) for _ in range(2))  # type: ignore[assignment]
        assert guess is not None
        fi0 = np.flatnonzero(free)
        g_o, g_v = initial_guess(model, sub(drive, free))
        guess[0][fi0], guess[1][fi0] = g_o, g_v
    if guess is not None and np.any(free):
        # fast path: Newton from the warm start; points it cannot settle fall back below
        fi = np.flatnonzero(free)
        d_n = sub(drive, free)
        o_n, v_n, c_n, it_n = _newton_equilibrium(model, d_n, guess[0][fi], guess[1][fi])
        c_n &= _no_earlier_crossing(model, d_n, o_n, v_n, friction)
        omega[fi[c_n]] = o_n[c_n]
        nit[fi] = it_n
        v_newton = np.full(npts, np.nan)
        v_newton[fi[c_n]] = v_n[c_n]
        free = free.copy()
        free[fi[c_n]] = False
    if np.any(free):
        d = sub(drive, free)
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
    )
