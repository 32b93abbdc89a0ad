"""The processor's floor for the cycle kernel's instruction mix, measured in the same run.

The compiled kernel (:func:`hfwr.physics.aero.lanes.sums_lanes`, the vectorised form of
:func:`hfwr.physics.aero.kernel.span_sums`, over :func:`hfwr.physics.kinematics.motion_grid`)
does, per (element, time) sample, the arithmetic and the transcendental calls counted in
:data:`MIX` (read off the functions it calls; see :data:`MIX_TABLE`). Its floor on this
processor is the time those operations take at the processor's own rates:

- FMA throughput: a compiled loop of fused multiply-adds over independent accumulators
  (vectorised by LLVM, ``fastmath`` so the multiply and add contract), counted as 2 flops;
- sin, cos, atan2, sqrt and division: the rate of each in a compiled numba loop (scalar libm:
  numba has no SVML with this LLVM), and numpy's SIMD ufunc on a cache-resident array (the
  vectorised rate a kernel could reach);

floor per sample = flops / FMA rate + sum over calls of count / rate. ``simd`` uses the
faster of the two rates of each call, ``scalar`` the compiled-loop (libm) rate.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

__all__ = ["MIX", "MIX_TABLE", "Floor", "kernel_ns_per_sample", "lanes_line", "measure_floor"]

N_ELEMENTS = 12  # the default discretisation (per time sample costs are shared by them)
E = N_ELEMENTS

# (function, what it does per sample, flops, atan2, sin, cos, sqrt, div); flops count an
# add, multiply, compare, select, abs or conversion as 1 and an FMA as 2; per-time-sample work
# (the kinematics, cos/sin beta) is divided by the elements that share it. The element rows
# are those of the vectorised kernel (hfwr.physics.aero.lanes, the default with a Dickinson
# polar): its atan2, sin and cos are polynomials, counted here as their flops, not as calls.
MIX_TABLE: tuple[tuple[str, str, float, float, float, float, float, float], ...] = (
    ("velocity_scalar", "W_x, W_z (W_y unused, dropped)", 6, 0, 0, 0, 0, 0),
    ("atan2_lanes", "beta* = atan2(-W_z, -W_x): octants, degree-10 poly", 45, 0, 0, 0, 0, 2),
    ("effective_aoa_scalar", "alpha* = phi - beta*", 1, 0, 0, 0, 0, 0),
    ("dickinson_lanes (odd)", "fold, sign, the fit's arguments and values", 30, 0, 0, 0, 0, 0),
    ("sincos_lanes x 2", "sin x_l, cos x_d: reduction, 2 degree-5 polys", 114, 0, 0, 0, 0, 0),
    ("inflow_direction_scalar", "|W|, (-W_x, -W_z) / |W|", 9, 0, 0, 0, 1, 2),
    ("force_coefficients_scalar", "Eq 15: C_z, C_x", 6, 0, 0, 0, 0, 0),
    ("element_forces_scalar", "Eq 16: q c dr, dF_z, dF_x", 8, 0, 0, 0, 0, 0),
    ("sums_lanes (sums)", "thrust, torque, flap power += ...", 9, 0, 0, 0, 0, 0),
    ("sums_lanes (range flags)", "W finite, arguments in range", 12, 0, 0, 0, 0, 0),
    ("sums_lanes (per time)", "cos, sin of beta; n_wings x sums", 3 / 12, 0, 1 / 12, 1 / 12, 0, 0),
    (
        "motion_scalar (per time)",
        "Eqs 3-12: beta, beta', phi, beta''",
        36 / 12,
        0,
        2 / 12,
        2 / 12,
        0,
        6 / 12,
    ),
    (
        "drive_power (per time)",
        "flap inertia (numpy): sin, cos of beta",
        10 / 12,
        0,
        1 / 12,
        1 / 12,
        0,
        0,
    ),
)

#: per-sample totals: flops and calls of each kind
MIX: dict[str, float] = {
    key: float(sum(row[i] for row in MIX_TABLE))
    for i, key in enumerate(("flops", "atan2", "sin", "cos", "sqrt", "div"), start=2)
}


@njit(fastmath=True, cache=True)
def _fma_loop(acc: np.ndarray, m: float, c: float, reps: int) -> float:  # pragma: no cover
    for _ in range(reps):
        for j in range(acc.size):
            acc[j] = acc[j] * m + c
    return float(acc.sum())


@njit(cache=True)
def _sin_loop(x: np.ndarray, reps: int) -> float:  # pragma: no cover
    s = 0.0
    for _ in range(reps):
        for j in range(x.size):
            s += math.sin(x[j])
    return s


@njit(cache=True)
def _cos_loop(x: np.ndarray, reps: int) -> float:  # pragma: no cover
    s = 0.0
    for _ in range(reps):
        for j in range(x.size):
            s += math.cos(x[j])
    return s


@njit(cache=True)
def _atan2_loop(x: np.ndarray, reps: int) -> float:  # pragma: no cover
    s = 0.0
    for _ in range(reps):
        for j in range(x.size):
            s += math.atan2(x[j], 1.0 - x[j])
    return s


@njit(cache=True)
def _sqrt_loop(x: np.ndarray, reps: int) -> float:  # pragma: no cover
    s = 0.0
    for _ in range(reps):
        for j in range(x.size):
            s += math.sqrt(x[j])
    return s


@njit(cache=True)
def _div_loop(x: np.ndarray, reps: int) -> float:  # pragma: no cover
    s = 0.0
    for _ in range(reps):
        for j in range(x.size):
            s += 1.0 / x[j]
    return s


def _best(fn: Callable[[], Any], repeat: int = 5) -> float:
    """Fastest of ``repeat`` runs of ``fn`` [s] (after one warm-up run)."""
    fn()
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


@dataclass(frozen=True)
class Floor:
    """Rates measured on this processor and the kernel's floor per sample [s]."""

    fma_flops: float  # [flop/s]
    loop_rate: dict[str, float]  # calls/s of each transcendental in a compiled loop
    simd_rate: dict[str, float]  # calls/s of its numpy SIMD ufunc
    simd_s: float  # floor per sample, vectorised rates [s]
    scalar_s: float  # floor per sample, compiled-loop (libm) rates [s]

    def line(self) -> str:
        """One line for the benchmark header."""
        calls = ", ".join(
            f"{k} {1e9 / self.loop_rate[k]:.1f}/{1e9 / self.simd_rate[k]:.2f}"
            for k in ("sin", "cos", "atan2", "sqrt", "div")
        )
        return (
            f"floor: FMA {self.fma_flops / 1e9:.1f} Gflop/s; ns per call (compiled loop/SIMD) "
            f"{calls}; per sample {MIX['flops']:.0f} flops + atan2 {MIX['atan2']:.0f}, sin "
            f"{MIX['sin']:.2f}, cos {MIX['cos']:.2f}, sqrt {MIX['sqrt']:.0f}, div "
            f"{MIX['div']:.2f} = {self.simd_s * 1e9:.2f} ns (SIMD), "
            f"{self.scalar_s * 1e9:.2f} ns (scalar libm)"
        )


def measure_floor() -> Floor:
    """Measure the FMA throughput and the transcendental rates, and the kernel's floor."""
    acc = np.random.default_rng(1).random(256)  # 2 kB: registers and L1, 32 zmm chains
    reps = 20_000
    t = _best(lambda: _fma_loop(acc.copy(), 0.999999, 1e-7, reps))
    fma = 2.0 * acc.size * reps / t
    x = np.random.default_rng(2).uniform(0.1, 1.5, 4096)  # 32 kB, L1
    loops = {"sin": _sin_loop, "cos": _cos_loop, "atan2": _atan2_loop}
    loops.update(sqrt=_sqrt_loop, div=_div_loop)
    n_rep = 50
    loop_rate = {k: x.size * n_rep / _best(lambda f=f: f(x, n_rep)) for k, f in loops.items()}
    out = np.empty_like(x)
    y = 1.0 - x
    ufuncs: dict[str, Callable[[], Any]] = {
        "sin": lambda: np.sin(x, out=out),
        "cos": lambda: np.cos(x, out=out),
        "atan2": lambda: np.arctan2(x, y, out=out),
        "sqrt": lambda: np.sqrt(x, out=out),
        "div": lambda: np.divide(1.0, x, out=out),
    }
    simd_rate = {}
    for k, f in ufuncs.items():
        t_u = _best(lambda f=f: [f() for _ in range(n_rep)])
        simd_rate[k] = x.size * n_rep / t_u
    calls = ("atan2", "sin", "cos", "sqrt", "div")
    base = MIX["flops"] / fma
    simd = base + sum(MIX[k] / max(loop_rate[k], simd_rate[k]) for k in calls)
    scalar = base + sum(MIX[k] / loop_rate[k] for k in calls)
    return Floor(fma, loop_rate, simd_rate, simd, scalar)


def kernel_ns_per_sample(
    model: Any, points: int = 64, repeat: int = 5, tangents: bool = False
) -> float:
    """The cycle evaluation's measured time per (element, time) sample [ns], on a batch of
    ``points`` typical points (f = 20 Hz, mu = 0.5, Omega = 100 rad/s, v_i = 1 m/s); give a
    model without a counter. ``tangents``: the evaluation with its exact derivatives in
    (Omega, v_i, f) (:func:`hfwr.loads.evaluate_cycle_tangents`, Newton's), which the
    counters count as one evaluation too."""
    from hfwr.loads import evaluate_cycle, evaluate_cycle_tangents

    f, mu = np.full(points, 20.0), np.full(points, 0.5)
    om, v = np.full(points, 100.0), np.full(points, 1.0)
    fn = evaluate_cycle_tangents if tangents else evaluate_cycle
    t = _best(lambda: fn(model, f, mu, om, v), repeat)
    samples = points * model.blade.r.size * 2 * model.n_samples
    return 1e9 * t / samples


def lanes_line(model: Any, points: int = 64, repeat: int = 7) -> str:
    """The cycle kernels alone (no kinematics, no cycle means), vectorised
    (:mod:`hfwr.physics.aero.lanes`) against scalar (``lanes=False``), on the batch of
    :func:`kernel_ns_per_sample`: ns per sample and the ratio, plain and with derivatives."""
    from hfwr.physics.aero.kernel import cycle_sums, cycle_tangents
    from hfwr.physics.kinematics import stroke_phases

    cfg, blade, env = model.cfg, model.blade, model.cfg.environment
    f, mu = np.full(points, 20.0), np.full(points, 0.5)
    om, v = np.full(points, 100.0), np.full(points, 1.0)
    s, _ = stroke_phases(mu, model.n_samples)
    mo = model.kinematics.cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    head = (blade.r, blade.chord, blade.dr, float(blade.hinge_offset), float(blade.n_wings))
    head += (float(env.air_density_kg_m3), np.asarray(env.hub_inflow_m_s, dtype=np.float64))
    head += (float(np.radians(env.azimuth_deg)), om, v)
    tail = (mo.beta, mo.beta_dot, mo.phi, model.polar.kernel_args())
    nu = env.kinematic_viscosity_m2_s
    samples = points * blade.r.size * mo.beta.shape[1]
    ns = {}
    for on in (True, False):
        ns["plain", on] = _best(lambda on=on: cycle_sums(*head, *tail, nu=nu, lanes=on), repeat)
        ns["tangents", on] = _best(
            lambda on=on: cycle_tangents(*head, f, *tail, nu=nu, lanes=on), repeat
        )
    ns = {k: 1e9 * t / samples for k, t in ns.items()}
    return (
        f"kernels alone (64-point batch), ns per sample, vectorised / scalar (lanes=False): "
        f"plain {ns['plain', True]:.1f} / {ns['plain', False]:.1f} "
        f"({ns['plain', False] / ns['plain', True]:.1f}x), with derivatives "
        f"{ns['tangents', True]:.1f} / {ns['tangents', False]:.1f} "
        f"({ns['tangents', False] / ns['tangents', True]:.1f}x)"
    )
