"""`hfwr reproduce`: the paper's analysis in one pass, its claims checked under each reading.

Readings evaluated side by side (on top of the user's configuration):

- ``one-pass``: mu_coupling "weight", periodic kinematics (the default);
- ``self-consistent``: mu_coupling "kinematic", periodic kinematics;
- ``self-consistent-printed``: mu_coupling "kinematic", the printed Eqs 3-4 and 10;
- ``one-pass-rest-max``: as one-pass, but a static wing (ratio 0) rests on phi_max, a
  sensitivity of the ratio-0 baseline every gain is measured against;
- ``one-pass-dc``: as one-pass, with both motors as DC models (readings.motor_model "dc"):
  Omega from the rotation motor's torque-speed line instead of the Eq 18 torque fit, and the
  flapping frequency from the flap motor's load (readings.flap_frequency "auto") instead of
  Eq 18's f.

Each is judged by the paper's coefficient criterion (C_Z, Eq 23) and by physical lift, so the
claims table has keys ``READING:cz`` and ``READING:lift``.
"""

from __future__ import annotations

import base64
import html
import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from hfwr import __version__
from hfwr.analysis import decompose_gain, efficiency, sweep_with_optimum
from hfwr.config import Config
from hfwr.point import evaluate_points, flap_from_load
from hfwr.readings import build_model, wing_motion

READINGS: dict[str, dict[str, Any]] = {
    "one-pass": {"readings.mu_coupling": "weight", "readings.kinematics": "periodic"},
    "self-consistent": {"readings.mu_coupling": "kinematic", "readings.kinematics": "periodic"},
    "self-consistent-printed": {
        "readings.mu_coupling": "kinematic",
        "readings.kinematics": "paper",
    },
    "one-pass-rest-max": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "pitch.rest_stop": "max",
    },
    "one-pass-dc": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "readings.motor_model": "dc",
    },
}
CRITERIA = {"cz": "max C_Z (Eq 23, the paper's criterion)", "lift": "max mean lift [g]"}
FIG_POWER = 15.0

CLAIMS: list[dict[str, Any]] = [
    {
        "id": "C1",
        "figure": "Fig 16",
        "text": "The C_Z optimum lies in 0.7-0.8 for every P in 10-30 W",
        "paper": [0.7, 0.8],
        "criterion": "every power's refined optimum in [0.695, 0.805] (0.005: refinement tolerance)",
    },
    {
        "id": "C2",
        "figure": "Fig 17",
        "text": "At 15 W the optimum is 0.7 and coincides with the minimum of mu",
        "paper": {"optimum": 0.7, "mu_min_at": 0.7},
        "criterion": "|optimum - 0.7| <= 0.05 and the grid ratio of minimum mu within 0.05 of it",
    },
    {
        "id": "C3",
        "figure": "Fig 18b",
        "text": "The integrated upstroke alpha* is smallest (positive region) at the optimum",
        "paper": {"smallest_at": 0.7},
        "criterion": "the grid ratio with the smallest positive upstroke alpha* integral within 0.05 of the optimum",
    },
    {
        "id": "C4",
        "figure": "Fig 19",
        "text": "The downstroke C_Z grows with the hybrid ratio",
        "paper": "increasing",
        "criterion": "C_Z,down at 15 W increases at every grid step from 0.1 to 1 (value: share of increasing steps)",
    },
    {
        "id": "C5",
        "figure": "Fig 19",
        "text": "Upstroke lift turns negative for ratio >= 0.8",
        "paper": 0.8,
        "criterion": "C_Z,up < 0 at every grid ratio >= 0.8 and > 0 at every ratio in 0.1-0.6 (value: onset ratio)",
    },
    {
        "id": "C6",
        "figure": "Fig 21",
        "text": "The constant-lift efficiency optimum lies in 0.5-0.7",
        "paper": [0.5, 0.7],
        "criterion": "every lift target's best grid ratio in [0.5, 0.7]",
    },
    {
        "id": "C7",
        "figure": "Fig 21",
        "text": "The efficiency gain over ratio 0 is 1.743 at 30 g and 2.148 at 40 g",
        "paper": {"30": 1.743, "40": 2.148},
        "criterion": "both gains within 10 % of the paper's",
    },
    {
        "id": "C8",
        "figure": "Fig 16",
        "text": "The optimal-ratio gain over ratio 0 is substantial",
        "paper": "significantly higher (no number given)",
        "criterion": "the smallest gain over powers with a feasible ratio-0 point is >= 1.5",
    },
    {
        "id": "C9",
        "figure": "gain_decomposition",
        "text": "The efficiency gain comes from flapping aerodynamics, not from two motors sharing the load",
        "paper": "attributed to flapping aerodynamics (Sec 5.2)",
        "criterion": "at every lift target the flapping factor P_shared/P_opt carries more than half of log(gain); P_shared: both motors on a non-flapping rotor at the same lift",
    },
]


@dataclass
class ReadingResult:
    """Everything computed under one reading."""

    name: str
    cfg: Config
    sweep: xr.Dataset
    optimum: list[dict[str, Any]]
    efficiency: xr.Dataset | None
    targets: list[dict[str, Any]] | None
    fig18: dict[str, Any] = field(default_factory=dict)
    decomposition: list[dict[str, Any]] | None = None
    seconds: float = 0.0

    @property
    def converged(self) -> bool:
        return bool(int(self.sweep.attrs.get("mu_converged", 1)))


def _nearest(values: np.ndarray, x: float) -> int:
    return int(np.argmin(np.abs(values - x)))


def _fig18_data(res: ReadingResult) -> dict[str, Any]:
    ds = res.sweep.sel(power=FIG_POWER, method="nearest")
    ratios = ds["ratio"].values
    model = build_model(res.cfg)
    mu_k = ds["mu_kinematic"].values
    b = evaluate_points(model, float(ds["power"]), ratios, mu_k)
    d = b.detail
    return {
        "ratios": ratios,
        "phase": d.s,
        "beta_star_deg": np.degrees(d.beta_star),
        "phi_deg": np.degrees(d.phi),
        "mu": mu_k,
        "alpha_integral_deg": ds["alpha_up_integral_deg"].values,
    }


def run_reading(name: str, base: Config, updates: dict[str, Any]) -> ReadingResult:
    """Solve the sweep, optimum and constant-lift efficiency under one reading."""
    t0 = time.perf_counter()
    cfg = base.with_updates(updates)
    ds, opt = sweep_with_optimum(cfg)
    res = ReadingResult(name, cfg, ds, opt, None, None)
    if res.converged:
        e = efficiency(cfg)
        res.efficiency, res.targets = e.dataset, e.targets
        res.decomposition = decompose_gain(cfg, eff=e)
    res.fig18 = _fig18_data(res)
    res.seconds = time.perf_counter() - t0
    return res


# --------------------------------------------------------------------------- claims


def _claim_values(res: ReadingResult, crit: str) -> dict[str, tuple[Any, bool | None, str]]:
    """(value, holds, why-not) per claim id; holds None = not evaluable."""
    out: dict[str, tuple[Any, bool | None, str]] = {}
    key = "ratio_max_cz" if crit == "cz" else "ratio_max_lift"
    gain_key = "cz_gain_vs_rotor" if crit == "cz" else "lift_gain_vs_rotor"
    ds = res.sweep
    d15 = ds.sel(power=FIG_POWER, method="nearest")
    ratios = ds["ratio"].values
    if not res.converged:
        msg = (
            f"no self-consistent mu was found (fixed-point residual "
            f"{float(ds.attrs['mu_residual']):.3g}): under these kinematics the upstroke speed "
            "scales as 1/mu, C_f,up(mu) is strongly non-monotone and Eq 25 has no consistent "
            "min/max ordering, so nothing this reading predicts can be checked"
        )
        return {c["id"]: (None, None, msg) for c in CLAIMS}
    opts = [o[key] for o in res.optimum]
    opt15 = next(o[key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9)
    # C1
    ok1 = all(v is not None and 0.695 <= v <= 0.805 for v in opts)
    out["C1"] = (
        {f"{o['power_w']:g}": o[key] for o in res.optimum},
        ok1,
        "" if ok1 else _why_optimum(res, crit, opts),
    )
    # C2
    mu15 = d15["mu"].values
    flapping = ratios > 0  # a static wing (ratio 0) has no strokes to split
    mu_min_at = float(ratios[flapping][int(np.argmin(mu15[flapping]))])
    ok2 = opt15 is not None and abs(opt15 - 0.7) <= 0.05 and abs(mu_min_at - opt15) <= 0.05
    why2 = ""
    if not ok2:
        why2 = (
            f"at 15 W the {CRITERIA[crit]} optimum is ϑ = {_fmt(opt15)} while μ is smallest at "
            f"ϑ = {mu_min_at:g}"
            + (
                "; under the one-pass reading the kinematics do not depend on μ, so μ only "
                "reweights the strokes and C_Z peaks where μ is smallest"
                if res.cfg.readings.mu_coupling == "weight" and crit == "cz"
                else "; physical lift follows the rotor's dynamic pressure, not the stroke split"
                if crit == "lift"
                else ""
            )
        )
    out["C2"] = ({"optimum": opt15, "mu_min_at": mu_min_at}, ok2, why2)
    # C3
    a = d15["alpha_up_integral_deg"].values
    pos = np.flatnonzero((a > 0) & (ratios > 0))
    smallest = float(ratios[pos[np.argmin(a[pos])]]) if pos.size else None
    ok3 = smallest is not None and opt15 is not None and abs(smallest - opt15) <= 0.05
    out["C3"] = (
        {"smallest_positive_at": smallest, "optimum": opt15},
        ok3,
        ""
        if ok3
        else f"the smallest positive upstroke α* integral is at ϑ = {_fmt(smallest)}, the optimum "
        f"at {_fmt(opt15)}: α* falls steadily with ϑ as the flapping speed grows and crosses zero "
        "between grid points, so the smallest positive value marks that crossing, not the optimum",
    )
    # C4
    cz_down = d15["cz_down"].values
    sel = ratios >= 0.1 - 1e-9
    steps = np.diff(cz_down[sel])
    share = float(np.mean(steps > 0)) if steps.size else 0.0
    ok4 = share == 1.0
    out["C4"] = (
        share,
        ok4,
        ""
        if ok4
        else f"C_Z,down rises with ϑ on {share:.0%} of the grid steps at 15 W; where it falls the "
        "downstroke α* has passed the polar's C_L peak (dickinson: ~45°), so more flapping speed "
        "tilts the force backwards instead of raising it",
    )
    # C5
    cz_up = d15["cz_up"].values
    neg = cz_up < 0
    onset = None
    for i in range(ratios.size):
        if np.all(neg[i:][ratios[i:] > 0]) and ratios[i] > 0:
            onset = float(ratios[i])
            break
    hi_ok = bool(np.all(cz_up[ratios >= 0.8 - 1e-9] < 0))
    lo_ok = bool(np.all(cz_up[(ratios >= 0.1 - 1e-9) & (ratios <= 0.6 + 1e-9)] > 0))
    ok5 = hi_ok and lo_ok
    out["C5"] = (
        onset,
        ok5,
        ""
        if ok5
        else f"upstroke C_Z is negative from ϑ = {_fmt(onset)} on at 15 W: the onset depends on "
        "the flapping speed at which β* exceeds φ_max (Eq 2), which the assumed geometry and μ set",
    )
    # C6, C7 (physical lift by definition, same under both criteria)
    if res.targets is None:
        msg = "constant-lift efficiency was not evaluated under this reading"
        out["C6"] = (None, None, msg)
        out["C7"] = (None, None, msg)
    else:
        ro = {f"{t['lift_g']:g}": t["ratio_opt"] for t in res.targets}
        ok6 = all(v is not None and 0.5 - 1e-9 <= v <= 0.7 + 1e-9 for v in ro.values())
        out["C6"] = (
            ro,
            ok6,
            ""
            if ok6
            else f"the most efficient ratio is ϑ = {', '.join(_fmt(v) for v in ro.values())}: in the "
            "model a little flapping (ϑ ≈ 0.1) already moves the pitch onto φ_max for the "
            "upstroke, and every further watt given to the flap motor buys less lift than it "
            "would on the rotor, so ε falls above ϑ ≈ 0.1",
        )
        gains = {f"{t['lift_g']:g}": t["efficiency_ratio_vs_rotor"] for t in res.targets}
        g30, g40 = gains.get("30"), gains.get("40")
        ok7 = (
            g30 is not None
            and g40 is not None
            and abs(g30 / 1.743 - 1) <= 0.1
            and abs(g40 / 2.148 - 1) <= 0.1
        )
        out["C7"] = (
            gains,
            ok7,
            ""
            if ok7
            else f"the model's gains are {_fmt(g30)} (30 g) and {_fmt(g40)} (40 g); they are set "
            "mostly by the ratio-0 baseline, a static wing resting on the "
            f"φ_{res.cfg.pitch.rest_stop} stop",
        )
    # C9
    if res.decomposition is None:
        out["C9"] = (None, None, "constant-lift efficiency was not evaluated under this reading")
    else:
        shares = {
            f"{d['lift_g']:g}": d["share_of_log_gain_load_sharing"] for d in res.decomposition
        }
        factors = {
            f"{d['lift_g']:g}": {
                "load_sharing": d["gain_load_sharing"],
                "flapping": d["gain_flapping"],
            }
            for d in res.decomposition
        }
        ok9 = all(v is not None and v < 0.5 for v in shares.values())
        no_gain = all((d["gain_total"] or 0.0) <= 1.0 + 1e-9 for d in res.decomposition)
        out["C9"] = (
            {"load_sharing_share_of_log_gain": shares, "factors": factors},
            ok9,
            ""
            if ok9
            else "there is no gain over ratio 0 to attribute: the plain rotor (ratio 0) is already "
            "the most efficient under this reading"
            if no_gain
            else "two motors sharing the rotor (no flapping) already recover "
            + ", ".join(f"{_fmt(v)}" for v in shares.values())
            + " of the log-gain: the copper-loss saving of splitting the load, not flapping",
        )
    # C8
    gains8 = [o[gain_key] for o in res.optimum if o[gain_key] is not None]
    g_min = float(min(gains8)) if gains8 else None
    ok8 = g_min is not None and g_min >= 1.5
    out["C8"] = (
        {
            "min_gain": g_min,
            "gain_15w": next(
                o[gain_key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9
            ),
        },
        ok8,
        ""
        if ok8
        else f"the smallest gain over ϑ = 0 is {_fmt(g_min)}: with the ratio-0 wing on the "
        f"φ_{res.cfg.pitch.rest_stop} stop the rotor alone is already "
        + ("strong" if res.cfg.pitch.rest_stop == "max" else "weak"),
    )
    return out


def _why_optimum(res: ReadingResult, crit: str, opts: list[Any]) -> str:
    where = ", ".join(_fmt(v) for v in opts)
    if crit == "lift":
        sw = res.sweep
        f_max = float(sw["frequency_hz"].where(sw["feasible"]).max())
        return (
            f"physical lift peaks at ϑ = {where}: moving power to the flap motor slows the rotor "
            f"(dynamic pressure ∝ Ω²) faster than flapping at ≤ {f_max:.0f} Hz adds lift, so the "
            "best lift is near the rotor end once the pitch flips onto φ_max for the upstroke"
        )
    if res.cfg.readings.mu_coupling == "weight":
        d15 = res.sweep.sel(power=FIG_POWER, method="nearest")
        r = d15["ratio"].values
        cf = d15["cf_up"].values
        at = float(r[r > 0][int(np.argmin(cf[r > 0]))])
        return (
            f"C_Z peaks at ϑ = {where}: with fixed kinematics Eq 25 sets μ ≈ 0 where C_f,up is "
            "smallest, so C_Z there is the large downstroke mean; at 15 W that minimum is at "
            f"ϑ = {at:g} on the grid, where the upstroke α* crosses zero, and the refined peak "
            "lies next to it"
        )
    return (
        f"C_Z peaks at ϑ = {where}: under the self-consistent μ the stroke split and the forces "
        "settle jointly, and the downstroke mean keeps rising to ϑ = 1"
    )


def _compact(v: Any) -> str:
    """JSON with floats to 3 significant figures, for the report's table."""

    def r(x: Any) -> Any:
        if isinstance(x, float):
            return float(f"{x:.3g}")
        if isinstance(x, dict):
            return {k: r(y) for k, y in x.items()}
        if isinstance(x, list):
            return [r(y) for y in x]
        return x

    return json.dumps(r(v), ensure_ascii=False)


def _fmt(v: Any) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def claims_document(results: dict[str, ReadingResult], cfg: Config) -> dict[str, Any]:
    """The claims.json document."""
    readings: dict[str, Any] = {}
    claims = []
    table: dict[str, dict[str, tuple[Any, bool | None, str]]] = {}
    for name, res in results.items():
        for crit in CRITERIA:
            key = f"{name}:{crit}"
            readings[key] = {
                "mu_coupling": res.cfg.readings.mu_coupling,
                "kinematics": res.cfg.readings.kinematics,
                "inflow": res.cfg.readings.inflow,
                "span_weighting": res.cfg.readings.span_weighting,
                "rest_stop": res.cfg.pitch.rest_stop,
                "motor_model": res.cfg.readings.motor_model,
                "flap_frequency": "load" if flap_from_load(res.cfg) else "fit",
                "flap_inertia": res.cfg.readings.flap_inertia,
                "criterion": CRITERIA[crit],
                "mu_converged": res.converged,
                "mu_residual": float(res.sweep.attrs.get("mu_residual", 0.0)),
            }
            table[key] = _claim_values(res, crit)
    for c in CLAIMS:
        cid = c["id"]
        claims.append(
            {
                "id": cid,
                "figure": c["figure"],
                "text": c["text"],
                "paper": c["paper"],
                "criterion": c["criterion"],
                "model": {k: v[cid][0] for k, v in table.items()},
                "holds": {k: bool(v[cid][1]) for k, v in table.items()},
                "evaluable": {k: v[cid][1] is not None for k, v in table.items()},
                "why_not": {k: v[cid][2] for k, v in table.items() if not v[cid][1]},
            }
        )
    return {
        "claims": claims,
        "readings": readings,
        "config": cfg.model_dump(mode="json"),
        "version": __version__,
    }


# --------------------------------------------------------------------------- orchestration


@dataclass
class ReproduceOutput:
    """Paths written and the claims document."""

    out_dir: Path
    files: list[Path]
    claims: dict[str, Any]
    seconds: float


def reproduce(
    cfg: Config,
    out_dir: str | Path = "reproduce-out",
    progress: Callable[[str], None] | None = None,
) -> ReproduceOutput:
    """Run the paper's analysis under every reading and write figures, data, claims, report."""
    from hfwr.output import figures, io

    t0 = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda _m: None)
    results: dict[str, ReadingResult] = {}
    for name, upd in READINGS.items():
        say(f"solving reading '{name}'")
        results[name] = run_reading(name, cfg, upd)
    files: list[Path] = []

    def save(fig: Any, stem: str) -> None:
        p = out / f"{stem}.png"
        io.save_figure(fig, p)
        files.append(p)

    say("writing data and figures")
    for name, res in results.items():
        files += io.write_dataset(res.sweep, out, f"sweep_{name}")
        if res.efficiency is not None:
            files += io.write_dataset(res.efficiency, out, f"efficiency_{name}")
    # Fig 14
    f14, mu14, k14 = 4.0, 0.3, 0.9
    t = np.linspace(0.0, 1.0 / f14, 401)
    mot = wing_motion(cfg, f14, mu14, (t * f14) % 1.0, k=k14)
    kin = xr.Dataset(
        {
            "beta_deg": ("t", np.degrees(mot.beta), {"units": "deg"}),
            "phi_deg": ("t", np.degrees(mot.phi), {"units": "deg"}),
            "beta_dot_deg_s": ("t", np.degrees(mot.beta_dot), {"units": "deg/s"}),
        },
        coords={"t": ("t", t, {"units": "s"})},
        attrs={
            "frequency_hz": f14,
            "mu": mu14,
            "k": k14,
            "readings_json": cfg.readings.model_dump_json(),
        },
    )
    files += io.write_dataset(kin, out, "fig14_kinematics")
    fig14 = figures.fig14_kinematics(
        t,
        kin["beta_deg"].values,
        kin["phi_deg"].values,
        kin["beta_dot_deg_s"].values,
        mu14,
        f14,
        k14,
    )
    save(fig14, "fig14_kinematics")
    converged = {n: r for n, r in results.items() if r.converged}
    save(figures.fig16_cz({n: r.sweep for n, r in results.items()}), "fig16_cz_vs_ratio")
    save(figures.fig17_15w({n: r.sweep for n, r in results.items()}, FIG_POWER), "fig17_15W")
    base = results["one-pass"]
    f18 = base.fig18
    show = [0.3, 0.5, 0.6, 0.7, 0.8, 0.9]
    idx = [_nearest(f18["ratios"], r) for r in show]
    fig18 = figures.fig18_inflow(
        {float(f18["ratios"][i]): f18["phase"][i] for i in idx},
        {float(f18["ratios"][i]): f18["beta_star_deg"][i] for i in idx},
        {float(f18["ratios"][i]): f18["phi_deg"][i] for i in idx},
        {float(f18["ratios"][i]): float(f18["mu"][i]) for i in idx},
        list(f18["ratios"]),
        list(f18["alpha_integral_deg"]),
        FIG_POWER,
    )
    save(fig18, "fig18_inflow_angle")
    f18ds = xr.Dataset(
        {
            "beta_star_deg": (("ratio", "sample"), f18["beta_star_deg"], {"units": "deg"}),
            "phi_deg": (("ratio", "sample"), f18["phi_deg"], {"units": "deg"}),
            "phase": (("ratio", "sample"), f18["phase"], {"units": "1"}),
            "alpha_up_integral_deg": ("ratio", f18["alpha_integral_deg"], {"units": "deg"}),
        },
        coords={"ratio": f18["ratios"]},
        attrs={"power_w": FIG_POWER, "reading": "one-pass"},
    )
    files += io.write_dataset(f18ds, out, "fig18_inflow_angle")
    save(figures.fig19_coefficients(base.sweep, FIG_POWER), "fig19_coefficients")
    effs = {n: r.efficiency for n, r in converged.items() if r.efficiency is not None}
    save(figures.fig21_efficiency(effs), "fig21_efficiency")
    save(figures.lift_vs_power({n: r.sweep for n, r in results.items()}), "lift_vs_power")
    decs = {n: r.decomposition for n, r in results.items() if r.decomposition}
    save(figures.gain_decomposition(decs), "gain_decomposition")
    p = out / "gain_decomposition.json"
    io.write_json(p, decs)
    files.append(p)
    doc = claims_document(results, cfg)
    doc["timing_s"] = {n: round(r.seconds, 2) for n, r in results.items()}
    p = out / "claims.json"
    io.write_json(p, doc)
    files.append(p)
    p = out / "report.html"
    io.atomic_write_text(p, render_html(doc, results, out))
    files.append(p)
    return ReproduceOutput(out, files, doc, time.perf_counter() - t0)


# --------------------------------------------------------------------------- HTML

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
        motors = (
            "the DC motor models (load-driven flapping)"
            if res.cfg.readings.motor_model == "dc"
            else "the Eq 17–18 bench fits"
        )
        why_sharing = (
            "lower copper loss I²R with the current split between two motors"
            if res.cfg.readings.motor_model == "dc"
            else "Eq 17's power grows faster than linearly with throttle, so two motors at "
            "half load draw less"
        )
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


def render_html(doc: dict[str, Any], results: dict[str, ReadingResult], out: Path) -> str:
    """A self-contained page: figures embedded, configuration, claims, assumptions."""
    readings = list(dict.fromkeys(k.split(":")[0] for k in doc["readings"]))
    head = "".join(f"<th>{html.escape(n)}</th>" for n in readings)
    not_eval = [n for n in readings if not doc["readings"][f"{n}:cz"]["mu_converged"]]
    rows = []
    for c in doc["claims"]:
        cells = []
        for n in readings:
            if not c["evaluable"][f"{n}:cz"]:
                cells.append('<td class="na"><b>n/a</b> (see note)</td>')
                continue
            parts, whys = [], []
            for crit, label in (("cz", "C̄_Z"), ("lift", "lift")):
                k = f"{n}:{crit}"
                mark = "✓" if c["holds"][k] else "✗"
                parts.append(
                    f"<div><b>{label} {mark}</b> <code>{html.escape(_compact(c['model'][k]))}</code></div>"
                )
                why = c["why_not"].get(k, "")
                if why and why not in whys:
                    whys.append(why)
            both = c["holds"][f"{n}:cz"] and c["holds"][f"{n}:lift"]
            either = c["holds"][f"{n}:cz"] or c["holds"][f"{n}:lift"]
            cls = "ok" if both else ("mixed" if either else "no")
            why_html = "".join(f'<div class="why">{html.escape(w)}</div>' for w in whys)
            cells.append(f'<td class="{cls}">{"".join(parts)}{why_html}</td>')
        rows.append(
            f"<tr><td><b>{c['id']}</b> ({html.escape(c['figure'])})<br>{html.escape(c['text'])}"
            f"<div class='crit'>paper: {html.escape(_compact(c['paper']))}<br>criterion: "
            f"{html.escape(c['criterion'])}</div></td>{''.join(cells)}</tr>"
        )
    note = ""
    if not_eval:
        first = next(c for c in doc["claims"] if not c["evaluable"][f"{not_eval[0]}:cz"])
        note = (
            f"<p class='note'><b>Note — not evaluable: {html.escape(', '.join(not_eval))}.</b> "
            f"{html.escape(first['why_not'][f'{not_eval[0]}:cz'])}.</p>"
        )
    figs = [
        ("fig16_cz_vs_ratio", "Fig 16: C̄_Z vs ϑ at constant power, each reading."),
        ("lift_vs_power", "Physical counterpart of Fig 16: mean lift [g] vs ϑ."),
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
    fig_html = "".join(
        f"<figure>{_img(out / (s + '.png'))}<figcaption>{html.escape(cap)}</figcaption></figure>"
        for s, cap in figs
    )
    timing = ", ".join(f"{n}: {r.seconds:.1f} s" for n, r in results.items())
    opt_rows = []
    for name, res in results.items():
        for o in res.optimum:
            opt_rows.append(
                "<tr>"
                + "".join(
                    f"<td>{html.escape(_fmt(x))}</td>"
                    for x in (
                        name,
                        o["power_w"],
                        o["ratio_max_cz"],
                        o["cz_gain_vs_rotor"],
                        o["ratio_max_lift"],
                        o["lift_gain_vs_rotor"],
                    )
                )
                + "</tr>"
            )
    eff_rows = []
    for name, res in results.items():
        for t in res.targets or []:
            eff_rows.append(
                "<tr>"
                + "".join(
                    f"<td>{html.escape(_fmt(x))}</td>"
                    for x in (
                        name,
                        t["lift_g"],
                        t["ratio_opt"],
                        t["efficiency_opt_g_per_w"],
                        t["efficiency_rotor_g_per_w"],
                        t["efficiency_ratio_vs_rotor"],
                    )
                )
                + "</tr>"
            )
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
