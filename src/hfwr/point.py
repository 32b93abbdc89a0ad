"""Operating points: (P_total, ratio, mu) to throttles, f, Omega, v_i, forces, lift and efficiency.

:func:`evaluate_points` is the batch engine every analysis uses; :func:`operating_point` wraps
it for one point and returns a frozen result with time histories. Energy is checked at every
point: the rotation motor's shaft power (Omega times aerodynamic plus friction torque) and the
flap drive's power may not exceed what each motor gives under its reading (eta times Eq 17's
electrical power, or the DC model's draw).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.config import Config
from hfwr.equilibrium import Drive, Equilibrium, WarmStart, solve_equilibrium
from hfwr.errors import InputError
from hfwr.loads import CycleDetail, cycle_detail
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.figure_of_merit import figure_of_merit
from hfwr.physics.cycle import cycle_lift_coefficient, upstroke_force_coefficient
from hfwr.physics.kinematics import check_mu
from hfwr.physics.power import PowerSplit, check_power, check_ratio, split_power
from hfwr.readings import Model, build_model, resolve_readings
from hfwr.status import Status, first_failure, reasons, where_failed

__all__ = [
    "EFFICIENCY_POWER",
    "G0",
    "SHAFT_POWER_FLOOR",
    "OperatingPoint",
    "PointBatch",
    "evaluate_points",
    "flap_from_load",
    "merge_batches",
    "operating_point",
    "point_figure_of_merit",
    "reynolds_range",
    "rotation_drive",
]

FloatArray = NDArray[np.float64]
G0 = 9.80665
"""Standard gravity [m/s^2], for lift in grams-force."""
EFFICIENCY_POWER = "electrical_drawn"
"""Which power ε (Eq 26) divides by, as every JSON that reports ε names it
(``efficiency_power``): the electrical power the motors actually draw under
``readings.motor_model`` (``power_electrical_w``), P_total under the Eq 17 fits."""


@dataclass(frozen=True)
class PointBatch:
    """Every quantity of a batch of operating points, 1-D arrays of one length.

    ``status`` is a :class:`hfwr.status.Status` per point (``feasible`` where OK, ``reason``
    its text). ``power_rot_cap_w`` / ``power_flap_cap_w`` are what each motor can give under
    its reading [W] (the energy checks' caps), named ``rot_cap_name`` / ``flap_cap_name``.
    """

    split: PowerSplit
    mu: FloatArray
    equilibrium: Equilibrium
    detail: CycleDetail
    power_rot_aero_w: FloatArray
    power_flap_aero_w: FloatArray
    status: NDArray[np.int8]
    power_rot_electrical_w: FloatArray
    power_flap_electrical_w: FloatArray
    power_rot_cap_w: FloatArray
    power_flap_cap_w: FloatArray
    rot_cap_name: str
    flap_cap_name: str
    rotation_motor: Any = None  # hfwr.physics.motor.MotorState under readings.motor_model = "dc"
    # per-point energy flow of the DC motors (keys in LOSS_PARTS), None without them
    motor_losses: dict[str, FloatArray] | None = None

    def warm_start(self) -> WarmStart:
        """The solved points as the start of their neighbours (continuation)."""
        return self.equilibrium.warm_start()

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """Throttles in range, equilibrium found, energy within supply."""
        return np.asarray(self.status == Status.OK)

    def reason_values(self) -> dict[str, Any]:
        """The numbers the messages of :data:`hfwr.status.MESSAGES` are formatted from."""
        sp, eq = self.split, self.equilibrium
        return {
            "throttle_flap": sp.throttle_flap,
            "throttle_rot": sp.throttle_rot,
            "throttle_min": sp.throttle_min_pct,
            "throttle_max": sp.throttle_max_pct,
            "omega": eq.omega,
            "rot_need": self.power_rot_aero_w,
            "rot_cap": self.power_rot_cap_w,
            "rot_cap_name": self.rot_cap_name,
            "flap_need": eq.loads.flap_drive_w,
            "flap_cap": self.power_flap_cap_w,
            "flap_cap_name": self.flap_cap_name,
        }

    @property
    def reason(self) -> NDArray[np.str_]:
        """Why each point is infeasible (``""`` if feasible), from its status and numbers."""
        return reasons(self.status, **self.reason_values())

    @property
    def lift_n(self) -> FloatArray:
        """Cycle-mean vertical force of all wings [N] (time-weighted by the kinematic mu)."""
        return self.equilibrium.loads.thrust_n

    @property
    def lift_g(self) -> FloatArray:
        """Mean lift in grams-force [g]."""
        return self.lift_n / G0 * 1000.0

    @property
    def power_electrical_w(self) -> FloatArray:
        """Electrical power both motors draw [W] under ``readings.motor_model``: Eq 17's
        P_rot + P_flap = P_total under the fits; the DC models' own draw under ``dc`` (and
        under ``flap_frequency = "load"`` for the flap motor)."""
        return np.asarray(self.power_rot_electrical_w + self.power_flap_electrical_w, float)

    @property
    def efficiency_g_per_w(self) -> FloatArray:
        """Eq 26: epsilon = L / P [g/W], P the electrical power actually drawn
        (:attr:`power_electrical_w`, :data:`EFFICIENCY_POWER`); the same definition in every
        command, figure and claim. Undefined (NaN) where nothing is drawn."""
        p = self.power_electrical_w
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(p > 0.0, self.lift_g / np.where(p > 0.0, p, 1.0), np.nan)

    @property
    def cf_up(self) -> FloatArray:
        """Eq 24 at each point."""
        m = self.detail.means
        return upstroke_force_coefficient(m["c_z_up"], m["c_x_up"])


def _over_cap(need_w: FloatArray, cap_w: FloatArray, code: Status) -> NDArray[np.int8]:
    """``code`` where ``need_w`` exceeds ``cap_w`` beyond 1e-9 relative plus 1e-9 W: an energy
    check of one motor."""
    tol = 1e-9
    return where_failed(need_w > cap_w * (1 + tol) + tol, code)


def _concat(parts: list[Any]) -> Any:
    """Concatenate dataclasses of 1-D (or (P, ...)) arrays, dicts of arrays, recursively;
    scalars and strings (shared by every part) are kept from the first."""
    first = parts[0]
    if first is None or isinstance(first, (str, int, float)):
        return first
    if dataclasses.is_dataclass(first) and not isinstance(first, type):
        return type(first)(
            **{
                f.name: _concat([getattr(p, f.name) for p in parts])
                for f in dataclasses.fields(first)
            }
        )
    if isinstance(first, dict):
        return {k: _concat([p[k] for p in parts]) for k in first}
    return np.concatenate([np.atleast_1d(p) for p in parts], axis=0)


def _take(obj: Any, idx: NDArray[np.int_]) -> Any:
    """The points ``idx`` of a dataclass of 1-D (or (P, ...)) arrays, dicts of arrays,
    recursively; scalars and strings are kept."""
    if obj is None or isinstance(obj, (str, int, float)):
        return obj
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return type(obj)(
            **{f.name: _take(getattr(obj, f.name), idx) for f in dataclasses.fields(obj)}
        )
    if isinstance(obj, dict):
        return {k: _take(v, idx) for k, v in obj.items()}
    a = np.asarray(obj)
    return a[idx] if a.ndim else obj


def merge_batches(parts: list[PointBatch], index: list[NDArray[np.int_]]) -> PointBatch:
    """One batch of the points of ``parts``, point ``index[i][k]`` of the result being point k
    of ``parts[i]`` (the indices together a permutation of 0 .. n - 1): how a continuation's
    waves are put back in grid order."""
    order = np.argsort(np.concatenate(index), kind="stable")
    return _take(_concat(parts), order)


FM_UNDEFINED = (
    "figure_of_merit undefined: the air drives the rotor (no shaft power into the air for "
    "the thrust)"
)
"""The reason a feasible point gives for a null figure of merit (:func:`point_figure_of_merit`
is NaN where T != 0 and the shaft power is <= 0)."""


SHAFT_POWER_FLOOR = 1e-9
"""A shaft power into the air within this fraction of the power the motors draw counts as
none in the figure of merit (:func:`point_figure_of_merit`; docs/model.md, figure of merit)."""


def point_figure_of_merit(batch: PointBatch, cfg: Config) -> FloatArray:
    """Figure of merit of each point [-] (issue 13), shaft-power based:
    FM = T^1.5 / sqrt(2 rho A) / P_shaft (``figure_of_merit`` of
    :mod:`hfwr.physics.aero.figure_of_merit`), T the cycle-mean lift [N], A = pi (e + span)^2
    the disc of the momentum inflow, and P_shaft the mechanical power the two drives deliver
    to the wings: ``power_rot_aero_w`` (Omega times the aerodynamic plus friction torque; under the
    simulated dynamics the rotation motor's mean shaft power) plus the flap drive's
    ``flap_drive_w`` (under the simulated dynamics the crank's mean power). Not the
    electrical power: motor losses are not the rotor's. 0 where T = 0, negative where T < 0.
    A shaft power within :data:`SHAFT_POWER_FLOOR` of the power the motors draw is none (a
    rotor the air drives balances its torque only to rounding): FM is then NaN where T != 0."""
    area = discretise(cfg.geometry).disc_area
    shaft = batch.power_rot_aero_w + batch.equilibrium.loads.flap_drive_w
    drawn = np.abs(batch.power_rot_electrical_w) + np.abs(batch.power_flap_electrical_w)
    shaft = np.where(np.abs(shaft) <= SHAFT_POWER_FLOOR * drawn, 0.0, shaft)
    return figure_of_merit(batch.lift_n, shaft, cfg.environment.air_density_kg_m3, area)


def reynolds_range(batch: PointBatch) -> tuple[FloatArray, FloatArray]:
    """(smallest, largest) element Reynolds number |W| c / nu met over each point's cycle [-]
    (its :class:`hfwr.loads.CycleDetail`; NaN where the detail does not record it)."""
    d = batch.detail
    n = batch.mu.shape
    lo = np.full(n, np.nan) if d.re_min is None else np.asarray(d.re_min, float)
    hi = np.full(n, np.nan) if d.re_max is None else np.asarray(d.re_max, float)
    return lo, hi


def rotation_drive(
    cfg: Config, throttle_rot: ArrayLike, n_motors: int = 1
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(torque at rest [N m], shaft-power limit [W], torque slope [N m s/rad]) of the rotor drive
    under the configured ``readings.motor_model`` (``resolve_readings(cfg).rotation_drive``).

    ``n_motors`` identical motors at the same throttle on one rotor gear add their torques.
    """
    return resolve_readings(cfg).rotation_drive.drive(throttle_rot, n_motors)


def flap_from_load(cfg: Config) -> bool:
    """Whether the flapping frequency follows from the flap motor's load under the configured
    readings (``resolve_readings(cfg).flap_frequency.from_load``, ``auto`` resolved)."""
    return resolve_readings(cfg).flap_frequency.from_load


def _inputs(
    model: Model, power_w: ArrayLike, ratio: ArrayLike, mu: ArrayLike, omega: ArrayLike | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The points as flat float arrays, checked (InputError outside the model's range)."""
    p, r, m = (
        np.atleast_1d(np.asarray(a, float)).ravel() for a in np.broadcast_arrays(power_w, ratio, mu)
    )
    check_power(p, model.cfg.motors)
    check_ratio(r)
    check_mu(m)
    if omega is None:
        return p, r, m, np.full(p.shape, np.nan)
    om = np.broadcast_to(np.asarray(omega, float), p.shape).astype(float).ravel()
    bad = np.isfinite(om) & (om < 0)
    if np.any(bad):
        raise InputError(f"omega = {om[bad][0]:g} rad/s: a prescribed rotation speed must be >= 0")
    return p, r, m, om


def evaluate_points(
    model: Model,
    power_w: ArrayLike,
    ratio: ArrayLike,
    mu: ArrayLike,
    omega: ArrayLike | None = None,
    guess: tuple[FloatArray, ...] | WarmStart | None = None,
) -> PointBatch:
    """Solve each (P_total [W], ratio, mu) point; ``omega`` [rad/s] prescribes Omega (NaN: solve);
    ``guess`` = (Omega, v_i), (Omega, v_i, f) or a :class:`hfwr.equilibrium.WarmStart` (a
    solved neighbour's: :meth:`PointBatch.warm_start`) warm-starts the equilibrium solver.

    Raises InputError for a power at or below the idle draw, a ratio outside [0, 1] or mu
    outside (0, 1). Infeasible points (throttle past its range, no equilibrium, energy above
    the motor's supply) are returned with a status (``feasible`` False, a ``reason``), never
    dropped.
    """
    p, r, m, om = _inputs(model, power_w, ratio, mu, omega)
    if guess is None and p.size > 1:
        # a point asked for more than once is solved once (each point's solve is independent
        # of the others in its batch, so the results are the same)
        keys = np.stack([p, r, m, np.where(np.isnan(om), -1.0, om)], axis=1)  # NaN: solve
        _, first, back = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        if first.size < p.size:
            uniq = _dispatch(model, p[first], r[first], m[first], om[first], None)
            return _take(uniq, np.asarray(back).ravel())
    return _dispatch(model, p, r, m, om, guess)


def _dispatch(
    model: Model,
    p: FloatArray,
    r: FloatArray,
    m: FloatArray,
    om: FloatArray,
    guess: tuple[FloatArray, ...] | WarmStart | None,
) -> PointBatch:
    """The one dispatch on how the wing moves (readings.wing_dynamics, issue 14): the
    prescribed kinematics solve the points with :func:`_evaluate_all`, the simulated dynamics
    with their own limit cycles."""
    return model.wing_dynamics.evaluate(_evaluate_all, model, p, r, m, om, guess)


def _evaluate_all(
    model: Model,
    p: FloatArray,
    r: FloatArray,
    m: FloatArray,
    om: FloatArray,
    guess: tuple[FloatArray, ...] | WarmStart | None,
) -> PointBatch:
    """:func:`evaluate_points` on checked points under the prescribed kinematics (Eqs 3-12),
    in cache-sized batches."""
    chunk = model.cfg.numerics.chunk_points
    if p.size <= chunk:
        return _evaluate_chunk(model, p, r, m, om, guess)
    # cache-sized batches are faster than one large batch (numpy temporaries stay in L2)
    parts = [
        _evaluate_chunk(
            model,
            p[s : s + chunk],
            r[s : s + chunk],
            m[s : s + chunk],
            om[s : s + chunk],
            None if guess is None else WarmStart.of(guess).sub(slice(s, s + chunk)),
        )
        for s in range(0, p.size, chunk)
    ]
    return _concat(parts)


def _evaluate_chunk(
    model: Model,
    p: FloatArray,
    r: FloatArray,
    m: FloatArray,
    om: FloatArray,
    guess: tuple[FloatArray, ...] | WarmStart | None,
) -> PointBatch:
    """:func:`evaluate_points` on one batch of checked points."""
    cfg = model.cfg
    rot, flap = model.rotation_drive, model.flap_frequency
    split = split_power(p, r, cfg.motors)
    torque, limit, slope = rot.drive(split.throttle_rot)
    crank = flap.crank(split)
    drive = Drive(
        f=crank.f_hz,
        mu=m,
        torque_fit_nm=torque,
        power_limit_w=limit,
        omega_prescribed=om,
        torque_slope_nm_s=slope,
        flap_torque_nm=crank.torque_nm,  # type: ignore[arg-type]  # None: f is given
        flap_slope_nm_s=crank.slope_nm_s,  # type: ignore[arg-type]
    )
    eq = solve_equilibrium(model, drive, guess=guess, detail=True)
    flap_supply = flap.supply(split, eq.f)
    rot_supply = rot.supply(split, eq.omega, eq.closure, torque, slope)
    split = flap_supply.split
    eq = dataclasses.replace(eq, closure=rot_supply.closure)
    # the equilibrium's final evaluation holds the histories (at the same f, mu, Omega, v_i)
    detail = eq.detail
    if detail is None or not np.array_equal(eq.f, split.frequency_hz):
        detail = cycle_detail(model, split.frequency_hz, m, eq.omega, eq.v_i)
    p_rot_aero = eq.omega * (eq.loads.torque_nm + cfg.motors.friction_torque_nm)
    # the flap drive must deliver the aerodynamic and (readings.flap_inertia) inertial load
    status = first_failure(
        split.status,
        eq.status,
        crank.status,
        _over_cap(p_rot_aero, rot_supply.cap_w, Status.ROTOR_OVER_SUPPLY),
        _over_cap(eq.loads.flap_drive_w, flap_supply.cap_w, Status.FLAP_OVER_SUPPLY),
    )
    losses = {**flap_supply.losses, **rot_supply.losses}
    return PointBatch(
        split=split,
        mu=m,
        equilibrium=eq,
        detail=detail,
        power_rot_aero_w=p_rot_aero,
        power_flap_aero_w=eq.loads.flap_power_w,
        status=status,
        power_rot_electrical_w=np.asarray(rot_supply.power_electrical_w, float),
        power_flap_electrical_w=np.asarray(flap_supply.power_electrical_w, float),
        power_rot_cap_w=np.asarray(rot_supply.cap_w, float),
        power_flap_cap_w=np.asarray(flap_supply.cap_w, float),
        rot_cap_name=rot.cap_name,
        flap_cap_name=flap.cap_name,
        rotation_motor=rot_supply.state,
        motor_losses=losses or None,
    )


@dataclass(frozen=True)
class OperatingPoint:
    """One operating point, every value traced to an equation (see docs/model.md).

    Units: power [W], frequency [Hz], omega [rad/s], velocities [m/s], forces [N], lift_g [g],
    torque [N m], angles [rad], time [s]; histories over one cycle at phases ``s`` (t = s / f).
    """

    power_w: float
    ratio: float
    mu: float
    throttle_input: float
    throttle_flap: float
    throttle_rot: float
    frequency_hz: float
    omega_rad_s: float
    induced_velocity_m_s: float
    cz_mean: float
    cx_mean: float
    cz_up: float
    cz_down: float
    cx_up: float
    cx_down: float
    cf_up: float
    lift_n: float
    lift_g: float
    torque_nm: float
    motor_torque_nm: float
    mechanical_power_w: float
    power_flap_w: float
    power_rot_w: float
    power_rot_aero_w: float
    power_flap_aero_w: float
    power_flap_drive_w: float
    power_rot_electrical_w: float
    power_flap_electrical_w: float
    efficiency_g_per_w: float
    figure_of_merit: float
    reynolds_min: float
    reynolds_max: float
    closure: str
    feasible: bool
    reason: str
    converged: bool
    iterations: int
    residual_nm: float
    status: int
    s: FloatArray
    beta: FloatArray
    beta_dot: FloatArray
    phi: FloatArray
    beta_star: FloatArray
    alpha: FloatArray
    c_z: FloatArray
    c_x: FloatArray
    hinge_moment_nm: FloatArray | None = None  # one wing, about the pitch axis, nose-up
    extra: dict[str, Any] = dataclasses.field(default_factory=dict)  # issue 14 hook

    @property
    def power_electrical_w(self) -> float:
        """Electrical power both motors draw [W]: ε's denominator (:data:`EFFICIENCY_POWER`)."""
        return self.power_rot_electrical_w + self.power_flap_electrical_w

    @property
    def efficiency_power(self) -> str:
        """Which power ε divides by: :data:`EFFICIENCY_POWER`."""
        return EFFICIENCY_POWER

    def summary(self) -> dict[str, object]:
        """The scalar results as a JSON-ready dict (issue contract keys first; ``status`` is the
        :class:`hfwr.status.Status` code, ``reason`` its text; ``efficiency_power`` names ε's
        denominator, ``power_electrical_w``)."""
        keys = [
            "power_w",
            "ratio",
            "mu",
            "frequency_hz",
            "omega_rad_s",
            "induced_velocity_m_s",
            "cz_mean",
            "cx_mean",
            "cz_up",
            "cz_down",
            "cx_up",
            "cx_down",
            "lift_n",
            "lift_g",
            "torque_nm",
            "mechanical_power_w",
            "efficiency_g_per_w",
            "closure",
            "feasible",
            "reason",
            "converged",
            "throttle_input",
            "throttle_flap",
            "throttle_rot",
            "cf_up",
            "motor_torque_nm",
            "power_flap_w",
            "power_rot_w",
            "power_rot_aero_w",
            "power_flap_aero_w",
            "power_flap_drive_w",
            "power_rot_electrical_w",
            "power_flap_electrical_w",
            "power_electrical_w",
            "efficiency_power",
            "iterations",
            "residual_nm",
            "status",
            "figure_of_merit",
            "reynolds_min",
            "reynolds_max",
        ]
        out = {k: getattr(self, k) for k in keys}
        for k in ("figure_of_merit", "reynolds_min", "reynolds_max"):  # undefined: null
            out[k] = out[k] if np.isfinite(out[k]) else None
        if out["figure_of_merit"] is None and self.feasible and not out["reason"]:
            # T != 0 with no shaft power into the air (e.g. a hub inflow windmilling the
            # rotor): a hover figure of merit has no value there, and the output says why
            out["reason"] = FM_UNDEFINED
        return {**out, **self.extra}


def operating_point(
    cfg: Config,
    power_w: float,
    ratio: float,
    mu: float | None = None,
    omega: float | None = None,
    model: Model | None = None,
) -> OperatingPoint:
    """Solve one operating point (Eqs 1-24). ``mu`` defaults to ``cycle.mu_fixed``.

    The cycle coefficients use the point's own kinematic mu as Eq 23's weight; Eq 25's mu needs
    a whole ratio sweep (:func:`hfwr.analysis.sweep`).
    """
    model = model or build_model(cfg)
    m = cfg.cycle.mu_fixed if mu is None else mu
    b = evaluate_points(model, power_w, ratio, m, omega=np.nan if omega is None else omega)
    d, eq, sp = b.detail, b.equilibrium, b.split
    means = d.means
    cz = cycle_lift_coefficient(means["c_z_up"], means["c_z_down"], b.mu)
    cx = cycle_lift_coefficient(means["c_x_up"], means["c_x_down"], b.mu)
    re_lo, re_hi = reynolds_range(b)
    return OperatingPoint(
        power_w=float(sp.power_w[0]),
        ratio=float(sp.ratio[0]),
        mu=float(b.mu[0]),
        throttle_input=float(sp.throttle_input[0]),
        throttle_flap=float(sp.throttle_flap[0]),
        throttle_rot=float(sp.throttle_rot[0]),
        frequency_hz=float(sp.frequency_hz[0]),
        omega_rad_s=float(eq.omega[0]),
        induced_velocity_m_s=float(eq.v_i[0]),
        cz_mean=float(cz[0]),
        cx_mean=float(cx[0]),
        cz_up=float(means["c_z_up"][0]),
        cz_down=float(means["c_z_down"][0]),
        cx_up=float(means["c_x_up"][0]),
        cx_down=float(means["c_x_down"][0]),
        cf_up=float(b.cf_up[0]),
        lift_n=float(b.lift_n[0]),
        lift_g=float(b.lift_g[0]),
        torque_nm=float(eq.loads.torque_nm[0]),
        motor_torque_nm=float(eq.motor_torque_nm[0]),
        mechanical_power_w=float(b.power_rot_aero_w[0] + b.power_flap_aero_w[0]),
        power_flap_w=float(sp.power_flap_w[0]),
        power_rot_w=float(sp.power_rot_w[0]),
        power_rot_aero_w=float(b.power_rot_aero_w[0]),
        power_flap_aero_w=float(b.power_flap_aero_w[0]),
        power_flap_drive_w=float(eq.loads.flap_drive_w[0]),
        power_rot_electrical_w=float(b.power_rot_electrical_w[0]),
        power_flap_electrical_w=float(b.power_flap_electrical_w[0]),
        efficiency_g_per_w=float(b.efficiency_g_per_w[0]),
        figure_of_merit=float(point_figure_of_merit(b, cfg)[0]),
        reynolds_min=float(re_lo[0]),
        reynolds_max=float(re_hi[0]),
        closure=str(eq.closure[0]),
        feasible=bool(b.feasible[0]),
        reason=str(b.reason[0]),
        converged=bool(eq.converged[0]),
        iterations=int(eq.iterations[0]),
        residual_nm=float(eq.residual_nm[0]),
        status=int(b.status[0]),
        s=d.s[0],
        beta=d.beta[0],
        beta_dot=d.beta_dot[0],
        phi=d.phi[0],
        beta_star=d.beta_star[0],
        alpha=d.alpha[0],
        c_z=d.c_z[0],
        c_x=d.c_x[0],
        hinge_moment_nm=None if d.hinge_moment is None else d.hinge_moment[0],
        extra=model.wing_dynamics.summary_extra(b, 0),  # issue 14 hook
    )
