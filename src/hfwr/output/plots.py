"""Figures at the edge of hfwr: wing kinematics, one operating point over a cycle, and the
figures a user draws next after ``hfwr sweep`` and ``hfwr efficiency``.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot, no GUI backend, no
global state) and saved atomically through :func:`hfwr.output.io.save_figure`. Angles in degrees.

Every curve over a grid goes through :func:`gapped`: feasible, converged points are joined;
an infeasible point is a cross at its computed value and an unconverged one an open circle,
never joined, so a gap in a curve is a point the model does not stand behind. Legends sit
outside the axes, clear of every curve.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike

from hfwr.output.io import PathLike, save_figure

if TYPE_CHECKING:
    import xarray as xr

    from hfwr.point import OperatingPoint

__all__ = [
    "efficiency_figure",
    "gapped",
    "kinematics_figure",
    "marker_legend",
    "plot_efficiency",
    "plot_kinematics",
    "plot_point",
    "plot_sweep",
    "point_figure",
    "sweep_figure",
]

INFEASIBLE: dict[str, Any] = {"ls": "none", "marker": "x", "ms": 6, "mew": 1.4}
UNCONVERGED: dict[str, Any] = {"ls": "none", "marker": "o", "ms": 7, "mfc": "none", "mew": 1.2}


def gapped(
    ax: Axes,
    x: ArrayLike,
    y: ArrayLike,
    feasible: ArrayLike,
    converged: ArrayLike | None = None,
    *,
    at_bottom: bool = False,
    slot: int = 0,
    **line: Any,
) -> dict[str, int]:
    """Draw ``y(x)``: feasible and converged points joined, the others as markers of the
    line's colour (a cross: infeasible; an open circle: not converged), not joined.

    ``at_bottom``: the markers go along the bottom of the axes, in row ``slot`` so that curves
    do not hide each other's, for values that mean nothing where infeasible (ε of a target
    never reached). Returns how many points were drawn as infeasible / unconverged markers.
    """
    xs = np.asarray(x, float)
    ys = np.asarray(y, float)
    ok = np.asarray(feasible, bool)
    conv = np.ones(xs.shape, bool) if converged is None else np.asarray(converged, bool)
    good = ok & conv & np.isfinite(ys)
    line.setdefault("marker", "o")
    line.setdefault("ms", 3)
    (drawn,) = ax.plot(xs, np.where(good, ys, np.nan), **line)
    color = drawn.get_color()
    counts = {"infeasible": 0, "unconverged": 0}
    # an unconverged point is marked as such, whatever else its status says
    for kind, mask, style in (
        ("infeasible", ~ok & conv, INFEASIBLE),
        ("unconverged", ~conv, UNCONVERGED),
    ):
        if at_bottom:
            sel = mask
            if np.any(sel):
                ax.plot(
                    xs[sel],
                    np.full(int(sel.sum()), 0.03 + 0.04 * slot),
                    color=color,
                    transform=ax.get_xaxis_transform(),
                    clip_on=False,
                    **style,
                )
        else:
            sel = mask & np.isfinite(ys)
            if np.any(sel):
                ax.plot(xs[sel], ys[sel], color=color, **style)
        counts[kind] = int(np.sum(sel))
    return counts


def marker_legend(counts: Sequence[Mapping[str, int]], at_bottom: bool = False) -> list[Line2D]:
    """Legend handles explaining the markers :func:`gapped` drew (only those that occur)."""
    where = "not reachable: along the bottom" if at_bottom else "at its computed value"
    handles = []
    if any(c.get("infeasible") for c in counts):
        label = f"infeasible point ({where}, not joined)"
        handles.append(Line2D([], [], color="0.25", label=label, **INFEASIBLE))
    if any(c.get("unconverged") for c in counts):
        label = "not converged (not joined)"
        handles.append(Line2D([], [], color="0.25", label=label, **UNCONVERGED))
    return handles


def kinematics_figure(series: Sequence[Mapping[str, Any]]) -> Figure:
    """beta, phi and beta_dot against time, one curve per series, the stroke reversal marked.

    Each series maps ``t_s`` [s], ``beta_deg``, ``phi_deg`` [deg], ``beta_dot_deg_s`` [deg/s],
    ``frequency_hz`` [Hz], ``mu`` and optionally ``static`` (the ``hfwr kinematics`` records).
    """
    fig = Figure(figsize=(8.0, 8.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    panels = (
        ("beta_deg", r"flap angle $\beta$ [deg]"),
        ("phi_deg", r"pitch angle $\varphi$ [deg]"),
        ("beta_dot_deg_s", r"flap rate $\dot\beta$ [deg/s]"),
    )
    for i, rec in enumerate(series):
        f = float(rec["frequency_hz"])
        mu = float(rec["mu"])
        static = bool(rec.get("static", f == 0.0))
        label = "static wing (f = 0)" if static else f"f = {f:g} Hz, μ = {mu:g}"
        color = f"C{i % 10}"
        t = np.asarray(rec["t_s"], float)
        for ax, (key, _) in zip(axes, panels, strict=True):
            ax.plot(t, np.asarray(rec[key], float), color=color, label=label)
            if not static:
                ax.axvline(mu / f, color=color, linestyle="--", linewidth=0.8)
    for ax, (_, ylabel) in zip(axes, panels, strict=True):
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s] (t = 0: start of the upstroke)")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=4)
    axes[0].set_title("Wing kinematics (dashed: upstroke → downstroke at t = μ/f)")
    return fig


def plot_kinematics(series: Sequence[Mapping[str, Any]], path: PathLike) -> Path:
    """Save :func:`kinematics_figure` to ``path`` (atomically); returns the path."""
    return save_figure(kinematics_figure(series), path)


def _sci(x: float) -> str:
    """A Reynolds number to two figures, e.g. 1.3e4."""
    return f"{x:.2g}".replace("e+0", "e").replace("e+", "e")


def point_figure(op: OperatingPoint) -> Figure:
    """Angles beta, phi, beta* and alpha* (75 % span), the wing coefficients C_z, C_x and one
    wing's aerodynamic hinge moment about the pitch axis over one cycle of an operating point,
    against the phase t/T; the stroke reversal at t/T = mu marked, the Reynolds range met and
    the figure of merit in the title. Each panel's legend sits to its right, clear of the
    curves."""
    hinge = op.hinge_moment_nm
    n = 3 if hinge is None else 4
    fig = Figure(figsize=(9.0, 8.0 if n == 3 else 10.0), layout="constrained")
    axes = fig.subplots(n, 1, sharex=True)
    ax_ang, ax_aoa, ax_c = axes[:3]
    s = np.asarray(op.s, float)
    deg = np.degrees
    ax_ang.plot(s, deg(op.beta), label=r"flap $\beta$")
    ax_ang.plot(s, deg(op.phi), label=r"pitch $\varphi$")
    ax_ang.plot(s, deg(op.beta_star), label=r"inflow $\beta^*$" + "\n(75 % span)")
    ax_ang.set_ylabel("angle [deg]")
    ax_aoa.plot(s, deg(op.alpha), color="C3", label=r"$\alpha^*$ (75 % span)")
    ax_aoa.set_ylabel(r"angle of attack $\alpha^*$ [deg]")
    ax_c.plot(s, op.c_z, label=r"$C_z$")
    ax_c.plot(s, op.c_x, label=r"$C_x$")
    ax_c.set_ylabel("force coefficient [-]")
    if hinge is not None:
        axes[3].plot(s, np.asarray(hinge, float), color="C4", label="one wing,\nnose-up +")
        axes[3].axhline(0.0, color="k", lw=0.6)
        axes[3].set_ylabel("hinge moment [N m]")
    axes[-1].set_xlabel("phase t/T [-] (0: start of the upstroke)")
    for ax in axes:
        ax.axvline(op.mu, color="0.4", linestyle="--", linewidth=0.8, label=f"t/T = μ = {op.mu:g}")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    axes[-1].set_xlim(0.0, 1.0)
    lift = f"{op.lift_g:.1f} g" if np.isfinite(op.lift_g) else "undefined"
    title = f"P = {op.power_w:g} W, ϑ = {op.ratio:g}, μ = {op.mu:g}: lift {lift}"
    if np.isfinite(op.figure_of_merit):
        title += f", FM {op.figure_of_merit:.3f}"
    if np.isfinite(op.reynolds_max):
        title += f", Re {_sci(op.reynolds_min)}–{_sci(op.reynolds_max)}"
    if not op.feasible:
        title += f"\ninfeasible: {op.reason}"
    ax_ang.set_title(title)
    return fig


def plot_point(op: OperatingPoint, path: PathLike) -> Path:
    """Save :func:`point_figure` to ``path`` (atomically); returns the path."""
    return save_figure(point_figure(op), path)


def _mark_optimum(ax: Axes, ratio: float | None, value: float | None, color: str) -> None:
    if ratio is not None and value is not None:
        ax.plot([ratio], [value], marker="*", ms=11, color=color, mec="k", mew=0.6, ls="none")


def sweep_figure(ds: xr.Dataset, optimum: Sequence[Mapping[str, Any]] = ()) -> Figure:
    """After ``hfwr sweep``: lift [g], ε [g/W] and C_Z (Eq 23) against ϑ, a curve per power;
    a star at each power's refined optimum (max lift in the lift panel, max C_Z in the C_Z
    panel; it may lie off the grid's polyline); infeasible points as crosses, not joined."""
    fig = Figure(figsize=(7.5, 9.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    panels: tuple[tuple[str, str, str | None, str], ...] = (
        ("lift_g", "mean lift L̄ [g]", "ratio_max_lift", "lift_max_g"),
        ("efficiency_g_per_w", "ε = L̄/P [g/W] (P drawn)", None, ""),
        ("cz_mean", "C̄_Z (Eq 23) [-]", "ratio_max_cz", "cz_max"),
    )
    best = {float(o["power_w"]): o for o in optimum}
    counts = []
    for i, p in enumerate(ds["power"].values):
        d = ds.sel(power=p)
        color = f"C{i % 10}"
        for ax, (var, _, at, val) in zip(axes, panels, strict=True):
            counts.append(
                gapped(
                    ax,
                    d["ratio"],
                    d[var],
                    d["feasible"],
                    d["converged"],
                    color=color,
                    label=f"{p:g} W",
                )
            )
            o = best.get(float(p))
            if o is not None and at is not None:
                _mark_optimum(ax, o.get(at), o.get(val), color)
    for ax, (_, label, _, _) in zip(axes, panels, strict=True):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("hybrid ratio ϑ [-]")
    handles, _ = axes[0].get_legend_handles_labels()
    star = "refined optimum (between grid points)"
    handles += [Line2D([], [], color="0.25", marker="*", ms=10, ls="none", label=star)]
    handles += marker_legend(counts)
    fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize="small")
    axes[0].set_title(f"Sweep at constant power ({_reading(ds)})")
    return fig


def plot_sweep(ds: xr.Dataset, optimum: Sequence[Mapping[str, Any]], path: PathLike) -> Path:
    """Save :func:`sweep_figure` to ``path`` (atomically); returns the path."""
    return save_figure(sweep_figure(ds, optimum), path)


def efficiency_figure(ds: xr.Dataset, targets: Sequence[Mapping[str, Any]] = ()) -> Figure:
    """After ``hfwr efficiency``: ε [g/W] and the electrical power needed [W] against ϑ, a
    curve per lift target; a star at each target's best ratio; a target that cannot be reached
    at a ratio is a cross along the bottom of the panel."""
    fig = Figure(figsize=(7.5, 6.8), layout="constrained")
    ax_e, ax_p = fig.subplots(2, 1, sharex=True)
    best = {float(t["lift_g"]): t for t in targets}
    counts = []
    for i, lift in enumerate(ds["lift"].values):
        d = ds.sel(lift=lift)
        color = f"C{i % 10}"
        ok = d["feasible"].values.astype(bool)
        for ax, var in ((ax_e, "efficiency_g_per_w"), (ax_p, "power_electrical_w")):
            counts.append(
                gapped(
                    ax,
                    d["ratio"],
                    d[var],
                    ok,
                    color=color,
                    label=f"{lift:g} g",
                    at_bottom=True,
                    slot=i,
                )
            )
        t = best.get(float(lift))
        if t is not None and t.get("ratio_opt") is not None:
            _mark_optimum(ax_e, float(t["ratio_opt"]), t["efficiency_opt_g_per_w"], color)
    ax_e.set_ylabel("ε = L̄/P [g/W] (P drawn)")
    ax_p.set_ylabel("electrical power needed P [W]")
    for ax in (ax_e, ax_p):
        ax.grid(True, alpha=0.3)
    ax_p.set_xlabel("hybrid ratio ϑ [-]")
    handles, _ = ax_e.get_legend_handles_labels()
    handles += [Line2D([], [], color="0.25", marker="*", ms=10, ls="none", label="best ratio")]
    handles += marker_legend(counts, at_bottom=True)
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize="small")
    ax_e.set_title(f"Constant-lift efficiency, Eq 26 ({_reading(ds)})")
    return fig


def plot_efficiency(ds: xr.Dataset, targets: Sequence[Mapping[str, Any]], path: PathLike) -> Path:
    """Save :func:`efficiency_figure` to ``path`` (atomically); returns the path."""
    return save_figure(efficiency_figure(ds, targets), path)


def _reading(ds: xr.Dataset) -> str:
    """The reading a Dataset was solved under, in a few words."""
    import json

    r = json.loads(ds.attrs.get("readings_json", "{}"))
    return f"μ {r.get('mu_coupling', '?')}, motors {r.get('motor_model', '?')}"
