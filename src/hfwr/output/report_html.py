"""report.html: a self-contained page of an `hfwr reproduce` run.

The page leads with a summary (the claims grid with ✓/✗ and one line per claim, the key
numbers with units, the optima that sit on a jump of the model), then folds the details:
every claim's values and reasons (each reason once, with the readings it applies to), the
figures, the assumptions (written from the configuration the run used,
:mod:`hfwr.output.assumptions`) and the configuration itself.
"""

from __future__ import annotations

import base64
import copy
import html
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hfwr.config import Config
from hfwr.output.assumptions import assumption_texts
from hfwr.output.caveats import WARNING_KINDS, efficiency_warnings, sweep_warnings
from hfwr.output.claims import LABELS, READING_LABELS
from hfwr.output.reading_notes import key_physics_rows, reading_paragraphs, sci
from hfwr.output.runs import READINGS, ReadingResult
from hfwr.readings import build_model, resolve_readings

__all__ = [
    "CSS",
    "FIGURES",
    "Place",
    "assumptions_html",
    "claim_value_text",
    "decomposition_sentences",
    "esc",
    "figure_html",
    "num",
    "render_html",
    "warnings_html",
]


def __getattr__(name: str) -> Any:
    """``ASSUMPTIONS``: the assumptions of the shipped prototype (kept for old imports; a
    report states those of the configuration it ran, :func:`assumption_texts`)."""
    if name == "ASSUMPTIONS":
        from hfwr.config import load_config

        return assumption_texts(load_config())
    raise AttributeError(name)


CSS = """
body{font-family:system-ui,sans-serif;max-width:1180px;margin:1.5em auto;padding:0 1em;color:#222;
 line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em} h2{margin-top:1.4em;border-bottom:1px solid #ddd}
.meta{color:#555;font-size:13px}
table{border-collapse:collapse;font-size:13px;margin:.4em 0} td,th{border:1px solid #ccc;
 padding:3px 7px;vertical-align:top} th{background:#f4f4f4}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.ok{background:#e3f3e3;text-align:center} td.no{background:#fbe4e1;text-align:center}
td.mixed{background:#fff4d6;text-align:center} td.na{background:#eee;text-align:center;color:#666}
.small{font-size:12px;color:#555} .warn{background:#fff8e6;border-left:4px solid #e0a000;
 padding:.4em .8em;font-size:13px} .warn li{margin:.2em 0}
details{margin:.35em 0;border:1px solid #e2e2e2;border-radius:4px;padding:.3em .7em}
summary{cursor:pointer;font-weight:600} details[open] summary{margin-bottom:.4em}
figure{margin:.5em 0} img{max-width:100%;max-height:88vh;border:1px solid #ddd}
figcaption{font-size:13px;color:#444}
pre{background:#f6f6f6;padding:1em;font-size:11px;max-height:30em;overflow:auto}
"""
"""The page's style (shared with the design report)."""


def esc(text: Any) -> str:
    """HTML-escaped text."""
    return html.escape(str(text))


def num(value: Any, unit: str = "", digits: int = 3) -> str:
    """A number to ``digits`` significant figures with its unit; '—' when undefined."""
    if value is None or (isinstance(value, float) and value != value):
        return "—"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return esc(value)
    text = f"{value:.{digits}g}"
    return f"{text} {unit}" if unit else text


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


# --------------------------------------------------------------------------- claims

_KEY_UNIT = {"C1": "W", "C6": "g", "C7": "g", "C9": "g"}
_KEY_NAMES = {
    "optimum": "optimum ϑ",
    "mu_min_at": "μ smallest at ϑ",
    "smallest_positive_at": "smallest positive α* at ϑ",
    "min_gain": "smallest gain",
    "gain_15w": "gain at 15 W",
    "load_sharing_share_of_log_gain": "load-sharing share of the log-gain",
    "factors": "factors",
    "load_sharing": "load sharing",
    "flapping": "flapping",
}


def claim_value_text(cid: str, value: Any) -> str:
    """A claim's model value in words and units (not JSON), e.g. '10 W: 0.989 · 15 W: 0.985'."""
    unit = _KEY_UNIT.get(cid, "")
    if value is None:
        return "—"
    if cid == "C4" and isinstance(value, float):
        return f"C_Z,down rises on {value:.0%} of the grid steps"
    if cid == "C5":
        return f"negative from ϑ = {num(value)} on"

    def part(key: str, v: Any) -> str:
        numeric = key.replace(".", "").isdigit()
        name = f"{key} {unit}".strip() if numeric else _KEY_NAMES.get(key, key)
        if isinstance(v, dict):
            return f"{name} (" + ", ".join(part(k, x) for k, x in v.items()) + ")"
        return f"{name}: {num(v)}"

    if isinstance(value, dict):
        return " · ".join(part(k, v) for k, v in value.items())
    if isinstance(value, list):
        return "–".join(num(v) for v in value)
    return num(value)


def _mark(c: dict[str, Any], key: str) -> str:
    if not c["evaluable"][key]:
        return "–"
    return "✓" if c["holds"][key] else "✗"


def _cell_class(c: dict[str, Any], n: str) -> str:
    if not c["evaluable"][f"{n}:cz"]:
        return "na"
    cz, lift = c["holds"][f"{n}:cz"], c["holds"][f"{n}:lift"]
    return "ok" if cz and lift else ("mixed" if cz or lift else "no")


def _summary_grid(doc: dict[str, Any], readings: list[str]) -> str:
    head = "".join(f"<th>{esc(READING_LABELS.get(n, n))}</th>" for n in readings)
    rows = []
    for c in doc["claims"]:
        cells = "".join(
            f'<td class="{_cell_class(c, n)}">{_mark(c, f"{n}:cz")} / {_mark(c, f"{n}:lift")}</td>'
            for n in readings
        )
        label = LABELS.get(c["id"], c["text"])
        rows.append(f"<tr><td><b>{esc(c['id'])}</b> {esc(label)}</td>{cells}</tr>")
    legend = ", ".join(
        f"{esc(READING_LABELS[n])} = {esc(n)}" for n in readings if READING_LABELS.get(n, n) != n
    )
    return (
        f'<table class="claims"><tr><th>claim (paper)</th>{head}</tr>{"".join(rows)}</table>'
        f'<p class="small">Each cell: the verdict by the paper\'s coefficient criterion (max C̄_Z, '
        "Eq 23) / by physical lift. ✓ holds, ✗ fails, – cannot be evaluated. Green: holds under "
        f"both; yellow: under one; red: under neither. Readings: {legend}.</p>"
    )


def _claim_details(c: dict[str, Any], readings: list[str]) -> str:
    rows = []
    for n in readings:
        cells = "".join(
            f"<td>{_mark(c, f'{n}:{crit}')}</td>"
            f"<td>{esc(claim_value_text(c['id'], c['model'][f'{n}:{crit}']))}</td>"
            for crit in ("cz", "lift")
        )
        rows.append(f"<tr><td>{esc(n)}</td>{cells}</tr>")
    reasons: dict[str, list[str]] = {}
    for k, why in c["why_not"].items():
        if why:
            n, crit = k.split(":")
            reasons.setdefault(why, []).append(f"{n} ({'C̄_Z' if crit == 'cz' else 'lift'})")
    why_html = "".join(
        f"<li><i>{esc(', '.join(where))}</i>: {esc(why)}</li>" for why, where in reasons.items()
    )
    return (
        f"<details><summary><b>{esc(c['id'])}</b> ({esc(c['figure'])}) {esc(c['text'])}</summary>"
        f"<p class='small'>Paper: {esc(claim_value_text(c['id'], c['paper']))}. Criterion: "
        f"{esc(c['criterion'])}.</p>"
        "<table><tr><th>reading</th><th colspan=2>by C̄_Z (Eq 23)</th>"
        f"<th colspan=2>by lift</th></tr>{''.join(rows)}</table>"
        + (f"<p class='small'>Why not:</p><ul class='small'>{why_html}</ul>" if why_html else "")
        + "</details>"
    )


# --------------------------------------------------------------------------- numbers


def _key_numbers(results: dict[str, ReadingResult]) -> str:
    runs = [(n, r) for n, r in results.items() if r.converged]
    head = "".join(f"<th>{esc(READING_LABELS.get(n, n))}</th>" for n, _ in runs)
    powers = [o["power_w"] for o in runs[0][1].optimum] if runs else []
    opt_rows = []
    for i, p in enumerate(powers):
        cells = "".join(
            f"<td class='num'>{num(r.optimum[i]['ratio_max_cz'])} / "
            f"{num(r.optimum[i]['ratio_max_lift'])}</td>"
            for _, r in runs
        )
        opt_rows.append(f"<tr><td class='num'>{num(p, 'W')}</td>{cells}</tr>")
    eff_runs = [(n, r) for n, r in runs if r.targets]
    lifts = [t["lift_g"] for t in eff_runs[0][1].targets or []] if eff_runs else []
    eff_rows = []
    for i, lift in enumerate(lifts):
        eff_cells = []
        for _, r in eff_runs:
            t = (r.targets or [])[i]
            eff_cells.append(
                f"<td class='num'>ϑ {num(t['ratio_opt'])} · "
                f"{num(t['efficiency_opt_g_per_w'], 'g/W')} · "
                f"×{num(t['efficiency_ratio_vs_rotor'])}</td>"
            )
        eff_rows.append(f"<tr><td class='num'>{num(lift, 'g')}</td>{''.join(eff_cells)}</tr>")
    eff_head = "".join(f"<th>{esc(READING_LABELS.get(n, n))}</th>" for n, _ in eff_runs)
    return (
        "<h3>Optimal ratio per power: ϑ of max C̄_Z / ϑ of max lift</h3>"
        f"<table><tr><th>P</th>{head}</tr>{''.join(opt_rows)}</table>"
        "<h3>Constant-lift efficiency (Eq 26): best ϑ · ε there · gain over ϑ = 0</h3>"
        f"<table><tr><th>lift</th>{eff_head}</tr>{''.join(eff_rows)}</table>"
        "<p class='small'>ε = lift / electrical power drawn (efficiency_power = electrical_drawn). "
        "Readings whose μ did not converge are left out.</p>" + _physics_table(results)
    )


def _physics_table(results: dict[str, ReadingResult]) -> str:
    """Lift, ε, figure of merit and the Reynolds range at 15 W, at ϑ = 0 and at the C̄_Z
    optimum's grid ratio, per converged reading."""
    rows = []
    for row in key_physics_rows(results):
        cells = []
        for at in (row["at_zero"], row["at_optimum"]):
            if at is None:
                cells.append("<td class='num' colspan=4>—</td>")
                continue
            mark = "" if at["feasible"] else " (infeasible)"
            cells.append(
                f"<td class='num'>{num(at['lift_g'], 'g')} · ϑ {num(at['ratio'])}{mark}</td>"
                f"<td class='num'>{num(at['efficiency_g_per_w'], 'g/W')}</td>"
                f"<td class='num'>{num(at['figure_of_merit'], digits=2)}</td>"
                f"<td class='num'>{sci(at['reynolds_min'])}–{sci(at['reynolds_max'])}</td>"
            )
        name = esc(READING_LABELS.get(row["reading"], row["reading"]))
        rows.append(f"<tr><td>{name}</td>{''.join(cells)}</tr>")
    head = "<th>lift</th><th>ε</th><th>FM</th><th>Re</th>"
    return (
        "<h3>At 15 W: lift, ε, figure of merit and Reynolds range, at ϑ = 0 and at the C̄_Z "
        "optimum (its grid ratio)</h3>"
        "<table><tr><th rowspan=2>reading</th><th colspan=4>ϑ = 0 (plain rotor)</th>"
        f"<th colspan=4>C̄_Z optimum</th></tr><tr>{head}{head}</tr>{''.join(rows)}</table>"
        "<p class='small'>FM = T^1.5/√(2ρA)/P_shaft, shaft-power based: P_shaft is the "
        "rotation shaft's power plus the flap drive's, not the electrical power (ε's). Re = "
        "|W| c/ν: the smallest and largest element Reynolds number met over the cycle.</p>"
    )


Place = tuple[str, str, str]
"""Where an optimum is: (reading, which optimum, at which power or lift), e.g.
("one-pass", "C̄_Z", "15 W")."""


def _places(places: Sequence[Place]) -> str:
    """Places grouped: 'one-pass: C̄_Z at 10, 15 W, lift at 10 W; dc: ε at 30 g'."""
    groups: dict[str, dict[str, list[str]]] = {}
    for reading, what, at in places:
        groups.setdefault(reading, {}).setdefault(what, [])
        if at not in groups[reading][what]:
            groups[reading][what].append(at)
    parts = []
    for reading, whats in groups.items():
        inner = ", ".join(f"{w} at {_ats(ats)}" for w, ats in whats.items())
        parts.append(f"{reading}: {inner}" if reading else inner)
    return "; ".join(parts)


def _ats(ats: list[str]) -> str:
    """'10 W', '15 W' -> '10, 15 W' (one unit at the end when they share it)."""
    units = {a.split(" ")[-1] for a in ats}
    if len(units) == 1 and all(" " in a for a in ats):
        return ", ".join(a.rsplit(" ", 1)[0] for a in ats) + " " + units.pop()
    return ", ".join(ats)


def warnings_html(items: Sequence[tuple[Place, Mapping[str, Any]]]) -> str:
    """Optimum warnings (:mod:`hfwr.output.caveats`): a table of the kinds with the optima
    each applies to, and every message in full, each once, folded below it."""
    if not items:
        return ""
    kinds: dict[str, list[Place]] = {}
    messages: dict[str, list[Place]] = {}
    for place, w in items:
        kinds.setdefault(str(w["kind"]), []).append(place)
        messages.setdefault(str(w["message"]), []).append(place)
    rows = "".join(
        f"<tr><td>{esc(WARNING_KINDS.get(k, k))}</td><td>{esc(_places(where))}</td></tr>"
        for k, where in kinds.items()
    )
    full = "".join(
        f"<li><b>{esc(_places(where))}</b>: {esc(msg)}</li>" for msg, where in messages.items()
    )
    return (
        f"<div class='warn'><table><tr><th>where the optimum sits</th><th>optima</th></tr>{rows}"
        f"</table><details><summary>every warning in full</summary><ul>{full}</ul></details>"
        "</div>"
    )


def _optimum_warnings(results: dict[str, ReadingResult]) -> str:
    """Where the optima of every converged reading sit on a jump of the model."""
    names = {"ratio_max_cz": "C̄_Z", "ratio_max_lift": "lift", "ratio_opt": "ε"}
    items: list[tuple[Place, Mapping[str, Any]]] = []
    for n, res in results.items():
        if not res.converged:
            continue
        label = READING_LABELS.get(n, n)
        model = build_model(res.cfg)
        optimum = copy.deepcopy(res.optimum)
        sweep_warnings(model, res.sweep, optimum)
        for o in optimum:
            for w in o["warnings"]:
                items.append(((label, names[w["of"]], f"{o['power_w']:g} W"), w))
        if res.efficiency is not None and res.targets:
            targets = copy.deepcopy(res.targets)
            efficiency_warnings(model, res.efficiency, targets)
            for t in targets:
                for w in t["warnings"]:
                    items.append(((label, "ε", f"{t['lift_g']:g} g"), w))
    body = warnings_html(items)
    return (
        "<h3>Optima that sit on a jump of the model or on an assumption</h3>" + body
        if body
        else "<p class='small'>No optimum sits within a grid step of a jump of the model.</p>"
    )


# --------------------------------------------------------------------------- page parts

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
        "C9: the efficiency gain over ϑ = 0 split into load sharing (both motors on a "
        "non-flapping rotor at the same lift) and the flapping rest; the gain is their product.",
    ),
    (
        "mu_vs_ratio_simulated",
        "μ against ϑ at 15 W: Eq 25 (one-pass) next to the simulated limit cycle's emergent μ, "
        "and the simulated k (share of the cycle on a pitch stop).",
    ),
    (
        "fig14_simulated",
        "Fig 14, simulated: β, φ and β̇ over one limit cycle at 15 W, ϑ = 0.7 (f, μ and k "
        "emerge).",
    ),
]
"""The figures of the page, in order: (file stem, caption)."""

OPEN_FIGURES = ("fig21_efficiency", "fig16_cz_vs_ratio")
"""The figures shown unfolded."""


def figure_html(path: Path, caption: str, open_: bool = False) -> str:
    """A folded figure: the caption as its summary, the PNG embedded (base64)."""
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    img = f'<img alt="{esc(path.stem)}" src="data:image/png;base64,{data}">'
    return (
        f"<details{' open' if open_ else ''}><summary>{esc(caption)}</summary>"
        f"<figure>{img}</figure></details>"
    )


def assumptions_html(cfg: Config, extra: Sequence[str] = ()) -> str:
    """The assumptions of ``cfg`` (and ``extra`` lines) as a list."""
    items = [*assumption_texts(cfg), *extra]
    return "<ul>" + "".join(f"<li>{esc(a)}</li>" for a in items) + "</ul>"


def _readings_compared() -> list[str]:
    parts = []
    for name, upd in READINGS.items():
        what = ", ".join(f"{k} = {v}" for k, v in upd.items())
        parts.append(f"{name}: {what}")
    return ["Readings compared, each on top of the configuration above: " + "; ".join(parts) + "."]


def robustness_html(rob: Mapping[str, Any] | None) -> str:
    """The robustness section (issue 15): for C1, C6 and C7 whether the verdict holds at the
    base and in the screened samples, the inputs that move it most, and the optimised
    prototype's ε next to the paper's prototype (:mod:`hfwr.analysis.design.robustness`)."""
    if not rob:
        return "<p>Not computed.</p>"
    rows = []
    for cid, c in rob["claims"].items():
        top = ", ".join(
            f"{esc(d['input'])} ({num(d['relative_effect'], digits=2)}"
            + (f", flips {d['flips']}/{d['steps']}" if d["flips"] else "")
            + ")"
            for d in c["drivers"][:3]
            if d["relative_effect"] > 0
        )
        mark = "✓" if c["holds_at_base"] else "✗"
        rows.append(
            f"<tr><td><b>{esc(cid)}</b></td><td>{mark}</td>"
            f"<td>{num(100 * c['holds_share'], '%', 2)}</td><td>{top or '—'}</td></tr>"
        )
    proto = rob["prototype"]
    trows = "".join(
        f"<tr><td>{num(t['lift_g'], 'g')}</td>"
        f"<td>{num(t['paper_prototype']['ratio'], digits=2)}</td>"
        f"<td>{num(t['paper_prototype']['efficiency_g_per_w'], 'g/W')}</td>"
        f"<td>{num(t['optimized']['ratio'], digits=2)}</td>"
        f"<td>{num(t['optimized']['efficiency_g_per_w'], 'g/W')}</td>"
        f"<td>{num(t['gain'], '×')}</td></tr>"
        for t in proto["targets"]
    )
    return f"""<p>A seeded {esc(rob["method"])} screen ({rob["samples"]} samples, seed
{rob["seed"]}) of the inputs nobody measured well: {esc(", ".join(rob["inputs"]))}. Relative
effect: the mean size of an input's elementary effect on the claim's outputs against the largest
one; flips: steps that changed the verdict.</p>
<table><tr><th>claim</th><th>holds at the base</th><th>holds in the screen</th>
<th>inputs that move it most (relative effect)</th></tr>{"".join(rows)}</table>
<p>The prototype optimised for 35 g ({esc(proto["optimized"]["source"])}) next to the
paper's prototype, at its best grid ratio for each lift:</p>
<table><tr><th>lift</th><th>paper ϑ</th><th>paper ε</th><th>optimised ϑ</th><th>optimised ε</th>
<th>gain</th></tr>{trows}</table>"""


def render_html(
    doc: dict[str, Any],
    results: dict[str, ReadingResult],
    out: Path,
    cfg: Config | None = None,
    robustness: Mapping[str, Any] | None = None,
) -> str:
    """A self-contained page: summary, key numbers, folded details, figures, robustness (when
    given), assumptions (of ``cfg``, default the configuration recorded in ``doc``) and the
    configuration."""
    cfg = cfg or Config.model_validate(doc["config"])
    readings = list(dict.fromkeys(k.split(":")[0] for k in doc["readings"]))
    timing = ", ".join(
        f"{n}: {r.seconds:.1f} s"
        + (f" (Eq 26 {r.efficiency_seconds:.1f} s)" if r.efficiency_seconds > 0 else "")
        for n, r in results.items()
    )
    holds = sum(all(c["holds"][f"{n}:cz"] for n in readings[:1]) for c in doc["claims"])
    figs = "".join(
        figure_html(out / f"{s}.png", cap, s in OPEN_FIGURES)
        for s, cap in FIGURES
        if (out / f"{s}.png").exists()
    )
    claims = "".join(_claim_details(c, readings) for c in doc["claims"])
    cfg_json = esc(json.dumps(doc["config"], indent=2))
    decomposition = "".join(f"<p>{esc(t)}</p>" for t in decomposition_sentences(results))
    physics = "".join(f"<p>{esc(t)}</p>" for t in reading_paragraphs(results, doc))
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>hfwr reproduce — {esc(cfg.name)}</title>
<style>{CSS}</style></head><body>
<h1>Hybrid Flapping Wing Rotor — reproduction of the paper's analysis</h1>
<p class="meta">hfwr {esc(doc["version"])} · configuration “{esc(cfg.name)}” · {len(results)}
readings · compute time {esc(timing)}</p>
<p>Each claim of the paper is evaluated under each reading of the model, by the paper's coefficient
criterion and by physical lift, from the model's own numbers. Under the default reading
(one-pass) {holds} of {len(doc["claims"])} claims hold by the C̄_Z criterion.</p>
<h2>Summary: the paper's claims</h2>
{_summary_grid(doc, readings)}
<h2>Key numbers</h2>
{_key_numbers(results)}
{_optimum_warnings(results)}
<h2>Where the gain comes from (C9)</h2>{decomposition}
<h2>What changes under the Reynolds-aware polar and the simulated dynamics</h2>
{physics or "<p class='small'>Neither reading was run.</p>"}
<h2>Figures</h2>{figs}
<h2>Claims in detail</h2>{claims}
<h2>Robustness: what moves the verdicts (C1, C6, C7)</h2>
{robustness_html(robustness)}
<h2>Model assumptions</h2>{assumptions_html(cfg, _readings_compared())}
<p class="small">Every equation, misprint and choice: <code>docs/model.md</code>.</p>
<h2>Configuration used</h2>
<details><summary>the configuration of this run (JSON)</summary><pre>{cfg_json}</pre></details>
</body></html>
"""
