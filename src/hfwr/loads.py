"""Cycle-mean loads of a batch of operating points: Eqs 1-16 over one flapping cycle.

Every function works on 1-D batches of points (one entry per point) at given f [Hz], mu,
Omega [rad/s] and v_i [m/s]; no Python loop runs over points, elements or time samples.
:func:`evaluate_cycle` is the single code path the equilibrium solvers call; the kinematics
(Eqs 3-12) and Eqs 1-2, 13-16 with the polar and the span sums are compiled
(:func:`hfwr.physics.kinematics.cycle_motion`, :func:`hfwr.physics.aero.kernel.span_sums`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.physics.aero.hinge_moment import centre_of_pressure_code
from hfwr.physics.aero.kernel import (
    EXTRA_HISTORY_FIELDS,
    HISTORY_FIELDS,
    CycleSums,
    cycle_sums,
    cycle_tangents,
)
from hfwr.physics.aero.pitch_rates import pitch_rates
from hfwr.physics.kinematics import WingMotion, stroke_phases
from hfwr.readings import Model

__all__ = [
    "CycleDetail",
    "CycleLoads",
    "CycleTangents",
    "cycle_detail",
    "cycle_loads",
    "evaluate_cycle",
    "evaluate_cycle_tangents",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class CycleLoads:
    """Cycle-mean loads of all wings for a batch of points (shape ``(P,)`` each).

    thrust_n: mean vertical force on the hub [N]; torque_nm: mean aerodynamic torque about the
    rotation axis [N m] (positive resists the rotation); flap_power_w: mean power the flapping
    motion puts into the air [W]. The rotor's aerodynamic power is torque * Omega [W].
    flap_drive_w: mean power the flap drive must deliver [W] (``model.flap_inertia``): under
    "dissipated" the mean of the positive part of the aerodynamic plus inertial power (wing
    acceleration and centrifugal moment about the flap hinge), under "recovered" the signed
    aerodynamic mean (the inertial part averages to zero over a cycle).
    """

    thrust_n: FloatArray
    torque_nm: FloatArray
    flap_power_w: FloatArray
    flap_drive_w: FloatArray


@dataclass(frozen=True)
class CycleDetail:
    """Time histories and stroke means for a batch of points.

    Histories have shape ``(P, 2n)`` (n samples per stroke, phases ``s``). ``beta_star`` and
    ``alpha`` are taken at the reference element nearest 75 % span; the wing coefficients
    ``c_z``, ``c_x``, ``c_l``, ``c_d`` average the elements (``model.span_weighting``);
    ``thrust_t`` and ``torque_t`` sum all elements and wings. Stroke means (``*_up``,
    ``*_down``) are plain means over each stroke's samples, as Eq 23 writes them.

    ``re_min``, ``re_max`` (P,): the smallest and largest element Reynolds number
    Re = |W| c / nu met over the cycle [-]; ``hinge_moment`` (P, 2n): the aerodynamic moment
    about the pitch axis of one wing, summed over its span [N m], positive nose-up
    (:func:`hfwr.physics.aero.hinge_moment.element_hinge_moment_scalar`; with the unsteady
    terms where they are switched on). None where a producer does not give them.
    """

    s: FloatArray
    weight: FloatArray
    beta: FloatArray
    beta_dot: FloatArray
    phi: FloatArray
    beta_star: FloatArray
    alpha: FloatArray
    c_z: FloatArray
    c_x: FloatArray
    c_l: FloatArray
    c_d: FloatArray
    thrust_t: FloatArray
    torque_t: FloatArray
    loads: CycleLoads
    means: dict[str, FloatArray]
    re_min: FloatArray | None = None
    re_max: FloatArray | None = None
    hinge_moment: FloatArray | None = None


def evaluate_cycle(
    model: Model,
    f: FloatArray,
    mu: FloatArray,
    omega: FloatArray,
    v_i: FloatArray,
    detail: bool = False,
) -> tuple[CycleLoads, dict[str, Any]]:
    """Blade-element loads over one cycle for each point (Eqs 1-16); the single code path.

    ``f`` [Hz], ``mu``, ``omega`` [rad/s], ``v_i`` [m/s] are 1-D float arrays of one length.
    With ``detail`` the second result holds the histories :func:`cycle_detail` needs.
    """
    cfg, blade = model.cfg, model.blade
    n = model.n_samples
    if model.counter is not None:
        model.counter.add(f.size, f.size * blade.r.size * 2 * n)
    s, w = stroke_phases(mu, n)  # (P, 2n)
    motion = model.kinematics.cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    thrust_t, torque_t, flap_power_t, hist, sums = _span_sums(
        model, omega, v_i, motion, detail, f, mu
    )
    flap_power_w = np.sum(w * flap_power_t, axis=-1)
    loads = CycleLoads(
        thrust_n=np.sum(w * thrust_t, axis=-1),
        torque_nm=np.sum(w * torque_t, axis=-1),
        flap_power_w=flap_power_w,
        flap_drive_w=model.flap_inertia.drive_power(flap_power_t, flap_power_w, w, motion, omega),
    )
    if not detail:
        return loads, {}
    extra: dict[str, Any] = dict(zip(HISTORY_FIELDS, hist, strict=True))
    assert sums.re_range is not None and sums.extra is not None
    extra.update(dict(zip(EXTRA_HISTORY_FIELDS, sums.extra, strict=True)))
    extra["re_range"] = sums.re_range
    extra.update(
        s=s,
        w=w,
        motion=motion,
        thrust_t=thrust_t,
        torque_t=torque_t,
        chord=blade.chord[None, :, None],
        dr=blade.dr[None, :, None],
    )
    return loads, extra


def _span_sums(
    model: Model,
    omega: FloatArray,
    v_i: FloatArray,
    motion: WingMotion,
    detail: bool,
    f: FloatArray,
    mu: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, CycleSums]:
    """Thrust [N], torque [N m] and flap power [W] of all wings per time sample, (P, 2n) each,
    from the fused kernel (:func:`hfwr.physics.aero.kernel.cycle_sums`); with ``detail`` also
    its per-element histories (HISTORY_FIELDS x P x n_elements x 2n, else a placeholder) and
    the kernel's Reynolds range and extra histories (Re, unsteady forces, hinge moment).

    With ``aero.rotational_circulation`` or ``aero.added_mass`` on, the pitch rates of the
    prescribed stepping (:func:`hfwr.physics.aero.pitch_rates.pitch_rates`, at the phases of
    ``motion``) and the flap acceleration give the unsteady forces, which join Eq 16's in the
    sums; with both off the kernel runs exactly Eqs 1-2 and 13-16 (bit for bit).
    """
    cfg, blade = model.cfg, model.blade
    env, aero = cfg.environment, cfg.aero
    shape = (len(HISTORY_FIELDS), *motion.beta.shape[:1], blade.r.size, motion.beta.shape[1])
    hist = np.empty(shape) if detail else None
    rates = None
    if aero.rotational_circulation or aero.added_mass:
        phi_dot, phi_ddot = pitch_rates(
            cfg.pitch, f, mu, motion.s, periodic=model.kinematics.periodic
        )
        rates = np.stack([np.asarray(motion.beta_ddot, dtype=np.float64), phi_dot, phi_ddot])
    sums = cycle_sums(
        blade.r,
        blade.chord,
        blade.dr,
        float(blade.hinge_offset),
        float(blade.n_wings),
        float(env.air_density_kg_m3),
        np.asarray(env.hub_inflow_m_s, dtype=np.float64),
        float(np.radians(env.azimuth_deg)),
        np.ascontiguousarray(omega, dtype=np.float64),
        np.ascontiguousarray(v_i, dtype=np.float64),
        np.ascontiguousarray(motion.beta, dtype=np.float64),
        np.ascontiguousarray(motion.beta_dot, dtype=np.float64),
        np.ascontiguousarray(motion.phi, dtype=np.float64),
        model.polar.kernel_args(),
        nu=env.kinematic_viscosity_m2_s,
        hist=hist,
        rates=rates,
        rotational=aero.rotational_circulation,
        added_mass=aero.added_mass,
        pitch_axis_frac=cfg.geometry.pitch_axis_frac,
        cop_code=centre_of_pressure_code(aero.centre_of_pressure),
        reynolds_range=detail,
        extra_history=detail,
    )
    placeholder = np.empty((1, 1, 1, 1))
    return sums.thrust, sums.torque, sums.flap_power, placeholder if hist is None else hist, sums


def _f64(a: Any) -> FloatArray:
    return np.atleast_1d(np.asarray(a, dtype=float))


def cycle_loads(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray
) -> CycleLoads:
    """Cycle-mean loads for each point at given f [Hz], mu, Omega [rad/s], v_i [m/s]."""
    return evaluate_cycle(model, _f64(f), _f64(mu), _f64(omega), _f64(v_i))[0]


def cycle_detail(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray
) -> CycleDetail:
    """Loads plus histories and stroke-mean coefficients for each point (Eqs 13-16, 23)."""
    f, mu, omega, v_i = map(_f64, (f, mu, omega, v_i))
    loads, x = evaluate_cycle(model, f, mu, omega, v_i, detail=True)
    n = model.n_samples
    q = np.square(x["w_x"]) + np.square(x["w_z"])
    wt = model.span_weighting.weights(q, x["chord"], x["dr"])
    tot = np.sum(wt, axis=1, keepdims=True)
    flat = np.broadcast_to(x["dr"] / np.sum(x["dr"]), q.shape)
    wt = np.where(tot > 0, wt / np.where(tot > 0, tot, 1.0), flat)

    def span(a: FloatArray) -> FloatArray:
        return np.asarray(np.sum(wt * a, axis=1))

    c = {name: span(x[name]) for name in ("c_z", "c_x", "c_l", "c_d")}
    ref = int(np.argmin(np.abs(model.blade.r - 0.75 * model.blade.span)))
    means: dict[str, FloatArray] = {}
    for name, arr in c.items():
        means[f"{name}_up"] = np.mean(arr[:, :n], axis=-1)
        means[f"{name}_down"] = np.mean(arr[:, n:], axis=-1)
    alpha_ref = x["alpha"][:, ref, :]
    # time-integral of the reference element's alpha* over the upstroke, in cycle-phase units
    means["alpha_up_integral"] = np.sum(x["w"][:, :n] * alpha_ref[:, :n], axis=-1)
    means["alpha_up_mean"] = np.mean(alpha_ref[:, :n], axis=-1)
    means["alpha_down_mean"] = np.mean(alpha_ref[:, n:], axis=-1)
    motion = x["motion"]
    return CycleDetail(
        s=x["s"],
        weight=x["w"],
        beta=motion.beta,
        beta_dot=motion.beta_dot,
        phi=motion.phi,
        beta_star=x["b_star"][:, ref, :],
        alpha=alpha_ref,
        thrust_t=x["thrust_t"],
        torque_t=x["torque_t"],
        loads=loads,
        means=means,
        re_min=x["re_range"][:, 0],
        re_max=x["re_range"][:, 1],
        hinge_moment=np.sum(x["m_pitch"], axis=1),
        **c,
    )


@dataclass(frozen=True)
class CycleTangents:
    """Exact derivatives of :class:`CycleLoads` in (Omega [rad/s], v_i [m/s], f [Hz]), shape
    (3, P) each (rows: :data:`hfwr.physics.aero.kernel.TANGENT_DIRECTIONS`): e.g.
    ``torque_nm[0]`` = dQ/dOmega [N m s/rad], ``thrust_n[1]`` = dT/dv_i [N s/m],
    ``flap_drive_w[2]`` = dP_drive/df [W s]."""

    thrust_n: FloatArray
    torque_nm: FloatArray
    flap_power_w: FloatArray
    flap_drive_w: FloatArray


def evaluate_cycle_tangents(
    model: Model, f: FloatArray, mu: FloatArray, omega: FloatArray, v_i: FloatArray
) -> tuple[CycleLoads, CycleTangents]:
    """:func:`evaluate_cycle` (without detail) and the loads' exact derivatives in (Omega,
    v_i, f), from one pass of the compiled kernel (:func:`hfwr.physics.aero.kernel.cycle_tangents`)
    and the flap drive's own (``model.flap_inertia.drive_power_tangents``). Counted as one
    evaluation per point (``model.counter.add_tangent``)."""
    cfg, blade, env = model.cfg, model.blade, model.cfg.environment
    n = model.n_samples
    if model.counter is not None:
        model.counter.add_tangent(f.size, f.size * blade.r.size * 2 * n)
    s, w = stroke_phases(mu, n)
    motion = model.kinematics.cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    polar = model.polar.kernel_args()
    c = cycle_tangents(
        blade.r,
        blade.chord,
        blade.dr,
        float(blade.hinge_offset),
        float(blade.n_wings),
        float(env.air_density_kg_m3),
        np.asarray(env.hub_inflow_m_s, dtype=np.float64),
        float(np.radians(env.azimuth_deg)),
        np.ascontiguousarray(omega, dtype=np.float64),
        np.ascontiguousarray(v_i, dtype=np.float64),
        np.ascontiguousarray(f, dtype=np.float64),
        motion.beta,
        motion.beta_dot,
        motion.phi,
        polar,
        nu=env.kinematic_viscosity_m2_s,
    )
    flap_power_w = np.sum(w * c.flap_power, axis=-1)
    d_flap_power = np.sum(w * c.d_flap_power, axis=-1)
    drive, d_drive = model.flap_inertia.drive_power_tangents(
        c.flap_power, c.d_flap_power, flap_power_w, d_flap_power, w, motion, omega, f
    )
    loads = CycleLoads(
        thrust_n=np.sum(w * c.thrust, axis=-1),
        torque_nm=np.sum(w * c.torque, axis=-1),
        flap_power_w=flap_power_w,
        flap_drive_w=drive,
    )
    tangents = CycleTangents(
        thrust_n=np.sum(w * c.d_thrust, axis=-1),
        torque_nm=np.sum(w * c.d_torque, axis=-1),
        flap_power_w=d_flap_power,
        flap_drive_w=d_drive,
    )
    return loads, tangents
