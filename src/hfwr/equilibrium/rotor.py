"""Induced velocity and rotation speed at a given flapping frequency, for many points.

Closures (docs/model.md, "Rotation speed" and "Induced velocity"):

- induced velocity (``model.inflow``): uniform momentum theory, T = 2 rho A v_i |v_i| with T
  the cycle-mean vertical force of all wings, solved together with the thrust it produces; or
  none.
- rotation speed: the rotation motor delivers the Eq 18 torque M unless M Omega would exceed
  eta P_rot (Eq 17); then it delivers eta P_rot / Omega ("power" closure). Omega is where this
  equals the cycle-mean aerodynamic torque plus friction. At Thr_rot = 0 the motor is off and
  the rotor turns passively: the aerodynamic torque alone must vanish ("passive").

Paths: a warm- or cold-started Newton (:func:`hfwr.solvers.newton_broyden`) whose root is
kept where the spin-up screen allows (:mod:`hfwr.equilibrium.screen`); a local bracket where
Newton stops near a balance it cannot settle; the spin-up scan (first crossing from rest)
everywhere else.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.equilibrium.inflow import InflowSolution, newton_inflow, solve_inflow
from hfwr.equilibrium.screen import needs_screen, rises, spin_up_screen
from hfwr.equilibrium.state import N_UNKNOWNS, Drive, Equilibrium, SolveRecord, WarmStart
from hfwr.loads import (
    CycleDetail,
    cycle_detail,
    evaluate_cycle,
    evaluate_cycle_tangents,
)
from hfwr.physics.balance import torque_residual
from hfwr.readings import Model
from hfwr.solvers import (
    NewtonResult,
    first_crossing,
    local_root,
    newton_broyden,
)
from hfwr.status import STATUS_DTYPE, Status, first_failure, where_failed

__all__ = [
    "InflowSolution",
    "equilibrium_residuals",
    "exact_jacobian",
    "initial_guess",
    "newton_equilibrium",
    "solve_given_f",
    "solve_inflow",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int_]
StatusArray = NDArray[np.int8]


def _f64(a: Any) -> FloatArray:
    return np.atleast_1d(np.asarray(a, dtype=float))


# --------------------------------------------------------------------------- Newton


def _inert_identity(jac: FloatArray, live: BoolArray) -> FloatArray:
    """A carried Jacobian with an identity row and column for every unknown that is not live
    here (a neighbour may have solved for it)."""
    j = jac.copy()
    for u in range(N_UNKNOWNS):
        dead = ~live[u]
        j[u, :, dead] = 0.0
        j[:, u, dead] = 0.0
        j[u, u, dead] = 1.0
    return j


def exact_jacobian(model: Model) -> bool:
    """Whether Newton takes the residuals' exact Jacobian from the cycle evaluation's tangents
    (:func:`hfwr.loads.evaluate_cycle_tangents`, one evaluation per iteration): every polar,
    flap-inertia reading, inflow and motor model, but not the unsteady terms (issue 13:
    ``aero.rotational_circulation``, ``aero.added_mass``), which the tangents do not carry,
    nor the reference path (``numerics.cold_start = "bracket"``, kept as it was); there Newton
    takes finite differences and Broyden updates."""
    aero = model.cfg.aero
    reference = model.cfg.numerics.cold_start == "bracket"
    return not (reference or aero.rotational_circulation or aero.added_mass)


def equilibrium_residuals(
    model: Model, drive: Drive, x: FloatArray, jacobian: bool = False
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """The residuals (3, m) of the equilibrium Newton at x = (Omega [rad/s], v_i [m/s], f [Hz])
    (3, m): torque balance [N m], momentum inflow [N] and crank balance [N m] (0 where f is
    given), the scale (3, m) each is judged by, and with ``jacobian`` their exact Jacobian
    (3, 3, m), ``jac[i, j]`` = d r_i / d x_j, from the same evaluation
    (:func:`hfwr.loads.evaluate_cycle_tangents`; None without)."""
    friction = model.cfg.motors.friction_torque_nm
    if jacobian:
        loads, tan = evaluate_cycle_tangents(model, x[2], drive.mu, x[0], x[1])
    else:
        loads = evaluate_cycle(model, x[2], drive.mu, x[0], x[1])[0]
    q, t = loads.torque_nm, loads.thrust_n
    r_torque = drive.balance(x[0], friction, q)
    r = np.stack(
        [r_torque, model.inflow.residual(t, x[1]), drive.crank(x[2], loads.flap_drive_w)]
    )
    scale = np.stack(
        [
            np.maximum(np.abs(r_torque + q) + np.abs(q), 1e-12),
            np.maximum(np.abs(t), 1e-12),
            np.abs(drive.flap_torque_nm) + 1e-12,
        ]
    )
    if not jacobian:
        return r, scale, None
    jac = np.stack(
        [
            drive.balance_tangents(x[0], tan.torque_nm),
            model.inflow.residual_tangents(tan.thrust_n, x[1]),
            drive.crank_tangents(x[2], loads.flap_drive_w, tan.flap_drive_w),
        ]
    )
    return r, scale, jac


def newton_equilibrium(
    model: Model,
    drive: Drive,
    omega0: FloatArray,
    v0: FloatArray,
    f0: FloatArray | None = None,
    jac0: FloatArray | None = None,
    maxiter: int = 30,
    exact: bool | None = None,
) -> NewtonResult:
    """Warm-started Newton on (Omega, v_i, f): torque balance, momentum inflow and, where the
    flapping frequency follows from the flap motor's load (drive.flap_torque_nm > 0), the
    crank's torque balance, all together (:func:`hfwr.solvers.newton_broyden`). Elsewhere f
    stays drive.f, and v_i stays 0 where the inflow is not solved (inert unknowns).

    Steps are limited to 30 %, Omega kept in [0, omega_max] (a root at Omega = 0 is not
    accepted) and f inside the crank's speed range. With ``exact`` (default:
    :func:`exact_jacobian`) every iterate takes the residuals' exact Jacobian from the same
    evaluation (:func:`hfwr.loads.evaluate_cycle_tangents`); otherwise finite differences at
    the first iterate and Broyden updates, ``jac0`` (3, 3, n): a neighbour's Jacobian to start
    from (no finite differences where it is finite). Returns the
    :class:`hfwr.solvers.NewtonResult` with rows (Omega, v_i, f); points that fail go back to
    the bracketing solvers.
    """
    cfg = model.cfg
    nm = cfg.numerics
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
    live = np.stack([np.ones(n, bool), np.full(n, solved_v), load])

    def fun(x: FloatArray, idx: IntArray) -> tuple[FloatArray, FloatArray]:
        r, scale, _ = equilibrium_residuals(model, drive.sub(idx), x)
        return r, scale

    def fun_jac(x: FloatArray, idx: IntArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        r, scale, jac = equilibrium_residuals(model, drive.sub(idx), x, jacobian=True)
        assert jac is not None
        return r, scale, jac

    return newton_broyden(
        fun,
        x0,
        live=live,
        lower=np.stack([np.zeros(n), np.full(n, -np.inf), f_lo]),
        upper=np.stack([np.full(n, nm.omega_max_rad_s), np.full(n, np.inf), f_hi]),
        xtol=[nm.omega_xtol_rad_s, nm.inflow_xtol_m_s, nm.flap_xtol_hz],
        fd_rel=[1e-6, 1e-6, 1e-7],
        fd_floor=[1.0, 0.1, 1.0],
        step_frac=0.3,
        step_floor=[1.0, 0.1, 0.5],
        interior_rows=(0,),
        maxiter=maxiter,
        jac0=None if jac0 is None else _inert_identity(jac0, live),
        exact=fun_jac if (exact_jacobian(model) if exact is None else exact) else None,
    )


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


# --------------------------------------------------------------------------- rotation speed


@dataclass
class _Solve:
    """The state of a given-f solve, per point (filled by its paths)."""

    omega: FloatArray
    conv: BoolArray
    nit: IntArray
    status: StatusArray
    free: BoolArray  # Omega still to be solved
    record: SolveRecord
    v_newton: FloatArray | None = None  # v_i where Newton converged (NaN elsewhere)
    # (v_i, converged) of every inflow the bracketing paths solved, by (Omega, f, mu)
    inflows: dict[tuple[float, float, float], tuple[float, bool]] = field(default_factory=dict)
    hint: FloatArray | None = None  # Newton's last Omega, where the scan looks first
    # points on the path they had before exact derivatives (their brackets solve v_i by
    # bracketing, as then): all under the reference path, those exact Newton cannot settle
    reference: BoolArray | None = None


def _torque_balance(
    model: Model,
    friction: float,
    inflows: dict[tuple[float, float, float], tuple[float, bool]],
    fast: bool,
) -> Any:
    """h(Omega, f, mu, M, P_limit, slope) = M_avail - Q at the momentum v_i of that Omega;
    every v_i it solves is kept in ``inflows`` (the final loads need the one at the root).
    With ``fast`` v_i is solved by :func:`hfwr.equilibrium.inflow.newton_inflow` (exact
    derivatives), which gives Q at its root with it; else by the bracketing
    :func:`hfwr.equilibrium.inflow.solve_inflow` and one more evaluation."""

    def h(
        om: FloatArray,
        f_: FloatArray,
        mu_: FloatArray,
        m_: FloatArray,
        p_: FloatArray,
        s_: FloatArray,
    ) -> FloatArray:
        if fast:
            inflow, loads = newton_inflow(model, f_, mu_, om)
            q = loads.torque_nm
        else:
            inflow = solve_inflow(model, f_, mu_, om)
            q = evaluate_cycle(model, f_, mu_, om, inflow.v_i)[0].torque_nm
        for key, v, c in zip(
            zip(om, f_, mu_, strict=True), inflow.v_i, inflow.converged, strict=True
        ):
            inflows[(float(key[0]), float(key[1]), float(key[2]))] = (float(v), bool(c))
        return torque_residual(m_, s_, p_, om, friction, q)

    return h


def _balance_args(d: Drive) -> tuple[FloatArray, ...]:
    return (d.f, d.mu, d.torque_fit_nm, d.power_limit_w, d.torque_slope_nm_s)


#: Newton iterations from a solved neighbour (a cold start has 30): a warm start converges in
#: under ten, so one still going after 15 is stuck on a balance it cannot settle (a C_L jump)
WARM_MAXITER = 15

#: the same with exact derivatives: from a neighbour they converge in 3-4 iterations (the (b)
#: benchmark grid: 98 % of the points), so one still going after 6 is wandering across the
#: steps C_L jumps put into the balance, where it can settle on a later crossing than the
#: first; it is solved again as without continuation
WARM_MAXITER_EXACT = 6


def _run_newton(
    model: Model, d_n: Drive, w: WarmStart
) -> tuple[FloatArray, FloatArray, BoolArray, IntArray, FloatArray, BoolArray, BoolArray]:
    """Newton from ``w`` (:data:`WARM_MAXITER` iterations from a neighbour's record), and
    where that fails as without continuation: from ``w.retry`` (or cold). Returns (Omega,
    v_i, converged, iterations, Jacobian (3, 3, m), retried, reference) of every point.

    With exact derivatives (:func:`exact_jacobian`) each iteration is one evaluation. A point
    they cannot settle (no exact root: a C_L jump) is solved on the path it had before them
    (``reference``): finite differences and Broyden from the start it would have had without
    continuation, so that its local bracket starts where it did and lands where it did."""
    m = w.omega.size
    exact = exact_jacobian(model)
    reference = np.zeros(m, bool)
    if w.record is None:
        res = newton_equilibrium(model, d_n, w.omega, w.v_i)
        o_n, v_n, c_n = res.x[0].copy(), res.x[1].copy(), res.converged.copy()
        it_n, jac = res.iterations.copy(), res.jacobian.copy()
        bad = np.flatnonzero(~c_n) if exact else np.zeros(0, int)
        retried = np.zeros(m, bool)
        o0, v0 = w.omega[bad], w.v_i[bad]
    else:
        jac0 = None if exact else w.record.newton_jacobian()
        maxiter = WARM_MAXITER_EXACT if exact else WARM_MAXITER
        res = newton_equilibrium(model, d_n, w.omega, w.v_i, jac0=jac0, maxiter=maxiter)
        o_n, v_n, c_n = res.x[0].copy(), res.x[1].copy(), res.converged.copy()
        it_n, jac = res.iterations.copy(), res.jacobian.copy()
        bad = np.flatnonzero(~c_n)
        retried = ~res.converged
        if w.retry is None:
            o0, v0 = initial_guess(model, d_n.sub(bad)) if bad.size else (np.zeros(0), np.zeros(0))
        else:
            o0, v0 = w.retry.omega[bad], w.retry.v_i[bad]
    if bad.size:
        r_b = newton_equilibrium(model, d_n.sub(bad), o0, v0, exact=False)
        o_n[bad], v_n[bad], c_n[bad] = r_b.x[0], r_b.x[1], r_b.converged
        it_n[bad], jac[:, :, bad] = r_b.iterations, r_b.jacobian
        reference[bad] = exact
    return o_n, v_n, c_n, it_n, jac, retried, reference


def _newton_path(model: Model, drive: Drive, warm: WarmStart, st: _Solve) -> None:
    """Newton from the warm start; a root it settles is kept if no earlier crossing shows (the
    spin-up screen, where :func:`hfwr.equilibrium.screen.needs_screen` asks for it).

    Where Newton stopped near a balance it cannot settle (a polar whose C_L jumps leaves no
    exact root), bracket locally around its last Omega where no earlier crossing shows and h
    changes sign within +-2 %, instead of the full scan.
    """
    friction = model.cfg.motors.friction_torque_nm
    fi = np.flatnonzero(st.free)
    d_n = drive.sub(st.free)
    w = warm.sub(fi)
    o_n, v_n, c_n, it_n, jac, retried, reference = _run_newton(model, d_n, w)
    st.reference = np.zeros(st.omega.size, bool)
    st.reference[fi] = reference
    m = fi.size
    screen = needs_screen(d_n, w.omega, w.record) | ~c_n | retried
    screened = np.ones(m, bool)
    drag = np.zeros(m, bool) if w.record is None else w.record.drag_like.copy()
    age = np.zeros(m, int) if w.record is None else w.record.screen_age + 1
    if np.any(screen):
        screened[screen], drag[screen] = spin_up_screen(
            model, d_n.sub(screen), o_n[screen], v_n[screen], friction
        )
        age[screen] = 0
    if exact_jacobian(model):
        # a root where h rises is not the first crossing (screen module docstring)
        up = c_n & ~reference & rises(jac)
        screened &= ~up
        drag &= ~up
    c_n &= screened
    jac[:, :, ~c_n] = np.nan
    st.record.jacobian[fi] = np.moveaxis(jac, -1, 0)
    st.record.drag_like[fi] = drag & c_n
    st.record.screen_age[fi] = age
    st.omega[fi[c_n]] = o_n[c_n]
    st.nit[fi] = it_n
    st.v_newton = np.full(st.omega.size, np.nan)
    st.v_newton[fi[c_n]] = v_n[c_n]
    st.free = st.free.copy()
    st.free[fi[c_n]] = False
    st.hint = np.full(st.omega.size, np.inf)
    st.hint[fi] = np.where((o_n > 0.0) & np.isfinite(o_n), o_n, np.inf)
    near = np.flatnonzero(~c_n & screened & (o_n > 0.0) & np.isfinite(o_n))
    if near.size:
        root, found, it = local_root(
            _torque_balance(model, friction, st.inflows, fast=False),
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
    by a geometric scan from near zero (:func:`hfwr.solvers.first_crossing`). v_i at each
    trial Omega by Newton with exact derivatives where available, by bracketing on the
    reference path and for the points on it (``st.reference``)."""
    nm = model.cfg.numerics
    om_max = nm.omega_max_rad_s
    grid = om_max * nm.omega_scan_ratio ** -np.arange(nm.omega_scan_points - 1, -1, -1, dtype=float)
    ref = np.zeros(st.omega.size, bool) if st.reference is None else st.reference
    exact = exact_jacobian(model)
    parts = [(st.free & ~ref, True), (st.free & ref, False)] if exact else [(st.free, False)]
    for part, fast in parts:
        if not np.any(part):
            continue
        cr = first_crossing(
            _torque_balance(model, model.cfg.motors.friction_torque_nm, st.inflows, fast),
            grid,
            _balance_args(drive.sub(part)),
            xatol=nm.omega_xtol_rad_s,
            hint=None if st.hint is None else st.hint[part],
        )
        # stalled (h <= 0 at rest): Omega = 0; no crossing: reported at omega_max, failed
        st.omega[part] = cr.x
        st.conv[part] = cr.converged
        st.nit[part] = cr.iterations
        st.status[part] = first_failure(
            where_failed(cr.no_crossing, Status.NO_TORQUE_BALANCE),
            where_failed(~cr.converged & ~cr.no_crossing, Status.TORQUE_BALANCE_DIVERGED),
        )


def _final_inflow(model: Model, drive: Drive, st: _Solve) -> InflowSolution:
    """v_i at the solved Omega: Newton's where it converged (already consistent), the one the
    bracketing paths solved at that Omega (their roots are points they evaluated), solved
    elsewhere."""
    f, mu, omega = drive.f, drive.mu, st.omega
    n = omega.size
    v_all = (
        np.zeros(n) if st.v_newton is None else np.where(np.isfinite(st.v_newton), st.v_newton, 0)
    )
    conv_in = np.ones(n, bool)
    need = np.ones(n, bool) if st.v_newton is None else ~np.isfinite(st.v_newton)
    for i in np.flatnonzero(need):
        hit = st.inflows.get((float(omega[i]), float(f[i]), float(mu[i])))
        if hit is not None:
            v_all[i], conv_in[i] = hit
            need[i] = False
    if np.any(need):
        part = solve_inflow(model, f[need], mu[need], omega[need])
        v_all[need] = part.v_i
        conv_in[need] = part.converged
    return InflowSolution(v_all, conv_in, np.zeros(n, int))


def _settle(
    model: Model, drive: Drive, st: _Solve, prescribed: BoolArray, detail: bool
) -> Equilibrium:
    """Loads (with ``detail`` their histories too, in the same evaluation), motor torque,
    closure and the balance residual at the solved (Omega, v_i)."""
    friction = model.cfg.motors.friction_torque_nm
    omega, conv = st.omega, st.conv
    inflow = _final_inflow(model, drive, st)
    hist: CycleDetail | None = None
    if detail:
        hist = cycle_detail(model, drive.f, drive.mu, omega, inflow.v_i)
        loads = hist.loads
    else:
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
        detail=hist,
        record=st.record,
    )


def solve_given_f(
    model: Model, drive: Drive, warm: WarmStart | None = None, detail: bool = False
) -> Equilibrium:
    """Rotation speed and inflow for each point at its given f (torque balance with the
    energy cap).

    Omega solves M_avail(Omega) = Q_aero(Omega, v_i(Omega)) on [0, omega_max]. Where flapping
    drives the rotor the balance can have several roots; the rotor spins up from rest, so
    Omega is the first crossing (lowest stable equilibrium), found by a geometric scan and a
    bracketed refinement. If the motor cannot overcome the aerodynamic and friction torque at
    rest, Omega = 0 ("stalled"); if no balance exists below omega_max, the point is reported
    as failed with its status. ``warm`` (or ``numerics.cold_start = "newton"``) tries a
    warm-started Newton first and keeps its root only if no earlier crossing shows.
    ``detail``: the loads' histories too (:class:`hfwr.loads.CycleDetail`, same evaluation).
    """
    npts = drive.f.shape[0]
    prescribed = np.isfinite(drive.omega_prescribed)
    st = _Solve(
        omega=np.zeros(npts),
        conv=np.ones(npts, bool),
        nit=np.zeros(npts, int),
        status=np.zeros(npts, STATUS_DTYPE),
        free=~prescribed,
        record=SolveRecord.empty(npts),
    )
    st.omega[prescribed] = drive.omega_prescribed[prescribed]
    if warm is None and np.any(st.free) and model.cfg.numerics.cold_start == "newton":
        cold = (np.zeros(npts), np.zeros(npts))
        fi0 = np.flatnonzero(st.free)
        cold[0][fi0], cold[1][fi0] = initial_guess(model, drive.sub(st.free))
        warm = WarmStart(*cold)
    if warm is not None and np.any(st.free):
        _newton_path(model, drive, warm, st)
    if np.any(st.free):
        _scan_path(model, drive, st)
    return _settle(model, drive, st, prescribed, detail)
