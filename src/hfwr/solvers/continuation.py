"""Continuation over a grid of problems: the order in which neighbours are solved so that each
starts from a solved one, knowing nothing of what is solved.

A grid of shape ``shape`` (flat indices in C order) is cut into *waves*, the slices along one
axis in a given order; every problem of a wave starts from the problem at the same position in
the previous wave. The problems of a wave are independent of each other, so a wave is solved as
one batch: batching stays as wide as the grid's other axes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["waves"]

IntArray = NDArray[np.int_]


def waves(
    shape: Sequence[int], axis: int, order: Sequence[int] | None = None
) -> list[tuple[IntArray, IntArray | None]]:
    """(flat indices of the wave, flat indices of the problems they start from) for each slice
    of a grid of ``shape`` along ``axis``, taken in ``order`` (default 0, 1, ...); the first
    wave starts from nothing (None). Positions correspond: the k-th problem of a wave starts from
    the k-th problem of the previous one."""
    shape = tuple(int(s) for s in shape)
    flat = np.arange(int(np.prod(shape))).reshape(shape)
    seq = range(shape[axis]) if order is None else [int(i) for i in order]
    out: list[tuple[IntArray, IntArray | None]] = []
    prev: IntArray | None = None
    for i in seq:
        cur = np.take(flat, i, axis=axis).ravel()
        out.append((cur, prev))
        prev = cur
    return out
