"""Periodic steady states of the simulated wing dynamics (issue 14): shooting on the return map.

The section is the crank angle psi = 0 mod 2 pi (the stroke bottom, the start of the upstroke)
where the crank turns; the unknowns there are x = (psi_dot, phi, phi_dot, Omega, v_i): the
state the next revolution must return to, and the induced velocity whose momentum thrust
2 rho A v_i |v_i| equals the revolution's mean thrust (the prescribed reading's closure,
with the cycle-mean thrust). A standing crank (flap motor off) has no cycle: its steady state
is the fixed point of the flow over a time window (``numerics`` below), reached first by a
spin-up from rest so that the wing settles where the physics puts it.

Solver: a few free revolutions (the pitch and crank transients decay in a few cycles), then
:func:`hfwr.solvers.newton_broyden` on ``x - P(x)`` and the momentum residual (a forward-
difference Jacobian, then Broyden updates; the return map of a wing that sticks to a stop is
only piecewise smooth, so convergence is judged on the residual itself), then, where that did
not reach ``dynamics.periodic_tol``, plain revolutions with a damped momentum update until it
does or ``dynamics.fallback_cycles`` are spent (reported, never silent).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hfwr.dynamics import kernel as K
from hfwr.dynamics.params import Packed
from hfwr.readings import Model
from hfwr.solvers import newton_broyden

__all__ = ["WINDOW_S", "CycleRun", "Shooter", "compile_kernel"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: the time window [s] whose flow map a standing crank's steady state is the fixed point of
WINDOW_S = 0.05
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class CycleRun:
    """One integrated cycle per point: start and end states (P, NY), hinge states, kernel
    flags, the record (P, steps + 1, NREC) or None, and the scaled periodic residual."""

    y0: FloatArray
    y1: FloatArray
    hs0: IntArray
    hs1: IntArray
    flags: IntArray
    rec: FloatArray | None
    residual: FloatArray
    v_i: FloatArray


class Shooter:
    """The return map of a batch of points and its periodic solve.

    ``pp`` (P, NPP) the kernel's per-point table; ``turning`` where the crank turns (else it
    stands at its rest angle and the window is WINDOW_S of time).
    """

    def __init__(self, model: Model, packed: Packed, pp: FloatArray, turning: NDArray[np.bool_]):
        self.model = model
        self.packed = packed
        self.pp = pp
        self.turning = np.asarray(turning, bool)
        dyn = model.cfg.dynamics
        self.n_cycle = int(dyn.steps_per_cycle + dyn.steps_per_cycle % 2)
        self.n_window = max(round(WINDOW_S / dyn.rest_step_s), 4)
        pitch = model.cfg.pitch
        self.ph_lo, self.ph_hi = pitch.phi_min, pitch.phi_max
        self.area = model.blade.disc_area
        self.rho = model.cfg.environment.air_density_kg_m3

    # ------------------------------------------------------------------ one cycle
    def start_state(self, x: FloatArray, idx: IntArray) -> tuple[FloatArray, IntArray]:
        """Kernel states (m, NY) and hinge states at the section from unknowns x (5, m)."""
        m = idx.size
        y = np.zeros((m, K.NY))
        turning = self.turning[idx]
        y[:, K.Y_PSI] = np.where(turning, 0.0, self.pp[idx, K.PP_PSIREST])
        y[:, K.Y_PSID] = np.where(turning, x[0], 0.0)
        phi = np.clip(x[1], self.ph_lo, self.ph_hi)
        phid = x[2].copy()
        hs = np.zeros(m, np.int64)
        free = self.pp[idx, K.PP_HINGE] <= 0.0
        top = free & (phi >= self.ph_hi) & (phid >= 0.0)
        bottom = free & (phi <= self.ph_lo) & (phid <= 0.0) & ~top
        hs[top], hs[bottom] = 1, -1
        phid[top | bottom] = 0.0
        y[:, K.Y_PHI], y[:, K.Y_PHID], y[:, K.Y_OM] = phi, phid, x[3]
        return y, hs

    def run(
        self,
        y0: FloatArray,
        hs0: IntArray,
        v_i: FloatArray,
        idx: IntArray,
        cycles: int = 1,
        record: bool = False,
    ) -> CycleRun:
        """Integrate ``cycles`` revolutions (or windows) of the points ``idx`` from (y0, hs0)
        at induced velocity ``v_i``; the residual compares the last cycle's end with its start."""
        pp = self.pp[idx].copy()
        pp[:, K.PP_VI] = v_i
        turning = self.turning[idx]
        span = np.where(turning, _TWO_PI * cycles, WINDOW_S * cycles)
        n_steps = (self.n_cycle if np.all(turning) else self.n_window) * cycles
        if np.any(turning) and not np.all(turning):
            raise ValueError("a batch is either turning or standing")
        rec = np.zeros((idx.size, n_steps + 1 if record else 1, K.NREC))
        y0 = y0.copy()
        y0[:, K.Y_T] = 0.0
        y0[:, K.Y_PSI] = np.where(turning, y0[:, K.Y_PSI] % _TWO_PI, y0[:, K.Y_PSI])
        y0[:, K.Y_THRUST :] = 0.0
        y1, hs1, flags = K.integrate(  # type: ignore[call-arg]
            y0, hs0.astype(np.int64), span, n_steps, turning, pp, *self.packed.kernel_args(),
            rec, record,
        )
        res = self.residual(y0, y1, v_i, idx)
        return CycleRun(y0, y1, hs0, hs1, flags, rec if record else None, res, v_i)

    def thrust(self, y1: FloatArray) -> FloatArray:
        """Mean thrust [N] of an integrated cycle."""
        return np.asarray(y1[:, K.Y_THRUST] / np.where(y1[:, K.Y_T] > 0, y1[:, K.Y_T], 1.0))

    def scales(self, y0: FloatArray, v_i: FloatArray) -> FloatArray:
        """The scale (5, m) each component of the section state and v_i is judged by."""
        span = self.ph_hi - self.ph_lo if self.ph_hi > self.ph_lo else 1.0
        rate = np.maximum(np.abs(y0[:, K.Y_PSID]), _TWO_PI)
        return np.stack(
            [
                rate,
                np.full(y0.shape[0], span),
                span * rate,
                np.maximum(np.abs(y0[:, K.Y_OM]), 1.0),
                np.maximum(np.abs(v_i), 0.1),
            ]
        )

    def raw_residual(self, y0: FloatArray, y1: FloatArray, v_i: FloatArray) -> FloatArray:
        """(5, m): the change of psi_dot, phi, phi_dot, Omega over the cycle, and the
        momentum residual [N] at v_i (model.inflow)."""
        r = np.stack(
            [
                y1[:, K.Y_PSID] - y0[:, K.Y_PSID],
                y1[:, K.Y_PHI] - y0[:, K.Y_PHI],
                y1[:, K.Y_PHID] - y0[:, K.Y_PHID],
                y1[:, K.Y_OM] - y0[:, K.Y_OM],
                self.model.inflow.residual(self.thrust(y1), v_i),
            ]
        )
        return r

    def residual(
        self, y0: FloatArray, y1: FloatArray, v_i: FloatArray, idx: IntArray
    ) -> FloatArray:
        """The scaled periodic residual per point: the largest scaled change of the section
        state and the momentum residual relative to the thrust."""
        r = self.raw_residual(y0, y1, v_i)
        sc = self.scales(y0, v_i)
        t = np.maximum(np.abs(self.thrust(y1)), 1e-6)
        r[4] = r[4] / t
        r[:4] = r[:4] / sc[:4]
        bad = ~np.all(np.isfinite(r), axis=0)
        out = np.max(np.abs(np.nan_to_num(r, nan=np.inf)), axis=0)
        return np.asarray(np.where(bad, np.inf, out))

    # ------------------------------------------------------------------ the solve
    def unknowns(self, y: FloatArray, v_i: FloatArray) -> FloatArray:
        """x (5, m) from section states."""
        return np.stack(
            [y[:, K.Y_PSID], y[:, K.Y_PHI], y[:, K.Y_PHID], y[:, K.Y_OM], v_i.astype(float)]
        )

    def newton(self, x0: FloatArray, idx: IntArray) -> tuple[FloatArray, IntArray]:
        """Newton-Broyden on the return map from x0 (5, m): the last iterate and the cycles
        (return-map evaluations) each point cost."""
        dyn = self.model.cfg.dynamics
        m = idx.size
        turning = self.turning[idx]
        free_hinge = self.pp[idx, K.PP_HINGE] <= 0.0
        rot_free = self.pp[idx, K.PP_ROT] != K.ROT_CONSTANT
        crank_free = self.pp[idx, K.PP_CRANK] == K.CRANK_MOTOR
        # a wing stuck on a stop at the section: its (phi, phi_dot) there are the stop's and
        # 0, not unknowns (a perturbation into the stop is clipped away: a zero Jacobian
        # column); the wing must still be stuck there after the cycle (the residual checks)
        _, hs0 = self.start_state(x0, idx)
        free_pitch = free_hinge & (hs0 == 0)
        live = np.stack(
            [turning & crank_free, free_pitch, free_pitch, rot_free,
             np.full(m, self.model.inflow.solved)]
        )

        def fun(x: FloatArray, sub: IntArray) -> tuple[FloatArray, FloatArray]:
            pts = idx[sub]
            y0, hs0 = self.start_state(x, pts)
            run = self.run(y0, hs0, x[4], pts)
            r = self.raw_residual(run.y0, run.y1, x[4])
            sc = self.scales(run.y0, x[4])
            sc[4] = np.maximum(np.abs(self.thrust(run.y1)), 1e-6)
            r = np.where(np.isfinite(r), r, 1e3 * sc)
            return r, sc

        inf = np.full(m, np.inf)
        res = newton_broyden(
            fun,
            x0,
            live=live,
            lower=np.stack([np.full(m, 1e-3), np.full(m, self.ph_lo), -inf, np.zeros(m), -inf]),
            upper=np.stack([inf, np.full(m, self.ph_hi), inf, inf, inf]),
            xtol=[1e-7, 1e-10, 1e-7, 1e-8, 1e-10],
            fd_rel=[1e-6, 1e-6, 1e-6, 1e-6, 1e-6],
            fd_floor=[1.0, 0.01, 1.0, 1.0, 0.1],
            step_frac=0.3,
            step_floor=[5.0, 0.05, 20.0, 5.0, 0.2],
            maxiter=dyn.newton_iterations,
        )
        return res.x, np.asarray(res.evaluations, np.int64)

    def momentum_step(self, run: CycleRun) -> FloatArray:
        """A damped update of v_i towards the momentum velocity of the cycle's mean thrust."""
        t = self.thrust(run.y1)
        if not self.model.inflow.solved:
            return np.zeros_like(t)
        v_m = np.sign(t) * np.sqrt(np.abs(t) / (2.0 * self.rho * self.area))
        return np.asarray(0.5 * (run.v_i + v_m))

    def fallback(self, y: FloatArray, hs: IntArray, v_i: FloatArray, idx: IntArray,
                 cycles: int, tol: float) -> tuple[FloatArray, IntArray, FloatArray, IntArray]:
        """Plain cycles with the damped momentum update until the residual is within ``tol``:
        (section states, hinge states, v_i, cycles used) per point."""
        used = np.zeros(idx.size, np.int64)
        act = np.arange(idx.size)
        for _ in range(cycles):
            if act.size == 0:
                break
            run = self.run(y[act], hs[act], v_i[act], idx[act])
            used[act] += 1
            y[act], hs[act] = run.y1, run.hs1
            v_new = self.momentum_step(run)
            done = (run.residual <= tol) | (run.flags != K.F_OK)
            v_i[act] = np.where(done, v_i[act], v_new)
            act = act[~done]
        return y, hs, v_i, used


def compile_kernel(packed: Packed) -> None:
    """Compile the integrator (or load it from numba's cache) for the argument types every
    :meth:`Shooter.run` passes, integrating no point: a process can then write numba's cache
    before others that share it start (the readings' pool, :mod:`hfwr.output.runs`)."""
    K.integrate(  # type: ignore[call-arg]
        np.zeros((0, K.NY)), np.zeros(0, np.int64), np.zeros(0), 1, np.zeros(0, bool),
        np.zeros((0, K.NPP)), *packed.kernel_args(), np.zeros((0, 1, K.NREC)), False,
    )
