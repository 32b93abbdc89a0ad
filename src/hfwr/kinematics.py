"""Wing kinematics of the Hybrid FWR, Eqs 3-12.

Time enters as the cycle phase ``s = t f`` in [0, 1): the upstroke is s in [0, mu), the
downstroke s in [mu, 1); t = 0 is the start of the upstroke, with beta at its minimum. Writing
the equations in phase keeps f = 0 (a static wing, hybrid ratio 0) free of any division by f.
All functions broadcast: batch dimensions first, time last.

Readings (``readings.kinematics``):

- ``"periodic"`` (default): the upstroke rises by the full stroke 2 beta_AMP in mu T and the
  downstroke falls back in (1 - mu) T, so beta is periodic and continuous for every mu; Eq 10
  uses Delta T_down (Eq 12) so phi is continuous.
- ``"paper"``: Eqs 3, 4 and 10 exactly as printed. Eq 3/4 then rise by 2 mu beta_AMP and fall
  by 2 (1 - mu) beta_AMP (periodic only for mu = 0.5; beta jumps at s = mu and s = 1), and
  Eq 10's T_down makes phi jump at s = 1 - Delta_down / 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config

FloatArray = NDArray[np.float64]
KinematicsReading = Literal["periodic", "paper"]


def _safe(x: FloatArray) -> FloatArray:
    """x where x != 0, else 1 (a denominator whose zero case is masked out by the caller)."""
    return np.where(x != 0.0, x, 1.0)


def stroke_phases(mu: ArrayLike, n: int) -> tuple[FloatArray, FloatArray]:
    """Sampling phases of one cycle: n midpoints in each stroke, shape (..., 2n).

    Returns (s, weight): the phase s = t/T and each sample's share of the cycle (mu/n in the
    upstroke, (1 - mu)/n in the downstroke), so ``sum(weight * x)`` is the cycle time-mean of x.
    """
    m = np.asarray(mu, float)[..., None]
    u = (np.arange(n) + 0.5) / n
    s = np.concatenate([m * u, m + (1.0 - m) * u], axis=-1)
    w = np.concatenate(
        [
            np.broadcast_to(m / n, (*m.shape[:-1], n)),
            np.broadcast_to((1 - m) / n, (*m.shape[:-1], n)),
        ],
        axis=-1,
    )
    return s, w


def flap_angle(
    s: ArrayLike,
    mu: ArrayLike,
    beta_init: ArrayLike,
    beta_amp: ArrayLike,
    reading: KinematicsReading = "periodic",
) -> FloatArray:
    """Flap angle beta [rad] at phase ``s`` (Eq 4).

    periodic: beta = beta_INIT - beta_AMP cos(pi s / mu) on the upstroke,
    beta_INIT + beta_AMP cos(pi (s - mu) / (1 - mu)) on the downstroke.
    paper: the printed Eq 4, whose amplitudes are beta_AMP f mu T = beta_AMP mu and
    beta_AMP (1 - mu).
    """
    s = np.asarray(s, float)
    m = np.asarray(mu, float)
    b0 = np.asarray(beta_init, float)
    ba = np.asarray(beta_amp, float)
    up = s < m
    amp_up = ba if reading == "periodic" else ba * m
    amp_down = ba if reading == "periodic" else ba * (1.0 - m)
    x_up = np.pi * s / _safe(m)
    x_down = np.pi * (s - m) / _safe(1.0 - m)
    return np.where(up, b0 - amp_up * np.cos(x_up), b0 + amp_down * np.cos(x_down))


def _rate_terms(
    s: ArrayLike, f: ArrayLike, mu: ArrayLike, beta_amp: ArrayLike, reading: KinematicsReading
) -> tuple[
    NDArray[np.bool_], FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray
]:
    """Eq 3's pieces: (upstroke mask, rate amplitudes up/down [rad/s], stroke angles up/down
    [rad], their rates pi f / mu and pi f / (1 - mu) [rad/s])."""
    s = np.asarray(s, float)
    fr = np.asarray(f, float)
    m = np.asarray(mu, float)
    ba = np.asarray(beta_amp, float)
    w_up = np.pi * fr / _safe(m)
    w_down = np.pi * fr / _safe(1.0 - m)
    if reading == "periodic":
        k_up, k_down = ba * w_up, ba * w_down
    else:
        k_up = k_down = np.pi * ba * fr
    x_up = np.pi * s / _safe(m)
    x_down = np.pi * (s - m) / _safe(1.0 - m)
    return s < m, k_up, k_down, x_up, x_down, w_up, w_down


def flap_rate(
    s: ArrayLike,
    f: ArrayLike,
    mu: ArrayLike,
    beta_amp: ArrayLike,
    reading: KinematicsReading = "periodic",
) -> FloatArray:
    """Flap rate dbeta/dt [rad/s] at phase ``s`` for frequency ``f`` [Hz] (Eq 3).

    periodic: (pi beta_AMP f / mu) sin(pi s / mu) up, -(pi beta_AMP f / (1 - mu)) sin(...) down,
    the exact derivative of :func:`flap_angle`. paper: the printed +-pi beta_AMP f sin(...).
    Zero for f = 0.
    """
    up, k_up, k_down, x_up, x_down, _, _ = _rate_terms(s, f, mu, beta_amp, reading)
    return np.where(up, k_up * np.sin(x_up), -k_down * np.sin(x_down))


def flap_acceleration(
    s: ArrayLike,
    f: ArrayLike,
    mu: ArrayLike,
    beta_amp: ArrayLike,
    reading: KinematicsReading = "periodic",
) -> FloatArray:
    """Flap acceleration d^2beta/dt^2 [rad/s^2] at phase ``s``: the time derivative of
    :func:`flap_rate` (ds/dt = f), used only for the wing's inertial load.

    periodic: (pi^2 beta_AMP f^2 / mu^2) cos(pi s / mu) up, -(pi^2 beta_AMP f^2 / (1 - mu)^2)
    cos(...) down; paper: the derivative of the printed rate, pi^2 beta_AMP f^2 / mu cos(...)
    up and -pi^2 beta_AMP f^2 / (1 - mu) cos(...) down. Zero for f = 0.
    """
    up, k_up, k_down, x_up, x_down, w_up, w_down = _rate_terms(s, f, mu, beta_amp, reading)
    return np.where(up, k_up * w_up * np.cos(x_up), -k_down * w_down * np.cos(x_down))


def pitch_angle(
    s: ArrayLike,
    mu: ArrayLike,
    k: ArrayLike,
    phi_min: ArrayLike,
    phi_max: ArrayLike,
    reading: KinematicsReading = "periodic",
) -> FloatArray:
    """Passive pitch angle phi [rad] at phase ``s`` (Eqs 5-12), in phase units.

    Transition widths (Eq 12): Delta_up = (1 - k) mu, Delta_down = (1 - k)(1 - mu). The wing
    rises from the mid pitch to phi_max over Delta_up/2 (Eq 5), rests on phi_max (Eq 6), returns
    to mid by s = mu (Eq 7), falls to phi_min over Delta_down/2 (Eq 8), rests (Eq 9) and returns
    to mid at s = 1 (Eq 10; the paper's reading divides by T_down there instead of Delta T_down).
    """
    s = np.asarray(s, float)
    m = np.asarray(mu, float)
    kk = np.asarray(k, float)
    lo = np.asarray(phi_min, float)
    hi = np.asarray(phi_max, float)
    mid = 0.5 * (hi + lo)
    half = 0.5 * (hi - lo)
    d_up = (1.0 - kk) * m
    d_down = (1.0 - kk) * (1.0 - m)
    du = _safe(d_up)
    dd = _safe(d_down)
    eq10_den = dd if reading == "periodic" else _safe(1.0 - m)
    return np.select(
        [
            s <= 0.5 * d_up,
            s < m - 0.5 * d_up,
            s < m,
            s <= m + 0.5 * d_down,
            s < 1.0 - 0.5 * d_down,
        ],
        [
            mid + half * np.sin(np.pi * s / du),  # Eq 5
            hi + 0.0 * s,  # Eq 6
            mid + half * np.sin(np.pi * (m - s) / du),  # Eq 7
            mid - half * np.sin(np.pi * (s - m) / dd),  # Eq 8
            lo + 0.0 * s,  # Eq 9
        ],
        default=mid - half * np.sin(np.pi * (1.0 - s) / eq10_den),  # Eq 10
    )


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
    cfg: Config,
    f: ArrayLike,
    mu: ArrayLike,
    s: ArrayLike,
    *,
    k: ArrayLike | None = None,
) -> WingMotion:
    """Flap and pitch motion for frequency ``f`` [Hz] and upstroke fraction ``mu`` (Eqs 3-12).

    ``f``, ``mu`` broadcast against ``s`` (give them a trailing axis of length 1 for a time
    axis). Where f = 0 the wing is static: beta = flap.rest (default beta_INIT - beta_AMP, the
    stroke bottom; beta(0) in the periodic reading),
    beta_dot = beta_ddot = 0 and phi on the configured rest stop.
    """
    reading = cfg.readings.kinematics
    fr = np.asarray(f, float)
    m = np.asarray(mu, float)
    ss = np.asarray(s, float)
    kk = cfg.pitch.k if k is None else np.asarray(k, float)
    flapping = fr > 0.0
    beta = flap_angle(ss, m, cfg.flap.beta_init, cfg.flap.beta_amp, reading)
    beta_dot = flap_rate(ss, fr, m, cfg.flap.beta_amp, reading)
    beta_ddot = flap_acceleration(ss, fr, m, cfg.flap.beta_amp, reading)
    phi = pitch_angle(ss, m, kk, cfg.pitch.phi_min, cfg.pitch.phi_max, reading)
    beta, beta_dot, beta_ddot, phi, ss, flapping = np.broadcast_arrays(
        beta, beta_dot, beta_ddot, phi, ss, flapping
    )
    return WingMotion(
        s=np.array(ss),
        beta=np.where(flapping, beta, cfg.flap.beta_rest),
        beta_dot=np.where(flapping, beta_dot, 0.0),
        phi=np.where(flapping, phi, cfg.pitch.phi_rest),
        beta_ddot=np.where(flapping, beta_ddot, 0.0),
    )


def check_mu(mu: ArrayLike) -> None:
    """Raise InputError unless 0 < mu < 1."""
    from hfwr.errors import InputError

    m = np.asarray(mu, float)
    bad = ~np.isfinite(m) | (m <= 0.0) | (m >= 1.0)
    if np.any(bad):
        raise InputError(f"mu = {m[bad].flat[0]:g}: the upstroke fraction must be in (0, 1)")
