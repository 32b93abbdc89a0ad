"""report.html: a self-contained page of the claims, the figures, the assumptions and the
configuration of an `hfwr reproduce` run."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import Any

from hfwr.output.claims import compact, fmt_value
from hfwr.output.runs import ReadingResult
from hfwr.readings import resolve_readings

__all__ = ["ASSUMPTIONS", "FIGURES", "decomposition_sentences", "render_html"]

ASSUMPTIONS = [
    "Wing geometry (the paper gives none): 2 wings, span 0.15 m, chord 0.055 m, flap-hinge offset 0.03 m, the group's test platform.",
    "C_L, C_D: Dickinson, Lehmann & Sane (1999) quasi-steady fit, extended odd in α (the paper's digital-twin polar [39] is not published).",
    "Rotation speed: torque balance of the Eq 18 torque against the cycle-mean aerodynamic torque, capped so that shaft power ≤ η·P_rot (η = 1).",
    "Induced velocity: uniform momentum theory over the disc π(e + span)² (the paper does not say how v_i is obtained).",
    "A static wing (ϑ = 0) sits at the stroke bottom β(0) and on the φ_min stop; every 'gain over ϑ = 0' is measured against it.",
    "Kinematics: the periodic reading of Eqs 3–4 (the printed form is not periodic unless μ = 0.5); Eq 10 uses ΔT_down.",
    "Wing inertia enters only the flap drive's load (a 0.8 g wing, assumption; its negative work is not returned, readings.flap_inertia); its effect on the passive pitch, wing flexibility and unsteady effects are not modelled (as in the paper's model).",
    "Reading one-pass-dc: both motors as first-order DC models (docs/motor.md), the rotor speed where the rotation motor's torque line meets the rotor's torque, the flapping frequency where the flap motor through its 8:1 crank meets the flapping load.",
]


def _span(values: list[float], pct: bool = False) -> str:
    lo, hi = min(values), max(values)
    f = (lambda v: f"{100 * v:.0f} %") if pct else (lambda v: f"{v:.2f}")
    return f(lo) if f(lo) == f(hi) else f"{f(lo)}–{f(hi)}"


def decomposition_sentences(results: dict[str, ReadingResult]) -> list[str]:
    """Two sentences per motor model on what the C9 decomposition says, from its numbers."""
    out = []
    rest_max = ""
    alt = results.get("one-pass-rest-max")
    if alt is not None and alt.decomposition:
        g = [d.get("gain_total") or 0.0 for d in alt.decomposition]
        rest_max = (
            ", and it rests on the static wing's pitch stop: with the ratio-0 wing on φ_max "
            "(reading one-pass-rest-max, Eq 17–18 fits) "
            + ("there is no gain at all" if max(g) <= 1 + 1e-9 else f"the gain is {_span(g)}")
        )
    for name, res in results.items():
        decs = [d for d in res.decomposition or [] if (d.get("gain_total") or 0) > 1 + 1e-9]
        if name not in ("one-pass", "one-pass-dc") or not decs:
            continue
        rd = resolve_readings(res.cfg)
        motors = rd.rotation_drive.motors_label + (
            f" ({rd.flap_frequency.label})" if rd.flap_frequency.from_load else ""
        )
        why_sharing = rd.rotation_drive.load_sharing_reason
        saving = [1 - d["power_shared_rotor_w"] / d["power_rotor_w"] for d in decs]
        share = [d["share_of_log_gain_load_sharing"] for d in decs]
        lifts = ", ".join(f"{d['lift_g']:g}" for d in decs)
        out.append(
            f"Under {motors}, gearing both motors onto a rotor that does not flap saves "
            f"{_span(saving, pct=True)} of the plain rotor's power at the same lift ({lifts} g), "
            f"which is {_span(share, pct=True)} of the log-gain of the optimal ratio: that much "
            f"is load sharing ({why_sharing}). The rest, a factor of "
            f"{_span([d['gain_flapping'] for d in decs])} out of a total gain of "
            f"{_span([d['gain_total'] for d in decs])}, is what flapping itself adds in this "
            "model" + rest_max + "."
        )
    return out


def _img(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'


def _claim_cell(c: dict[str, Any], n: str) -> str:
    """The cell of claim ``c`` under reading ``n``: both criteria's marks and values, the why."""
    if not c["evaluable"][f"{n}:cz"]:
        return '<td class="na"><b>n/a</b> (see note)</td>'
    parts, whys = [], []
    for crit, label in (("cz", "C̄_Z"), ("lift", "lift")):
        k = f"{n}:{crit}"
        mark = "✓" if c["holds"][k] else "✗"
        parts.append(
            f"<div><b>{label} {mark}</b> <code>{html.escape(compact(c['model'][k]))}</code></div>"
        )
        why = c["why_not"].get(k, "")
        if why and why not in whys:
            whys.append(why)
    both = c["holds"][f"{n}:cz"] and c["holds"][f"{n}:lift"]
    either = c["holds"][f"{n}:cz"] or c["holds"][f"{n}:lift"]
    cls = "ok" if both else ("mixed" if either else "no")
    why_html = "".join(f'<div class="why">{html.escape(w)}</div>' for w in whys)
    return f'<td class="{cls}">{"".join(parts)}{why_html}</td>'


def _claim_rows(doc: dict[str, Any], readings: list[str]) -> list[str]:
    return [
        f"<tr><td><b>{c['id']}</b> ({html.escape(c['figure'])})<br>{html.escape(c['text'])}"
        f"<div class='crit'>paper: {html.escape(compact(c['paper']))}<br>criterion: "
        f"{html.escape(c['criterion'])}</div></td>{''.join(_claim_cell(c, n) for n in readings)}</tr>"
        for c in doc["claims"]
    ]


def _not_evaluable_note(doc: dict[str, Any], readings: list[str]) -> str:
    not_eval = [n for n in readings if not doc["readings"][f"{n}:cz"]["mu_converged"]]
    if not not_eval:
        return ""
    first = next(c for c in doc["claims"] if not c["evaluable"][f"{not_eval[0]}:cz"])
    return (
        f"<p class='note'><b>Note — not evaluable: {html.escape(', '.join(not_eval))}.</b> "
        f"{html.escape(first['why_not'][f'{not_eval[0]}:cz'])}.</p>"
    )


FIGURES = [
    ("fig16_cz_vs_ratio", "Fig 16: C̄_Z vs ϑ at constant power, each reading."),
    ("lift_vs_ratio", "Physical counterpart of Fig 16: mean lift [g] vs ϑ at constant power."),
    ("lift_vs_power", "Mean lift [g] vs total power [W], a curve per ϑ."),
    ("fig17_15W", "Fig 17: μ, C̄_L, C̄_D, C̄_Z at 15 W."),
    ("fig18_inflow_angle", "Fig 18: inflow angle vs pitch, integrated upstroke α* (one-pass)."),
    ("fig19_coefficients", "Fig 19: stroke-mean coefficients at 15 W (one-pass)."),
    ("fig21_efficiency", "Fig 21: constant-lift efficiency ε = L/P."),
    ("fig14_kinematics", "Fig 14: wing kinematics, f = 4 Hz, μ = 0.3, k = 0.9."),
    (
        "gain_decomposition",
        "C9: the efficiency gain over ϑ = 0 split into load sharing (both motors on a non-flapping rotor at the same lift) and the flapping rest; the gain is their product.",
    ),
]
"""The figures of the page, in order: (file stem, caption)."""


def _figures_html(out: Path) -> str:
    return "".join(
        f"<figure>{_img(out / (s + '.png'))}<figcaption>{html.escape(cap)}</figcaption></figure>"
        for s, cap in FIGURES
    )


def _row(cells: tuple[Any, ...]) -> str:
    return "<tr>" + "".join(f"<td>{html.escape(fmt_value(x))}</td>" for x in cells) + "</tr>"


def _optimum_rows(results: dict[str, ReadingResult]) -> list[str]:
    keys = ("power_w", "ratio_max_cz", "cz_gain_vs_rotor", "ratio_max_lift", "lift_gain_vs_rotor")
    return [
        _row((name, *(o[k] for k in keys))) for name, res in results.items() for o in res.optimum
    ]


def _efficiency_rows(results: dict[str, ReadingResult]) -> list[str]:
    keys = (
        "lift_g",
        "ratio_opt",
        "efficiency_opt_g_per_w",
        "efficiency_rotor_g_per_w",
        "efficiency_ratio_vs_rotor",
    )
    return [
        _row((name, *(t[k] for k in keys)))
        for name, res in results.items()
        for t in res.targets or []
    ]


def render_html(doc: dict[str, Any], results: dict[str, ReadingResult], out: Path) -> str:
    """A self-contained page: figures embedded, configuration, claims, assumptions."""
    readings = list(dict.fromkeys(k.split(":")[0] for k in doc["readings"]))
    head = "".join(f"<th>{html.escape(n)}</th>" for n in readings)
    rows = _claim_rows(doc, readings)
    note = _not_evaluable_note(doc, readings)
    fig_html = _figures_html(out)
    timing = ", ".join(f"{n}: {r.seconds:.1f} s" for n, r in results.items())
    opt_rows = _optimum_rows(results)
    eff_rows = _efficiency_rows(results)
    cfg_json = html.escape(json.dumps(doc["config"], indent=2))
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>hfwr reproduce — Hybrid FWR</title>
<style>
body{{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}}
table{{border-collapse:collapse;font-size:12px}} td,th{{border:1px solid #ccc;padding:4px;vertical-align:top}}
td.ok{{background:#e6f4e6}} td.no{{background:#fbe9e7}} td.na{{background:#eee}} td.mixed{{background:#fff6dd}}
table.claims td{{width:17%}} table.claims td:first-child{{width:15%}}
.note{{background:#f3f3f3;padding:.6em;font-size:13px}}
table.claims td{{width:17%}} table.claims td:first-child{{width:15%}} .note{{background:#f3f3f3;padding:.6em;font-size:13px}}
.why{{color:#555;font-size:11px;margin-top:3px}} .crit{{color:#555;font-size:11px}}
figure{{margin:1.5em 0}} img{{max-width:100%;border:1px solid #ddd}} code{{font-size:11px}}
pre{{background:#f6f6f6;padding:1em;font-size:11px;max-height:30em;overflow:auto}}
</style></head><body>
<h1>Hybrid Flapping Wing Rotor — reproduction of the paper's analysis</h1>
<p>hfwr {html.escape(doc["version"])}. Every claim of the paper is evaluated under each reading of the
model ({len(results)} readings), each by the paper's coefficient criterion (C̄_Z, Eq 23) and by physical
lift. ✓: the claim holds by the stated criterion, computed from the model's own numbers; ✗: it does not,
and the cell says why. Green: holds under both criteria; yellow: under one; red: under neither.
Compute time per reading: {html.escape(timing)}.</p>
<h2>Claims</h2>
{note}<table class="claims"><tr><th>claim</th>{head}</tr>{"".join(rows)}</table>
<h2>Optimal ratio per power</h2>
<table><tr><th>reading</th><th>P [W]</th><th>ϑ max C̄_Z</th><th>C̄_Z gain vs ϑ=0</th><th>ϑ max lift</th><th>lift gain vs ϑ=0</th></tr>{"".join(opt_rows)}</table>
<h2>Constant-lift efficiency (Eq 26)</h2>
<table><tr><th>reading</th><th>lift [g]</th><th>ϑ opt</th><th>ε opt [g/W]</th><th>ε(ϑ=0) [g/W]</th><th>gain</th></tr>{"".join(eff_rows)}</table>
<h2>Where the gain comes from (C9)</h2>{"".join(f"<p>{html.escape(t)}</p>" for t in decomposition_sentences(results))}
<h2>Figures</h2>{fig_html}
<h2>Model assumptions</h2><ul>{"".join(f"<li>{html.escape(a)}</li>" for a in ASSUMPTIONS)}</ul>
<p>Every equation, misprint and choice: <code>docs/model.md</code>.</p>
<h2>Configuration used</h2><pre>{cfg_json}</pre>
</body></html>
"""
