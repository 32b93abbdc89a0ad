"""Files of a design study: ``best.toml`` (a complete configuration), the front, the history,
the result document, and the figures of ``hfwr optimize`` and ``hfwr sensitivity``.

Figures are built on :class:`matplotlib.figure.Figure` (no pyplot) and saved atomically
through :func:`hfwr.output.io.save_figure`; tables go through the atomic writers of
:mod:`hfwr.output.io`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr.output.io import save_figure, write_csv, write_json

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from hfwr.analysis.design.optimize import OptimizeResult

__all__ = [
    "member_summary",
    "optimize_document",
    "optimize_figure",
    "sensitivity_figure",
    "write_optimize_files",
]


def member_summary(result: OptimizeResult, row: dict[str, Any]) -> dict[str, Any]:
    """The JSON record of one optimised candidate (the issue's keys first)."""
    from hfwr.analysis.design.optimize import design_of

    p = result.problem
    return {
        "objective": ", ".join(o.name for o in p.objectives),
        "lift_g": row["lift_g"],
        "power_w": row["power_w"],
        "ratio": row["ratio"],
        "efficiency_g_per_w": row["efficiency_g_per_w"],
        "design": design_of(p, row),
        "config_path": None,
        "objectives": {o.name: row[o.name] for o in p.objectives},
        "power_electrical_w": row["power_electrical_w"],
        "feasible": bool(row["feasible"]),
        "reason": row["reason"],
        "evaluation": int(row["evaluation"]),
    }


def _config_text(result: OptimizeResult, row: dict[str, Any], what: str) -> str:
    from hfwr.analysis.design.optimize import config_of
    from hfwr.calibrate.export import config_toml

    p = result.problem
    objs = ", ".join(f"{o.name} = {row[o.name]:.6g} {o.unit}" for o in p.objectives)
    header = [
        f"hfwr optimize: {what}: {objs}",
        f"at ratio = {row['ratio']!r}, total power = {row['power_w']!r} W "
        f"(hfwr point --config THIS --power P --ratio R).",
        f"seed {p.settings.seed}, {result.evaluations} evaluations; variables: "
        + ", ".join(p.space.names),
    ]
    return config_toml(config_of(p, row), header)


def write_optimize_files(result: OptimizeResult, out_dir: Path, doc: dict[str, Any]) -> list[Path]:
    """best.toml (one objective) or front_NNN.toml and front.csv / front.nc (several), the
    result document ``optimize.json`` and the figure ``optimize.png``. Fills each member's
    ``config_path`` in ``doc``."""
    from hfwr.output.io import atomic_write_text, write_netcdf

    written: list[Path] = []
    members = doc["front"] if "front" in doc else [doc]
    for i, (row, member) in enumerate(zip(result.best, members, strict=True)):
        name = "best.toml" if "front" not in doc else f"front_{i:03d}.toml"
        what = "the best design" if "front" not in doc else f"front member {i}"
        path = atomic_write_text(out_dir / name, _config_text(result, row, what))
        member["config_path"] = str(path)
        written.append(path)
    if "front" in doc:
        header = result.history.header()
        written.append(
            write_csv(
                out_dir / "front.csv", header, ([r.get(c) for c in header] for r in result.best)
            )
        )
        ds = result.history.dataset({"title": "hfwr optimize: Pareto front"})
        ds = ds.isel(evaluation=[int(r["evaluation"]) for r in result.best])
        written.append(write_netcdf(ds, out_dir / "front.nc"))
    written.append(write_json(out_dir / "optimize.json", doc))
    written.append(save_figure(optimize_figure(result), out_dir / "optimize.png"))
    return written


def optimize_document(result: OptimizeResult, reference: dict[str, Any] | None) -> dict[str, Any]:
    """The ``--json`` document: one member's keys (one objective) or ``{"front": [...]}``."""
    p = result.problem
    common = {
        "evaluations": result.evaluations,
        "evaluations_computed": result.computed,
        "evaluations_per_s": result.rate,
        "converged": result.converged,
        "message": result.message,
        "seed": p.settings.seed,
        "variables": p.space.names,
    }
    if p.multi:
        return {
            "front": [member_summary(result, r) for r in result.best],
            "objectives": [o.name for o in p.objectives],
            **common,
        }
    doc = member_summary(result, result.best[0])
    doc.update(common)
    doc["reference"] = reference
    return doc


def optimize_figure(result: OptimizeResult) -> Figure:
    """One objective: every evaluation's value and the best so far against the evaluation
    (infeasible ones marked). Several: the history and the front over the first two
    objectives."""
    from matplotlib.figure import Figure

    p = result.problem
    rows = result.history.rows
    fig = Figure(figsize=(7.5, 4.8), layout="constrained")
    ax = fig.subplots()
    o0 = p.objectives[0]
    feas = np.array([bool(r["feasible"]) for r in rows])
    if not p.multi:
        n = np.array([r["evaluation"] for r in rows])
        v = np.array([r[o0.name] if r["feasible"] else np.nan for r in rows], float)
        ax.plot(n[feas], v[feas], ".", color="C0", alpha=0.5, label="feasible candidate")
        sign = o0.sense
        best = np.fmax.accumulate(sign * np.nan_to_num(v, nan=-np.inf)) * sign
        ax.plot(n, np.where(np.isfinite(best), best, np.nan), color="C1", label="best so far")
        ax.plot([], [], "x", color="C3", label=f"infeasible ({int((~feas).sum())}, penalised)")
        ymin = np.nanmin(v) if np.any(feas) else 0.0
        ax.plot(n[~feas], np.full(int((~feas).sum()), ymin), "x", color="C3", alpha=0.5)
        ax.set_xlabel("evaluation")
        ax.set_ylabel(f"{o0.name} [{o0.unit}]")
        ax.set_title(f"hfwr optimize: {o0.name}, best {result.best[0][o0.name]:.4g} {o0.unit}")
    else:
        o1 = p.objectives[1]
        x = np.array([r[o0.name] for r in rows], float)
        y = np.array([r[o1.name] for r in rows], float)
        ax.plot(x[feas], y[feas], ".", color="C0", alpha=0.3, label="feasible candidate")
        fx = [r[o0.name] for r in result.best]
        fy = [r[o1.name] for r in result.best]
        order = np.argsort(fx)
        ax.plot(np.array(fx)[order], np.array(fy)[order], "o-", color="C1", label="Pareto front")
        ax.set_xlabel(f"{o0.name} [{o0.unit}]")
        ax.set_ylabel(f"{o1.name} [{o1.unit}]")
        ax.set_title(f"hfwr optimize: Pareto front ({len(result.best)} members)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return fig


def sensitivity_figure(
    indices: Mapping[str, Mapping[str, Any]], method: str, inputs: Sequence[str]
) -> Figure:
    """Bars per output: S1 and ST with their confidence intervals (Sobol'), or mu* and sigma
    (Morris), one panel per output."""
    from matplotlib.figure import Figure

    outputs = list(indices)
    fig = Figure(
        figsize=(max(6.0, 1.2 * len(inputs) + 2), 2.8 * len(outputs) + 0.6), layout="constrained"
    )
    axes = np.atleast_1d(fig.subplots(len(outputs), 1, squeeze=False)[:, 0])
    keys = (
        (("S1", "S1_conf", "first order S1"), ("ST", "ST_conf", "total ST"))
        if method == "sobol"
        else (("mu_star", "mu_star_conf", "μ*"), ("sigma", None, "σ"))
    )
    pos = np.arange(len(inputs))
    for ax, out in zip(axes, outputs, strict=True):
        per = indices[out]
        for j, (key, conf, label) in enumerate(keys):
            vals = np.array([np.nan if per[i][key] is None else per[i][key] for i in inputs], float)
            err = None
            if conf is not None:
                err = np.array(
                    [np.nan if per[i][conf] is None else per[i][conf] for i in inputs], float
                )
            ax.bar(
                pos + (j - 0.5) * 0.38, vals, 0.38, yerr=err, capsize=3, label=label, color=f"C{j}"
            )
        ax.set_xticks(pos, inputs, rotation=20, ha="right", fontsize="small")
        ax.set_title(out, fontsize="medium")
        ax.grid(True, axis="y", alpha=0.3)
        ax.axhline(0.0, color="k", linewidth=0.6)
    axes[0].legend(loc="best", fontsize="small")
    fig.suptitle(f"hfwr sensitivity ({method})")
    return fig


def save(fig: Figure, path: Path) -> Path:
    """:func:`hfwr.output.io.save_figure`, re-exported for the commands."""
    return save_figure(fig, path)
