"""Data and figures of the simulated wing dynamics (issue 14) for ``hfwr simulate`` and the
report: one cycle's histories, mu against the hybrid ratio (Eq 25 next to the simulated mu),
and the simulated counterpart of the paper's Fig 14 (flap and pitch over one cycle).

Figures are built on :class:`matplotlib.figure.Figure` (no pyplot) and saved atomically
(:func:`hfwr.output.io.save_figure`). The lead wires :func:`mu_against_ratio` and
:func:`fig14_simulated` into ``hfwr reproduce`` (see the issue-14 report).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from hfwr.config import Config
from hfwr.output.io import PathLike, save_figure

__all__ = [
    "cycle_figure",
    "fig14_simulated",
    "fig14_simulated_data",
    "mu_against_ratio",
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


def mu_ratio_figure(data: Mapping[str, Sequence[Any]]) -> Figure:
    """mu against the hybrid ratio: Eq 25 next to the simulated mu (a standing crank has no
    strokes and no mu), and the simulated k on a second axis."""
    fig = Figure(figsize=(7.0, 4.5), layout="constrained")
    ax = fig.subplots()
    r = np.asarray(data["ratio"], float)
    ax.plot(r, np.asarray(data["mu_eq25"], float), "o-", label="Eq 25 (prescribed, one pass)")
    mu_s = np.array([np.nan if v is None else v for v in data["mu_simulated"]], float)
    ax.plot(r, mu_s, "s-", label="simulated limit cycle")
    ax.set_xlabel(r"hybrid ratio $\vartheta$")
    ax.set_ylabel(r"upstroke fraction $\mu$")
    ax2 = ax.twinx()
    ax2.plot(r, np.asarray(data["k_effective"], float), "^:", color="C2", label="simulated k")
    ax2.set_ylabel("k (share of the cycle on a stop)")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    ax.set_title(f"μ against ϑ at {data['power_w'][0]:g} W")
    return fig


def fig14_simulated_data(cfg: Config, power_w: float = 15.0, ratio: float = 0.7) -> dict[str, Any]:
    """The simulated counterpart of Fig 14: one point's cycle histories and its outputs."""
    from hfwr.dynamics.history import cycle_history, point_outputs
    from hfwr.point import evaluate_points
    from hfwr.readings import build_model

    model = build_model(cfg.with_updates({"readings.wing_dynamics": "simulated"}))
    b = evaluate_points(model, power_w, ratio, cfg.cycle.mu_fixed)
    return {
        "power_w": power_w,
        "ratio": ratio,
        "point": point_outputs(b),  # type: ignore[arg-type]
        "history": cycle_history(b),  # type: ignore[arg-type]
    }


def fig14_simulated(data: Mapping[str, Any]) -> Figure:
    """beta, phi and beta_dot over the simulated cycle against t/T (the paper's Fig 14 axes),
    the stroke reversal marked."""
    h = data["history"]
    t = np.asarray(h["t_s"], float)
    period = t[-1] + (t[-1] - t[-2]) if t.size > 1 else 1.0
    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, key, label in zip(
        axes,
        ("beta_deg", "phi_deg", "beta_dot_deg_s"),
        (r"$\beta$ [deg]", r"$\varphi$ [deg]", r"$\dot\beta$ [deg/s]"),
        strict=True,
    ):
        ax.plot(t / period, np.asarray(h[key], float))
        ax.set_ylabel(label)
        mu = data["point"]["mu"]
        if mu is not None:
            ax.axvline(mu, color="k", linestyle="--", linewidth=0.8)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t / T")
    pt = data["point"]
    axes[0].set_title(
        f"Simulated wing kinematics (Fig 14 counterpart): P = {data['power_w']:g} W, "
        f"ϑ = {data['ratio']:g}, f = {pt['frequency_hz'] or 0:.3g} Hz, μ = {pt['mu'] or 0:.3g}, "
        f"k = {pt['k_effective'] or 0:.3g}"
    )
    return fig
