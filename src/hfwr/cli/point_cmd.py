"""``hfwr point``: operating points solved one by one (throttles, f, Ω, v_i, coefficients, lift).

One value per option gives the single-point JSON object and the long quantity table; lists or
ranges give every combination, as ``{"points": [...]}`` and one table row per point.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import (
    MAX_POINTS,
    ConfigOpt,
    CsvOpt,
    DynamicsOpt,
    JsonOpt,
    MaxPointsOpt,
    MotorModelOpt,
    QuietOpt,
    check_count,
    check_output,
    check_powers,
    with_dynamics,
    with_motor_model,
)
from hfwr.cli.render import Column, Csv, Output, notes_lines, render, table

if TYPE_CHECKING:
    from hfwr.point import OperatingPoint

__all__ = ["POINTS_COLUMNS", "point"]

_EXTRA_UNITS = {
    "power_w": ("W", "total electrical power P_total (sets the throttles)"),
    "ratio": ("1", "hybrid ratio ϑ"),
    "mechanical_power_w": ("W", "rotation shaft power plus flapping power into the air"),
    "mu": ("1", "upstroke fraction: kinematics and Eq 23's weight (the μ rule below)"),
}

_TEXT_KEYS = ("reason", "mu_rule", "efficiency_power")
"""Keys printed as lines under the table, not as table cells (long text)."""

POINTS_COLUMNS = (
    ("power_w", "P [W]"),
    ("ratio", "ϑ"),
    ("mu", "μ"),
    ("frequency_hz", "f [Hz]"),
    ("omega_rad_s", "Ω [rad/s]"),
    ("cz_mean", "C_Z"),
    ("lift_g", "lift [g]"),
    ("efficiency_g_per_w", "ε [g/W]"),
    ("feasible", "ok"),
)
"""The columns of the table of several points: (JSON key, header)."""


def _one_view(summary: dict[str, Any]) -> list[Any]:
    from hfwr.analysis.variables import VARIABLES

    units = {**VARIABLES, **_EXTRA_UNITS}
    rows = []
    for key, value in summary.items():
        if key in _TEXT_KEYS:
            continue
        unit, meaning = units.get(key, ("", ""))
        rows.append((key, value, "" if unit == "1" else unit, meaning))
    title = (
        f"Operating point: P = {summary['power_w']:g} W, ϑ = {summary['ratio']:g}, "
        f"μ = {summary['mu']:g}"
    )
    columns: list[Column] = ["quantity", {"header": "value", "justify": "right"}, "unit", "meaning"]
    blocks: list[Any] = [table(title, columns, rows, left=4)]
    if not summary["feasible"]:
        blocks.append(f"infeasible: {summary['reason']}")
    blocks.append(f"ε = lift_g / power_electrical_w ({summary['efficiency_power']})")
    blocks.append(notes_lines(f"μ rule: {summary['mu_rule']}"))
    return blocks


def _many_view(data: dict[str, Any]) -> list[Any]:
    points = data["points"]
    rows = [[p[key] for key, _ in POINTS_COLUMNS] for p in points]
    blocks: list[Any] = [
        table(f"{len(points)} operating points", [h for _, h in POINTS_COLUMNS], rows, left=0)
    ]
    for p in points:
        if not p["feasible"]:
            where = f"P = {p['power_w']:g} W, ϑ = {p['ratio']:g}"
            blocks.append(f"infeasible at {where}: {p['reason']}")
    blocks += [notes_lines(f"μ rule: {r}") for r in dict.fromkeys(p["mu_rule"] for p in points)]
    return blocks


def point(
    power_w: Annotated[
        str,
        typer.Option(
            "--power",
            "--powers",
            "-p",
            help="Total electrical power P_total [W]: a number, a comma list or start:stop:step.",
        ),
    ],
    ratio: Annotated[
        str,
        typer.Option(
            "--ratio",
            "--ratios",
            "-r",
            help="Hybrid ratio ϑ in [0, 1]: a number, a comma list or start:stop:step.",
        ),
    ],
    mu: Annotated[
        str | None,
        typer.Option(
            "--mu",
            help="Upstroke fraction μ in (0, 1): a number or a list (default: cycle.mu_fixed).",
        ),
    ] = None,
    omega: Annotated[
        str | None,
        typer.Option(
            "--omega",
            help="Prescribed rotation speed Ω [rad/s]: a number or a list (default: solved).",
        ),
    ] = None,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Write a figure of one cycle (e.g. PNG; one point only)."),
    ] = None,
    motor_model: MotorModelOpt = None,
    dynamics: DynamicsOpt = None,
    quiet: QuietOpt = False,
    max_points: MaxPointsOpt = MAX_POINTS,
    csv_path: CsvOpt = None,
) -> None:
    """Solve operating points: Ω, f, v_i, coefficients, lift, ε.

    Throttles, flapping frequency f [Hz], rotation speed Ω [rad/s], induced velocity v_i
    [m/s], force coefficients, lift [g] and efficiency ε [g/W] per point.
    Lists or ranges give one point per combination of the values. JSON: the point's object
    when one point is asked, else {"points": [one object per point]}, power varying
    slowest. An infeasible point is a valid answer (feasible: false, with a reason; exit 0).
    ε divides by the electrical power drawn (power_electrical_w). A point runs at its own μ,
    which is also Eq 23's weight; a sweep gets μ from Eq 25 instead (mu_rule says which).
    """
    from hfwr.cli.values import combinations, values
    from hfwr.config import load_config
    from hfwr.errors import InputError
    from hfwr.output.caveats import point_mu_rule
    from hfwr.point import operating_point

    cfg = with_dynamics(with_motor_model(load_config(config), motor_model), dynamics)
    hint = "; pass --max-points N to allow more"
    options = [
        values(power_w, "--power", limit=max_points, hint=hint),
        values(ratio, "--ratio", limit=max_points, hint=hint),
    ]
    if mu is not None:
        options.append(values(mu, "--mu", limit=max_points, hint=hint))
    if omega is not None:
        options.append(values(omega, "--omega", limit=max_points, hint=hint))
    check_output(plot, "--plot", figure=True)
    check_output(csv_path, "--csv")
    check_powers(cfg, options[0].numbers)
    total = 1
    for o in options:
        total *= len(o.numbers)
    check_count(total, max_points, "--power × --ratio (× --mu × --omega)")
    combos = combinations(*options)
    several = any(o.is_list for o in options)
    if plot is not None and len(combos) > 1:
        raise InputError(f"--plot draws one point: {len(combos)} points were asked")
    ops: list[OperatingPoint] = []
    for combo in combos:
        given = dict(zip([o.option for o in options], combo, strict=True))
        p, r = given["--power"], given["--ratio"]
        ops.append(operating_point(cfg, p, r, given.get("--mu"), given.get("--omega")))
    written: list[Path] = []
    if plot is not None:
        from hfwr.output.plots import plot_point

        plot_point(ops[0], plot)
        written.append(plot)
    summaries = []
    for op, combo in zip(ops, combos, strict=True):
        given = dict(zip([o.option for o in options], combo, strict=True))
        summaries.append({**op.summary(), "mu_rule": point_mu_rule(cfg, given.get("--mu"))})
    csv_out = None
    if csv_path is not None:
        header = list(summaries[0])
        csv_out = Csv(csv_path, header, [[s[k] for k in header] for s in summaries])
    if several:
        out = Output({"points": summaries}, view=_many_view, written=written, csv=csv_out)
    else:
        out = Output(summaries[0], view=_one_view, written=written, csv=csv_out)
    render(out, json_out, quiet)
