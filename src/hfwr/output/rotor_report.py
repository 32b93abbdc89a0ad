"""`hfwr report`: a design report for one rotor (the user's configuration), not the paper's.

For the powers and lift targets the user asks about it answers: lift and ε per ratio, the best
ratio at each power and each lift (with the warnings of :mod:`hfwr.output.caveats`), the
feasible envelope (which throttle or energy limit binds where), what sets Ω at the feasible
points (the closure), and the assumptions that drive the answer, each with how much the best
ratio and its ε move when that assumption is changed (the sensitivity runs).

:func:`design_report` computes the document (JSON-ready); :func:`write_design_report` writes
it with its figures and design_report.html (:mod:`hfwr.output.rotor_report_html`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr import __version__
from hfwr.analysis.constant_lift import efficiency
from hfwr.analysis.optimal_ratio import sweep_with_optimum
from hfwr.config import Config
from hfwr.output import io
from hfwr.output.assumptions import assumptions
from hfwr.output.caveats import efficiency_warnings, sweep_mu_rule, sweep_warnings
from hfwr.point import EFFICIENCY_POWER
from hfwr.readings import ROTATION_DRIVES, build_model, resolve_readings
from hfwr.status import MESSAGES, Status

__all__ = [
    "CLOSURES",
    "SENSITIVITIES",
    "DesignRun",
    "design_report",
    "envelope",
    "omega_closures",
    "sensitivity",
    "write_design_report",
]

CLOSURES = {
    "torque": "the rotation motor's torque (Eq 18) balances the rotor's aerodynamic torque",
    "power": "the shaft-power cap η·P_rot binds: Ω is as fast as the motor's power allows",
    "dc": "the DC motor's torque-speed line meets the rotor's torque",
    "overrun": "flapping drives the rotor faster than its motor: the drive freewheels",
    "passive": "the rotation motor is off: flapping alone turns the rotor",
    "stalled": "the rotor does not turn (no torque balance above Ω = 0)",
    "prescribed": "Ω was given",
}
"""What each closure (what set Ω) means."""

def _other_rest_stop(c: Config) -> list[tuple[str, dict[str, Any]]]:
    other = {"min": "max", "max": "min"}[c.pitch.rest_stop]
    return [(f"pitch.rest_stop = {other}", {"pitch.rest_stop": other})]


def _other_motor_models(c: Config) -> list[tuple[str, dict[str, Any]]]:
    """Every other registered rotation drive (compared by strategy class, not by name)."""
    current = type(resolve_readings(c).rotation_drive)
    return [
        (f"readings.motor_model = {name}", {"readings.motor_model": name})
        for name in ROTATION_DRIVES.names
        if ROTATION_DRIVES.get(name) is not current
    ]


def _other_polar(c: Config) -> list[tuple[str, dict[str, Any]]]:
    other = "dickinson" if c.aero.polar == "sinusoidal" else "sinusoidal"
    return [(f"aero.polar = {other}", {"aero.polar": other})]


SENSITIVITIES: dict[str, Callable[[Config], list[tuple[str, dict[str, Any]]]]] = {
    "rest stop": _other_rest_stop,
    "motor model": _other_motor_models,
    "polar": _other_polar,
}
"""The assumptions whose change the report measures: name -> the alternatives to the
configured one, each (what changes, the configuration updates)."""


@dataclass
class DesignRun:
    """What a design report computed, and the files it wrote."""

    doc: dict[str, Any]
    sweep: xr.Dataset
    efficiency: xr.Dataset
    files: list[Path] = field(default_factory=list)
    seconds: float = 0.0


def _points(ds: xr.Dataset, power: float) -> list[dict[str, Any]]:
    d = ds.sel(power=power)
    keys = ("lift_g", "efficiency_g_per_w", "power_electrical_w", "cz_mean", "frequency_hz")
    return [
        {
            "ratio": float(r),
            **{k: float(d[k].values[j]) for k in keys},
            "omega_rad_s": float(d["omega_rad_s"].values[j]),
            "closure": str(d["closure"].values[j]),
            "feasible": bool(d["feasible"].values[j]),
            "reason": str(d["reason"].values[j]),
        }
        for j, r in enumerate(d["ratio"].values)
    ]


def _runs(ratios: np.ndarray, on: np.ndarray) -> str:
    """The ratios where ``on`` holds, consecutive grid points as ranges: '0–0.3, 0.9'."""
    parts, j = [], 0
    while j < ratios.size:
        if not on[j]:
            j += 1
            continue
        k = j
        while k + 1 < ratios.size and on[k + 1]:
            k += 1
        parts.append(f"{ratios[j]:g}" if k == j else f"{ratios[j]:g}–{ratios[k]:g}")
        j = k + 1
    return ", ".join(parts)


def _where(ds: xr.Dataset, mask: np.ndarray) -> str:
    """The (power, ratio) points of ``mask`` in a few words: '30 W: ϑ 0–0.1, 1; 25 W: ϑ 0'."""
    ratios = ds["ratio"].values
    parts = [
        f"{p:g} W: ϑ {_runs(ratios, mask[i])}"
        for i, p in enumerate(ds["power"].values)
        if np.any(mask[i])
    ]
    return "; ".join(parts)


def envelope(ds: xr.Dataset) -> dict[str, Any]:
    """Which limit makes each infeasible sweep point infeasible, and where."""
    status = ds["status"].values
    limits = []
    for code in sorted({int(s) for s in status.ravel()} - {int(Status.OK)}):
        mask = status == code
        name = Status(code).name
        limits.append(
            {
                "status": name,
                "limit": MESSAGES[Status(code)].split("{")[0].strip(" :(") or name,
                "count": int(mask.sum()),
                "where": _where(ds, mask),
                "example": str(ds["reason"].values[mask][0]),
            }
        )
    return {"feasible_share": float(np.mean(status == Status.OK)), "limits": limits}


def omega_closures(ds: xr.Dataset) -> list[dict[str, Any]]:
    """What set Ω at the feasible sweep points: one record per closure, with where."""
    feasible = ds["feasible"].values.astype(bool)
    closure = ds["closure"].values.astype(str)
    out = []
    for c in sorted(set(closure[feasible].ravel())):
        mask = feasible & (closure == c)
        out.append(
            {
                "closure": c,
                "meaning": CLOSURES.get(c, c),
                "count": int(mask.sum()),
                "where": _where(ds, mask),
            }
        )
    return out


def _best(targets: Sequence[dict[str, Any]]) -> dict[str, Any]:
    return {
        f"{t['lift_g']:g}": {
            "ratio_opt": t["ratio_opt"],
            "efficiency_opt_g_per_w": t["efficiency_opt_g_per_w"],
            "efficiency_ratio_vs_rotor": t["efficiency_ratio_vs_rotor"],
        }
        for t in targets
    }


def sensitivity(
    cfg: Config, lifts: Sequence[float], ratios: Sequence[float], base: Sequence[dict[str, Any]]
) -> list[dict[str, Any]]:
    """The best ratio and its ε at each lift target when one assumption changes
    (:data:`SENSITIVITIES`), next to the configuration's own."""
    out = [{"assumption": "as configured", "change": "", "at_lift": _best(base)}]
    for name, alternatives in SENSITIVITIES.items():
        for change, updates in alternatives(cfg):
            sol = efficiency(cfg.with_updates(updates), lifts, ratios)
            out.append({"assumption": name, "change": change, "at_lift": _best(sol.targets)})
    return out


def design_report(
    cfg: Config,
    powers: Sequence[float],
    lifts: Sequence[float],
    ratios: Sequence[float],
    with_sensitivity: bool = True,
    progress: Callable[[str], None] | None = None,
) -> DesignRun:
    """Compute the design report of ``cfg`` at ``powers`` [W] and ``lifts`` [g] over
    ``ratios``; see the module docstring."""
    t0 = time.perf_counter()
    say = progress or (lambda _m: None)
    model = build_model(cfg)
    say(f"sweeping {len(powers)} powers × {len(ratios)} ratios")
    ds, optimum = sweep_with_optimum(cfg, powers, ratios)
    sweep_warnings(model, ds, optimum)
    say(f"constant-lift efficiency at {len(lifts)} lift targets")
    eff = efficiency(cfg, lifts, ratios, model=model)
    efficiency_warnings(model, eff.dataset, eff.targets)
    sens: list[dict[str, Any]] = []
    if with_sensitivity:
        say("sensitivity: the best ratio under changed assumptions")
        sens = sensitivity(cfg, lifts, ratios, eff.targets)
    doc: dict[str, Any] = {
        "config": cfg.name,
        "config_file": None,
        "version": __version__,
        "efficiency_power": EFFICIENCY_POWER,
        "mu_rule": sweep_mu_rule(cfg),
        "efficiency_mu_rule": model.mu_coupling.efficiency_rule,
        "powers": [float(p) for p in powers],
        "lifts": [float(x) for x in lifts],
        "ratios": [float(r) for r in ratios],
        "at_power": [{**o, "points": _points(ds, o["power_w"])} for o in optimum],
        "at_lift": eff.targets,
        "envelope": envelope(ds),
        "omega": omega_closures(ds),
        "assumptions": assumptions(cfg),
        "sensitivity": sens,
        "configuration": cfg.model_dump(mode="json"),
    }
    return DesignRun(doc, ds, eff.dataset, seconds=time.perf_counter() - t0)


def write_design_report(run: DesignRun, out_dir: str | Path) -> list[Path]:
    """Write design.json, the data (netCDF, CSV), the figures and design_report.html."""
    from hfwr.output.plots import efficiency_figure, sweep_figure
    from hfwr.output.rotor_report_html import envelope_figure, render_design_html

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    files += io.write_dataset(run.sweep, out, "design_sweep")
    files += io.write_dataset(run.efficiency, out, "design_efficiency")
    figs = {
        "design_sweep": sweep_figure(run.sweep, run.doc["at_power"]),
        "design_efficiency": efficiency_figure(run.efficiency, run.doc["at_lift"]),
        "design_envelope": envelope_figure(run.sweep),
    }
    for stem, fig in figs.items():
        files.append(io.save_figure(fig, out / f"{stem}.png"))
    run.doc["files"] = [p.name for p in [*files, out / "design.json", out / "design_report.html"]]
    files.append(io.write_json(out / "design.json", run.doc))
    files.append(io.atomic_write_text(out / "design_report.html", render_design_html(run, out)))
    run.files = files
    return files
