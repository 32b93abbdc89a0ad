"""``hfwr power``: the power split between the flap and rotation motors (Eqs 17-22).

This command evaluates a few closed forms and must answer at once: it imports
:mod:`hfwr.physics.power` (numpy only) and the configuration, nothing of the aerodynamic model.
"""

from __future__ import annotations

from typing import Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, QuietOpt, check_powers
from hfwr.cli.render import Output, render, table

__all__ = ["POWER_KEYS", "POWER_UNITS", "power"]

POWER_KEYS = (
    "power_w",
    "ratio",
    "throttle_input",
    "throttle_flap",
    "throttle_rot",
    "frequency_hz",
    "torque_nm",
    "power_flap_w",
    "power_rot_w",
    "feasible",
    "reason",
)
"""The keys of each JSON record (a contract)."""

POWER_UNITS = {
    "power_w": "W",
    "ratio": "",
    "throttle_input": "%",
    "throttle_flap": "%",
    "throttle_rot": "%",
    "frequency_hz": "Hz",
    "torque_nm": "N m",
    "power_flap_w": "W",
    "power_rot_w": "W",
    "feasible": "",
    "reason": "",
}
"""The unit of each key of ``hfwr power``'s JSON record ("" for a pure number)."""


def _view(title: str, data: dict[str, Any] | list[dict[str, Any]]) -> list[Any]:
    records = data if isinstance(data, list) else [data]
    values = [f"#{i + 1}" for i in range(len(records))] if len(records) > 1 else ["value"]
    rows = [(key, POWER_UNITS[key], *(rec[key] for rec in records)) for key in POWER_KEYS]
    return [table(title, ["quantity", "unit", *values], rows, left=2)]


def power(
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
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Split a total power between the two motors (Eqs 17-22).

    Throttles, flapping frequency, rotor torque and feasibility per motor.
    Lists of equal length are paired; a single value is used for every entry of the other
    list. JSON: one object for one value each, else a list of objects.
    """
    from hfwr.cli.values import paired, values
    from hfwr.config import load_config
    from hfwr.physics.power import split_power

    cfg = load_config(config)
    pv, rv = values(power_w, "--power"), values(ratio, "--ratio")
    p, r = paired(pv, rv)
    check_powers(cfg, p)
    sp = split_power(p, r, cfg.motors)
    records = [{k: getattr(sp, k)[i] for k in POWER_KEYS} for i in range(p.size)]
    data = records if (pv.is_list or rv.is_list) else records[0]
    title = f"Power split ({cfg.name})"
    render(Output(data, view=lambda d: _view(title, d)), json_out, quiet)
