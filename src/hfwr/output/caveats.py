"""What a reader must know next to a result: the μ rule it used and where its optimum sits.

Two things the numbers alone do not say (issue 18 items 3 and 4):

- **the μ rule**: ``hfwr point`` runs one point at its own μ (``cycle.mu_fixed`` or the given
  one), which is also Eq 23's weight; a sweep gets μ from Eq 25 over the swept ratios, so the
  same (P, ϑ) has a different C̄_Z in the two. :func:`point_mu_rule` and
  :func:`sweep_mu_rule` write the rule from the reading's declared attributes
  (``mu_coupling.sweep_rule``), never from its name;
- **optima near a discontinuity**: the model has jumps the optimiser cannot see between grid
  points: ϑ = 0 (a static wing on its rest stop, ``pitch.rest_stop``, against a flapping one),
  ϑ = 1 (the rotation motor off), and the polar's C_L jumps (Dickinson's odd extension at 0°
  and ±90°). :func:`sweep_warnings` and :func:`efficiency_warnings` flag an optimum within one
  grid step of one of them, at the grid's edge, next to an infeasible point, or on the rest
  stop itself, as ``{"kind", "of", "message"}`` records (``frequency_hz`` too next to the
  rest-stop jump: how slowly the wing flaps there).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hfwr.config import Config
from hfwr.errors import HfwrError
from hfwr.readings import resolve_readings

if TYPE_CHECKING:
    import xarray as xr

    from hfwr.readings import Model

__all__ = [
    "WARNING_KINDS",
    "Jump",
    "efficiency_warnings",
    "point_mu_rule",
    "polar_jumps",
    "sweep_mu_rule",
    "sweep_warnings",
]

FloatArray = NDArray[np.float64]

WARNING_KINDS = {
    "at_rest_stop": "on the static wing's rest stop (pitch.rest_stop, an assumption)",
    "near_rest_stop_jump": "within one grid step of the ϑ = 0 rest-stop jump",
    "at_motor_off": "at ϑ = 1, the rotation motor off",
    "near_motor_off_jump": "within one grid step of the ϑ = 1 motor-off jump",
    "near_polar_jump": "a stroke-mean α* crosses the polar's C_L jump",
    "grid_edge": "at the edge of the swept ratios",
    "next_to_infeasible": "next to an infeasible grid point",
}
"""Every warning kind and what it means (the report lists them)."""

_TOL = 1e-9


def sweep_mu_rule(cfg: Config) -> str:
    """How a power × ratio sweep gets μ under ``cfg``'s reading (``mu_coupling.sweep_rule``)."""
    coupling = resolve_readings(cfg).mu_coupling
    return coupling.sweep_rule.format(mu_fixed=cfg.cycle.mu_fixed)


def point_mu_rule(cfg: Config, mu: float | None = None) -> str:
    """How ``hfwr point`` got μ: its own kinematic μ (``cycle.mu_fixed`` unless given), used
    as Eq 23's weight too, and what a sweep would use instead; a coupling that declares its own
    ``point_rule`` (the simulated dynamics' emergent μ) gives that."""
    own = getattr(resolve_readings(cfg).mu_coupling, "point_rule", None)
    if own is not None:
        return str(own).format(mu_fixed=cfg.cycle.mu_fixed)
    source = f"cycle.mu_fixed = {cfg.cycle.mu_fixed:g}" if mu is None else f"given μ = {mu:g}"
    return (
        f"kinematic μ = {source}; Eq 23 weight = the point's own μ (a sweep uses "
        f"{sweep_mu_rule(cfg)}, so its C_Z at the same point differs)"
    )


# --------------------------------------------------------------------------- polar jumps


@dataclass(frozen=True)
class Jump:
    """A jump of the polar's C_L: where [deg] and by how much [-]."""

    alpha_deg: float
    delta_cl: float


def polar_jumps(model: Model, threshold: float = 0.01) -> list[Jump]:
    """The C_L jumps of ``model.polar`` over -180…180°: steps larger than ``threshold``
    between samples 0.01° apart (a slope of 57 per radian, far above any smooth polar).

    A polar that is not one curve C_L(α) (one that needs more than α, e.g. a Reynolds
    number) is not checked: no jumps are reported for it.
    """
    step = 0.01
    a_deg = np.arange(-180.0 + step / 2, 180.0, step)
    try:
        cl, _ = model.polar(np.radians(a_deg))
    except (HfwrError, TypeError):
        return []
    d = np.diff(np.asarray(cl, float))
    at = np.flatnonzero(np.abs(d) > threshold)
    return [Jump(round(float(a_deg[i] + step / 2), 2), float(d[i])) for i in at]


# --------------------------------------------------------------------------- optima


@dataclass(frozen=True)
class _Around:
    """An optimum ratio and the grid around it: the bracketing grid indices (one step each
    side of a grid optimum, the two grid points around a refined one)."""

    ratio: float
    grid: FloatArray
    lo: int
    hi: int


def _around(ratio: float, grid: FloatArray) -> _Around:
    j = int(np.argmin(np.abs(grid - ratio)))
    if abs(grid[j] - ratio) <= _TOL:
        return _Around(ratio, grid, max(j - 1, 0), min(j + 1, grid.size - 1))
    hi = int(np.searchsorted(grid, ratio))
    return _Around(ratio, grid, max(hi - 1, 0), min(hi, grid.size - 1))


def _structural(a: _Around, rest_stop: str | None) -> list[tuple[str, str]]:
    """The ϑ = 0 and ϑ = 1 jumps and the grid's edges: (kind, message) pairs. ``rest_stop``
    None: the static wing's pitch emerges (simulated wing dynamics, free hinge), so there is
    no rest-stop assumption and no rest-stop jump to warn of."""
    r, g = a.ratio, a.grid
    out: list[tuple[str, str]] = []
    if rest_stop is None:
        pass
    elif g[0] <= _TOL and r <= _TOL:
        out.append(
            (
                "at_rest_stop",
                f"the optimum is the static wing, resting on the φ_{rest_stop} stop "
                "(pitch.rest_stop, an assumption): it and every gain over ϑ = 0 depend on that "
                "stop",
            )
        )
    elif g[0] <= _TOL and g.size > 1 and r <= g[1] + _TOL:
        out.append(
            (
                "near_rest_stop_jump",
                f"within one grid step (Δϑ = {g[1]:.3g}) above ϑ = 0, where the static wing's "
                f"rest stop (φ_{rest_stop}, pitch.rest_stop) makes the model jump: any flapping "
                "at all, however slow, moves the pitch onto the other stop "
                "(refine the ratios near 0, or check pitch.rest_stop)",
            )
        )
    if g[-1] >= 1 - _TOL and r >= 1 - _TOL:
        out.append(
            ("at_motor_off", "the optimum is ϑ = 1: the rotation motor is off (passive rotation)")
        )
    elif g[-1] >= 1 - _TOL and g.size > 1 and r >= g[-2] - _TOL:
        out.append(
            (
                "near_motor_off_jump",
                f"within one grid step (Δϑ = {1 - g[-2]:.3g}) below ϑ = 1, where the rotation "
                "motor switches off and the rotor turns passively",
            )
        )
    edge = (abs(r - g[0]) <= _TOL and g[0] > _TOL) or (abs(r - g[-1]) <= _TOL and g[-1] < 1 - _TOL)
    if edge:
        out.append(
            (
                "grid_edge",
                f"at the edge of the swept ratios ({g[0]:g}–{g[-1]:g}): the optimum may lie "
                "outside them",
            )
        )
    return out


def _infeasible_neighbours(a: _Around, feasible: NDArray[np.bool_], reason: Any) -> list[str]:
    out = []
    for j in sorted({a.lo, a.hi}):
        if not feasible[j] and abs(a.grid[j] - a.ratio) > _TOL:
            out.append(f"next to ϑ = {a.grid[j]:g}, which is infeasible ({reason[j]})")
    return out


def _polar(a: _Around, alpha: dict[str, FloatArray], jumps: list[Jump]) -> list[str]:
    """Stroke-mean α* [deg] at the bracketing grid points crossing a C_L jump."""
    out = []
    for stroke, values in alpha.items():
        v = values[[a.lo, a.hi]]
        if not np.all(np.isfinite(v)):
            continue
        lo, hi = float(np.min(v)), float(np.max(v))
        for jump in jumps:
            if lo <= jump.alpha_deg <= hi and lo < hi:
                out.append(
                    f"the {stroke}stroke mean α* (75 % span) crosses the polar's C_L jump "
                    f"({jump.delta_cl:+.2g} at α = {jump.alpha_deg + 0.0:g}°) between "
                    f"ϑ = {a.grid[a.lo]:g} and {a.grid[a.hi]:g} ({v[0]:.3g}° → {v[1]:.3g}°)"
                )
    return out


def _records(
    of: str,
    a: _Around,
    model: Model,
    f_hz: float | None,
    feasible: NDArray[np.bool_],
    reason: Any,
    alpha: dict[str, FloatArray],
    jumps: list[Jump],
) -> list[dict[str, Any]]:
    cfg = model.cfg
    # the static wing's pitch emerges where the dynamics are simulated with a free hinge
    settles = model.wing_dynamics.emergent_mu and cfg.dynamics.hinge == "free"
    pairs = _structural(a, None if settles else cfg.pitch.rest_stop)
    pairs += [("next_to_infeasible", m) for m in _infeasible_neighbours(a, feasible, reason)]
    pairs += [("near_polar_jump", m) for m in _polar(a, alpha, jumps)]
    out: list[dict[str, Any]] = []
    for kind, message in pairs:
        rec: dict[str, Any] = {"kind": kind, "of": of, "message": message}
        if kind == "near_rest_stop_jump" and f_hz is not None:
            rec["frequency_hz"] = f_hz  # how slowly the wing flaps at the optimum [Hz]
        out.append(rec)
    return out


def sweep_warnings(model: Model, ds: xr.Dataset, optimum: list[dict[str, Any]]) -> None:
    """Add a ``warnings`` list to each power's optimum record (in place), for both optima
    (``of``: ``ratio_max_cz`` or ``ratio_max_lift``)."""
    order = np.argsort(ds["ratio"].values)
    grid = ds["ratio"].values[order]
    jumps = polar_jumps(model)
    for row in optimum:
        d = ds.sel(power=row["power_w"])
        feasible = d["feasible"].values[order].astype(bool)
        reason = d["reason"].values[order]
        alpha = {
            "up": d["alpha_up_mean_deg"].values[order],
            "down": d["alpha_down_mean_deg"].values[order],
        }
        f = d["frequency_hz"].values[order]
        warnings: list[dict[str, Any]] = []
        for of in ("ratio_max_cz", "ratio_max_lift"):
            r = row.get(of)
            if r is None:
                continue
            a = _around(float(r), grid)
            f_at = float(np.interp(float(r), grid, f))
            warnings += _records(of, a, model, f_at, feasible, reason, alpha, jumps)
        row["warnings"] = warnings


def efficiency_warnings(model: Model, ds: xr.Dataset, targets: list[dict[str, Any]]) -> None:
    """Add a ``warnings`` list to each lift target's record (in place), about ``ratio_opt``
    (``of``: ``ratio_opt``). The stroke-mean α* of the polar check are evaluated at the
    bracketing grid points' own power and μ (two points per target)."""
    from hfwr.point import evaluate_points

    order = np.argsort(ds["ratio"].values)
    grid = ds["ratio"].values[order]
    jumps = polar_jumps(model)
    for t in targets:
        t["warnings"] = []
        if t["ratio_opt"] is None:
            continue
        d = ds.sel(lift=t["lift_g"])
        feasible = d["feasible"].values[order].astype(bool)
        reason = d["reason"].values[order]
        a = _around(float(t["ratio_opt"]), grid)
        alpha = {"up": np.full(grid.size, np.nan), "down": np.full(grid.size, np.nan)}
        idx = np.array(sorted({a.lo, a.hi}))
        if jumps and np.all(feasible[idx]):
            p = d["power_w"].values[order][idx]
            b = evaluate_points(model, p, grid[idx], d["mu"].values[order][idx])
            alpha["up"][idx] = np.degrees(b.detail.means["alpha_up_mean"])
            alpha["down"][idx] = np.degrees(b.detail.means["alpha_down_mean"])
        j = int(np.argmin(np.abs(grid - a.ratio)))
        f_at = float(d["frequency_hz"].values[order][j])
        t["warnings"] = _records("ratio_opt", a, model, f_at, feasible, reason, alpha, jumps)
