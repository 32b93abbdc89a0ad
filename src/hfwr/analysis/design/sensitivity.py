"""Global sensitivity of the model's answers to inputs nobody measured well (SALib).

Sobol' indices (Saltelli's sampling of a scrambled Sobol' sequence, first-order S1 and total
ST with bootstrap confidence intervals; Saltelli 2002, Jansen 1999) or a cheap Morris screen
(elementary effects: mu*, sigma). Inputs are configuration fields with a range (uniform), a
distribution, or a discrete choice of names (``pitch.rest_stop = ["min", "max"]``: equally
likely, sampled as an index). The same function runs any model: :func:`run_sensitivity` takes
a batched ``f(X) -> Y``, and :func:`model_function` makes the model's (one task per sample,
run by :class:`~hfwr.analysis.design.evaluate.Runner`).

Outputs, written ``NAME@VALUE``:

- ``ratio_cz@P``: the hybrid ratio of maximum C_Z (Eq 23, the paper's criterion) at P [W],
  refined between grid points (:func:`hfwr.analysis.optimum`);
- ``ratio_lift@P``, ``lift@P``: the ratio of maximum lift and that lift [g] at P [W];
- ``cz_gain@P``: C_Z at the optimum over C_Z at ratio 0, at P [W];
- ``gain@L``: epsilon(theta_opt) / epsilon(0) at the lift target L [g] (Eq 26, the grid's
  best ratio, as claim C7 reads it);
- ``ratio_eff@L``, ``efficiency@L``: that best ratio and its epsilon [g/W].

A sample the configuration refuses (e.g. phi_min above phi_max), or whose output is undefined
(no feasible ratio, no self-consistent mu), gives NaN; the indices of an output with NaN
samples are not defined and are returned as None with the count of such samples.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hfwr.analysis.design.evaluate import Runner
from hfwr.analysis.design.space import choice_updates, resolve_variable
from hfwr.config import Config
from hfwr.config.design import Distribution, SensitivitySection
from hfwr.errors import ConfigError, InputError

__all__ = [
    "OUTPUT_KINDS",
    "InputProblem",
    "SensitivityResult",
    "input_problem",
    "model_function",
    "parse_outputs",
    "problem_from_specs",
    "run_sensitivity",
    "sample_task",
]

FloatArray = NDArray[np.float64]

OUTPUT_KINDS: dict[str, tuple[str, str]] = {
    # name -> (what the value after @ is, unit of the output)
    "ratio_cz": ("power", "1"),
    "ratio_lift": ("power", "1"),
    "lift": ("power", "g"),
    "cz_gain": ("power", "1"),
    "gain": ("lift", "1"),
    "ratio_eff": ("lift", "1"),
    "efficiency": ("lift", "g/W"),
}
"""The outputs by name: whether ``@VALUE`` is a power [W] or a lift target [g], and the unit."""


def parse_outputs(texts: Sequence[str], where: str = "--outputs") -> list[tuple[str, float]]:
    """``[(name, value)]`` of ``["ratio_cz@15", "gain@30"]``; InputError naming the bad one."""
    out: list[tuple[str, float]] = []
    for raw in texts:
        name, _, value = raw.strip().partition("@")
        if name not in OUTPUT_KINDS or not value:
            raise InputError(
                f"{where}: {raw.strip()!r} is no output; known: "
                + ", ".join(
                    f"{k}@{'P' if v[0] == 'power' else 'L'}" for k, v in OUTPUT_KINDS.items()
                )
            )
        try:
            number = float(value)
        except ValueError:
            raise InputError(f"{where}: {raw.strip()!r}: {value!r} is not a number") from None
        if not (math.isfinite(number) and number > 0):
            raise InputError(f"{where}: {raw.strip()!r}: the value must be finite and > 0")
        out.append((name, number))
    if not out:
        raise InputError(f"{where}: give at least one output")
    return out


@dataclass(frozen=True)
class InputProblem:
    """The uncertain inputs as SALib sees them, and how a sampled row becomes updates."""

    names: tuple[str, ...]
    bounds: tuple[tuple[float, ...], ...]
    dists: tuple[str, ...]
    choices: dict[str, tuple[Any, ...]] = field(default_factory=dict)
    integer: frozenset[str] = frozenset()

    def salib(self) -> dict[str, Any]:
        """The SALib problem dict (a new one: SALib annotates it)."""
        return {
            "num_vars": len(self.names),
            "names": list(self.names),
            "bounds": [list(b) for b in self.bounds],
            "dists": list(self.dists),
        }

    def updates(self, row: Sequence[float]) -> dict[str, Any]:
        """The configuration updates of one sampled row."""
        out: dict[str, Any] = {}
        for name, x in zip(self.names, row, strict=True):
            if name in self.choices:
                values = self.choices[name]
                out.update(choice_updates(name, values[min(math.floor(x), len(values) - 1)]))
            elif name in self.integer:
                out[name] = round(x)
            else:
                out[name] = float(x)
        return out


def _salib_dist(spec: Any) -> tuple[str, tuple[float, ...]]:
    if isinstance(spec, list):
        return "unif", (float(spec[0]), float(spec[1]))
    d: Distribution = spec
    if d.dist == "uniform":
        return "unif", (d.low, d.high)  # type: ignore[return-value]
    if d.dist == "normal":
        return "norm", (d.mean, d.sd)  # type: ignore[return-value]
    if d.dist == "truncnormal":
        return "truncnorm", (d.low, d.high, d.mean, d.sd)  # type: ignore[return-value]
    if d.dist == "lognormal":
        return "lognorm", (d.mean, d.sd)  # type: ignore[return-value]
    assert d.low is not None and d.high is not None and d.mode is not None
    return "triang", (d.low, d.high, (d.mode - d.low) / (d.high - d.low))


def problem_from_specs(specs: Mapping[str, Any]) -> InputProblem:
    """An :class:`InputProblem` of plain inputs: ``[low, high]``, a :class:`Distribution` or a
    list of names (a choice, sampled uniformly as an index in [0, n))."""
    if len(specs) < 1:
        raise InputError("sensitivity: give at least one input")
    names: list[str] = []
    bounds: list[tuple[float, ...]] = []
    dists: list[str] = []
    choices: dict[str, tuple[Any, ...]] = {}
    for name, spec in specs.items():
        names.append(name)
        if isinstance(spec, list) and spec and isinstance(spec[0], str):
            choices[name] = tuple(spec)
            dists.append("unif")
            bounds.append((0.0, float(len(spec))))
            continue
        dist, b = _salib_dist(spec)
        dists.append(dist)
        bounds.append(b)
    return InputProblem(tuple(names), tuple(bounds), tuple(dists), choices)


def input_problem(cfg: Config, inputs: Mapping[str, Any]) -> InputProblem:
    """The inputs of ``[sensitivity.inputs]`` checked against ``cfg`` (unknown field, a field
    the configuration does not have, a range outside the field's: one ConfigError line)."""
    integer: set[str] = set()
    where = "sensitivity.inputs"
    for name, spec in inputs.items():
        if name in ("ratio", "power"):
            raise ConfigError(
                f"{where}.{name}: an operating value, not an uncertain input; "
                "outputs name their power or lift (ratio_cz@15)"
            )
        if isinstance(spec, list) and spec and isinstance(spec[0], str):
            resolve_variable(cfg, name, values=spec, where=where)
            continue
        if isinstance(spec, list):
            lo_hi = spec
        else:
            d: Distribution = spec
            lo_hi = (
                [d.low, d.high] if d.low is not None and d.high is not None else [d.mean, d.mean]
            )
            if d.dist == "lognormal":
                lo_hi = [math.exp(d.mean), math.exp(d.mean)]  # type: ignore[arg-type]
        var = resolve_variable(cfg, name, bounds=lo_hi, where=where)
        if var.kind == "int":
            integer.add(name)
    p = problem_from_specs(inputs)
    return InputProblem(p.names, p.bounds, p.dists, p.choices, frozenset(integer))


# --------------------------------------------------------------------------- the model


def sample_task(
    cfg_json: str,
    updates: Sequence[tuple[str, Any]],
    outputs: Sequence[tuple[str, float]],
    ratios: Sequence[float],
) -> list[float]:
    """The outputs of one sample (picklable: runs in workers too); NaN where undefined."""
    from hfwr.analysis.constant_lift import efficiency
    from hfwr.analysis.optimal_ratio import sweep_with_optimum
    from hfwr.config import validate_config

    try:
        cfg = validate_config(json.loads(cfg_json)).with_updates(dict(updates))
    except ConfigError:
        return [math.nan] * len(outputs)
    values: dict[tuple[str, float], Any] = {}
    powers = sorted({v for n, v in outputs if OUTPUT_KINDS[n][0] == "power"})
    lifts = sorted({v for n, v in outputs if OUTPUT_KINDS[n][0] == "lift"})
    try:
        if powers:
            ds, opt = sweep_with_optimum(cfg, powers, ratios)
            ok = bool(int(ds.attrs.get("mu_converged", 1)))
            for o in opt:
                p = o["power_w"]
                values[("ratio_cz", p)] = o["ratio_max_cz"] if ok else None
                values[("ratio_lift", p)] = o["ratio_max_lift"] if ok else None
                values[("lift", p)] = o["lift_max_g"] if ok else None
                values[("cz_gain", p)] = o["cz_gain_vs_rotor"] if ok else None
        if lifts:
            for t in efficiency(cfg, lifts, ratios).targets:
                lt = t["lift_g"]
                values[("gain", lt)] = t["efficiency_ratio_vs_rotor"]
                values[("ratio_eff", lt)] = t["ratio_opt"]
                values[("efficiency", lt)] = t["efficiency_opt_g_per_w"]
    except InputError:  # e.g. a power below this sample's idle draw
        return [math.nan] * len(outputs)
    return [math.nan if values.get((n, v)) is None else float(values[(n, v)]) for n, v in outputs]


def model_function(
    cfg: Config,
    problem: InputProblem,
    outputs: Sequence[tuple[str, float]],
    ratios: Sequence[float],
    runner: Runner | None = None,
    progress: Callable[[int, int], None] | None = None,
    batch: int = 16,
) -> Callable[[FloatArray], FloatArray]:
    """``f(X) -> Y`` of the model: each row of X a sample, each column of Y an output; one
    task per distinct sample, ``batch`` tasks at a time (so that progress can be shown)."""
    cfg_json = cfg.model_dump_json()

    def f(x: FloatArray) -> FloatArray:
        keys: dict[str, int] = {}
        tasks: list[tuple[Any, ...]] = []
        where = []
        for row in x:
            upd = tuple(sorted(problem.updates(row).items()))
            k = json.dumps(upd, default=str)
            if k not in keys:
                keys[k] = len(tasks)
                tasks.append((cfg_json, upd, list(outputs), list(ratios)))
            where.append(keys[k])
        results: list[list[float]] = []
        run = runner or Runner()
        for s in range(0, len(tasks), batch):
            results += run.map(sample_task, tasks[s : s + batch])
            if progress:
                progress(min(s + batch, len(tasks)), len(tasks))
        return np.array([results[i] for i in where], float).reshape(len(where), len(outputs))

    return f


# --------------------------------------------------------------------------- SALib


@dataclass
class SensitivityResult:
    """Indices per output and input, the samples and what they cost."""

    method: str
    inputs: list[str]
    outputs: list[str]
    indices: dict[str, dict[str, dict[str, float | None]]]
    undefined: dict[str, int]
    x: FloatArray
    y: FloatArray
    seconds: float
    settings: dict[str, Any]

    def document(self) -> dict[str, Any]:
        """The ``--json`` document."""
        return {
            "method": self.method,
            "inputs": self.inputs,
            "outputs": self.outputs,
            "indices": self.indices,
            "samples": int(self.x.shape[0]),
            "undefined_samples": self.undefined,
            "seconds": self.seconds,
            "settings": self.settings,
        }


def _sample(p: InputProblem, s: SensitivitySection) -> FloatArray:
    if s.method == "sobol":
        from SALib.sample import sobol

        return np.asarray(
            sobol.sample(p.salib(), s.samples, calc_second_order=False, seed=s.seed), float
        )
    from SALib.sample import morris

    return np.asarray(
        morris.sample(p.salib(), s.trajectories, num_levels=s.levels, seed=s.seed), float
    )


def _num(v: Any) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _analyze(
    p: InputProblem, s: SensitivitySection, x: FloatArray, y: FloatArray
) -> dict[str, dict[str, float | None]]:
    if s.method == "sobol":
        from SALib.analyze import sobol

        r = sobol.analyze(
            p.salib(),
            y,
            calc_second_order=False,
            num_resamples=s.resamples,
            conf_level=s.conf_level,
            seed=s.seed,
        )
        return {
            n: {k: _num(r[k][i]) for k in ("S1", "S1_conf", "ST", "ST_conf")}
            for i, n in enumerate(p.names)
        }
    from SALib.analyze import morris

    r = morris.analyze(
        p.salib(),
        x,
        y,
        num_resamples=s.resamples,
        conf_level=s.conf_level,
        num_levels=s.levels,
        seed=s.seed,
    )
    return {
        n: {k: _num(r[k][i]) for k in ("mu", "mu_star", "mu_star_conf", "sigma")}
        for i, n in enumerate(p.names)
    }


def run_sensitivity(
    problem: InputProblem,
    func: Callable[[FloatArray], FloatArray],
    settings: SensitivitySection,
    outputs: Sequence[str],
) -> SensitivityResult:
    """Sample, evaluate ``func`` once on the whole sample (batched) and analyse each output."""
    import warnings

    t0 = time.perf_counter()
    x = _sample(problem, settings)
    y = np.asarray(func(x), float).reshape(x.shape[0], len(outputs))
    indices: dict[str, dict[str, dict[str, float | None]]] = {}
    undefined: dict[str, int] = {}
    for j, name in enumerate(outputs):
        bad = int(np.count_nonzero(~np.isfinite(y[:, j])))
        undefined[name] = bad
        if bad or np.ptp(y[:, j]) == 0.0:  # undefined, or an output no input moves
            keys = (
                ("S1", "S1_conf", "ST", "ST_conf")
                if settings.method == "sobol"
                else ("mu", "mu_star", "mu_star_conf", "sigma")
            )
            fill = None if bad else 0.0
            indices[name] = {n: dict.fromkeys(keys, fill) for n in problem.names}
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            indices[name] = _analyze(problem, settings, x, y[:, j])
    return SensitivityResult(
        settings.method,
        list(problem.names),
        list(outputs),
        indices,
        undefined,
        x,
        y,
        time.perf_counter() - t0,
        settings.model_dump(mode="json", exclude={"inputs", "outputs"}),
    )
