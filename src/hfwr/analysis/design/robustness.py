"""How robust are claims C1, C6 and C7 (and the prototype), for the report of ``hfwr reproduce``.

:func:`robustness_summary` runs a small, seeded Morris screen (one-at-a-time steps along
random trajectories, Morris 1991; SALib) of the outputs the three claims are judged by, over
the inputs nobody measured well, and says which inputs move each verdict most. It then
optimises the prototype at 35 g on a small budget and compares its efficiency with the paper's
prototype at 30, 35 and 40 g. The defaults fit about 10 s on one core (about 1 s per sample).

The verdicts use the criteria of ``hfwr.output.claims``: C1 every C_Z optimum (refined) in
[0.695, 0.805] (here at 10, 20 and 30 W); C6 every lift target's best grid ratio in
[0.5, 0.7] (30, 35, 40 g); C7 the gains at 30 and 40 g within 10 % of 1.743 and 2.148.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.analysis.design.evaluate import Runner
from hfwr.analysis.design.sensitivity import input_problem, model_function, run_sensitivity
from hfwr.config import Config
from hfwr.config.design import OptimizeSection, SensitivitySection

__all__ = ["CLAIM_OUTPUTS", "DEFAULT_INPUTS", "PAPER_GAINS", "robustness_summary", "verdicts"]

DEFAULT_INPUTS: dict[str, Any] = {
    "pitch.k": [0.8, 0.95],
    "cycle.mu_factor": [0.55, 0.75],
    "pitch.phi_min_deg": [7.0, 13.0],
    "pitch.phi_max_deg": [22.0, 28.0],
    "pitch.rest_stop": ["min", "max"],
}
"""The screened inputs: k and the stops around the paper's values, Eq 25's factor, and the
static wing's rest stop (an assumption)."""

PAPER_GAINS = {30.0: 1.743, 40.0: 2.148}
"""The paper's efficiency gains over ratio 0 (Fig 21, claim C7)."""

CLAIM_OUTPUTS: dict[str, list[tuple[str, float]]] = {
    "C1": [("ratio_cz", 10.0), ("ratio_cz", 20.0), ("ratio_cz", 30.0)],
    "C6": [("ratio_eff", 30.0), ("ratio_eff", 35.0), ("ratio_eff", 40.0)],
    "C7": [("gain", 30.0), ("gain", 40.0)],
}
"""The outputs each claim is judged by."""

FloatArray = NDArray[np.float64]


def _name(out: tuple[str, float]) -> str:
    return f"{out[0]}@{out[1]:g}"


def verdicts(values: Mapping[str, float]) -> dict[str, bool]:
    """Whether C1, C6 and C7 hold for one sample's outputs (NaN: does not hold)."""

    def all_in(claim: str, lo: float, hi: float) -> bool:
        vs = [values[_name(o)] for o in CLAIM_OUTPUTS[claim]]
        return all(math.isfinite(v) and lo <= v <= hi for v in vs)

    g = [values[_name(o)] for o in CLAIM_OUTPUTS["C7"]]
    c7 = all(
        math.isfinite(v) and abs(v / PAPER_GAINS[o[1]] - 1.0) <= 0.1
        for v, o in zip(g, CLAIM_OUTPUTS["C7"], strict=True)
    )
    return {"C1": all_in("C1", 0.695, 0.805), "C6": all_in("C6", 0.5 - 1e-9, 0.7 + 1e-9), "C7": c7}


def _steps(x: FloatArray, d: int) -> list[tuple[int, int, int]]:
    """(input index, row before, row after) of every one-at-a-time step of the trajectories."""
    out = []
    for t in range(x.shape[0] // (d + 1)):
        for k in range(d):
            a, b = t * (d + 1) + k, t * (d + 1) + k + 1
            moved = np.flatnonzero(x[a] != x[b])
            if moved.size == 1:
                out.append((int(moved[0]), a, b))
    return out


def _drivers(
    claim: str,
    names: Sequence[str],
    outs: list[str],
    x: FloatArray,
    y: FloatArray,
    holds: NDArray[np.bool_],
    indices: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """Inputs ranked by how often their step flips the verdict, then by their elementary
    effect on the claim's outputs (mu*, relative to the output's spread)."""
    steps = _steps(x, len(names))
    cols = [outs.index(_name(o)) for o in CLAIM_OUTPUTS[claim]]
    rows: list[dict[str, Any]] = []
    for i, n in enumerate(names):
        mine = [(a, b) for k, a, b in steps if k == i]
        flips = sum(bool(holds[a] != holds[b]) for a, b in mine)
        effect = 0.0
        for j in cols:
            spread = (
                float(np.nanmax(y[:, j]) - np.nanmin(y[:, j]))
                if np.any(np.isfinite(y[:, j]))
                else 0.0
            )
            ms = indices[outs[j]][n]["mu_star"]
            if ms is not None and spread > 0:
                effect += ms / spread
        rows.append(
            {"input": n, "flips": flips, "steps": len(mine), "relative_effect": effect / len(cols)}
        )
    rows.sort(key=lambda r: (-int(r["flips"]), -float(r["relative_effect"]), str(r["input"])))
    return rows


def _optimized(
    cfg: Config, seed: int, runner: Runner, optimized: Config | None
) -> tuple[Config, dict[str, Any]]:
    """The prototype optimised at 35 g on a small budget (or the configuration given)."""
    if optimized is not None:
        return optimized, {"source": "given"}
    from importlib import resources

    from hfwr.analysis.design.evaluate import parse_objectives
    from hfwr.analysis.design.optimize import Problem, config_of, design_of, optimize
    from hfwr.analysis.design.space import space_from_bounds
    from hfwr.config.design import load_design_file

    with resources.as_file(resources.files("hfwr").joinpath("data/optimize.toml")) as p:
        section = load_design_file(p).optimize or OptimizeSection()
    small = OptimizeSection(
        variables=section.variables, seed=seed, population=8, generations=2, polish_evaluations=12
    )
    space = space_from_bounds(cfg, small.variables)
    problem = Problem(cfg, space, tuple(parse_objectives(["efficiency@35"])), small)
    res = optimize(problem, runner=runner)
    row = res.best[0]
    return config_of(problem, row), {
        "source": "hfwr optimize --lift 35, population 8, "
        "2 generations, polish 12 (a small budget)",
        "design": design_of(problem, row),
        "evaluations": res.evaluations,
    }


def _prototype_table(cfg: Config, best: Config, ratios: Sequence[float]) -> list[dict[str, Any]]:
    from hfwr.analysis.constant_lift import efficiency

    lifts = [30.0, 35.0, 40.0]
    base = efficiency(cfg, lifts, ratios).targets
    opt = efficiency(best, lifts, ratios).targets
    rows = []
    for b, o in zip(base, opt, strict=True):
        eb, eo = b["efficiency_opt_g_per_w"], o["efficiency_opt_g_per_w"]
        rows.append(
            {
                "lift_g": b["lift_g"],
                "paper_prototype": {"ratio": b["ratio_opt"], "efficiency_g_per_w": eb},
                "optimized": {"ratio": o["ratio_opt"], "efficiency_g_per_w": eo},
                "gain": eo / eb if eb and eo else None,
            }
        )
    return rows


def robustness_summary(
    cfg: Config,
    *,
    seed: int = 1,
    inputs: Mapping[str, Any] | None = None,
    trajectories: int = 1,
    workers: int = 1,
    optimized: Config | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """The robustness of C1, C6 and C7 and the optimised prototype (module docstring).

    Returns ``{"claims": {id: {"outputs", "holds_at_base", "holds_share", "drivers"}},
    "prototype": {"optimized", "targets": [{lift_g, paper_prototype, optimized, gain}]},
    "inputs", "samples", "method", "seed", "seconds"}``; ``drivers`` lists every input, the
    one that moves the verdict most first (``flips``: steps of it that flipped the verdict,
    ``relative_effect``: its mean mu* over the claim's outputs, each relative to that output's
    spread over the sample).
    """
    t0 = time.perf_counter()
    specs = dict(inputs or DEFAULT_INPUTS)
    problem = input_problem(cfg, specs)
    outputs = [o for claim in CLAIM_OUTPUTS.values() for o in claim]
    names = [_name(o) for o in outputs]
    ratios = list(np.round(np.linspace(0.0, 1.0, 11), 10))
    settings = SensitivitySection(
        method="morris", trajectories=max(trajectories, 1), levels=4, seed=seed, resamples=10
    )
    with Runner(workers) as runner:
        f = model_function(cfg, problem, outputs, ratios, runner, progress, batch=4)
        res = run_sensitivity(problem, f, settings, names)
        best_cfg, source = _optimized(cfg, seed, runner, optimized)
    holds = {
        c: np.array([verdicts(dict(zip(names, row, strict=True)))[c] for row in res.y])
        for c in CLAIM_OUTPUTS
    }
    from hfwr.analysis.design.sensitivity import sample_task

    at_base = dict(zip(names, sample_task(cfg.model_dump_json(), (), outputs, ratios), strict=True))
    claims = {
        c: {
            "outputs": {n: at_base[n] for n in (_name(o) for o in CLAIM_OUTPUTS[c])},
            "holds_at_base": verdicts(at_base)[c],
            "holds_share": float(np.mean(holds[c])),
            "drivers": _drivers(c, problem.names, names, res.x, res.y, holds[c], res.indices),
        }
        for c in CLAIM_OUTPUTS
    }
    return {
        "claims": claims,
        "prototype": {"optimized": source, "targets": _prototype_table(cfg, best_cfg, ratios)},
        "inputs": {
            k: v if isinstance(v, list) else v.model_dump(exclude_none=True)
            for k, v in specs.items()
        },
        "samples": int(res.x.shape[0]),
        "method": f"morris, {settings.trajectories} trajectory(ies), {settings.levels} levels",
        "seed": seed,
        "seconds": time.perf_counter() - t0,
    }
