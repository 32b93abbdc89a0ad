"""Motor readings: the rotation drive (``readings.motor_model``) and the flapping frequency
(``readings.flap_frequency``), each a strategy owning its physics and its wording.

Rotation drive: what torque the rotation motor gives the rotor at each speed and what it
draws (Eq 18 fit capped at eta P_rot, or the DC model's torque-speed line and energy flow).
Flapping frequency: Eq 18's f from the flap throttle, or f where the DC flap motor, through its
crank, meets the cycle-mean flapping load (docs/model.md, "Motor models").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config, Motors
from hfwr.physics.aero.blade_element import Blade
from hfwr.physics.motor import DCMotor, MotorState, motors_from_config, operate, torque_speed_line
from hfwr.physics.power import PowerSplit, motor_power, rotor_torque
from hfwr.readings._registry import Registry
from hfwr.status import Status, where_failed

__all__ = [
    "FLAP_FREQUENCIES",
    "LOSS_PARTS",
    "ROTATION_DRIVES",
    "Crank",
    "DCRotationDrive",
    "Eq18Flapping",
    "FitRotationDrive",
    "FlapSupply",
    "LoadFlapping",
    "RotorSupply",
]

FloatArray = NDArray[np.float64]

#: the DC motors' energy flow per point, as ``rot_motor_<part>`` / ``flap_motor_<part>`` [W]
LOSS_PARTS = ("power_shaft_w", "loss_copper_w", "loss_brush_w", "loss_no_load_w", "loss_gear_w")


def _energy_flow(state: MotorState, use: NDArray[np.bool_]) -> dict[str, FloatArray]:
    """Shaft power and the losses of a MotorState where ``use`` (0 elsewhere: motor off)."""
    return {
        k: np.where(use, np.nan_to_num(np.asarray(getattr(state, k), float)), 0.0)
        for k in LOSS_PARTS
    }


# --------------------------------------------------------------------------- rotation drive


@dataclass(frozen=True)
class RotorSupply:
    """What the rotation motor draws at the solved points: electrical power [W], the shaft
    power it can give (the energy check's cap) [W], its energy flow (``rot_motor_*`` [W]), its
    operating state (DC model) and the closure labels (``overrun`` where it freewheels)."""

    power_electrical_w: FloatArray
    cap_w: FloatArray
    losses: dict[str, FloatArray]
    state: MotorState | None
    closure: NDArray[np.str_]


@dataclass(frozen=True)
class FitRotationDrive:
    """``fit``: Eq 18's torque M = a_M Thr_rot + b_M, capped at eta times Eq 17's power."""

    name: ClassVar[str] = "fit"
    description: ClassVar[str] = "Eq 18 torque capped at eta*P_rot (Eq 17), the paper's bench fits"
    #: the supply the energy check names
    cap_name: ClassVar[str] = "eta*P_rot"
    #: the drive models its own losses (no separate eta cap)
    conserves_energy: ClassVar[bool] = False
    #: readings.flap_frequency = "auto" under this drive
    auto_flap_frequency: ClassVar[str] = "fit"
    motors_label: ClassVar[str] = "the Eq 17–18 bench fits"
    load_sharing_reason: ClassVar[str] = (
        "Eq 17's power grows faster than linearly with throttle, so two motors at half load "
        "draw less"
    )

    motors: Motors

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> FitRotationDrive:
        return cls(cfg.motors)

    def drive(
        self, throttle_rot: ArrayLike, n_motors: int = 1
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(torque at rest [N m], shaft-power limit [W], torque slope [N m s/rad]) of
        ``n_motors`` identical motors at throttle [%] on one rotor gear: Eq 18's torque,
        capped at eta times Eq 17's power, no slope. Motor off (throttle 0): no torque."""
        thr = np.atleast_1d(np.asarray(throttle_rot, float))
        m = self.motors
        torque = n_motors * rotor_torque(thr, m)
        return torque, n_motors * m.efficiency * motor_power(thr, m), np.zeros_like(thr)

    def supply(
        self,
        split: PowerSplit,
        omega: FloatArray,
        closure: NDArray[np.str_],
        torque: FloatArray,
        slope: FloatArray,
    ) -> RotorSupply:
        """Eq 17's power, and eta times it as the shaft power the motor can give."""
        return RotorSupply(
            split.power_rot_w, self.motors.efficiency * split.power_rot_w, {}, None, closure
        )

    def shared_draw(
        self, throttle: FloatArray, omega: FloatArray, power_w: FloatArray, n_motors: int
    ) -> FloatArray:
        """Electrical power [W] of ``n_motors`` on the rotor at ``power_w`` total: Eq 17's."""
        return power_w.copy()


@dataclass(frozen=True)
class DCRotationDrive:
    """``dc``: the [motor] DC model's torque-speed line through its gear,
    T(Omega) = n (N eta (((D V_s - V_b) / R_t - I0) / Kv) - friction) - n N^2 eta / (Kv^2 R_t)
    Omega (D = :func:`hfwr.physics.motor.duty` of the throttle, V_b the brush drop), with no
    separate cap (the DC model conserves energy)."""

    name: ClassVar[str] = "dc"
    description: ClassVar[str] = (
        "the [motor] DC model's torque-speed line through its gear (energy conserved by the model)"
    )
    cap_name: ClassVar[str] = "its DC draw"
    conserves_energy: ClassVar[bool] = True
    auto_flap_frequency: ClassVar[str] = "load"
    motors_label: ClassVar[str] = "the DC motor models"
    load_sharing_reason: ClassVar[str] = (
        "lower copper loss I²R with the current split between two motors"
    )

    motor: DCMotor

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> DCRotationDrive:
        return cls(motors_from_config(cfg.motor)["rotation"])

    def drive(
        self, throttle_rot: ArrayLike, n_motors: int = 1
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(torque at rest [N m], shaft-power limit [W] (inf), torque slope [N m s/rad]) of
        ``n_motors`` identical DC motors at throttle [%] on one rotor gear."""
        thr = np.atleast_1d(np.asarray(throttle_rot, float))
        stall, slope = torque_speed_line(self.motor, throttle_pct=thr)
        stall = np.where(thr > 0, np.maximum(stall, 0.0), 0.0)
        return n_motors * stall, np.full(thr.shape, np.inf), n_motors * slope

    def supply(
        self,
        split: PowerSplit,
        omega: FloatArray,
        closure: NDArray[np.str_],
        torque: FloatArray,
        slope: FloatArray,
    ) -> RotorSupply:
        """The DC motor's draw and energy flow at the solved Omega [rad/s].

        Only inside the throttle range: a point past it is already infeasible (its split's
        status) and keeps its Eq 17 power. Overrun: flapping drives the rotor faster than the
        motor's torque line (``torque - slope Omega``) reaches zero, or the motor cannot beat
        its own drag. No regeneration: the drive freewheels (assumption: a one-way clutch),
        the motor free-runs behind it at its own no-load point and draws that power; it gives
        the rotor no torque (closure ``overrun``).
        """
        thr = split.throttle_rot
        in_range = (thr >= 0.0) & (thr <= 100.0)
        on = in_range & (thr > 0)
        overrun = on & (torque - slope * omega <= 0.0)
        thr_dc = np.where(in_range, thr, 0.0)
        state = operate(self.motor, thr_dc, omega_rad_s=np.where(in_range & ~overrun, omega, 0.0))
        p_on = np.nan_to_num(np.asarray(state.power_electrical_w, float))
        flow = _energy_flow(state, on)
        if np.any(overrun):
            # the free-running state (zero load torque), needed at the overrun points only
            thr_free = thr_dc[overrun]
            free = operate(self.motor, thr_free, load_torque_nm=np.zeros_like(thr_free))
            p_on[overrun] = np.nan_to_num(np.asarray(free.power_electrical_w, float))
            for k in LOSS_PARTS:
                flow[k][overrun] = np.nan_to_num(np.asarray(getattr(free, k), float))
        p_el = np.where(in_range, np.where(on, p_on, 0.0), split.power_rot_w)
        closure = np.where(overrun & (closure != "prescribed"), "overrun", closure).astype(str)
        losses = {f"rot_motor_{k}": v for k, v in flow.items()}
        return RotorSupply(p_el, p_el, losses, state, closure)

    def shared_draw(
        self, throttle: FloatArray, omega: FloatArray, power_w: FloatArray, n_motors: int
    ) -> FloatArray:
        """Electrical power [W] of ``n_motors`` DC motors on the rotor at Omega [rad/s]; past
        100 % throttle (an infeasible point) the total ``power_w`` itself."""
        in_range = throttle <= 100.0
        st = operate(
            self.motor,
            np.where(in_range, throttle, 0.0),
            omega_rad_s=np.where(in_range, omega, 0.0),
        )
        draw = float(n_motors) * np.nan_to_num(np.asarray(st.power_electrical_w, float))
        return np.asarray(np.where(in_range, draw, power_w))


RotationDrive = FitRotationDrive | DCRotationDrive

ROTATION_DRIVES: Registry[RotationDrive] = Registry(
    "readings.motor_model", {"fit": FitRotationDrive, "dc": DCRotationDrive}
)
"""``readings.motor_model``: the rotation drives (Eq 18 fit, DC motor), by name."""


# --------------------------------------------------------------------------- flapping frequency


@dataclass(frozen=True)
class Crank:
    """The flap motor's side of the equilibrium: f [Hz] (given, or the start where the load
    sets it), the torque line at the crank (torque at rest [N m], slope [N m s/rad]; None where
    f is given) and a status per point (a crank that cannot turn)."""

    f_hz: FloatArray
    torque_nm: FloatArray | None
    slope_nm_s: FloatArray | None
    status: NDArray[np.int8]


@dataclass(frozen=True)
class FlapSupply:
    """What the flap motor draws at the solved f: the split with that f, electrical power
    [W], the power it can give the flap drive (the energy check's cap) [W] and its energy flow
    (``flap_motor_*`` [W])."""

    split: PowerSplit
    power_electrical_w: FloatArray
    cap_w: FloatArray
    losses: dict[str, FloatArray]


@dataclass(frozen=True)
class Eq18Flapping:
    """``fit``: Eq 18's f = a_f Thr_flap + b_f from the flap throttle."""

    name: ClassVar[str] = "fit"
    description: ClassVar[str] = "Eq 18 from the flap throttle"
    label: ClassVar[str] = "Eq 18 flapping"
    #: f follows from the flap motor's load (is solved with Omega and v_i)
    from_load: ClassVar[bool] = False
    cap_name: ClassVar[str] = "eta*P_flap"

    motors: Motors

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> Eq18Flapping:
        return cls(cfg.motors)

    def crank(self, split: PowerSplit) -> Crank:
        """Eq 18's f, given."""
        ok = np.zeros(split.frequency_hz.shape, np.int8)
        return Crank(split.frequency_hz, None, None, ok)

    def supply(self, split: PowerSplit, f_hz: FloatArray) -> FlapSupply:
        """Eq 17's power, and eta times it as the power the motor can give."""
        return FlapSupply(
            split, split.power_flap_w, self.motors.efficiency * split.power_flap_w, {}
        )


@dataclass(frozen=True)
class LoadFlapping:
    """``load``: f where the [motor] DC flap motor's torque at the crank,
    T(omega_c) = N eta (((D V_s - V_b) / R_t - I0) / Kv) - friction - N^2 eta omega_c / (Kv^2 R_t)
    with omega_c = 2 pi f (the crank turns once per cycle), meets the cycle-mean load torque
    P_drive / (2 pi f); solved with Omega and v_i (:mod:`hfwr.equilibrium`)."""

    name: ClassVar[str] = "load"
    description: ClassVar[str] = (
        "where the [motor] DC flap motor, through its crank, meets the cycle-mean flapping load"
    )
    label: ClassVar[str] = "load-driven flapping"
    from_load: ClassVar[bool] = True
    cap_name: ClassVar[str] = "its DC draw"

    motor: DCMotor

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> LoadFlapping:
        return cls(motors_from_config(cfg.motor)["flap"])

    def crank_line(self, throttle_flap: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(torque at rest [N m], torque slope [N m s/rad]) of the flap motor at its crank
        (:func:`hfwr.physics.motor.torque_speed_line`); zero outside the throttle range
        (0, 100] %."""
        in_range = (throttle_flap > 0.0) & (throttle_flap <= 100.0)
        t0, slope = torque_speed_line(
            self.motor, throttle_pct=np.where(in_range, throttle_flap, 0.0)
        )
        return np.where(in_range, t0, 0.0), np.where(in_range, slope, 0.0)

    def crank(self, split: PowerSplit) -> Crank:
        """The crank's torque line; Eq 18's f is only the starting value, and a crank that
        cannot overcome its friction stands (f = 0, FLAP_CRANK_FRICTION)."""
        thr = split.throttle_flap
        t0, slope = self.crank_line(thr)
        crawl = (thr > 0.0) & (thr <= 100.0) & ~(t0 > 0.0)
        f_start = np.where(crawl, 0.0, split.frequency_hz)
        status = where_failed(crawl, Status.FLAP_CRANK_FRICTION)
        return Crank(f_start, np.maximum(t0, 0.0), slope, status)

    def supply(self, split: PowerSplit, f_hz: FloatArray) -> FlapSupply:
        """The DC flap motor's draw and energy flow at the crank speed 2 pi f; past 100 %
        throttle (an infeasible point) Eq 17's power."""
        split = dataclasses.replace(split, frequency_hz=f_hz)
        thr = split.throttle_flap
        in_range = (thr > 0.0) & (thr <= 100.0)
        state = operate(self.motor, np.where(in_range, thr, 0.0), omega_rad_s=2.0 * np.pi * f_hz)
        p_el = np.where(in_range, np.nan_to_num(np.asarray(state.power_electrical_w, float)), 0.0)
        p_flap_el = np.where(thr > 100.0, split.power_flap_w, p_el)
        flow = _energy_flow(state, in_range & (f_hz > 0))
        losses = {f"flap_motor_{k}": v for k, v in flow.items()}
        return FlapSupply(split, p_flap_el, p_flap_el, losses)


FlapFrequency = Eq18Flapping | LoadFlapping

FLAP_FREQUENCIES: Registry[FlapFrequency] = Registry(
    "readings.flap_frequency", {"fit": Eq18Flapping, "load": LoadFlapping}
)
"""``readings.flap_frequency``: Eq 18's f or the load-driven f, by name."""
