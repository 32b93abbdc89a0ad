"""The model assumptions a report states, written from the configuration it ran.

Every sentence reads its numbers from a :class:`hfwr.config.Config` and its readings from the
strategies' declared attributes (``description``, ``motors_label``, ``label``), so a report of
``my_rotor.toml`` states that rotor's geometry, polar, motors and rest stop (issue 18 item 2).
Each assumption is a record ``{"topic", "text", "drives"}``; ``drives`` says which answers it
moves, so the design report can list the assumptions that drive its answer first.
"""

from __future__ import annotations

from typing import Any

from hfwr.config import Config
from hfwr.readings import resolve_readings

__all__ = ["assumption_texts", "assumptions"]


def _geometry(cfg: Config) -> str:
    g = cfg.geometry
    chord = (
        f"chord {g.chord_m:g} m"
        if g.chord_table is None
        else f"chord from a table over span ({min(g.chord_table.chord_m):g}–"
        f"{max(g.chord_table.chord_m):g} m)"
    )
    return (
        f"Wing geometry ({cfg.name}): {g.n_wings} wings, span {g.span_m:g} m, {chord}, "
        f"flap-hinge offset {g.hinge_offset_m:g} m, {g.n_elements} blade elements per wing; "
        "the paper gives none of these."
    )


def _polar(cfg: Config) -> str:
    a = cfg.aero
    if a.polar == "dickinson":
        return (
            "C_L, C_D: the Dickinson, Lehmann & Sane (1999) quasi-steady fit, extended "
            f"'{a.dickinson_extension}' outside 0–90° (the paper's digital-twin polar [39] is "
            "not published); with the odd extension C_L jumps at α = 0° and ±90°."
        )
    if a.polar == "sinusoidal":
        return (
            f"C_L, C_D: flat-plate sinusoidal polar, C_L = {a.cl_max:g} sin 2α, "
            f"C_D = {a.cd0:g} + ({a.cd90:g} − {a.cd0:g}) sin² α."
        )
    if a.polar == "linear":
        return (
            f"C_L, C_D: linear lift slope {a.lift_slope_per_rad:.3g} /rad, C_D = {a.cd0_linear:g} "
            "(validation only: no stall)."
        )
    if a.polar == "table":
        return f"C_L, C_D: the tabulated polar {a.table_file}, linearly interpolated."
    source = f" ({a.table_file})" if getattr(a, "table_file", None) else ""
    return f"C_L, C_D: the '{a.polar}' polar{source} (aero.polar)."


def _drive(cfg: Config) -> str:
    rd = resolve_readings(cfg)
    drive = rd.rotation_drive
    if drive.conserves_energy:
        m = cfg.motor
        return (
            f"Rotation speed and draw: {drive.motors_label} ({drive.description}); gears "
            f"{m.rotation_gear_ratio:g}:1 (rotor) and {m.flap_gear_ratio:g}:1 (flap crank), "
            f"supply {m.supply_voltage_v:g} V; the flapping frequency is "
            f"{rd.flap_frequency.description}."
        )
    return (
        "Rotation speed: torque balance of the Eq 18 torque against the cycle-mean aerodynamic "
        f"torque, capped so that shaft power ≤ η·P_rot (η = {cfg.motors.efficiency:g}); the "
        f"flapping frequency is {rd.flap_frequency.description}; bearing friction "
        f"{cfg.motors.friction_torque_nm:g} N m."
    )


def _rest(cfg: Config) -> str:
    p, f = cfg.pitch, cfg.flap
    stop = p.phi_min_deg if p.rest_stop == "min" else p.phi_max_deg
    import math

    return (
        f"A static wing (ϑ = 0) sits at β = {math.degrees(f.beta_rest):g}° on the "
        f"φ_{p.rest_stop} = {stop:g}° stop (pitch.rest_stop, an assumption); every 'gain over "
        "ϑ = 0' is measured against it, and any flapping at all moves the pitch onto the other "
        f"stop (φ_min {p.phi_min_deg:g}°, φ_max {p.phi_max_deg:g}°, k = {p.k:g})."
    )


def assumptions(cfg: Config) -> list[dict[str, Any]]:
    """The assumptions of a run of ``cfg``, each ``{"topic", "text", "drives"}``."""
    rd = resolve_readings(cfg)
    r = cfg.readings
    b_init, b_amp = cfg.flap.centre_amplitude_deg
    coupling = rd.mu_coupling
    return [
        {"topic": "geometry", "text": _geometry(cfg), "drives": "lift, ε, Ω"},
        {"topic": "polar", "text": _polar(cfg), "drives": "lift, ε, C_Z, optimum ϑ"},
        {"topic": "motor model", "text": _drive(cfg), "drives": "Ω, f, ε"},
        {
            "topic": "inflow",
            "text": f"Induced velocity: {rd.inflow.description} over the disc "
            f"π(e + span)² (the paper does not say how v_i is obtained); elements "
            f"{rd.span_weighting.description}.",
            "drives": "lift, Ω",
        },
        {"topic": "rest stop", "text": _rest(cfg), "drives": "ε(0), every gain, optimum ϑ"},
        {
            "topic": "kinematics",
            "text": f"Kinematics: {rd.kinematics.description} (readings.kinematics = "
            f"'{r.kinematics}'); stroke β = {b_init:g}° ± {b_amp:g}° (flap.stroke = "
            f"'{cfg.flap.stroke}').",
            "drives": "lift, C_Z",
        },
        {
            "topic": "μ rule",
            "text": f"μ (Eq 25): {coupling.description}; a sweep uses "
            f"{coupling.sweep_rule.format(mu_fixed=cfg.cycle.mu_fixed)}; Eq 26 uses "
            f"{coupling.efficiency_rule}; mu_factor {cfg.cycle.mu_factor:g}.",
            "drives": "C_Z, the C_Z optimum",
        },
        {
            "topic": "wing inertia",
            "text": "Wing inertia enters only the flap drive's load (a "
            f"{1000 * cfg.geometry.wing_mass_kg:g} g wing; {rd.flap_inertia.description}, "
            f"readings.flap_inertia = '{r.flap_inertia}'); "
            "its effect on the passive pitch, wing flexibility and unsteady effects are not "
            "modelled (as in the paper's model).",
            "drives": "flap power",
        },
    ]


def assumption_texts(cfg: Config) -> list[str]:
    """The sentences of :func:`assumptions`."""
    return [a["text"] for a in assumptions(cfg)]
