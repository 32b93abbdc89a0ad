"""Throughput of the batch engine, against a per-point loop and the processor's floor.

Prints a table (never asserts a time). Run with ``make bench`` or
``python benchmarks/run.py [--quick] [--breakdown]``. Cases, at the default discretisation:

(a) the paper's 5 x 11 sweep with the mu fixed point (self-consistent reading with the printed
    kinematics, where the fixed point exists);
(b) a 10^4-point operating grid: 20 powers x 21 ratios x 24 kinematic mu values (one pass),
    solved by continuation along mu (:func:`hfwr.analysis.solve_grid`), and (b0) the same
    points as independent points (:func:`hfwr.point.evaluate_points`, no continuation);
(c) a 10^5-point Monte Carlo over power, ratio and mu (one pass, seeded; independent points);
(d) both motors DC, flapping frequency from the load (2,000 random points).

Baseline: a straightforward per-point loop over the same model (one point per call, scipy's
bracketing root finders, numpy over elements and time), timed on a sample of points in the
same run and scaled to the case's size. For (a) the loop's cost is its per-point solve time
times the equilibrium solves the fixed point needs; for (d) it is the nested reference path
(f bracketed around every equilibrium).

Floors, both from the work the engine actually did (cycle evaluations x elements x time
samples):

- ``floor s``: the processor's floor for the kernel's instruction mix (:mod:`floor`: FMA
  throughput and the SIMD rate of sin, cos, atan2, sqrt and division, measured in this run,
  times the flops and calls per sample read off the kernel's scalar functions); an evaluation
  with the exact derivatives (Newton's, counted as one in ``evals/pt`` and tallied in the note
  as "with derivatives") is charged the same floor, although it does more work (the kernel line
  gives its measured cost against a plain one);
- ``np floor s``: the floor of the first four runs in RESULTS.md, numpy's elementwise rate
  (multiply-add on cache-resident arrays, 2 flops per element) times 93 flops per sample.
"""

from __future__ import annotations

import argparse
import collections
import os
import platform
import statistics
import subprocess
import sys
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from hfwr import __version__
from hfwr.analysis import solve_sweep
from hfwr.analysis.sweeps import solve_grid
from hfwr.config import Config, default_config
from hfwr.loads import cycle_loads
from hfwr.point import evaluate_points
from hfwr.readings import EvaluationCounter, build_model

sys.path.insert(0, str(Path(__file__).resolve().parent))
from floor import MIX, MIX_TABLE, kernel_ns_per_sample, lanes_line, measure_floor

# the numpy-rate floor's flops per sample (the first four runs of RESULTS.md)
NUMPY_FLOPS_PER_SAMPLE = 93

#: where an evaluation was asked for, by the first of these functions on its call stack
SITES = (
    ("initial_guess", "cold start (initial_guess)"),
    ("_flap_guess", "cold start of f (_flap_guess)"),
    ("spin_up_screen", "spin-up screen"),
    ("local_root", "local bracket (C_L jump)"),
    ("_scan_path", "spin-up scan (first crossing)"),
    ("_bracket_flap", "f bracketing (reference path)"),
    ("_final_inflow", "final inflow solve"),
    ("_settle", "final loads + detail"),
    ("newton_broyden", "Newton"),
)


class SiteCounter(EvaluationCounter):
    """Counts evaluations like its parent and, when ``sites`` is on, where they come from."""

    def __init__(self) -> None:
        super().__init__()
        self.sites: collections.Counter[str] = collections.Counter()
        self.fd_columns = 0
        self.on = False

    def add(self, points: int, samples: int) -> None:
        super().add(points, samples)
        if self.on:
            names = {fr.name for fr in traceback.extract_stack(limit=40)}
            site = next((label for fn, label in SITES if fn in names), "other")
            self.sites[site] += points

    def reset(self) -> None:
        super().reset()
        self.sites.clear()
        self.fd_columns = 0


COUNTER = SiteCounter()


def _count_fd_columns() -> None:
    """Wrap Newton's iteration to count its finite-difference columns (breakdown only; an
    iteration with the exact Jacobian, ``exact`` given, takes none)."""
    import hfwr.solvers.newton as nw

    orig = nw._iterate

    def counted(fun: Any, st: Any, live: Any, *args: Any) -> None:
        exact = args[5] if len(args) > 5 else None
        if exact is None:
            a = np.flatnonzero(st.act)
            COUNTER.fd_columns += int(np.sum(st.fresh[a] & live[:, a]))
        orig(fun, st, live, *args)

    nw._iterate = counted


def numpy_rate() -> float:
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


Row = tuple[str, int, float, float, dict[str, int], str]


def case_a(cfg: Config, rng: np.random.Generator, n_base: int) -> Row:
    """(a) the paper's 5 x 11 sweep with the mu fixed point."""
    cfg_a = cfg.with_updates({"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"})
    model_a = build_model(cfg_a, counter=COUNTER)
    powers = np.array([10.0, 15.0, 20.0, 25.0, 30.0])
    ratios = np.round(np.linspace(0, 1, 11), 10)
    # best of three: a 0.2-0.4 s case on a machine whose speed varies by 1.7x in minutes
    dt, sol, work = min(
        (timed(lambda: solve_sweep(model_a, powers, ratios)) for _ in range(3)),
        key=lambda run: run[0],
    )
    assert sol.mu_solution is not None
    pts = powers.size * ratios.size
    # the map's evaluations and, unless its last one was at the solved mu (its batch is then
    # the result), one final solve: at most this many
    solves = sol.mu_solution.evaluations + 1
    idx = rng.choice(pts, n_base, replace=False)
    pp, rr = np.meshgrid(powers, ratios, indexing="ij")
    loop = per_point_loop(cfg_a, pp.ravel()[idx], rr.ravel()[idx], sol.mu_kinematic.ravel()[idx])
    note = f"<= {solves} equilibrium solves, mu residual {sol.mu_solution.residual:.1e}, best of 3"
    return "(a) 5x11 sweep, mu fixed point", pts, dt, loop * pts * solves, work, note


def grid_b() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (b) grid: 20 powers x 21 ratios x 24 kinematic mu values."""
    return np.meshgrid(
        np.linspace(3, 28, 20), np.linspace(0, 1, 21), np.linspace(0.1, 0.9, 24), indexing="ij"
    )


def case_b(cfg: Config, rng: np.random.Generator, n_base: int) -> tuple[Row, Row]:
    """(b) the 10^4-point grid by continuation along mu, and (b0) as independent points."""
    model = build_model(cfg, counter=COUNTER)
    gp, gr, gm = grid_b()
    idx = rng.choice(gp.size, n_base, replace=False)
    loop = per_point_loop(cfg, gp.ravel()[idx], gr.ravel()[idx], gm.ravel()[idx])
    dt, b, work = timed(lambda: solve_grid(model, gp, gr, gm, axis=2))
    note = f"converged {b.equilibrium.converged.mean():.4f}; continuation along mu"
    row_b = ("(b) 10^4-point grid", gp.size, dt, loop * gp.size, work, note)
    dt0, b0, work0 = timed(lambda: evaluate_points(model, gp.ravel(), gr.ravel(), gm.ravel()))
    note0 = f"converged {b0.equilibrium.converged.mean():.4f}; independent points"
    row_b0 = ("(b0) same grid, no continuation", gp.size, dt0, loop * gp.size, work0, note0)
    return row_b, row_b0


def case_c(cfg: Config, rng: np.random.Generator, n_base: int, quick: bool) -> Row:
    """(c) the Monte Carlo, in chunks of 10^4 (bounded memory)."""
    model = build_model(cfg, counter=COUNTER)
    n_mc = 20_000 if quick else 100_000
    p_mc = rng.uniform(3, 28, n_mc)
    r_mc = rng.uniform(0, 1, n_mc)
    m_mc = rng.uniform(0.1, 0.9, n_mc)

    def mc() -> float:
        conv = 0
        for s in range(0, n_mc, 10_000):
            sl = slice(s, s + 10_000)
            bb = evaluate_points(model, p_mc[sl], r_mc[sl], m_mc[sl])
            conv += int(bb.equilibrium.converged.sum())
        return conv / n_mc

    dt, conv, work = timed(mc)
    idx = rng.choice(n_mc, n_base, replace=False)
    loop = per_point_loop(cfg, p_mc[idx], r_mc[idx], m_mc[idx])
    name = f"(c) {n_mc:,}-point Monte Carlo"
    return name, n_mc, dt, loop * n_mc, work, f"converged {conv:.4f}"


def case_d(cfg: Config, rng: np.random.Generator, n_base: int, quick: bool) -> Row:
    """(d) both motors DC, f solved with (Omega, v_i) in one Newton; the baseline is the
    nested reference path (f bracketed around every equilibrium)."""
    cfg_d = cfg.with_updates({"readings.motor_model": "dc"})
    n_d = 400 if quick else 2000
    p_d, r_d = rng.uniform(3, 28, n_d), rng.uniform(0, 1, n_d)
    model_d = build_model(cfg_d, counter=COUNTER)
    dt, bd, work = timed(lambda: evaluate_points(model_d, p_d, r_d, 0.5))
    idx = rng.choice(n_d, 4 * n_base, replace=False)
    model_ref = build_model(cfg_d.with_updates({"numerics.cold_start": "bracket"}))
    t_ref, _, _ = timed(lambda: evaluate_points(model_ref, p_d[idx], r_d[idx], 0.5))
    note = f"converged {bd.equilibrium.converged.mean():.4f}; loop = nested bracketing of f"
    return "(d) dc, load-driven flapping", n_d, dt, t_ref * n_d / idx.size, work, note


# The Reynolds-table polar (issue 13), the simulated dynamics (issue 14) and the design
# population (issue 15) have their own lines after the table (reynolds_polar_line,
# simulated_sweep_line, simulated_grid_line, design_population_line).


def warm_up(cfg: Config) -> None:
    """Load the compiled kernels (and the scipy solvers) before anything is timed."""
    for upd in ({}, {"readings.motor_model": "dc"}, {"readings.kinematics": "paper"}):
        evaluate_points(build_model(cfg.with_updates(upd)), [15.0, 5.0], [0.5, 1.0], 0.5)


def print_table(rows: list[Row], floor_s: float, np_rate: float, samples: int) -> None:
    """The table: one line per case, the floors from the work each case did."""
    cols = ("points", "wall s", "pts/s", "loop s", "speed-up", "floor s", "x floor")
    cols += ("np fl s", "x np fl", "evals/pt")
    widths = (8, 7, 7, 8, 8, 8, 7, 7, 7, 8)
    head = f"{'case':33} " + " ".join(f"{c:>{w}}" for c, w in zip(cols, widths, strict=True))
    print(head + "  note")
    print("-" * (len(head) + 6))
    for name, n, dt, loop_s, work, note in rows:
        fl = work["sample_evaluations"] * floor_s
        np_fl = work["sample_evaluations"] * NUMPY_FLOPS_PER_SAMPLE / np_rate
        print(
            f"{name:33} {n:>8,} {dt:>7.2f} {n / dt:>7.0f} {loop_s:>8.1f} {loop_s / dt:>7.0f}x"
            f" {fl:>8.3f} {dt / fl:>6.1f}x {np_fl:>7.3f} {dt / np_fl:>6.1f}x"
            f" {work['point_evaluations'] / n:>8.1f}  {note}; "
            f"{work.get('tangent_point_evaluations', 0) / n:.1f}/pt with derivatives"
        )
    print(f"loop s: per-point loop scaled from a timed sample; one core (no --workers); {samples}")


def breakdown(cfg: Config) -> None:
    """Where the evaluations of (b), (b0) and (d) go, per point (the --breakdown table)."""
    _count_fd_columns()
    COUNTER.on = True
    model = build_model(cfg, counter=COUNTER)
    model_d = build_model(cfg.with_updates({"readings.motor_model": "dc"}), counter=COUNTER)
    gp, gr, gm = grid_b()
    rng = np.random.default_rng(20261214)
    p_d, r_d = rng.uniform(3, 28, 2000), rng.uniform(0, 1, 2000)
    cases: dict[str, Callable[[], Any]] = {
        "(b) continuation": lambda: solve_grid(model, gp, gr, gm, axis=2),
        "(b0) independent": lambda: evaluate_points(model, gp.ravel(), gr.ravel(), gm.ravel()),
        "(d) dc": lambda: evaluate_points(model_d, p_d, r_d, 0.5),
    }
    sizes = {"(b) continuation": gp.size, "(b0) independent": gp.size, "(d) dc": p_d.size}
    table: dict[str, dict[str, float]] = {}
    for name, fn in cases.items():
        COUNTER.reset()
        fn()
        n = sizes[name]
        col = {site: v / n for site, v in COUNTER.sites.items()}
        col["  of which Newton's finite differences"] = COUNTER.fd_columns / n
        col["total"] = COUNTER.point_evaluations / n
        table[name] = col
    COUNTER.on = False
    labels = [label for _, label in SITES] + ["other"]
    labels += ["  of which Newton's finite differences", "total"]
    print(f"\nevaluations per point, by where they are asked for\n{'':40}" + "".join(
        f"{name:>18}" for name in table
    ))
    for label in labels:
        vals = [table[name].get(label, 0.0) for name in table]
        if any(v > 0 for v in vals):
            print(f"{label:40}" + "".join(f"{v:>18.2f}" for v in vals))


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


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smaller (c), (d) and baseline samples")
    ap.add_argument("--breakdown", action="store_true", help="where the evaluations go")
    args = ap.parse_args()
    cfg = default_config()
    warm_up(cfg)
    fl = measure_floor()
    np_rate = numpy_rate()
    kernel_ns = kernel_ns_per_sample(build_model(cfg))
    tangent_ns = kernel_ns_per_sample(build_model(cfg), tangents=True)
    rng = np.random.default_rng(20261214)
    n_base = 6 if args.quick else 12
    rows = [case_a(cfg, rng, n_base), *case_b(cfg, rng, n_base)]
    rows += [case_c(cfg, rng, n_base, args.quick), case_d(cfg, rng, n_base, args.quick)]
    model = build_model(cfg)
    samples = model.blade.r.size * 2 * model.n_samples
    print(
        f"hfwr {__version__} | {platform.processor() or platform.machine()} | "
        f"{os.cpu_count()} cores | numpy {np.__version__} | load {os.getloadavg()[0]:.1f} | "
        f"numpy rate {np_rate / 1e9:.2f} Gflop/s (elementwise, cache-resident)"
    )
    print(fl.line())
    print(
        f"kernel: {kernel_ns:.1f} ns per sample measured (64-point batch), "
        f"{kernel_ns / (fl.simd_s * 1e9):.1f}x the SIMD floor, "
        f"{kernel_ns / (fl.scalar_s * 1e9):.1f}x the scalar-libm floor; with the exact "
        f"derivatives (Newton's evaluations) {tangent_ns:.1f} ns, {tangent_ns / kernel_ns:.2f}x"
    )
    print(lanes_line(build_model(cfg)))
    print_table(rows, fl.simd_s, np_rate, f"{samples} samples per point-evaluation")
    print(startup_line(runs=5 if args.quick else 11))
    print(reynolds_polar_line(cfg, n=500 if args.quick else 2000))
    print(workers_line(runs=1 if args.quick else 3))
    print(design_population_line(args.quick))
    print(simulated_sweep_line())
    print(simulated_grid_line(5 if args.quick else 10))
    if args.breakdown:
        breakdown(cfg)
        print("\nper-sample instruction mix (floor.MIX_TABLE):")
        for fn, what, *counts in MIX_TABLE:
            print(f"  {fn:28} {what:40} " + " ".join(f"{c:5.2f}" for c in counts))
        print(f"  {'total':69} " + " ".join(f"{v:5.2f}" for v in MIX.values()))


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
