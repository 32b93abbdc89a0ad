"""Design optimisation: the best design and operating point for one objective, or the Pareto
front of several.

One objective (e.g. ``efficiency@35``: maximise the constant-lift efficiency epsilon = L / P_el
of Eq 26 at 35 g): scipy's differential evolution (seeded, batched: each generation is one
call, :func:`hfwr.analysis.design.evaluate.evaluate_candidates`), then a local polish of the
continuous variables by :func:`scipy.optimize.minimize` within the bounds (Nelder-Mead or
L-BFGS-B), the choices held. Several objectives: pymoo's NSGA-II (seeded), the constraint
violation as pymoo's inequality constraint; the front is the non-dominated feasible set.

Constraints (throttles within range, energy checks, solver convergence, lift reachable, a
design the configuration accepts) come from each candidate's status. An infeasible candidate
is penalised, never dropped: differential evolution sees ``PENALTY + violation`` (worse than
any feasible value), NSGA-II its violation; both are recorded in the history with their
status and reason (:mod:`hfwr.analysis.design.history`).

Under a self-consistent mu coupling (readings.mu_coupling = "kinematic") Eq 25's mu depends on
the whole ratio sweep, so a candidate ratio has no efficiency of its own: the optimiser needs
the one-pass reading and says so.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.analysis.design.evaluate import (
    METRICS,
    Objective,
    Runner,
    evaluate_candidates,
)
from hfwr.analysis.design.history import MANIFEST, History, fingerprint
from hfwr.analysis.design.space import DesignSpace
from hfwr.config import Config
from hfwr.config.design import OptimizeSection
from hfwr.errors import InputError

__all__ = ["PENALTY", "OptimizeResult", "Problem", "non_dominated", "optimize"]

PENALTY = 1e6
"""What differential evolution sees for an infeasible candidate, plus its violation."""

Progress = Callable[[int, int, float | None], None]
"""progress(evaluations so far, batch, best objective value so far or None)."""


@dataclass(frozen=True)
class Problem:
    """What is optimised: the base configuration, the space, the objectives and the budget."""

    cfg: Config
    space: DesignSpace
    objectives: tuple[Objective, ...]
    settings: OptimizeSection

    def __post_init__(self) -> None:
        from hfwr.readings import build_model

        if build_model(self.cfg).mu_coupling.self_consistent:
            raise InputError(
                "optimize: readings.mu_coupling = 'kinematic' makes Eq 25's mu depend on the "
                "whole ratio sweep, so a candidate ratio has no efficiency of its own; use "
                "the one-pass reading (mu_coupling = 'weight')"
            )
        own = [o.name for o in self.objectives if o.own_power]
        at = [o.name for o in self.objectives if not o.own_power and o.kind != "wing_area"]
        if own and not self.space.has("power"):
            raise InputError(f"optimize: {own[0]} needs power = [lower, upper] in the variables")
        if at and self.space.has("power"):
            raise InputError(
                f"optimize: {at[0]} sets the power itself; remove power from the variables "
                "(or use the objectives efficiency, lift, power)"
            )
        if not self.space.free:
            raise InputError("optimize: every variable is fixed (lower = upper); nothing to search")

    @property
    def multi(self) -> bool:
        return len(self.objectives) > 1

    def fingerprint(self) -> str:
        return fingerprint(
            {
                "config": self.cfg.model_dump(mode="json"),
                "variables": [
                    (v.name, v.kind, v.lower, v.upper, list(v.values)) for v in self.space.variables
                ],
                "objectives": [o.name for o in self.objectives],
                "settings": self.settings.model_dump(mode="json", exclude={"variables", "choices"}),
            }
        )

    @property
    def columns(self) -> list[str]:
        return [
            *(o.name for o in self.objectives),
            *METRICS,
            "feasible",
            "status",
            "reason",
            "violation",
        ]


@dataclass
class OptimizeResult:
    """The outcome: the best candidate (one objective) or the front (several), the history."""

    problem: Problem
    history: History
    best: list[dict[str, Any]]  # one member (single objective) or the front
    evaluations: int
    computed: int
    seconds: float
    converged: bool
    message: str
    written: list[Path] = field(default_factory=list)

    @property
    def rate(self) -> float:
        """Evaluations computed per second [1/s] (those taken from a resumed history excluded)."""
        return self.computed / self.seconds if self.seconds > 0 else math.nan


class _Evaluator:
    """The batched, cached, recorded objective of a problem."""

    def __init__(
        self,
        problem: Problem,
        runner: Runner,
        history: History,
        out_dir: Path | None,
        progress: Progress | None,
    ) -> None:
        self.p, self.runner, self.history = problem, runner, history
        self.out_dir, self.progress = out_dir, progress
        self.batch = 0
        self.computed = 0
        self.seconds = 0.0
        self.best: float | None = None

    def value(self, rec: dict[str, Any]) -> float:
        """The minimised value of one objective: -sense * value, or the penalty."""
        if not rec["feasible"]:
            return PENALTY + float(rec["violation"])
        o = self.p.objectives[0]
        return -o.sense * float(rec[o.name])

    def __call__(self, xs: NDArray[np.float64], phase: str = "global") -> list[dict[str, Any]]:
        """Records of the rows of ``xs`` (S, d), taken from the history where known."""
        xs = np.atleast_2d(np.asarray(xs, float))
        recs: list[dict[str, Any] | None] = [self.history.lookup(x) for x in xs]
        todo = [i for i, r in enumerate(recs) if r is None]
        if todo:
            t0 = time.perf_counter()
            cands = []
            for i in todo:
                updates, op = self.p.space.decode(xs[i])
                cands.append((updates, float(op.get("ratio", 0.0)), op.get("power")))
            fresh = evaluate_candidates(self.p.cfg, cands, self.p.objectives, self.runner)
            self.seconds += time.perf_counter() - t0
            self.computed += len(todo)
            for i, new in zip(todo, fresh, strict=True):
                recs[i] = new
        for x, rec in zip(xs, recs, strict=True):
            assert rec is not None
            self.history.add(
                x,
                rec,
                self.batch,
                phase,
                self.value(rec) if not self.p.multi else float(rec["violation"]),
            )
            self._track(rec)
        self.batch += 1
        if self.out_dir is not None:
            self.history.write(self.out_dir, {"fingerprint": self.p.fingerprint()})
        if self.progress:
            self.progress(len(self.history), self.batch, self.best)
        return recs  # type: ignore[return-value]

    def _track(self, rec: dict[str, Any]) -> None:
        if rec["feasible"]:
            o = self.p.objectives[0]
            v = float(rec[o.name])
            if self.best is None or o.sense * (v - self.best) > 0:
                self.best = v


def _differential_evolution(p: Problem, ev: _Evaluator) -> tuple[bool, str]:
    """The global search; returns (converged, message)."""
    from scipy.optimize import differential_evolution

    s = p.settings
    d = len(p.space.free)

    def f(x: NDArray[np.float64]) -> NDArray[np.float64]:
        xs = np.asarray(x, float).T.reshape(-1, d)  # scipy gives (d, S)
        return np.array([ev.value(r) for r in ev(xs)])

    res = differential_evolution(
        f,
        list(zip(p.space.lower, p.space.upper, strict=True)),
        maxiter=s.generations,
        popsize=max(1, math.ceil(s.population / d)),
        tol=s.tolerance,
        rng=np.random.default_rng(s.seed),
        polish=False,
        init="latinhypercube",
        vectorized=True,
        updating="deferred",
        integrality=p.space.integrality,
    )
    return bool(res.success), str(res.message)


def _polish(p: Problem, ev: _Evaluator, x0: NDArray[np.float64]) -> tuple[bool, str]:
    """A local search of the continuous variables from ``x0`` within the bounds."""
    from scipy.optimize import minimize

    real = ~p.space.integrality
    if not np.any(real):
        return True, "no continuous variable to polish"
    lo, hi = p.space.lower[real], p.space.upper[real]

    def f(z: NDArray[np.float64]) -> float:
        x = x0.copy()
        x[real] = np.clip(z, lo, hi)
        return ev.value(ev(x[None, :], phase="polish")[0])

    s = p.settings
    options: dict[str, Any] = {
        "maxfev" if s.polish_method == "Nelder-Mead" else "maxfun": s.polish_evaluations
    }
    if s.polish_method == "Nelder-Mead":
        options.update(xatol=1e-6, fatol=1e-9)
    res = minimize(
        f, x0[real], method=s.polish_method, bounds=list(zip(lo, hi, strict=True)), options=options
    )
    return bool(res.success), str(res.message)


def _best_rows(p: Problem, history: History) -> list[dict[str, Any]]:
    """The best row (lowest value, earliest on ties) of a single-objective history."""
    rows = [r for r in history.rows if r["feasible"]]
    if not rows:
        rows = history.rows
    return [min(rows, key=lambda r: (r["value"], r["evaluation"]))]


def non_dominated(f: NDArray[np.float64]) -> NDArray[np.int_]:
    """Indices of the rows of ``f`` (minimised, (n, m)) that no other row dominates; among
    identical rows the first is kept."""
    keep: list[int] = []
    for i in range(f.shape[0]):
        dominated = np.any(np.all(f <= f[i], axis=1) & np.any(f < f[i], axis=1))
        duplicate = any(np.array_equal(f[j], f[i]) for j in keep)
        if not dominated and not duplicate:
            keep.append(i)
    return np.array(keep, dtype=int)


def _nsga2(p: Problem, ev: _Evaluator) -> tuple[bool, str]:
    """The multi-objective search (pymoo NSGA-II), the violation as its constraint."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.config import Config as PymooConfig
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.optimize import minimize

    PymooConfig.warnings["not_compiled"] = False
    objs = p.objectives
    grid = p.space

    class _P(PymooProblem):
        def __init__(self) -> None:
            super().__init__(
                n_var=len(grid.free), n_obj=len(objs), n_ieq_constr=1, xl=grid.lower, xu=grid.upper
            )

        def _evaluate(self, x: NDArray[np.float64], out: dict[str, Any], *a: Any, **k: Any) -> None:
            xs = _snap(grid, x)
            recs = ev(xs)
            out["F"] = np.array(
                [[(-o.sense * r[o.name]) if r["feasible"] else PENALTY for o in objs] for r in recs]
            )
            out["G"] = np.array([[r["violation"] if not r["feasible"] else -1.0] for r in recs])

    s = p.settings
    res = minimize(
        _P(), NSGA2(pop_size=s.population), ("n_gen", s.generations), seed=s.seed, verbose=False
    )
    return (
        res.X is not None,
        "front of the last generation" if res.X is not None else "no feasible candidate found",
    )


def _snap(space: DesignSpace, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Integer and choice coordinates rounded (pymoo searches reals)."""
    xs = np.atleast_2d(np.asarray(x, float)).copy()
    ints = space.integrality
    xs[:, ints] = np.round(xs[:, ints])
    return xs


def _front_rows(p: Problem, history: History) -> list[dict[str, Any]]:
    """The non-dominated feasible rows of the whole history."""
    rows = [r for r in history.rows if r["feasible"]]
    if not rows:
        return []
    f = np.array([[-o.sense * r[o.name] for o in p.objectives] for r in rows])
    return [rows[i] for i in non_dominated(f)]


def optimize(
    problem: Problem,
    *,
    runner: Runner | None = None,
    out_dir: Path | None = None,
    resume: bool = False,
    progress: Progress | None = None,
) -> OptimizeResult:
    """Run the optimisation (see the module docstring); the history is written to ``out_dir``
    after every batch, and ``resume`` replays a saved run, computing only what it lacks."""
    from hfwr.output.io import write_json

    fp = problem.fingerprint()
    history = History(problem.space.names, problem.columns)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        if resume:
            history.seed_cache(History.load(out_dir, problem.space.names, problem.columns, fp))
        write_json(
            out_dir / MANIFEST,
            {"fingerprint": fp, "objectives": [o.name for o in problem.objectives]},
        )
    elif resume:
        raise InputError("--resume needs --out DIR (the folder holding the saved history)")
    t0 = time.perf_counter()
    with runner or Runner() as run:
        ev = _Evaluator(problem, run, history, out_dir, progress)
        if problem.multi:
            converged, message = _nsga2(problem, ev)
            best = _front_rows(problem, history)
        else:
            converged, message = _differential_evolution(problem, ev)
            best = _best_rows(problem, history)
            if problem.settings.polish and best[0]["feasible"]:
                x0 = np.array([best[0][f"x:{n}"] for n in problem.space.names])
                ok, why = _polish(problem, ev, x0)
                converged, message = converged and ok, f"{message}; polish: {why}"
                best = _best_rows(problem, history)
    converged = converged and bool(best) and all(r["feasible"] for r in best)
    return OptimizeResult(
        problem,
        history,
        best,
        len(history),
        ev.computed,
        ev.seconds if ev.computed else time.perf_counter() - t0,
        converged,
        message,
    )


def design_of(problem: Problem, row: dict[str, Any]) -> dict[str, Any]:
    """``{variable: value}`` of a history row (every variable, fixed ones included)."""
    return problem.space.design([row[f"x:{n}"] for n in problem.space.names])


def config_of(problem: Problem, row: dict[str, Any]) -> Config:
    """The complete configuration of a history row's design."""
    updates, _ = problem.space.decode([row[f"x:{n}"] for n in problem.space.names])
    return problem.cfg.with_updates(updates)


def rows_x(problem: Problem, rows: Sequence[dict[str, Any]]) -> NDArray[np.float64]:
    """The coordinates of history rows, (n, d)."""
    return np.array([[r[f"x:{n}"] for n in problem.space.names] for r in rows], float)
