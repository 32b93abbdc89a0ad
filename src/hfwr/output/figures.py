"""The paper's figures (14, 16-19, 21) and the lift counterpart of Fig 16, from model results.

Each function takes already computed data (xarray Datasets, arrays) and returns a matplotlib
Figure; nothing here solves the model. Degrees and grams appear only here, at the edge.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from numpy.typing import NDArray

__all__ = [
    "PAPER_BAND",
    "STYLE",
    "fig14_kinematics",
    "fig16_cz",
    "fig17_15w",
    "fig18_inflow",
    "fig19_coefficients",
    "fig21_efficiency",
    "gain_decomposition",
    "lift_vs_power",
]

PAPER_BAND = {"fig16": (0.7, 0.8), "fig21": (0.5, 0.7)}
STYLE: Any = {"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3, "font.size": 9}


def _band(ax: plt.Axes, lo: float, hi: float, label: str) -> None:
    ax.axvspan(lo, hi, color="tab:orange", alpha=0.15, label=label)


def fig14_kinematics(
    t: NDArray[np.float64],
    beta_deg: NDArray[np.float64],
    phi_deg: NDArray[np.float64],
    beta_dot_deg_s: NDArray[np.float64],
    mu: float,
    f: float,
    k: float,
) -> Figure:
    """Fig 14: beta, phi and beta_dot over one cycle."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, 1, figsize=(6.4, 6.2), sharex=True)
        for ax, y, lab, c in zip(
            axes,
            (beta_deg, phi_deg, beta_dot_deg_s),
            ("flap angle β [deg]", "pitch angle φ [deg]", "flap rate β̇ [deg/s]"),
            ("tab:blue", "tab:red", "tab:green"),
            strict=True,
        ):
            ax.plot(t, y, color=c, lw=1.6)
            ax.axvline(mu / f, color="k", ls="--", lw=0.8, label="end of upstroke (t = μT)")
            ax.set_ylabel(lab)
        axes[0].legend(loc="lower right")
        axes[-1].set_xlabel("time t [s]")
        fig.suptitle(f"Fig 14 — wing kinematics, f = {f:g} Hz, μ = {mu:g}, k = {k:g}")
        fig.tight_layout()
    return fig


def _per_power_panels(
    sweeps: Mapping[str, xr.Dataset], var: str, ylabel: str, band_label: str, title: str
) -> Figure:
    """One panel per reading: ``var`` vs ratio, a line per power, infeasible points crossed."""
    with plt.rc_context(STYLE):
        n = len(sweeps)
        fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8), sharey=True, squeeze=False)
        for ax, (name, ds) in zip(axes[0], sweeps.items(), strict=True):
            for p in ds["power"].values:
                d = ds.sel(power=p)
                ax.plot(d["ratio"], d[var], marker="o", ms=3, label=f"{p:g} W")
                bad = ~d["feasible"].values.astype(bool)
                ax.plot(d["ratio"].values[bad], d[var].values[bad], "kx", ms=6)
            _band(ax, *PAPER_BAND["fig16"], band_label)
            ax.set_title(_title(name, ds), fontsize=8)
            ax.set_xlabel("hybrid ratio ϑ [-]")
        axes[0, 0].set_ylabel(ylabel)
        axes[0, -1].legend(fontsize=7, loc="best")
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
    return fig


def fig16_cz(sweeps: Mapping[str, xr.Dataset]) -> Figure:
    """Fig 16: cycle-averaged C_Z (Eq 23) vs ratio for each power, one panel per reading."""
    return _per_power_panels(
        sweeps,
        "cz_mean",
        "cycle-averaged lift coefficient C̄_Z [-]",
        "paper optimum 0.7–0.8",
        "Fig 16 — C̄_Z vs ϑ (× infeasible)",
    )


def lift_vs_power(sweeps: Mapping[str, xr.Dataset]) -> Figure:
    """Mean lift [g] vs ratio for each power: the physical counterpart of Fig 16."""
    return _per_power_panels(
        sweeps,
        "lift_g",
        "mean lift L̄ [g]",
        "paper C̄_Z optimum 0.7–0.8",
        "Mean lift vs ϑ at constant power (× infeasible)",
    )


def fig17_15w(sweeps: Mapping[str, xr.Dataset], power: float = 15.0) -> Figure:
    """Fig 17: mu, C_L, C_D and C_Z vs ratio at one power, readings overlaid.

    Each reading has its own line style and marker (readings that coincide stay visible); a
    reading whose mu did not converge is drawn faded and labelled so.
    """
    styles = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 2))]
    markers = ["o", "s", "^", "D", "v", "x"]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(8.4, 6.8), sharex=True)
        panels = (
            ("mu", "(a) upstroke fraction μ [-]"),
            ("cl_mean", "(b) μ-weighted C̄_L [-]"),
            ("cd_mean", "(c) μ-weighted C̄_D [-]"),
            ("cz_mean", "(d) C̄_Z (Eq 23) [-]"),
        )
        for ax, (var, lab) in zip(axes.ravel(), panels, strict=True):
            for i, (name, ds) in enumerate(sweeps.items()):
                d = ds.sel(power=power, method="nearest")
                ok = bool(int(ds.attrs.get("mu_converged", 1)))
                ax.plot(
                    d["ratio"],
                    d[var],
                    ls=styles[i % len(styles)],
                    marker=markers[i % len(markers)],
                    ms=4,
                    alpha=1.0 if ok else 0.45,
                    label=_title(name, ds).replace("\n", " "),
                )
            ax.axvline(0.7, color="tab:orange", ls=":", lw=1.0)
            ax.set_ylabel(lab)
        for ax in axes[1]:
            ax.set_xlabel("hybrid ratio ϑ [-]")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
        fig.suptitle(
            f"Fig 17 — aerodynamic parameters vs ϑ at P = {power:g} W (dotted: paper's 0.7)"
        )
        fig.tight_layout(rect=(0, 0.11, 1, 1))
    return fig


def fig18_inflow(
    phase: Mapping[float, NDArray[np.float64]],
    beta_star_deg: Mapping[float, NDArray[np.float64]],
    phi_deg: Mapping[float, NDArray[np.float64]],
    mu: Mapping[float, float],
    ratios: Sequence[float],
    alpha_integral_deg: Sequence[float],
    power: float,
) -> Figure:
    """Fig 18: (a) beta* over a cycle vs phi for several ratios, (b) integrated upstroke alpha*."""
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 4.0))
        for r, bs in beta_star_deg.items():
            (line,) = a.plot(phase[r], bs, lw=1.4, label=f"β*, ϑ = {r:g}")
            a.plot(phase[r], phi_deg[r], lw=0.8, ls="--", color=line.get_color())
            a.axvline(mu[r], color=line.get_color(), lw=0.5, ls=":")
        a.set_xlabel("cycle phase t/T [-] (dotted: end of upstroke)")
        a.set_ylabel("angle [deg] (solid β*, dashed φ)")
        a.set_title(f"(a) inflow angle β* and pitch φ, 75 % span, {power:g} W")
        a.legend(fontsize=7)
        colors = ["tab:blue" if v >= 0 else "tab:red" for v in alpha_integral_deg]
        b.bar(ratios, alpha_integral_deg, width=0.07, color=colors)
        b.axhline(0.0, color="k", lw=0.8)
        b.axvline(0.7, color="tab:orange", ls=":", label="paper: smallest at 0.7")
        b.set_xlabel("hybrid ratio ϑ [-]")
        b.set_ylabel("∫ α* d(t/T) over the upstroke [deg]")
        b.set_title("(b) time-integrated upstroke α*")
        b.legend(fontsize=7)
        fig.suptitle("Fig 18 — inflow angle and effective angle of attack")
        fig.tight_layout()
    return fig


def fig19_coefficients(ds: xr.Dataset, power: float = 15.0) -> Figure:
    """Fig 19: up- and downstroke mean coefficients per ratio at one power."""
    d = ds.sel(power=power, method="nearest")
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 4.0), sharey=True)
        for ax, stroke in ((a, "up"), (b, "down")):
            for var, lab in (("cz", "C̄_Z"), ("cx", "C̄_X"), ("cl", "C̄_L"), ("cd", "C̄_D")):
                ax.plot(d["ratio"], d[f"{var}_{stroke}"], marker="o", ms=3, label=f"{lab},{stroke}")
            ax.axhline(0.0, color="k", lw=0.8)
            ax.axvline(0.7, color="tab:orange", ls=":")
            ax.set_xlabel("hybrid ratio ϑ [-]")
            ax.set_title(f"({'a' if stroke == 'up' else 'b'}) {stroke}stroke means")
            ax.legend(fontsize=7)
        a.set_ylabel("stroke-mean coefficient [-]")
        fig.suptitle(f"Fig 19 — stroke coefficients at P = {power:g} W ({_title('', ds)})")
        fig.tight_layout()
    return fig


def fig21_efficiency(effs: Mapping[str, xr.Dataset]) -> Figure:
    """Fig 21: efficiency epsilon = L/P vs ratio at constant lift, one panel per reading."""
    with plt.rc_context(STYLE):
        n = len(effs)
        fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8), sharey=True, squeeze=False)
        for ax, (name, ds) in zip(axes[0], effs.items(), strict=True):
            for lift in ds["lift"].values:
                d = ds.sel(lift=lift)
                ok = d["feasible"].values.astype(bool)
                eps = np.where(ok, d["efficiency_g_per_w"].values, np.nan)
                ax.plot(d["ratio"], eps, marker="o", ms=3, label=f"{lift:g} g")
            _band(ax, *PAPER_BAND["fig21"], "paper optimum 0.5–0.7")
            ax.set_title(_title(name, ds), fontsize=8)
            ax.set_xlabel("hybrid ratio ϑ [-]")
        axes[0, 0].set_ylabel("power efficiency ε = L̄/P [g/W]")
        axes[0, -1].legend(fontsize=7)
        fig.suptitle("Fig 21 — ε at constant lift (gap: not reachable)", fontsize=10)
        fig.tight_layout()
    return fig


def _title(name: str, ds: xr.Dataset) -> str:
    import json

    r = json.loads(ds.attrs.get("readings_json", "{}"))
    label = f"μ {r.get('mu_coupling', '?')}, {r.get('kinematics', '?')} Eq 3-4"
    if not int(ds.attrs.get("mu_converged", 1)):
        label += ", μ NOT converged"
    return f"{name}\n({label})" if name else label


def gain_decomposition(decs: Mapping[str, Sequence[Mapping[str, Any]]]) -> Figure:
    """C9: total efficiency gain = load-sharing factor x flapping factor, per lift target."""
    with plt.rc_context(STYLE):
        n = len(decs)
        fig, axes = plt.subplots(
            1, max(n, 1), figsize=(4.2 * max(n, 1), 3.8), sharey=True, squeeze=False
        )
        for ax, (name, rows) in zip(axes[0], decs.items(), strict=False):
            x = np.arange(len(rows))
            tot = [r["gain_total"] or np.nan for r in rows]
            ls = [r["gain_load_sharing"] or np.nan for r in rows]
            fl = [r["gain_flapping"] or np.nan for r in rows]
            ax.bar(x - 0.25, tot, 0.25, label="total ε(ϑ_opt)/ε(0)", color="tab:gray")
            ax.bar(x, ls, 0.25, label="load sharing P₀/P_shared", color="tab:blue")
            ax.bar(x + 0.25, fl, 0.25, label="flapping P_shared/P_opt", color="tab:orange")
            ax.axhline(1.0, color="k", lw=0.8)
            ax.set_xticks(x, [f"{r['lift_g']:g} g" for r in rows])
            ax.set_title(name, fontsize=8)
        axes[0, 0].set_ylabel("efficiency gain factor [-]")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        # one legend below the panels, clear of every bar
        fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
        fig.suptitle("C9 — where the gain over the plain rotor comes from", fontsize=10)
        fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return fig
