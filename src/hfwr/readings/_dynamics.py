"""Wing dynamics readings (``readings.wing_dynamics``, issue 14): how the wing moves.

``prescribed`` is the paper's reading (Eqs 3-12 at the reading's f and mu): today's path,
unchanged. ``simulated`` solves its own points: the crank, the passive pitch hinge and the
rotor move under their own torques (:mod:`hfwr.dynamics`), so f, mu, k and the rest pitch
emerge; it returns the same :class:`hfwr.point.PointBatch` shape (a
:class:`hfwr.dynamics.points.SimulatedPointBatch`), so sweeps, Eq 26 and the CLI work under
it. Under it Eq 25 is bypassed (``mu`` is the emergent upstroke fraction; the mu coupling
becomes :class:`EmergentCoupling`) and so is ``readings.flap_frequency`` (f emerges from the
crank).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from hfwr.config import Config
from hfwr.physics.aero.blade_element import Blade
from hfwr.readings._coupling import MuCoupling
from hfwr.readings._registry import Registry

__all__ = ["WING_DYNAMICS", "EmergentCoupling", "PrescribedDynamics", "SimulatedDynamics"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class EmergentCoupling:
    """The mu coupling under the simulated dynamics: mu is the emergent upstroke fraction of
    each point's limit cycle, Eq 25 is not used (one pass, no fixed point)."""

    name: ClassVar[str] = "emergent"
    description: ClassVar[str] = "mu is the simulated limit cycle's upstroke fraction (no Eq 25)"
    self_consistent: ClassVar[bool] = False
    efficiency_rule: ClassVar[str] = "mu emerges from each point's simulated limit cycle"
    #: how a sweep gets mu (hfwr.output.caveats.sweep_mu_rule)
    sweep_rule: ClassVar[str] = (
        "emergent: each point's upstroke fraction of its simulated limit cycle, as the stroke "
        "timing and as Eq 23's weight (Eq 25 and cycle.mu_fixed not used)"
    )
    #: how a single point gets mu (hfwr.output.caveats.point_mu_rule); the same as a sweep
    point_rule: ClassVar[str] = sweep_rule
    unfittable_parameter: ClassVar[str] = "mu_fixed"
    unfittable_reason: ClassVar[str] = (
        "under readings.wing_dynamics = 'simulated' mu emerges from the dynamics; neither "
        "mu_fixed nor mu_factor enters"
    )


@dataclass(frozen=True)
class PrescribedDynamics:
    """``prescribed``: the kinematics of Eqs 3-12 (the paper; today's path)."""

    name: ClassVar[str] = "prescribed"
    description: ClassVar[str] = "Eqs 3-12 at the reading's f and mu (the paper's kinematics)"
    #: mu comes from the dynamics (Eq 25 bypassed)
    emergent_mu: ClassVar[bool] = False

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> PrescribedDynamics:
        return cls()

    def couple_mu(self, coupling: MuCoupling) -> Any:
        """The mu coupling of ``readings.mu_coupling``, unchanged."""
        return coupling

    def evaluate(self, prescribed: Callable[..., Any], model: Any, *args: Any) -> Any:
        """The points by today's path ``prescribed(model, *args)``."""
        return prescribed(model, *args)

    def weight_mu(self, batch: Any, shape: tuple[int, ...], eq25: Callable[[], FloatArray]) -> Any:
        """Eq 23's weight over a sweep: Eq 25's mu."""
        return eq25()

    def summary_extra(self, batch: Any, i: int) -> dict[str, Any]:
        """Nothing beyond OperatingPoint's keys."""
        return {}


@dataclass(frozen=True)
class SimulatedDynamics:
    """``simulated``: the crank, the pitch hinge and the rotor integrated to their limit cycle
    (:mod:`hfwr.dynamics`; docs/model.md, "Simulated wing dynamics")."""

    name: ClassVar[str] = "simulated"
    description: ClassVar[str] = (
        "the crank, the passive pitch hinge and the rotor under their own torques; f, mu, k "
        "and the rest pitch emerge ([dynamics])"
    )
    emergent_mu: ClassVar[bool] = True

    cfg: Config
    _cache: dict[str, Any] = field(default_factory=dict, init=False, compare=False, repr=False)

    @classmethod
    def build(cls, cfg: Config, blade: Blade) -> SimulatedDynamics:
        return cls(cfg)

    def couple_mu(self, coupling: MuCoupling) -> Any:
        """Eq 25 is bypassed: :class:`EmergentCoupling`, whatever ``readings.mu_coupling``."""
        return EmergentCoupling()

    def guess_model(self) -> Any:
        """The prescribed reading the limit cycle starts from, built once: with Eq 18's f
        where the crank and the rotor move under their motors, with the load-driven f where
        either is held at constant speed (``dynamics.crank`` / ``dynamics.rotor``: the speeds
        they are held at are that reading's by definition). Not the load-driven f for the
        free case: as a mere start it cost a third of a simulated sweep (its nested
        bracketing at the C_L jump) and reaches the same limit cycles within 3e-8
        (docs/model.md)."""
        if "guess" not in self._cache:
            from hfwr.readings import build_model

            dyn = self.cfg.dynamics
            held = dyn.crank == "constant_speed" or dyn.rotor == "constant_speed"
            # explicit: readings.flap_frequency = "auto" would be the load-driven f under DC
            # motors, the slow start this avoids
            updates = {
                "readings.wing_dynamics": "prescribed",
                "readings.flap_frequency": "load" if held else "fit",
            }
            self._cache["guess"] = build_model(self.cfg.with_updates(updates))
        return self._cache["guess"]

    def evaluate(self, prescribed: Callable[..., Any], model: Any, *args: Any) -> Any:
        """The points solved by the simulated dynamics (``args`` = p, ratio, mu, omega, guess;
        mu is not used: it emerges)."""
        from hfwr.dynamics.points import simulate_points

        p, r, _, om, guess = args
        state = None
        if guess is not None and not isinstance(guess, tuple):
            # a continuation's WarmStart: its (Omega, v_i) and a simulated neighbour's state
            state = getattr(guess, "state", None)
            guess = (guess.omega, guess.v_i)
        if "packed" not in self._cache:
            from hfwr.dynamics.params import pack

            self._cache["packed"] = pack(model)
        return simulate_points(
            model, self.guess_model(), p, r, om, guess=guess, packed=self._cache["packed"],
            state=state,
        )

    def weight_mu(self, batch: Any, shape: tuple[int, ...], eq25: Callable[[], FloatArray]) -> Any:
        """Eq 23's weight over a sweep: each point's emergent mu."""
        return np.asarray(batch.mu).reshape(shape)

    def summary_extra(self, batch: Any, i: int) -> dict[str, Any]:
        """The simulated outputs of point ``i`` (issue 14, item 3)."""
        return dict(batch.summary_extra(i))


WingDynamics = PrescribedDynamics | SimulatedDynamics

WING_DYNAMICS: Registry[WingDynamics] = Registry(
    "readings.wing_dynamics", {"prescribed": PrescribedDynamics, "simulated": SimulatedDynamics}
)
"""``readings.wing_dynamics``: how the wing moves, prescribed (Eqs 3-12) or simulated."""
