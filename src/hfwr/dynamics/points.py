"""Operating points under ``readings.wing_dynamics = "simulated"`` (issue 14), as a
:class:`hfwr.point.PointBatch`.

Per point: the power split (Eqs 17-22) gives the throttles; the flap motor's DC line turns the
crank (standing where its throttle is 0 or below its friction); the rotation drive of
``readings.motor_model`` turns the rotor (off at Thr_rot = 0: Omega passive); the limit cycle
(:mod:`hfwr.dynamics.limit_cycle`) gives the periodic state, from which f, mu, k, Omega, lift,
the powers and the energy balance follow. The start is the prescribed reading's equilibrium
at mu = 0.5 (Eq 18's f, or the load-driven f where a speed is held:
:meth:`hfwr.readings.SimulatedDynamics.guess_model`; the transient revolutions take the crank
to its own rate); a point given a solved neighbour's state (continuation, e.g. a root find on
the power: :meth:`SimulatedPointBatch.warm_start`) starts from that limit cycle instead,
without the transient revolutions or the spin-up from rest, where it turns (or stands) as that
neighbour did.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.dynamics import kernel as K
from hfwr.dynamics.detail import simulated_detail
from hfwr.dynamics.limit_cycle import Shooter
from hfwr.dynamics.params import Packed, pack, point_parameters
from hfwr.equilibrium import Equilibrium, WarmStart
from hfwr.loads import CycleLoads
from hfwr.physics.power import split_power
from hfwr.point import PointBatch
from hfwr.readings import DCRotationDrive, FitRotationDrive, LoadFlapping, Model
from hfwr.status import Status, first_failure, where_failed

__all__ = ["DYNAMICS_KEYS", "DynamicsOutputs", "SimulatedPointBatch", "simulate_points"]

FloatArray = NDArray[np.float64]

#: the per-point outputs of the simulated reading (issue 14, item 3) beyond PointBatch's
DYNAMICS_KEYS = (
    "k_effective",
    "omega_ripple",
    "energy_balance_rel",
    "periodic_residual",
    "rest_pitch_deg",
)

#: the rotation drive strategy -> the kernel's rotor mode (motor on)
ROTOR_MODES: dict[type, int] = {FitRotationDrive: K.ROT_FIT, DCRotationDrive: K.ROT_DC}


@dataclass(frozen=True)
class DynamicsOutputs:
    """What the simulated reading adds per point (1-D arrays): the share of the cycle on a
    stop and of each stroke, the Omega ripple (max - min over the cycle, relative to its
    mean), the relative energy balance, the periodic residual, the pitch of a standing wing
    [deg] (NaN where the crank turns), the cycle-mean pitch [deg], the electrical power drawn
    [W], the cycles integrated, and the recorded cycle (P, steps + 1, NREC) for histories."""

    k_effective: FloatArray
    k_up: FloatArray
    k_down: FloatArray
    omega_ripple: FloatArray
    energy_balance_rel: FloatArray
    periodic_residual: FloatArray
    rest_pitch_deg: FloatArray
    pitch_mean_deg: FloatArray
    power_electrical_w: FloatArray
    cycles: NDArray[np.int64]
    record: FloatArray
    #: (P, 6) the solved section unknowns (psi_dot, phi, phi_dot, Omega, v_i) and 1 where the
    #: crank turned (0 where it stood): the start of a neighbouring solve
    state: FloatArray | None = None


@dataclass(frozen=True)
class SimulatedPointBatch(PointBatch):
    """A PointBatch whose f, mu, k and Omega come from the simulated dynamics; its efficiency
    is the lift over the electrical power drawn (both motors, cycle means)."""

    dynamics: DynamicsOutputs | None = None

    @property
    def efficiency_g_per_w(self) -> FloatArray:
        """epsilon = L / (P_flap,el + P_rot,el) [g/W], the electrical power the motors draw."""
        assert self.dynamics is not None
        p = self.dynamics.power_electrical_w
        return np.asarray(self.lift_g / np.where(p > 0, p, np.nan))

    def warm_start(self) -> WarmStart:
        """The solved points as the start of their neighbours: (Omega, v_i, f) and the limit
        cycle's section state (``WarmStart.state``)."""
        assert self.dynamics is not None
        eq = self.equilibrium
        return WarmStart(eq.omega.copy(), eq.v_i.copy(), eq.f.copy(), state=self.dynamics.state)

    def reason_values(self) -> dict[str, Any]:
        assert self.dynamics is not None
        return {
            **super().reason_values(),
            "periodic_residual": self.dynamics.periodic_residual,
            "cycles": self.dynamics.cycles,
        }

    def extra_variables(self) -> dict[str, FloatArray]:
        """The simulated outputs as sweep variables."""
        assert self.dynamics is not None
        dy = self.dynamics
        out = {k: np.asarray(getattr(dy, k)) for k in DYNAMICS_KEYS}
        out.update(k_up=dy.k_up, k_down=dy.k_down, pitch_mean_deg=dy.pitch_mean_deg)
        return out

    def summary_extra(self, i: int) -> dict[str, Any]:
        """The item-3 keys of point ``i`` beyond OperatingPoint's (NaN -> None in JSON)."""
        dy = self.extra_variables()
        return {k: _plain(dy[k][i]) for k in DYNAMICS_KEYS}


def _plain(v: Any) -> Any:
    x = float(v)
    return x if math.isfinite(x) else None


def _guess(model: Model, guess_model: Model, p: FloatArray, r: FloatArray,
           guess: tuple[FloatArray, ...] | None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(f [Hz], Omega [rad/s], v_i [m/s]) to start from: the prescribed reading at mu = 0.5
    (Eq 18's f); a given (Omega, v_i) replaces its own."""
    from hfwr.point import evaluate_points

    b = evaluate_points(guess_model, p, r, 0.5)
    f = np.nan_to_num(b.split.frequency_hz, nan=0.0)
    om = np.nan_to_num(b.equilibrium.omega, nan=50.0)
    v = np.nan_to_num(b.equilibrium.v_i, nan=0.5)
    if guess is not None:
        om, v = np.asarray(guess[0], float).copy(), np.asarray(guess[1], float).copy()
    return f, np.maximum(om, 0.0), v


def _solve_group(sh: Shooter, idx: NDArray[np.int64], x0: FloatArray, settle: int,
                 n_fallback: int, tol: float) -> tuple[Any, NDArray[np.int64]]:
    """Transient (or spin-up), Newton, fallback and the recorded final cycle of one group of
    points that all turn (or all stand)."""
    y, hs = sh.start_state(x0, idx)
    v = x0[4].copy()
    cycles = np.zeros(idx.size, np.int64)
    stalled = np.zeros(idx.size, bool)
    if settle > 0:
        if sh.turning[idx[0]]:
            run = sh.run(y, hs, v, idx, cycles=settle)
            y, hs = run.y1, run.hs1
            stalled = run.flags == K.F_STALLED
            cycles += settle
        else:  # spin-up in windows, the inflow following the window's thrust, until a
            # window changes the state by less than dynamics.settle_tol (Newton polishes)
            y, hs, v, used = sh.fallback(y, hs, v, idx, settle, sh.model.cfg.dynamics.settle_tol)
            cycles += used
    # a crank that stalled in the transient has no cycle: it goes on to the recorded run
    # below (which stalls again and reports it), without a Newton solve that cannot converge
    x = sh.unknowns(y, v)
    go = np.flatnonzero(~stalled)
    if go.size:
        x[:, go], evals = sh.newton(x[:, go], idx[go])
        cycles[go] += evals
    y, hs = sh.start_state(x, idx)
    v = x[4]
    run = sh.run(y, hs, v, idx, record=True)
    bad = run.residual > tol
    if np.any(bad) and n_fallback > 0:
        b = np.flatnonzero(bad)
        yb, hb, vb, used = sh.fallback(run.y1[b], run.hs1[b], v[b].copy(), idx[b], n_fallback, tol)
        cycles[b] += used
        y[b], hs[b], v[b] = yb, hb, vb
        run = sh.run(y, hs, v, idx, record=True)
    return run, cycles + 1


def _warm(state: FloatArray | None, n: int) -> tuple[FloatArray, NDArray[np.bool_]]:
    """(section unknowns (5, n), turned (n,)) of the given neighbours' states (NaN: none)."""
    if state is None:
        return np.full((5, n), np.nan), np.zeros(n, bool)
    st = np.asarray(state, float)
    return st[:, :5].T.copy(), st[:, 5] > 0.5


def _solve_warm_cold(sh: Shooter, idx: NDArray[np.int64], x0: FloatArray,
                     warm: NDArray[np.bool_], settle: int, n_fallback: int,
                     tol: float) -> tuple[NDArray[np.int64], Any, NDArray[np.int64]]:
    """:func:`_solve_group` of the points ``idx`` of one group, those with a neighbour's start
    (``warm``) without the transient (or spin-up), the others with it: (the points in the
    order solved, their run, cycles used)."""
    parts = []
    for sub, n_settle in ((idx[warm[idx]], 0), (idx[~warm[idx]], settle)):
        if sub.size:
            run, used = _solve_group(sh, sub, x0[:, sub], n_settle, n_fallback, tol)
            parts.append((sub, run, used))
    if len(parts) == 1:
        return parts[0]
    (ia, ra, ua), (ib, rb, ub) = parts
    cat = {f.name: None if getattr(ra, f.name) is None
           else np.concatenate([getattr(ra, f.name), getattr(rb, f.name)])
           for f in dataclasses.fields(ra)}
    return np.concatenate([ia, ib]), dataclasses.replace(ra, **cat), np.concatenate([ua, ub])


def _outputs(sh: Shooter, run: Any, turning: NDArray[np.bool_]) -> dict[str, FloatArray]:
    """The per-point numbers of recorded cycles."""
    y1, rec = run.y1, run.rec
    period = y1[:, K.Y_T]
    mean = {
        name: y1[:, col] / period
        for name, col in (
            ("thrust", K.Y_THRUST), ("torque", K.Y_TORQUE), ("flap_air", K.Y_FLAPAIR),
            ("pel_f", K.Y_PEL_F), ("pel_r", K.Y_PEL_R), ("omega", K.Y_OMEGA),
            ("crank_w", K.Y_CRANKW), ("rot_w", K.Y_ROTW), ("rot_tq", K.Y_ROTTQ),
        )
    }
    half = rec.shape[1] // 2
    mu = np.where(turning, rec[:, half, K.R_T] / period, 0.5)
    e_in = y1[:, K.Y_PEL_F] + y1[:, K.Y_PEL_R]
    e_out = sum(y1[:, c] for c in (K.Y_LOSS, K.Y_FRIC, K.Y_AERO, K.Y_DAMP, K.Y_CONTACT))
    om = rec[:, :, K.R_OM]
    phi_mean = np.trapezoid(rec[:, :, K.R_PHI], rec[:, :, K.R_T], axis=1) / period
    return {
        **mean,
        "period": period,
        "mu": mu,
        "k_effective": (y1[:, K.Y_STUCK_UP] + y1[:, K.Y_STUCK_DN]) / period,
        "k_up": np.where(turning, y1[:, K.Y_STUCK_UP] / (mu * period), np.nan),
        "k_down": np.where(turning, y1[:, K.Y_STUCK_DN] / ((1.0 - mu) * period), np.nan),
        "omega_ripple": (om.max(axis=1) - om.min(axis=1)) / np.maximum(np.abs(mean["omega"]),
                                                                       1e-12),
        "energy_balance_rel": np.abs(e_in - e_out) / np.where(e_in > 0, e_in, np.nan),
        "rest_pitch_deg": np.where(turning, np.nan, np.degrees(rec[:, -1, K.R_PHI])),
        "pitch_mean_deg": np.degrees(phi_mean),
    }


def simulate_points(
    model: Model,
    guess_model: Model,
    p: FloatArray,
    r: FloatArray,
    om: FloatArray,
    guess: tuple[FloatArray, ...] | None = None,
    packed: Packed | None = None,
    state: FloatArray | None = None,
) -> SimulatedPointBatch:
    """Solve checked points (P_total [W], ratio) under the simulated dynamics; ``om`` (NaN:
    solved) is not used (a prescribed Omega is ``dynamics.rotor = "constant_speed"``).
    ``state`` (P, 6): a solved neighbour's section state per point (``DynamicsOutputs.state``,
    NaN rows: none), the start of the points that turn (or stand) as it did."""
    cfg = model.cfg
    dyn = cfg.dynamics
    packed = packed or pack(model)
    split = split_power(p, r, cfg.motors)
    t0, _ = LoadFlapping(packed.flap_motor).crank_line(split.throttle_flap)
    in_range = (split.throttle_flap > 0) & (split.throttle_flap <= 100.0)
    friction_bound = in_range & ~(t0 > 0.0)
    turning = in_range & (t0 > 0.0)
    warm_x, warm_turn = _warm(state, p.size)
    if np.all(np.isfinite(warm_x[0])) and guess is not None:  # every start given: no guess
        f_g = np.where(warm_turn, warm_x[0] / (2 * np.pi), 0.0)
        om_g, v_g = np.asarray(guess[0], float).copy(), np.asarray(guess[1], float).copy()
    else:
        f_g, om_g, v_g = _guess(model, guess_model, p, r, guess)
    crank_mode = np.where(turning, K.CRANK_MOTOR, K.CRANK_LOCKED).astype(np.int64)
    if dyn.crank == "constant_speed":
        crank_mode = np.where(turning, K.CRANK_CONSTANT, K.CRANK_LOCKED).astype(np.int64)
    motor_mode = ROTOR_MODES[type(model.rotation_drive)]
    rot_mode = np.where(split.throttle_rot > 0, motor_mode, K.ROT_OFF).astype(np.int64)
    if dyn.rotor == "constant_speed":
        rot_mode = np.full(p.shape, K.ROT_CONSTANT, np.int64)
    pp = point_parameters(model, packed, split, crank_mode, rot_mode, v_g)
    sh = Shooter(model, packed, pp, turning)
    mid = 0.5 * (cfg.pitch.phi_min + cfg.pitch.phi_max)
    s_d = packed.mass.s_d * (dyn.gravity_m_s2 > 0)
    rest = cfg.pitch.phi_max if s_d > 0 else cfg.pitch.phi_min if s_d < 0 else mid
    x0 = np.stack([2 * np.pi * np.maximum(f_g, 0.5), np.where(turning, mid, rest),
                   np.zeros(p.size), np.where(turning | (rot_mode == K.ROT_CONSTANT), om_g, 0.0),
                   np.where(turning, v_g, 0.0)])
    n = p.size
    warm = np.isfinite(warm_x[0]) & (warm_turn == turning)
    x0[:, warm] = warm_x[:, warm]
    steps = sh.n_cycle + 1
    rec = np.zeros((n, max(steps, sh.n_window + 1), K.NREC))
    cols: dict[str, FloatArray] = {}
    y1 = np.zeros((n, K.NY))
    res, flags, v_i = np.full(n, np.inf), np.zeros(n, np.int64), np.zeros(n)
    cycles = np.zeros(n, np.int64)
    sol_x = np.full((6, n), np.nan)
    settle_windows = max(round(dyn.settle_time_s / 0.05), 1)
    stalled = np.zeros(n, bool)
    for stage in (0, 1):
        idx = np.flatnonzero(turning if stage == 0 else ~turning)
        if idx.size == 0:
            continue
        settle = dyn.transient_cycles if stage == 0 else settle_windows
        idx, run, used = _solve_warm_cold(sh, idx, x0, warm, settle, dyn.fallback_cycles,
                                          dyn.periodic_tol)
        if stage == 0 and np.any(run.flags == K.F_STALLED):
            # a crank the motor cannot turn through the stroke stands: solved as standing
            st = idx[run.flags == K.F_STALLED]
            stalled[st] = True
            turning[st] = False
            sh.turning[st] = False
            pp[st, K.PP_CRANK] = K.CRANK_LOCKED
            x0[:, st] = np.stack([np.ones(st.size), np.full(st.size, rest), np.zeros(st.size),
                                  np.zeros(st.size), np.zeros(st.size)])
            # a neighbour that stood gives a stalled crank its start
            warm[st] = np.isfinite(warm_x[0, st]) & ~warm_turn[st]
            x0[:, st[warm[st]]] = warm_x[:, st[warm[st]]]
            keep = run.flags != K.F_STALLED
            idx = idx[keep]
            run = dataclasses.replace(
                run, y0=run.y0[keep], y1=run.y1[keep], hs0=run.hs0[keep], hs1=run.hs1[keep],
                flags=run.flags[keep], rec=run.rec[keep], residual=run.residual[keep],
                v_i=run.v_i[keep],
            )
            used = used[keep]
            if idx.size == 0:
                continue
        out = _outputs(sh, run, turning[idx])
        for k_, v_ in out.items():
            cols.setdefault(k_, np.full(n, np.nan))[idx] = v_
        y1[idx], res[idx], flags[idx], v_i[idx] = run.y1, run.residual, run.flags, run.v_i
        sol_x[:5, idx] = sh.unknowns(run.y1, run.v_i)
        sol_x[5, idx] = turning[idx]
        cycles[idx] = used
        rec[idx, : run.rec.shape[1]] = run.rec
        rec[idx, run.rec.shape[1]:] = run.rec[:, -1:]
    flags[stalled] = K.F_STALLED
    batch = _batch(model, split, cols, res, flags, v_i, cycles, rec, turning, friction_bound)
    assert batch.dynamics is not None
    dyn_out = dataclasses.replace(batch.dynamics, state=sol_x.T.copy())
    return dataclasses.replace(batch, dynamics=dyn_out)


def _batch(model: Model, split: Any, cols: dict[str, FloatArray], res: FloatArray,
           flags: NDArray[np.int64], v_i: FloatArray, cycles: NDArray[np.int64], rec: FloatArray,
           turning: NDArray[np.bool_], friction_bound: NDArray[np.bool_]) -> SimulatedPointBatch:
    """The SimulatedPointBatch of solved points."""
    tol = model.cfg.dynamics.periodic_tol
    f = np.where(turning, 1.0 / cols["period"], 0.0)
    split = dataclasses.replace(split, frequency_hz=f)
    loads = CycleLoads(cols["thrust"], cols["torque"], cols["flap_air"], cols["crank_w"])
    stalled = flags == K.F_STALLED
    converged = (res <= tol) & ((flags == K.F_OK) | stalled)
    status = first_failure(
        split.status,
        where_failed(friction_bound, Status.FLAP_CRANK_FRICTION),
        where_failed(stalled, Status.CRANK_STALLED),
        where_failed((flags != K.F_OK) & ~stalled, Status.DYNAMICS_FAILED),
        where_failed(~converged, Status.NO_LIMIT_CYCLE),
    )
    closure = np.where(turning, "simulated", "simulated-rest")
    closure = np.where(split.throttle_rot > 0, closure, "passive").astype(str)
    eq = Equilibrium(
        omega=cols["omega"], v_i=v_i, loads=loads, motor_torque_nm=cols["rot_tq"],
        closure=closure, converged=converged, iterations=cycles.astype(int), residual_nm=res,
        status=np.where(converged, Status.OK, Status.NO_LIMIT_CYCLE).astype(np.int8), f=f,
    )
    detail = simulated_detail(model, rec, cols["mu"], cols["omega"], v_i, loads)
    p_el = cols["pel_f"] + cols["pel_r"]
    dyn = DynamicsOutputs(
        k_effective=cols["k_effective"], k_up=cols["k_up"], k_down=cols["k_down"],
        omega_ripple=cols["omega_ripple"], energy_balance_rel=cols["energy_balance_rel"],
        periodic_residual=res, rest_pitch_deg=cols["rest_pitch_deg"],
        pitch_mean_deg=cols["pitch_mean_deg"], power_electrical_w=p_el, cycles=cycles,
        record=rec,
    )
    return SimulatedPointBatch(
        split=split, mu=cols["mu"], equilibrium=eq, detail=detail,
        power_rot_aero_w=cols["rot_w"], power_flap_aero_w=cols["flap_air"], status=status,
        power_rot_electrical_w=cols["pel_r"], power_flap_electrical_w=cols["pel_f"],
        power_rot_cap_w=cols["pel_r"], power_flap_cap_w=cols["pel_f"],
        rot_cap_name="its draw", flap_cap_name="its DC draw", dynamics=dyn,
    )

