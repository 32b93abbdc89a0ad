"""Apply a compiled scalar formula elementwise over broadcast numpy arrays.

The model's equations are scalar functions compiled by numba (``*_scalar`` in
:mod:`hfwr.physics.kinematics`, :mod:`hfwr.physics.aero.blade_element`,
:mod:`hfwr.physics.aero.coefficients`). The array API runs each through a compiled loop over
1-D arrays; :func:`apply` broadcasts the inputs, flattens them for the loop and gives the
results the broadcast shape (0-d for scalars).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "apply",
]

FloatArray = NDArray[np.float64]


def apply(
    loop: Callable[..., Any], inputs: tuple[ArrayLike, ...], extra: tuple[Any, ...] = ()
) -> tuple[FloatArray, ...]:
    """``loop(*flat_inputs, *extra)`` over the broadcast ``inputs``, results in their shape.

    ``loop`` takes equal-length 1-D float64 arrays (then ``extra``, passed as they are) and
    returns one array or a tuple of arrays of that length.
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in inputs))
    shape = arrays[0].shape
    out = loop(*(np.ascontiguousarray(a).ravel() for a in arrays), *extra)
    outs = out if isinstance(out, tuple) else (out,)
    return tuple(np.asarray(o, dtype=np.float64).reshape(shape) for o in outs)
