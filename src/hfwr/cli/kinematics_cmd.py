"""``hfwr kinematics``: flap angle β, flap rate β̇ and pitch φ over one period (Eqs 3-12)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hfwr.cli.options import ConfigOpt, JsonOpt, QuietOpt, check_output
from hfwr.cli.render import Output, render, table

if TYPE_CHECKING:
    from hfwr.config import Config

__all__ = ["MAX_SAMPLES", "kinematics"]

MAX_SAMPLES = 1_000_000
"""The most samples of one command, over all its series (about 5 s of work, 200 MB of JSON)."""
SERIES = ("t_s", "beta_deg", "beta_dot_deg_s", "phi_deg")

_SUMMARY = (
    ("frequency f", "Hz", lambda rec: rec["frequency_hz"]),
    ("upstroke fraction μ", "", lambda rec: rec["mu"]),
    ("stepping fraction k", "", lambda rec: rec["k"]),
    ("time window", "s", lambda rec: rec["t_s"][-1]),
    ("flap β min", "deg", lambda rec: rec["beta_deg"].min()),
    ("flap β max", "deg", lambda rec: rec["beta_deg"].max()),
    ("pitch φ min", "deg", lambda rec: rec["phi_deg"].min()),
    ("pitch φ max", "deg", lambda rec: rec["phi_deg"].max()),
    ("flap rate |β̇| max", "deg/s", lambda rec: abs(rec["beta_dot_deg_s"]).max()),
)


def _record(cfg: Config, f: float, mu: float, k: float, n: int) -> dict[str, Any]:
    """One period sampled at n instants, t = 0 at the start of the upstroke, t_s[-1] = T
    (where the phase wraps to 0); a static wing (f = 0) over a 1 s window."""
    import numpy as np

    from hfwr.readings import wing_motion

    static = f == 0.0
    period = 1.0 if static else 1.0 / f
    t = np.linspace(0.0, period, n)
    s = np.linspace(0.0, 1.0, n) % 1.0
    wm = wing_motion(cfg, f, mu, s, k=k)
    return {
        "frequency_hz": f,
        "mu": mu,
        "k": k,
        "t_s": t,
        "beta_deg": np.degrees(wm.beta),
        "beta_dot_deg_s": np.degrees(wm.beta_dot),
        "phi_deg": np.degrees(wm.phi),
        "static": static,
    }


def _view(title: str, data: Any) -> list[Any]:
    records = data if isinstance(data, list) else [data]
    values = [f"#{i + 1}" for i in range(len(records))] if len(records) > 1 else ["value"]
    rows = [(label, unit, *(get(rec) for rec in records)) for label, unit, get in _SUMMARY]
    blocks: list[Any] = [table(title, ["quantity", "unit", *values], rows, left=2)]
    if any(rec["static"] for rec in records):
        blocks.append("f = 0: a static wing, shown over a 1 s window.")
    return blocks


def _csv_rows(records: list[dict[str, Any]], is_list: bool, samples: int) -> Iterator[Any]:
    """The CSV rows, one record after the other (columns made Python lists once)."""
    for rec in records:
        columns = [rec[c].tolist() for c in SERIES]
        if is_list:
            columns = [[rec["frequency_hz"]] * samples, [rec["mu"]] * samples, *columns]
        yield from zip(*columns, strict=True)


def kinematics(
    frequency: Annotated[
        str,
        typer.Option(
            "--frequency",
            "--frequencies",
            "-f",
            help="Flapping frequency f [Hz] >= 0: a number, a comma list or start:stop:step.",
        ),
    ],
    mu: Annotated[
        str | None,
        typer.Option(
            "--mu",
            help="Upstroke fraction μ in (0, 1): a number, a comma list or start:stop:step "
            "(default: cycle.mu_fixed).",
        ),
    ] = None,
    k: Annotated[
        float | None,
        typer.Option("--k", help="Pitch stepping fraction k in [0, 1] (default: pitch.k)."),
    ] = None,
    samples: Annotated[
        int,
        typer.Option(
            "--samples",
            "-n",
            help="Samples over one period, 2 to 1000000 (over all series together).",
        ),
    ] = 201,
    config: ConfigOpt = None,
    json_out: JsonOpt = False,
    csv_path: Annotated[
        Path | None,
        typer.Option(
            "--csv",
            help="Write t_s [s], beta_deg [deg], beta_dot_deg_s [deg/s], phi_deg [deg] to this "
            "CSV.",
        ),
    ] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Write a figure of β, φ, β̇ (e.g. PNG).")
    ] = None,
    quiet: QuietOpt = False,
) -> None:
    """Wing kinematics over one period: β, β̇ and φ (Eqs 3-12).

    Flap angle β, flap rate β̇ and pitch φ; angles in degrees [deg], rates in [deg/s], time in [s].
    Lists of --frequency and --mu of equal length are paired; a single value is used for
    every entry of the other. JSON: one object for one value each, else a list of objects.
    """
    import numpy as np

    from hfwr.cli.values import paired, values
    from hfwr.config import load_config
    from hfwr.errors import InputError
    from hfwr.physics.kinematics import check_mu

    cfg = load_config(config)
    fv = values(frequency, "--frequency")
    mv = values(mu, "--mu", default=cfg.cycle.mu_fixed)
    f_arr, mu_arr = paired(fv, mv)
    if np.any(f_arr < 0.0):
        raise InputError(
            f"--frequency = {f_arr[f_arr < 0][0]:g} Hz: the flapping frequency must be >= 0 Hz"
        )
    check_mu(mu_arr)
    kk = cfg.pitch.k if k is None else float(k)
    if not (math.isfinite(kk) and 0.0 <= kk <= 1.0):
        raise InputError(f"--k = {kk:g}: the pitch stepping fraction must be in [0, 1]")
    if not 2 <= samples <= MAX_SAMPLES:
        raise InputError(f"--samples = {samples}: the number of samples must be in [2, 1000000]")
    if samples * f_arr.size > MAX_SAMPLES:
        raise InputError(
            f"--samples = {samples} for {f_arr.size} series: at most {MAX_SAMPLES:,} samples in "
            "all (--samples × the number of --frequency/--mu values)"
        )
    check_output(csv_path, "--csv")
    check_output(plot, "--plot", figure=True)
    records = [
        _record(cfg, float(f), float(m), kk, samples) for f, m in zip(f_arr, mu_arr, strict=True)
    ]
    is_list = fv.is_list or mv.is_list
    written: list[Path] = []
    if csv_path is not None:
        from hfwr.output.io import write_csv

        header = ["frequency_hz", "mu", *SERIES] if is_list else list(SERIES)
        written.append(write_csv(csv_path, header, _csv_rows(records, is_list, samples)))
    if plot is not None:
        from hfwr.output.plots import plot_kinematics

        written.append(plot_kinematics(records, plot))
    title = f"Wing kinematics ({cfg.name}), {samples} samples per series"
    out = Output(
        records if is_list else records[0],
        view=lambda d: _view(title, d),
        notes=["The time series: --json or --csv FILE."],
        written=written,
    )
    render(out, json_out, quiet)
