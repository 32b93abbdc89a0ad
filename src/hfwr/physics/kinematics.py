"""Wing kinematics of the Hybrid FWR, Eqs 3-12.

Time enters as the cycle phase ``s = t f`` in [0, 1): the upstroke is s in [0, mu), the
downstroke s in [mu, 1); t = 0 is the start of the upstroke, with beta at its minimum. Writing
the equations in phase keeps f = 0 (a static wing, hybrid ratio 0) free of any division by f.
All functions broadcast: batch dimensions first, time last. Each equation is written once, as
a scalar function compiled by numba (``*_scalar``); the array functions apply it elementwise
(:func:`hfwr.physics.elementwise.apply`) and the cycle evaluation on its (points x time) grid
(:func:`cycle_motion`), without numpy temporaries.

Readings (``readings.kinematics``, resolved by :mod:`hfwr.readings` into the ``periodic``
flag every function here takes):

- ``"periodic"`` (``periodic=True``, default): the upstroke rises by the full stroke
  2 beta_AMP in mu T and the downstroke falls back in (1 - mu) T, so beta is periodic and
  continuous for every mu; Eq 10 uses Delta T_down (Eq 12) so phi is continuous.
- ``"paper"`` (``periodic=False``): Eqs 3, 4 and 10 exactly as printed. Eq 3/4 then rise by
  2 mu beta_AMP and fall by 2 (1 - mu) beta_AMP (periodic only for mu = 0.5; beta jumps at
  s = mu and s = 1), and Eq 10's T_down makes phi jump at s = 1 - Delta_down / 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Flap, Pitch
from hfwr.physics.elementwise import apply

__all__ = [
    "WingMotion",
    "check_mu",
    "cycle_motion",
    "flap_acceleration",
    "flap_angle",
    "flap_rate",
    "motion_grid",
    "motion_scalar",
    "pitch_angle",
    "pitch_angle_scalar",
    "stroke_phases",
    "wing_motion",
]

FloatArray = NDArray[np.float64]


@njit(cache=True)
def _safe(x: float) -> float:
    """x where x != 0, else 1 (a denominator whose zero case is masked out by the caller)."""
    return x if x != 0.0 else 1.0


@njit(cache=True)
def _phases(mu: FloatArray, n: int) -> tuple[FloatArray, FloatArray]:
    """Phases and weights (P, 2n) for a 1-D batch of mu: upstroke samples mu (j + 1/2) / n with
    weight mu / n, downstroke samples mu + (1 - mu)(j + 1/2) / n with weight (1 - mu) / n."""
    s = np.empty((mu.size, 2 * n))
    w = np.empty((mu.size, 2 * n))
    for p in range(mu.size):
        m = mu[p]
        for j in range(n):
            u = (j + 0.5) / n
            s[p, j] = m * u
            s[p, n + j] = m + (1.0 - m) * u
            w[p, j] = m / n
            w[p, n + j] = (1 - m) / n
    return s, w


def stroke_phases(mu: ArrayLike, n: int) -> tuple[FloatArray, FloatArray]:
    """Sampling phases of one cycle: n midpoints in each stroke, shape (..., 2n).

    Returns (s, weight): the phase s = t/T and each sample's share of the cycle (mu/n in the
    upstroke, (1 - mu)/n in the downstroke), so ``sum(weight * x)`` is the cycle time-mean of x.
    """
    m = np.asarray(mu, float)
    s, w = _phases(np.ascontiguousarray(m.ravel()), int(n))
    return s.reshape((*m.shape, 2 * n)), w.reshape((*m.shape, 2 * n))


@njit(cache=True)
def motion_grid(
    f: FloatArray,
    s: FloatArray,
    mu: FloatArray,
    k: float,
    beta_init: float,
    beta_amp: float,
    beta_rest: float,
    phi_min: float,
    phi_max: float,
    phi_rest: float,
    periodic: bool,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`motion_scalar` on a grid: point p (``f[p]`` [Hz], ``mu[p]``) at phases ``s[p, :]``;
    returns (beta, beta_dot, phi, beta_ddot), each shaped like ``s``."""
    out = np.empty((4, *s.shape))
    for p in range(s.shape[0]):
        for t in range(s.shape[1]):
            out[0, p, t], out[1, p, t], out[2, p, t], out[3, p, t] = motion_scalar(
                s[p, t],
                f[p],
                mu[p],
                k,
                beta_init,
                beta_amp,
                beta_rest,
                phi_min,
                phi_max,
                phi_rest,
                periodic,
            )
    return out[0], out[1], out[2], out[3]


@njit(cache=True)
def flap_angle_scalar(
    s: float, mu: float, beta_init: float, beta_amp: float, periodic: bool
) -> float:
    """Flap angle beta [rad] at one phase (Eq 4; see :func:`flap_angle`)."""
    if s < mu:
        amp_up = beta_amp if periodic else beta_amp * mu
        return beta_init - amp_up * math.cos(math.pi * s / _safe(mu))
    amp_down = beta_amp if periodic else beta_amp * (1.0 - mu)
    return beta_init + amp_down * math.cos(math.pi * (s - mu) / _safe(1.0 - mu))


@njit(cache=True)
def _rate_terms(
    s: float, f: float, mu: float, beta_amp: float, periodic: bool
) -> tuple[float, float, float]:
    """Eq 3's pieces for the stroke that holds phase ``s``: (rate amplitude [rad/s], stroke
    angle [rad], its rate pi f / mu or pi f / (1 - mu) [rad/s]), signed negative on the
    downstroke through the amplitude."""
    if s < mu:
        w = math.pi * f / _safe(mu)
        k = beta_amp * w if periodic else math.pi * beta_amp * f
        return k, math.pi * s / _safe(mu), w
    w = math.pi * f / _safe(1.0 - mu)
    k = beta_amp * w if periodic else math.pi * beta_amp * f
    return -k, math.pi * (s - mu) / _safe(1.0 - mu), w


@njit(cache=True)
def flap_rate_scalar(s: float, f: float, mu: float, beta_amp: float, periodic: bool) -> float:
    """Flap rate dbeta/dt [rad/s] at one phase (Eq 3; see :func:`flap_rate`)."""
    k, x, _ = _rate_terms(s, f, mu, beta_amp, periodic)
    return k * math.sin(x)


@njit(cache=True)
def flap_acceleration_scalar(
    s: float, f: float, mu: float, beta_amp: float, periodic: bool
) -> float:
    """Flap acceleration d^2beta/dt^2 [rad/s^2] at one phase (see :func:`flap_acceleration`)."""
    k, x, w = _rate_terms(s, f, mu, beta_amp, periodic)
    return k * w * math.cos(x)


@njit(cache=True)
def pitch_angle_scalar(
    s: float, mu: float, k: float, phi_min: float, phi_max: float, periodic: bool
) -> float:
    """Passive pitch angle phi [rad] at one phase (Eqs 5-12; see :func:`pitch_angle`)."""
    mid = 0.5 * (phi_max + phi_min)
    half = 0.5 * (phi_max - phi_min)
    d_up = (1.0 - k) * mu
    d_down = (1.0 - k) * (1.0 - mu)
    if s <= 0.5 * d_up:
        return mid + half * math.sin(math.pi * s / _safe(d_up))  # Eq 5
    if s < mu - 0.5 * d_up:
        return phi_max  # Eq 6
    if s < mu:
        return mid + half * math.sin(math.pi * (mu - s) / _safe(d_up))  # Eq 7
    if s <= mu + 0.5 * d_down:
        return mid - half * math.sin(math.pi * (s - mu) / _safe(d_down))  # Eq 8
    if s < 1.0 - 0.5 * d_down:
        return phi_min  # Eq 9
    eq10_den = _safe(d_down) if periodic else _safe(1.0 - mu)
    return mid - half * math.sin(math.pi * (1.0 - s) / eq10_den)  # Eq 10


@njit(cache=True)
def motion_scalar(
    s: float,
    f: float,
    mu: float,
    k: float,
    beta_init: float,
    beta_amp: float,
    beta_rest: float,
    phi_min: float,
    phi_max: float,
    phi_rest: float,
    periodic: bool,
) -> tuple[float, float, float, float]:
    """(beta [rad], beta_dot [rad/s], phi [rad], beta_ddot [rad/s^2]) at one phase (Eqs 3-12;
    see :func:`wing_motion`); the static wing's rest state where f <= 0."""
    if not f > 0.0:
        return beta_rest, 0.0, phi_rest, 0.0
    return (
        flap_angle_scalar(s, mu, beta_init, beta_amp, periodic),
        flap_rate_scalar(s, f, mu, beta_amp, periodic),
        pitch_angle_scalar(s, mu, k, phi_min, phi_max, periodic),
        flap_acceleration_scalar(s, f, mu, beta_amp, periodic),
    )


@njit(cache=True)
def _flap_angle_loop(s, mu, beta_init, beta_amp, periodic):
    out = np.empty(s.size)
    for i in range(s.size):
        out[i] = flap_angle_scalar(s[i], mu[i], beta_init[i], beta_amp[i], periodic)
    return out


@njit(cache=True)
def _flap_rate_loop(s, f, mu, beta_amp, periodic):
    out = np.empty(s.size)
    for i in range(s.size):
        out[i] = flap_rate_scalar(s[i], f[i], mu[i], beta_amp[i], periodic)
    return out


@njit(cache=True)
def _flap_acceleration_loop(s, f, mu, beta_amp, periodic):
    out = np.empty(s.size)
    for i in range(s.size):
        out[i] = flap_acceleration_scalar(s[i], f[i], mu[i], beta_amp[i], periodic)
    return out


@njit(cache=True)
def _pitch_angle_loop(s, mu, k, phi_min, phi_max, periodic):
    out = np.empty(s.size)
    for i in range(s.size):
        out[i] = pitch_angle_scalar(s[i], mu[i], k[i], phi_min[i], phi_max[i], periodic)
    return out


@njit(cache=True)
def _motion_loop(s, f, mu, k, b0, ba, b_rest, lo, hi, phi_rest, periodic):
    out = np.empty((4, s.size))
    for i in range(s.size):
        out[0, i], out[1, i], out[2, i], out[3, i] = motion_scalar(
            s[i], f[i], mu[i], k[i], b0, ba, b_rest, lo, hi, phi_rest, periodic
        )
    return out[0], out[1], out[2], out[3]


def flap_angle(
    s: ArrayLike,
    mu: ArrayLike,
    beta_init: ArrayLike,
    beta_amp: ArrayLike,
    *,
    periodic: bool = True,
) -> FloatArray:
    """Flap angle beta [rad] at phase ``s`` (Eq 4).

    periodic: beta = beta_INIT - beta_AMP cos(pi s / mu) on the upstroke,
    beta_INIT + beta_AMP cos(pi (s - mu) / (1 - mu)) on the downstroke.
    paper: the printed Eq 4, whose amplitudes are beta_AMP f mu T = beta_AMP mu and
    beta_AMP (1 - mu).
    """
    return apply(_flap_angle_loop, (s, mu, beta_init, beta_amp), (periodic,))[0]


def flap_rate(
    s: ArrayLike,
    f: ArrayLike,
    mu: ArrayLike,
    beta_amp: ArrayLike,
    *,
    periodic: bool = True,
) -> FloatArray:
    """Flap rate dbeta/dt [rad/s] at phase ``s`` for frequency ``f`` [Hz] (Eq 3).

    periodic: (pi beta_AMP f / mu) sin(pi s / mu) up, -(pi beta_AMP f / (1 - mu)) sin(...) down,
    the exact derivative of :func:`flap_angle`. paper: the printed +-pi beta_AMP f sin(...).
    Zero for f = 0.
    """
    return apply(_flap_rate_loop, (s, f, mu, beta_amp), (periodic,))[0]


def flap_acceleration(
    s: ArrayLike,
    f: ArrayLike,
    mu: ArrayLike,
    beta_amp: ArrayLike,
    *,
    periodic: bool = True,
) -> FloatArray:
    """Flap acceleration d^2beta/dt^2 [rad/s^2] at phase ``s``: the time derivative of
    :func:`flap_rate` (ds/dt = f), used only for the wing's inertial load.

    periodic: (pi^2 beta_AMP f^2 / mu^2) cos(pi s / mu) up, -(pi^2 beta_AMP f^2 / (1 - mu)^2)
    cos(...) down; paper: the derivative of the printed rate, pi^2 beta_AMP f^2 / mu cos(...)
    up and -pi^2 beta_AMP f^2 / (1 - mu) cos(...) down. Zero for f = 0.
    """
    return apply(_flap_acceleration_loop, (s, f, mu, beta_amp), (periodic,))[0]


def pitch_angle(
    s: ArrayLike,
    mu: ArrayLike,
    k: ArrayLike,
    phi_min: ArrayLike,
    phi_max: ArrayLike,
    *,
    periodic: bool = True,
) -> FloatArray:
    """Passive pitch angle phi [rad] at phase ``s`` (Eqs 5-12), in phase units.

    Transition widths (Eq 12): Delta_up = (1 - k) mu, Delta_down = (1 - k)(1 - mu). The wing
    rises from the mid pitch to phi_max over Delta_up/2 (Eq 5), rests on phi_max (Eq 6), returns
    to mid by s = mu (Eq 7), falls to phi_min over Delta_down/2 (Eq 8), rests (Eq 9) and returns
    to mid at s = 1 (Eq 10; the paper's reading divides by T_down there instead of Delta T_down).
    """
    inputs = (s, mu, k, phi_min, phi_max)
    return apply(_pitch_angle_loop, inputs, (periodic,))[0]


@dataclass(frozen=True)
class WingMotion:
    """beta [rad], beta_dot [rad/s], phi [rad], beta_ddot [rad/s^2] at phases ``s``; arrays of
    one shape."""

    s: FloatArray
    beta: FloatArray
    beta_dot: FloatArray
    phi: FloatArray
    beta_ddot: FloatArray


def wing_motion(
    flap: Flap,
    pitch: Pitch,
    f: ArrayLike,
    mu: ArrayLike,
    s: ArrayLike,
    *,
    periodic: bool = True,
    k: ArrayLike | None = None,
) -> WingMotion:
    """Flap and pitch motion for frequency ``f`` [Hz] and upstroke fraction ``mu`` (Eqs 3-12)
    of the wing ``flap`` / ``pitch`` (config sections; ``k`` overrides ``pitch.k``).

    ``f``, ``mu`` broadcast against ``s`` (give them a trailing axis of length 1 for a time
    axis). Where f = 0 the wing is static: beta = flap.rest (default beta_INIT - beta_AMP, the
    stroke bottom; beta(0) in the periodic reading),
    beta_dot = beta_ddot = 0 and phi on the configured rest stop.
    """
    ss = np.asarray(s, float)
    kk = pitch.k if k is None else k
    fl, pt = flap, pitch
    extra = (
        fl.beta_init,
        fl.beta_amp,
        fl.beta_rest,
        pt.phi_min,
        pt.phi_max,
        pt.phi_rest,
        periodic,
    )
    beta, beta_dot, phi, beta_ddot = apply(_motion_loop, (ss, f, mu, kk), extra)
    return WingMotion(
        s=np.array(np.broadcast_to(ss, beta.shape)),
        beta=beta,
        beta_dot=beta_dot,
        phi=phi,
        beta_ddot=beta_ddot,
    )


def cycle_motion(
    flap: Flap,
    pitch: Pitch,
    f: FloatArray,
    mu: FloatArray,
    s: FloatArray,
    *,
    periodic: bool = True,
) -> WingMotion:
    """The motion of a 1-D batch of points (f [Hz], mu) at phases ``s`` of shape (P, T), e.g.
    from :func:`stroke_phases`: what :func:`wing_motion` gives for ``f[:, None], mu[:, None],
    s`` (the configured k), in one compiled pass."""
    f = np.ascontiguousarray(f, dtype=np.float64)
    mu = np.ascontiguousarray(mu, dtype=np.float64)
    s = np.ascontiguousarray(s, dtype=np.float64)
    fl, pt = flap, pitch
    beta, beta_dot, phi, beta_ddot = motion_grid(
        f,
        s,
        mu,
        float(pt.k),
        fl.beta_init,
        fl.beta_amp,
        fl.beta_rest,
        pt.phi_min,
        pt.phi_max,
        pt.phi_rest,
        periodic,
    )
    return WingMotion(s=s, beta=beta, beta_dot=beta_dot, phi=phi, beta_ddot=beta_ddot)


def check_mu(mu: ArrayLike) -> None:
    """Raise InputError unless 0 < mu < 1."""
    from hfwr.errors import InputError

    m = np.asarray(mu, float)
    bad = ~np.isfinite(m) | (m <= 0.0) | (m >= 1.0)
    if np.any(bad):
        raise InputError(f"mu = {m[bad].flat[0]:g}: the upstroke fraction must be in (0, 1)")
