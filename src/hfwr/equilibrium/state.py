"""What the equilibrium solver is given and gives back, per point: the motors' drive, the
solved equilibrium, and the solver state a neighbouring point can start from (continuation)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.loads import CycleDetail, CycleLoads
from hfwr.physics.balance import (
    available_torque,
    available_torque_slope,
    crank_residual,
    crank_residual_tangents,
    torque_residual,
)
from hfwr.status import reasons

__all__ = ["Drive", "Equilibrium", "Guess", "SolveRecord", "WarmStart", "WarmStarts"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int_]
StatusArray = NDArray[np.int8]

Guess = tuple[FloatArray, ...]  # (Omega [rad/s], v_i [m/s]) or (Omega, v_i, f [Hz])
"""A start for the equilibrium solve: (Omega [rad/s], v_i [m/s]) or (Omega, v_i, f [Hz])."""

#: unknowns of the equilibrium Newton, in the order of its rows: Omega, v_i, f
N_UNKNOWNS = 3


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

    def balance_tangents(self, omega: FloatArray, d_aero_torque: FloatArray) -> FloatArray:
        """Derivatives (3, n) of :meth:`balance` in (Omega, v_i, f) from the aerodynamic
        torque's ``d_aero_torque`` (3, n): -dQ, plus dM_avail/dOmega in Omega
        (:func:`hfwr.physics.balance.available_torque_slope`)."""
        d = -np.asarray(d_aero_torque, float)
        d[0] += available_torque_slope(
            self.torque_fit_nm, self.torque_slope_nm_s, self.power_limit_w, omega
        )
        return d

    def crank_tangents(
        self, f: FloatArray, drive_power_w: FloatArray, d_drive_power_w: FloatArray
    ) -> FloatArray:
        """Derivatives (3, n) of :meth:`crank` in (Omega, v_i, f) from the drive power's
        (:func:`hfwr.physics.balance.crank_residual_tangents`); 0 where f is given."""
        load = self.flap_from_load
        d = crank_residual_tangents(
            self.flap_slope_nm_s, np.where(load, f, 1.0), drive_power_w, d_drive_power_w
        )
        return np.asarray(np.where(load, d, 0.0))

    def crank(self, f: FloatArray, drive_power_w: FloatArray) -> FloatArray:
        """Crank balance [N m] where f follows from the load, 0 elsewhere
        (:func:`hfwr.physics.balance.crank_residual`)."""
        load = self.flap_from_load
        r = crank_residual(
            self.flap_torque_nm, self.flap_slope_nm_s, np.where(load, f, 1.0), drive_power_w
        )
        return np.asarray(np.where(load, r, 0.0))


@dataclass(frozen=True)
class SolveRecord:
    """How each point was solved, for a neighbour to start from (continuation).

    ``jacobian`` (n, 3, 3): the Jacobian of the (torque, momentum, crank) residuals in
    (Omega, v_i, f) that Newton's last step used, NaN where Newton did not settle the point;
    ``drag_like``: the spin-up screen found the aerodynamic torque below the root positive,
    increasing and convex in Omega (:mod:`hfwr.equilibrium.screen`), measured at this point or
    carried from a neighbour; ``screen_age``: continuation steps since that screen was
    measured (0: here).
    """

    jacobian: FloatArray
    drag_like: BoolArray
    screen_age: IntArray

    @classmethod
    def empty(cls, n: int) -> SolveRecord:
        """n points that nothing is known of."""
        return cls(
            np.full((n, N_UNKNOWNS, N_UNKNOWNS), np.nan), np.zeros(n, bool), np.zeros(n, int)
        )

    def sub(self, m: NDArray[Any] | slice) -> SolveRecord:
        """The points ``m`` (a mask, indices or a slice)."""
        return SolveRecord(self.jacobian[m], self.drag_like[m], self.screen_age[m])

    def newton_jacobian(self) -> FloatArray:
        """The Jacobians as Newton holds them, (3, 3, n)."""
        return np.moveaxis(self.jacobian, 0, -1)


@dataclass(frozen=True)
class WarmStart:
    """A start for each point of :func:`hfwr.equilibrium.solve_equilibrium`: (Omega [rad/s],
    v_i [m/s], f [Hz] or None) and, from a solved neighbour, its :class:`SolveRecord` (its
    Jacobian starts Newton without finite differences; its screen decides whether this point
    needs the spin-up screen).

    Where Newton from a neighbour's record does not converge (a balance it cannot settle,
    e.g. on a C_L jump, whose local bracket depends on where Newton stopped), the point is
    solved again as without continuation: from ``retry`` (a start without record, the one
    the point would have had), or cold (:func:`hfwr.equilibrium.initial_guess`) where None.

    ``state`` (n, k): a reading's own solver state of each point, carried as it is (the
    simulated wing dynamics' limit-cycle unknowns, :mod:`hfwr.dynamics.points`); None here.
    """

    omega: FloatArray
    v_i: FloatArray
    f: FloatArray | None = None
    record: SolveRecord | None = None
    retry: WarmStart | None = None
    state: FloatArray | None = None

    @classmethod
    def of(cls, guess: Guess | WarmStart) -> WarmStart:
        """A tuple (Omega, v_i[, f]) as a WarmStart (a WarmStart as it is)."""
        if isinstance(guess, WarmStart):
            return guess
        f = guess[2] if len(guess) > 2 else None
        return cls(np.asarray(guess[0], float), np.asarray(guess[1], float), f)

    def extrapolated(self, older: WarmStart, step_ratio: FloatArray) -> WarmStart:
        """A secant predictor from each point's last two solutions, this one and ``older``:
        x + step_ratio (x - x_older) for (Omega, v_i, f), ``step_ratio`` the next step's length
        over the last one's. Only where both were settled by Newton and Omega stays positive
        and within 50 % of this one; elsewhere this start as it is."""
        if self.record is None or older.record is None:
            return self
        k = np.asarray(step_ratio, float)
        newton = np.all(np.isfinite(self.record.jacobian), axis=(1, 2)) & np.all(
            np.isfinite(older.record.jacobian), axis=(1, 2)
        )
        d_om = self.omega - older.omega
        om = self.omega + k * d_om
        ok = (
            newton
            & np.isfinite(k)
            & np.isfinite(om)
            & (om > 0)
            & (np.abs(k * d_om) <= 0.5 * self.omega)
        )
        f = self.f
        if f is not None and older.f is not None:
            f_new = f + k * (f - older.f)
            f = np.where(ok & np.isfinite(f_new) & (f_new > 0), f_new, f)
        return WarmStart(
            np.where(ok, om, self.omega),
            np.where(ok, self.v_i + k * (self.v_i - older.v_i), self.v_i),
            f,
            self.record,
            self.retry,
            self.state,
        )

    def sub(self, m: NDArray[Any] | slice) -> WarmStart:
        """The points ``m`` (a mask, indices or a slice)."""
        return WarmStart(
            self.omega[m],
            self.v_i[m],
            None if self.f is None else self.f[m],
            None if self.record is None else self.record.sub(m),
            None if self.retry is None else self.retry.sub(m),
            None if self.state is None else self.state[m],
        )


class WarmStarts:
    """The latest solution of each of n points that are solved again and again (a root find
    or a fixed point over a parameter of theirs): each solve starts from the last one of the
    same point (continuation in that parameter)."""

    def __init__(self, n: int) -> None:
        self.omega = np.zeros(n)
        self.v_i = np.zeros(n)
        self.f = np.full(n, np.nan)
        self.record = SolveRecord.empty(n)
        self.solved = np.zeros(n, bool)
        self.state: FloatArray | None = None  # (n, k) once a start with a state was put

    def get(self, idx: NDArray[np.int_]) -> WarmStart | None:
        """The starts of the points ``idx``; None until each of them was solved once."""
        if not np.all(self.solved[idx]):
            return None
        state = None if self.state is None else self.state[idx]
        start = WarmStart(self.omega[idx], self.v_i[idx], self.f[idx], state=state)
        return WarmStart(start.omega, start.v_i, start.f, self.record.sub(idx), start, state)

    def put(self, idx: NDArray[np.int_], start: WarmStart) -> None:
        """Store the solution of the points ``idx`` (e.g. ``batch.warm_start()``)."""
        self.omega[idx], self.v_i[idx] = start.omega, start.v_i
        self.f[idx] = np.nan if start.f is None else start.f
        if start.record is not None:
            r = self.record
            r.jacobian[idx], r.drag_like[idx] = start.record.jacobian, start.record.drag_like
            r.screen_age[idx] = start.record.screen_age
        if start.state is not None:
            if self.state is None:
                self.state = np.full((self.solved.size, start.state.shape[1]), np.nan)
            self.state[idx] = start.state
        self.solved[idx] = True


@dataclass(frozen=True)
class Equilibrium:
    """Omega [rad/s], v_i [m/s], loads, the closure that governed, and solver diagnostics;
    ``status`` a :class:`hfwr.status.Status` per point (``reason`` its text). ``detail``: the
    loads' histories and stroke means (when asked for); ``record``: how each point was solved
    (:class:`SolveRecord`)."""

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
    detail: CycleDetail | None = None
    record: SolveRecord | None = None

    @property
    def reason(self) -> NDArray[np.str_]:
        """Why a point failed (``""`` where it did not)."""
        return reasons(self.status, omega=self.omega)

    def warm_start(self) -> WarmStart:
        """This solution as the start of a neighbouring point, point by point."""
        return WarmStart(self.omega.copy(), self.v_i.copy(), self.f.copy(), self.record)
