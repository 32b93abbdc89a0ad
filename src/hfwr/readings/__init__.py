"""The model of one configuration, built once: the discretised wing, the loaded polar and
(issue 12) every interpretation switch of ``[readings]`` resolved into a strategy object.

This is the one module that reads the reading switches; everything downstream asks the
:class:`Model` it is given.
"""

from __future__ import annotations

from dataclasses import dataclass

from hfwr.config import Config
from hfwr.physics.aero.blade_element import Blade, discretise
from hfwr.physics.aero.coefficients import Polar, make_polar

__all__ = ["Model", "build_model"]


@dataclass(frozen=True)
class Model:
    """A configuration made ready to evaluate: the discretised wing and the loaded polar."""

    cfg: Config
    blade: Blade
    polar: Polar

    @property
    def n_samples(self) -> int:
        """Time samples per stroke."""
        return self.cfg.numerics.samples_per_stroke


def build_model(cfg: Config) -> Model:
    """Discretise the wing and load the polar once for a configuration."""
    return Model(
        cfg=cfg, blade=discretise(cfg.geometry), polar=make_polar(cfg.aero, cfg.resolve_path)
    )
