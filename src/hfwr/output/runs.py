"""The readings `hfwr reproduce` evaluates side by side, and what is computed under each.

Readings (on top of the user's configuration):

- ``one-pass``: mu_coupling "weight", periodic kinematics (the default);
- ``self-consistent``: mu_coupling "kinematic", periodic kinematics;
- ``self-consistent-printed``: mu_coupling "kinematic", the printed Eqs 3-4 and 10;
- ``one-pass-rest-max``: as one-pass, but a static wing (ratio 0) rests on phi_max, a
  sensitivity of the ratio-0 baseline every gain is measured against;
- ``one-pass-dc``: as one-pass, with both motors as DC models (readings.motor_model "dc"):
  Omega from the rotation motor's torque-speed line instead of the Eq 18 torque fit, and the
  flapping frequency from the flap motor's load (readings.flap_frequency "auto") instead of
  Eq 18's f;
- ``one-pass-neuralfoil``: as one-pass, with the Reynolds-aware polar of a thin flat plate
  (aero.polar "neuralfoil", issue 13) instead of the Dickinson Robofly fit;
- ``simulated``: the crank, the passive pitch hinge and the rotor moving under their own
  torques (readings.wing_dynamics "simulated", issue 14): f, mu, k and the rest pitch emerge.
  Its limit cycles cost about 0.1 s a point, so it computes less (:data:`COMPUTED`): the grid
  optimum, and Eq 26 on a coarser ratio grid.

The readings run in two processes, each costly one split into its sweep and its Eq 26 part
(:data:`SPLIT`), the jobs started costliest first (:data:`COST_ORDER`); side jobs (the
robustness screen) join the same pool. A job of :data:`AFTER_COMPILE` starts only once the
sweep of its reading has compiled the dynamics kernel (or loaded it from numba's cache), so
that a first run after an install compiles it once, not in both processes at the same time.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr.analysis import decompose_gain, efficiency
from hfwr.analysis.grid import DEFAULT_POWERS, DEFAULT_RATIOS, check_grid
from hfwr.analysis.optimal_ratio import optimum
from hfwr.analysis.sweeps import solve_sweep, sweep_dataset
from hfwr.config import Config
from hfwr.point import evaluate_points
from hfwr.readings import build_model

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "AFTER_COMPILE",
    "COMPUTED",
    "COST_ORDER",
    "FIG14_SIMULATED",
    "FIG_POWER",
    "READINGS",
    "SPLIT",
    "Computed",
    "ReadingResult",
    "default_workers",
    "nearest",
    "run_jobs",
    "run_reading",
    "run_readings",
]

READINGS: dict[str, dict[str, Any]] = {
    "one-pass": {"readings.mu_coupling": "weight", "readings.kinematics": "periodic"},
    "self-consistent": {"readings.mu_coupling": "kinematic", "readings.kinematics": "periodic"},
    "self-consistent-printed": {
        "readings.mu_coupling": "kinematic",
        "readings.kinematics": "paper",
    },
    "one-pass-rest-max": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "pitch.rest_stop": "max",
    },
    "one-pass-dc": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "readings.motor_model": "dc",
    },
    "one-pass-neuralfoil": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "aero.polar": "neuralfoil",
        "aero.section": "flat_plate",
    },
    "simulated": {"readings.wing_dynamics": "simulated"},
}
"""Reading name -> the configuration updates that make it."""


@dataclass(frozen=True)
class Computed:
    """What a reading computes where it computes less than the others (the report and the
    claims say so): ``refine_optimum`` False takes each power's best grid ratio as its
    optimum (no off-grid point is solved); ``efficiency_ratios`` is Eq 26's ratio grid
    (None: the sweep's, :data:`hfwr.analysis.grid.DEFAULT_RATIOS`); ``note`` says it in words."""

    refine_optimum: bool = True
    efficiency_ratios: tuple[float, ...] | None = None
    note: str = ""


SIMULATED_EFFICIENCY_RATIOS = tuple(float(r) for r in np.round(np.linspace(0.0, 1.0, 6), 10))
"""Eq 26's ratios under the simulated reading: 0, 0.2, ..., 1 (every other sweep ratio)."""

COMPUTED: dict[str, Computed] = {
    "simulated": Computed(
        refine_optimum=False,
        efficiency_ratios=SIMULATED_EFFICIENCY_RATIOS,
        note=(
            "computed on a coarser grid than the other readings, to keep hfwr reproduce "
            "within its time budget (each simulated point is a limit cycle, about 0.1 s): "
            "the optimal ratio per power is the best point of the sweep's 0.1 grid (not "
            "refined between grid points), and the constant-lift efficiency (Eq 26) is "
            "solved at ϑ = "
            + ", ".join(f"{r:g}" for r in SIMULATED_EFFICIENCY_RATIOS)
            + " only"
        ),
    ),
}
"""Reading name -> what it computes where that is less than the default (:class:`Computed`)."""

SPLIT = ("simulated",)
"""Readings run as two jobs (sweep and optimum; Eq 26 and the gain decomposition) so that the
two processes share their cost."""

COST_ORDER = (
    "simulated:efficiency",
    "simulated:sweep",
    "one-pass",
    "one-pass-neuralfoil",
    "self-consistent-printed",
    "robustness",
    "one-pass-dc",
    "self-consistent",
    "one-pass-rest-max",
)
"""The order the jobs are started in when they run in parallel: a greedy longest-first
schedule over the two processes (:data:`AFTER_COMPILE` holds a job back until its kernel is
compiled), the costliest first on a first run after an install, except ``one-pass``: it goes
third so that the second process compiles the Dickinson polar's kernels (the vectorised ones
of :mod:`hfwr.physics.aero.lanes`, about 10 s of compile) first, and numba's cache serves them
to the simulated sweep, whose start guess needs them once its dynamics kernel is compiled;
after the NeuralFoil reading both processes compiled them at the same time (first run 60 s
against 50 s, measured 2026-12-25). First-run seconds then: the simulated sweep 30 with its
compile, ``one-pass`` 16 with the aero kernels' compile, NeuralFoil 7, the simulated Eq 26 4,
the others 2 or less; warm the simulated sweep and Eq 26 take about 5 s each, NeuralFoil 1.4,
the others 2 or less."""

AFTER_COMPILE = {"simulated:efficiency": "simulated:sweep"}
"""Job -> the job that compiles its kernel first: in a pool, the job starts only once that one
has compiled (or loaded) the dynamics kernel (about 12-17 s of one core on a first run, 1 s from
numba's cache), the other process meanwhile solving the next jobs of :data:`COST_ORDER`; the
results are the same either way (the kernel is the same)."""

FIG_POWER = 15.0
"""The total power [W] of the single-power figures (17-19) and claims (C2-C5)."""

FIG14_SIMULATED = {"power_w": FIG_POWER, "ratio": 0.7}
"""The operating point of the simulated counterpart of Fig 14 (the paper's optimum at 15 W)."""


@dataclass
class ReadingResult:
    """Everything computed under one reading. ``efficiency_seconds``: of ``seconds``, those
    of Eq 26 and the gain decomposition [s] (0 where not solved); ``fig14_simulated``: the
    simulated counterpart of Fig 14 (``fig14_simulated_data`` of
    :mod:`hfwr.output.simulated_figures`) under a reading whose wing dynamics are simulated,
    else None."""

    name: str
    cfg: Config
    sweep: xr.Dataset
    optimum: list[dict[str, Any]]
    efficiency: xr.Dataset | None
    targets: list[dict[str, Any]] | None
    fig18: dict[str, Any] = field(default_factory=dict)
    decomposition: list[dict[str, Any]] | None = None
    seconds: float = 0.0
    efficiency_seconds: float = 0.0
    fig14_simulated: dict[str, Any] | None = None

    @property
    def computed(self) -> Computed:
        """What this reading computes (:data:`COMPUTED`; the default where not listed)."""
        return COMPUTED.get(self.name, Computed())

    @property
    def converged(self) -> bool:
        """Whether the μ fixed point (Eq 25) converged (always under one-pass readings)."""
        return bool(int(self.sweep.attrs.get("mu_converged", 1)))


def nearest(values: np.ndarray, x: float) -> int:
    """Index of the value nearest to ``x``."""
    return int(np.argmin(np.abs(values - x)))


def _fig18_data(res: ReadingResult) -> dict[str, Any]:
    ds = res.sweep.sel(power=FIG_POWER, method="nearest")
    ratios = ds["ratio"].values
    model = build_model(res.cfg)
    mu_k = ds["mu_kinematic"].values
    b = evaluate_points(model, float(ds["power"]), ratios, mu_k)
    d = b.detail
    return {
        "ratios": ratios,
        "phase": d.s,
        "beta_star_deg": np.degrees(d.beta_star),
        "phi_deg": np.degrees(d.phi),
        "mu": mu_k,
        "mu_weight": ds["mu"].values,
        "alpha_integral_deg": ds["alpha_up_integral_deg"].values,
    }


def _sweep_part(name: str, base: Config, updates: dict[str, Any]) -> ReadingResult:
    """The sweep and its optimum under one reading, the data of Figs 18 (and 14, simulated)."""
    t0 = time.perf_counter()
    cfg = base.with_updates(updates)
    refine = COMPUTED.get(name, Computed()).refine_optimum
    model = build_model(cfg)  # sweep_with_optimum, keeping the solved points
    p, r = check_grid(DEFAULT_POWERS, DEFAULT_RATIOS, cfg)
    sol = solve_sweep(model, p, r)
    ds = sweep_dataset(sol, cfg)
    opt = optimum(cfg, ds, model=model, sol=sol, refine=refine)
    res = ReadingResult(name, cfg, ds, opt, None, None)
    if model.wing_dynamics.emergent_mu:
        from hfwr.output.simulated_figures import fig14_simulated_data

        at = FIG14_SIMULATED
        i = nearest(p, at["power_w"]) * r.size + nearest(r, at["ratio"])
        on_grid = abs(p[i // r.size] - at["power_w"]) + abs(r[i % r.size] - at["ratio"]) < 1e-9
        res.fig14_simulated = fig14_simulated_data(
            cfg, **at, batch=sol.batch if on_grid else None, index=i if on_grid else 0
        )
    else:  # Fig 18 at the kinematic mu (a simulated cycle has no prescribed kinematics)
        res.fig18 = _fig18_data(res)
    res.seconds = time.perf_counter() - t0
    return res


def _efficiency_part(
    name: str, base: Config, updates: dict[str, Any]
) -> tuple[Any, list[dict[str, Any]] | None, float]:
    """Eq 26 and the gain decomposition under one reading: (EfficiencySolution, decomposition,
    seconds)."""
    t0 = time.perf_counter()
    cfg = base.with_updates(updates)
    ratios = COMPUTED.get(name, Computed()).efficiency_ratios or DEFAULT_RATIOS
    e = efficiency(cfg, ratios=ratios)
    dec = decompose_gain(cfg, ratios=ratios, eff=e)
    return e, dec, time.perf_counter() - t0


def _join(res: ReadingResult, part: tuple[Any, list[dict[str, Any]] | None, float]) -> None:
    """Put an Eq 26 part into its reading's result (kept only where mu converged)."""
    e, dec, seconds = part
    if res.converged:
        res.efficiency, res.targets, res.decomposition = e.dataset, e.targets, dec
    res.seconds += seconds
    res.efficiency_seconds = seconds


def run_reading(name: str, base: Config, updates: dict[str, Any]) -> ReadingResult:
    """Solve the sweep, optimum and constant-lift efficiency under one reading (the
    efficiency only where mu converged; :data:`COMPUTED` says where a reading computes
    less)."""
    res = _sweep_part(name, base, updates)
    if res.converged:
        _join(res, _efficiency_part(name, base, updates))
    return res


def default_workers() -> int:
    """Processes for the readings and the figures: ``_workers``."""
    return _workers()


def _workers() -> int:
    """Processes for the readings: the cores this process may use, at most two (the readings
    are five unequal jobs; two processes finish them about as early as five)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(2, cores))


def run_readings(
    base: Config,
    readings: dict[str, dict[str, Any]] | None = None,
    say: Callable[[str], None] | None = None,
    workers: int | None = None,
) -> dict[str, ReadingResult]:
    """:func:`run_reading` of every reading (default :data:`READINGS`), in ``readings``'
    order; with more than one worker (default: two where two cores are free) in separate
    processes, the costliest first (:data:`COST_ORDER`). Each reading is the same
    computation in either case, so the results are identical."""
    return run_jobs(base, readings, say, workers)[0]


_COMPILED: Any = None
"""In a pool's worker: the event set once the dynamics kernel is compiled (:func:`_init_worker`)."""


def _init_worker(compiled: Any) -> None:
    """The pool's worker initialiser: keep the shared "kernel compiled" event."""
    global _COMPILED
    _COMPILED = compiled


def _compile_kernels(cfg: Config) -> None:
    """Compile (or load) the dynamics kernel of a simulated reading, solving nothing."""
    model = build_model(cfg)
    if model.wing_dynamics.emergent_mu:
        from hfwr.dynamics.limit_cycle import compile_kernel
        from hfwr.dynamics.params import pack

        compile_kernel(pack(model))


def _job(kind: str, name: str, base: Config, updates: dict[str, Any]) -> Any:
    """One job of the pool: a whole reading, its sweep part or its Eq 26 part. A sweep part
    in a pool first compiles its kernel and says so (:data:`AFTER_COMPILE`)."""
    if kind == "sweep" and _COMPILED is not None:
        try:
            _compile_kernels(base.with_updates(updates))
        finally:  # a failure is the sweep's to report: the waiting jobs start regardless
            _COMPILED.set()
    if kind == "sweep":
        return _sweep_part(name, base, updates)
    if kind == "efficiency":
        return _efficiency_part(name, base, updates)
    return run_reading(name, base, updates)


def run_jobs(
    base: Config,
    readings: dict[str, dict[str, Any]] | None = None,
    say: Callable[[str], None] | None = None,
    workers: int | None = None,
    side: dict[str, Callable[[], Any]] | None = None,
) -> tuple[dict[str, ReadingResult], dict[str, Any]]:
    """:func:`run_readings`, and ``side`` jobs (name -> a picklable callable without
    arguments, e.g. the robustness screen) in the same pool: (the reading results, the side
    results by name). A reading of :data:`SPLIT` runs as two jobs, its sweep and its Eq 26
    part, joined here; Eq 26 is kept only where mu converged, as :func:`run_reading` does."""
    readings = READINGS if readings is None else readings
    side = side or {}
    say = say or (lambda _m: None)
    n = _workers() if workers is None else workers
    jobs: dict[str, tuple[str, str]] = {}
    for name in readings:
        if name in SPLIT:
            jobs[f"{name}:sweep"] = ("sweep", name)
            jobs[f"{name}:efficiency"] = ("efficiency", name)
        else:
            jobs[name] = ("all", name)
    if n <= 1 or len(jobs) + len(side) <= 1:
        done: dict[str, Any] = {}
        for key, (kind, name) in jobs.items():
            say(f"solving reading '{key}'")
            done[key] = _job(kind, name, base, readings[name])
        side_done = {k: f() for k, f in side.items()}
    else:
        rank = {name: i for i, name in enumerate(COST_ORDER)}
        order = sorted([*jobs, *side], key=lambda k: rank.get(k, -1))
        names = ", ".join(repr(k) for k in [*readings, *side])
        say(f"solving readings {names} in {n} processes")
        compiles_dynamics = any(first in order for first in AFTER_COMPILE.values())
        if multiprocessing.get_start_method() == "fork" and not compiles_dynamics:
            # compile (or load) the aero kernels once here: forked workers inherit them, instead
            # of each compiling its own on the first run after an install. With a simulated
            # reading one worker starts by compiling the dynamics kernel (longer than the aero
            # kernels), so the other compiles the aero kernels meanwhile (numba's cache then
            # serves the first): the two compiles overlap instead of following each other
            evaluate_points(build_model(base), 15.0, 0.5, 0.5)
        compiled = multiprocessing.get_context().Event()
        with ProcessPoolExecutor(
            max_workers=n, initializer=_init_worker, initargs=(compiled,)
        ) as pool:

            def submit(k: str) -> Future[Any]:
                if k in jobs:
                    return pool.submit(_job, *jobs[k], base, readings[jobs[k][1]])
                return pool.submit(side[k])

            futures = _schedule(order, submit, n, compiled)
            done = {k: futures[k].result() for k in jobs}
            side_done = {k: futures[k].result() for k in side}
    out: dict[str, ReadingResult] = {}
    for name in readings:
        if name in SPLIT:
            out[name] = done[f"{name}:sweep"]
            _join(out[name], done[f"{name}:efficiency"])
        else:
            out[name] = done[name]
    return out, side_done


def _schedule(
    order: list[str], submit: Callable[[str], Future[Any]], n: int, compiled: Any
) -> dict[str, Future[Any]]:
    """Start the jobs in ``order`` with at most ``n`` running, each free process taking the
    first job that may start: a job of :data:`AFTER_COMPILE` once ``compiled`` is set or the
    job it waits for has ended (or is not in ``order``). Returns every job's future, all done."""
    futures: dict[str, Future[Any]] = {}
    pending = list(order)

    def may_start(k: str) -> bool:
        first = AFTER_COMPILE.get(k)
        if first is None or first not in order or compiled.is_set():
            return True
        return first in futures and futures[first].done()

    while pending or any(not f.done() for f in futures.values()):
        running = [f for f in futures.values() if not f.done()]
        for k in [k for k in pending if may_start(k)][: n - len(running)]:
            pending.remove(k)
            futures[k] = submit(k)
            running.append(futures[k])
        if running:  # wake on a job's end, and now and then for the compiled event
            wait(running, timeout=0.05 if pending else None, return_when=FIRST_COMPLETED)
    return futures
