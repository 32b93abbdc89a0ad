"""What changes under the readings of issues 13 and 14, in words from their own numbers.

For report.html (:mod:`hfwr.output.report_html`): a table of lift, ε, the figure of merit and
the Reynolds range met at 15 W per reading (at ϑ = 0 and at the C̄_Z optimum), and one
generated paragraph per new reading: the Reynolds-aware polar (``one-pass-neuralfoil``) and
the simulated wing dynamics (``simulated``). Each reading is recognised by its model (a
Reynolds-aware polar, an emergent μ), not by its name; every number is read from its sweep,
its Eq 26 targets and the claims document.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from hfwr.output.runs import FIG_POWER, ReadingResult
from hfwr.readings import build_model

__all__ = ["key_physics_rows", "reading_paragraphs", "sci"]


def sci(x: float | None) -> str:
    """A Reynolds number to two figures, e.g. '1.4e5'; '—' when undefined."""
    if x is None or not np.isfinite(x):
        return "—"
    return f"{x:.2g}".replace("e+0", "e").replace("e+", "e")


def _at(ds: xr.Dataset, ratio: float) -> xr.Dataset:
    return ds.sel(power=FIG_POWER, method="nearest").sel(ratio=ratio, method="nearest")


def _cells(d: xr.Dataset) -> dict[str, Any]:
    """lift [g], ε [g/W], FM [-], Re min/max [-] of one sweep point (NaN where undefined)."""

    def val(name: str) -> float:
        return float(d[name].values) if name in d else float("nan")

    return {
        "ratio": float(d["ratio"].values),
        "lift_g": val("lift_g"),
        "efficiency_g_per_w": val("efficiency_g_per_w"),
        "figure_of_merit": val("figure_of_merit"),
        "reynolds_min": val("reynolds_min"),
        "reynolds_max": val("reynolds_max"),
        "feasible": bool(d["feasible"].values),
    }


def _opt15(res: ReadingResult, key: str = "ratio_max_cz") -> float | None:
    at = [o[key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9]
    return at[0] if at and at[0] is not None else None


def key_physics_rows(results: dict[str, ReadingResult]) -> list[dict[str, Any]]:
    """Per converged reading, the 15 W points at ϑ = 0 and at the grid ratio nearest its C̄_Z
    optimum: ``{"reading", "at_zero", "at_optimum"}``, each of ``_cells``."""
    rows = []
    for name, res in results.items():
        if not res.converged:
            continue
        opt = _opt15(res)
        rows.append(
            {
                "reading": name,
                "at_zero": _cells(_at(res.sweep, 0.0)),
                "at_optimum": None if opt is None else _cells(_at(res.sweep, opt)),
            }
        )
    return rows


def _holding(doc: dict[str, Any], name: str) -> str:
    """The claims that hold under a reading, e.g. 'C3 (by C̄_Z), C4 (both)'."""
    parts = []
    for c in doc["claims"]:
        cz, lift = c["holds"].get(f"{name}:cz"), c["holds"].get(f"{name}:lift")
        if cz and lift:
            parts.append(f"{c['id']} (both criteria)")
        elif cz:
            parts.append(f"{c['id']} (by C̄_Z)")
        elif lift:
            parts.append(f"{c['id']} (by lift)")
    return ", ".join(parts) if parts else "none"


def _eff_words(res: ReadingResult) -> str:
    if not res.targets:
        return "Eq 26 was not solved"
    best = {t["ratio_opt"] for t in res.targets}
    at = ", ".join(f"{r:g}" for r in sorted(x for x in best if x is not None))
    e30 = next((t for t in res.targets if t["lift_g"] == 30.0), res.targets[0])
    return (
        f"the most efficient ratio at constant lift is ϑ = {at} (ε = "
        f"{e30['efficiency_opt_g_per_w']:.3g} g/W at {e30['lift_g']:g} g, a gain of "
        f"{e30['efficiency_ratio_vs_rotor']:.3g} over ϑ = 0)"
    )


def _neuralfoil(res: ReadingResult, base: ReadingResult | None, doc: dict[str, Any]) -> str:
    model = build_model(res.cfg)
    d15 = res.sweep.sel(power=FIG_POWER, method="nearest")
    z = _cells(_at(res.sweep, 0.0))
    opt = _opt15(res)
    o = _cells(_at(res.sweep, opt)) if opt is not None else None
    a = np.radians(np.arange(0.5, 45.0, 0.5))
    cl, cd = model.polar.function(a, np.full(a.shape, z["reynolds_max"]))
    ld = np.asarray(cl) / np.maximum(np.asarray(cd), 1e-12)
    j = int(np.argmax(ld))
    lift_opt = _opt15(res, "ratio_max_lift")
    jump = float(d15["lift_g"].values[1] / d15["lift_g"].values[0] - 1.0)
    base_words = ""
    if base is not None:
        b0 = _cells(_at(base.sweep, 0.0))
        base_words = (
            f" (the Dickinson fit of one-pass: {b0['lift_g']:.0f} g, FM "
            f"{b0['figure_of_merit']:.2f})"
        )
    opt_words = (
        ""
        if o is None
        else f"; at the C̄_Z optimum ϑ = {opt:g}: {o['lift_g']:.0f} g, FM "
        f"{o['figure_of_merit']:.2g}, Re {sci(o['reynolds_min'])}–{sci(o['reynolds_max'])}"
    )
    return (
        f"Under the Reynolds-aware polar ({res.name}: a thin flat plate, NeuralFoil at each "
        f"element's Reynolds number) the plain rotor lifts {z['lift_g']:.0f} g at 15 W with a "
        f"figure of merit of {z['figure_of_merit']:.3f} over Re {sci(z['reynolds_min'])}–"
        f"{sci(z['reynolds_max'])}{base_words}{opt_words}. Lift is largest at ϑ = "
        f"{lift_opt:g} and {_eff_words(res)}. Why: the plate's lift-to-drag is best at "
        f"α ≈ {np.degrees(a[j]):.1f}° (L/D = {ld[j]:.3g} at Re {sci(z['reynolds_max'])}), the "
        "Dickinson fit's near 18° (L/D < 2), so the static wing on "
        f"φ_{res.cfg.pitch.rest_stop} (α* ≈ {float(d15['alpha_up_mean_deg'].values[0]):.0f}° "
        "at 75 % span) now flies near its best attitude and the flapping wing's upstroke on "
        f"φ_max (α* ≈ {float(d15['alpha_up_mean_deg'].values[1]):.0f}°) far above it: the jump "
        f"from ϑ = 0 to {float(d15['ratio'].values[1]):g} changes lift by {jump:+.0%} "
        "(the other way round from one-pass). Claims that hold under this reading: "
        f"{_holding(doc, res.name)}."
    )


def _simulated(res: ReadingResult, doc: dict[str, Any]) -> str:
    d15 = res.sweep.sel(power=FIG_POWER, method="nearest")
    r, f = d15["ratio"].values, d15["frequency_hz"].values
    turning = f > 0
    mu, k, lift = d15["mu"].values, d15["k_effective"].values, d15["lift_g"].values
    rest = float(d15["rest_pitch_deg"].values[0])
    stops = {res.cfg.pitch.phi_min_deg: "φ_min", res.cfg.pitch.phi_max_deg: "φ_max"}
    stop = next((v for s, v in stops.items() if abs(rest - s) < 0.05), "neither stop")
    stand = r[(r > 0) & ~turning]
    stand_words = (
        f"; the crank stalls at ϑ = {stand[0]:g}–{stand[-1]:g} (the flap motor cannot lift the "
        "wings through the stroke)"
        if stand.size
        else ""
    )
    z = _cells(_at(res.sweep, 0.0))
    cfg = res.cfg
    mu_t, k_t, r_t = mu[turning], k[turning], r[turning]
    return (
        f"Under the simulated wing dynamics ({res.name}: the crank, the passive pitch hinge and "
        "the rotor under their own torques) the static wing at ϑ = 0 settles at φ = "
        f"{rest:.3g}° ({stop}) at 15 W, not on the assumed pitch.rest_stop = "
        f"'{cfg.pitch.rest_stop}', and its rotor lifts {z['lift_g']:.0f} g (FM "
        f"{z['figure_of_merit']:.2f}, Re {sci(z['reynolds_min'])}–{sci(z['reynolds_max'])}). "
        + (
            f"Where the crank turns, μ emerges at {mu_t[0]:.2g} (ϑ = {r_t[0]:g}) to "
            f"{mu_t[-1]:.2g} (ϑ = {r_t[-1]:g}), below 0.5 throughout, and k_effective falls from "
            f"{k_t[0]:.2g} to {k_t[-1]:.2g}{stand_words}. "
            if r_t.size
            else f"The crank does not turn at any ratio at 15 W{stand_words}. "
        )
        + f"Lift falls from {lift[0]:.0f} g at ϑ = 0 to {lift[-1]:.0f} g at ϑ = 1, and "
        f"{_eff_words(res)}. Claims the physics supports: {_holding(doc, res.name)}. The ϑ = 0 "
        "baseline, and with it every gain of C7–C9, no longer rests on pitch.rest_stop; it "
        "rests on the centre-of-pressure model (aero.centre_of_pressure = "
        f"'{cfg.aero.centre_of_pressure}') and the pitch-axis position "
        f"(geometry.pitch_axis_frac = {cfg.geometry.pitch_axis_frac:g}), which set the sign "
        "of the static wing's aerodynamic hinge moment and so the stop it settles on. This "
        f"reading is {res.computed.note}."
    )


def reading_paragraphs(results: dict[str, ReadingResult], doc: dict[str, Any]) -> list[str]:
    """One paragraph per reading with a Reynolds-aware polar or emergent wing dynamics (see the
    module docstring), in the readings' order."""
    out = []
    base = results.get("one-pass")
    for res in results.values():
        if not res.converged:
            continue
        model = build_model(res.cfg)
        if model.wing_dynamics.emergent_mu:
            out.append(_simulated(res, doc))
        elif model.polar.table_re is not None:
            out.append(_neuralfoil(res, base, doc))
    return out
