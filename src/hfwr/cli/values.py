"""Options that take several values: a number, a comma list or start:stop:step.

Two ways to combine several options: :func:`paired` (elementwise, a single value broadcast;
``power`` and ``kinematics``) and :func:`combinations` (every combination; ``point``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hfwr.errors import InputError
from hfwr.ranges import MAX_VALUES, parse_range

__all__ = ["Values", "combinations", "paired", "values"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Values:
    """The numbers an option was given, and whether they were written as a list or range."""

    option: str
    numbers: list[float]
    is_list: bool


def values(
    text: str | None,
    option: str,
    default: float | None = None,
    limit: int = MAX_VALUES,
    hint: str = "",
) -> Values:
    """Parse ``text`` (a number, ``a,b,c`` or ``start:stop:step``); ``default`` when None.

    A list of one (``10,``) still counts as a list: the command answers with a list. At most
    ``limit`` values (``hint`` says how to allow more).
    """
    if text is None:
        if default is None:
            raise InputError(f"{option}: a value is required")
        return Values(option, [float(default)], False)
    return Values(option, parse_range(text, option, limit, hint), "," in text or ":" in text)


def paired(a: Values, b: Values) -> tuple[FloatArray, FloatArray]:
    """Two value lists paired elementwise; a single value is broadcast to the other's length."""
    va, vb = a.numbers, b.numbers
    if len(va) != len(vb) and len(va) != 1 and len(vb) != 1:
        raise InputError(
            f"{a.option} has {len(va)} values and {b.option} has {len(vb)}: give lists of equal "
            "length (paired) or a single value (used for all)"
        )
    x, y = np.broadcast_arrays(np.asarray(va, float), np.asarray(vb, float))
    return np.array(x), np.array(y)


def combinations(*options: Values) -> list[tuple[float, ...]]:
    """Every combination of the options' values, the first option varying slowest."""
    return list(itertools.product(*(o.numbers for o in options)))
