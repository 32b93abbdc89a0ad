"""Aerodynamic readings: the induced velocity (``readings.inflow``) and how a wing's
coefficient histories average its elements (``readings.span_weighting``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config
from hfwr.physics.aero.blade_element import Blade
from hfwr.physics.balance import (
    momentum_constant,
    momentum_residual,
    momentum_residual_slope,
    momentum_velocity,
)
from hfwr.readings._registry import Registry

__all__ = [
    "INFLOWS",
    "SPAN_WEIGHTINGS",
    "AreaWeighting",
    "DynamicPressureWeighting",
    "MomentumInflow",
    "NoInflow",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class _Disc:
    """The rotor disc of uniform momentum theory: k_mom = 2 rho A [kg/m]."""

    k_mom: float

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> Self:
        return cls(momentum_constant(cfg.environment.air_density_kg_m3, blade.disc_area))

    def velocity(self, thrust_n: ArrayLike) -> FloatArray:
        """The momentum-theory v_i [m/s] of a thrust [N] (a starting value for the solvers)."""
        return momentum_velocity(thrust_n, self.k_mom)


@dataclass(frozen=True)
class MomentumInflow(_Disc):
    """``momentum``: uniform momentum theory, T = 2 rho A v_i |v_i| with T the cycle-mean
    vertical force of all wings, solved together with the thrust it produces."""

    name: ClassVar[str] = "momentum"
    description: ClassVar[str] = "uniform momentum theory"
    #: v_i is an unknown of the equilibrium
    solved: ClassVar[bool] = True

    def residual(self, thrust_n: ArrayLike, v_i: ArrayLike) -> FloatArray:
        """T - 2 rho A v_i |v_i| [N] (:func:`hfwr.physics.balance.momentum_residual`)."""
        return momentum_residual(thrust_n, v_i, self.k_mom)

    def residual_tangents(
        self, d_thrust: FloatArray, v_i: ArrayLike
    ) -> FloatArray:
        """Derivatives (3, n) of :meth:`residual` in (Omega, v_i, f) from the thrust's,
        ``d_thrust`` (3, n): dT, less 2 rho A |v_i| in v_i."""
        d = np.array(d_thrust, dtype=float)
        d[1] += momentum_residual_slope(v_i, self.k_mom)
        return d


@dataclass(frozen=True)
class NoInflow(_Disc):
    """``none``: v_i = 0, the literal paper with no source for the induced velocity."""

    name: ClassVar[str] = "none"
    description: ClassVar[str] = "no induced velocity (literal)"
    solved: ClassVar[bool] = False

    def residual(self, thrust_n: ArrayLike, v_i: ArrayLike) -> FloatArray:
        """0 [N]: v_i is not an unknown."""
        return np.zeros(np.shape(thrust_n))

    def residual_tangents(self, d_thrust: FloatArray, v_i: ArrayLike) -> FloatArray:
        """0 (3, n): the residual is 0 everywhere."""
        return np.zeros(np.shape(d_thrust))


Inflow = MomentumInflow | NoInflow

INFLOWS: Registry[Inflow] = Registry(
    "readings.inflow", {"momentum": MomentumInflow, "none": NoInflow}
)
"""``readings.inflow``: the induced-velocity models by name."""


@dataclass(frozen=True)
class DynamicPressureWeighting:
    """``dynamic_pressure``: each element weighted by q c dr (q = |W|^2)."""

    name: ClassVar[str] = "dynamic_pressure"
    description: ClassVar[str] = "elements weighted by q*c*dr"

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> DynamicPressureWeighting:
        return cls()

    def weights(self, q: FloatArray, chord: FloatArray, dr: FloatArray) -> FloatArray:
        """Unnormalised element weights, q's shape."""
        return np.asarray(q * chord * dr)


@dataclass(frozen=True)
class AreaWeighting:
    """``uniform``: each element weighted by its area c dr (a plain mean for a constant
    chord)."""

    name: ClassVar[str] = "uniform"
    description: ClassVar[str] = "elements weighted by c*dr (area)"

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> AreaWeighting:
        return cls()

    def weights(self, q: FloatArray, chord: FloatArray, dr: FloatArray) -> FloatArray:
        """Unnormalised element weights, q's shape."""
        return np.broadcast_to(chord * dr, q.shape)


SpanWeighting = DynamicPressureWeighting | AreaWeighting

SPAN_WEIGHTINGS: Registry[SpanWeighting] = Registry(
    "readings.span_weighting",
    {"dynamic_pressure": DynamicPressureWeighting, "uniform": AreaWeighting},
)
"""``readings.span_weighting``: how a wing's C_z(t) averages its elements, by name."""
