"""The load-driven flapping frequency, solved with the rotor equilibrium, and
:func:`solve_equilibrium`, the entry point of every equilibrium solve."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from hfwr.equilibrium.rotor import (
    exact_jacobian,
    initial_guess,
    newton_equilibrium,
    solve_given_f,
)
from hfwr.equilibrium.state import Drive, Equilibrium, Guess, SolveRecord, WarmStart
from hfwr.loads import evaluate_cycle
from hfwr.physics.balance import crank_residual
from hfwr.readings import Model
from hfwr.solvers import refine
from hfwr.status import STATUS_DTYPE, Status, first_failure, where_failed

__all__ = ["solve_equilibrium"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int_]
StatusArray = NDArray[np.int8]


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
        w0 = WarmStart(om_w[idx], v_w[idx]) if have["warm"] else None
        eq = solve_given_f(model, drive.sub(idx).given_f(f), w0)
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


def _start_with_f(
    model: Model, drive: Drive, warm: WarmStart | None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(Omega, v_i, f) to start Newton on three unknowns: the warm start (its f where it is a
    positive number, else the one-evaluation guess of :func:`_flap_guess`), or cold from
    Eq 18's f."""
    if warm is None:
        o0, v0 = initial_guess(model, dataclasses.replace(drive, f=_flap_reference(drive)))
        f0 = _flap_guess(model, drive, o0, v0)
        o0, v0 = initial_guess(model, dataclasses.replace(drive, f=f0))
        return o0, v0, f0
    o0, v0 = warm.omega, warm.v_i
    f0 = np.full(o0.shape, np.nan) if warm.f is None else np.asarray(warm.f, float).copy()
    bad = np.flatnonzero(~(np.isfinite(f0) & (f0 > 0)))
    if bad.size:
        f0[bad] = _flap_guess(model, drive.sub(bad), o0[bad], v0[bad])
    return o0, v0, f0


def _newton_with_f(
    model: Model, drive: Drive, warm: WarmStart | None
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray, FloatArray]:
    """Newton on (Omega, v_i, f) for the load-driven points ``drive`` (warm- or
    cold-started). With exact derivatives (:func:`hfwr.equilibrium.rotor.exact_jacobian`)
    one Newton, and the points it cannot settle on the path they had before them
    (:func:`_newton_retried`, finite differences and Broyden, a warm start's record carrying
    its Jacobian), so that they reach the bracketing of f as they did. Returns (Omega, v_i, f,
    converged, Jacobian)."""
    o0, v0, f0 = _start_with_f(model, drive, warm)
    jac0 = None if warm is None or warm.record is None else warm.record.newton_jacobian()
    if not exact_jacobian(model):
        return _newton_retried(model, drive, o0, v0, f0, jac0)
    res = newton_equilibrium(model, drive, o0, v0, f0)
    o_n, v_n, f_n = res.x[0].copy(), res.x[1].copy(), res.x[2].copy()
    c_n, jac = res.converged.copy(), res.jacobian.copy()
    b = np.flatnonzero(~c_n)
    if b.size:
        j_b = None if jac0 is None else jac0[:, :, b]
        o_n[b], v_n[b], f_n[b], c_n[b], jac[:, :, b] = _newton_retried(
            model, drive.sub(b), o0[b], v0[b], f0[b], j_b
        )
    jac[:, :, ~c_n] = np.nan
    return o_n, v_n, f_n, c_n, jac


def _newton_retried(
    model: Model,
    drive: Drive,
    o0: FloatArray,
    v0: FloatArray,
    f0: FloatArray,
    jac0: FloatArray | None,
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray, FloatArray]:
    """Newton on (Omega, v_i, f) by finite differences and Broyden updates from (o0, v0, f0)
    (``jac0``: a neighbour's Jacobian), once more from the given-f equilibrium at Newton's
    last f where it fails (the rotor's balance can be non-monotone, e.g. where flapping drives
    a passive rotor). Returns (Omega, v_i, f, converged, Jacobian)."""
    res = newton_equilibrium(model, drive, o0, v0, f0, jac0=jac0, exact=False)
    o_n, v_n, f_n = res.x[0].copy(), res.x[1].copy(), res.x[2].copy()
    c_n, jac = res.converged.copy(), res.jacobian.copy()
    if not np.all(c_n):
        b = np.flatnonzero(~c_n)
        d_b = drive.sub(b)
        f_b = np.where(np.isfinite(f_n[b]), f_n[b], f0[b])
        eq_b = solve_given_f(model, d_b.given_f(f_b))
        r_b = newton_equilibrium(model, d_b, eq_b.omega, eq_b.v_i, f_b, exact=False)
        o_n[b], v_n[b], f_n[b], c_n[b] = r_b.x[0], r_b.x[1], r_b.x[2], r_b.converged
        jac[:, :, b] = r_b.jacobian
    jac[:, :, ~c_n] = np.nan
    return o_n, v_n, f_n, c_n, jac


def solve_equilibrium(
    model: Model,
    drive: Drive,
    guess: Guess | WarmStart | None = None,
    detail: bool = False,
) -> Equilibrium:
    """Rotation speed, inflow and, where it follows from the flap motor's load, the flapping
    frequency, for each point.

    Where drive.flap_torque_nm > 0, f is solved with (Omega, v_i): one Newton on all three
    (warm- or cold-started), bracketing on f around the equilibrium where Newton fails (or
    under numerics.cold_start = "bracket" without a guess). The final state is always the
    given-f equilibrium at that f (Newton's (Omega, v_i) where it converged on all three), so
    the spin-up rule and every closure apply unchanged. ``guess`` is (Omega, v_i),
    (Omega, v_i, f) or a :class:`WarmStart` (a solved neighbour's, for a continuation);
    ``detail`` adds the loads' histories (``Equilibrium.detail``).
    """
    warm = None if guess is None else WarmStart.of(guess)
    load = drive.flap_from_load
    if not np.any(load):
        return solve_given_f(model, drive, warm, detail)
    n = drive.f.size
    f = drive.f.astype(float).copy()
    why = np.zeros(n, STATUS_DTYPE)
    om_w, v_w = np.zeros(n), np.zeros(n)
    solved = np.zeros(n, bool)
    jac_f = SolveRecord.empty(n).newton_jacobian()
    newton = warm is not None or model.cfg.numerics.cold_start == "newton"
    cand = load & ~np.isfinite(drive.omega_prescribed)
    if newton and np.any(cand):
        idx = np.flatnonzero(cand)
        w_idx = None if warm is None else warm.sub(idx)
        o_n, v_n, f_n, c_n, j_n = _newton_with_f(model, drive.sub(idx), w_idx)
        bad = np.flatnonzero(~c_n)
        if bad.size and w_idx is not None and w_idx.record is not None:
            # as without continuation: from the start the point would have had, or cold
            retry = None if w_idx.retry is None else w_idx.retry.sub(bad)
            o_b, v_b, f_b, c_b, j_b = _newton_with_f(model, drive.sub(idx[bad]), retry)
            o_n[bad], v_n[bad], f_n[bad], c_n[bad], j_n[:, :, bad] = o_b, v_b, f_b, c_b, j_b
        om_w[idx], v_w[idx] = o_n, v_n
        f[idx[c_n]] = f_n[c_n]
        solved[idx[c_n]] = True
        jac_f[:, :, idx] = j_n
    rest = load & ~solved
    if np.any(rest):
        warm_r = (om_w[rest], v_w[rest]) if newton else None
        f_r, why_r, o_r, v_r = _bracket_flap(model, drive.sub(rest), warm_r)
        f[rest], why[rest] = f_r, why_r
        om_w[rest], v_w[rest] = o_r, v_r
    given = drive.given_f(f)
    final: WarmStart | None = None
    if newton:
        final = _final_start(model, given, warm, load, om_w, v_w, solved, jac_f)
    eq = solve_given_f(model, given, final, detail)
    return dataclasses.replace(eq, status=first_failure(eq.status, why))


def _final_start(
    model: Model,
    given: Drive,
    warm: WarmStart | None,
    load: BoolArray,
    om_w: FloatArray,
    v_w: FloatArray,
    solved: BoolArray,
    jac_f: FloatArray,
) -> WarmStart:
    """The start of the final given-f solve: the load-driven points at their (Omega, v_i),
    the others at the warm start, or cold (:func:`initial_guess`). From a neighbour's record
    the three-unknown Newton's Jacobian goes with it where it converged (the final Newton then
    polishes (Omega, v_i) at that f in one evaluation instead of a finite-difference start);
    the screen's record stays the neighbour's, and where the polish fails Newton starts again
    from the same point without the carried Jacobian."""
    n = given.f.size
    if warm is not None:
        g_o, g_v = warm.omega.astype(float).copy(), warm.v_i.astype(float).copy()
    else:
        g_o, g_v = np.zeros(n), np.zeros(n)
        other = ~load
        if np.any(other):
            g_o[other], g_v[other] = initial_guess(model, given.sub(other))
    g_o[load], g_v[load] = om_w[load], v_w[load]
    base = SolveRecord.empty(n) if warm is None or warm.record is None else warm.record
    jac = base.jacobian.copy()
    jac[solved] = np.moveaxis(jac_f, -1, 0)[solved]
    if warm is None or warm.record is None:
        # without a neighbour, exactly as before continuation: a finite-difference start
        return WarmStart(g_o, g_v)
    record = SolveRecord(jac, base.drag_like, base.screen_age)
    return WarmStart(g_o, g_v, None, record, WarmStart(g_o.copy(), g_v.copy()))
