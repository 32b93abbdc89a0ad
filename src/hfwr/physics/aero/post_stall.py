"""Flat-plate post-stall coefficients over -180..180 deg, and the blend that joins them to a
section polar trusted only near alpha = 0 (issue 13).

Model (fully separated flow on a thin plate): the pressure force is normal to the plate,
``C_N = C_N,90 sin(alpha)``, and skin friction acts along the chord,
``C_A = C_A,0 cos(alpha)`` with ``C_A,0 = 2 * 1.328 / sqrt(Re)`` (laminar Blasius friction on both
faces). Resolved on the flow,

    C_L = C_N cos(alpha) - C_A sin(alpha) = (C_N,90 - C_A,0) sin(alpha) cos(alpha)
    C_D = C_N sin(alpha) + C_A cos(alpha) = C_N,90 sin^2(alpha) + C_A,0 cos^2(alpha)

so C_L is odd and C_D even and positive, both pi-periodic (a plate moving trailing edge first
is the same plate). ``C_N,90 sin(alpha)`` is the leading term of Viterna & Corrigan (1982),
whose C_L = (C_D,max / 2) sin 2 alpha and C_D = C_D,max sin^2 alpha are exactly this normal
force; their stall-matching terms (A_2 cos^2 alpha / sin alpha, B_2 cos alpha) are replaced
here by the blend. The default C_N,90 = 1.98 is the drag of a two-dimensional flat plate
normal to the flow (Hoerner 1965, ch. 3): blade elements are two-dimensional sections.

References
----------
Viterna, L. A. & Corrigan, R. D. (1982). Fixed pitch rotor performance of large horizontal
axis wind turbines. NASA CP-2230, 69-85.
Hoerner, S. F. (1965). *Fluid-Dynamic Drag*, ch. 3 (flat plate normal to the flow, C_D = 1.98).
Schlichting, H. & Gersten, K. (2017). *Boundary-Layer Theory*, 9th ed., ch. 6 (Blasius
friction, C_f = 1.328 / sqrt(Re) per face).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.physics.elementwise import apply

__all__ = [
    "BLASIUS_FRICTION",
    "CN90_FLAT_PLATE",
    "blend_weight",
    "blend_weight_scalar",
    "flat_plate",
    "flat_plate_scalar",
    "laminar_friction",
]

FloatArray = NDArray[np.float64]

CN90_FLAT_PLATE = 1.98
"""Normal-force (= drag) coefficient of a 2-D flat plate normal to the flow [-] (Hoerner 1965)."""

BLASIUS_FRICTION = 1.328
"""Blasius laminar friction coefficient times sqrt(Re), one face [-]."""


@njit(cache=True)
def laminar_friction(re: float) -> float:
    """Chordwise friction coefficient C_A,0 = 2 * 1.328 / sqrt(Re) of both faces [-]."""
    return 2.0 * BLASIUS_FRICTION / math.sqrt(re)


@njit(cache=True)
def flat_plate_scalar(alpha: float, re: float, cn90: float) -> tuple[float, float]:
    """(C_L, C_D) [-] of the flat-plate post-stall model at alpha [rad] and Reynolds number
    ``re`` [-], normal-force coefficient ``cn90`` at 90 deg (see the module docstring)."""
    s, c = math.sin(alpha), math.cos(alpha)
    ca0 = laminar_friction(re)
    return (cn90 - ca0) * s * c, cn90 * s * s + ca0 * c * c


@njit(cache=True)
def blend_weight_scalar(alpha: float, lower: float, upper: float, width: float) -> float:
    """Weight [-] of the section polar in the blend at alpha [rad]: 1 on
    [lower + width, upper - width], 0 outside [lower, upper], a raised cosine in between
    (C1: no jump in value or slope of the weight). ``width`` [rad] > 0."""
    if alpha <= lower or alpha >= upper:
        return 0.0
    d = min(alpha - lower, upper - alpha)
    if d >= width:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * d / width))


@njit(cache=True)
def _flat_plate_loop(alpha, re, cn90):
    out = np.empty((2, alpha.size))
    for i in range(alpha.size):
        out[0, i], out[1, i] = flat_plate_scalar(alpha[i], re[i], cn90)
    return out[0], out[1]


@njit(cache=True)
def _blend_loop(alpha, lower, upper, width):
    out = np.empty(alpha.size)
    for i in range(alpha.size):
        out[i] = blend_weight_scalar(alpha[i], lower[i], upper[i], width)
    return out


def flat_plate(
    alpha: ArrayLike, re: ArrayLike, cn90: float = CN90_FLAT_PLATE
) -> tuple[FloatArray, FloatArray]:
    """Flat-plate post-stall (C_L, C_D) [-] at alpha [rad] and Reynolds number ``re`` [-]
    (broadcast); see the module docstring for the model and its sources."""
    cl, cd = apply(_flat_plate_loop, (alpha, re), (float(cn90),))
    return cl, cd


def blend_weight(alpha: ArrayLike, lower: ArrayLike, upper: ArrayLike, width: float) -> FloatArray:
    """Weight [-] of the section polar at alpha [rad] inside its trusted window
    [lower, upper] [rad] with a raised-cosine ramp of ``width`` [rad] inside each edge."""
    return apply(_blend_loop, (alpha, lower, upper), (float(width),))[0]
