"""A model and its operating points packed for the compiled integrator (issue 14).

:class:`Packed` holds the shared arrays (aerodynamic constants, dynamics constants, the wing's
mass moments, the blade elements, the polar); :func:`point_parameters` the per-point table
(the crank's and the rotor's drive, the hinge mode, the induced velocity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.dynamics import kernel as K
from hfwr.dynamics.forces import (
    C_AM,
    C_COP,
    C_CPSI,
    C_E,
    C_NU,
    C_NW,
    C_RHO,
    C_ROT,
    C_SPSI,
    C_VX,
    C_VY,
    C_VZ,
    C_X0,
)
from hfwr.dynamics.mass import WingMass, wing_mass
from hfwr.physics.aero.hinge_moment import centre_of_pressure_code
from hfwr.physics.motor import DCMotor, duty, motors_from_config, operate
from hfwr.physics.power import PowerSplit
from hfwr.readings import Model

__all__ = ["HINGE_MODES", "Packed", "crank_rest_angle", "pack", "point_parameters"]

#: ``dynamics.hinge`` -> the kernel's hinge mode
HINGE_MODES = {"free": 0.0, "prescribed": 1.0}

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Packed:
    """The shared inputs of :func:`hfwr.dynamics.kernel.integrate` for one model."""

    c: FloatArray
    d: FloatArray
    wm: FloatArray
    mass: WingMass
    r: FloatArray
    chord: FloatArray
    dr: FloatArray
    polar: tuple[int, FloatArray, FloatArray, FloatArray, FloatArray]
    flap_motor: DCMotor
    rotation_motor: DCMotor

    def kernel_args(self) -> tuple[Any, ...]:
        """(d, wm, c, r, chord, dr, code, params, t_alpha, t_cl, t_cd)."""
        return (self.d, self.wm, self.c, self.r, self.chord, self.dr, *self.polar)


def pack(model: Model) -> Packed:
    """The shared arrays of a model (its ``[dynamics]``, geometry, air and polar)."""
    cfg, blade = model.cfg, model.blade
    env, dyn, geo = cfg.environment, cfg.dynamics, cfg.geometry
    c = np.zeros(13)
    c[C_E], c[C_NW], c[C_RHO] = blade.hinge_offset, float(blade.n_wings), env.air_density_kg_m3
    c[C_VX], c[C_VY], c[C_VZ] = env.hub_inflow_m_s
    psi = math.radians(env.azimuth_deg)
    c[C_SPSI], c[C_CPSI] = math.sin(psi), math.cos(psi)
    c[C_X0] = geo.pitch_axis_frac
    c[C_COP] = float(centre_of_pressure_code(cfg.aero.centre_of_pressure))
    c[C_ROT] = float(cfg.aero.rotational_circulation)
    c[C_AM] = float(cfg.aero.added_mass)
    c[C_NU] = 1.0
    polar = model.polar.kernel_args()
    wm = wing_mass(blade.r, blade.chord, blade.dr, geo.wing_mass_kg, geo.pitch_axis_frac)
    motors = motors_from_config(cfg.motor)
    fm, rm = motors["flap"], motors["rotation"]
    d = np.zeros(K.ND)
    j_m = dyn.motor_rotor_inertia_kg_m2
    d[K.D_JC] = dyn.crank_inertia_kg_m2 + fm.gear_ratio**2 * j_m
    d[K.D_JR] = dyn.hub_inertia_kg_m2 + rm.gear_ratio**2 * j_m
    d[K.D_G], d[K.D_DAMP] = dyn.gravity_m_s2, dyn.hinge_damping_nm_s
    d[K.D_REST], d[K.D_STICK] = dyn.restitution, dyn.stick_rate_rad_s
    d[K.D_PHMIN], d[K.D_PHMAX] = cfg.pitch.phi_min, cfg.pitch.phi_max
    d[K.D_B0], d[K.D_BA] = cfg.flap.beta_init, cfg.flap.beta_amp
    d[K.D_K] = cfg.pitch.k
    d[K.D_PERIODIC] = float(model.kinematics.periodic)
    d[K.D_FRIC_ROT] = cfg.motors.friction_torque_nm
    d[K.D_NW], d[K.D_E] = float(blade.n_wings), blade.hinge_offset
    return Packed(
        c=c,
        d=d,
        wm=wm.as_array(),
        mass=wm,
        r=np.ascontiguousarray(blade.r, float),
        chord=np.ascontiguousarray(blade.chord, float),
        dr=np.ascontiguousarray(blade.dr, float),
        polar=polar,
        flap_motor=fm,
        rotation_motor=rm,
    )


def crank_rest_angle(model: Model) -> float:
    """The crank angle [rad] of a standing crank: beta(psi) = ``flap.rest_deg`` (the stroke
    bottom, psi = 0, by default), clipped into the stroke."""
    f = model.cfg.flap
    amp = f.beta_amp
    if amp <= 0.0:
        return 0.0
    return float(np.arccos(np.clip((f.beta_init - f.beta_rest) / amp, -1.0, 1.0)))


def _dc_columns(pp: FloatArray, cols: tuple[int, ...], motor: DCMotor, thr: FloatArray) -> None:
    """The DC motor's (D V_s, V_b, R + R_s, I0, Kv, N, eta, Q_f) at throttle ``thr`` [%]."""
    v = duty(motor, np.clip(thr, 0.0, 100.0)) * motor.supply_voltage_v
    vals = (
        motor.brush_drop_v,
        motor.total_resistance_ohm,
        motor.no_load_current_a,
        motor.kv_rad_s_per_v,
        motor.gear_ratio,
        motor.gear_efficiency,
        motor.friction_torque_nm,
    )
    pp[:, cols[0]] = v
    for col, val in zip(cols[1:], vals, strict=True):
        pp[:, col] = val


def point_parameters(
    model: Model,
    packed: Packed,
    split: PowerSplit,
    crank_mode: NDArray[np.int64],
    rot_mode: NDArray[np.int64],
    v_i: FloatArray,
) -> FloatArray:
    """The per-point table pp (P, NPP) of the kernel: the flap motor's DC constants at the flap
    throttle, the rotation drive (the Eq 18 fit's torque, cap and Eq 17 power, or the DC
    constants and free-running draw), the modes, the induced velocity [m/s]."""
    n = split.power_w.size
    pp = np.zeros((n, K.NPP))
    pp[:, K.PP_CRANK] = crank_mode
    f_cols = (K.PP_FV, K.PP_FVB, K.PP_FRT, K.PP_FI0, K.PP_FKV, K.PP_FN, K.PP_FETA, K.PP_FQF)
    _dc_columns(pp, f_cols, packed.flap_motor, split.throttle_flap)
    pp[:, K.PP_ROT] = rot_mode
    torque, limit, _ = model.rotation_drive.drive(split.throttle_rot)
    pp[:, K.PP_RM] = torque
    pp[:, K.PP_RCAP] = np.where(np.isfinite(limit), limit, 0.0)
    pp[:, K.PP_RPEL] = split.power_rot_w
    r_cols = (K.PP_RV, K.PP_RVB, K.PP_RRT, K.PP_RI0, K.PP_RKV, K.PP_RN, K.PP_RETA, K.PP_RQF)
    rm = packed.rotation_motor
    _dc_columns(pp, r_cols, rm, split.throttle_rot)
    thr = np.clip(split.throttle_rot, 0.0, 100.0)
    free = operate(rm, thr, load_torque_nm=np.zeros_like(thr))
    pp[:, K.PP_RPFREE] = np.where(thr > 0, np.nan_to_num(free.power_electrical_w), 0.0)
    pp[:, K.PP_HINGE] = HINGE_MODES[model.cfg.dynamics.hinge]
    pp[:, K.PP_VI] = v_i
    pp[:, K.PP_PSIREST] = crank_rest_angle(model)
    return pp
