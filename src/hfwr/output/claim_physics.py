"""What a reading's model is, where the reasons of the claims depend on it (issues 13, 14).

The claims (:mod:`hfwr.output.claims`) give reasons of their own under a Reynolds-aware polar
(its best lift-to-drag angle, :func:`ld_text`) and under the simulated wing dynamics (μ, k and
the rest pitch emerge); :func:`reading_physics` reads both off a solved reading.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hfwr.output.runs import FIG_POWER, ReadingResult
from hfwr.readings import build_model

__all__ = ["ReadingPhysics", "ld_text", "reading_physics"]


@dataclass(frozen=True)
class ReadingPhysics:
    """What a reading's model is, where the reasons depend on it: ``emergent`` (the simulated
    wing dynamics: μ, k and the rest pitch emerge), ``re_polar`` (a Reynolds-aware polar) with
    its best lift-to-drag ``ld_best`` = (α [deg], L/D, Re) at the plain rotor's largest
    Reynolds number at 15 W, and ``note`` (what the reading computes less, '' if nothing)."""

    emergent: bool = False
    re_polar: bool = False
    ld_best: tuple[float, float, float] | None = None
    note: str = ""

    @property
    def new(self) -> bool:
        """Whether the reasons of the quasi-steady Dickinson reading may not apply."""
        return self.emergent or self.re_polar


def reading_physics(res: ReadingResult) -> ReadingPhysics:
    """What :class:`ReadingPhysics` says of a solved reading."""
    model = build_model(res.cfg)
    emergent = bool(model.wing_dynamics.emergent_mu)
    re_polar = model.polar.table_re is not None
    ld = None
    if re_polar:
        d = res.sweep.sel(power=FIG_POWER, method="nearest")
        re = float(np.nanmax(d["reynolds_max"].values)) if "reynolds_max" in d else 5e4
        a = np.radians(np.arange(0.5, 45.0, 0.5))
        cl, cd = model.polar.function(a, np.full(a.shape, re))
        ld_ratio = np.asarray(cl) / np.maximum(np.asarray(cd), 1e-12)
        j = int(np.argmax(ld_ratio))
        ld = (float(np.degrees(a[j])), float(ld_ratio[j]), re)
    return ReadingPhysics(emergent, re_polar, ld, res.computed.note)


def ld_text(ph: ReadingPhysics) -> str:
    """The Reynolds-aware polar's best lift-to-drag in words."""
    if ph.ld_best is None:
        return "the polar's best lift-to-drag sets it"
    a, ld, re = ph.ld_best
    return (
        f"the Reynolds-aware polar's lift-to-drag is best at α ≈ {a:.1f}° (L/D = {ld:.3g} at "
        f"Re = {re:.2g}".replace("e+0", "e") + "), the Dickinson fit's near 18° (L/D < 2)"
    )
