"""Figures at the edge of hfwr: wing kinematics and one operating point over a cycle.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot, no GUI backend, no
global state) and saved atomically through :func:`hfwr.output.io.save_figure`. Angles in degrees.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from hfwr.output.io import PathLike, save_figure
from hfwr.point import OperatingPoint

__all__ = [
    "kinematics_figure",
    "plot_kinematics",
    "plot_point",
    "point_figure",
]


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
    axes[0].legend(loc="best", fontsize="small")
    axes[0].set_title("Wing kinematics (dashed: upstroke → downstroke at t = μ/f)")
    return fig


def plot_kinematics(series: Sequence[Mapping[str, Any]], path: PathLike) -> Path:
    """Save :func:`kinematics_figure` to ``path`` (atomically); returns the path."""
    return save_figure(kinematics_figure(series), path)


def point_figure(op: OperatingPoint) -> Figure:
    """Angles beta, phi, beta* and alpha* (75 % span) and the wing coefficients C_z, C_x over one
    cycle of an operating point, against the phase t/T; the stroke reversal at t/T = mu marked."""
    fig = Figure(figsize=(8.0, 8.0), layout="constrained")
    ax_ang, ax_aoa, ax_c = fig.subplots(3, 1, sharex=True)
    s = np.asarray(op.s, float)
    deg = np.degrees
    ax_ang.plot(s, deg(op.beta), label=r"flap $\beta$")
    ax_ang.plot(s, deg(op.phi), label=r"pitch $\varphi$")
    ax_ang.plot(s, deg(op.beta_star), label=r"inflow $\beta^*$ (75 % span)")
    ax_ang.set_ylabel("angle [deg]")
    ax_aoa.plot(s, deg(op.alpha), color="C3", label=r"$\alpha^*$ (75 % span)")
    ax_aoa.set_ylabel(r"angle of attack $\alpha^*$ [deg]")
    ax_c.plot(s, op.c_z, label=r"$C_z$")
    ax_c.plot(s, op.c_x, label=r"$C_x$")
    ax_c.set_ylabel("force coefficient [-]")
    ax_c.set_xlabel("phase t/T [-] (0: start of the upstroke)")
    for ax in (ax_ang, ax_aoa, ax_c):
        ax.axvline(op.mu, color="0.4", linestyle="--", linewidth=0.8)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    ax_c.set_xlim(0.0, 1.0)
    lift = f"{op.lift_g:.1f} g" if np.isfinite(op.lift_g) else "undefined"
    title = f"P = {op.power_w:g} W, ϑ = {op.ratio:g}, μ = {op.mu:g}: lift {lift}"
    if not op.feasible:
        title += f"\ninfeasible: {op.reason}"
    ax_ang.set_title(title)
    return fig


def plot_point(op: OperatingPoint, path: PathLike) -> Path:
    """Save :func:`point_figure` to ``path`` (atomically); returns the path."""
    return save_figure(point_figure(op), path)
