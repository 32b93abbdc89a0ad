"""How Eq 25's mu enters the model (``readings.mu_coupling``, docs/model.md "Eq 25")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from hfwr.config import Config
from hfwr.physics.aero.blade_element import Blade
from hfwr.readings._registry import Registry

__all__ = ["MU_COUPLINGS", "KinematicCoupling", "WeightCoupling"]


@dataclass(frozen=True)
class WeightCoupling:
    """``weight``: the kinematics run at ``cycle.mu_fixed``; Eq 25's mu only weights Eq 23."""

    name: ClassVar[str] = "weight"
    description: ClassVar[str] = "kinematics at cycle.mu_fixed, Eq 25's mu only weights Eq 23"
    #: mu is a fixed point of Eqs 3-25 over the ratio sweep (else one pass)
    self_consistent: ClassVar[bool] = False
    #: how the constant-lift analysis (Eq 26) gets mu at (P, ratio)
    efficiency_rule: ClassVar[str] = "kinematics at cycle.mu_fixed"
    #: how a power x ratio sweep gets mu (``{mu_fixed}``: cycle.mu_fixed), as printed
    sweep_rule: ClassVar[str] = (
        "Eq 25 over the swept ratios, as Eq 23's weight only; kinematic μ = "
        "cycle.mu_fixed = {mu_fixed:g}"
    )
    #: the [cycle] parameter lift data cannot identify under this reading, and why
    unfittable_parameter: ClassVar[str] = "mu_factor"
    unfittable_reason: ClassVar[str] = (
        "under readings.mu_coupling = 'weight' Eq 25's mu only weights Eq 23's coefficient "
        "C_Z, not the physical lift, so lift data cannot fit it; fit mu_fixed, or use "
        "mu_coupling = 'kinematic' in --config"
    )

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> WeightCoupling:
        return cls()


@dataclass(frozen=True)
class KinematicCoupling:
    """``kinematic``: mu sets the stroke durations; over a ratio sweep it is the fixed point
    of Eqs 3-25 (:func:`hfwr.physics.cycle.solve_mu_fixed_point`)."""

    name: ClassVar[str] = "kinematic"
    description: ClassVar[str] = (
        "mu sets stroke durations, fixed point of Eqs 23-25 over the ratio sweep"
    )
    self_consistent: ClassVar[bool] = True
    efficiency_rule: ClassVar[str] = (
        "self-consistent mu of the full ratio sweep at P, on a 25-power grid, linear in P"
    )
    sweep_rule: ClassVar[str] = (
        "Eq 25 over the swept ratios, self-consistent: the fixed point of Eqs 3-25 sets both "
        "the stroke timing and Eq 23's weight (start cycle.mu_fixed = {mu_fixed:g})"
    )
    unfittable_parameter: ClassVar[str] = "mu_fixed"
    unfittable_reason: ClassVar[str] = (
        "under readings.mu_coupling = 'kinematic' mu comes from Eq 25's fixed point, mu_fixed "
        "is only its start; fit mu_factor instead"
    )

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> KinematicCoupling:
        return cls()


MuCoupling = WeightCoupling | KinematicCoupling

MU_COUPLINGS: Registry[MuCoupling] = Registry(
    "readings.mu_coupling", {"weight": WeightCoupling, "kinematic": KinematicCoupling}
)
"""``readings.mu_coupling``: what Eq 25's mu does (weight only, or the fixed point), by name."""
