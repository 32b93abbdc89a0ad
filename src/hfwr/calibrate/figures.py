"""Figures of the calibration fits: the bench data against the fitted Eq 17-18 lines, and the
measured against the predicted lift with the fitted model's efficiency curves.

matplotlib (and the model, for the efficiency curves) is imported inside the figure functions,
so that importing the fitting code does not import it; writing files is left to the caller
(:func:`hfwr.output.io.save_figure`).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hfwr.calibrate.model_fit import ModelFit
from hfwr.calibrate.motor_fit import MotorFit

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["model_fit_figure", "motor_fit_figure"]


def motor_fit_figure(fit: MotorFit) -> Figure:
    """Bench data vs fitted lines (I, U, f, M against throttle), each with its residuals."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 8.5), layout="constrained")
    grid = fig.add_gridspec(4, 2, height_ratios=[3, 1, 3, 1])
    labels = {
        "current": ("current I [A]", "Eq 17"),
        "voltage": ("voltage U [V]", "Eq 17"),
        "frequency": ("flapping frequency f [Hz]", "Eq 18"),
        "torque": ("torque M [N m]", "Eq 18"),
    }
    for k, (quantity, (ylabel, eq)) in enumerate(labels.items()):
        row, col = 2 * (k // 2), k % 2
        ax = fig.add_subplot(grid[row, col])
        ax_r = fig.add_subplot(grid[row + 1, col], sharex=ax)
        ax.set_ylabel(ylabel)
        ax_r.set_ylabel("fit − data")
        ax_r.set_xlabel("throttle Thr [%]")
        for a in (ax, ax_r):
            a.grid(True, alpha=0.3)
        f = fit.fits.get(quantity)
        if f is None:
            ax.text(
                0.5,
                0.5,
                "not measured\n(kept from the configuration)",
                ha="center",
                va="center",
                transform=ax.transAxes,
                color="0.4",
            )
            continue
        ax.plot(f.throttle, f.measured, "o", ms=4, label="bench data")
        t = np.linspace(0.0, max(100.0, float(f.throttle.max())), 101)
        ax.plot(
            t,
            f.slope * t + f.offset,
            "-",
            label=f"{eq} fit: {f.slope:.5g} Thr + {f.offset:.4g}\nR² = {f.r2:.5f}",
        )
        ax.legend(loc="upper left", fontsize="small")
        ax_r.axhline(0.0, color="k", lw=0.8)
        ax_r.plot(f.throttle, f.residuals, "o", ms=3, color="C3")
    fig.suptitle(f"Motor bench fit: {Path(fit.data.path).name}")
    return fig


def model_fit_figure(fit: ModelFit, n_ratios: int = 41) -> Figure:
    """Measured vs predicted lift (with the 1:1 line) and efficiency vs hybrid ratio ϑ
    (measured trials and the fitted model's curve per power)."""
    from matplotlib.figure import Figure

    from hfwr.point import evaluate_points
    from hfwr.readings import build_model, resolve_readings

    d = fit.data
    fig = Figure(figsize=(12.0, 4.6), layout="constrained")
    ax_par, ax_res, ax_eff = fig.subplots(1, 3)
    y, yhat = d["lift_g"], fit.prediction.lift_g
    powers = np.unique(d["power_w"])
    for i, p in enumerate(powers):
        sel = d["power_w"] == p
        c = f"C{i % 10}"
        ax_par.plot(y[sel], yhat[sel], "o", color=c, ms=4, label=f"{p:g} W")
        ax_res.plot(d["ratio"][sel], fit.residuals_g[sel], "o", color=c, ms=4)
        ax_eff.plot(d["ratio"][sel], y[sel] / p, "o", color=c, ms=4, alpha=0.7)
    finite = np.concatenate([y, yhat[np.isfinite(yhat)]])
    lim = (0.0, 1.05 * float(finite.max()))
    ax_par.plot(lim, lim, "k--", lw=0.8, label="1:1")
    ax_par.set(
        xlim=lim,
        ylim=lim,
        xlabel="measured lift [g]",
        ylabel="predicted lift [g]",
        title=f"RMSE {fit.rmse_g:.3g} g, R² = {fit.r2:.4f}",
    )
    ax_par.legend(fontsize="small", loc="upper left")
    ax_res.axhline(0.0, color="k", lw=0.8)
    ax_res.set(
        xlabel="hybrid ratio ϑ", ylabel="predicted − measured lift [g]", title="residuals per trial"
    )
    # fitted model efficiency over ϑ, one curve per power
    if not resolve_readings(fit.config).mu_coupling.self_consistent:
        ratios = np.linspace(0.0, 1.0, n_ratios)
        pp, rr = np.meshgrid(powers, ratios, indexing="ij")
        b = evaluate_points(
            build_model(fit.config), pp.ravel(), rr.ravel(), fit.config.cycle.mu_fixed
        )
        eff = np.where(b.feasible, b.efficiency_g_per_w, np.nan).reshape(pp.shape)
        for i, p in enumerate(powers):
            ax_eff.plot(ratios, eff[i], "-", color=f"C{i % 10}", label=f"model {p:g} W")
    else:
        for i, p in enumerate(powers):
            sel = d["power_w"] == p
            order = np.argsort(d["ratio"][sel])
            ax_eff.plot(
                d["ratio"][sel][order],
                yhat[sel][order] / p,
                "-",
                color=f"C{i % 10}",
                label=f"model {p:g} W",
            )
    fitted = ", ".join(
        f"{n} = {v:.4g} ± {se:.2g}"
        for n, v, se in zip(fit.names, fit.values, fit.stderr, strict=True)
    )
    ax_eff.set(
        xlabel="hybrid ratio ϑ",
        ylabel="efficiency ε = L / P [g/W]",
        title="Eq 26 efficiency (points: trials, lines: fit)",
    )
    fig.suptitle(f"Model fit to {Path(d.path).name}: {fitted} (± 1 s.e.)")
    ax_eff.legend(fontsize="small")
    for ax in (ax_par, ax_res, ax_eff):
        ax.grid(True, alpha=0.3)
    return fig
