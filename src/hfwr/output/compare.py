"""`hfwr compare`: the same analyses under several configurations, side by side.

For each configuration: the sweep's optimum at the given powers and the constant-lift
efficiency at the given lift targets (with the warnings of :mod:`hfwr.output.caveats`). The
document is ``{"configs", "differences", "results"}``: the configurations as given, every
configuration field whose value differs (``{field: [value per configuration]}``), and one
``{"config", "name", "optimum", "efficiency", "efficiency_power"}`` record per configuration.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from hfwr.analysis.constant_lift import efficiency
from hfwr.analysis.optimal_ratio import sweep_with_optimum
from hfwr.config import Config
from hfwr.output.caveats import efficiency_warnings, sweep_warnings
from hfwr.output.plots import gapped
from hfwr.point import EFFICIENCY_POWER
from hfwr.readings import build_model

__all__ = ["Comparison", "compare", "compare_figure", "config_differences", "flatten"]

IGNORED = ("source_dir",)
"""Configuration fields that say where a file was, not what it models."""


def flatten(obj: Any, prefix: str = "") -> dict[str, Any]:
    """A nested mapping as ``{"section.field": value}`` (lists kept as values)."""
    if not isinstance(obj, Mapping):
        return {prefix: obj}
    out: dict[str, Any] = {}
    for k, v in obj.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def config_differences(cfgs: Sequence[Config]) -> dict[str, list[Any]]:
    """Every field (dotted name) whose value is not the same in all ``cfgs``, with the value
    in each."""
    flat = [flatten(c.model_dump(mode="json")) for c in cfgs]
    keys = list(dict.fromkeys(k for f in flat for k in f))
    out = {}
    for k in keys:
        if k in IGNORED:
            continue
        values = [f.get(k) for f in flat]
        if any(v != values[0] for v in values[1:]):
            out[k] = values
    return out


@dataclass
class Comparison:
    """The comparison document and the datasets behind it (for the figure)."""

    doc: dict[str, Any]
    sweeps: list[xr.Dataset]
    efficiencies: list[xr.Dataset]


def compare(
    cfgs: Sequence[Config],
    labels: Sequence[str],
    powers: Sequence[float],
    lifts: Sequence[float],
    ratios: Sequence[float],
    progress: Callable[[str], None] | None = None,
) -> Comparison:
    """Solve the sweep optimum and the constant-lift efficiency under each configuration."""
    say = progress or (lambda _m: None)
    results, sweeps, effs = [], [], []
    for cfg, label in zip(cfgs, labels, strict=True):
        say(f"solving {label}")
        model = build_model(cfg)
        ds, opt = sweep_with_optimum(cfg, powers, ratios)
        sweep_warnings(model, ds, opt)
        eff = efficiency(cfg, lifts, ratios, model=model)
        efficiency_warnings(model, eff.dataset, eff.targets)
        results.append(
            {
                "config": label,
                "name": cfg.name,
                "optimum": opt,
                "efficiency": eff.targets,
                "efficiency_power": EFFICIENCY_POWER,
            }
        )
        sweeps.append(ds)
        effs.append(eff.dataset)
    doc = {
        "configs": list(labels),
        "differences": config_differences(cfgs),
        "results": results,
    }
    return Comparison(doc, sweeps, effs)


def compare_figure(cmp: Comparison) -> Figure:
    """One figure: (a) ε against ϑ at each lift target, (b) lift against ϑ at each power; a
    colour per configuration, a line style per target or power."""
    styles = ["-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (3, 2))]
    fig = Figure(figsize=(11.0, 4.8), layout="constrained")
    a, b = fig.subplots(1, 2)
    labels = cmp.doc["configs"]
    for i, (ds, eff) in enumerate(zip(cmp.sweeps, cmp.efficiencies, strict=True)):
        color = f"C{i % 10}"
        for k, lift in enumerate(eff["lift"].values):
            d = eff.sel(lift=lift)
            gapped(
                a,
                d["ratio"],
                d["efficiency_g_per_w"],
                d["feasible"],
                color=color,
                ls=styles[k % len(styles)],
                at_bottom=True,
                slot=i,
            )
        for k, p in enumerate(ds["power"].values):
            d = ds.sel(power=p)
            gapped(
                b,
                d["ratio"],
                d["lift_g"],
                d["feasible"],
                d["converged"],
                color=color,
                ls=styles[k % len(styles)],
            )
    a.set_title("(a) ε = L̄/P at constant lift (P drawn)")
    a.set_ylabel("ε [g/W]")
    b.set_title("(b) mean lift at constant power")
    b.set_ylabel("mean lift L̄ [g]")
    for ax in (a, b):
        ax.set_xlabel("hybrid ratio ϑ [-]")
        ax.grid(True, alpha=0.3)
    handles = [Line2D([], [], color=f"C{i % 10}", lw=2, label=lab) for i, lab in enumerate(labels)]
    eff0, ds0 = cmp.efficiencies[0], cmp.sweeps[0]
    handles += [
        Line2D([], [], color="0.3", ls=styles[k % len(styles)], label=f"{x:g} g")
        for k, x in enumerate(eff0["lift"].values)
    ]
    handles += [
        Line2D([], [], color="0.6", ls=styles[k % len(styles)], label=f"{p:g} W")
        for k, p in enumerate(ds0["power"].values)
    ]
    handles.append(
        Line2D([], [], color="0.3", ls="none", marker="x", label="infeasible (not joined)")
    )
    fig.legend(handles=handles, loc="outside lower center", ncols=6, fontsize=8)
    fig.suptitle("Comparison: " + " · ".join(Path(x).name for x in labels), fontsize=10)
    return fig
