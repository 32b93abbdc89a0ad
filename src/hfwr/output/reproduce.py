"""`hfwr reproduce`: the paper's analysis in one pass, its claims checked under each reading.

Solves every reading of :data:`hfwr.output.runs.READINGS`, then writes the data (netCDF and
CSV per reading), the figures (14, 16-19, 21, lift vs ϑ and vs power, the gain
decomposition), claims.json
(:mod:`hfwr.output.claims`) and report.html (:mod:`hfwr.output.report_html`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr.analysis.design.robustness import robustness_summary
from hfwr.config import Config
from hfwr.output import figures, io
from hfwr.output.claims import claims_document
from hfwr.output.report_html import render_html
from hfwr.output.runs import FIG_POWER, READINGS, ReadingResult, nearest, run_readings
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


class _Files:
    """The files of one run, in the order they are written."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.paths: list[Path] = []

    def figure(self, fig: Any, stem: str) -> None:
        p = self.out / f"{stem}.png"
        io.save_figure(fig, p)
        self.paths.append(p)

    def dataset(self, ds: xr.Dataset, stem: str) -> None:
        self.paths += io.write_dataset(ds, self.out, stem)

    def json(self, name: str, obj: Any) -> None:
        p = self.out / name
        io.write_json(p, obj)
        self.paths.append(p)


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
    fig = figures.fig14_kinematics(
        t,
        kin["beta_deg"].values,
        kin["phi_deg"].values,
        kin["beta_dot_deg_s"].values,
        mu14,
        f14,
        k14,
    )
    files.figure(fig, "fig14_kinematics")


def _fig18(base: ReadingResult, files: _Files) -> None:
    """Fig 18: inflow angle against pitch at :data:`FIG18_RATIOS` (one-pass), with its data."""
    f18 = base.fig18
    idx = [nearest(f18["ratios"], r) for r in FIG18_RATIOS]
    fig = figures.fig18_inflow(
        {float(f18["ratios"][i]): f18["phase"][i] for i in idx},
        {float(f18["ratios"][i]): f18["beta_star_deg"][i] for i in idx},
        {float(f18["ratios"][i]): f18["phi_deg"][i] for i in idx},
        {float(f18["ratios"][i]): float(f18["mu"][i]) for i in idx},
        list(f18["ratios"]),
        list(f18["alpha_integral_deg"]),
        FIG_POWER,
        {float(f18["ratios"][i]): float(f18["mu_weight"][i]) for i in idx},
    )
    files.figure(fig, "fig18_inflow_angle")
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


def _figures(cfg: Config, results: dict[str, ReadingResult], files: _Files) -> None:
    """Every figure, in the order of the files list."""
    _fig14(cfg, files)
    sweeps = {n: r.sweep for n, r in results.items()}
    files.figure(figures.fig16_cz(sweeps), "fig16_cz_vs_ratio")
    files.figure(figures.fig17_15w(sweeps, FIG_POWER), "fig17_15W")
    base = results["one-pass"]
    _fig18(base, files)
    files.figure(figures.fig19_coefficients(base.sweep, FIG_POWER), "fig19_coefficients")
    effs = {n: r.efficiency for n, r in results.items() if r.converged and r.efficiency is not None}
    files.figure(figures.fig21_efficiency(effs), "fig21_efficiency")
    files.figure(figures.lift_vs_ratio(sweeps), "lift_vs_ratio")
    files.figure(figures.lift_vs_power(sweeps), "lift_vs_power")
    decs = {n: r.decomposition for n, r in results.items() if r.decomposition}
    files.figure(figures.gain_decomposition(decs), "gain_decomposition")
    files.json("gain_decomposition.json", decs)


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
    results = run_readings(cfg, READINGS, say)
    files = _Files(out)
    say("writing data and figures")
    for name, res in results.items():
        files.dataset(res.sweep, f"sweep_{name}")
        if res.efficiency is not None:
            files.dataset(res.efficiency, f"efficiency_{name}")
    _figures(cfg, results, files)
    doc = claims_document(results, cfg)
    doc["timing_s"] = {n: round(r.seconds, 2) for n, r in results.items()}
    files.json("claims.json", doc)
    say("screening the verdicts' sensitivity (robustness)")
    robustness = robustness_summary(cfg, seed=1, workers=1)
    files.json("robustness.json", robustness)
    p = out / "report.html"
    io.atomic_write_text(p, render_html(doc, results, out, cfg, robustness))
    files.paths.append(p)
    return ReproduceOutput(out, files.paths, doc, time.perf_counter() - t0)
