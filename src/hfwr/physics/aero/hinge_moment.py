"""Chordwise centre of pressure and the aerodynamic moment about the pitch hinge (issue 13).

Sign convention: a moment is **positive nose-up** (it raises the leading edge, increasing phi
and alpha). A normal force F_n (positive towards the upper surface) acting at x (chords from
the leading edge) gives ``M = F_n (x0 - x) c`` about the pitch axis at x0 =
``geometry.pitch_axis_frac``: a lifting force aft of the axis pitches the nose down. The
chordwise force of a thin plate passes through the axis and gives no moment.

Points of action, per element:

- translational (Eq 16) normal force, at the centre of pressure x_cp(alpha):
  ``"dickinson"``: x_cp/c = 0.82 |alpha| / pi + 0.05 for |alpha| <= 90 deg (Dickinson, Lehmann &
  Sane 1999, their fit to the Robofly wing; as quoted by Whitney & Wood 2010, Eq. 2.8), mirrored
  beyond 90 deg where the wing moves trailing edge first, x_cp = 1 - x_cp(180 deg - |alpha|).
  The fit gives 0.46 at 90 deg, so x_cp jumps by 0.08 c at +-90 deg (as the published fit does
  not reach 0.5). ``"quarter_chord"``: thin-aerofoil theory, 1/4 (3/4 beyond 90 deg);
- rotational force: at the quarter chord (Theodorsen's circulatory lift, of which it is the
  pitch-rate part), mirrored likewise;
- added mass, the plate's own normal acceleration: at mid-chord; its coupling of pitch rate
  with the chordwise flow: at three-quarter chord (Theodorsen's pi rho b^2 U alpha_dot acts
  there, giving his -pi rho b^3 U alpha_dot / 2 about mid-chord); plus the added pitch inertia
  about mid-chord, ``-rho pi c^4 / 128 * phi_ddot * dr`` (Theodorsen's -pi rho b^4 / 8).

References
----------
Dickinson, M. H., Lehmann, F.-O. & Sane, S. P. (1999). *Science* 284, 1954-1960.
Whitney, J. P. & Wood, R. J. (2010). *J. Fluid Mech.* 660, 197-220.
Theodorsen, T. (1935). NACA Report 496.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.errors import ConfigError
from hfwr.physics.elementwise import apply

__all__ = [
    "COP_DICKINSON",
    "COP_QUARTER_CHORD",
    "centre_of_pressure",
    "centre_of_pressure_code",
    "centre_of_pressure_scalar",
    "element_hinge_moment_scalar",
    "hinge_moment",
    "moment_about_axis_scalar",
]

FloatArray = NDArray[np.float64]

COP_DICKINSON = 0
"""Kernel code of ``aero.centre_of_pressure = "dickinson"``."""
COP_QUARTER_CHORD = 1
"""Kernel code of ``aero.centre_of_pressure = "quarter_chord"``."""
_HALF_PI = 0.5 * math.pi
_TWO_PI = 2.0 * math.pi


def centre_of_pressure_code(name: str) -> int:
    """The kernel code of ``aero.centre_of_pressure``."""
    codes = {"dickinson": COP_DICKINSON, "quarter_chord": COP_QUARTER_CHORD}
    if name not in codes:
        raise ConfigError(
            f"aero.centre_of_pressure = {name!r}: must be 'dickinson' or 'quarter_chord'"
        )
    return codes[name]


@njit(cache=True)
def _fold(alpha: float) -> tuple[float, bool]:
    """(|alpha| folded into [0, pi/2], whether the wing moves trailing edge first)."""
    a = abs(math.pi - (math.pi - alpha) % _TWO_PI)  # |alpha| wrapped into [0, pi]
    if a > _HALF_PI:
        return math.pi - a, True
    return a, False


@njit(cache=True)
def centre_of_pressure_scalar(alpha: float, code: int) -> float:
    """Chordwise centre of pressure x_cp / c [-] from the leading edge at alpha [rad] (see the
    module docstring; ``code`` COP_DICKINSON or COP_QUARTER_CHORD)."""
    a, reversed_flow = _fold(alpha)
    x = 0.82 * a / math.pi + 0.05 if code == COP_DICKINSON else 0.25
    return 1.0 - x if reversed_flow else x


@njit(cache=True)
def moment_about_axis_scalar(
    f_n: float, x_frac: float, pitch_axis_frac: float, chord: float
) -> float:
    """M = F_n (x0 - x) c [N m] about the pitch axis at x0 of a normal force F_n [N] acting at
    x (both in chords from the leading edge); positive nose-up."""
    return f_n * (pitch_axis_frac - x_frac) * chord


@njit(cache=True)
def element_hinge_moment_scalar(
    f_n: float,
    f_rot: float,
    f_am_own: float,
    f_am_coupling: float,
    phi_ddot: float,
    alpha: float,
    pitch_axis_frac: float,
    chord: float,
    dr: float,
    rho: float,
    cop_code: int,
) -> float:
    """Aerodynamic moment about the pitch axis of one element [N m], positive nose-up: the
    translational normal force ``f_n`` at x_cp(alpha), the rotational force ``f_rot`` at the
    quarter chord, the added-mass force's own part ``f_am_own`` at mid-chord and its coupling
    part ``f_am_coupling`` at three-quarter chord (mirrored for trailing-edge-first flow), and
    the added pitch inertia -rho pi c^4/128 phi_ddot dr (all forces [N], normal to the chord)."""
    _, reversed_flow = _fold(alpha)
    x_rot = 0.75 if reversed_flow else 0.25
    x_coupling = 0.25 if reversed_flow else 0.75
    m = moment_about_axis_scalar(
        f_n, centre_of_pressure_scalar(alpha, cop_code), pitch_axis_frac, chord
    )
    m += moment_about_axis_scalar(f_rot, x_rot, pitch_axis_frac, chord)
    m += moment_about_axis_scalar(f_am_own, 0.5, pitch_axis_frac, chord)
    m += moment_about_axis_scalar(f_am_coupling, x_coupling, pitch_axis_frac, chord)
    return m - rho * math.pi * chord**4 / 128.0 * phi_ddot * dr


@njit(cache=True)
def _cop_loop(alpha, code):
    out = np.empty(alpha.size)
    for i in range(alpha.size):
        out[i] = centre_of_pressure_scalar(alpha[i], code)
    return out


@njit(cache=True)
def _moment_loop(f_n, f_rot, f_own, f_cpl, phi_ddot, alpha, chord, dr, x0, rho, code):
    out = np.empty(f_n.size)
    for i in range(f_n.size):
        out[i] = element_hinge_moment_scalar(
            f_n[i],
            f_rot[i],
            f_own[i],
            f_cpl[i],
            phi_ddot[i],
            alpha[i],
            x0,
            chord[i],
            dr[i],
            rho,
            code,
        )
    return out


def centre_of_pressure(alpha: ArrayLike, model: str = "dickinson") -> FloatArray:
    """x_cp / c [-] from the leading edge at alpha [rad] (``model`` as
    ``aero.centre_of_pressure``)."""
    return apply(_cop_loop, (alpha,), (centre_of_pressure_code(model),))[0]


def hinge_moment(
    f_n: ArrayLike,
    alpha: ArrayLike,
    chord: ArrayLike,
    pitch_axis_frac: float,
    *,
    f_rot: ArrayLike = 0.0,
    f_am_own: ArrayLike = 0.0,
    f_am_coupling: ArrayLike = 0.0,
    phi_ddot: ArrayLike = 0.0,
    dr: ArrayLike = 0.0,
    rho: float = 0.0,
    model: str = "dickinson",
) -> FloatArray:
    """Aerodynamic moment about the pitch axis [N m] per element and sample (broadcast),
    positive nose-up (see :func:`element_hinge_moment_scalar`); the unsteady parts default to
    zero, leaving the translational normal force ``f_n`` [N] at x_cp(alpha)."""
    inputs = (f_n, f_rot, f_am_own, f_am_coupling, phi_ddot, alpha, chord, dr)
    extra = (float(pitch_axis_frac), float(rho), centre_of_pressure_code(model))
    return apply(_moment_loop, inputs, extra)[0]
