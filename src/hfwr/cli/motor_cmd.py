"""``hfwr motor``: the DC motor model (QPROP motor1 with source and gear stages)."""

from __future__ import annotations

from typing import Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, QuietOpt
from hfwr.cli.render import Output, render, table

__all__ = ["motor"]

_SUFFIX_UNITS = (("_rad_s", "rad/s"), ("_nm", "N m"), ("_w", "W"), ("_a", "A"), ("_v", "V"))


def _unit(key: str) -> str:
    if key == "throttle":
        return "%"
    return next((unit for suffix, unit in _SUFFIX_UNITS if key.endswith(suffix)), "")


def _view(title: str, data: Any) -> list[Any]:
    records = data if isinstance(data, list) else [data]
    values = [f"#{i + 1}" for i in range(len(records))] if len(records) > 1 else ["value"]
    rows = [(key, _unit(key), *(rec[key] for rec in records)) for key in records[0]]
    return [table(title, ["quantity", "unit", *values], rows, left=2)]


def motor(
    throttle: Annotated[
        str,
        typer.Option(
            "--throttle",
            help="Throttle Thr [%], 0-100: a number, a comma list or start:stop:step. The PWM "
            "duty is D0 + (1 - D0) Thr/100 (0 at Thr = 0), D0 = motor.duty_offset.",
        ),
    ],
    load_torque: Annotated[
        str | None,
        typer.Option(
            "--load-torque", help="Load torque at the gear output [N m]: a number or a list."
        ),
    ] = None,
    omega: Annotated[
        str | None,
        typer.Option("--omega", help="Speed at the gear output [rad/s]: a number or a list."),
    ] = None,
    which: Annotated[
        str, typer.Option("--motor", help="Which motor: rotation (rotor gear) or flap (crank).")
    ] = "rotation",
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """DC motor model: current, voltage, speed, powers and losses.

    QPROP motor1 with source and gear stages (docs/motor.md).
    Give exactly one load, --load-torque or --omega. Lists of equal length are paired with
    the throttles; a single value is used for every entry of the other. The JSON has the
    throttle in % ('throttle') and the PWM duty it gives ('duty'): one object for one value
    each, else a list of objects.
    """
    from hfwr.cli.values import paired, values
    from hfwr.config import load_config
    from hfwr.errors import InputError
    from hfwr.physics.motor import motors_from_config, operate, state_as_dict

    cfg = load_config(config)
    motors = motors_from_config(cfg.motor)
    if which not in motors:
        raise InputError(f"--motor = {which!r}: allowed values are rotation, flap")
    if (load_torque is None) == (omega is None):
        raise InputError("give exactly one of --load-torque NM or --omega RAD_S")
    tv = values(throttle, "--throttle")
    lv = values(load_torque, "--load-torque") if load_torque is not None else None
    ov = values(omega, "--omega") if omega is not None else None
    load = lv if lv is not None else ov
    assert load is not None
    thr, q = paired(tv, load)
    if tv.is_list or load.is_list:
        kw = {"load_torque_nm": q} if lv is not None else {"omega_rad_s": q}
        columns = state_as_dict(operate(motors[which], thr, **kw))
        data: Any = [{k: v[i] for k, v in columns.items()} for i in range(thr.size)]
        title = f"{which} motor"
    else:
        key = "load_torque_nm" if lv is not None else "omega_rad_s"
        one: dict[str, float] = {key: float(q[0])}
        data = state_as_dict(operate(motors[which], float(thr[0]), **one))
        title = f"{which} motor at {float(thr[0]):g} % throttle"
    render(Output(data, view=lambda d: _view(title, d)), json_out, quiet)
