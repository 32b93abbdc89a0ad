"""The paper's figures (14, 16-19, 21), the lift counterparts of Fig 16, and the C9
decomposition, from model results.

Each function takes already computed data (xarray Datasets, arrays) and returns a matplotlib
Figure; nothing here solves the model. Degrees and grams appear only here, at the edge.

How they read (issue 18 item 11): one panel per reading on a grid of panels (two or three
across, never five in a row); legends outside the axes, clear of every curve; infeasible and
unconverged points as markers in their curve's colour, never joined into it
(:func:`hfwr.output.plots.gapped`); readings whose curves coincide drawn so that both stay
visible (the earlier one wide and pale underneath) and named as coinciding in the legend.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from hfwr.output.plots import gapped, marker_legend

__all__ = [
    "LIFT_VS_POWER_RATIOS",
    "PAPER_BAND",
    "STYLE",
    "coinciding",
    "fig14_kinematics",
    "fig16_cz",
    "fig17_15w",
    "fig18_inflow",
    "fig19_coefficients",
    "fig21_efficiency",
    "gain_decomposition",
    "lift_vs_power",
    "lift_vs_ratio",
]

PAPER_BAND = {"fig16": (0.7, 0.8), "fig21": (0.5, 0.7)}
"""The paper's optimal-ratio bands, shaded in Figs 16 and 21."""
STYLE: Any = {"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3, "font.size": 9}
"""The matplotlib rc settings of every figure hfwr draws."""
LIFT_VS_POWER_RATIOS = (0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0)
"""The ratios drawn in :func:`lift_vs_power` (those on the sweep's grid)."""


def _band(ax: Axes, lo: float, hi: float, label: str) -> None:
    ax.axvspan(lo, hi, color="tab:orange", alpha=0.15, label=label)


def _panel_grid(n: int, w: float = 4.2, h: float = 3.3) -> tuple[Figure, list[Axes], Axes | None]:
    """``n`` panels on a grid two (n = 2, 4) or three across, with constrained layout; the
    first spare cell (if any) is returned for the legend, the others hidden."""
    ncols = n if n <= 3 else (2 if n == 4 else 3)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(w * ncols, h * nrows + 0.6), layout="constrained")
    grid = fig.subplots(nrows, ncols, squeeze=False)
    cells = list(grid.ravel())
    spare = cells[n:]
    for ax in spare:
        ax.axis("off")
    return fig, cells[:n], (spare[0] if spare else None)


def _legend(fig: Figure, spare: Axes | None, handles: list[Any], ncols: int = 3) -> None:
    """The figure's one legend: in the spare panel, else below the panels."""
    if spare is not None:
        spare.legend(handles=handles, loc="center", fontsize=8, frameon=False)
    else:
        fig.legend(handles=handles, loc="outside lower center", ncols=ncols, fontsize=8)


def fig14_kinematics(
    t: NDArray[np.float64],
    beta_deg: NDArray[np.float64],
    phi_deg: NDArray[np.float64],
    beta_dot_deg_s: NDArray[np.float64],
    mu: float,
    f: float,
    k: float,
) -> Figure:
    """Fig 14: beta, phi and beta_dot over one cycle; the legend sits below the panels."""
    with plt.rc_context(STYLE):
        fig = Figure(figsize=(6.4, 6.6), layout="constrained")
        axes = fig.subplots(3, 1, sharex=True)
        for ax, y, lab, c in zip(
            axes,
            (beta_deg, phi_deg, beta_dot_deg_s),
            ("flap angle β [deg]", "pitch angle φ [deg]", "flap rate β̇ [deg/s]"),
            ("tab:blue", "tab:red", "tab:green"),
            strict=True,
        ):
            ax.plot(t, y, color=c, lw=1.6)
            ax.axvline(mu / f, color="k", ls="--", lw=0.8)
            ax.set_ylabel(lab)
        axes[-1].set_xlabel("time t [s]")
        end = Line2D(
            [], [], color="k", ls="--", lw=0.8, label=f"end of upstroke, t = μT = {mu / f:.3g} s"
        )
        fig.legend(handles=[end], loc="outside lower center", fontsize=8)
        fig.suptitle(f"Fig 14 — wing kinematics, f = {f:g} Hz, μ = {mu:g}, k = {k:g}")
    return fig


def _runs(values: Sequence[float], on: NDArray[np.bool_]) -> str:
    """The grid values where ``on`` holds, consecutive ones as ranges: '0–0.3, 0.9, 1'."""
    parts, j, n = [], 0, len(values)
    while j < n:
        if not on[j]:
            j += 1
            continue
        k = j
        while k + 1 < n and on[k + 1]:
            k += 1
        parts.append(f"{values[j]:g}" if k - j < 2 else f"{values[j]:g}–{values[k]:g}")
        if k - j == 1:
            parts.append(f"{values[k]:g}")
        j = k + 1
    return ", ".join(parts)


def _infeasible_note(ds: xr.Dataset) -> str:
    """Where a sweep panel's infeasible points are, e.g. 'infeasible: 10–25 W at ϑ = 0.1–0.3;
    30 W at ϑ = 0–0.3, 0.9, 1' (powers with the same ratios grouped), or that none stands
    where μ did not converge."""
    import textwrap

    if not int(ds.attrs.get("mu_converged", 1)):
        return "no point of this reading stands (open circles)"
    powers = list(ds["power"].values)
    where: list[tuple[list[float], str]] = []
    for p in powers:
        d = ds.sel(power=p)
        bad = ~d["feasible"].values.astype(bool) & d["converged"].values.astype(bool)
        text = _runs(list(d["ratio"].values), bad) if np.any(bad) else ""
        if where and where[-1][1] == text:
            where[-1][0].append(float(p))
        else:
            where.append(([float(p)], text))
    parts = []
    for ps, text in where:
        if not text:
            continue
        at = f"{ps[0]:g}–{ps[-1]:g}" if len(ps) > 2 else ", ".join(f"{x:g}" for x in ps)
        parts.append(f"{at} W at ϑ = {text}")
    return textwrap.fill("infeasible: " + "; ".join(parts), 55) if parts else ""


def _per_power_panels(
    sweeps: Mapping[str, xr.Dataset], var: str, ylabel: str, band_label: str, title: str
) -> Figure:
    """One panel per reading: ``var`` vs ratio, a curve per power, infeasible points crossed
    in their curve's colour (not joined), and a line under each panel saying where they are."""
    with plt.rc_context(STYLE):
        fig, axes, spare = _panel_grid(len(sweeps))
        counts = []
        for ax, (name, ds) in zip(axes, sweeps.items(), strict=True):
            for i, p in enumerate(ds["power"].values):
                d = ds.sel(power=p)
                counts.append(
                    gapped(
                        ax,
                        d["ratio"],
                        d[var],
                        d["feasible"],
                        d["converged"],
                        color=f"C{i % 10}",
                        label=f"{p:g} W",
                    )
                )
            _band(ax, *PAPER_BAND["fig16"], band_label)
            note = _infeasible_note(ds)  # under the title, clear of the curves and markers
            ax.set_title(_title(name, ds) + (f"\n{note}" if note else ""), fontsize=8)
            ax.set_xlabel("hybrid ratio ϑ [-]")
            ax.set_ylabel(ylabel)
        handles, _ = axes[0].get_legend_handles_labels()
        _legend(fig, spare, handles + marker_legend(counts), ncols=4)
        fig.suptitle(title, fontsize=10)
    return fig


def fig16_cz(sweeps: Mapping[str, xr.Dataset]) -> Figure:
    """Fig 16: cycle-averaged C_Z (Eq 23) vs ratio for each power, one panel per reading."""
    return _per_power_panels(
        sweeps,
        "cz_mean",
        "C̄_Z (Eq 23) [-]",
        "paper optimum 0.7–0.8",
        "Fig 16 — cycle-averaged lift coefficient C̄_Z vs ϑ at constant power",
    )


def lift_vs_ratio(sweeps: Mapping[str, xr.Dataset]) -> Figure:
    """Mean lift [g] vs ratio for each power: the physical counterpart of Fig 16."""
    return _per_power_panels(
        sweeps,
        "lift_g",
        "mean lift L̄ [g]",
        "paper C̄_Z optimum 0.7–0.8",
        "Mean lift vs ϑ at constant power (the physical counterpart of Fig 16)",
    )


def lift_vs_power(
    sweeps: Mapping[str, xr.Dataset], ratios: Sequence[float] = LIFT_VS_POWER_RATIOS
) -> Figure:
    """Mean lift [g] vs total power [W], a curve per hybrid ratio, one panel per reading."""
    with plt.rc_context(STYLE):
        fig, axes, spare = _panel_grid(len(sweeps))
        counts = []
        for ax, (name, ds) in zip(axes, sweeps.items(), strict=True):
            grid = ds["ratio"].values
            for k, r in enumerate(ratios):
                j = int(np.argmin(np.abs(grid - r)))
                if abs(grid[j] - r) > 1e-9:
                    continue
                d = ds.isel(ratio=j)
                counts.append(
                    gapped(
                        ax,
                        d["power"],
                        d["lift_g"],
                        d["feasible"],
                        d["converged"],
                        color=f"C{k % 10}",
                        label=f"ϑ = {r:g}",
                    )
                )
            ax.set_title(_title(name, ds), fontsize=8)
            ax.set_xlabel("total power P [W]")
            ax.set_ylabel("mean lift L̄ [g]")
        handles, _ = axes[0].get_legend_handles_labels()
        _legend(fig, spare, handles + marker_legend(counts), ncols=4)
        fig.suptitle("Mean lift vs total power, a curve per hybrid ratio ϑ", fontsize=10)
    return fig


def coinciding(
    curves: Mapping[str, Sequence[NDArray[np.float64]]], ratios: NDArray[np.float64]
) -> dict[str, tuple[str, list[float]]]:
    """For each curve that equals an earlier one at most ratios (every variable, 1e-9
    relative): (that earlier curve's name, the ratios where they differ)."""
    names = list(curves)
    out: dict[str, tuple[str, list[float]]] = {}
    for i, name in enumerate(names):
        for other in names[:i]:
            same = np.all(
                [
                    np.isclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True)
                    for a, b in zip(curves[name], curves[other], strict=True)
                ],
                axis=0,
            )
            if np.mean(same) >= 0.5:
                out[name] = (other, [float(r) for r in ratios[~same]])
                break
    return out


def fig17_15w(sweeps: Mapping[str, xr.Dataset], power: float = 15.0) -> Figure:
    """Fig 17: mu, C_L, C_D and C_Z vs ratio at one power, readings overlaid.

    Each reading has its own line style and marker; a reading whose curves coincide with an
    earlier one is named so in the legend ("= one-pass except at ϑ = 0") and the earlier one
    is drawn wide and pale underneath, so neither hides the other; a reading whose mu did not
    converge is drawn as open markers (not joined) and labelled so.
    """
    styles = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 2)), (0, (1, 1))]
    markers = ["o", "s", "^", "D", "v", "P", "*"]  # never "x": that marks infeasible points
    panels = (
        ("mu", "(a) upstroke fraction μ (Eq 25) [-]"),
        ("cl_mean", "(b) μ-weighted C̄_L [-]"),
        ("cd_mean", "(c) μ-weighted C̄_D [-]"),
        ("cz_mean", "(d) C̄_Z (Eq 23) [-]"),
    )
    at = {n: ds.sel(power=power, method="nearest") for n, ds in sweeps.items()}
    ratios = next(iter(at.values()))["ratio"].values if at else np.zeros(0)
    same = coinciding({n: [d[v].values for v, _ in panels] for n, d in at.items()}, ratios)
    under = {other for other, _ in same.values()}
    with plt.rc_context(STYLE):
        fig = Figure(figsize=(8.4, 7.4), layout="constrained")
        axes = fig.subplots(2, 2, sharex=True)
        counts = []
        for ax, (var, lab) in zip(axes.ravel(), panels, strict=True):
            for i, (name, d) in enumerate(at.items()):
                wide = name in under
                counts.append(
                    gapped(
                        ax,
                        d["ratio"],
                        d[var],
                        d["feasible"],
                        d["converged"],
                        color=f"C{i % 10}",
                        ls=styles[i % len(styles)],
                        marker=markers[i % len(markers)],
                        ms=7 if wide else 4,
                        lw=4.0 if wide else 1.4,
                        alpha=0.45 if wide else 1.0,
                        label=_fig17_label(name, sweeps[name], same.get(name)),
                    )
                )
            ax.axvline(0.7, color="tab:orange", ls=":", lw=1.0)
            ax.set_ylabel(lab)
        for ax in axes[1]:
            ax.set_xlabel("hybrid ratio ϑ [-]")
        handles, _ = axes[0, 0].get_legend_handles_labels()
        fig.legend(
            handles=handles + marker_legend(counts),
            loc="outside lower center",
            ncols=2,
            fontsize=7,
            frameon=False,
        )
        fig.suptitle(
            f"Fig 17 — aerodynamic parameters vs ϑ at P = {power:g} W (dotted: paper's 0.7)"
        )
    return fig


def _fig17_label(name: str, ds: xr.Dataset, same: tuple[str, list[float]] | None) -> str:
    label = _title(name, ds).replace("\n", " ")
    if same is not None:
        other, differ = same
        where = (
            "everywhere" if not differ else "except at ϑ = " + ", ".join(f"{r:g}" for r in differ)
        )
        label += f": equal to {other} {where}"
    return label


def fig18_inflow(
    phase: Mapping[float, NDArray[np.float64]],
    beta_star_deg: Mapping[float, NDArray[np.float64]],
    phi_deg: Mapping[float, NDArray[np.float64]],
    mu: Mapping[float, float],
    ratios: Sequence[float],
    alpha_integral_deg: Sequence[float],
    power: float,
    mu_weight: Mapping[float, float] | None = None,
) -> Figure:
    """Fig 18: (a) beta* over a cycle vs phi for several ratios, (b) integrated upstroke alpha*.

    ``mu`` is the kinematic μ each curve ran at (where the upstroke ends, marked); under a
    one-pass reading it differs from Eq 25's μ (``mu_weight``, which only weights Eq 23), and
    the legend gives both. A pitch curve shared by every ratio is drawn once.
    """
    with plt.rc_context(STYLE):
        fig = Figure(figsize=(10.0, 4.8), layout="constrained")
        a, b = fig.subplots(1, 2)
        phis = list(phi_deg.values())
        one_phi = all(p.shape == phis[0].shape and np.allclose(p, phis[0]) for p in phis)
        for r, bs in beta_star_deg.items():
            eq25 = "" if mu_weight is None else f", Eq 25 μ = {mu_weight[r]:.2g}"
            (line,) = a.plot(phase[r], bs, lw=1.4, label=f"β*, ϑ = {r:g}{eq25}")
            if not one_phi:
                a.plot(phase[r], phi_deg[r], lw=0.8, ls="--", color=line.get_color())
            a.axvline(mu[r], color=line.get_color(), lw=0.8, ls=":")
        if one_phi and phis:
            r0 = next(iter(phi_deg))
            a.plot(phase[r0], phis[0], lw=1.0, ls="--", color="k", label="φ (every ϑ)")
        kin = sorted({round(float(v), 6) for v in mu.values()})
        where = ", ".join(f"{v:g}" for v in kin)
        a.set_xlabel(f"cycle phase t/T [-] (dotted: end of upstroke at the kinematic μ = {where})")
        a.set_ylabel("angle [deg] (solid β*, dashed φ)")
        a.set_title(f"(a) inflow angle β* and pitch φ, 75 % span, {power:g} W")
        a.legend(
            fontsize=7,
            loc="upper left",
            bbox_to_anchor=(0.0, -0.16),
            ncols=2,
            frameon=False,
            title=None if mu_weight is None else "Eq 25's μ only weights Eq 23 (one-pass)",
            title_fontsize=7,
        )
        colors = ["tab:blue" if v >= 0 else "tab:red" for v in alpha_integral_deg]
        b.bar(ratios, alpha_integral_deg, width=0.07, color=colors)
        b.axhline(0.0, color="k", lw=0.8)
        b.axvline(0.7, color="tab:orange", ls=":", label="paper: smallest at 0.7")
        b.set_xlabel("hybrid ratio ϑ [-]")
        b.set_ylabel("∫ α* d(t/T) over the upstroke [deg]")
        b.set_title("(b) time-integrated upstroke α*")
        b.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.16), frameon=False)
        fig.suptitle("Fig 18 — inflow angle and effective angle of attack")
    return fig


def fig19_coefficients(ds: xr.Dataset, power: float = 15.0) -> Figure:
    """Fig 19: up- and downstroke mean coefficients per ratio at one power; one legend below."""
    d = ds.sel(power=power, method="nearest")
    names = (("cz", "C̄_Z"), ("cx", "C̄_X"), ("cl", "C̄_L"), ("cd", "C̄_D"))
    with plt.rc_context(STYLE):
        fig = Figure(figsize=(10.0, 4.6), layout="constrained")
        a, b = fig.subplots(1, 2, sharey=True)
        for ax, stroke in ((a, "up"), (b, "down")):
            for i, (var, lab) in enumerate(names):
                gapped(
                    ax,
                    d["ratio"],
                    d[f"{var}_{stroke}"],
                    d["feasible"],
                    d["converged"],
                    color=f"C{i}",
                    label=lab,
                )
            ax.axhline(0.0, color="k", lw=0.8)
            ax.axvline(0.7, color="tab:orange", ls=":")
            ax.set_xlabel("hybrid ratio ϑ [-]")
            ax.set_title(f"({'a' if stroke == 'up' else 'b'}) {stroke}stroke means")
        a.set_ylabel("stroke-mean coefficient [-]")
        handles, _ = a.get_legend_handles_labels()
        fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize=8)
        fig.suptitle(f"Fig 19 — stroke coefficients at P = {power:g} W ({_title('', ds)})")
    return fig


def fig21_efficiency(effs: Mapping[str, xr.Dataset]) -> Figure:
    """Fig 21: efficiency epsilon = L/P vs ratio at constant lift, one panel per reading; a
    target not reachable at a ratio is a cross along the bottom, not joined."""
    with plt.rc_context(STYLE):
        # 4.4 in a panel: three across stay within 2000 px (six readings converge, issue 13-14)
        fig, axes, spare = _panel_grid(len(effs), w=4.4, h=3.4)
        counts = []
        for ax, (name, ds) in zip(axes, effs.items(), strict=True):
            for i, lift in enumerate(ds["lift"].values):
                d = ds.sel(lift=lift)
                counts.append(
                    gapped(
                        ax,
                        d["ratio"],
                        d["efficiency_g_per_w"],
                        d["feasible"],
                        color=f"C{i % 10}",
                        label=f"{lift:g} g",
                        at_bottom=True,
                        slot=i,
                    )
                )
            _band(ax, *PAPER_BAND["fig21"], "paper optimum 0.5–0.7")
            ax.set_title(_title(name, ds), fontsize=8)
            ax.set_xlabel("hybrid ratio ϑ [-]")
            ax.set_ylabel("ε = L̄/P [g/W] (P drawn)")
        handles, _ = axes[0].get_legend_handles_labels()
        _legend(fig, spare, handles + marker_legend(counts, at_bottom=True), ncols=5)
        fig.suptitle("Fig 21 — power efficiency ε at constant lift", fontsize=10)
    return fig


def _title(name: str, ds: xr.Dataset) -> str:
    r = json.loads(ds.attrs.get("readings_json", "{}"))
    aero = json.loads(ds.attrs.get("config_json", "{}")).get("aero", {})
    label = f"μ {r.get('mu_coupling', '?')}, {r.get('kinematics', '?')} Eq 3-4"
    if r.get("wing_dynamics", "prescribed") != "prescribed":  # issue 14: μ, k emerge
        label = f"{r['wing_dynamics']} wing dynamics: μ, k emerge"
    if aero.get("polar", "dickinson") != "dickinson":  # issue 13: another polar
        label += f", {aero['polar']} polar"
    if not int(ds.attrs.get("mu_converged", 1)):
        label += ", μ NOT converged"
    return f"{name}\n({label})" if name else label


def gain_decomposition(decs: Mapping[str, Sequence[Mapping[str, Any]]]) -> Figure:
    """C9: total efficiency gain = load-sharing factor x flapping factor, per lift target."""
    with plt.rc_context(STYLE):
        fig, axes, spare = _panel_grid(max(len(decs), 1), w=4.4, h=3.2)
        for ax, (name, rows) in zip(axes, decs.items(), strict=False):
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
            ax.set_ylabel("efficiency gain factor [-]")
        handles, _ = axes[0].get_legend_handles_labels()
        _legend(fig, spare, handles, ncols=3)
        fig.suptitle("C9 — where the gain over the plain rotor comes from", fontsize=10)
    return fig
