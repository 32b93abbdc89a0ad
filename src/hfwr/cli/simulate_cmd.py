"""``hfwr simulate``: one operating point under the simulated wing dynamics (issue 14), with
the time histories of its limit cycle.

JSON: ``{"point": {mu, k_effective, frequency_hz, omega_rad_s, omega_ripple, lift_g,
efficiency_g_per_w, energy_balance_rel, periodic_residual, converged, rest_pitch_deg},
"history": {t_s, beta_deg, beta_dot_deg_s, crank_rate_rad_s, phi_deg, omega_rad_s, lift_n,
hinge_moment_nm, current_flap_a, current_rot_a}}``, each history a list over one cycle.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hfwr.cli.options import (
    ConfigOpt,
    JsonOpt,
    MotorModelOpt,
    QuietOpt,
    check_output,
    check_powers,
    with_dynamics,
    with_motor_model,
)
from hfwr.cli.render import Output, render, table

__all__ = ["simulate"]

_UNITS = {
    "mu": "",
    "k_effective": "",
    "frequency_hz": "Hz",
    "omega_rad_s": "rad/s",
    "omega_ripple": "",
    "lift_g": "g",
    "efficiency_g_per_w": "g/W",
    "energy_balance_rel": "",
    "periodic_residual": "",
    "converged": "",
    "rest_pitch_deg": "deg",
}


def _view(data: dict[str, Any]) -> list[Any]:
    pt = data["point"]
    rows = [(k, v, _UNITS.get(k, "")) for k, v in pt.items()]
    blocks: list[Any] = [table("Simulated limit cycle", ["quantity", "value", "unit"], rows)]
    if data.get("reason"):
        blocks.append(f"not feasible: {data['reason']}")
    return blocks


def simulate(
    power_w: Annotated[
        float, typer.Option("--power", "-p", help="Total electrical power P_total [W].")
    ],
    ratio: Annotated[float, typer.Option("--ratio", "-r", help="Hybrid ratio ϑ in [0, 1].")],
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Write a figure of the cycle's histories (PNG, PDF, SVG)."),
    ] = None,
    motor_model: MotorModelOpt = None,
    quiet: QuietOpt = False,
) -> None:
    """Simulate one point's wing dynamics to its limit cycle: μ, k, f, Ω and histories.

    The crank (DC flap motor), the passive pitch hinge between its stops and the rotor move
    under their own torques (readings.wing_dynamics = simulated, [dynamics]). JSON:
    {"point": {...}, "history": {...}}, each history a list over one cycle [SI, angles in
    degrees]. A point without a limit cycle is a valid answer (converged: false).
    """
    from hfwr.config import load_config
    from hfwr.dynamics.history import cycle_history, point_outputs
    from hfwr.point import evaluate_points
    from hfwr.readings import build_model

    cfg = with_dynamics(with_motor_model(load_config(config), motor_model), "simulated")
    check_output(plot, "--plot", figure=True)
    check_powers(cfg, [power_w])
    model = build_model(cfg)
    batch = evaluate_points(model, power_w, ratio, cfg.cycle.mu_fixed)
    history = cycle_history(batch)  # type: ignore[arg-type]
    data: dict[str, Any] = {"point": point_outputs(batch), "history": history}  # type: ignore[arg-type]
    written: list[Path] = []
    if plot is not None:
        from hfwr.output.simulated_figures import plot_cycle

        plot_cycle(history, plot, title=f"P = {power_w:g} W, ϑ = {ratio:g}")
        written.append(plot)
    reason = str(batch.reason[0])
    out = Output(data, view=lambda d: _view({**d, "reason": reason}), written=written)
    if reason and json_out and not quiet:  # the JSON's keys are fixed: the reason on stderr
        typer.echo(f"note: {reason}", err=True)
    render(out, json_out, quiet)
