"""The spin-up screen of a Newton root, and where a continuation may skip it.

The spin-up rule (docs/model.md, "Rotation speed"): the rotor starts from rest and settles at
the *first* crossing of h(Omega) = M_avail(Omega) - Q(Omega). Newton finds *a* root; the
screen checks h > 0 at 1/4, 1/2 and 3/4 of it (v_i scaled with Omega), and points that fail go
to the bracketing scan, which finds the first crossing exactly.

Why the screen can be skipped where the torque is drag-like. M_avail falls with Omega (the
motor line M - s Omega and the cap P / Omega both do). If Q is convex on [0, Omega*] and
Q(0) <= Q(Omega*), then Q lies below its chord, Q(Omega) <= max(Q(0), Q(Omega*)) = Q(Omega*) =
M_avail(Omega*) <= M_avail(Omega), so h >= 0 below the root: no earlier crossing. A rotating
wing that does not flap has exactly Q = q Omega^2 (beta* does not change with Omega when v_i
scales with it), and the screen's four values Q(Omega*/4), Q(Omega*/2), Q(3 Omega*/4),
Q(Omega*) = M_avail(Omega*) test the same shape on every point: positive, increasing and with
non-decreasing differences (``drag_like``). Flapping makes Q(0) negative (the wing propels the
rotor, as the ratio goes to 1) and the C_L jumps of the polar put kinks and steps into Q; both
break the test, and then every point is screened.

The branch of a continuation can change only where (a) the neighbour's torque was not
drag-like (flapping-driven rotors near ratio 1, a polar jump inside the stroke), (b) the
neighbour was not settled by Newton (the local bracket of a jump, the scan, a stall), (c) the
rotation motor is off (a passive rotor) or its torque line is within 20 % of zero at the start
(the DC motor's overrun), or (d) the screen is :data:`SCREEN_EVERY` steps old. Everywhere else
a warm-started point skips the screen and inherits its neighbour's verdict.

A root where h rises through zero (dh/dOmega > 0 along the inflow's balance, read off the
exact Jacobian Newton used: :func:`rises`) is never the first crossing: h is positive at rest
(else the rotor stalls) and negative just below that root, so it fell through zero before.
Such a root (an unstable equilibrium next to a fold of h, e.g. near ratio 1, where two roots
can lie within 0.1 % of each other and the screen's three speeds miss the dip between them)
fails the screen without an evaluation.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hfwr.equilibrium.state import Drive, SolveRecord
from hfwr.loads import evaluate_cycle
from hfwr.readings import Model

__all__ = ["SCREEN_EVERY", "SCREEN_FRACTIONS", "needs_screen", "rises", "spin_up_screen"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: fractions of the Newton root where the screen evaluates h
SCREEN_FRACTIONS = np.array([0.25, 0.5, 0.75])

#: a skipped screen is measured again after this many continuation steps
SCREEN_EVERY = 4

#: the DC torque line's share of its value at rest below which overrun is near
OVERRUN_NEAR = 0.2


def spin_up_screen(
    model: Model, drive: Drive, omega: FloatArray, v_i: FloatArray, friction: float
) -> tuple[BoolArray, BoolArray]:
    """(passes, drag_like) of Newton roots ``omega`` [rad/s] with inflow ``v_i`` [m/s].

    ``passes``: h = M_avail - Q > 0 at 1/4, 1/2 and 3/4 of the root (v_i scaled with
    Omega, not re-solved; one batch of three evaluations per point). ``drag_like``: passes,
    and Q at those speeds and M_avail at the root (= Q there) are positive, increasing and
    convex (non-decreasing differences): the shape that proves no earlier crossing (module
    docstring).
    """
    fr = SCREEN_FRACTIONS
    n = omega.size
    om = (omega[:, None] * fr[None, :]).ravel()
    v = (v_i[:, None] * fr[None, :]).ravel()
    rep = drive.repeat(fr.size)
    q = evaluate_cycle(model, rep.f, rep.mu, om, v)[0].torque_nm
    h = rep.balance(om, friction, q).reshape(n, fr.size)
    passes = np.asarray(np.all(h > 0.0, axis=1))
    q_all = np.concatenate([q.reshape(n, fr.size), drive.available(omega, friction)[:, None]], 1)
    dq = np.diff(q_all, axis=1)
    drag = (q_all[:, 0] > 0.0) & np.all(dq > 0.0, axis=1) & np.all(np.diff(dq, axis=1) >= 0, 1)
    return passes, np.asarray(passes & drag)


def needs_screen(drive: Drive, omega0: FloatArray, record: SolveRecord | None) -> BoolArray:
    """Where a warm-started Newton root must be screened: everywhere without a neighbour's
    record, else where its branch can change (module docstring, (a)-(d)); ``omega0`` [rad/s]
    is the start."""
    n = omega0.size
    if record is None:
        return np.ones(n, bool)
    motor = drive.torque_fit_nm
    line = motor - drive.torque_slope_nm_s * omega0
    overrun_near = (drive.torque_slope_nm_s > 0) & (line < OVERRUN_NEAR * motor)
    # drag_like holds only where the neighbour was settled by Newton and screened (or carried)
    safe = record.drag_like & (record.screen_age < SCREEN_EVERY - 1)
    return np.asarray(~safe | (motor <= 0.0) | overrun_near)


def rises(jacobian: FloatArray) -> BoolArray:
    """Where h = M_avail - Q rises through its root: dh/dOmega > 0 with v_i on its momentum
    balance, J00 - J01 J10 / J11 from the (torque, momentum) rows and (Omega, v_i) columns of
    Newton's Jacobian (3, 3, m) (J00 alone where v_i is inert: identity row and column)."""
    j = np.asarray(jacobian, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = j[0, 0] - j[0, 1] * j[1, 0] / j[1, 1]
    return np.asarray(np.isfinite(slope) & (slope > 0.0))
