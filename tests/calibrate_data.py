"""Shared test data of the calibration tests (tests/test_calibrate*.py): the paper's Eq 17-18
coefficients, synthetic bench and lift files, the malformed-file cases and the "true" DC motor
of examples/bench_motor_speed.csv."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hfwr.calibrate import Table
from hfwr.config import Config, default_config
from hfwr.errors import ConfigError
from hfwr.point import evaluate_points
from hfwr.readings import build_model

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SRC = ROOT / "src"

# Paper Eq 17 / Eq 18 coefficients, typed in from the paper (not read from the package).
EQ = {
    "current": (0.08811, 0.5217),
    "voltage": (0.02817, 0.1742),
    "frequency": (0.2, 3.386e-16),
    "torque": (0.00143, 0.000108),
}
COLUMN = {
    "current": "current_a",
    "voltage": "voltage_v",
    "frequency": "frequency_hz",
    "torque": "torque_nm",
}

CFG = default_config()


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def write_rows(path: Path, header: list[str], rows: list[list[float]]) -> Path:
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in row) for row in rows]
    return write(path, "\n".join(lines) + "\n")


def bench_file(
    path: Path, thr: np.ndarray, noise: dict[str, float] | None = None, seed: int = 0
) -> Path:
    rng = np.random.default_rng(seed)
    cols = {}
    for q, (a, b) in EQ.items():
        sigma = (noise or {}).get(q, 0.0)
        cols[q] = a * thr + b + (rng.normal(0.0, sigma, thr.size) if sigma else 0.0)
    header = ["throttle_pct", *COLUMN.values()]
    rows = [[t, *(cols[q][i] for q in EQ)] for i, t in enumerate(thr)]
    return write_rows(path, header, rows)


def sig(x: float, n: int = 4) -> str:
    return f"{x:.{n - 1}e}"


def one_line(err: pytest.ExceptionInfo[ConfigError]) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


GOOD_BENCH = "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,2.3,0.73\n30,3.2,1.02\n"
GOOD_LIFT = "power_w,ratio,lift_g\n10,0.5,40\n10,0.5,41\n15,0.25,60\n"

# (file text, words the one-line message must contain)
BAD_BENCH = {
    "missing column": ("throttle_pct,current_a\n10,1\n", ["header (line 1)", "voltage_v"]),
    "wrong unit": (
        "throttle_pct,current_mA,voltage_v\n10,1400,0.46\n",
        ["header (line 1)", "column 2", "wrong unit", "current_a"],
    ),
    "no unit": ("throttle_pct,current,voltage_v\n10,1,0.46\n", ["column current", "current_a"]),
    "non-numeric cell": (
        "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,abc,0.73\n",
        ["row 2 (line 3)", "column current_a", "not a number"],
    ),
    "empty file": ("", ["line 1", "empty file", "throttle_pct", "current_a", "voltage_v"]),
    "blank file": ("\n  \n", ["line 1", "empty file", "current_a"]),
    "header only": (
        "throttle_pct,current_a,voltage_v\n",
        ["row 1 (line 2)", "no data rows", "current_a"],
    ),
    "NaN cell": (
        "throttle_pct,current_a,voltage_v\n10,1.4,nan\n",
        ["row 1 (line 2)", "column voltage_v", "finite"],
    ),
    "inf cell": (
        "throttle_pct,current_a,voltage_v\n10,inf,0.4\n",
        ["row 1 (line 2)", "column current_a", "finite"],
    ),
    "negative current": (
        "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,-2.3,0.73\n",
        ["row 2 (line 3)", "column current_a", "negative"],
    ),
    "negative voltage": (
        "throttle_pct,current_a,voltage_v\n10,1.4,-0.46\n",
        ["row 1 (line 2)", "column voltage_v", "negative"],
    ),
    "throttle above 100": (
        "throttle_pct,current_a,voltage_v\n120,1.4,0.46\n",
        ["row 1 (line 2)", "column throttle_pct", "100"],
    ),
    "negative torque": (
        "throttle_pct,current_a,voltage_v,torque_nm\n10,1.4,0.46,-0.01\n",
        ["row 1 (line 2)", "column torque_nm", "negative"],
    ),
    "empty required cell": (
        "throttle_pct,current_a,voltage_v\n10,,0.46\n",
        ["row 1 (line 2)", "column current_a", "empty"],
    ),
    "short row": ("throttle_pct,current_a,voltage_v\n10,1.4\n", ["row 1 (line 2)", "2 cells"]),
    "numbers as header": (
        "10,1.4,0.46\n20,2.3,0.73\n",
        ["header (line 1)", "numbers", "throttle_pct"],
    ),
    "duplicate column": (
        "throttle_pct,current_a,Current_A,voltage_v\n10,1,1,1\n",
        ["header (line 1)", "column 3", "duplicate"],
    ),
    "row after blank lines": (
        "throttle_pct,current_a,voltage_v\n\n10,1.4,0.46\n\n20,x,1\n",
        ["row 2 (line 5)", "column current_a"],
    ),
    "speed as omega": (
        "throttle_pct,current_a,voltage_v,omega_rad_s\n10,1.4,0.46,700\n",
        ["header (line 1)", "column 4", "rpm"],
    ),
    "negative rpm": (
        "throttle_pct,current_a,voltage_v,rpm\n10,1.4,0.46,-5\n",
        ["row 1 (line 2)", "column rpm", "negative"],
    ),
}

BAD_LIFT = {
    "missing column": ("power_w,ratio\n10,0.5\n", ["header (line 1)", "lift_g"]),
    "wrong unit": (
        "power_w,ratio,lift_N\n10,0.5,0.4\n",
        ["header (line 1)", "column 3", "wrong unit", "lift_g"],
    ),
    "wrong power unit": ("power_mw,ratio,lift_g\n10,0.5,4\n", ["column 1", "power_w"]),
    "ratio in percent": ("power_w,ratio_pct,lift_g\n10,50,4\n", ["column 2", "wrong unit"]),
    "rpm as omega": ("power_w,ratio,lift_g,omega_rad_s\n10,0.5,4,100\n", ["column 4", "rpm"]),
    "non-numeric cell": (
        "power_w,ratio,lift_g\n10,0.5,4\n12,half,5\n",
        ["row 2 (line 3)", "column ratio", "not a number"],
    ),
    "empty file": ("", ["line 1", "empty file", "power_w", "ratio", "lift_g"]),
    "header only": ("power_w,ratio,lift_g\n", ["row 1 (line 2)", "no data rows", "lift_g"]),
    "NaN cell": (
        "power_w,ratio,lift_g\n10,0.5,NaN\n",
        ["row 1 (line 2)", "column lift_g", "finite"],
    ),
    "negative lift": (
        "power_w,ratio,lift_g\n10,0.5,4\n10,0.5,-1\n",
        ["row 2 (line 3)", "column lift_g", "negative"],
    ),
    "negative power": (
        "power_w,ratio,lift_g\n-10,0.5,4\n",
        ["row 1 (line 2)", "column power_w", "negative"],
    ),
    "ratio above 1": (
        "power_w,ratio,lift_g\n10,1.5,4\n",
        ["row 1 (line 2)", "column ratio", "[0, 1]"],
    ),
    "negative rpm": (
        "power_w,ratio,lift_g,rpm\n10,0.5,4,-3\n",
        ["row 1 (line 2)", "column rpm", "negative"],
    ),
}

TRUE = {"pitch.k": 0.85, "cycle.mu_fixed": 0.45}
POWERS = (10.0, 18.0)
RATIOS = (0.25, 0.5, 0.75)


def lift_file(path: Path, cfg: Config, sigma: float, seed: int, trials: int = 3) -> Path:
    """The model's lift at POWERS x RATIOS under ``cfg``, plus seeded Gaussian noise."""
    pp, rr = np.meshgrid(POWERS, RATIOS, indexing="ij")
    b = evaluate_points(build_model(cfg), pp.ravel(), rr.ravel(), cfg.cycle.mu_fixed)
    assert np.all(b.feasible)
    rng = np.random.default_rng(seed)
    rows = [
        [pp.flat[i], rr.flat[i], b.lift_g[i] + rng.normal(0.0, sigma) if sigma else b.lift_g[i]]
        for i in range(pp.size)
        for _ in range(trials)
    ]
    return write_rows(path, ["power_w", "ratio", "lift_g"], rows)


def strict_json(text: str) -> Any:
    def reject(name: str) -> Any:
        raise AssertionError(f"JSON holds {name}")

    return json.loads(text, parse_constant=reject)


# The "true" DC motor of examples/bench_motor_speed.csv (typed in from examples/make_examples.py)
# and the default [motor] rotation gear its torque_nm is referred through.
DC_KV_RPM, DC_R, DC_I0 = 16000.0, 0.22, 0.12
DC_GEAR = (28.0, 0.91, 5.92e-3)  # N, eta, Q_f [N m]
DC_THR = np.arange(10.0, 100.1, 5.0)
# the brush contact drop of the default [motor] (docs/motor.md: fitted to Eq 17-18), which
# fit_motor holds fixed; the example file's motor has the same (make_examples.py reads it from
# the config), so the example fits on the default configuration
CFG_VB = 0.0453
DC_VB = 0.0453  # V_b of the example file's "true" motor


def dc_columns(
    gear: tuple[float, float, float] = DC_GEAR,
    noise: dict[str, float] | None = None,
    rng: np.random.Generator | None = None,
    torque: bool = True,
    brush_drop_v: float = 0.0,
) -> dict[str, np.ndarray]:
    """Closed-form bench rows of motor1 with a brush drop V_b: chosen terminal U and output
    torque, I and rpm from the model (U = R I + V_b + omega_m/Kv, I = I0 + Kv (Q + Q_f)/(N eta)),
    plus Gaussian noise."""
    n_ratio, eta, q_f = gear
    kv = DC_KV_RPM * math.pi / 30.0
    u = 0.25 + 0.0375 * DC_THR
    q = 0.001 + 0.0003 * DC_THR
    i = DC_I0 + kv * (q + q_f) / (n_ratio * eta)
    rpm = kv * (u - brush_drop_v - i * DC_R) * 30.0 / math.pi
    cols = {"throttle_pct": DC_THR, "current_a": i, "voltage_v": u, "torque_nm": q, "rpm": rpm}
    if not torque:
        del cols["torque_nm"]
    for name, sigma in (noise or {}).items():
        assert rng is not None
        cols[name] = cols[name] + rng.normal(0.0, sigma, DC_THR.size)
    return cols


def dc_table(cols: dict[str, np.ndarray]) -> Table:
    return Table(path="synthetic.csv", columns=cols, lines=np.arange(2, 2 + DC_THR.size))


def dc_file(path: Path, cols: dict[str, np.ndarray]) -> Path:
    names = list(cols)
    rows = [[cols[c][k] for c in names] for k in range(DC_THR.size)]
    return write_rows(path, names, rows)


DC_NOISE = {"current_a": 0.005, "voltage_v": 0.002, "torque_nm": 2e-5, "rpm": 20.0}
