"""design_report.html and the envelope figure of `hfwr report`
(:mod:`hfwr.output.rotor_report`).

The page answers first (best ratio per power and per lift target, with warnings), then shows
where the rotor can run and what sets Ω, the assumptions that drive the answer with how far
the answer moves when each changes, the figures, and the configuration (folded).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from hfwr.output.report_html import CSS, esc, figure_html, num, warnings_html
from hfwr.status import Status

if TYPE_CHECKING:
    import xarray as xr

    from hfwr.output.rotor_report import DesignRun

__all__ = ["envelope_figure", "render_design_html"]

_FEASIBLE_COLORS = {"torque": "#b9e3b9", "power": "#7cc67c", "dc": "#a6d8a6", "passive": "#d9f0d9"}
_OTHER_FEASIBLE = "#c8e8c8"
_INFEASIBLE_COLORS = ["#f4a7a0", "#f7c59f", "#e6b8e6", "#c7c7f0", "#f0e08a", "#bbbbbb"]


def envelope_figure(ds: xr.Dataset) -> Figure:
    """Power × ratio map: green where feasible (shade: what set Ω), one colour per limit where
    infeasible; each cell gives its lift [g] when the grid is small enough to read."""
    status = ds["status"].values.astype(int)
    closure = ds["closure"].values.astype(str)
    ok = status == Status.OK
    cats: list[tuple[str, str]] = []  # (label, colour)
    index = np.zeros(status.shape, int)
    for c in sorted(set(closure[ok].ravel())):
        cats.append((f"feasible, Ω set by {c}", _FEASIBLE_COLORS.get(c, _OTHER_FEASIBLE)))
        index[ok & (closure == c)] = len(cats) - 1
    for k, code in enumerate(sorted({int(s) for s in status.ravel()} - {int(Status.OK)})):
        label = Status(code).name.lower().replace("_", " ")
        cats.append((label, _INFEASIBLE_COLORS[k % len(_INFEASIBLE_COLORS)]))
        index[status == code] = len(cats) - 1
    powers, ratios = ds["power"].values, ds["ratio"].values
    fig = Figure(figsize=(8.0, 1.6 + 0.42 * len(powers)), layout="constrained")
    ax = fig.subplots()
    ax.imshow(
        index,
        cmap=ListedColormap([c for _, c in cats] or ["white"]),
        vmin=-0.5,
        vmax=max(len(cats), 1) - 0.5,
        aspect="auto",
        origin="lower",
    )
    if index.size <= 200:
        lift = ds["lift_g"].values
        for i in range(len(powers)):
            for j in range(len(ratios)):
                ax.text(j, i, f"{lift[i, j]:.3g}", ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(ratios)), [f"{r:g}" for r in ratios])
    ax.set_yticks(range(len(powers)), [f"{p:g}" for p in powers])
    ax.set_xlabel("hybrid ratio ϑ [-]")
    ax.set_ylabel("total power P [W]")
    ax.set_title("Where the rotor can run (numbers: lift [g]) and what limits it")
    handles = [Patch(facecolor=c, edgecolor="0.5", label=lab) for lab, c in cats]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=7)
    return fig


def _rows(cells: list[list[str]]) -> str:
    return "".join(
        "<tr>" + "".join(f"<td class='num'>{c}</td>" for c in row) + "</tr>" for row in cells
    )


def _answers(doc: dict[str, Any]) -> str:
    at_p = [
        [
            num(o["power_w"], "W"),
            num(o["ratio_max_lift"]) + (" !" if _warned(o, "ratio_max_lift") else ""),
            num(o["lift_max_g"], "g"),
            num(o["lift_gain_vs_rotor"]),
            num(o["ratio_max_cz"]) + (" !" if _warned(o, "ratio_max_cz") else ""),
            num(o["cz_max"]),
        ]
        for o in doc["at_power"]
    ]
    at_l = []
    for t in doc["at_lift"]:
        best = [p for p in t["points"] if p["ratio"] == t["ratio_opt"]]
        at_l.append(
            [
                num(t["lift_g"], "g"),
                num(t["ratio_opt"]) + (" !" if t.get("warnings") else ""),
                num(best[0]["power_electrical_w"] if best else None, "W"),
                num(t["efficiency_opt_g_per_w"], "g/W"),
                num(t["efficiency_rotor_g_per_w"], "g/W"),
                num(t["efficiency_ratio_vs_rotor"]),
            ]
        )
    what = {"ratio_max_lift": "lift optimum", "ratio_max_cz": "C̄_Z optimum"}
    items = [
        (("", what.get(w["of"], w["of"]), f"{o['power_w']:g} W"), w)
        for o in doc["at_power"]
        for w in o.get("warnings", [])
    ] + [
        (("", "ε optimum", f"{t['lift_g']:g} g"), w)
        for t in doc["at_lift"]
        for w in t.get("warnings", [])
    ]
    return (
        "<h3>At your powers: the ratio of most lift (and of the paper's C̄_Z criterion)</h3>"
        "<table><tr><th>P</th><th>ϑ of max lift</th><th>lift there</th><th>gain over ϑ = 0</th>"
        f"<th>ϑ of max C̄_Z</th><th>C̄_Z there</th></tr>{_rows(at_p)}</table>"
        "<h3>At your lift targets: the most efficient ratio (Eq 26)</h3>"
        "<table><tr><th>lift</th><th>best ϑ</th><th>power drawn</th><th>ε there</th>"
        f"<th>ε at ϑ = 0</th><th>gain</th></tr>{_rows(at_l)}</table>"
        "<p class='small'>ε = lift / electrical power drawn. ! : the optimum sits on a jump of the "
        "model or on an assumption, see below.</p>" + warnings_html(items)
    )


def _warned(row: dict[str, Any], of: str) -> bool:
    return any(w["of"] == of for w in row.get("warnings", []))


def _envelope(doc: dict[str, Any]) -> str:
    env = doc["envelope"]
    lim = "".join(
        f"<tr><td>{esc(x['limit'])}</td><td class='num'>{x['count']}</td><td>{esc(x['where'])}</td>"
        f"<td class='small'>{esc(x['example'])}</td></tr>"
        for x in env["limits"]
    )
    om = "".join(
        f"<tr><td>{esc(x['closure'])}</td><td>{esc(x['meaning'])}</td>"
        f"<td class='num'>{x['count']}</td><td>{esc(x['where'])}</td></tr>"
        for x in doc["omega"]
    )
    return (
        f"<p>{100 * env['feasible_share']:.0f} % of the swept points are feasible.</p>"
        + (
            "<table><tr><th>limit that binds</th><th>points</th><th>where</th><th>e.g.</th></tr>"
            f"{lim}</table>"
            if lim
            else "<p>No limit binds anywhere on the grid.</p>"
        )
        + "<h3>What sets Ω at the feasible points</h3>"
        f"<table><tr><th>closure</th><th>meaning</th><th>points</th><th>where</th></tr>{om}</table>"
    )


def _sensitivity(doc: dict[str, Any]) -> str:
    sens = doc["sensitivity"]
    if not sens:
        return "<p class='small'>Sensitivity runs were skipped (--no-sensitivity).</p>"
    lifts = list(sens[0]["at_lift"])
    head = "".join(f"<th>{esc(x)} g</th>" for x in lifts)
    rows = []
    for s in sens:
        cells = "".join(
            f"<td class='num'>ϑ {num(s['at_lift'][x]['ratio_opt'])} · "
            f"{num(s['at_lift'][x]['efficiency_opt_g_per_w'], 'g/W')} · "
            f"×{num(s['at_lift'][x]['efficiency_ratio_vs_rotor'])}</td>"
            for x in lifts
        )
        what = esc(s["assumption"]) + (
            f" <span class='small'>({esc(s['change'])})</span>" if s["change"] else ""
        )
        rows.append(f"<tr><td>{what}</td>{cells}</tr>")
    return (
        "<p>The best ratio · its ε · the gain over ϑ = 0 at each lift target, as configured and "
        "with one assumption changed at a time:</p>"
        f"<table><tr><th>assumption</th>{head}</tr>{''.join(rows)}</table>"
    )


def render_design_html(run: DesignRun, out: Path) -> str:
    """The design report page of ``run`` (its figures read from ``out``)."""
    doc = run.doc
    figs = "".join(
        figure_html(out / f"{stem}.png", cap, open_=True)
        for stem, cap in (
            ("design_sweep", "Lift, ε and C̄_Z against ϑ at your powers"),
            ("design_efficiency", "ε and the power needed against ϑ at your lift targets"),
            ("design_envelope", "The feasible envelope: where the rotor can run"),
        )
    )
    assumptions = "".join(
        f"<tr><td>{esc(a['topic'])}</td><td>{esc(a['text'])}</td><td>{esc(a['drives'])}</td></tr>"
        for a in doc["assumptions"]
    )
    cfg_json = esc(json.dumps(doc["configuration"], indent=2))
    powers = esc(", ".join(f"{p:g}" for p in doc["powers"]))
    lifts = esc(", ".join(f"{x:g}" for x in doc["lifts"]))
    rules = f"μ rule of the sweep: {doc['mu_rule']}; of Eq 26: {doc['efficiency_mu_rule']}."
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>hfwr design report — {esc(doc["config"])}</title>
<style>{CSS}</style></head><body>
<h1>Design report — {esc(doc["config"])}</h1>
<p class="meta">hfwr {esc(doc["version"])} · powers {powers} W · lift targets {lifts} g ·
{len(doc["ratios"])} ratios ·
{run.seconds:.1f} s</p>
<h2>The answer</h2>{_answers(doc)}
<h2>The feasible envelope</h2>{_envelope(doc)}
<h2>The assumptions that drive the answer</h2>{_sensitivity(doc)}
<table><tr><th>assumption</th><th>as used here</th><th>moves</th></tr>{assumptions}</table>
<p class="small">{esc(rules)}</p>
<h2>Figures</h2>{figs}
<h2>Configuration used</h2>
<details><summary>the configuration (JSON)</summary><pre>{cfg_json}</pre></details>
</body></html>
"""
