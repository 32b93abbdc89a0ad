"""Pitch rate and acceleration of the prescribed passive pitch, the exact time derivatives of
Eqs 5-10 (issue 13), for the rotational and added-mass forces.

Eqs 5-10 move the pitch between its stops only during the transitions, the (1 - k) part of each
stroke (Eq 12): a half-sine of half-width Delta_up / 2 = (1 - k) mu / 2 around s = 0 and
s = mu on the upstroke stop, Delta_down / 2 = (1 - k)(1 - mu) / 2 around s = mu and s = 1 on
the downstroke stop (phases s = t f). So the pitch rate is finite, zero on the stops, and
shaped as a cosine arch within each transition:

    Eq 5  (0 <= s <= D_u/2):          phi_dot =  f A pi/D_u cos(pi s / D_u)
    Eq 7  (mu - D_u/2 <= s < mu):     phi_dot = -f A pi/D_u cos(pi (mu - s) / D_u)
    Eq 8  (mu <= s <= mu + D_d/2):    phi_dot = -f A pi/D_d cos(pi (s - mu) / D_d)
    Eq 10 (1 - D_d/2 <= s < 1):       phi_dot =  f A pi/D cos(pi (1 - s) / D)

with A = (phi_max - phi_min) / 2, D_u = (1 - k) mu, D_d = (1 - k)(1 - mu), D = D_d
(``readings.kinematics = "periodic"``) or 1 - mu (``"paper"``, Eq 10 as printed: its jump
at s = 1 - D_d/2 is a step whose impulse is not represented). The acceleration is the
derivative once more: ``-f^2 A (pi/D_u)^2 sin(pi s / D_u)`` on Eq 5, and so on; it jumps where
a transition meets a stop. Peak rate ``f A pi / D_u``: 123 rad/s at f = 15 Hz, mu = 0.5,
k = 0.9 and the 10-25 deg stops. A static wing (f = 0) and a zero-width transition (k = 1,
an instantaneous flip) have zero rates here.

The piece boundaries are those of :func:`hfwr.physics.kinematics.pitch_angle_scalar`; this
module can move into :mod:`hfwr.physics.kinematics` unchanged (it depends on nothing else).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Pitch
from hfwr.physics.elementwise import apply

__all__ = ["pitch_rate", "pitch_rate_grid", "pitch_rate_scalar", "pitch_rates"]

FloatArray = NDArray[np.float64]


@njit(cache=True)
def _arch(x: float, width: float, amp: float) -> tuple[float, float]:
    """(d/ds, d^2/ds^2) of amp sin(pi x / width) with dx/ds = 1."""
    if width <= 0.0:
        return 0.0, 0.0
    w = math.pi / width
    return amp * w * math.cos(w * x), -amp * w * w * math.sin(w * x)


@njit(cache=True)
def pitch_rate_scalar(
    s: float,
    f: float,
    mu: float,
    k: float,
    phi_min: float,
    phi_max: float,
    periodic: bool,
) -> tuple[float, float]:
    """(phi_dot [rad/s], phi_ddot [rad/s^2]) at phase ``s`` for frequency ``f`` [Hz]: the
    time derivatives of Eqs 5-10 (see the module docstring); (0, 0) where f <= 0."""
    if not f > 0.0:
        return 0.0, 0.0
    half = 0.5 * (phi_max - phi_min)
    d_up = (1.0 - k) * mu
    d_down = (1.0 - k) * (1.0 - mu)
    if s <= 0.5 * d_up:  # Eq 5: mid + half sin(pi s / d_up)
        d1, d2 = _arch(s, d_up, half)
    elif s < mu - 0.5 * d_up:  # Eq 6
        d1, d2 = 0.0, 0.0
    elif s < mu:  # Eq 7: mid + half sin(pi (mu - s) / d_up); d/ds flips the first derivative
        d1, d2 = _arch(mu - s, d_up, half)
        d1 = -d1
    elif s <= mu + 0.5 * d_down:  # Eq 8: mid - half sin(pi (s - mu) / d_down)
        d1, d2 = _arch(s - mu, d_down, -half)
    elif s < 1.0 - 0.5 * d_down:  # Eq 9
        d1, d2 = 0.0, 0.0
    else:  # Eq 10: mid - half sin(pi (1 - s) / den)
        den = d_down if periodic else 1.0 - mu
        d1, d2 = _arch(1.0 - s, den, -half)
        d1 = -d1
    return f * d1, f * f * d2


@njit(cache=True)
def pitch_rate_grid(
    f: FloatArray,
    s: FloatArray,
    mu: FloatArray,
    k: float,
    phi_min: float,
    phi_max: float,
    periodic: bool,
) -> tuple[FloatArray, FloatArray]:
    """:func:`pitch_rate_scalar` on a (points x time) grid, as
    :func:`hfwr.physics.kinematics.motion_grid`: point p (``f[p]`` [Hz], ``mu[p]``) at phases
    ``s[p, :]``; returns (phi_dot, phi_ddot) shaped like ``s``."""
    out = np.empty((2, *s.shape))
    for p in range(s.shape[0]):
        for t in range(s.shape[1]):
            out[0, p, t], out[1, p, t] = pitch_rate_scalar(
                s[p, t], f[p], mu[p], k, phi_min, phi_max, periodic
            )
    return out[0], out[1]


@njit(cache=True)
def _pitch_rate_loop(s, f, mu, k, phi_min, phi_max, periodic):
    out = np.empty((2, s.size))
    for i in range(s.size):
        out[0, i], out[1, i] = pitch_rate_scalar(
            s[i], f[i], mu[i], k[i], phi_min[i], phi_max[i], periodic
        )
    return out[0], out[1]


def pitch_rate(
    s: ArrayLike,
    f: ArrayLike,
    mu: ArrayLike,
    k: ArrayLike,
    phi_min: ArrayLike,
    phi_max: ArrayLike,
    *,
    periodic: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """(phi_dot [rad/s], phi_ddot [rad/s^2]) at phase ``s`` (broadcast) for frequency ``f``
    [Hz], upstroke fraction ``mu``, stepping fraction ``k`` and stops [rad] (Eqs 5-12
    differentiated; ``periodic`` as :func:`hfwr.physics.kinematics.pitch_angle`'s)."""
    inputs = (s, f, mu, k, phi_min, phi_max)
    d1, d2 = apply(_pitch_rate_loop, inputs, (periodic,))
    return d1, d2


def pitch_rates(
    pitch: Pitch, f: FloatArray, mu: FloatArray, s: FloatArray, *, periodic: bool = True
) -> tuple[FloatArray, FloatArray]:
    """(phi_dot, phi_ddot) of a 1-D batch of points (f [Hz], mu) at phases ``s`` (P, T), with
    the section's stops and k and the kinematics' ``periodic`` flag: the companion of
    :func:`hfwr.physics.kinematics.cycle_motion` for the kernel's unsteady terms."""
    pt = pitch
    return pitch_rate_grid(
        np.ascontiguousarray(f, dtype=np.float64),
        np.ascontiguousarray(s, dtype=np.float64),
        np.ascontiguousarray(mu, dtype=np.float64),
        float(pt.k),
        pt.phi_min,
        pt.phi_max,
        periodic,
    )
