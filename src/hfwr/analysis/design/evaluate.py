"""Objectives of a design study and the batched evaluation of candidate designs.

An objective is written ``NAME`` or ``NAME@VALUE``:

- ``efficiency@L``: constant-lift efficiency epsilon = L / P_el at the lift target L [g]
  (Eq 26; the power that makes the lift is found by :func:`hfwr.analysis.efficiency`), maximised;
- ``lift@P``: mean lift [g] at the total power P [W] (Eqs 17-24), maximised;
- ``efficiency``, ``lift``: the same at the candidate's own ``power`` variable, maximised;
- ``power``: the electrical power drawn at the candidate's ``power`` [W], minimised;
- ``wing_area``: the planform area of all wings [m^2] (n_wings x integral of the chord over
  the span), minimised.

A candidate is a design (configuration updates) with an operating point (ratio, power).
Candidates that share a design share one model (:func:`hfwr.readings.build_model`): they are
grouped, and each group is one task, solved batched over its ratios and lift targets. Tasks
run in this process, in local worker processes or on a dask.distributed cluster
(:class:`Runner`); the result of a task does not depend on where it ran.

Every candidate gets a record: its objective values, ``feasible``, a ``status`` (a
:class:`hfwr.status.Status` code, or :data:`INVALID_DESIGN` when the configuration refuses the
design), a ``reason`` and a ``violation`` (0 when feasible; the relative lift shortfall, 1 for
any other failure, 10 for an invalid design), so that infeasible candidates are penalised and
recorded, never dropped.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from hfwr.config import Config
from hfwr.errors import ConfigError, InputError

__all__ = [
    "INVALID_DESIGN",
    "OBJECTIVE_KINDS",
    "Objective",
    "Runner",
    "design_task",
    "evaluate_candidates",
    "parse_objectives",
    "wing_area_m2",
]

INVALID_DESIGN = 100
"""Status of a candidate whose design the configuration refuses (e.g. phi_min > phi_max)."""

Kind = Literal["efficiency_at", "lift_at", "efficiency", "lift", "power", "wing_area"]
OBJECTIVE_KINDS: dict[str, tuple[Kind, int, str]] = {
    # text -> (kind, sense: +1 maximise / -1 minimise, unit)
    "efficiency@": ("efficiency_at", 1, "g/W"),
    "lift@": ("lift_at", 1, "g"),
    "efficiency": ("efficiency", 1, "g/W"),
    "lift": ("lift", 1, "g"),
    "power": ("power", -1, "W"),
    "wing_area": ("wing_area", -1, "m^2"),
}
"""The objectives by how they are written (``NAME@`` takes a value)."""

METRICS = ("lift_g", "power_w", "power_electrical_w", "efficiency_g_per_w", "ratio")
"""The operating point of a candidate's first objective, recorded beside the objectives."""


@dataclass(frozen=True)
class Objective:
    """One objective: its kind, its value (L [g] or P [W]) and whether it is maximised."""

    kind: Kind
    value: float | None
    sense: int
    unit: str

    @property
    def name(self) -> str:
        """As written: ``efficiency@35``, ``wing_area``."""
        base = self.kind.removesuffix("_at")
        return f"{base}@{self.value:g}" if self.value is not None else base

    @property
    def own_power(self) -> bool:
        """Evaluated at the candidate's ``power`` variable."""
        return self.kind in ("efficiency", "lift", "power")


def parse_objectives(texts: Sequence[str], where: str = "--objectives") -> list[Objective]:
    """Objectives from their text (``efficiency@35``); InputError naming the bad one."""
    out: list[Objective] = []
    for raw in texts:
        text = raw.strip()
        name, at, value = text.partition("@")
        spec = OBJECTIVE_KINDS.get(name + at)
        if spec is None or (at and not value):
            known = ", ".join(
                k + ("L" if k == "efficiency@" else "P" if k == "lift@" else "")
                for k in OBJECTIVE_KINDS
            )
            raise InputError(f"{where}: {text!r} is no objective; known: {known}")
        number = None
        if at:
            try:
                number = float(value)
            except ValueError:
                raise InputError(f"{where}: {text!r}: {value!r} is not a number") from None
            if not (math.isfinite(number) and number > 0):
                raise InputError(f"{where}: {text!r}: the value must be finite and > 0")
        obj = Objective(spec[0], number, spec[1], spec[2])
        if obj.name in [o.name for o in out]:
            raise InputError(f"{where}: {obj.name} given twice")
        out.append(obj)
    if not out:
        raise InputError(f"{where}: give at least one objective")
    return out


def wing_area_m2(cfg: Config) -> float:
    """Planform area of all wings [m^2]: n_wings x span x mean chord (the chord table's mean
    over the span where there is one)."""
    g = cfg.geometry
    if g.chord_table is None:
        mean_chord = g.chord_m
    else:
        r = np.linspace(0.0, 1.0, 401)
        c = np.interp(r, g.chord_table.r_frac, g.chord_table.chord_m)
        mean_chord = float(np.sum(0.5 * (c[1:] + c[:-1]) * np.diff(r)))
    return float(g.n_wings * g.span_m * mean_chord)


# --------------------------------------------------------------------------- one design


def _empty(objectives: Sequence[Objective], ratio: float) -> dict[str, Any]:
    rec: dict[str, Any] = {o.name: math.nan for o in objectives}
    rec.update({k: math.nan for k in METRICS})
    rec.update(ratio=ratio, feasible=True, status=0, reason="", violation=0.0)
    return rec


def _fail(rec: dict[str, Any], obj: Objective, status: int, reason: str, violation: float) -> None:
    if rec["feasible"]:
        rec.update(status=int(status), reason=f"{obj.name}: {reason}")
    rec["feasible"] = False
    rec["violation"] += violation


def _invalid(
    objectives: Sequence[Objective], points: Sequence[tuple[float, float | None]], why: str
) -> list[dict[str, Any]]:
    out = []
    for ratio, _p in points:
        rec = _empty(objectives, ratio)
        rec.update(feasible=False, status=INVALID_DESIGN, reason=f"invalid design: {why}")
        rec["violation"] = 10.0
        out.append(rec)
    return out


def _at_lift(
    model: Any,
    objs: list[Objective],
    ratios: list[float],
    recs: list[dict[str, Any]],
    first: Objective | None,
) -> None:
    """efficiency@L of every candidate: one constant-lift solve over the design's ratios."""
    from hfwr.analysis.constant_lift import efficiency

    distinct = sorted(set(ratios))
    targets = [float(o.value or 0.0) for o in objs]
    sol = efficiency(model.cfg, targets, distinct, model=model)
    ds = sol.dataset
    for i, o in enumerate(objs):
        target = targets[i]
        for rec, r in zip(recs, ratios, strict=True):
            j = distinct.index(r)
            at = {
                k: ds[k].values[i, j]
                for k in (
                    "power_w",
                    "power_electrical_w",
                    "efficiency_g_per_w",
                    "feasible",
                    "status",
                    "reason",
                    "lift_g_model",
                )
            }
            rec[o.name] = float(at["efficiency_g_per_w"])
            if not bool(at["feasible"]):
                short = max(0.0, (target - float(at["lift_g_model"])) / target)
                _fail(rec, o, int(at["status"]), str(at["reason"]), 1.0 + short)
                rec[o.name] = math.nan
            if o is first:
                rec.update(
                    lift_g=target,
                    power_w=float(at["power_w"]),
                    power_electrical_w=float(at["power_electrical_w"]),
                    efficiency_g_per_w=float(at["efficiency_g_per_w"]),
                )


def _at_power(
    model: Any,
    objs: list[Objective],
    points: Sequence[tuple[float, float | None]],
    recs: list[dict[str, Any]],
    first: Objective | None,
) -> None:
    """lift@P and the own-power objectives: one batch of operating points."""
    from hfwr.point import evaluate_points

    ratios = np.array([r for r, _ in points], float)
    for o in objs:
        if o.own_power:
            power = np.array([p for _, p in points], float)
        else:
            power = np.full(ratios.shape, float(o.value))  # type: ignore[arg-type]
        b = evaluate_points(model, power, ratios, model.cfg.cycle.mu_fixed)
        p_el = b.power_rot_electrical_w + b.power_flap_electrical_w
        values = {"lift": b.lift_g, "efficiency": b.lift_g / p_el, "power": p_el}
        value = values["lift" if o.kind == "lift_at" else o.kind]
        reason = b.reason
        for k, rec in enumerate(recs):
            rec[o.name] = float(value[k])
            if not b.feasible[k]:
                _fail(rec, o, int(b.status[k]), str(reason[k]), 1.0)
                rec[o.name] = math.nan
            if o is first:
                rec.update(
                    lift_g=float(b.lift_g[k]),
                    power_w=float(power[k]),
                    power_electrical_w=float(p_el[k]),
                    efficiency_g_per_w=float(b.lift_g[k] / p_el[k]),
                )


def design_task(
    cfg_json: str,
    updates: Sequence[tuple[str, Any]],
    points: Sequence[tuple[float, float | None]],
    objective_names: Sequence[str],
) -> list[dict[str, Any]]:
    """Evaluate one design at its candidates' (ratio, power) points (picklable: runs in
    workers too). Returns one record per point, in order."""
    from hfwr.config import validate_config
    from hfwr.readings import build_model

    objectives = parse_objectives(objective_names)
    try:
        cfg = validate_config(json.loads(cfg_json)).with_updates(dict(updates))
        model = build_model(cfg)
    except ConfigError as err:
        return _invalid(objectives, points, "; ".join(err.problems))
    recs = [_empty(objectives, r) for r, _ in points]
    operating = [o for o in objectives if o.kind != "wing_area"]
    first = operating[0] if operating else None
    area = wing_area_m2(cfg)
    try:
        lifts = [o for o in objectives if o.kind == "efficiency_at"]
        if lifts:
            _at_lift(model, lifts, [r for r, _ in points], recs, first)
        powered = [o for o in operating if o.kind != "efficiency_at"]
        if powered:
            _at_power(model, powered, points, recs, first)
    except InputError as err:  # e.g. a design whose idle draw exceeds the power asked
        return _invalid(objectives, points, "; ".join(err.problems))
    for rec in recs:
        for o in objectives:
            if o.kind == "wing_area":
                rec[o.name] = area
    return recs


# --------------------------------------------------------------------------- where tasks run


class Runner:
    """Runs tasks here (``workers`` = 1), in local processes or on a dask cluster.

    A context manager: the worker pool (or the dask client) is started once and kept for
    every batch, so the workers' compiled kernels are reused. Results come back in the order
    the tasks were given, whatever finished first.
    """

    def __init__(self, workers: int = 1, scheduler: Any = None) -> None:
        if workers < 1:
            raise InputError(f"--workers = {workers}: must be >= 1")
        self.workers = workers
        self.scheduler = scheduler
        self._pool: ProcessPoolExecutor | None = None
        self._client: Any = None
        self._own_client = False

    def __enter__(self) -> Runner:
        if self.scheduler is not None:
            try:
                from distributed import Client
            except ImportError:  # pragma: no cover - depends on the environment
                raise InputError(
                    "--scheduler needs dask.distributed: pip install 'dask[distributed]'"
                ) from None
            self._own_client = isinstance(self.scheduler, str)
            self._client = Client(self.scheduler) if self._own_client else self.scheduler
        elif self.workers > 1:
            self._pool = ProcessPoolExecutor(max_workers=self.workers)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None
        if self._client is not None and self._own_client:
            self._client.close()
        self._client = None

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]]) -> list[Any]:
        """``[fn(*t) for t in tasks]``, wherever the runner runs them."""
        if self._client is not None:
            futs = [
                self._client.submit(
                    fn, *t, pure=False, key=f"hfwr-design-{os.getpid()}-{i}-{id(tasks)}"
                )
                for i, t in enumerate(tasks)
            ]
            return list(self._client.gather(futs))
        if self._pool is not None and len(tasks) > 1:
            pool_futs: list[Future[Any]] = [self._pool.submit(fn, *t) for t in tasks]
            return [f.result() for f in pool_futs]
        return [fn(*t) for t in tasks]


def _key(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


def evaluate_candidates(
    cfg: Config,
    candidates: Sequence[tuple[dict[str, Any], float, float | None]],
    objectives: Sequence[Objective],
    runner: Runner | None = None,
) -> list[dict[str, Any]]:
    """One record per candidate ``(updates, ratio, power)``, in order: candidates of one
    design are solved as one task (one model, batched over their points)."""
    groups: dict[str, list[int]] = {}
    for i, (updates, _r, _p) in enumerate(candidates):
        groups.setdefault(_key(sorted(updates.items())), []).append(i)
    cfg_json = cfg.model_dump_json()
    names = [o.name for o in objectives]
    order = list(groups.values())
    tasks = [
        (
            cfg_json,
            tuple(sorted(candidates[idx[0]][0].items())),
            [(candidates[i][1], candidates[i][2]) for i in idx],
            names,
        )
        for idx in order
    ]
    results = (runner or Runner()).map(design_task, tasks)
    out: list[dict[str, Any]] = [{}] * len(candidates)
    for idx, recs in zip(order, results, strict=True):
        for i, rec in zip(idx, recs, strict=True):
            out[i] = rec
    return out
