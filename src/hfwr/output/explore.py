"""``explore.html``: one self-contained interactive page over a precomputed sweep (Bokeh).

Sliders choose the total power and the design case; four panels show lift [g], efficiency
epsilon = L/P [g/W] (Eq 26), Eq 25's mu and the rotation speed Omega [rad/s] against the hybrid
ratio, with the values and units on hover (an infeasible point is a gap in the curves and
shows its reason). BokehJS is inlined (``bokeh.resources.INLINE``): the file needs no server
and no network, and opens offline.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr.output.io import atomic_write_text

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["PANELS", "explore_data", "explore_html", "write_explore"]

PANELS = (
    ("lift_g", "lift L [g]", "{0.00} g"),
    ("efficiency_g_per_w", "efficiency ε = L/P [g/W]", "{0.000} g/W"),
    ("mu", "upstroke fraction μ (Eq 25) [-]", "{0.000}"),
    ("omega_rad_s", "rotation speed Ω [rad/s]", "{0.0} rad/s"),
)
"""(sweep variable, axis label with unit, hover format with unit) of each panel."""


def _case_label(case: dict[str, Any]) -> str:
    return (
        ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in case.items())
        or "the configuration as given"
    )


def explore_data(ds: xr.Dataset, cases: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The page's data: per case and power index the curves over the ratio (None where
    infeasible) and the reason of each point."""
    ratios = [float(r) for r in ds["ratio"].values]
    powers = [float(p) for p in ds["power"].values]
    with_case = "case" in ds.dims
    series: list[list[dict[str, Any]]] = []
    for ci in range(len(cases)):
        part = ds.isel(case=ci) if with_case else ds
        rows = []
        for pi in range(len(powers)):
            at = part.isel(power=pi)
            feas = at["feasible"].values.astype(bool)
            rec: dict[str, Any] = {"ratio": ratios}
            for key, _, _ in PANELS:
                vals = at[key].values.astype(float)
                rec[key] = [
                    float(v) if f and np.isfinite(v) else None
                    for v, f in zip(vals, feas, strict=True)
                ]
            rec["reason"] = [str(r) or "feasible" for r in at["reason"].values]
            rows.append(rec)
        series.append(rows)
    return {"powers": powers, "cases": [_case_label(c) for c in cases], "series": series}


_JS = """
const ci = Math.min(case_slider.value, data.cases.length - 1);
const pi = power_slider.value;
const s = data.series[ci][pi];
const out = {ratio: s.ratio, reason: s.reason};
for (const k of keys) { out[k] = s[k].map(v => (v === null ? NaN : v)); }
source.data = out;
power_slider.title = "total power P = " + data.powers[pi] + " W";
case_slider.title = "design case " + (ci + 1) + " of " + data.cases.length + ": " + data.cases[ci];
"""


def explore_html(data: dict[str, Any], title: str = "hfwr explore") -> str:
    """The page as HTML text, BokehJS inlined."""
    from bokeh.embed import file_html
    from bokeh.layouts import column, gridplot
    from bokeh.models import ColumnDataSource, CustomJS, HoverTool
    from bokeh.models.widgets import Div, Slider
    from bokeh.plotting import figure
    from bokeh.resources import INLINE

    keys = [k for k, _, _ in PANELS]
    first = data["series"][0][0]
    source = ColumnDataSource(
        name="curves",
        data={
            "ratio": first["ratio"],
            "reason": first["reason"],
            **{k: [np.nan if v is None else v for v in first[k]] for k in keys},
        },
    )
    figs: list[Any] = []
    for key, label, fmt in PANELS:
        fig = figure(
            width=460,
            height=300,
            x_axis_label="hybrid ratio ϑ [-]",
            y_axis_label=label,
            tools="pan,wheel_zoom,box_zoom,reset,save",
        )
        fig.line("ratio", key, source=source, line_width=2)
        dots = fig.scatter("ratio", key, source=source, size=6)
        fig.add_tools(
            HoverTool(
                renderers=[dots],
                tooltips=[
                    ("ϑ", "@ratio{0.00}"),
                    (label.split(" [")[0], f"@{key}{fmt}"),
                    ("point", "@reason"),
                ],
            )
        )
        figs.append(fig)
    n_p, n_c = len(data["powers"]), len(data["cases"])
    power_slider = Slider(
        start=0,
        end=max(n_p - 1, 1),
        value=0,
        step=1,
        title=f"total power P = {data['powers'][0]:g} W",
        disabled=n_p < 2,
        width=600,
        show_value=False,
        name="power_slider",
    )
    case_slider = Slider(
        start=0,
        end=max(n_c - 1, 1),
        value=0,
        step=1,
        title=f"design case 1 of {n_c}: {data['cases'][0]}",
        disabled=n_c < 2,
        width=600,
        show_value=False,
        name="case_slider",
    )
    cb = CustomJS(
        args={
            "source": source,
            "power_slider": power_slider,
            "case_slider": case_slider,
            "keys": keys,
            "data": json.loads(json.dumps(data)),
        },
        code=_JS,
    )
    power_slider.js_on_change("value", cb)
    case_slider.js_on_change("value", cb)
    head = Div(
        text=f"<h2>{title}</h2><p>A precomputed sweep: {n_c} design case(s) × {n_p} "
        f"powers × {len(first['ratio'])} ratios. Gaps are infeasible points (hover a "
        "point for its reason). Made by <code>hfwr explore</code>.</p>",
        width=920,
    )
    page = column(head, power_slider, case_slider, gridplot(figs, ncols=2))
    return str(file_html(page, INLINE, title))


def write_explore(
    ds: xr.Dataset, cases: Sequence[dict[str, Any]], path: Path, title: str = "hfwr explore"
) -> Path:
    """Write the page to ``path`` atomically."""
    return atomic_write_text(path, explore_html(explore_data(ds, cases), title))
