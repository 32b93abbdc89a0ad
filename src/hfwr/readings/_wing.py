"""Wing readings: the kinematics (``readings.kinematics``, Eqs 3-12) and the flap drive's
cycle-mean load (``readings.flap_inertia``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config, Flap, Pitch
from hfwr.physics import kinematics
from hfwr.physics.aero.blade_element import Blade
from hfwr.physics.kinematics import WingMotion
from hfwr.readings._registry import Registry

__all__ = [
    "FLAP_INERTIAS",
    "KINEMATICS",
    "DissipatedInertia",
    "PaperKinematics",
    "PeriodicKinematics",
    "RecoveredInertia",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class _Kinematics:
    """Eqs 3-12 under one reading (:mod:`hfwr.physics.kinematics` with its ``periodic`` flag)."""

    periodic: ClassVar[bool]

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> Self:
        return cls()

    def motion(
        self,
        flap: Flap,
        pitch: Pitch,
        f: ArrayLike,
        mu: ArrayLike,
        s: ArrayLike,
        *,
        k: ArrayLike | None = None,
    ) -> WingMotion:
        """:func:`hfwr.physics.kinematics.wing_motion` under this reading."""
        return kinematics.wing_motion(flap, pitch, f, mu, s, periodic=self.periodic, k=k)

    def cycle_motion(
        self, flap: Flap, pitch: Pitch, f: FloatArray, mu: FloatArray, s: FloatArray
    ) -> WingMotion:
        """:func:`hfwr.physics.kinematics.cycle_motion` under this reading."""
        return kinematics.cycle_motion(flap, pitch, f, mu, s, periodic=self.periodic)


@dataclass(frozen=True)
class PeriodicKinematics(_Kinematics):
    """``periodic``: the upstroke rises the full stroke in mu T, the downstroke falls back in
    (1 - mu) T (beta periodic and continuous for every mu); Eq 10 with Delta T_down."""

    name: ClassVar[str] = "periodic"
    description: ClassVar[str] = "periodic strokes, Eq 10 with Delta T_down"
    periodic: ClassVar[bool] = True


@dataclass(frozen=True)
class PaperKinematics(_Kinematics):
    """``paper``: Eqs 3-4 and 10 exactly as printed."""

    name: ClassVar[str] = "paper"
    description: ClassVar[str] = "Eqs 3-4 and 10 as printed"
    periodic: ClassVar[bool] = False


Kinematics = PeriodicKinematics | PaperKinematics

KINEMATICS: Registry[Kinematics] = Registry(
    "readings.kinematics", {"periodic": PeriodicKinematics, "paper": PaperKinematics}
)
"""``readings.kinematics``: the periodic or the printed Eqs 3-4 and 10, by name."""


@dataclass(frozen=True)
class DissipatedInertia:
    """``dissipated``: the flap drive delivers the mean of the positive part of the
    instantaneous aerodynamic plus inertial power (wing acceleration, centrifugal moment about
    the flap hinge); no energy is returned (no regeneration, no spring)."""

    name: ClassVar[str] = "dissipated"
    description: ClassVar[str] = "positive part of aerodynamic plus inertial power"

    inertia_kg_m2: float  # I_b, one wing about its flap hinge
    first_moment_kg_m: float  # S_b
    hinge_offset_m: float
    n_wings: int

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> DissipatedInertia:
        return cls(
            blade.flap_inertia_kg_m2,
            blade.flap_first_moment_kg_m,
            float(blade.hinge_offset),
            blade.n_wings,
        )

    def drive_power(
        self,
        flap_power_t: FloatArray,
        flap_power_w: FloatArray,
        weight: FloatArray,
        motion: WingMotion,
        omega: FloatArray,
    ) -> FloatArray:
        """Mean power the flap drive delivers [W] per point from the aerodynamic flap power
        per sample ``flap_power_t`` (P, 2n) [W], its mean ``flap_power_w``, the samples'
        cycle weights and the motion: hinge moment I_b beta'' plus the centrifugal moment
        Omega^2 sin(beta) (e S_b + I_b cos(beta)) (docs/model.md)."""
        drive_t, _ = self._drive_samples(flap_power_t, motion, omega)
        return np.asarray(np.sum(weight * np.maximum(drive_t, 0.0), axis=-1))

    def _drive_samples(
        self, flap_power_t: FloatArray, motion: WingMotion, omega: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The drive's power per sample (P, 2n) [W], aerodynamic plus inertial, and the
        inertial hinge moment m_in (P, 2n) [N m] it comes from."""
        i_b, s_b = self.inertia_kg_m2, self.first_moment_kg_m
        b = motion.beta
        m_in = i_b * motion.beta_ddot + np.square(omega)[:, None] * np.sin(b) * (
            self.hinge_offset_m * s_b + i_b * np.cos(b)
        )
        return flap_power_t + self.n_wings * m_in * motion.beta_dot, m_in

    def drive_power_tangents(
        self,
        flap_power_t: FloatArray,
        d_flap_power_t: FloatArray,
        flap_power_w: FloatArray,
        d_flap_power_w: FloatArray,
        weight: FloatArray,
        motion: WingMotion,
        omega: FloatArray,
        f: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`drive_power` and its derivatives (3, P) in (Omega, v_i, f), from the flap
        power's per sample ``d_flap_power_t`` (3, P, 2n). The positive part differentiates as
        its branch: H(P_t) dP_t (0 where the drive delivers nothing). The inertial moment
        depends on Omega (centrifugal, 2 Omega sin(beta) (e S_b + I_b cos(beta))) and on f
        (beta'' = f^2 x phase, beta' = f x phase: d/df of m_in beta' = (2 I_b beta'' + m_in)
        beta' / f); beta itself depends on the phase only."""
        i_b, s_b = self.inertia_kg_m2, self.first_moment_kg_m
        b = motion.beta
        arm = np.sin(b) * (self.hinge_offset_m * s_b + i_b * np.cos(b))
        drive_t, m_in = self._drive_samples(flap_power_t, motion, omega)
        on = weight * (drive_t > 0.0)
        value = np.asarray(np.sum(weight * np.maximum(drive_t, 0.0), axis=-1))
        f_ = np.asarray(f, float)
        inv_f = np.divide(1.0, f_, out=np.zeros_like(f_), where=f_ > 0)[:, None]
        d_t = d_flap_power_t.copy()
        d_t[0] += self.n_wings * 2.0 * omega[:, None] * arm * motion.beta_dot
        d_t[2] += self.n_wings * (2.0 * i_b * motion.beta_ddot + m_in) * motion.beta_dot * inv_f
        return value, np.asarray(np.sum(on * d_t, axis=-1))


@dataclass(frozen=True)
class RecoveredInertia:
    """``recovered``: the signed aerodynamic mean, every negative part returned (an ideal
    flywheel or spring); the inertial part averages to zero over a cycle."""

    name: ClassVar[str] = "recovered"
    description: ClassVar[str] = "signed aerodynamic mean (inertia recovered)"

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> RecoveredInertia:
        return cls()

    def drive_power(
        self,
        flap_power_t: FloatArray,
        flap_power_w: FloatArray,
        weight: FloatArray,
        motion: WingMotion,
        omega: FloatArray,
    ) -> FloatArray:
        """Mean power the flap drive delivers [W]: the mean aerodynamic flap power."""
        return flap_power_w

    def drive_power_tangents(
        self,
        flap_power_t: FloatArray,
        d_flap_power_t: FloatArray,
        flap_power_w: FloatArray,
        d_flap_power_w: FloatArray,
        weight: FloatArray,
        motion: WingMotion,
        omega: FloatArray,
        f: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`drive_power` and its derivatives (3, P) in (Omega, v_i, f): those of the
        mean aerodynamic flap power, ``d_flap_power_w``."""
        return flap_power_w, d_flap_power_w


FlapInertia = DissipatedInertia | RecoveredInertia

FLAP_INERTIAS: Registry[FlapInertia] = Registry(
    "readings.flap_inertia", {"dissipated": DissipatedInertia, "recovered": RecoveredInertia}
)
"""``readings.flap_inertia``: the flap drive's cycle-mean load, by name."""
