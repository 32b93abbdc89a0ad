"""The one registry of sweep output variables: name -> (units, description).

Every variable a power x ratio sweep Dataset holds is listed here once, with its units (SI,
degrees only where the name says so); :func:`hfwr.analysis.sweeps.sweep_dataset` builds the
Dataset in this order and the CLI prints units from it.
"""

from __future__ import annotations

from hfwr.readings import LOSS_PARTS

__all__ = ["VARIABLES"]

_LOSS_TEXT = {
    "power_shaft_w": "shaft power at the gear output",
    "loss_copper_w": "copper loss I^2 (R + R_s)",
    "loss_brush_w": "brush contact loss V_b I",
    "loss_no_load_w": "no-load loss I0 E",
    "loss_gear_w": "gear mesh and friction loss",
}

VARIABLES: dict[str, tuple[str, str]] = {
    # name: (units, description)
    "throttle_input": ("%", "input throttle Thr_input (Eq 22)"),
    "throttle_flap": ("%", "flap-motor throttle (Eq 19)"),
    "throttle_rot": ("%", "rotation-motor throttle (Eq 19)"),
    "frequency_hz": ("Hz", "flapping frequency (Eq 18)"),
    "omega_rad_s": ("rad/s", "rotation speed from the torque balance"),
    "induced_velocity_m_s": ("m/s", "uniform momentum induced velocity"),
    "mu": ("1", "upstroke fraction used as Eq 23's weight (Eq 25)"),
    "mu_kinematic": ("1", "upstroke fraction of the kinematics (Eqs 3-12)"),
    "cz_mean": ("1", "cycle-averaged lift coefficient C_Z (Eq 23)"),
    "cx_mean": ("1", "cycle-averaged in-plane force coefficient C_X (Eq 23 form)"),
    "cz_up": ("1", "upstroke mean C_z"),
    "cz_down": ("1", "downstroke mean C_z"),
    "cx_up": ("1", "upstroke mean C_x"),
    "cx_down": ("1", "downstroke mean C_x"),
    "cl_up": ("1", "upstroke mean C_L"),
    "cl_down": ("1", "downstroke mean C_L"),
    "cd_up": ("1", "upstroke mean C_D"),
    "cd_down": ("1", "downstroke mean C_D"),
    "cl_mean": ("1", "mu-weighted C_L (Eq 23 form)"),
    "cd_mean": ("1", "mu-weighted C_D (Eq 23 form)"),
    "cf_up": ("1", "upstroke force coefficient C_f,up (Eq 24)"),
    "alpha_up_integral_deg": (
        "deg",
        "time integral of alpha* over the upstroke, in cycle units, 75 % span",
    ),
    "alpha_up_mean_deg": ("deg", "upstroke mean alpha* at 75 % span"),
    "alpha_down_mean_deg": ("deg", "downstroke mean alpha* at 75 % span"),
    "lift_n": ("N", "cycle-mean vertical force of all wings"),
    "lift_g": ("g", "cycle-mean lift in grams-force"),
    "efficiency_g_per_w": (
        "g/W",
        "power efficiency epsilon = L / P (Eq 26), P = power_electrical_w (drawn)",
    ),
    "torque_nm": ("N m", "cycle-mean aerodynamic torque about the rotation axis"),
    "motor_torque_nm": ("N m", "torque the rotation motor delivers"),
    "power_flap_w": ("W", "flap-motor electrical power (Eq 17)"),
    "power_rot_w": ("W", "rotation-motor electrical power (Eq 17)"),
    "power_rot_aero_w": ("W", "rotation shaft power Omega (Q + friction)"),
    "power_rot_electrical_w": ("W", "rotation motor's electrical power under readings.motor_model"),
    "power_flap_electrical_w": (
        "W",
        "flap motor's electrical power (Eq 17, or DC with flap_frequency load)",
    ),
    "power_electrical_w": (
        "W",
        "electrical power both motors draw (epsilon's P; P_total under the Eq 17 fits)",
    ),
    "power_flap_aero_w": ("W", "mean flapping power put into the air"),
    "power_flap_drive_w": (
        "W",
        "mean power the flap drive delivers: air plus wing inertia (readings.flap_inertia)",
    ),
    **{
        f"{m}_motor_{k}": ("W", f"{name} DC motor: {_LOSS_TEXT[k]} (readings.motor_model dc)")
        for m, name in (("rot", "rotation"), ("flap", "flap"))
        for k in LOSS_PARTS
    },
    # issue 14 hook: readings.wing_dynamics = "simulated" only
    "k_effective": ("1", "share of the cycle the wing rests on a pitch stop (simulated)"),
    "k_up": ("1", "share of the upstroke on a pitch stop (simulated)"),
    "k_down": ("1", "share of the downstroke on a pitch stop (simulated)"),
    "omega_ripple": ("1", "(max - min) / mean of Omega over the cycle (simulated)"),
    "energy_balance_rel": ("1", "relative energy balance over the cycle (simulated)"),
    "periodic_residual": ("1", "scaled change of the section state over the cycle (simulated)"),
    "rest_pitch_deg": ("deg", "pitch where a standing wing settles (simulated; NaN if flapping)"),
    "pitch_mean_deg": ("deg", "cycle-mean pitch (simulated)"),
    "iterations": ("1", "torque-balance iterations"),
    "residual_nm": ("N m", "torque-balance residual"),
    "converged": ("1", "the point's equilibrium converged"),
    "feasible": ("1", "throttles in range, equilibrium found, energy within supply"),
    "closure": (
        "",
        "what set Omega: torque, power, dc, overrun, passive, stalled or prescribed",
    ),
    "reason": ("", "why the point is infeasible ('' if feasible)"),
    "status": ("1", "why the point is infeasible as a code (hfwr.status.Status; 0 = feasible)"),
    # issue 13: the rotor's figure of merit and the Reynolds range its elements meet
    "figure_of_merit": (
        "1",
        "figure of merit T^1.5 / sqrt(2 rho A) / P_shaft, shaft-power based: P_shaft = "
        "power_rot_aero_w + power_flap_drive_w (the drives' mechanical power, not the "
        "electrical), A = pi (e + span)^2; negative where lift < 0, 0 where lift = 0",
    ),
    "reynolds_min": ("1", "smallest element Reynolds number |W| c / nu met over the cycle"),
    "reynolds_max": ("1", "largest element Reynolds number |W| c / nu met over the cycle"),
}
"""Every output variable of a sweep: ``{name: (units, description)}`` (the one registry)."""
