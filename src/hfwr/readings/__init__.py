"""The model of one configuration, built once: the discretised wing, the loaded polar and every
interpretation switch of ``[readings]`` resolved into a strategy object.

This is the one package that reads the reading switches; everything downstream asks the
:class:`Model` it is given (its strategies' capabilities, e.g.
``model.mu_coupling.self_consistent``, ``model.flap_frequency.from_load``, and their methods).

Families (one registry each: the config string -> the class):

========================  ========================  ==============================================
field                     registry                  strategies
========================  ========================  ==============================================
readings.motor_model      ROTATION_DRIVES           FitRotationDrive, DCRotationDrive
readings.flap_frequency   FLAP_FREQUENCIES          Eq18Flapping, LoadFlapping (``auto`` follows
                                                    the rotation drive's ``auto_flap_frequency``)
readings.mu_coupling      MU_COUPLINGS              WeightCoupling, KinematicCoupling
readings.inflow           INFLOWS                   MomentumInflow, NoInflow
readings.span_weighting   SPAN_WEIGHTINGS           DynamicPressureWeighting, AreaWeighting
readings.flap_inertia     FLAP_INERTIAS             DissipatedInertia, RecoveredInertia
readings.kinematics       KINEMATICS                PeriodicKinematics, PaperKinematics
readings.wing_dynamics    WING_DYNAMICS             PrescribedDynamics, SimulatedDynamics (issue
                                                    14; simulated replaces the mu coupling by
                                                    EmergentCoupling)
aero.polar                (:func:`make_polar`)      :class:`hfwr.physics.aero.coefficients.Polar`
========================  ========================  ==============================================

Adding a reading: one class in the family's module, one registry entry, and its test (and the
``Literal`` of the field in :mod:`hfwr.config`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from numpy.typing import ArrayLike

from hfwr.config import Config
from hfwr.physics.aero.blade_element import Blade, discretise
from hfwr.physics.aero.coefficients import Polar, make_polar
from hfwr.physics.kinematics import WingMotion
from hfwr.readings._aero import (
    INFLOWS,
    SPAN_WEIGHTINGS,
    AreaWeighting,
    DynamicPressureWeighting,
    Inflow,
    MomentumInflow,
    NoInflow,
    SpanWeighting,
)
from hfwr.readings._coupling import MU_COUPLINGS, KinematicCoupling, MuCoupling, WeightCoupling
from hfwr.readings._dynamics import (  # issue 14 hook
    WING_DYNAMICS,
    EmergentCoupling,
    PrescribedDynamics,
    SimulatedDynamics,
    WingDynamics,
)
from hfwr.readings._motors import (
    FLAP_FREQUENCIES,
    LOSS_PARTS,
    ROTATION_DRIVES,
    Crank,
    DCRotationDrive,
    Eq18Flapping,
    FitRotationDrive,
    FlapFrequency,
    FlapSupply,
    LoadFlapping,
    RotationDrive,
    RotorSupply,
)
from hfwr.readings._registry import Registry
from hfwr.readings._wing import (
    FLAP_INERTIAS,
    KINEMATICS,
    DissipatedInertia,
    FlapInertia,
    Kinematics,
    PaperKinematics,
    PeriodicKinematics,
    RecoveredInertia,
)

__all__ = [
    "AUTO",
    "FLAP_FREQUENCIES",
    "FLAP_INERTIAS",
    "INFLOWS",
    "KINEMATICS",
    "LOSS_PARTS",
    "MU_COUPLINGS",
    "REGISTRIES",
    "ROTATION_DRIVES",
    "SPAN_WEIGHTINGS",
    "WING_DYNAMICS",
    "AreaWeighting",
    "Crank",
    "DCRotationDrive",
    "DissipatedInertia",
    "DynamicPressureWeighting",
    "EmergentCoupling",
    "Eq18Flapping",
    "EvaluationCounter",
    "FitRotationDrive",
    "FlapSupply",
    "KinematicCoupling",
    "LoadFlapping",
    "Model",
    "MomentumInflow",
    "NoInflow",
    "PaperKinematics",
    "PeriodicKinematics",
    "PrescribedDynamics",
    "RecoveredInertia",
    "Registry",
    "ResolvedReadings",
    "RotorSupply",
    "SimulatedDynamics",
    "WeightCoupling",
    "build_model",
    "resolve_readings",
    "wing_motion",
]

#: ``readings.flap_frequency = "auto"``: the rotation drive's ``auto_flap_frequency``
AUTO = "auto"

#: every family's registry, by its ``[readings]`` field
REGISTRIES: dict[str, Registry[Any]] = {
    r.field: r
    for r in (
        ROTATION_DRIVES,
        FLAP_FREQUENCIES,
        MU_COUPLINGS,
        INFLOWS,
        SPAN_WEIGHTINGS,
        FLAP_INERTIAS,
        KINEMATICS,
        WING_DYNAMICS,
    )
}


@dataclass
class EvaluationCounter:
    """Work done by the cycle evaluation (for benchmarks): evaluations of one point's cycle,
    and of one (element, time) sample. Pass one to :func:`build_model` to count."""

    point_evaluations: int = 0
    sample_evaluations: int = 0
    #: of those, evaluations with the exact derivatives (:func:`hfwr.loads.evaluate_cycle_tangents`)
    tangent_point_evaluations: int = 0
    tangent_sample_evaluations: int = 0

    def add(self, points: int, samples: int) -> None:
        """Count ``points`` cycle evaluations of ``samples`` samples in all."""
        self.point_evaluations += points
        self.sample_evaluations += samples

    def add_tangent(self, points: int, samples: int) -> None:
        """Count ``points`` cycle evaluations with their derivatives (each one evaluation, as
        :meth:`add`, and also tallied apart: a sample with derivatives costs more)."""
        self.add(points, samples)
        self.tangent_point_evaluations += points
        self.tangent_sample_evaluations += samples

    def reset(self) -> None:
        """Back to zero."""
        self.point_evaluations = self.sample_evaluations = 0
        self.tangent_point_evaluations = self.tangent_sample_evaluations = 0

    def as_dict(self) -> dict[str, int]:
        """The counts by name."""
        return {
            "point_evaluations": self.point_evaluations,
            "sample_evaluations": self.sample_evaluations,
            "tangent_point_evaluations": self.tangent_point_evaluations,
            "tangent_sample_evaluations": self.tangent_sample_evaluations,
        }


@dataclass(frozen=True)
class ResolvedReadings:
    """Every ``[readings]`` switch of a configuration as its strategy object."""

    rotation_drive: RotationDrive
    flap_frequency: FlapFrequency
    mu_coupling: MuCoupling
    inflow: Inflow
    span_weighting: SpanWeighting
    flap_inertia: FlapInertia
    kinematics: Kinematics
    wing_dynamics: WingDynamics  # issue 14 hook


def resolve_readings(cfg: Config, blade: Blade | None = None) -> ResolvedReadings:
    """Resolve every ``[readings]`` switch once (``flap_frequency = "auto"`` included) into
    its strategy; ``blade`` defaults to the configuration's discretised wing.

    Raises ConfigError for a name no registry holds.
    """
    blade = discretise(cfg.geometry) if blade is None else blade
    r = cfg.readings
    drive_cls = ROTATION_DRIVES.get(r.motor_model)
    flap_name = drive_cls.auto_flap_frequency if r.flap_frequency == AUTO else r.flap_frequency
    dynamics = WING_DYNAMICS.get(r.wing_dynamics).build(cfg, blade)  # issue 14 hook
    return ResolvedReadings(
        rotation_drive=drive_cls.build(cfg, blade),
        flap_frequency=FLAP_FREQUENCIES.get(flap_name).build(cfg, blade),
        mu_coupling=dynamics.couple_mu(MU_COUPLINGS.get(r.mu_coupling).build(cfg, blade)),
        inflow=INFLOWS.get(r.inflow).build(cfg, blade),
        span_weighting=SPAN_WEIGHTINGS.get(r.span_weighting).build(cfg, blade),
        flap_inertia=FLAP_INERTIAS.get(r.flap_inertia).build(cfg, blade),
        kinematics=KINEMATICS.get(r.kinematics).build(cfg, blade),
        wing_dynamics=dynamics,
    )


@dataclass(frozen=True)
class Model:
    """A configuration made ready to evaluate: the discretised wing, the loaded polar, every
    reading's strategy, and an optional evaluation counter (benchmarks)."""

    cfg: Config
    blade: Blade
    polar: Polar
    rotation_drive: RotationDrive
    flap_frequency: FlapFrequency
    mu_coupling: MuCoupling
    inflow: Inflow
    span_weighting: SpanWeighting
    flap_inertia: FlapInertia
    kinematics: Kinematics
    wing_dynamics: WingDynamics  # issue 14 hook
    counter: EvaluationCounter | None = None

    @property
    def n_samples(self) -> int:
        """Time samples per stroke."""
        return self.cfg.numerics.samples_per_stroke


def build_model(cfg: Config, counter: EvaluationCounter | None = None) -> Model:
    """Discretise the wing, load the polar and resolve every reading once for a
    configuration; ``counter`` (optional) counts the cycle evaluations."""
    blade = discretise(cfg.geometry)
    res = resolve_readings(cfg, blade)
    strategies = {f.name: getattr(res, f.name) for f in fields(res)}
    nu = cfg.environment.kinematic_viscosity_m2_s  # the configured air's, for a Re-aware polar
    polar = make_polar(cfg.aero, cfg.resolve_path, kinematic_viscosity_m2_s=nu)
    return Model(cfg=cfg, blade=blade, polar=polar, counter=counter, **strategies)


def wing_motion(
    cfg: Config, f: ArrayLike, mu: ArrayLike, s: ArrayLike, *, k: ArrayLike | None = None
) -> WingMotion:
    """Flap and pitch motion (Eqs 3-12) of a configuration under its ``readings.kinematics``:
    :func:`hfwr.physics.kinematics.wing_motion` with the wing's sections and the reading's
    ``periodic`` flag (``k`` overrides ``pitch.k``)."""
    kin = KINEMATICS.get(cfg.readings.kinematics)()
    return kin.motion(cfg.flap, cfg.pitch, f, mu, s, k=k)
