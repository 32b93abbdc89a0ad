"""Throughput of the batch engine, against a per-point loop and a floating-point floor.

Prints a table (never asserts a time). Run with ``make bench`` or
``python benchmarks/run.py [--quick]``. Three cases, at the default discretisation:

(a) the paper's 5 x 11 sweep with the mu fixed point (self-consistent reading with the printed
    kinematics, where the fixed point exists);
(b) a 10^4-point operating grid: 20 powers x 21 ratios x 24 kinematic mu values (one pass);
(c) a 10^5-point Monte Carlo over power, ratio and mu (one pass, seeded).

Baseline: a straightforward per-point loop over the same model (one point per call, scipy's
bracketing root finders, numpy over elements and time), timed on a sample of points in the
same run and scaled to the case's size. For (a) the loop's cost is its per-point solve time
times the equilibrium solves the fixed point needs.

Floor: the work the batch engine actually did (cycle evaluations x elements x time samples x
FLOPS_PER_SAMPLE) divided by the machine's elementwise rate measured in the same run
(numpy multiply-add on cache-resident arrays of 32,768 doubles, 2 flops per element).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from hfwr import __version__
from hfwr.analysis import solve_sweep
from hfwr.config import Config, default_config
from hfwr.loads import cycle_loads
from hfwr.point import evaluate_points
from hfwr.readings import EvaluationCounter, build_model

# the work the batch engine does, counted by the models the cases build (see timed)
COUNTER = EvaluationCounter()

# Floating-point operations of one (element, time) sample of hfwr.loads.evaluate_cycle, counting
# each arithmetic operation, comparison and transcendental call as one: kinematics (beta, beta_dot,
# phi with its five-way select) ~30, inflow (Eq 13-14) ~14, beta* and alpha* ~3, Dickinson
# polar with the odd extension ~22, Eq 15 ~8, Eq 16 ~7, projections and three reductions ~9.
FLOPS_PER_SAMPLE = 93


def machine_rate() -> float:
    """Elementwise floating-point rate of this machine through numpy [flop/s]."""
    n, reps = 32_768, 200  # 256 kB per array: cache-resident, so this is a compute rate
    a, b, c = (np.random.default_rng(0).random(n) for _ in range(3))
    out = np.empty(n)
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(reps):
            np.multiply(a, b, out=out)
            np.add(out, c, out=out)
        best = min(best, time.perf_counter() - t)
    return 2 * n * reps / best


def timed(fn: Callable[[], Any]) -> tuple[float, Any, dict[str, int]]:
    """Wall time of ``fn()``, its result, and the work COUNTER saw meanwhile."""
    COUNTER.reset()
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out, COUNTER.as_dict()


def per_point_loop(cfg: Config, p: np.ndarray, r: np.ndarray, mu: np.ndarray) -> float:
    """Seconds per point of a plain loop: one point per call, bracketing solvers."""
    ref = build_model(cfg.with_updates({"numerics.cold_start": "bracket"}))
    t = time.perf_counter()
    for i in range(p.size):
        evaluate_points(ref, p[i], r[i], mu[i])
    return (time.perf_counter() - t) / p.size


def startup_line(runs: int = 7) -> str:
    """Start-up of `hfwr power --json` as a process against `python -c "import numpy"`.

    Both are run ``runs`` times, interleaved (so load on the machine hits both alike); the
    line gives the medians and their ratio (issue 12: a command that evaluates one quadratic
    should answer at once).
    """
    script = Path(sys.executable).with_name("hfwr")
    hfwr = [str(script)] if script.exists() else [sys.executable, "-m", "hfwr.cli"]
    commands = {
        "hfwr": [*hfwr, "power", "--power", "15", "--ratio", "0.5", "--json"],
        "numpy": [sys.executable, "-c", "import numpy"],
    }
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(runs):
        for name, cmd in commands.items():
            t = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            times[name].append(time.perf_counter() - t)
    med = {name: statistics.median(ts) for name, ts in times.items()}
    return (
        f"start-up (median of {runs}): hfwr power --json {med['hfwr']:.3f} s, "
        f'python -c "import numpy" {med["numpy"]:.3f} s, ratio {med["hfwr"] / med["numpy"]:.1f}x'
    )


def reynolds_polar_line(cfg: Config, n: int = 2000, reps: int = 15) -> str:
    """One cycle evaluation (:func:`hfwr.loads.cycle_loads`, default blade, n points) with
    the tabulated Reynolds-aware polar (``aero.polar = "neuralfoil"``, flat plate) against the
    Dickinson polar, best of ``reps`` interleaved runs (issue 13: at most 1.5x). Builds the
    NeuralFoil table first if it is not in the cache."""
    models = {
        "dickinson": build_model(cfg),
        "neuralfoil": build_model(cfg.with_updates({"aero.polar": "neuralfoil"})),
    }
    rng = np.random.default_rng(13)
    f, om, vi = rng.uniform(0, 20, n), rng.uniform(50, 250, n), rng.uniform(0, 3, n)
    mu = np.full(n, 0.5)
    best = {name: np.inf for name in models}
    for m in models.values():
        cycle_loads(m, f[:2], mu[:2], om[:2], vi[:2])  # compile / load outside the timing
    for _ in range(reps):
        for name, m in models.items():
            t = time.perf_counter()
            cycle_loads(m, f, mu, om, vi)
            best[name] = min(best[name], time.perf_counter() - t)
    us = {name: 1e6 * b / n for name, b in best.items()}
    return (
        f"cycle evaluation per point (best of {reps} x {n:,}): dickinson {us['dickinson']:.1f} us, "
        f"neuralfoil (alpha, Re) table {us['neuralfoil']:.1f} us, "
        f"ratio {best['neuralfoil'] / best['dickinson']:.2f}x (issue 13 limit 1.5x)"
    )


def workers_line(runs: int = 3) -> str:
    """`hfwr sweep` on the 26 x 21 grid (--power 5:30:1 --ratios 0:1:0.05, 546 points) in one
    process against --workers 2, each into its own --out.

    The two are run ``runs`` times, interleaved (so load on the machine hits both alike); the
    line gives the median wall times and their ratio (issue 17: --workers 2 must be no slower
    than one process; it once took 225-281 s against 31 s).
    """
    import tempfile

    script = Path(sys.executable).with_name("hfwr")
    hfwr = [str(script)] if script.exists() else [sys.executable, "-m", "hfwr.cli"]
    grid = ["sweep", "--power", "5:30:1", "--ratios", "0:1:0.05", "--quiet"]
    commands = {"one process": [], "--workers 2": ["--workers", "2"]}
    times: dict[str, list[float]] = {name: [] for name in commands}
    with tempfile.TemporaryDirectory(prefix="hfwr-bench-") as tmp:
        for i in range(runs):
            for name, extra in commands.items():
                out = Path(tmp) / f"{len(times[name])}-{i}-{extra[-1] if extra else 1}"
                cmd = [*hfwr, *grid, "--out", str(out), *extra]
                t = time.perf_counter()
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                times[name].append(time.perf_counter() - t)
    one, two = (statistics.median(times[name]) for name in commands)
    return (
        f"sweep 26x21 grid (median of {runs}, wall s incl. start-up): one process {one:.2f} s, "
        f"--workers 2 {two:.2f} s, ratio {two / one:.2f}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smaller (c) and baseline samples")
    args = ap.parse_args()
    rate = machine_rate()
    cfg = default_config()
    rows = []
    rng = np.random.default_rng(20261214)
    n_base = 6 if args.quick else 12

    # (a) paper sweep with the mu fixed point
    cfg_a = cfg.with_updates({"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"})
    model_a = build_model(cfg_a, counter=COUNTER)
    powers = np.array([10.0, 15.0, 20.0, 25.0, 30.0])
    ratios = np.round(np.linspace(0, 1, 11), 10)
    dt, sol, work = timed(lambda: solve_sweep(model_a, powers, ratios))
    assert sol.mu_solution is not None
    pts = powers.size * ratios.size
    solves = sol.mu_solution.evaluations + 1
    idx = rng.choice(pts, n_base, replace=False)
    pp, rr = np.meshgrid(powers, ratios, indexing="ij")
    loop = per_point_loop(cfg_a, pp.ravel()[idx], rr.ravel()[idx], sol.mu_kinematic.ravel()[idx])
    rows.append(
        (
            "(a) 5x11 sweep, mu fixed point",
            pts,
            dt,
            loop * pts * solves,
            work,
            f"{solves} equilibrium solves, mu residual {sol.mu_solution.residual:.1e}",
        )
    )

    # (b) 10^4-point grid
    model = build_model(cfg, counter=COUNTER)
    gp, gr, gm = np.meshgrid(
        np.linspace(3, 28, 20), np.linspace(0, 1, 21), np.linspace(0.1, 0.9, 24), indexing="ij"
    )
    dt, b, work = timed(lambda: evaluate_points(model, gp.ravel(), gr.ravel(), gm.ravel()))
    idx = rng.choice(gp.size, n_base, replace=False)
    loop = per_point_loop(cfg, gp.ravel()[idx], gr.ravel()[idx], gm.ravel()[idx])
    rows.append(
        (
            "(b) 10^4-point grid",
            gp.size,
            dt,
            loop * gp.size,
            work,
            f"converged {b.equilibrium.converged.mean():.4f}",
        )
    )

    # (c) 10^5-point Monte Carlo, in chunks of 10^4 (bounded memory)
    n_mc = 20_000 if args.quick else 100_000
    p_mc = rng.uniform(3, 28, n_mc)
    r_mc = rng.uniform(0, 1, n_mc)
    m_mc = rng.uniform(0.1, 0.9, n_mc)

    def mc() -> float:
        conv = 0
        for s in range(0, n_mc, 10_000):
            bb = evaluate_points(
                model, p_mc[s : s + 10_000], r_mc[s : s + 10_000], m_mc[s : s + 10_000]
            )
            conv += int(bb.equilibrium.converged.sum())
        return conv / n_mc

    dt, conv, work = timed(mc)
    idx = rng.choice(n_mc, n_base, replace=False)
    loop = per_point_loop(cfg, p_mc[idx], r_mc[idx], m_mc[idx])
    rows.append(
        (f"(c) {n_mc:,}-point Monte Carlo", n_mc, dt, loop * n_mc, work, f"converged {conv:.4f}")
    )

    # (d) both motors DC, flapping frequency from the load: f solved with (Omega, v_i) in one
    # Newton; the baseline is the nested reference path (f bracketed around every equilibrium)
    cfg_d = cfg.with_updates({"readings.motor_model": "dc"})
    n_d = 400 if args.quick else 2000
    p_d, r_d = rng.uniform(3, 28, n_d), rng.uniform(0, 1, n_d)
    model_d = build_model(cfg_d, counter=COUNTER)
    dt, bd, work = timed(lambda: evaluate_points(model_d, p_d, r_d, 0.5))
    idx = rng.choice(n_d, 4 * n_base, replace=False)
    model_ref = build_model(cfg_d.with_updates({"numerics.cold_start": "bracket"}))
    t_ref, _, _ = timed(lambda: evaluate_points(model_ref, p_d[idx], r_d[idx], 0.5))
    rows.append(
        (
            "(d) dc, load-driven flapping",
            n_d,
            dt,
            t_ref * n_d / idx.size,
            work,
            f"converged {bd.equilibrium.converged.mean():.4f}; loop = nested bracketing of f",
        )
    )

    print(
        f"hfwr {__version__} | {platform.processor() or platform.machine()} | "
        f"{os.cpu_count()} cores | numpy {np.__version__} | "
        f"machine rate {rate / 1e9:.2f} Gflop/s (elementwise, cache-resident)"
    )
    print(
        f"samples per point-evaluation: {model.blade.r.size} elements x "
        f"{2 * model.n_samples} times; FLOPS_PER_SAMPLE = {FLOPS_PER_SAMPLE}"
    )
    cols = ("points", "wall s", "pts/s", "loop s", "speed-up", "floor s", "x floor", "evals/pt")
    widths = (8, 8, 9, 9, 9, 8, 8, 8)
    head = f"{'case':34} " + " ".join(f"{c:>{w}}" for c, w in zip(cols, widths, strict=True))
    head += "  note"
    print(head)
    print("-" * len(head))
    for name, n, dt, loop_s, work, note in rows:
        floor = work["sample_evaluations"] * FLOPS_PER_SAMPLE / rate
        print(
            f"{name:34} {n:>8,} {dt:>8.2f} {n / dt:>9.0f} {loop_s:>9.1f} {loop_s / dt:>8.0f}x"
            f" {floor:>8.3f} {dt / floor:>7.1f}x {work['point_evaluations'] / n:>8.1f}  {note}"
        )
    print("loop s: per-point loop scaled from a timed sample; one core (no --workers).")
    print(reynolds_polar_line(cfg, n=500 if args.quick else 2000))
    print(startup_line(runs=5 if args.quick else 11))
    print(workers_line(runs=1 if args.quick else 3))


def design_population_line(quick: bool = False) -> str:
    """Evaluations per second of an optimiser's population (issue 15): distinct designs
    (span, k, ratio) at 35 g, each one model and one constant-lift root find, as
    `hfwr optimize --lift 35` evaluates a generation; in one process and in two workers."""
    from hfwr.analysis.design.evaluate import Runner, evaluate_candidates, parse_objectives

    cfg = default_config()
    n = 12 if quick else 48
    rng = np.random.default_rng(15)
    cands = [
        ({"geometry.span_m": float(s), "pitch.k": float(k)}, float(r), None)
        for s, k, r in zip(
            rng.uniform(0.1, 0.2, n), rng.uniform(0.7, 0.95, n), rng.uniform(0.05, 1, n),
            strict=True,
        )
    ]
    objs = parse_objectives(["efficiency@35"])
    evaluate_candidates(cfg, cands[:1], objs)  # compiled kernels loaded
    rates = []
    for workers in (1, 2):
        with Runner(workers) as run:
            if workers > 1:  # the workers started, their kernels loaded, before the clock
                evaluate_candidates(cfg, cands[-2 * workers :], objs, run)
            t = time.perf_counter()
            recs = evaluate_candidates(cfg, cands, objs, run)
            rates.append(n / (time.perf_counter() - t))
    feasible = sum(bool(r["feasible"]) for r in recs)
    return (
        f"optimize population ({n} designs at 35 g, {feasible} feasible): "
        f"{rates[0]:.1f} evaluations/s in one process, {rates[1]:.1f} with 2 workers"
    )




def simulated_sweep_line() -> str:
    """The paper's 5 x 11 sweep under readings.wing_dynamics = "simulated" (issue 14): compute
    seconds on one core (the compiled kernels loaded first), with how many points converged."""
    from hfwr.analysis import solve_sweep as _solve

    cfg = default_config().with_updates({"readings.wing_dynamics": "simulated"})
    model = build_model(cfg)
    evaluate_points(model, [15.0], [0.7], 0.5)  # compiled kernels loaded
    powers = np.array([10.0, 15.0, 20.0, 25.0, 30.0])
    ratios = np.round(np.linspace(0, 1, 11), 10)
    t = time.perf_counter()
    sol = _solve(model, powers, ratios)
    dt = time.perf_counter() - t
    b = sol.batch
    conv = int(np.sum(b.equilibrium.converged))
    ok = int(np.sum(b.feasible))
    return (
        f"simulated 5x11 sweep: {dt:.1f} s compute (target < 60 s), {conv}/55 limit cycles "
        f"converged, {ok} feasible, max energy balance "
        f"{np.nanmax(b.dynamics.energy_balance_rel):.1e}"  # type: ignore[attr-defined]
    )


def simulated_grid_line(n_side: int = 10) -> str:
    """Points per second of the simulated dynamics on a 10^3 grid (10 powers x 10 ratios x 10
    hinge dampings, one process)."""
    cfg = default_config().with_updates({"readings.wing_dynamics": "simulated"})
    gp, gr = np.meshgrid(np.linspace(8, 25, n_side), np.linspace(0.05, 1, n_side), indexing="ij")
    dampings = np.geomspace(1e-7, 1e-5, n_side)
    models = [build_model(cfg.with_updates({"dynamics.hinge_damping_nm_s": float(c)}))
              for c in dampings]
    evaluate_points(models[0], [15.0], [0.7], 0.5)
    t = time.perf_counter()
    for m in models:
        evaluate_points(m, gp.ravel(), gr.ravel(), 0.5)
    dt = time.perf_counter() - t
    n = gp.size * len(models)
    return f"simulated {n:,}-point grid: {dt:.1f} s, {n / dt:.1f} points/s (one core)"


if __name__ == "__main__":
    main()
    print(design_population_line("--quick" in sys.argv))
    print(simulated_sweep_line())
    print(simulated_grid_line(5 if "--quick" in sys.argv else 10))
