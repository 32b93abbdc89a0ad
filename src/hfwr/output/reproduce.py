"""`hfwr reproduce`: the paper's analysis in one pass, its claims checked under each reading.

Solves every reading of :data:`hfwr.output.runs.READINGS` (and the robustness screen, in the
same two processes), then writes the data (netCDF and CSV per reading), the figures (14,
16-19, 21, lift vs ϑ and vs power, the gain decomposition; under the simulated reading μ vs
ϑ next to Eq 25's and the simulated Fig 14), claims.json (:mod:`hfwr.output.claims`) and
report.html (:mod:`hfwr.output.report_html`).
"""

from __future__ import annotations

import json
import multiprocessing
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr.analysis.design.robustness import robustness_summary
from hfwr.config import Config
from hfwr.output import figures, io, simulated_figures
from hfwr.output.claims import claims_document
from hfwr.output.report_html import render_html
from hfwr.output.runs import (
    FIG_POWER,
    READINGS,
    ReadingResult,
    default_workers,
    nearest,
    run_jobs,
)
from hfwr.readings import wing_motion

__all__ = [
    "DOC_FIGURES",
    "FIG14",
    "FIG18_RATIOS",
    "ReproduceOutput",
    "docs_figure_data",
    "reproduce",
]

FIG14 = {"frequency_hz": 4.0, "mu": 0.3, "k": 0.9}
"""The operating point of Fig 14 (wing kinematics)."""

FIG18_RATIOS = (0.3, 0.5, 0.6, 0.7, 0.8, 0.9)
"""The hybrid ratios whose inflow angles Fig 18a shows."""

DOC_FIGURES = ("fig21_efficiency", "fig16_cz_vs_ratio", "lift_vs_power")
"""The figures ``make figures`` copies from a reproduction into docs/figures (the README
embeds them); docs/figures/figures.json holds :func:`docs_figure_data` of the same run."""


def docs_figure_data(out: str | Path) -> dict[str, Any]:
    """The numbers the docs figures draw, read back from a reproduction's data files, to 4
    significant figures: ε per lift and ratio (Fig 21), C_Z and lift per power and ratio
    (Fig 16, lift vs power), per reading. A test compares it with a fresh run."""
    out = Path(out)

    def r4(a: Any) -> list[float | None]:
        return [None if not np.isfinite(x) else float(f"{x:.4g}") for x in np.ravel(a)]

    doc: dict[str, Any] = {"fig21_efficiency": {}, "fig16_cz_vs_ratio": {}, "lift_vs_power": {}}
    for name in READINGS:
        sweep = out / f"sweep_{name}.nc"
        if sweep.exists():
            ds = io.read_dataset(sweep)
            doc["fig16_cz_vs_ratio"][name] = r4(ds["cz_mean"].values)
            doc["lift_vs_power"][name] = r4(ds["lift_g"].values)
        eff = out / f"efficiency_{name}.nc"
        if eff.exists():
            ds = io.read_dataset(eff)
            ok = ds["feasible"].values.astype(bool)
            eps = np.where(ok, ds["efficiency_g_per_w"].values, np.nan)
            doc["fig21_efficiency"][name] = r4(eps)
    return doc


@dataclass
class ReproduceOutput:
    """Paths written and the claims document."""

    out_dir: Path
    files: list[Path]
    claims: dict[str, Any]
    seconds: float


_PANELS = {
    "fig16_cz_vs_ratio": 9,
    "lift_vs_ratio": 9,
    "lift_vs_power": 9,
    "fig21_efficiency": 6,
    "fig17_15W": 4,
    "gain_decomposition": 4,
}
"""Roughly how much each figure costs to draw (its panels): the drawing order."""


def _draw(make: Callable[..., Any], args: tuple[Any, ...], path: Path) -> Path:
    """Build one figure from its data and save it (a job of the drawing pool)."""
    return io.save_figure(make(*args), path)


class _Files:
    """The files of one run, in the order they are listed; the figures and the data files are
    written together at the end (:meth:`write`), in two processes where two cores are free."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.paths: list[Path] = []
        self.jobs: list[tuple[float, Callable[..., Any], tuple[Any, ...]]] = []

    def figure(self, make: Callable[..., Any], stem: str, *args: Any) -> None:
        """``make(*args)`` drawn to ``stem``.png by :meth:`write`."""
        p = self.out / f"{stem}.png"
        self.jobs.append((_PANELS.get(stem, 1), _draw, (make, args, p)))
        self.paths.append(p)

    def dataset(self, ds: xr.Dataset, stem: str) -> None:
        """``ds`` as ``stem``.nc and ``stem``.csv, written by :meth:`write`."""
        self.jobs.append((0.5, io.write_dataset, (ds, self.out, stem)))
        self.paths += [self.out / f"{stem}.nc", self.out / f"{stem}.csv"]

    def json(self, name: str, obj: Any) -> None:
        p = self.out / name
        io.write_json(p, obj)
        self.paths.append(p)

    def write(self, workers: int) -> None:
        """Write every figure and data file asked for, each its own job, the costliest (most
        panels) first, in ``workers`` processes (forked: the data is not copied twice)."""
        jobs, self.jobs = sorted(self.jobs, key=lambda j: -j[0]), []
        if workers <= 1 or len(jobs) <= 1 or multiprocessing.get_start_method() != "fork":
            for _, fn, args in jobs:
                fn(*args)
            return
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for f in [pool.submit(fn, *args) for _, fn, args in jobs]:
                f.result()


def _fig14(cfg: Config, files: _Files) -> None:
    """Fig 14: β, φ, β̇ over one period at :data:`FIG14`, with its data."""
    f14, mu14, k14 = FIG14["frequency_hz"], FIG14["mu"], FIG14["k"]
    t = np.linspace(0.0, 1.0 / f14, 401)
    mot = wing_motion(cfg, f14, mu14, (t * f14) % 1.0, k=k14)
    kin = xr.Dataset(
        {
            "beta_deg": ("t", np.degrees(mot.beta), {"units": "deg"}),
            "phi_deg": ("t", np.degrees(mot.phi), {"units": "deg"}),
            "beta_dot_deg_s": ("t", np.degrees(mot.beta_dot), {"units": "deg/s"}),
        },
        coords={"t": ("t", t, {"units": "s"})},
        attrs={
            "frequency_hz": f14,
            "mu": mu14,
            "k": k14,
            "readings_json": cfg.readings.model_dump_json(),
        },
    )
    files.dataset(kin, "fig14_kinematics")
    files.figure(
        figures.fig14_kinematics,
        "fig14_kinematics",
        t,
        kin["beta_deg"].values,
        kin["phi_deg"].values,
        kin["beta_dot_deg_s"].values,
        mu14,
        f14,
        k14,
    )


def _fig18(base: ReadingResult, files: _Files) -> None:
    """Fig 18: inflow angle against pitch at :data:`FIG18_RATIOS` (one-pass), with its data."""
    f18 = base.fig18
    idx = [nearest(f18["ratios"], r) for r in FIG18_RATIOS]
    files.figure(
        figures.fig18_inflow,
        "fig18_inflow_angle",
        {float(f18["ratios"][i]): f18["phase"][i] for i in idx},
        {float(f18["ratios"][i]): f18["beta_star_deg"][i] for i in idx},
        {float(f18["ratios"][i]): f18["phi_deg"][i] for i in idx},
        {float(f18["ratios"][i]): float(f18["mu"][i]) for i in idx},
        list(f18["ratios"]),
        list(f18["alpha_integral_deg"]),
        FIG_POWER,
        {float(f18["ratios"][i]): float(f18["mu_weight"][i]) for i in idx},
    )
    f18ds = xr.Dataset(
        {
            "beta_star_deg": (("ratio", "sample"), f18["beta_star_deg"], {"units": "deg"}),
            "phi_deg": (("ratio", "sample"), f18["phi_deg"], {"units": "deg"}),
            "phase": (("ratio", "sample"), f18["phase"], {"units": "1"}),
            "alpha_up_integral_deg": ("ratio", f18["alpha_integral_deg"], {"units": "deg"}),
        },
        coords={"ratio": f18["ratios"]},
        attrs={"power_w": FIG_POWER, "reading": "one-pass"},
    )
    files.dataset(f18ds, "fig18_inflow_angle")


def _simulated_figures(results: dict[str, ReadingResult], files: _Files) -> None:
    """μ against ϑ at :data:`FIG_POWER` (Eq 25 of one-pass next to the emergent μ) and the
    simulated Fig 14, with their data, from a reading whose wing dynamics are simulated."""
    sim = next((r for r in results.values() if r.fig14_simulated is not None), None)
    base = results.get("one-pass")
    if sim is None:
        return
    if base is not None and base.fig14_simulated is None:
        data = simulated_figures.mu_ratio_data(base.sweep, sim.sweep, FIG_POWER)
        files.figure(simulated_figures.mu_ratio_figure, "mu_vs_ratio_simulated", data)
        mu = xr.Dataset(
            {
                k: ("ratio", np.array([np.nan if v is None else v for v in data[k]], float),
                    {"units": "1"})
                for k in ("mu_eq25", "mu_simulated", "k_effective")
            }
            | {"feasible_simulated": ("ratio", np.asarray(data["feasible_simulated"], bool))},
            coords={"ratio": ("ratio", data["ratio"], {"units": "1"})},
            attrs={"power_w": FIG_POWER, "prescribed": base.name, "simulated": sim.name},
        )
        files.dataset(mu, "mu_vs_ratio_simulated")
    f14 = sim.fig14_simulated
    assert f14 is not None
    files.figure(simulated_figures.fig14_simulated, "fig14_simulated", f14)
    hist = f14["history"]
    units = {"t_s": "s", "beta_deg": "deg", "beta_dot_deg_s": "deg/s", "phi_deg": "deg",
             "crank_rate_rad_s": "rad/s", "omega_rad_s": "rad/s", "lift_n": "N",
             "hinge_moment_nm": "N m", "current_flap_a": "A", "current_rot_a": "A"}
    ds = xr.Dataset(
        {k: ("t", np.asarray(v, float), {"units": units.get(k, "")})
         for k, v in hist.items() if k != "t_s"},
        coords={"t": ("t", np.asarray(hist["t_s"], float), {"units": "s"})},
        attrs={"power_w": f14["power_w"], "ratio": f14["ratio"], "reading": sim.name,
               "point_json": json.dumps(f14["point"])},
    )
    files.dataset(ds, "fig14_simulated")


def _figures(cfg: Config, results: dict[str, ReadingResult], files: _Files) -> None:
    """Every figure, in the order of the files list."""
    _fig14(cfg, files)
    sweeps = {n: r.sweep for n, r in results.items()}
    files.figure(figures.fig16_cz, "fig16_cz_vs_ratio", sweeps)
    files.figure(figures.fig17_15w, "fig17_15W", sweeps, FIG_POWER)
    base = results["one-pass"]
    if base.fig18:  # a prescribed one-pass reading (not under --dynamics simulated)
        _fig18(base, files)
    files.figure(figures.fig19_coefficients, "fig19_coefficients", base.sweep, FIG_POWER)
    effs = {n: r.efficiency for n, r in results.items() if r.converged and r.efficiency is not None}
    files.figure(figures.fig21_efficiency, "fig21_efficiency", effs)
    files.figure(figures.lift_vs_ratio, "lift_vs_ratio", sweeps)
    files.figure(figures.lift_vs_power, "lift_vs_power", sweeps)
    decs = {n: r.decomposition for n, r in results.items() if r.decomposition}
    files.figure(figures.gain_decomposition, "gain_decomposition", decs)
    files.json("gain_decomposition.json", decs)
    _simulated_figures(results, files)


def reproduce(
    cfg: Config,
    out_dir: str | Path = "reproduce-out",
    progress: Callable[[str], None] | None = None,
) -> ReproduceOutput:
    """Run the paper's analysis under every reading and write figures, data, claims, report."""
    t0 = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda _m: None)
    screen = partial(robustness_summary, cfg, seed=1, workers=1)
    results, side = run_jobs(cfg, READINGS, say, side={"robustness": screen})
    files = _Files(out)
    say("writing data and figures")
    for name, res in results.items():
        files.dataset(res.sweep, f"sweep_{name}")
        if res.efficiency is not None:
            files.dataset(res.efficiency, f"efficiency_{name}")
    _figures(cfg, results, files)
    files.write(default_workers())
    doc = claims_document(results, cfg)
    doc["timing_s"] = {n: round(r.seconds, 2) for n, r in results.items()}
    # and Eq 26 (with the gain decomposition) on its own: "NAME:efficiency" [s]
    doc["timing_s"] |= {
        f"{n}:efficiency": round(r.efficiency_seconds, 2)
        for n, r in results.items()
        if r.efficiency_seconds > 0
    }
    files.json("claims.json", doc)
    robustness = side["robustness"]  # screened beside the readings
    files.json("robustness.json", robustness)
    p = out / "report.html"
    io.atomic_write_text(p, render_html(doc, results, out, cfg, robustness))
    files.paths.append(p)
    return ReproduceOutput(out, files.paths, doc, time.perf_counter() - t0)
