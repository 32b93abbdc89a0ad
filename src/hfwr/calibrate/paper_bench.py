"""The paper's motor bench (Eqs 17-18): what its lines identify of the first-order DC motor
(:mod:`hfwr.physics.motor`), and how closely the presets reproduce them.

:func:`fit_to_bench` reads Eq 17's U and I as the motor's terminal voltage [V] and current [A]
and Eq 18's f [Hz] through the flap crank as a speed, and fits the winding resistance, the brush
drop, the gear product and the free current; :func:`fit_source` fits the source resistance and
the throttle-to-duty offset to Eq 17's voltage line; :func:`bench_comparison` gives the model's
deviations from the lines (docs/motor.md). The lines themselves are :data:`PAPER_BENCH`, or any
:class:`BenchLike` such as ``hfwr.config.Motors``. :func:`scipy.optimize.lsq_linear` is imported
inside the fits, so that importing the calibration package stays fast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hfwr.physics.motor import (
    FLAP_GEAR_RATIO,
    I0_8520_A,
    KV_8520_RPM_PER_V,
    SUPPLY_V,
    DCMotor,
    MotorState,
    duty,
    flap_motor,
    kv_rad_s_per_v,
    operate,
    operate_at_voltage,
    rotation_motor,
)

__all__ = [
    "BENCH_THROTTLE_PCT",
    "PAPER_BENCH",
    "BenchFit",
    "BenchLike",
    "BenchLines",
    "bench_comparison",
    "fit_source",
    "fit_to_bench",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


class BenchLike(Protocol):
    """Eqs 17-18 line coefficients (:class:`BenchLines`, or ``hfwr.config.Motors``)."""

    @property
    def current_slope_a_per_pct(self) -> float: ...
    @property
    def current_offset_a(self) -> float: ...
    @property
    def voltage_slope_v_per_pct(self) -> float: ...
    @property
    def voltage_offset_v(self) -> float: ...
    @property
    def frequency_slope_hz_per_pct(self) -> float: ...
    @property
    def frequency_offset_hz(self) -> float: ...
    @property
    def torque_slope_nm_per_pct(self) -> float: ...
    @property
    def torque_offset_nm(self) -> float: ...


@dataclass(frozen=True)
class BenchLines:
    """The paper's bench fits, Eq 17 (I, U of one motor) and Eq 18 (f of the flap motor, M of
    the rotation motor), all linear in the throttle Thr [%]."""

    current_slope_a_per_pct: float = 0.08811
    current_offset_a: float = 0.5217
    voltage_slope_v_per_pct: float = 0.02817
    voltage_offset_v: float = 0.1742
    frequency_slope_hz_per_pct: float = 0.2
    frequency_offset_hz: float = 3.386e-16
    torque_slope_nm_per_pct: float = 0.00143
    torque_offset_nm: float = 0.000108


PAPER_BENCH = BenchLines()
"""The paper's own Eq 17-18 lines (:class:`BenchLines` at its defaults)."""
#: the throttle range the comparison covers [%].
BENCH_THROTTLE_PCT: FloatArray = np.linspace(10.0, 100.0, 91)


def _lines(b: BenchLike, thr: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(I [A], U [V], f [Hz], M [N m]) of Eqs 17-18 at ``thr`` [%]."""
    return (
        b.current_slope_a_per_pct * thr + b.current_offset_a,
        b.voltage_slope_v_per_pct * thr + b.voltage_offset_v,
        b.frequency_slope_hz_per_pct * thr + b.frequency_offset_hz,
        b.torque_slope_nm_per_pct * thr + b.torque_offset_nm,
    )


@dataclass(frozen=True)
class BenchFit:
    """What Eqs 17-18 identify, with the assumptions that close the rest (see fit_to_bench).

    Attributes
    ----------
    apparent_resistance_ohm : dU/dI of Eq 17, a_U / a_I [Ohm] (0.320): Eq 17 alone.
    apparent_offset_v : U - R_app I, constant along Eq 17 [V] (0.0074).
    ui_ratio_min_ohm, ui_ratio_max_ohm : U/I over the throttle range [Ohm] (0.3205-0.3250).
    kv_rad_s_per_v : the assumed Kv [rad/s/V].
    crank_ratio : the assumed flap crank ratio [-].
    resistance_ohm : winding R fitted with ``brush_drop_v`` to ``U - omega_m / Kv = I R + V_b``
        (least squares of the relative flap current error; exact for straight lines) [Ohm]
        (0.2471).
    brush_drop_v : the brush contact drop V_b fitted with it [V] (0.0453).
    resistance_max_error : max relative flap-current error with ``resistance_ohm`` and
        ``brush_drop_v`` [-] (rounding only).
    resistance_slope_ohm : winding R from the slopes alone [Ohm] (the same 0.2471 for lines).
    unexplained_offset_v : U - I R at zero throttle (where f = 0) with the slope R [V]: the
        brush drop of the slopes (0.0453), what motor1 (V_b = 0) cannot carry.
    resistance_motor1_ohm : winding R without a brush drop (motor1), least squares of the
        relative flap current error [Ohm] (0.258).
    resistance_motor1_max_error : max relative flap-current error with it [-] (0.082).
    gear_ratio_times_efficiency : N eta = Kv a_M / a_I [-].
    free_current_a : current at zero output torque, I0 + Kv Q_f / (N eta) [A].
    no_load_current_a : the assumed I0 [A].
    friction_torque_nm : Q_f at the rotation output for that I0 [N m].
    full_throttle_voltage_v, full_throttle_current_a : Eq 17 at 100 % [V], [A].
    supply_voltage_v : the assumed V_s [V].
    source_resistance_ohm : R_s fitted with ``duty_offset`` to Eq 17's U for that V_s
        (:func:`fit_source`) [Ohm] (0.1295).
    duty_offset : the throttle-to-duty offset D0 fitted with it [-] (0.0576).
    source_voltage_max_error : max |U_model / U_bench - 1| of that fit over the range [-].
    full_throttle_source_resistance_ohm : ``(V_s - U_100) / I_100``, what full throttle alone
        fixes (D = 1 there for any D0) [Ohm].
    """

    apparent_resistance_ohm: float
    apparent_offset_v: float
    ui_ratio_min_ohm: float
    ui_ratio_max_ohm: float
    kv_rad_s_per_v: float
    crank_ratio: float
    resistance_ohm: float
    brush_drop_v: float
    resistance_max_error: float
    resistance_slope_ohm: float
    unexplained_offset_v: float
    resistance_motor1_ohm: float
    resistance_motor1_max_error: float
    gear_ratio_times_efficiency: float
    free_current_a: float
    no_load_current_a: float
    friction_torque_nm: float
    full_throttle_voltage_v: float
    full_throttle_current_a: float
    supply_voltage_v: float
    source_resistance_ohm: float
    duty_offset: float
    source_voltage_max_error: float
    full_throttle_source_resistance_ohm: float


def fit_source(
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
    supply_voltage_v: float = SUPPLY_V,
) -> tuple[float, float, float]:
    """Duty offset D0 and source resistance R_s from Eq 17's voltage line, at a given V_s.

    Reads Eq 17's U as the terminal voltage behind the averaged source,
    ``U = D V_s - I R_s`` with ``D = D0 + (1 - D0) Thr / 100`` (:func:`duty`) and Eq 17's own
    current line I(Thr), and fits (D0, R_s) by bounded linear least squares of the relative
    voltage error over ``throttle_pct`` (:func:`scipy.optimize.lsq_linear`, 0 <= D0 < 1,
    R_s >= 0). Both sides are linear in Thr, so two parameters reproduce the line exactly
    when the bounds are not active: D0 V_s - R_s b_I = b_U and (1 - D0) V_s / 100 - R_s a_I
    = a_U. Returns (D0 [-], R_s [Ohm], max relative voltage error [-]).
    """
    from scipy.optimize import lsq_linear

    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, _, _ = _lines(bench, thr)
    v_s = float(supply_voltage_v)
    # the duty is affine in D0 (through the one map, duty()): D = d_0 + D0 dd
    d_0 = duty(DCMotor(duty_offset=0.0), thr)
    dd = (duty(DCMotor(duty_offset=0.5), thr) - d_0) / 0.5
    # U = (d_0 + D0 dd) V_s - R_s I, as a relative error: [dd V_s, -I] / U . (D0, R_s) = 1 - ...
    design = np.column_stack([dd * v_s / volt, -cur / volt])
    target = 1.0 - d_0 * v_s / volt
    res = lsq_linear(
        design, target, bounds=([0.0, 0.0], [np.nextafter(1.0, 0.0), np.inf]), tol=1e-14
    )
    d0, r_s = float(res.x[0]), float(res.x[1])
    model = duty(DCMotor(duty_offset=d0), thr) * v_s - cur * r_s
    return d0, r_s, float(np.max(np.abs(model / volt - 1.0)))


def fit_to_bench(
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
    kv_rpm_per_v: float = KV_8520_RPM_PER_V,
    crank_ratio: float = FLAP_GEAR_RATIO,
    no_load_current_a: float = I0_8520_A,
    supply_voltage_v: float = SUPPLY_V,
) -> BenchFit:
    """Fit the DC parameters to the bench lines of Eqs 17-18 over ``throttle_pct``.

    What the lines identify, reading Eq 17's U and I as the motor's terminal voltage and
    current (``U = I R + V_b + omega_m / Kv``):

    * **Eq 17 alone** fixes ``dU/dI = a_U / a_I = 0.320 Ohm`` and ``U/I = 0.320..0.325 Ohm``
      at every throttle: the bench ran close to stall, so ``I ~ U / R_total`` and the back-emf
      is a small remainder. It does not split 0.32 Ohm between winding resistance and back-emf
      (i.e. Kv and the speed), nor the winding from the source.
    * **A speed** fixes the split. The paper gives no rotor speed; the flap frequency of Eq 18
      through the crank ratio (assumed 8:1) does: with Kv from Table 2 (assumed
      15,000 rpm/V), ``U - 2 pi N_c f / Kv = I R + V_b`` along Eq 17 is a straight line in I,
      whose slope is R and whose intercept is the brush contact drop V_b:
      ``a_U = a_I R + 2 pi N_c a_f / Kv`` and ``b_U = b_I R + V_b + 2 pi N_c b_f / Kv``. Fitted
      as a bounded linear least squares of the relative flap current error over
      ``throttle_pct`` (:func:`scipy.optimize.lsq_linear` in 1/R and V_b/R, both >= 0):
      R = 0.2471 Ohm, V_b = 0.0453 V, exact (``resistance_ohm``, ``brush_drop_v``). Without
      the drop (motor1) no constant R fits all throttles: at f = 0 Eq 17's offsets need
      U/I = 0.334 Ohm, more than the slopes allow; the best R is 0.258 Ohm with 8.2 % error
      (``resistance_motor1_ohm``).
    * **Eq 17 I with Eq 18 M** fixes ``N eta = Kv a_M / a_I = 25.5`` (so N eta / Kv, not N or
      eta, nor Kv) and the current at zero output torque, ``I0 + Kv Q_f / (N eta) = 0.515 A``
      (not its split: ``friction_torque_nm`` is for the assumed I0).
    * **The source**: at full throttle (D = 1) ``V_s - I_100 R_s = U_100 = 2.99 V``
      (``full_throttle_source_resistance_ohm``, 0.13 Ohm at 4.2 V). With D = Thr/100 no
      (V_s, R_s) reproduces the rest of the line (U / D falls with D, (D V_s - I R_s) / D
      rises); with the throttle-to-duty offset of :func:`duty` the two lines of Eq 17 fix D0
      and R_s at the assumed V_s (:func:`fit_source`: D0 = 0.0576, R_s = 0.1295 Ohm at
      4.2 V, exact). V_s itself is not identified.
    """
    from scipy.optimize import lsq_linear

    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, freq, _ = _lines(bench, thr)
    a_i, b_i = bench.current_slope_a_per_pct, bench.current_offset_a
    a_u, b_u = bench.voltage_slope_v_per_pct, bench.voltage_offset_v
    kv = kv_rad_s_per_v(kv_rpm_per_v)
    r_app = a_u / a_i
    emf = 2.0 * math.pi * crank_ratio * freq / kv
    # I_model = (U - E - V_b) / R = g (U - E) - h with g = 1/R, h = V_b/R: the relative error
    # I_model / I - 1 is linear in (g, h); bounded least squares (R > 0, V_b >= 0)
    design = np.column_stack([(volt - emf) / cur, -1.0 / cur])
    res = lsq_linear(design, np.ones(thr.shape), bounds=([0.0, 0.0], [np.inf, np.inf]), tol=1e-14)
    g, h = float(res.x[0]), float(res.x[1])
    r_fit, v_b = 1.0 / g, h / g
    x = (volt - emf) / cur  # motor1: I_model / I_bench = x / R
    g1 = float(np.sum(x) / np.sum(x * x))  # least squares of (x g1 - 1), g1 = 1/R
    r_slope = (a_u - 2.0 * math.pi * crank_ratio * bench.frequency_slope_hz_per_pct / kv) / a_i
    n_eta = kv * bench.torque_slope_nm_per_pct / a_i
    i_free = b_i - a_i * bench.torque_offset_nm / bench.torque_slope_nm_per_pct
    u100, i100 = a_u * 100.0 + b_u, a_i * 100.0 + b_i
    d0, r_s, u_err = fit_source(bench, throttle_pct=thr, supply_voltage_v=supply_voltage_v)
    return BenchFit(
        apparent_resistance_ohm=r_app,
        apparent_offset_v=b_u - b_i * r_app,
        ui_ratio_min_ohm=float(np.min(volt / cur)),
        ui_ratio_max_ohm=float(np.max(volt / cur)),
        kv_rad_s_per_v=kv,
        crank_ratio=float(crank_ratio),
        resistance_ohm=r_fit,
        brush_drop_v=v_b,
        resistance_max_error=float(np.max(np.abs(design @ res.x - 1.0))),
        resistance_slope_ohm=r_slope,
        unexplained_offset_v=b_u - b_i * r_slope,
        resistance_motor1_ohm=1.0 / g1,
        resistance_motor1_max_error=float(np.max(np.abs(x * g1 - 1.0))),
        gear_ratio_times_efficiency=n_eta,
        free_current_a=i_free,
        no_load_current_a=float(no_load_current_a),
        friction_torque_nm=(i_free - no_load_current_a) * n_eta / kv,
        full_throttle_voltage_v=u100,
        full_throttle_current_a=i100,
        supply_voltage_v=float(supply_voltage_v),
        source_resistance_ohm=r_s,
        duty_offset=d0,
        source_voltage_max_error=u_err,
        full_throttle_source_resistance_ohm=(supply_voltage_v - u100) / i100,
    )


def _max_dev(model: FloatArray, bench: FloatArray) -> float:
    dev = np.abs(model / bench - 1.0)
    return float(np.nanmax(dev)) if np.any(np.isfinite(dev)) else math.nan


def _range(a: FloatArray, ok: BoolArray) -> tuple[float, float]:
    if not np.any(ok):
        return math.nan, math.nan
    return float(np.min(a[ok])), float(np.max(a[ok]))


def bench_comparison(
    rotation: DCMotor | None = None,
    flap: DCMotor | None = None,
    bench: BenchLike = PAPER_BENCH,
    *,
    throttle_pct: ArrayLike = BENCH_THROTTLE_PCT,
) -> dict[str, dict[str, float]]:
    """Max relative deviations of the model from Eqs 17-18 at the bench's load.

    The bench's load: the rotation motor carries Eq 18's torque M(Thr) at its output; the flap
    motor turns its crank at Eq 18's frequency, omega = 2 pi f(Thr). Two drives:

    * ``*_terminal``: the motor terminals at Eq 17's voltage U(Thr) (:func:`operate_at_voltage`);
      this tests Kv, R, the brush drop, I0, the gear and the friction, which the bench
      constrains.
    * ``*_supply``: the full chain at the duty D(Thr) of the motor's supply (:func:`operate`,
      :func:`duty`); this also tests the source stage (V_s, R_s and the duty offset).

    Each case maps a line name to ``max |model / bench - 1|`` over the feasible throttles:
    ``current`` (Eq 17 I), ``voltage`` (Eq 17 U), ``torque`` (Eq 18 M, rotation),
    ``frequency`` (Eq 18 f, flap); a line the case imposes is reported as 0. Also
    ``current_worst_throttle_pct``, ``feasible_fraction``, and the model's predictions without a
    bench line: ``omega_min_rad_s``/``omega_max_rad_s`` (rotation output speed) or
    ``torque_min_nm``/``torque_max_nm`` (flap crank torque).
    """
    rot = rotation_motor() if rotation is None else rotation
    flp = flap_motor() if flap is None else flap
    thr = np.asarray(throttle_pct, dtype=float)
    cur, volt, freq, torque = _lines(bench, thr)
    omega_flap = 2.0 * math.pi * freq
    out: dict[str, dict[str, float]] = {}
    cases: dict[str, MotorState] = {
        "rotation_terminal": operate_at_voltage(rot, volt, load_torque_nm=torque, throttle_pct=thr),
        "flap_terminal": operate_at_voltage(flp, volt, omega_rad_s=omega_flap, throttle_pct=thr),
        "rotation_supply": operate(rot, thr, load_torque_nm=torque),
        "flap_supply": operate(flp, thr, omega_rad_s=omega_flap),
    }
    for name, st in cases.items():
        ok = st.feasible
        c = np.where(ok, st.current_a, np.nan)
        dev = np.abs(c / cur - 1.0)
        row: dict[str, float] = {
            "current": _max_dev(c, cur),
            "voltage": _max_dev(np.where(ok, st.voltage_v, np.nan), volt),
            "current_worst_throttle_pct": (
                float(thr[int(np.nanargmax(dev))]) if np.any(ok) else math.nan
            ),
            "feasible_fraction": float(np.mean(ok)),
        }
        if name.startswith("rotation"):
            row["torque"] = _max_dev(np.where(ok, st.torque_nm, np.nan), torque)
            row["omega_min_rad_s"], row["omega_max_rad_s"] = _range(st.omega_rad_s, ok)
        else:
            f_model = np.where(ok, st.omega_rad_s / (2.0 * math.pi), np.nan)
            row["frequency"] = _max_dev(f_model, freq)
            row["torque_min_nm"], row["torque_max_nm"] = _range(st.torque_nm, ok)
        out[name] = row
    return out
