"""The paper's claims (C1-C9), and their evaluation under one reading and one criterion.

Each claim is judged by the paper's coefficient criterion (C_Z, Eq 23) and by physical lift,
so the claims table has keys ``READING:cz`` and ``READING:lift``. A verdict is
``(model value, holds, why not)``; ``holds`` is None when the claim cannot be evaluated (no
self-consistent μ, or no constant-lift efficiency under the reading).

Under the readings of issues 13 and 14 the reasons are their own where the quasi-steady
Dickinson reading's do not hold (:class:`hfwr.output.claim_physics.ReadingPhysics`): the Reynolds-aware polar (its lift-to-drag
is best near α = 2°, not near 18°), and the simulated wing dynamics (μ, k and the rest pitch
emerge; C2's "minimum of μ" is the emergent μ where the crank turns; a reading that computes
less, :data:`hfwr.output.runs.COMPUTED`, says so in its reasons and in its record).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr import __version__
from hfwr.config import Config
from hfwr.output.claim_physics import ReadingPhysics, ld_text, reading_physics
from hfwr.output.runs import FIG_POWER, READINGS, ReadingResult, nearest
from hfwr.readings import resolve_readings

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "CLAIMS",
    "CRITERIA",
    "LABELS",
    "READING_LABELS",
    "Verdict",
    "claim_values",
    "claims_document",
    "compact",
    "fmt_value",
]

CRITERIA = {"cz": "max C_Z (Eq 23, the paper's criterion)", "lift": "max mean lift [g]"}
"""The two criteria every claim is judged by: the paper's max C_Z (Eq 23) and physical lift."""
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
"""The paper's claims C1-C9: id, text, the paper's value and how the model judges it."""


LABELS = {
    "C1": "C_Z optimum in 0.7–0.8 for 10–30 W (Fig 16)",
    "C2": "at 15 W optimum 0.7 = minimum of μ (Fig 17)",
    "C3": "upstroke α* integral smallest at the optimum (Fig 18b)",
    "C4": "downstroke C_Z grows with ϑ (Fig 19)",
    "C5": "upstroke lift negative for ϑ ≥ 0.8 (Fig 19)",
    "C6": "efficiency optimum in 0.5–0.7 (Fig 21)",
    "C7": "efficiency gain 1.743 (30 g), 2.148 (40 g) (Fig 21)",
    "C8": "optimal-ratio gain over ϑ = 0 substantial (≥ 1.5)",
    "C9": "the gain is flapping, not two motors sharing the load",
}
"""A one-line label per claim (tables and the report's summary; the full text is in CLAIMS)."""

READING_LABELS = {
    "one-pass": "one-pass",
    "self-consistent": "self-consistent",
    "self-consistent-printed": "…-printed",
    "one-pass-rest-max": "rest-max",
    "one-pass-dc": "dc",
    "one-pass-neuralfoil": "neuralfoil",
    "simulated": "simulated",
}
"""Short column headers of the readings (README's table uses the same)."""


Verdict = tuple[Any, bool | None, str]
"""(model value, holds, why not); holds None: not evaluable."""


@dataclass(frozen=True)
class _Case:
    """What every claim reads of one reading under one criterion."""

    res: ReadingResult
    crit: str
    key: str  # optimum key of the criterion: ratio_max_cz | ratio_max_lift
    gain_key: str  # cz_gain_vs_rotor | lift_gain_vs_rotor
    d15: xr.Dataset  # the sweep at FIG_POWER
    ratios: np.ndarray
    opts: list[Any]  # the optimum ratio per power
    opt15: Any  # the optimum ratio at FIG_POWER
    physics: ReadingPhysics = field(default_factory=ReadingPhysics)

    def grid_note(self) -> str:
        """'' or, where the optimum is not refined, a parenthesis saying so."""
        if self.res.computed.refine_optimum:
            return ""
        return " (the optimum is the best point of the 0.1 grid under this reading, not refined)"

    def efficiency_note(self) -> str:
        """'' or, where Eq 26 runs on fewer ratios, a parenthesis naming them."""
        r = self.res.computed.efficiency_ratios
        if r is None:
            return ""
        return " (Eq 26 solved at ϑ = " + ", ".join(f"{x:g}" for x in r) + " only, under this reading)"

    def rest_pitch(self) -> float | None:
        """Where the static wing settles at 15 W, ϑ = 0 [deg] (simulated), else None."""
        d = self.d15
        if "rest_pitch_deg" not in d or not np.isfinite(d["rest_pitch_deg"].values[0]):
            return None
        return float(d["rest_pitch_deg"].values[0])

    def stalled_ratios(self) -> str:
        """The flapping ratios at 15 W where the crank stands (simulated), e.g. '0.1–0.3'."""
        f = self.d15["frequency_hz"].values
        stand = (self.ratios > 0) & ~(f > 0)
        r = self.ratios[stand]
        if r.size == 0:
            return ""
        return f"{r[0]:g}" if r.size == 1 else f"{r[0]:g}–{r[-1]:g}"


def _c1(c: _Case) -> Verdict:
    ok = all(v is not None and 0.695 <= v <= 0.805 for v in c.opts)
    why = _why_optimum_new(c) if c.physics.new else _why_optimum(c.res, c.crit, c.opts)
    return ({f"{o['power_w']:g}": o[c.key] for o in c.res.optimum}, ok, "" if ok else why)


def _c2(c: _Case) -> Verdict:
    ratios, opt15, crit, res = c.ratios, c.opt15, c.crit, c.res
    mu15 = c.d15["mu"].values
    flapping = ratios > 0  # a static wing (ratio 0) has no strokes to split
    if c.physics.emergent:  # the emergent mu, where the crank turns (a standing one has none)
        flapping = flapping & (c.d15["frequency_hz"].values > 0)
    if not np.any(flapping):
        return (None, False, "no ratio flaps at 15 W under this reading: there is no μ")
    mu_min_at = float(ratios[flapping][int(np.argmin(mu15[flapping]))])
    ok = opt15 is not None and abs(opt15 - 0.7) <= 0.05 and abs(mu_min_at - opt15) <= 0.05
    why = ""
    if not ok and c.physics.emergent:
        mu_min = float(np.min(mu15[flapping]))
        f_at = float(c.d15["frequency_hz"].values[nearest(ratios, mu_min_at)])
        why = (
            f"at 15 W the {CRITERIA[crit]} optimum is ϑ = {fmt_value(opt15)} while the emergent "
            f"μ (the limit cycle's upstroke fraction where the crank turns; Eq 25 is not used) "
            f"is smallest at ϑ = {mu_min_at:g} (μ = {mu_min:.2g}), where the crank turns "
            f"slowest (f = {f_at:.3g} Hz), not at the optimum"
            + (", and physical lift follows the rotor's dynamic pressure, not the stroke split"
               if crit == "lift" else "")
            + c.grid_note()
        )
    elif not ok:
        why = (
            f"at 15 W the {CRITERIA[crit]} optimum is ϑ = {fmt_value(opt15)} while μ is smallest at "
            f"ϑ = {mu_min_at:g}"
            + (
                "; under the one-pass reading the kinematics do not depend on μ, so μ only "
                "reweights the strokes and C_Z peaks where μ is smallest"
                if not resolve_readings(res.cfg).mu_coupling.self_consistent and crit == "cz"
                else "; physical lift follows the rotor's dynamic pressure, not the stroke split"
                if crit == "lift"
                else ""
            )
        )
    return ({"optimum": opt15, "mu_min_at": mu_min_at}, ok, why)


def _c3(c: _Case) -> Verdict:
    ratios, opt15 = c.ratios, c.opt15
    a = c.d15["alpha_up_integral_deg"].values
    pos = np.flatnonzero((a > 0) & (ratios > 0))
    smallest = float(ratios[pos[np.argmin(a[pos])]]) if pos.size else None
    ok = smallest is not None and opt15 is not None and abs(smallest - opt15) <= 0.05
    return (
        {"smallest_positive_at": smallest, "optimum": opt15},
        ok,
        ""
        if ok
        else f"the smallest positive upstroke α* integral is at ϑ = {fmt_value(smallest)}, the optimum "
        f"at {fmt_value(opt15)}: α* falls steadily with ϑ as the flapping speed grows and crosses zero "
        "between grid points, so the smallest positive value marks that crossing, not the optimum",
    )


def _c4(c: _Case) -> Verdict:
    cz_down = c.d15["cz_down"].values
    sel = c.ratios >= 0.1 - 1e-9
    steps = np.diff(cz_down[sel])
    # a step within rounding of zero (C_Z,down equal to a few ulp, e.g. where the rotor
    # freewheels or turns passively) is flat: neither a rise nor a fall
    flat_tol = 1e-9 * float(np.max(np.abs(cz_down[sel]), initial=0.0))
    rises, flat = steps > flat_tol, np.abs(steps) <= flat_tol
    share = float(np.mean(rises)) if steps.size else 0.0
    ok = share == 1.0
    n_flat = int(np.sum(flat))
    why_flat = (
        f"; on {n_flat} step{'s' if n_flat > 1 else ''} it stays equal (to rounding)"
        if n_flat
        else ""
    )
    if not ok and c.physics.new and not np.any(steps < -flat_tol):
        stand = c.stalled_ratios() if c.physics.emergent else ""
        return (
            share,
            ok,
            f"C_Z,down rises with ϑ on {share:.0%} of the grid steps at 15 W{why_flat} and falls "
            "on none"
            + (f": at ϑ = {stand} the crank stalls and the wing stands as at ϑ = 0" if stand
               else ""),
        )
    return (
        share,
        ok,
        ""
        if ok
        else f"C_Z,down rises with ϑ on {share:.0%} of the grid steps at 15 W{why_flat}; where it "
        "falls the downstroke α* has passed the polar's C_L peak (dickinson: ~45°), so more "
        "flapping speed tilts the force backwards instead of raising it",
    )


def _c5(c: _Case) -> Verdict:
    ratios = c.ratios
    cz_up = c.d15["cz_up"].values
    neg = cz_up < 0
    onset = None
    for i in range(ratios.size):
        if np.all(neg[i:][ratios[i:] > 0]) and ratios[i] > 0:
            onset = float(ratios[i])
            break
    hi_ok = bool(np.all(cz_up[ratios >= 0.8 - 1e-9] < 0))
    lo_ok = bool(np.all(cz_up[(ratios >= 0.1 - 1e-9) & (ratios <= 0.6 + 1e-9)] > 0))
    ok = hi_ok and lo_ok
    if not ok and c.physics.emergent:
        return (
            onset,
            ok,
            f"upstroke C_Z is negative from ϑ = {fmt_value(onset)} on at 15 W: the onset is where "
            "the simulated flapping speed makes β* exceed the pitch (Eq 2), and here both the "
            "flapping speed and the pitch (k, the time on each stop) emerge from the dynamics",
        )
    return (
        onset,
        ok,
        ""
        if ok
        else f"upstroke C_Z is negative from ϑ = {fmt_value(onset)} on at 15 W: the onset depends on "
        "the flapping speed at which β* exceeds φ_max (Eq 2), which the assumed geometry and μ set",
    )


_NO_EFFICIENCY = "constant-lift efficiency was not evaluated under this reading"


def _c6(c: _Case) -> Verdict:
    """Physical lift by definition: the same under both criteria."""
    if c.res.targets is None:
        return (None, None, _NO_EFFICIENCY)
    ro = {f"{t['lift_g']:g}": t["ratio_opt"] for t in c.res.targets}
    ok = all(v is not None and 0.5 - 1e-9 <= v <= 0.7 + 1e-9 for v in ro.values())
    if not ok and c.physics.new and all(v == 0.0 for v in ro.values()):
        return (ro, ok, "the most efficient ratio is ϑ = 0 at every lift target: "
                + _rotor_best(c) + c.efficiency_note())
    return (
        ro,
        ok,
        ""
        if ok
        else f"the most efficient ratio is ϑ = {', '.join(fmt_value(v) for v in ro.values())}: in the "
        "model a little flapping (ϑ ≈ 0.1) already moves the pitch onto φ_max for the "
        "upstroke, and every further watt given to the flap motor buys less lift than it "
        "would on the rotor, so ε falls above ϑ ≈ 0.1",
    )


def _c7(c: _Case) -> Verdict:
    """Physical lift by definition: the same under both criteria."""
    if c.res.targets is None:
        return (None, None, _NO_EFFICIENCY)
    gains = {f"{t['lift_g']:g}": t["efficiency_ratio_vs_rotor"] for t in c.res.targets}
    g30, g40 = gains.get("30"), gains.get("40")
    ok = (
        g30 is not None
        and g40 is not None
        and abs(g30 / 1.743 - 1) <= 0.1
        and abs(g40 / 2.148 - 1) <= 0.1
    )
    if not ok and c.physics.new:
        return (
            gains,
            ok,
            f"the model's gains are {fmt_value(g30)} (30 g) and {fmt_value(g40)} (40 g): "
            + _rotor_best(c) + c.efficiency_note(),
        )
    return (
        gains,
        ok,
        ""
        if ok
        else f"the model's gains are {fmt_value(g30)} (30 g) and {fmt_value(g40)} (40 g); they are set "
        "mostly by the ratio-0 baseline, a static wing resting on the "
        f"φ_{c.res.cfg.pitch.rest_stop} stop",
    )


def _c8(c: _Case) -> Verdict:
    res, gain_key = c.res, c.gain_key
    gains8 = [o[gain_key] for o in res.optimum if o[gain_key] is not None]
    g_min = float(min(gains8)) if gains8 else None
    ok = g_min is not None and g_min >= 1.5
    if not ok and c.physics.new:
        return (
            {"min_gain": g_min, "gain_15w": next(
                o[gain_key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9)},
            ok,
            f"the smallest gain over ϑ = 0 is {fmt_value(g_min)}: "
            + (_rotor_best(c) if c.crit == "lift" else _cz_rotor(c)) + c.grid_note(),
        )
    return (
        {
            "min_gain": g_min,
            "gain_15w": next(
                o[gain_key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9
            ),
        },
        ok,
        ""
        if ok
        else f"the smallest gain over ϑ = 0 is {fmt_value(g_min)}: with the ratio-0 wing on the "
        f"φ_{res.cfg.pitch.rest_stop} stop the rotor alone is already "
        + ("strong" if res.cfg.pitch.rest_stop == "max" else "weak"),
    )


def _c9(c: _Case) -> Verdict:
    decomposition = c.res.decomposition
    if decomposition is None:
        return (None, None, _NO_EFFICIENCY)
    shares = {f"{d['lift_g']:g}": d["share_of_log_gain_load_sharing"] for d in decomposition}
    factors = {
        f"{d['lift_g']:g}": {
            "load_sharing": d["gain_load_sharing"],
            "flapping": d["gain_flapping"],
        }
        for d in decomposition
    }
    ok = all(v is not None and v < 0.5 for v in shares.values())
    no_gain = all((d["gain_total"] or 0.0) <= 1.0 + 1e-9 for d in decomposition)
    if not ok and c.physics.emergent:
        return (
            {"load_sharing_share_of_log_gain": shares, "factors": factors},
            ok,
            ("there is no gain over ratio 0 to attribute: the plain rotor (ratio 0) is already "
             "the most efficient under this reading" if no_gain else
             "two motors sharing the rotor already recover "
             + ", ".join(f"{fmt_value(v)}" for v in shares.values()) + " of the log-gain")
            + "; the shared-rotor counterfactual is the quasi-steady equilibrium with the "
            f"static wing on φ_{c.res.cfg.pitch.rest_stop}, not a simulated one"
            + c.efficiency_note(),
        )
    return (
        {"load_sharing_share_of_log_gain": shares, "factors": factors},
        ok,
        ""
        if ok
        else "there is no gain over ratio 0 to attribute: the plain rotor (ratio 0) is already "
        "the most efficient under this reading"
        if no_gain
        else "two motors sharing the rotor (no flapping) already recover "
        + ", ".join(f"{fmt_value(v)}" for v in shares.values())
        + " of the log-gain: the copper-loss saving of splitting the load, not flapping",
    )


def _cz_rotor(c: _Case) -> str:
    """Why the C_Z gain over the plain rotor is small (C8 by C_Z, issues 13 and 14)."""
    cz = c.d15["cz_mean"].values
    j = nearest(c.ratios, c.opt15) if c.opt15 is not None else 0
    rest = (
        f"settles on φ = {fmt_value(c.rest_pitch())}° under its own hinge moment"
        if c.physics.emergent
        else f"rests on φ_{c.res.cfg.pitch.rest_stop}"
    )
    return (
        f"the plain rotor, whose static wing {rest}, already has C̄_Z = {cz[0]:.3g} at 15 W, "
        f"against {cz[j]:.3g} at the optimum"
    )


def _rotor_best(c: _Case) -> str:
    """Why the plain rotor is the best ratio under the readings of issues 13 and 14."""
    lift0 = float(c.d15["lift_g"].values[0])
    if c.physics.emergent:
        return (
            "the ratio-0 baseline is not pitch.rest_stop under this reading: the static wing "
            f"settles on φ = {fmt_value(c.rest_pitch())}° under its own aerodynamic hinge moment "
            f"(nose-up about the pitch axis at {c.res.cfg.geometry.pitch_axis_frac:g} chord, "
            f"centre of pressure '{c.res.cfg.aero.centre_of_pressure}'), so the plain rotor is "
            "already the strong one "
            f"({lift0:.0f} g at 15 W), and flapping adds power faster than lift"
            + (f" (at ϑ = {c.stalled_ratios()} the crank stalls)" if c.stalled_ratios() else "")
        )
    return (
        ld_text(c.physics)
        + f"; the plain rotor's static wing on φ_{c.res.cfg.pitch.rest_stop} flies near that "
        f"angle and lifts {lift0:.0f} g at 15 W, while flapping puts the upstroke on φ_max, "
        "far above it"
    )


EVALUATORS: dict[str, Callable[[_Case], Verdict]] = {
    "C1": _c1,
    "C2": _c2,
    "C3": _c3,
    "C4": _c4,
    "C5": _c5,
    "C6": _c6,
    "C7": _c7,
    "C8": _c8,
    "C9": _c9,
}
"""Claim id -> its evaluation."""


def claim_values(res: ReadingResult, crit: str) -> dict[str, Verdict]:
    """The verdict on every claim under one reading and one criterion ("cz" or "lift")."""
    ds = res.sweep
    if not res.converged:
        msg = (
            f"no self-consistent mu was found (fixed-point residual "
            f"{float(ds.attrs['mu_residual']):.3g}): under these kinematics the upstroke speed "
            "scales as 1/mu, C_f,up(mu) is strongly non-monotone and Eq 25 has no consistent "
            "min/max ordering, so nothing this reading predicts can be checked"
        )
        return {c["id"]: (None, None, msg) for c in CLAIMS}
    key = "ratio_max_cz" if crit == "cz" else "ratio_max_lift"
    case = _Case(
        res=res,
        crit=crit,
        key=key,
        gain_key="cz_gain_vs_rotor" if crit == "cz" else "lift_gain_vs_rotor",
        d15=ds.sel(power=FIG_POWER, method="nearest"),
        ratios=ds["ratio"].values,
        opts=[o[key] for o in res.optimum],
        opt15=next(o[key] for o in res.optimum if abs(o["power_w"] - FIG_POWER) < 1e-9),
        physics=reading_physics(res),
    )
    return {cid: evaluate(case) for cid, evaluate in EVALUATORS.items()}


def _why_optimum_new(c: _Case) -> str:
    """C1's reason under the readings of issues 13 and 14 (:class:`hfwr.output.claim_physics.ReadingPhysics`)."""
    where = ", ".join(fmt_value(v) for v in c.opts)
    ph, d = c.physics, c.d15
    no_rotor = [f"{o['power_w']:g}" for o in c.res.optimum if not o["rotor_feasible"]]
    rotor = f" (ϑ = 0 is infeasible at {', '.join(no_rotor)} W)" if no_rotor else ""
    if c.crit == "lift":
        if ph.emergent:
            om = d["omega_rad_s"].values
            return (
                f"physical lift peaks at ϑ = {where}{rotor}: the static wing settles on "
                f"φ = {fmt_value(c.rest_pitch())}° under its own hinge moment, the strongest "
                f"rotor; flapping power slows the rotor (Ω {om[0]:.0f} → {om[-1]:.0f} rad/s "
                "over ϑ = 0–1 at 15 W) faster than the simulated flapping adds lift"
                + (f", and at ϑ = {c.stalled_ratios()} the crank stalls" if c.stalled_ratios()
                   else "")
                + c.grid_note()
            )
        a0 = float(d["alpha_up_mean_deg"].values[0])
        a1 = float(d["alpha_up_mean_deg"].values[1])
        return (
            f"physical lift peaks at ϑ = {where}{rotor}: " + ld_text(ph)
            + f"; the static wing on φ_{c.res.cfg.pitch.rest_stop} (α* ≈ {a0:.0f}° at 75 % span) "
            f"flies near it, the flapping wing's upstroke on φ_max (α* ≈ {a1:.0f}° at "
            f"ϑ = {c.ratios[1]:g}) far above it, so lift falls as soon as the wing flaps"
        )
    mu, up = d["mu"].values, d["cz_up"].values
    j = nearest(c.ratios, c.opt15) if c.opt15 is not None else 0
    above = min(j + 1, c.ratios.size - 1)
    if ph.emergent:
        return (
            f"C_Z peaks at ϑ = {where}{c.grid_note()}: μ is each point's own upstroke fraction "
            f"(no Eq 25); at 15 W it is {mu[j]:.2g} at the peak and {mu[above]:.2g} at "
            f"ϑ = {c.ratios[above]:g}, where the upstroke C_z is already {up[above]:.2g}: "
            "the negative upstroke, weighted ever more as μ climbs towards 0.5, outweighs the "
            "rising downstroke C_z"
        )
    why = _why_optimum(c.res, c.crit, c.opts)
    at = why.split("that minimum is at ϑ = ")[-1].split(" ")[0]
    if c.opt15 is not None and at.replace(".", "").isdigit() and abs(float(at) - c.opt15) < 1e-9:
        why = why.replace("and the refined peak lies next to it", "and the peak is that grid point")
    return why


def _why_optimum(res: ReadingResult, crit: str, opts: list[Any]) -> str:
    where = ", ".join(fmt_value(v) for v in opts)
    if crit == "lift":
        sw = res.sweep
        f_max = float(sw["frequency_hz"].where(sw["feasible"]).max())
        return (
            f"physical lift peaks at ϑ = {where}: moving power to the flap motor slows the rotor "
            f"(dynamic pressure ∝ Ω²) faster than flapping at ≤ {f_max:.0f} Hz adds lift, so the "
            "best lift is near the rotor end once the pitch flips onto φ_max for the upstroke"
        )
    if not resolve_readings(res.cfg).mu_coupling.self_consistent:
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


def compact(v: Any) -> str:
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


def fmt_value(v: Any) -> str:
    """A value in the report's prose: 3 significant figures, "n/a" for None."""
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def _reading_record(res: ReadingResult, crit: str) -> dict[str, Any]:
    """What claims.json records about a reading under a criterion."""
    record: dict[str, Any] = {
        "mu_coupling": res.cfg.readings.mu_coupling,
        "kinematics": res.cfg.readings.kinematics,
        "inflow": res.cfg.readings.inflow,
        "span_weighting": res.cfg.readings.span_weighting,
        "rest_stop": res.cfg.pitch.rest_stop,
        "motor_model": res.cfg.readings.motor_model,
        "flap_frequency": resolve_readings(res.cfg).flap_frequency.name,
        "flap_inertia": res.cfg.readings.flap_inertia,
        "criterion": CRITERIA[crit],
        "mu_converged": res.converged,
        "mu_residual": float(res.sweep.attrs.get("mu_residual", 0.0)),
    }
    # what else makes the reading (e.g. aero.polar, readings.wing_dynamics): the fields above
    # name the rest, and a reading that computes less says what (runs.COMPUTED)
    named = {"readings.mu_coupling", "readings.kinematics", "pitch.rest_stop",
             "readings.motor_model"}
    other = {k: v for k, v in READINGS.get(res.name, {}).items() if k not in named}
    if other:
        record["other_changes"] = other
    if res.computed.note:
        record["computed"] = res.computed.note
    return record


def claims_document(results: dict[str, ReadingResult], cfg: Config) -> dict[str, Any]:
    """The claims.json document."""
    readings: dict[str, Any] = {}
    table: dict[str, dict[str, Verdict]] = {}
    for name, res in results.items():
        for crit in CRITERIA:
            key = f"{name}:{crit}"
            readings[key] = _reading_record(res, crit)
            table[key] = claim_values(res, crit)
    claims = []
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
