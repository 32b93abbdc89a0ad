"""Data and figures of the simulated wing dynamics (issue 14) for ``hfwr simulate`` and the
report: one cycle's histories, mu against the hybrid ratio (Eq 25 next to the simulated mu),
and the simulated counterpart of the paper's Fig 14 (flap and pitch over one cycle).

Figures are built on :class:`matplotlib.figure.Figure` (no pyplot) and saved atomically
(:func:`hfwr.output.io.save_figure`). ``hfwr reproduce`` draws :func:`mu_ratio_figure` from
its own sweeps (:func:`mu_ratio_data`: no point is solved twice) and :func:`fig14_simulated`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from hfwr.config import Config
from hfwr.output.io import PathLike, save_figure

__all__ = [
    "cycle_figure",
    "fig14_simulated",
    "fig14_simulated_data",
    "mu_against_ratio",
    "mu_ratio_data",
    "mu_ratio_figure",
    "plot_cycle",
]

_PANELS = (
    ("beta_deg", r"$\beta$ [deg]"),
    ("phi_deg", r"$\varphi$ [deg]"),
    ("crank_rate_rad_s", r"crank rate $\dot\psi$ [rad/s]"),
    ("omega_rad_s", r"$\Omega$ [rad/s]"),
    ("lift_n", "lift [N]"),
    ("hinge_moment_nm", "hinge moment [N m]"),
    ("current_flap_a", "flap current [A]"),
    ("current_rot_a", "rotation current [A]"),
)


def cycle_figure(history: Mapping[str, Sequence[float]], title: str = "") -> Figure:
    """Eight panels over one simulated cycle: beta, phi, crank rate, Omega, lift, hinge
    moment, the two motor currents, against time [s]."""
    fig = Figure(figsize=(10.0, 9.0), layout="constrained")
    axes = fig.subplots(4, 2, sharex=True).ravel()
    t = np.asarray(history["t_s"], float)
    for ax, (key, label) in zip(axes, _PANELS, strict=True):
        ax.plot(t, np.asarray(history[key], float), color="C0")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[-2:]:
        ax.set_xlabel("t [s]")
    if title:
        fig.suptitle(f"Simulated limit cycle, {title}")
    return fig


def plot_cycle(history: Mapping[str, Sequence[float]], path: PathLike, title: str = "") -> None:
    """Write :func:`cycle_figure` to ``path`` (format from its suffix)."""
    save_figure(cycle_figure(history, title), path)


def mu_against_ratio(
    cfg: Config, power_w: float = 15.0, ratios: Sequence[float] | None = None
) -> dict[str, list[Any]]:
    """mu against the hybrid ratio at one power: Eq 25 (the prescribed one-pass reading) and
    the simulated limit cycle's emergent mu, with k_effective and the status. JSON-ready:
    {"ratio", "mu_eq25", "mu_simulated", "k_effective", "feasible_simulated", "power_w"}."""
    from hfwr.analysis.sweeps import solve_sweep
    from hfwr.readings import build_model

    r = np.round(np.linspace(0.0, 1.0, 11), 10) if ratios is None else np.asarray(ratios, float)
    p = np.array([float(power_w)])
    pres = cfg.with_updates({"readings.wing_dynamics": "prescribed"})
    sim = cfg.with_updates({"readings.wing_dynamics": "simulated"})
    s_p = solve_sweep(build_model(pres), p, r)
    s_s = solve_sweep(build_model(sim), p, r)
    k = s_s.batch.extra_variables()["k_effective"]  # type: ignore[attr-defined]
    turning = s_s.batch.split.frequency_hz > 0
    return {
        "power_w": [float(power_w)],
        "ratio": [float(x) for x in r],
        "mu_eq25": [float(x) for x in s_p.mu_weight[0]],
        "mu_simulated": [float(x) if t else None for x, t in zip(s_s.mu_weight[0], turning,
                                                                  strict=True)],
        "k_effective": [float(x) for x in k],
        "feasible_simulated": [bool(x) for x in s_s.batch.feasible],
    }


def mu_ratio_data(
    prescribed: xr.Dataset, simulated: xr.Dataset, power_w: float = 15.0
) -> dict[str, list[Any]]:
    """:func:`mu_against_ratio`'s data read from two solved sweeps (dims power, ratio) on one
    ratio grid: Eq 25's mu of a prescribed one-pass sweep and the emergent mu, k_effective
    and feasibility of a simulated one, at the power nearest ``power_w`` [W]."""
    p = prescribed.sel(power=power_w, method="nearest")
    s = simulated.sel(power=power_w, method="nearest")
    if not np.allclose(p["ratio"].values, s["ratio"].values):
        raise ValueError("mu_ratio_data: the two sweeps must share their ratio grid")
    turning = s["frequency_hz"].values > 0

    def plain(values: Any, keep: Any = None) -> list[Any]:
        keep = np.ones(np.shape(values), bool) if keep is None else keep
        return [float(x) if k and np.isfinite(x) else None for x, k in zip(values, keep,
                                                                            strict=True)]

    return {
        "power_w": [float(s["power"])],
        "ratio": [float(x) for x in s["ratio"].values],
        "mu_eq25": plain(p["mu"].values),
        "mu_simulated": plain(s["mu"].values, turning),
        "k_effective": plain(s["k_effective"].values, turning),
        "feasible_simulated": [bool(x) for x in s["feasible"].values],
    }


def mu_ratio_figure(data: Mapping[str, Sequence[Any]]) -> Figure:
    """mu against the hybrid ratio: Eq 25 (prescribed, one pass) next to the simulated
    limit cycle's emergent mu, and the simulated k on a panel below. A standing crank has no
    strokes and no mu (a gap, its ratios named under the title); a simulated point that is
    infeasible for another reason is a cross, not joined (:func:`hfwr.output.plots.gapped`).
    Legends sit below the panels, clear of the curves."""
    from hfwr.output.plots import gapped, marker_legend

    fig = Figure(figsize=(7.0, 6.4), layout="constrained")
    ax, ax_k = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    r = np.asarray(data["ratio"], float)
    mu_s = np.array([np.nan if v is None else v for v in data["mu_simulated"]], float)
    k = np.array([np.nan if v is None else v for v in data["k_effective"]], float)
    ok = np.asarray(data["feasible_simulated"], bool)
    stands = ~np.isfinite(mu_s)
    eq25 = np.array([np.nan if v is None else v for v in data["mu_eq25"]], float)
    ax.plot(r, eq25, "o-", color="C0", label="Eq 25 (prescribed kinematics, one pass)")
    counts = [
        gapped(ax, r, mu_s, ok | stands, color="C1", marker="s", label="simulated limit cycle")
    ]
    ax.axhline(0.5, color="0.5", ls=":", lw=0.8, label="μ = 0.5 (the kinematic cycle.mu_fixed)")
    ax.set_ylabel(r"upstroke fraction $\mu$ [-]")
    ax.set_ylim(-0.03, 1.03)
    counts.append(
        gapped(ax_k, r, k, ok | stands, color="C2", marker="^", label="simulated k_effective")
    )
    ax_k.set_ylabel("k: share of the cycle\non a pitch stop [-]")
    ax_k.set_ylim(-0.03, 1.03)
    ax_k.set_xlabel(r"hybrid ratio $\vartheta$ [-]")
    for a in (ax, ax_k):
        a.grid(True, alpha=0.3)
    title = f"μ against ϑ at {data['power_w'][0]:g} W: Eq 25 and the simulated dynamics"
    off, stalled = stands & (r == 0.0), stands & (r > 0.0)
    words = []
    if np.any(off):
        words.append("stands at ϑ = 0 (flap motor off)")
    if np.any(stalled):
        s_r = r[stalled]
        words.append("stalls at ϑ = " + (f"{s_r[0]:g}–{s_r[-1]:g}" if s_r.size > 2
                                         else ", ".join(f"{x:g}" for x in s_r)))
    if words:
        title += "\nthe crank " + " and ".join(words) + ": no strokes, no μ"
    ax.set_title(title, fontsize=9)
    handles = [*ax.get_legend_handles_labels()[0], *ax_k.get_legend_handles_labels()[0]]
    fig.legend(handles=handles + marker_legend(counts), loc="outside lower center", ncols=2,
               fontsize=8, frameon=False)
    return fig


def fig14_simulated_data(
    cfg: Config, power_w: float = 15.0, ratio: float = 0.7, batch: Any = None, index: int = 0
) -> dict[str, Any]:
    """The simulated counterpart of Fig 14: one point's cycle histories and its outputs; from
    point ``index`` of an already solved simulated ``batch`` at (``power_w``, ``ratio``) where
    given (a sweep's), else solved here."""
    from hfwr.dynamics.history import cycle_history, point_outputs
    from hfwr.point import evaluate_points
    from hfwr.readings import build_model

    if batch is None:
        model = build_model(cfg.with_updates({"readings.wing_dynamics": "simulated"}))
        batch, index = evaluate_points(model, power_w, ratio, cfg.cycle.mu_fixed), 0
    return {
        "power_w": power_w,
        "ratio": ratio,
        "point": point_outputs(batch, index),
        "history": cycle_history(batch, index),
    }


def fig14_simulated(data: Mapping[str, Any]) -> Figure:
    """beta, phi and beta_dot over the simulated cycle against t/T (the paper's Fig 14 axes),
    the stroke reversal at t/T = mu marked; the legend sits below the panels."""
    from matplotlib.lines import Line2D

    h = data["history"]
    t = np.asarray(h["t_s"], float)
    period = t[-1] + (t[-1] - t[-2]) if t.size > 1 else 1.0
    pt = data["point"]
    fig = Figure(figsize=(7.0, 7.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, key, label, color in zip(
        axes,
        ("beta_deg", "phi_deg", "beta_dot_deg_s"),
        (r"flap angle $\beta$ [deg]", r"pitch angle $\varphi$ [deg]",
         r"flap rate $\dot\beta$ [deg/s]"),
        ("tab:blue", "tab:red", "tab:green"),
        strict=True,
    ):
        ax.plot(t / period, np.asarray(h[key], float), color=color, lw=1.6)
        ax.set_ylabel(label)
        if pt["mu"] is not None:
            ax.axvline(pt["mu"], color="k", linestyle="--", linewidth=0.8)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t / T [-] (0: the stroke bottom, start of the upstroke)")
    axes[-1].set_xlim(0.0, 1.0)
    handles = []
    if pt["mu"] is not None:
        handles.append(Line2D([], [], color="k", ls="--", lw=0.8,
                              label=f"end of upstroke, t/T = μ = {pt['mu']:.3g} (emergent)"))
    fig.legend(handles=handles, loc="outside lower center", fontsize=8, frameon=False)
    freq = pt["frequency_hz"] or 0.0
    fig.suptitle(
        f"Fig 14, simulated: P = {data['power_w']:g} W, ϑ = {data['ratio']:g}: "
        f"f = {freq:.3g} Hz, μ = {pt['mu'] or 0:.3g}, k = {pt['k_effective'] or 0:.3g} "
        "(all emergent)",
        fontsize=10,
    )
    return fig
