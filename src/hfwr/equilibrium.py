"""Rotor equilibrium: induced velocity, rotation speed and (load-driven) flapping frequency,
for many points.

Every function works on 1-D batches of operating points (one entry per point) and advances
all points together; no Python loop runs over points, elements or time samples. This module
composes the balances of :mod:`hfwr.physics.balance` (torque, momentum, crank) with the
physics-free solvers of :mod:`hfwr.solvers` (Newton-Broyden, bracketing scans), over the cycle
evaluation :func:`hfwr.loads.evaluate_cycle`.

Closures (docs/model.md, "Rotation speed" and "Induced velocity"):

- induced velocity (``model.inflow``): uniform momentum theory, T = 2 rho A v_i |v_i| with T
  the cycle-mean vertical force of all wings, solved together with the thrust it produces; or
  none.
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

from hfwr.loads import CycleLoads, evaluate_cycle
from hfwr.physics.balance import available_torque, crank_residual, torque_residual
from hfwr.readings import Model
from hfwr.solvers import bracket_and_refine, first_crossing, local_root, newton_broyden, refine
from hfwr.status import STATUS_DTYPE, Status, first_failure, reasons, where_failed

__all__ = [
    "Drive",
    "Equilibrium",
    "Guess",
    "InflowSolution",
    "initial_guess",
    "solve_equilibrium",
    "solve_inflow",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int_]
StatusArray = NDArray[np.int8]

Guess = tuple[FloatArray, ...]  # (Omega [rad/s], v_i [m/s]) or (Omega, v_i, f [Hz])
"""A start for the equilibrium solve: (Omega [rad/s], v_i [m/s]) or (Omega, v_i, f [Hz])."""


def _f64(a: Any) -> FloatArray:
    return np.atleast_1d(np.asarray(a, dtype=float))


# --------------------------------------------------------------------------- the drive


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

    def sub(self, m: NDArray[Any]) -> Drive:
        """The points ``m`` (a mask or indices)."""
        return Drive(*(getattr(self, k)[m] for k in self.__dataclass_fields__))

    def repeat(self, k: int) -> Drive:
        """Every point ``k`` times in a row."""
        return Drive(*(np.repeat(getattr(self, n), k) for n in self.__dataclass_fields__))

    def given_f(self, f: FloatArray) -> Drive:
        """The same motors with f [Hz] given (the flap motor's load no longer sets it)."""
        zero = np.zeros(f.shape)
        return dataclasses.replace(self, f=f, flap_torque_nm=zero, flap_slope_nm_s=zero)

    def available(self, omega: FloatArray, friction: float) -> FloatArray:
        """Net driving torque at Omega [N m] (:func:`hfwr.physics.balance.available_torque`)."""
        return available_torque(
            self.torque_fit_nm, self.torque_slope_nm_s, self.power_limit_w, omega, friction
        )

    def balance(self, omega: FloatArray, friction: float, aero_torque_nm: FloatArray) -> FloatArray:
        """Rotor torque balance M_avail - Q [N m] (:func:`hfwr.physics.balance.torque_residual`)."""
        return torque_residual(
            self.torque_fit_nm,
            self.torque_slope_nm_s,
            self.power_limit_w,
            omega,
            friction,
            aero_torque_nm,
        )

    def crank(self, f: FloatArray, drive_power_w: FloatArray) -> FloatArray:
        """Crank balance [N m] where f follows from the load, 0 elsewhere
        (:func:`hfwr.physics.balance.crank_residual`)."""
        load = self.flap_from_load
        r = crank_residual(
            self.flap_torque_nm, self.flap_slope_nm_s, np.where(load, f, 1.0), drive_power_w
        )
        return np.asarray(np.where(load, r, 0.0))


@dataclass(frozen=True)
class Equilibrium:
    """Omega [rad/s], v_i [m/s], loads, the closure that governed, and solver diagnostics;
    ``status`` a :class:`hfwr.status.Status` per point (``reason`` its text)."""

    omega: FloatArray
    v_i: FloatArray
    loads: CycleLoads
    motor_torque_nm: FloatArray
    closure: NDArray[np.str_]
    converged: BoolArray
    iterations: IntArray
    residual_nm: FloatArray
    status: StatusArray
    f: FloatArray = None  # type: ignore[assignment]  # flapping frequency solved with it [Hz]

    @property
    def reason(self) -> NDArray[np.str_]:
        """Why a point failed (``""`` where it did not)."""
        return reasons(self.status, omega=self.omega)


# --------------------------------------------------------------------------- induced velocity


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


# --------------------------------------------------------------------------- rotation speed


def _newton_equilibrium(
    model: Model,
    drive: Drive,
    omega0: FloatArray,
    v0: FloatArray,
    f0: FloatArray | None = None,
    maxiter: int = 30,
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray, IntArray]:
    """Warm-started Newton on (Omega, v_i, f): torque balance, momentum inflow and, where the
    flapping frequency follows from the flap motor's load (drive.flap_torque_nm > 0), the
    crank's torque balance, all together (:func:`hfwr.solvers.newton_broyden`). Elsewhere f
    stays drive.f, and v_i stays 0 where the inflow is not solved (inert unknowns).

    Steps are limited to 30 %, Omega kept in [0, omega_max] (a root at Omega = 0 is not
    accepted) and f inside the crank's speed range. Returns (omega, v_i, f, converged,
    iterations); points that fail go back to the bracketing solvers.
    """
    cfg = model.cfg
    nm = cfg.numerics
    friction = cfg.motors.friction_torque_nm
    solved_v = model.inflow.solved
    n = omega0.size
    load = drive.flap_from_load
    f_hi = np.where(load, drive.flap_max_hz * (1.0 - 1e-9), np.inf)
    f_lo = np.where(load, drive.flap_max_hz * 1e-4, 0.0)
    x0 = np.stack(
        [
            omega0.astype(float),
            (v0 if solved_v else np.zeros_like(v0)).astype(float),
            np.clip(drive.f if f0 is None else np.where(load, f0, drive.f), f_lo, f_hi),
        ]
    )

    def fun(x: FloatArray, idx: IntArray) -> tuple[FloatArray, FloatArray]:
        d = drive.sub(idx)
        loads = evaluate_cycle(model, x[2], d.mu, x[0], x[1])[0]
        q, t = loads.torque_nm, loads.thrust_n
        r_torque = d.balance(x[0], friction, q)
        r = np.stack([r_torque, model.inflow.residual(t, x[1]), d.crank(x[2], loads.flap_drive_w)])
        scale = np.stack(
            [
                np.maximum(np.abs(r_torque + q) + np.abs(q), 1e-12),
                np.maximum(np.abs(t), 1e-12),
                np.abs(d.flap_torque_nm) + 1e-12,
            ]
        )
        return r, scale

    res = newton_broyden(
        fun,
        x0,
        live=np.stack([np.ones(n, bool), np.full(n, solved_v), load]),
        lower=np.stack([np.zeros(n), np.full(n, -np.inf), f_lo]),
        upper=np.stack([np.full(n, nm.omega_max_rad_s), np.full(n, np.inf), f_hi]),
        xtol=[nm.omega_xtol_rad_s, nm.inflow_xtol_m_s, nm.flap_xtol_hz],
        fd_rel=[1e-6, 1e-6, 1e-7],
        fd_floor=[1.0, 0.1, 1.0],
        step_frac=0.3,
        step_floor=[1.0, 0.1, 0.5],
        interior_rows=(0,),
        maxiter=maxiter,
    )
    return res.x[0], res.x[1], res.x[2], res.converged, res.iterations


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
    rep = drive.repeat(fr.size)
    q = evaluate_cycle(model, rep.f, rep.mu, om, v)[0].torque_nm
    h = rep.balance(om, friction, q).reshape(n, fr.size)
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
    loads = evaluate_cycle(model, drive.f, drive.mu, np.full(n, om_ref), np.zeros(n))[0]
    q = np.maximum(loads.torque_nm, 1e-12)
    m = np.maximum(drive.torque_fit_nm - cfg.motors.friction_torque_nm, 0.0)
    om_t = om_ref * np.sqrt(m / q)
    om_p = om_ref * np.cbrt(np.maximum(drive.power_limit_w, 0.0) / (q * om_ref))
    om = np.where(drive.torque_fit_nm > 0, np.minimum(om_t, om_p), 0.1 * om_ref)
    passive = np.flatnonzero(drive.torque_fit_nm <= 0)
    if passive.size:
        # a passive rotor turns where Q(Omega) = -friction; with Q = Q_0 + (Q_ref - Q_0)
        # (Omega / Omega_ref)^2 from one more evaluation at rest
        zero = np.zeros(passive.size)
        q_0 = evaluate_cycle(model, drive.f[passive], drive.mu[passive], zero, zero)[0].torque_nm
        gap = loads.torque_nm[passive] - q_0
        frac = (-cfg.motors.friction_torque_nm - q_0) / np.where(gap > 0, gap, 1.0)
        om[passive] = np.where(
            (gap > 0) & (frac > 0), om_ref * np.sqrt(np.maximum(frac, 0.0)), 0.1 * om_ref
        )
    om = np.clip(om, 1e-3 * om_ref, cfg.numerics.omega_max_rad_s)
    v = model.inflow.velocity(loads.thrust_n * (om / om_ref) ** 2)
    return om, v


@dataclass
class _Solve:
    """The state of a given-f solve, per point (filled by its paths)."""

    omega: FloatArray
    conv: BoolArray
    nit: IntArray
    status: StatusArray
    free: BoolArray  # Omega still to be solved
    v_newton: FloatArray | None = None  # v_i where Newton converged (NaN elsewhere)


def _torque_balance(model: Model, friction: float) -> Any:
    """h(Omega, f, mu, M, P_limit, slope) = M_avail - Q at the momentum v_i of that Omega."""

    def h(
        om: FloatArray,
        f_: FloatArray,
        mu_: FloatArray,
        m_: FloatArray,
        p_: FloatArray,
        s_: FloatArray,
    ) -> FloatArray:
        inflow = solve_inflow(model, f_, mu_, om)
        q = evaluate_cycle(model, f_, mu_, om, inflow.v_i)[0].torque_nm
        return torque_residual(m_, s_, p_, om, friction, q)

    return h


def _balance_args(d: Drive) -> tuple[FloatArray, ...]:
    return (d.f, d.mu, d.torque_fit_nm, d.power_limit_w, d.torque_slope_nm_s)


def _newton_path(model: Model, drive: Drive, guess: Guess, st: _Solve) -> None:
    """Newton from the warm start; a root it settles is kept if no earlier crossing shows.

    Where Newton stopped near a balance it cannot settle (a polar whose C_L jumps leaves no
    exact root), bracket locally around its last Omega where no earlier crossing shows and h
    changes sign within +-2 %, instead of the full scan.
    """
    friction = model.cfg.motors.friction_torque_nm
    fi = np.flatnonzero(st.free)
    d_n = drive.sub(st.free)
    o_n, v_n, _, c_n, it_n = _newton_equilibrium(model, d_n, guess[0][fi], guess[1][fi])
    screened = _no_earlier_crossing(model, d_n, o_n, v_n, friction)
    c_n &= screened
    st.omega[fi[c_n]] = o_n[c_n]
    st.nit[fi] = it_n
    st.v_newton = np.full(st.omega.size, np.nan)
    st.v_newton[fi[c_n]] = v_n[c_n]
    st.free = st.free.copy()
    st.free[fi[c_n]] = False
    near = np.flatnonzero(~c_n & screened & (o_n > 0.0) & np.isfinite(o_n))
    if near.size:
        root, found, it = local_root(
            _torque_balance(model, friction),
            o_n[near],
            _balance_args(d_n.sub(near)),
            lo_factor=0.98,
            hi_factor=1.02,
            xatol=model.cfg.numerics.omega_xtol_rad_s,
        )
        took = fi[near[found]]
        st.omega[took] = root[found]
        st.nit[took] += it[found]
        st.free[took] = False


def _scan_path(model: Model, drive: Drive, st: _Solve) -> None:
    """Spin-up rule: the rotor starts from rest and settles at the FIRST crossing of
    h = M_avail - Q (the lowest stable equilibrium; flapping-driven rotors can have several),
    by a geometric scan from near zero (:func:`hfwr.solvers.first_crossing`)."""
    nm = model.cfg.numerics
    free = st.free
    om_max = nm.omega_max_rad_s
    grid = om_max * nm.omega_scan_ratio ** -np.arange(nm.omega_scan_points - 1, -1, -1, dtype=float)
    cr = first_crossing(
        _torque_balance(model, model.cfg.motors.friction_torque_nm),
        grid,
        _balance_args(drive.sub(free)),
        xatol=nm.omega_xtol_rad_s,
    )
    # stalled (h <= 0 at rest): Omega = 0; no crossing: reported at omega_max, failed
    st.omega[free] = cr.x
    st.conv[free] = cr.converged
    st.nit[free] = cr.iterations
    st.status[free] = first_failure(
        where_failed(cr.no_crossing, Status.NO_TORQUE_BALANCE),
        where_failed(~cr.converged & ~cr.no_crossing, Status.TORQUE_BALANCE_DIVERGED),
    )


def _final_inflow(model: Model, drive: Drive, st: _Solve) -> InflowSolution:
    """v_i at the solved Omega: Newton's where it converged (already consistent), solved
    elsewhere."""
    f, mu, omega = drive.f, drive.mu, st.omega
    if st.v_newton is None:
        return solve_inflow(model, f, mu, omega)
    need = ~np.isfinite(st.v_newton)
    v_all = np.where(need, 0.0, st.v_newton)
    conv_in = np.ones(omega.size, bool)
    if np.any(need):
        part = solve_inflow(model, f[need], mu[need], omega[need])
        v_all[need] = part.v_i
        conv_in[need] = part.converged
    return InflowSolution(v_all, conv_in, np.zeros(omega.size, int))


def _settle(model: Model, drive: Drive, st: _Solve, prescribed: BoolArray) -> Equilibrium:
    """Loads, motor torque, closure and the balance residual at the solved (Omega, v_i)."""
    friction = model.cfg.motors.friction_torque_nm
    omega, conv = st.omega, st.conv
    inflow = _final_inflow(model, drive, st)
    loads = evaluate_cycle(model, drive.f, drive.mu, omega, inflow.v_i)[0]
    passive = drive.torque_fit_nm <= 0.0
    m_fit = drive.torque_fit_nm
    m_motor = np.where(passive, 0.0, np.minimum(m_fit, drive.available(omega, 0.0)))
    line = m_fit - drive.torque_slope_nm_s * omega
    power_bound = (line * omega > drive.power_limit_w) & ~passive
    closure = np.full(omega.size, "", dtype=object)
    closure[:] = np.where(passive, "passive", np.where(power_bound, "power", "torque"))
    closure[(drive.torque_slope_nm_s > 0) & ~passive & ~power_bound] = "dc"
    closure[(omega == 0.0) & ~prescribed & conv] = "stalled"
    closure[prescribed] = "prescribed"
    balance = np.where(prescribed, 0.0, drive.balance(omega, friction, loads.torque_nm))
    balance = np.where(closure == "stalled", 0.0, balance)
    conv &= inflow.converged
    status = first_failure(st.status, where_failed(~inflow.converged, Status.INFLOW_DIVERGED))
    return Equilibrium(
        omega=omega,
        v_i=inflow.v_i,
        loads=loads,
        motor_torque_nm=m_motor,
        closure=closure.astype(str),
        converged=conv,
        iterations=st.nit,
        residual_nm=np.abs(balance),
        status=status,
        f=drive.f,
    )


def _solve_given_f(model: Model, drive: Drive, guess: Guess | None = None) -> Equilibrium:
    """Rotation speed and inflow for each point at its given f (torque balance with the
    energy cap).

    Omega solves M_avail(Omega) = Q_aero(Omega, v_i(Omega)) on [0, omega_max]. Where flapping
    drives the rotor the balance can have several roots; the rotor spins up from rest, so
    Omega is the first crossing (lowest stable equilibrium), found by a geometric scan and a
    bracketed refinement. If the motor cannot overcome the aerodynamic and friction torque at
    rest, Omega = 0 ("stalled"); if no balance exists below omega_max, the point is reported
    as failed with its status. ``guess`` (or ``numerics.cold_start = "newton"``) tries a
    warm-started Newton first and keeps its root only if no earlier crossing shows.
    """
    npts = drive.f.shape[0]
    prescribed = np.isfinite(drive.omega_prescribed)
    st = _Solve(
        omega=np.zeros(npts),
        conv=np.ones(npts, bool),
        nit=np.zeros(npts, int),
        status=np.zeros(npts, STATUS_DTYPE),
        free=~prescribed,
    )
    st.omega[prescribed] = drive.omega_prescribed[prescribed]
    if guess is None and np.any(st.free) and model.cfg.numerics.cold_start == "newton":
        cold = (np.zeros(npts), np.zeros(npts))
        fi0 = np.flatnonzero(st.free)
        cold[0][fi0], cold[1][fi0] = initial_guess(model, drive.sub(st.free))
        guess = cold
    if guess is not None and np.any(st.free):
        _newton_path(model, drive, guess, st)
    if np.any(st.free):
        _scan_path(model, drive, st)
    return _settle(model, drive, st, prescribed)


# --------------------------------------------------------------------------- flapping frequency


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
    p_ref = evaluate_cycle(model, f_ref, d.mu, om, v)[0].flap_drive_w
    c = np.maximum(p_ref, 1e-12) / w_ref**3
    s_ = d.flap_slope_nm_s
    w = (-s_ + np.sqrt(s_ * s_ + 4.0 * c * d.flap_torque_nm)) / (2.0 * c)
    f_max = d.flap_max_hz
    return np.asarray(np.clip(w / (2.0 * np.pi), 0.05 * f_max, 0.95 * f_max))


def _bracket_flap(
    model: Model, drive: Drive, warm: tuple[FloatArray, FloatArray] | None
) -> tuple[FloatArray, StatusArray, FloatArray, FloatArray]:
    """f where the flap motor meets its load, by bracketing (the reference path).

    f solves T0 - slope 2 pi f = P_drive(f) / (2 pi f) with the rotor equilibrium (Omega, v_i)
    solved at every trial f, by scipy's bracketing root finder on (0, f_max), f_max the
    crank's no-load frequency. Returns (f [Hz], status, Omega, v_i) per point.
    """
    n = drive.f.size
    t0, slope, f_max = drive.flap_torque_nm, drive.flap_slope_nm_s, drive.flap_max_hz
    om_w = np.zeros(n) if warm is None else warm[0].copy()
    v_w = np.zeros(n) if warm is None else warm[1].copy()
    have = {"warm": warm is not None}

    def g(f: FloatArray, idx_f: FloatArray) -> FloatArray:
        idx = idx_f.astype(int)
        w0 = (om_w[idx], v_w[idx]) if have["warm"] else None
        eq = _solve_given_f(model, drive.sub(idx).given_f(f), guess=w0)
        om_w[idx], v_w[idx] = eq.omega, eq.v_i
        return crank_residual(t0[idx], slope[idx], f, eq.loads.flap_drive_w)

    act = np.arange(n)
    g(f_max * 0.5, act.astype(float))  # warm the equilibrium near the answer
    have["warm"] = True
    root = refine(
        g,
        1e-4 * f_max,
        f_max * (1.0 - 1e-9),
        (act.astype(float),),
        xatol=model.cfg.numerics.flap_xtol_hz,
        xrtol=1e-12,
    )
    bad = ~root.converged
    lo_neg = root.f_bracket[0] < 0
    # flagged points keep definite values: a stalled crank stands (f = 0); a crank the
    # air drives past the motor is reported at the motor's no-load speed
    fallback = np.where(lo_neg, 0.0, f_max)
    f = np.where(root.converged & np.isfinite(root.x), root.x, fallback)
    status = first_failure(
        where_failed(bad & lo_neg, Status.FLAP_MOTOR_STALLS),
        where_failed(bad & ~lo_neg, Status.FLAP_DRIVEN_BY_AIR),
    )
    return f, status, om_w, v_w


def _newton_with_f(model: Model, drive: Drive, guess: Guess | None) -> tuple[Any, ...]:
    """Newton on (Omega, v_i, f) for the load-driven points ``drive`` (warm- or
    cold-started), once more from the given-f equilibrium at Newton's last f where it fails
    (the rotor's balance can be non-monotone, e.g. where flapping drives a passive rotor).
    Returns (Omega, v_i, f, converged)."""
    if guess is not None:
        o0, v0 = guess[0], guess[1]
        f0 = guess[2] if len(guess) > 2 else _flap_guess(model, drive, o0, v0)
        f0 = np.where(np.isfinite(f0) & (f0 > 0), f0, _flap_guess(model, drive, o0, v0))
    else:
        o0, v0 = initial_guess(model, dataclasses.replace(drive, f=_flap_reference(drive)))
        f0 = _flap_guess(model, drive, o0, v0)
        o0, v0 = initial_guess(model, dataclasses.replace(drive, f=f0))
    o_n, v_n, f_n, c_n, _ = _newton_equilibrium(model, drive, o0, v0, f0)
    if not np.all(c_n):
        b = np.flatnonzero(~c_n)
        d_b = drive.sub(b)
        f_b = np.where(np.isfinite(f_n[b]), f_n[b], f0[b])
        eq_b = _solve_given_f(model, d_b.given_f(f_b))
        o_b, v_b, f_b2, c_b, _ = _newton_equilibrium(model, d_b, eq_b.omega, eq_b.v_i, f_b)
        o_n[b], v_n[b], f_n[b], c_n[b] = o_b, v_b, f_b2, c_b
    return o_n, v_n, f_n, c_n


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
    if not np.any(load):
        return _solve_given_f(model, drive, None if guess is None else (guess[0], guess[1]))
    n = drive.f.size
    f = drive.f.astype(float).copy()
    why = np.zeros(n, STATUS_DTYPE)
    om_w, v_w = np.zeros(n), np.zeros(n)
    solved = np.zeros(n, bool)
    newton = guess is not None or model.cfg.numerics.cold_start == "newton"
    cand = load & ~np.isfinite(drive.omega_prescribed)
    if newton and np.any(cand):
        idx = np.flatnonzero(cand)
        g_idx = None if guess is None else tuple(g[idx] for g in guess)
        o_n, v_n, f_n, c_n = _newton_with_f(model, drive.sub(idx), g_idx)
        om_w[idx], v_w[idx] = o_n, v_n
        f[idx[c_n]] = f_n[c_n]
        solved[idx[c_n]] = True
    rest = load & ~solved
    if np.any(rest):
        warm = (om_w[rest], v_w[rest]) if newton else None
        f_r, why_r, o_r, v_r = _bracket_flap(model, drive.sub(rest), warm)
        f[rest], why[rest] = f_r, why_r
        om_w[rest], v_w[rest] = o_r, v_r
    given = drive.given_f(f)
    final: Guess | None = None
    if newton:
        if guess is not None:
            g_o, g_v = guess[0].astype(float).copy(), guess[1].astype(float).copy()
        else:
            g_o, g_v = np.zeros(n), np.zeros(n)
            other = ~load
            if np.any(other):
                g_o[other], g_v[other] = initial_guess(model, given.sub(other))
        g_o[load], g_v[load] = om_w[load], v_w[load]
        final = (g_o, g_v)
    eq = _solve_given_f(model, given, final)
    return dataclasses.replace(eq, status=first_failure(eq.status, why))
