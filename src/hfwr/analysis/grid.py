"""The grids analyses run over: defaults, the ``a,b,c`` / ``start:stop:step`` range syntax,
and the checks of a (power, ratio) sweep grid."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config
from hfwr.errors import InputError
from hfwr.physics.power import check_power, check_ratio
from hfwr.ranges import parse_range

__all__ = ["DEFAULT_LIFTS", "DEFAULT_POWERS", "DEFAULT_RATIOS", "check_grid", "parse_range"]

FloatArray = NDArray[np.float64]

DEFAULT_POWERS = (10.0, 15.0, 20.0, 25.0, 30.0)  # [W]
"""The total electrical powers of the default sweep [W] (paper Fig 16: 10-30 W, step 5)."""
DEFAULT_RATIOS = tuple(np.round(np.linspace(0.0, 1.0, 11), 10))
"""The hybrid ratios of the default sweep [-] (0 to 1, step 0.1)."""
DEFAULT_LIFTS = (30.0, 35.0, 40.0)  # [g]
"""The constant-lift targets of the default efficiency analysis [g] (paper Fig 21)."""


def check_grid(powers: ArrayLike, ratios: ArrayLike, cfg: Config) -> tuple[FloatArray, FloatArray]:
    """Powers [W] and ratios of a sweep as float arrays; InputError unless every power is
    above the idle draw, every ratio in [0, 1], values distinct and at least two ratios (Eq 25
    normalises over them)."""
    p = np.atleast_1d(np.asarray(powers, float))
    r = np.atleast_1d(np.asarray(ratios, float))
    check_power(p, cfg.motors)
    check_ratio(r)
    if len(set(p.tolist())) != p.size:
        raise InputError("power: values must be distinct")
    if len(set(r.tolist())) != r.size:
        raise InputError("ratios: values must be distinct")
    if r.size < 2:
        raise InputError(
            "ratios: a sweep needs at least two hybrid ratios (Eq 25 normalises over them)"
        )
    return p, r
