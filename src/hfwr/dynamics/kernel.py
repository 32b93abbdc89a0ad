"""The compiled integrator of the simulated wing dynamics (issue 14): one loop over points,
steps and blade elements.

Each point is integrated on its own with classical fourth-order Runge-Kutta steps, in the
crank angle psi where the crank turns (dy/dpsi = f(y) / psi_dot: a revolution is a fixed
number of steps, and the Poincare section psi = 0 mod 2 pi is a step boundary), in time where
it stands. The pitch stops are unilateral contacts handled by event location:

- a free wing crossing a stop: the crossing is found by the secant method on the step's
  length (each trial an RK4 step from the step's start, so the state at the contact is as
  accurate as any step's end); there the impact law applies an impulse on the pitch only,
  phi_dot+ = -e phi_dot- (Newton's restitution), the other velocities changing as the mass
  matrix dictates; below ``stick_rate`` the impact is plastic and the wing sticks;
- a stuck wing (phi on the stop, phi_dot = 0) stays while the stop's reaction pushes (the
  reaction that holds it has the stop's sign); the sign change of the reaction is located by
  linear interpolation within the step, the step redone to it and the wing released.

Every energy flow is integrated with the state (the accumulators ``Y_*``), and the contacts'
impulses add their losses exactly, so a cycle's energy balance checks the integration.

No right-hand side is evaluated twice at one state and hinge state: the RK4 steps from one
state (a step, the secant's trials, a release's redone step) share their first stage k1; the
stop's reaction at a step's start is k1's by-product; the RHS at a stuck step's end, which
decides the release, is carried over as the next step's k1 (first same as last); the loads a
recording takes at a step boundary are that k1's too. What is carried is dy/dt with the
values ``_rhs`` returns (which do not depend on the variable of integration); k1 by psi is
formed from it by the same division as ``_rhs``'s, so the results are those of evaluating
every stage afresh, bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hfwr.dynamics.forces import (
    A_MB,
    A_MB_DPHI,
    A_MB_DPSI,
    A_MP,
    A_MP_DPHI,
    A_MP_DPSI,
    A_Q,
    A_Q_DPHI,
    A_Q_DPSI,
    A_T,
    A_T_DPHI,
    A_T_DPSI,
    aero_loads,
    dc_motor,
    fit_motor,
)
from hfwr.dynamics.mass import mass_matrix, potential_gradient
from hfwr.physics.aero.pitch_rates import pitch_rate_scalar
from hfwr.physics.kinematics import pitch_angle_scalar

__all__ = ["NREC", "NY", "integrate"]

FloatArray = NDArray[np.float64]
Info = tuple[float, float, float, float, float]

# state
Y_T, Y_PSI, Y_PSID, Y_PHI, Y_PHID, Y_OM = 0, 1, 2, 3, 4, 5
# accumulators (time integrals over the integration) [N s, N m s, J, s, rad]
Y_THRUST, Y_TORQUE, Y_FLAPAIR, Y_PEL_F, Y_PEL_R, Y_LOSS, Y_FRIC, Y_AERO = 6, 7, 8, 9, 10, 11, 12, 13
Y_DAMP, Y_STUCK_UP, Y_STUCK_DN, Y_OMEGA, Y_CRANKW, Y_ROTW, Y_CONTACT, Y_ROTTQ = (
    14, 15, 16, 17, 18, 19, 20, 21,
)
NY = 22
"""Length of the integrator's state vector: 6 degrees-of-freedom entries and 16 accumulators."""

# per-point parameters pp[p, :]
PP_CRANK, PP_FV, PP_FVB, PP_FRT, PP_FI0, PP_FKV, PP_FN, PP_FETA, PP_FQF = 0, 1, 2, 3, 4, 5, 6, 7, 8
PP_ROT, PP_RM, PP_RCAP, PP_RPEL, PP_RV, PP_RVB, PP_RRT, PP_RI0 = 9, 10, 11, 12, 13, 14, 15, 16
PP_RKV, PP_RN, PP_RETA, PP_RQF, PP_RPFREE, PP_HINGE, PP_VI, PP_PSIREST = (
    17, 18, 19, 20, 21, 22, 23, 24,
)
NPP = 25
CRANK_LOCKED, CRANK_MOTOR, CRANK_CONSTANT = 0, 1, 2
ROT_OFF, ROT_FIT, ROT_DC, ROT_CONSTANT = 0, 1, 2, 3

# shared dynamics constants d[:]
D_JC, D_JR, D_G, D_DAMP, D_REST, D_STICK, D_PHMIN, D_PHMAX = 0, 1, 2, 3, 4, 5, 6, 7
D_B0, D_BA, D_K, D_PERIODIC, D_FRIC_ROT, D_NW, D_E = 8, 9, 10, 11, 12, 13, 14
ND = 15

# records per step boundary
R_T, R_PSI, R_PSID, R_PHI, R_PHID, R_OM, R_THRUST, R_HINGE, R_IF, R_IR, R_BETA, R_BDOT = range(12)
NREC = 12
"""Quantities recorded at every step boundary (the ``R_*`` indices), for the histories."""

# flags
F_OK, F_STALLED, F_NONFINITE, F_EVENTS = 0, 1, 2, 3

_TWO_PI = 2.0 * math.pi


@njit(cache=True)
def _stroke(d: FloatArray, psi: float) -> tuple[float, float, float]:
    """(beta, beta', beta'') of the crank stroke beta = beta0 - beta_amp cos psi."""
    b0, ba = d[D_B0], d[D_BA]
    return b0 - ba * math.cos(psi), ba * math.sin(psi), ba * math.cos(psi)


@njit(cache=True)
def _prescribed_pitch(d: FloatArray, psi: float) -> tuple[float, float, float]:
    """(phi, dphi/dpsi, d2phi/dpsi2) of Eqs 5-12 at mu = 0.5 in crank phase s = psi / 2 pi."""
    s = (psi / _TWO_PI) % 1.0
    periodic = d[D_PERIODIC] > 0.0
    phi = pitch_angle_scalar(s, 0.5, d[D_K], d[D_PHMIN], d[D_PHMAX], periodic)
    g1, g2 = pitch_rate_scalar(s, 1.0, 0.5, d[D_K], d[D_PHMIN], d[D_PHMAX], periodic)
    return phi, g1 / _TWO_PI, g2 / (_TWO_PI * _TWO_PI)


@njit(cache=True)
def _difference(a: FloatArray, b: FloatArray) -> FloatArray:
    """a - b of two 3 x 3 matrices (a loop: no broadcasting checks to compile)."""
    out = np.empty((3, 3))
    for i in range(3):
        for k in range(3):
            out[i, k] = a[i, k] - b[i, k]
    return out


@njit(cache=True)
def _finite(y: FloatArray) -> bool:
    """Whether every entry of ``y`` is finite."""
    for v in y:
        if not math.isfinite(v):
            return False
    return True


@njit(cache=True)
def _solve(a: FloatArray, b: FloatArray, free: NDArray[np.bool_]) -> FloatArray:
    """x with a[free][:, free] x[free] = b[free] (Gaussian elimination, partial pivoting);
    x = 0 elsewhere."""
    idx = np.empty(3, np.int64)
    m = 0
    for i in range(3):
        if free[i]:
            idx[m] = i
            m += 1
    aa = np.empty((m, m))
    bb = np.empty(m)
    for i in range(m):
        bb[i] = b[idx[i]]
        for k in range(m):
            aa[i, k] = a[idx[i], idx[k]]
    for col in range(m):
        piv = col
        for i in range(col + 1, m):
            if abs(aa[i, col]) > abs(aa[piv, col]):
                piv = i
        if piv != col:
            for k in range(m):
                aa[col, k], aa[piv, k] = aa[piv, k], aa[col, k]
            bb[col], bb[piv] = bb[piv], bb[col]
        for i in range(col + 1, m):
            fct = aa[i, col] / aa[col, col]
            for k in range(col, m):
                aa[i, k] -= fct * aa[col, k]
            bb[i] -= fct * bb[col]
    x = np.zeros(3)
    for i in range(m - 1, -1, -1):
        s = bb[i]
        for k in range(i + 1, m):
            s -= aa[i, k] * x[idx[k]]
        x[idx[i]] = s / aa[i, i]
    return x


@njit(cache=True)
def _drives(
    pp: FloatArray, crank: int, rot: int, psid: float, om: float
) -> tuple[float, float, float, float, float, float, float, float, float, float]:
    """The crank's and the rotor's drives: (crank torque, its draw, losses, friction power,
    current, rotor torque, its draw, losses, friction power, current) [N m, W, W, W, A]."""
    t_c, p_f, l_f, fr_f, i_f = 0.0, 0.0, 0.0, 0.0, 0.0
    if crank == CRANK_MOTOR:
        t_c, p_f, l_f, fr_f, i_f = dc_motor(pp[PP_FV], pp[PP_FVB], pp[PP_FRT], pp[PP_FI0],
                                            pp[PP_FKV], pp[PP_FN], pp[PP_FETA], pp[PP_FQF],
                                            max(psid, 0.0))
    t_r, p_r, l_r, fr_r, i_r = 0.0, 0.0, 0.0, 0.0, 0.0
    if rot == ROT_FIT:
        t_r, p_r, l_r = fit_motor(pp[PP_RM], pp[PP_RCAP], pp[PP_RPEL], om)
    elif rot == ROT_DC:
        t_r, p_r, l_r, fr_r, i_r = dc_motor(pp[PP_RV], pp[PP_RVB], pp[PP_RRT], pp[PP_RI0],
                                            pp[PP_RKV], pp[PP_RN], pp[PP_RETA], pp[PP_RQF],
                                            max(om, 0.0))
        if t_r < 0.0:  # overrun: the one-way clutch opens, the motor free-runs
            t_r, p_r, l_r, fr_r = 0.0, pp[PP_RPFREE], pp[PP_RPFREE], 0.0
    return t_c, p_f, l_f, fr_f, i_f, t_r, p_r, l_r, fr_r, i_r


@njit(cache=True)
def _constrained(
    mt: FloatArray, rhs: FloatArray, free: NDArray[np.bool_], acc: FloatArray
) -> FloatArray:
    """Solve mt acc = rhs for the free accelerations (``acc`` holds the constrained ones and
    receives the free ones); returns what each constraint must supply (0 where free)."""
    b = rhs.copy()
    for i in range(3):
        for k in range(3):
            if not free[k]:
                b[i] -= mt[i, k] * acc[k]
    sol = _solve(mt, b, free)
    for i in range(3):
        if free[i]:
            acc[i] = sol[i]
    react = np.zeros(3)
    for i in range(3):
        if not free[i]:
            s = -rhs[i]
            for k in range(3):
                s += mt[i, k] * acc[k]
            react[i] = s
    return react


@njit(cache=True)
def _rhs(
    y: FloatArray, hs: int, in_psi: bool, pp: FloatArray, d: FloatArray, wm: FloatArray,
    c: FloatArray, r: FloatArray, chord: FloatArray, dr: FloatArray, code: int,
    params: FloatArray, t_alpha: FloatArray, t_cl: FloatArray, t_cd: FloatArray, out: FloatArray,
) -> tuple[float, float, float, float, float]:
    """dy/dt (dy/dpsi where ``in_psi``) into ``out`` at state ``y`` with hinge state ``hs`` (0
    free, +1 on phi_max, -1 on phi_min); returns (pitch reaction [N m] that holds a stuck or
    prescribed wing, thrust [N], one wing's aerodynamic hinge moment [N m], flap current [A],
    rotation current [A])."""
    n, e = d[D_NW], d[D_E]
    psi, psid, om = y[Y_PSI], y[Y_PSID], y[Y_OM]
    beta, db, ddb = _stroke(d, psi)
    crank = int(pp[PP_CRANK])
    if crank == CRANK_LOCKED:
        psid = 0.0
    prescribed = pp[PP_HINGE] > 0.0
    phi, phid = y[Y_PHI], y[Y_PHID]
    g2 = 0.0
    if prescribed:
        phi, g1, g2 = _prescribed_pitch(d, psi)
        phid = g1 * psid
    elif hs != 0:
        phid = 0.0
    beta_dot = db * psid
    al = aero_loads(c, r, chord, dr, code, params, t_alpha, t_cl, t_cd, om, pp[PP_VI], beta,
                    beta_dot, ddb * psid * psid, db, phi, phid)
    mm, m_psi, m_phi = mass_matrix(wm, e, n, d[D_JC], d[D_JR], beta, db, ddb, phi)
    qd = (psid, phid, om)
    rot = int(pp[PP_ROT])
    t_c, p_f, l_f, fr_f, i_f, t_r, p_r, l_r, fr_r, i_r = _drives(pp, crank, rot, psid, om)
    bearing = d[D_FRIC_ROT] * om / math.sqrt(om * om + 1e-6)
    _, dv_psi, dv_phi = potential_gradient(wm, n, d[D_G], beta, db, phi)
    # generalised forces at zero accelerations, and the aero's acceleration coefficients k
    rhs = np.empty(3)
    rhs[0] = t_c + n * db * al[A_MB] - dv_psi
    rhs[1] = n * al[A_MP] - n * d[D_DAMP] * phid - dv_phi
    rhs[2] = t_r - bearing - n * al[A_Q]
    kk = np.zeros((3, 3))
    kk[0, 0], kk[0, 1] = n * db * al[A_MB_DPSI], n * db * al[A_MB_DPHI]
    kk[1, 0], kk[1, 1] = n * al[A_MP_DPSI], n * al[A_MP_DPHI]
    kk[2, 0], kk[2, 1] = -n * al[A_Q_DPSI], -n * al[A_Q_DPHI]
    for i in range(3):
        s = 0.0
        for k in range(3):
            s -= (m_psi[i, k] * psid + m_phi[i, k] * phid) * qd[k]
        rhs[i] += s
    quad_psi, quad_phi = 0.0, 0.0
    for i in range(3):
        for k in range(3):
            quad_psi += qd[i] * m_psi[i, k] * qd[k]
            quad_phi += qd[i] * m_phi[i, k] * qd[k]
    rhs[0] += 0.5 * quad_psi
    rhs[1] += 0.5 * quad_phi
    mt = _difference(mm, kk)
    free = np.ones(3, np.bool_)
    acc = np.zeros(3)
    if crank != CRANK_MOTOR:
        free[0] = False
    if prescribed or hs != 0:
        free[1] = False
        acc[1] = g2 * psid * psid if prescribed else 0.0
    if rot == ROT_CONSTANT:
        free[2] = False
    react = _constrained(mt, rhs, free, acc)
    # the aero's full loads (with the accelerations) and the energy flows
    mb = al[A_MB] + al[A_MB_DPSI] * acc[0] + al[A_MB_DPHI] * acc[1]
    mp = al[A_MP] + al[A_MP_DPSI] * acc[0] + al[A_MP_DPHI] * acc[1]
    qa = al[A_Q] + al[A_Q_DPSI] * acc[0] + al[A_Q_DPHI] * acc[1]
    thrust = n * (al[A_T] + al[A_T_DPSI] * acc[0] + al[A_T_DPHI] * acc[1])
    if crank == CRANK_CONSTANT:
        t_c = react[0]
        p_f = t_c * psid
    if rot == ROT_CONSTANT:
        t_r = react[2]
        p_r = t_r * om
    out[Y_T] = 1.0
    out[Y_PSI] = psid
    out[Y_PSID] = acc[0]
    out[Y_PHI] = phid
    out[Y_PHID] = acc[1]
    out[Y_OM] = acc[2]
    out[Y_THRUST] = thrust
    out[Y_TORQUE] = n * qa
    out[Y_FLAPAIR] = -n * mb * beta_dot
    out[Y_PEL_F] = p_f
    out[Y_PEL_R] = p_r
    out[Y_LOSS] = l_f + l_r
    out[Y_FRIC] = fr_f + fr_r + bearing * om
    out[Y_AERO] = -(n * mb * beta_dot + n * mp * phid - n * qa * om)
    out[Y_DAMP] = n * d[D_DAMP] * phid * phid
    on_stop = 1.0 if hs != 0 else 0.0
    up = math.sin(psi) >= 0.0  # the upstroke: psi in [0, pi)
    out[Y_STUCK_UP] = on_stop if up else 0.0
    out[Y_STUCK_DN] = 0.0 if up else on_stop
    out[Y_OMEGA] = om
    out[Y_CRANKW] = t_c * psid
    out[Y_ROTW] = t_r * om
    out[Y_CONTACT] = 0.0
    out[Y_ROTTQ] = t_r
    if in_psi:  # by the crank angle: dy/dpsi = (dy/dt) / psi_dot
        inv = 1.0 / y[Y_PSID]
        for i in range(NY):
            out[i] *= inv
    return react[1], thrust, mp, i_f, i_r


@njit(cache=True)
def _rk4(
    y: FloatArray, hs: int, h: float, in_psi: bool, pp: FloatArray, d: FloatArray,
    wm: FloatArray, c: FloatArray, r: FloatArray, chord: FloatArray, dr: FloatArray, code: int,
    params: FloatArray, t_alpha: FloatArray, t_cl: FloatArray, t_cd: FloatArray, k1: FloatArray,
) -> FloatArray:
    """One classical RK4 step of length ``h`` [rad or s] from ``y``, whose first stage ``k1``
    (the RHS at ``y`` in the step's variable, see :func:`_in_mode`) the caller supplies."""
    k2 = np.empty(NY)
    k3 = np.empty(NY)
    k4 = np.empty(NY)
    yk = np.empty(NY)
    y1 = np.empty(NY)
    args = (pp, d, wm, c, r, chord, dr, code, params, t_alpha, t_cl, t_cd)
    half, sixth = 0.5 * h, h / 6.0
    # explicit loops (the same operations as the array expressions y + 0.5 h k1 ..., without
    # their broadcasting checks, which cost the compile more than the loop itself)
    for i in range(NY):
        yk[i] = y[i] + half * k1[i]
    _rhs(yk, hs, in_psi, *args, k2)
    for i in range(NY):
        yk[i] = y[i] + half * k2[i]
    _rhs(yk, hs, in_psi, *args, k3)
    for i in range(NY):
        yk[i] = y[i] + h * k3[i]
    _rhs(yk, hs, in_psi, *args, k4)
    for i in range(NY):
        y1[i] = y[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    if hs != 0:  # a stuck wing stays exactly on its stop
        y1[Y_PHI] = d[D_PHMAX] if hs > 0 else d[D_PHMIN]
        y1[Y_PHID] = 0.0
    return y1


@njit(cache=True)
def _impact(
    y: FloatArray, side: int, pp: FloatArray, d: FloatArray, wm: FloatArray, c: FloatArray,
    r: FloatArray, chord: FloatArray, dr: FloatArray, code: int, params: FloatArray,
    t_alpha: FloatArray, t_cl: FloatArray, t_cd: FloatArray,
) -> int:
    """The impact of the wing on the stop ``side`` (+1 phi_max, -1 phi_min) at state ``y``
    (changed in place): an impulse on the pitch with phi_dot+ = -e phi_dot- (plastic below the
    stick rate, and the wing then sticks); returns the new hinge state. The impulse's work is
    booked as the contact loss, the added mass's as aerodynamic work, the reactions of
    speed-held drives as their work."""
    n, e = d[D_NW], d[D_E]
    psid, om = y[Y_PSID], y[Y_OM]
    beta, db, ddb = _stroke(d, y[Y_PSI])
    phi, phid = y[Y_PHI], y[Y_PHID]
    mm, _, _ = mass_matrix(wm, e, n, d[D_JC], d[D_JR], beta, db, ddb, phi)
    al = aero_loads(c, r, chord, dr, code, params, t_alpha, t_cl, t_cd, om, pp[PP_VI], beta,
                    db * psid, ddb * psid * psid, db, phi, phid)
    kk = np.zeros((3, 3))
    kk[0, 0], kk[0, 1] = n * db * al[A_MB_DPSI], n * db * al[A_MB_DPHI]
    kk[1, 0], kk[1, 1] = n * al[A_MP_DPSI], n * al[A_MP_DPHI]
    kk[2, 0], kk[2, 1] = -n * al[A_Q_DPSI], -n * al[A_Q_DPHI]
    mt = _difference(mm, kk)
    free = np.ones(3, np.bool_)
    crank = int(pp[PP_CRANK])
    rot = int(pp[PP_ROT])
    free[0] = crank == CRANK_MOTOR
    free[2] = rot != ROT_CONSTANT
    unit = np.zeros(3)
    unit[1] = 1.0
    u = _solve(mt, unit, free)
    stick = abs(phid) < d[D_STICK] or d[D_REST] <= 0.0
    target = 0.0 if stick else -d[D_REST] * phid
    lam = (target - phid) / u[1]
    qd = np.array([psid, phid, om])
    dq = np.empty(3)
    avg = np.empty(3)
    for i in range(3):
        dq[i] = lam * u[i]
        avg[i] = qd[i] + 0.5 * dq[i]
    y[Y_CONTACT] += -lam * avg[1]
    w_air = 0.0
    for i in range(3):
        s = 0.0
        for k in range(3):
            s += kk[i, k] * dq[k]
        w_air += s * avg[i]
    y[Y_AERO] += -w_air
    for i in (0, 2):
        if not free[i]:
            s = 0.0
            for k in range(3):
                s += mt[i, k] * dq[k]
            w = s * qd[i]
            if i == 0:
                y[Y_CRANKW] += w
                y[Y_PEL_F] += w
            else:
                y[Y_ROTW] += w
                y[Y_PEL_R] += w
    y[Y_PSID] = psid + dq[0]
    y[Y_PHID] = phid + dq[1]
    y[Y_OM] = om + dq[2]
    if stick:
        y[Y_PHID] = 0.0
        return side
    return 0


@njit(cache=True)
def _held(lam: float, hs: int) -> float:
    """The stop's reaction ``lam`` (the RHS's first value) on a wing stuck on ``hs``, signed
    so that >= 0 means it holds [N m]."""
    return -lam if hs > 0 else lam


@njit(cache=True)
def _in_mode(ev: FloatArray, y: FloatArray, in_psi: bool, k1: FloatArray) -> None:
    """k1 = dy/dt ``ev`` at ``y`` in the step's variable: dy/dpsi = ev / psi_dot where
    ``in_psi`` (the product :func:`_rhs` forms with in_psi, so the same bits)."""
    if in_psi:
        inv = 1.0 / y[Y_PSID]
        for i in range(NY):
            k1[i] = ev[i] * inv
    else:
        for i in range(NY):
            k1[i] = ev[i]


@njit(cache=True)
def _advance(
    y: FloatArray, hs: int, h: float, in_psi: bool, have: bool, info: Info, ev: FloatArray,
    pp: FloatArray, d: FloatArray, wm: FloatArray, c: FloatArray, r: FloatArray,
    chord: FloatArray, dr: FloatArray, code: int, params: FloatArray, t_alpha: FloatArray,
    t_cl: FloatArray, t_cd: FloatArray,
) -> tuple[FloatArray, int, int, bool, Info]:
    """One macro step of length ``h`` with its contact events: (state, hinge state, flag,
    have, info). Where ``have``, ``ev`` holds dy/dt at (``y``, ``hs``) and ``info`` the values
    :func:`_rhs` returned with it; the returned ``have`` says the same of the returned state
    (``ev`` is overwritten)."""
    args = (pp, d, wm, c, r, chord, dr, code, params, t_alpha, t_cl, t_cd)
    ph_lo, ph_hi = d[D_PHMIN], d[D_PHMAX]
    free_hinge = pp[PP_HINGE] <= 0.0
    locked = ph_hi <= ph_lo  # coinciding stops: a rigidly locked hinge never releases
    k1 = np.empty(NY)
    remaining = h
    for _ in range(16):
        if remaining <= 1e-12 * abs(h):
            return y, hs, F_OK, have, info
        if not have:
            info = _rhs(y, hs, False, *args, ev)
            have = True
        if free_hinge and hs != 0 and not locked and _held(info[0], hs) < 0.0:
            hs = 0  # the stop no longer holds: released at the step's start
            info = _rhs(y, hs, False, *args, ev)
        _in_mode(ev, y, in_psi, k1)  # every RK4 step from (y, hs) below shares this k1
        y1 = _rk4(y, hs, remaining, in_psi, *args, k1)
        if free_hinge and hs == 0 and (y1[Y_PHI] > ph_hi or y1[Y_PHI] < ph_lo):
            side = 1 if y1[Y_PHI] > ph_hi else -1
            stop = ph_hi if side > 0 else ph_lo
            lo, hi = 0.0, 1.0
            g_lo, g_hi = y[Y_PHI] - stop, y1[Y_PHI] - stop
            theta = 1.0
            ye = y1
            for _k in range(40):  # regula falsi (Illinois) on the step's fraction
                theta = lo + (hi - lo) * g_lo / (g_lo - g_hi) if g_lo != g_hi else 0.5 * (lo + hi)
                ye = _rk4(y, hs, theta * remaining, in_psi, *args, k1)
                g = ye[Y_PHI] - stop
                if abs(g) < 1e-13 or hi - lo < 1e-14:
                    break
                if (g > 0.0) == (g_hi > 0.0):
                    hi, g_hi = theta, g
                    g_lo *= 0.5
                else:
                    lo, g_lo = theta, g
                    g_hi *= 0.5
            ye[Y_PHI] = stop
            hs = _impact(ye, side, *args)
            remaining -= theta * remaining
            y = ye
            have = False
            continue
        if free_hinge and hs != 0 and not locked:
            # the RHS at the step's (clamped) end: its reaction decides, and it is the next
            # step's k1 if the wing stays
            info1 = _rhs(y1, hs, False, *args, ev)
            lam1 = _held(info1[0], hs)
            if lam1 < 0.0:  # released within the step: at the reaction's zero
                lam0 = _held(info[0], hs)
                theta = lam0 / (lam0 - lam1) if lam0 > lam1 else 0.0
                theta = min(max(theta, 0.0), 1.0)
                y = _rk4(y, hs, theta * remaining, in_psi, *args, k1)
                remaining -= theta * remaining
                hs = 0
                have = False
                continue
            return y1, hs, F_OK, True, info1
        return y1, hs, F_OK, False, info
    return y, hs, F_EVENTS, have, info


@njit(cache=True)
def integrate(
    y0: FloatArray, hs0: NDArray[np.int64], span: FloatArray, n_steps: int,
    in_psi: NDArray[np.bool_], pp: FloatArray, d: FloatArray, wm: FloatArray, c: FloatArray,
    r: FloatArray, chord: FloatArray, dr: FloatArray, code: int, params: FloatArray,
    t_alpha: FloatArray, t_cl: FloatArray, t_cd: FloatArray, rec: FloatArray, record: bool,
) -> tuple[FloatArray, NDArray[np.int64], NDArray[np.int64]]:
    """Integrate every point p from ``y0[p]`` (hinge state ``hs0[p]``) over ``span[p]`` (a
    crank angle [rad] where ``in_psi[p]``, else a time [s]) in ``n_steps`` macro steps.

    Returns (end states (P, NY), end hinge states, flags F_*); with ``record`` the state and
    its loads at each step boundary go to ``rec[p, step, :]`` (NREC fields R_*, shape
    (P, n_steps + 1, NREC)).
    """
    n_p = y0.shape[0]
    y_end = np.empty_like(y0)
    hs_end = np.empty(n_p, np.int64)
    flags = np.zeros(n_p, np.int64)
    ev = np.empty(NY)
    for p in range(n_p):
        args = (pp[p], d, wm, c, r, chord, dr, code, params, t_alpha, t_cl, t_cd)
        y = y0[p].copy()
        hs = int(hs0[p])
        h = span[p] / n_steps
        psi_mode = in_psi[p]
        have = False  # whether ev holds dy/dt at (y, hs) (see _advance)
        info = (0.0, 0.0, 0.0, 0.0, 0.0)
        for step in range(n_steps + 1):
            if record:
                if not have:
                    info = _rhs(y, hs, False, *args, ev)
                    have = True
                _, thrust, hinge, i_f, i_r = info
                beta, db, _ = _stroke(d, y[Y_PSI])
                rr = rec[p, step]
                rr[R_T], rr[R_PSI], rr[R_PSID] = y[Y_T], y[Y_PSI], y[Y_PSID]
                rr[R_PHI], rr[R_PHID], rr[R_OM] = y[Y_PHI], y[Y_PHID], y[Y_OM]
                if pp[p, PP_HINGE] > 0.0:
                    phi, g1, _ = _prescribed_pitch(d, y[Y_PSI])
                    rr[R_PHI], rr[R_PHID] = phi, g1 * y[Y_PSID]
                rr[R_THRUST], rr[R_HINGE], rr[R_IF], rr[R_IR] = thrust, hinge, i_f, i_r
                rr[R_BETA], rr[R_BDOT] = beta, db * y[Y_PSID]
            if step == n_steps:
                break
            y, hs, flag, have, info = _advance(y, hs, h, psi_mode, have, info, ev, *args)
            if flag != F_OK:
                flags[p] = flag
                break
            if not _finite(y):
                flags[p] = F_NONFINITE
                break
            if psi_mode and y[Y_PSID] <= 1e-9:
                flags[p] = F_STALLED
                break
        for i in range(y.size):  # a loop: no broadcasting checks to compile
            y_end[p, i] = y[i]
        hs_end[p] = hs
    return y_end, hs_end, flags
