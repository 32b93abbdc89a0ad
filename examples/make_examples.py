"""Write the SYNTHETIC example data of docs/calibration.md (no measurement is involved).

    PYTHONPATH=src python examples/make_examples.py [--out examples]

- ``bench_motor.csv``: the paper's Eq 17 and Eq 18 lines at throttle 10, 15, ..., 100 % plus
  Gaussian noise (current 0.01 A, voltage 0.005 V, frequency 0.1 Hz, torque 2e-5 N m).
- ``lift_trials.csv``: the default prototype's model lift (weight reading, mu = cycle.mu_fixed)
  at 4 powers x 5 hybrid ratios with the "true" parameters k = 0.85 and mu_fixed = 0.45 (the
  shipped prototype has 0.9 and 0.5), 3 repeated trials per point with Gaussian noise 0.5 g on
  the lift, 20 rpm on the rotation speed and 0.1 Hz on the flapping frequency.
- ``bench_motor_speed.csv``: a known first-order DC motor (``hfwr.physics.motor``:
  Kv = 16,000 rpm/V, winding R = 0.22 Ohm, I0 = 0.12 A, and the brush contact drop of the
  default ``[motor]``, V_b = 0.0453 V, read from ``hfwr.config.DCMotors().brush_drop_v``, so
  that ``hfwr calibrate motor --dc``, which holds V_b at the configuration's value, fits the
  file on the default configuration) through the default ``[motor]`` rotation gear (N = 28,
  eta = 0.91, Q_f = 5.92e-3 N m) at throttle 10, 15, ..., 100 %: chosen terminal voltages
  U = 0.25 V + 0.0375 V/% Thr and rotor torques M = 0.001 N m + 0.0003 N m/% Thr, the current
  and the motor shaft speed from the model (U = R I + V_b + omega_m/Kv), plus Gaussian noise
  (current 0.005 A, voltage 0.002 V, torque 2e-5 N m, speed 20 rpm); seed SEED + 1.

The seeds are fixed (SEED below): running the script again rewrites identical files.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hfwr.config import DCMotors, default_config
from hfwr.output.io import write_csv
from hfwr.physics.motor import DCMotor, kv_rad_s_per_v, operate_at_voltage
from hfwr.point import evaluate_points
from hfwr.readings import build_model

SEED = 20261214
TRUE_K = 0.85
TRUE_MU_FIXED = 0.45
LIFT_NOISE_G = 0.5
POWERS_W = (8.0, 12.0, 16.0, 20.0)
RATIOS = (0.0, 0.25, 0.5, 0.75, 1.0)
TRIALS = 3

# paper Eq 17 and Eq 18 (typed in from the paper)
EQ17_18 = {
    "current_a": (0.08811, 0.5217, 0.01),
    "voltage_v": (0.02817, 0.1742, 0.005),
    "frequency_hz": (0.2, 3.386e-16, 0.1),
    "torque_nm": (0.00143, 0.000108, 2e-5),
}

# bench_motor_speed.csv: the "true" DC motor (Kv, R, I0 not the [motor] defaults, so a fit is
# visible; the brush drop V_b the [motor] default, 0.0453 V, which `hfwr calibrate motor --dc`
# holds fixed, read from the config so that it cannot drift) and the default [motor] rotation
# gear, which `hfwr calibrate motor --dc` refers torque_nm through
DC_TRUTH = {
    "kv_rpm_per_v": 16000.0,
    "resistance_ohm": 0.22,
    "no_load_current_a": 0.12,
    "brush_drop_v": DCMotors().brush_drop_v,
}
DC_GEAR = {"gear_ratio": 28.0, "gear_efficiency": 0.91, "friction_torque_nm": 5.92e-3}
DC_NOISE = {"current_a": 0.005, "voltage_v": 0.002, "torque_nm": 2e-5, "rpm": 20.0}


def bench_rows(rng: np.random.Generator) -> tuple[list[str], list[list[float]]]:
    """Eq 17-18 at throttle 10..100 % with noise; values rounded to the bench's resolution."""
    thr = np.arange(10.0, 100.0 + 1e-9, 5.0)
    digits = {"current_a": 4, "voltage_v": 4, "frequency_hz": 3, "torque_nm": 7}
    cols: dict[str, np.ndarray] = {}
    for name, (slope, offset, sigma) in EQ17_18.items():
        y = slope * thr + offset + rng.normal(0.0, sigma, thr.size)
        cols[name] = np.round(np.maximum(y, 0.0), digits[name])
    header = ["throttle_pct", *EQ17_18]
    rows = [[float(t), *(float(cols[c][i]) for c in EQ17_18)] for i, t in enumerate(thr)]
    return header, rows


def bench_speed_rows(rng: np.random.Generator) -> tuple[list[str], list[list[float]]]:
    """The DC motor at chosen terminal voltages and rotor torques, with measured speed."""
    motor = DCMotor(
        kv_rad_s_per_v=kv_rad_s_per_v(DC_TRUTH["kv_rpm_per_v"]),
        resistance_ohm=DC_TRUTH["resistance_ohm"],
        no_load_current_a=DC_TRUTH["no_load_current_a"],
        brush_drop_v=DC_TRUTH["brush_drop_v"],
        **DC_GEAR,
    )
    thr = np.arange(10.0, 100.0 + 1e-9, 5.0)
    voltage = 0.25 + 0.0375 * thr
    torque = 0.001 + 0.0003 * thr
    state = operate_at_voltage(motor, voltage, load_torque_nm=torque, throttle_pct=thr)
    if not np.all(state.feasible):
        raise SystemExit(f"an example bench point is infeasible: {state.reason[0]}")
    true = {
        "current_a": state.current_a,
        "voltage_v": voltage,
        "torque_nm": torque,
        "rpm": state.motor_omega_rad_s * 30.0 / np.pi,
    }
    digits = {"current_a": 4, "voltage_v": 4, "torque_nm": 7, "rpm": 0}
    cols = {
        name: np.round(np.maximum(y + rng.normal(0.0, DC_NOISE[name], thr.size), 0.0), digits[name])
        for name, y in true.items()
    }
    header = ["throttle_pct", *true]
    rows = [[float(t), *(float(cols[c][i]) for c in true)] for i, t in enumerate(thr)]
    return header, rows


def lift_rows(rng: np.random.Generator) -> tuple[list[str], list[list[float]]]:
    """The model's lift with the true k and mu_fixed, 3 noisy trials per (power, ratio)."""
    cfg = default_config().with_updates({"pitch.k": TRUE_K, "cycle.mu_fixed": TRUE_MU_FIXED})
    pp, rr = np.meshgrid(POWERS_W, RATIOS, indexing="ij")
    b = evaluate_points(build_model(cfg), pp.ravel(), rr.ravel(), cfg.cycle.mu_fixed)
    if not np.all(b.feasible):
        raise SystemExit(f"an example point is infeasible: {b.reason[~b.feasible][0]}")
    rpm = b.equilibrium.omega * 60.0 / (2.0 * np.pi)
    freq = b.split.frequency_hz
    header = ["power_w", "ratio", "lift_g", "rpm", "frequency_hz"]
    rows: list[list[float]] = []
    for i in range(pp.size):
        for _ in range(TRIALS):
            lift = max(0.0, b.lift_g[i] + rng.normal(0.0, LIFT_NOISE_G))
            r = max(0.0, rpm[i] + rng.normal(0.0, 20.0))
            f = max(0.0, freq[i] + rng.normal(0.0, 0.1)) if freq[i] > 0 else 0.0
            rows.append(
                [float(pp.flat[i]), float(rr.flat[i]), round(lift, 2), round(r, 0), round(f, 2)]
            )
    return header, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args()
    rng = np.random.default_rng(SEED)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, (header, rows), seed in (
        ("bench_motor.csv", bench_rows(rng), SEED),
        ("lift_trials.csv", lift_rows(rng), SEED),
        ("bench_motor_speed.csv", bench_speed_rows(np.random.default_rng(SEED + 1)), SEED + 1),
    ):
        path = write_csv(args.out / name, header, rows)
        print(f"wrote {path} ({len(rows)} rows, seed {seed})")


if __name__ == "__main__":
    main()
