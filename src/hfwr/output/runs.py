"""The readings `hfwr reproduce` evaluates side by side, and what is computed under each.

Readings (on top of the user's configuration):

- ``one-pass``: mu_coupling "weight", periodic kinematics (the default);
- ``self-consistent``: mu_coupling "kinematic", periodic kinematics;
- ``self-consistent-printed``: mu_coupling "kinematic", the printed Eqs 3-4 and 10;
- ``one-pass-rest-max``: as one-pass, but a static wing (ratio 0) rests on phi_max, a
  sensitivity of the ratio-0 baseline every gain is measured against;
- ``one-pass-dc``: as one-pass, with both motors as DC models (readings.motor_model "dc"):
  Omega from the rotation motor's torque-speed line instead of the Eq 18 torque fit, and the
  flapping frequency from the flap motor's load (readings.flap_frequency "auto") instead of
  Eq 18's f.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hfwr.analysis import decompose_gain, efficiency, sweep_with_optimum
from hfwr.config import Config
from hfwr.point import evaluate_points
from hfwr.readings import build_model

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "COST_ORDER",
    "FIG_POWER",
    "READINGS",
    "ReadingResult",
    "nearest",
    "run_reading",
    "run_readings",
]

READINGS: dict[str, dict[str, Any]] = {
    "one-pass": {"readings.mu_coupling": "weight", "readings.kinematics": "periodic"},
    "self-consistent": {"readings.mu_coupling": "kinematic", "readings.kinematics": "periodic"},
    "self-consistent-printed": {
        "readings.mu_coupling": "kinematic",
        "readings.kinematics": "paper",
    },
    "one-pass-rest-max": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "pitch.rest_stop": "max",
    },
    "one-pass-dc": {
        "readings.mu_coupling": "weight",
        "readings.kinematics": "periodic",
        "readings.motor_model": "dc",
    },
}
"""Reading name -> the configuration updates that make it."""

COST_ORDER = (
    "self-consistent-printed",
    "self-consistent",
    "one-pass-dc",
    "one-pass",
    "one-pass-rest-max",
)
"""The readings from the costliest to the cheapest (measured), the order they are started in
when they run in parallel."""

FIG_POWER = 15.0
"""The total power [W] of the single-power figures (17-19) and claims (C2-C5)."""


@dataclass
class ReadingResult:
    """Everything computed under one reading."""

    name: str
    cfg: Config
    sweep: xr.Dataset
    optimum: list[dict[str, Any]]
    efficiency: xr.Dataset | None
    targets: list[dict[str, Any]] | None
    fig18: dict[str, Any] = field(default_factory=dict)
    decomposition: list[dict[str, Any]] | None = None
    seconds: float = 0.0

    @property
    def converged(self) -> bool:
        """Whether the μ fixed point (Eq 25) converged (always under one-pass readings)."""
        return bool(int(self.sweep.attrs.get("mu_converged", 1)))


def nearest(values: np.ndarray, x: float) -> int:
    """Index of the value nearest to ``x``."""
    return int(np.argmin(np.abs(values - x)))


def _fig18_data(res: ReadingResult) -> dict[str, Any]:
    ds = res.sweep.sel(power=FIG_POWER, method="nearest")
    ratios = ds["ratio"].values
    model = build_model(res.cfg)
    mu_k = ds["mu_kinematic"].values
    b = evaluate_points(model, float(ds["power"]), ratios, mu_k)
    d = b.detail
    return {
        "ratios": ratios,
        "phase": d.s,
        "beta_star_deg": np.degrees(d.beta_star),
        "phi_deg": np.degrees(d.phi),
        "mu": mu_k,
        "mu_weight": ds["mu"].values,
        "alpha_integral_deg": ds["alpha_up_integral_deg"].values,
    }


def run_reading(name: str, base: Config, updates: dict[str, Any]) -> ReadingResult:
    """Solve the sweep, optimum and constant-lift efficiency under one reading."""
    t0 = time.perf_counter()
    cfg = base.with_updates(updates)
    ds, opt = sweep_with_optimum(cfg)
    res = ReadingResult(name, cfg, ds, opt, None, None)
    if res.converged:
        e = efficiency(cfg)
        res.efficiency, res.targets = e.dataset, e.targets
        res.decomposition = decompose_gain(cfg, eff=e)
    res.fig18 = _fig18_data(res)
    res.seconds = time.perf_counter() - t0
    return res


def _workers() -> int:
    """Processes for the readings: the cores this process may use, at most two (the readings
    are five unequal jobs; two processes finish them about as early as five)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(2, cores))


def run_readings(
    base: Config,
    readings: dict[str, dict[str, Any]] | None = None,
    say: Callable[[str], None] | None = None,
    workers: int | None = None,
) -> dict[str, ReadingResult]:
    """:func:`run_reading` of every reading (default :data:`READINGS`), in ``readings``'
    order; with more than one worker (default: two where two cores are free) in separate
    processes, the costliest first (:data:`COST_ORDER`). Each reading is the same
    computation in either case, so the results are identical."""
    readings = READINGS if readings is None else readings
    say = say or (lambda _m: None)
    n = _workers() if workers is None else workers
    if n <= 1 or len(readings) <= 1:
        out: dict[str, ReadingResult] = {}
        for name, upd in readings.items():
            say(f"solving reading '{name}'")
            out[name] = run_reading(name, base, upd)
        return out
    rank = {name: i for i, name in enumerate(COST_ORDER)}
    order = sorted(readings, key=lambda k: rank.get(k, -1))
    say(f"solving readings {', '.join(repr(k) for k in readings)} in {n} processes")
    if multiprocessing.get_start_method() == "fork":
        # compile (or load) the kernels once here: forked workers inherit them, instead of
        # each compiling its own on the first run after an install
        evaluate_points(build_model(base), 15.0, 0.5, 0.5)
    with ProcessPoolExecutor(max_workers=n) as pool:
        futures = {k: pool.submit(run_reading, k, base, readings[k]) for k in order}
        return {k: futures[k].result() for k in readings}
