"""The design-study file: ``[optimize]`` (bounds of an optimisation) and ``[sensitivity]``
(uncertain inputs of a global sensitivity run), read by ``hfwr optimize --bounds FILE`` and
``hfwr sensitivity --inputs FILE``.

The study lives in its own TOML file, not in the configuration: a configuration describes one
rotor (``best.toml`` is one, and loads with ``--config``), a study describes a family of them.
Keeping them apart leaves :class:`hfwr.config.Config`, every file that loads today and every
stored fingerprint unchanged. The same file may hold both sections.

Every numeric field is strict, finite and bounded (:mod:`hfwr.config.fields`). What the names
refer to (dotted configuration fields, their ranges, whether this configuration has them) is
checked against a configuration by :mod:`hfwr.analysis.design.space`::

    [optimize]
    objectives = ["efficiency@35"]          # or "lift@15", "efficiency", "lift", "wing_area"
    seed = 1
    population = 24
    generations = 20
    [optimize.variables]                    # [lower, upper] in the field's unit
    "geometry.span_m" = [0.12, 0.20]
    "pitch.phi_max_deg" = [15.0, 35.0]
    ratio = [0.0, 1.0]
    [optimize.choices]                      # a discrete choice among listed values
    "readings.motor_model" = ["fit", "dc"]

    [sensitivity]
    outputs = ["ratio_cz@15", "gain@30", "gain@40", "lift@15"]
    method = "sobol"
    [sensitivity.inputs]
    "pitch.k" = [0.8, 0.95]                                  # uniform
    "cycle.mu_factor" = { dist = "normal", mean = 0.65, sd = 0.03 }
    "pitch.rest_stop" = ["min", "max"]                       # a discrete choice
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, Field, ValidationError, field_validator, model_validator

from hfwr.config.fields import Range, count, real, real_item
from hfwr.config.loading import parse_config_text, read_text_file
from hfwr.config.messages import format_errors
from hfwr.config.sections import STRICT
from hfwr.errors import ConfigError

__all__ = [
    "MAX_STUDY_BYTES",
    "MAX_VARIABLES",
    "DesignFile",
    "Distribution",
    "OptimizeSection",
    "SensitivitySection",
    "load_design_file",
    "validate_design",
]

MAX_STUDY_BYTES = 1 << 18
"""Largest study file read [bytes] (256 KiB; a study needs a few hundred bytes)."""

MAX_VARIABLES = 64
"""Most variables (or inputs) of one study: beyond, no sampler or optimiser here is useful."""

VALUE = Range(-1e9, 1e9)
"""A bound in the field's own unit; the field's range is checked against the configuration."""

SEED = Range(0, 1_000_000, integer=True)
SEED_TEXT = "seed of the random generator [-]; assumption: a million seeds are enough"
OUTPUT_TEXT = (
    "NAME@VALUE, e.g. ratio_cz@15 (optimal hybrid ratio by max C_Z at 15 W), gain@30 "
    "(epsilon(theta_opt)/epsilon(0) at 30 g); docs/optimize.md lists them"
)


class Distribution(BaseModel):
    """An uncertain input's distribution, in the field's unit.

    ``uniform``: low, high; ``normal``: mean, sd; ``truncnormal``: low, high, mean, sd;
    ``lognormal``: mean, sd of ln(x); ``triangular``: low, high, mode.
    """

    model_config = STRICT
    dist: Literal["uniform", "normal", "truncnormal", "lognormal", "triangular"]
    low: float | None = real(None, VALUE, "lower end [field unit]")
    high: float | None = real(None, VALUE, "upper end [field unit]")
    mean: float | None = real(None, VALUE, "mean [field unit] (lognormal: of ln x)")
    sd: float | None = real(
        None, Range(0.0, 1e9, lo_open=True), "standard deviation [field unit]; > 0"
    )
    mode: float | None = real(None, VALUE, "most likely value [field unit] (triangular)")

    @model_validator(mode="after")
    def _check(self) -> Distribution:
        need = {
            "uniform": ("low", "high"),
            "normal": ("mean", "sd"),
            "truncnormal": ("low", "high", "mean", "sd"),
            "lognormal": ("mean", "sd"),
            "triangular": ("low", "high", "mode"),
        }[self.dist]
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"dist = {self.dist!r} needs {', '.join(missing)}")
        extra = [k for k in ("low", "high", "mean", "sd", "mode") if k not in need]
        given = [k for k in extra if getattr(self, k) is not None]
        if given:
            raise ValueError(f"dist = {self.dist!r} takes no {', '.join(given)}")
        if self.low is not None and self.high is not None and self.low >= self.high:
            raise ValueError(f"low = {self.low:g} must be < high = {self.high:g}")
        if self.mode is not None and not (self.low <= self.mode <= self.high):  # type: ignore[operator]
            raise ValueError(f"mode = {self.mode:g} must lie in [low, high]")
        return self


if TYPE_CHECKING:
    Bounds = list[float]
    Choices = list[Any]
else:
    Bounds = list[real_item(VALUE)]
    Choices = list[str] | list[real_item(VALUE)] | list[dict[str, Any]]


def _check_bounds(section: str, variables: dict[str, Any]) -> None:
    """Each variable's bounds: two numbers, lower <= upper (ValueError naming it)."""
    if len(variables) > MAX_VARIABLES:
        raise ValueError(f"{section}: {len(variables)} entries, at most {MAX_VARIABLES}")
    for name, b in variables.items():
        if not (isinstance(b, list) and b and isinstance(b[0], float)):
            continue  # a choice or a distribution
        if len(b) != 2:
            raise ValueError(f"{section}.{name}: give [lower, upper], got {len(b)} numbers")
        if b[0] > b[1]:
            raise ValueError(f"{section}.{name}: lower {b[0]:g} > upper {b[1]:g}")


def _check_choices(section: str, choices: dict[str, list[Any]]) -> None:
    for name, values in choices.items():
        if not 1 <= len(values) <= MAX_VARIABLES:
            raise ValueError(f"{section}.{name}: give 1 to {MAX_VARIABLES} values")


class OptimizeSection(BaseModel):
    """``[optimize]``: what is varied within which bounds, and the optimiser's budget."""

    model_config = STRICT
    objectives: list[str] | None = Field(
        None,
        description="what to optimise (efficiency@L [g], lift@P [W], efficiency, lift, power, "
        "wing_area); --lift / --power / --objectives on the command line override it",
        max_length=8,
    )
    variables: dict[str, Bounds] = Field(
        default_factory=dict,
        description="dotted configuration field (or ratio, power) -> [lower, upper] in the "
        "field's unit; lower = upper fixes it",
    )
    choices: dict[str, Choices] = Field(
        default_factory=dict,
        description="dotted configuration field or section -> the values (or tables) to "
        "choose among",
    )
    seed: int = count(1, SEED, SEED_TEXT)
    population: int = count(
        24,
        Range(4, 100_000, integer=True),
        "candidates per generation [-]; at least 4 (differential evolution's minimum)",
    )
    generations: int = count(
        20, Range(1, 100_000, integer=True), "generations of the global search [-]"
    )
    tolerance: float = real(
        1e-4,
        Range(0.0, 1.0),
        "differential evolution's relative convergence tolerance [-] (scipy's tol)",
    )
    polish: bool = Field(True, description="refine the best candidate by a local search")
    polish_method: Literal["Nelder-Mead", "L-BFGS-B"] = Field(
        "Nelder-Mead", description="scipy.optimize.minimize method of the polish (within bounds)"
    )
    polish_evaluations: int = count(
        80, Range(1, 100_000, integer=True), "most evaluations of the polish [-]"
    )

    @model_validator(mode="after")
    def _check(self) -> OptimizeSection:
        _check_bounds("optimize.variables", self.variables)
        _check_choices("optimize.choices", self.choices)
        both = sorted(set(self.variables) & set(self.choices))
        if both:
            raise ValueError(f"optimize: {both[0]} is both a variable and a choice")
        return self


InputSpec = list[float] | list[str] | Distribution


def _number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _input_spec(name: str, value: Any) -> InputSpec:
    """One ``[sensitivity.inputs]`` entry as bounds, a choice or a :class:`Distribution`."""
    where = f"sensitivity.inputs.{name}"
    if isinstance(value, dict):
        try:
            return Distribution.model_validate(value)
        except ValidationError as err:
            lines = [ln.removeprefix("config: ") for ln in format_errors(err, Distribution)]
            raise ValueError(f"{where}: {'; '.join(lines)}") from None
    if isinstance(value, list) and len(value) == 2 and all(_number(v) for v in value):
        lo, hi = float(value[0]), float(value[1])
        if not lo < hi:
            raise ValueError(
                f"{where}: lower {lo:g} must be < upper {hi:g} (an input that does not vary "
                "has no sensitivity)"
            )
        return [lo, hi]
    if isinstance(value, list) and len(value) >= 2 and all(isinstance(v, str) for v in value):
        return list(value)
    raise ValueError(
        f"{where}: give [low, high] (uniform), two or more names (a discrete choice) or "
        "{dist = 'uniform'|'normal'|'truncnormal'|'lognormal'|'triangular', ...}"
    )


class SensitivitySection(BaseModel):
    """``[sensitivity]``: the uncertain inputs, the outputs and the sampler's budget."""

    model_config = STRICT
    outputs: list[str] | None = Field(
        None, description=f"outputs, {OUTPUT_TEXT}", min_length=1, max_length=16
    )
    inputs: dict[str, Any] = Field(
        default_factory=dict,
        description="dotted configuration field -> [low, high] (uniform), a list of names "
        "(a discrete choice, equally likely) or {dist = ...}",
    )
    method: Literal["sobol", "morris"] = Field(
        "sobol", description="sobol: Saltelli sampling, S1 and ST; morris: elementary effects"
    )
    samples: int = count(
        64,
        Range(2, 1 << 20, integer=True),
        "Sobol' base sample N [-]: N (D + 2) model runs; a power of 2 keeps the sequence balanced",
    )
    trajectories: int = count(
        10,
        Range(1, 100_000, integer=True),
        "Morris trajectories r [-]: r (D + 1) model runs; 1 is a one-at-a-time screen",
    )
    levels: int = count(4, Range(2, 1000, integer=True), "Morris grid levels [-]")
    resamples: int = count(
        100, Range(10, 100_000, integer=True), "bootstrap resamples of the confidence intervals"
    )
    conf_level: float = real(
        0.95, Range(0.5, 1.0, hi_open=True), "confidence level of the intervals [-]"
    )
    seed: int = count(1, SEED, SEED_TEXT)

    @field_validator("inputs", mode="before")
    @classmethod
    def _inputs(cls, value: Any) -> Any:
        if not isinstance(value, dict):
            return value
        if len(value) > MAX_VARIABLES:
            raise ValueError(f"{len(value)} inputs, at most {MAX_VARIABLES}")
        return {str(k): _input_spec(str(k), v) for k, v in value.items()}


class DesignFile(BaseModel):
    """A study file: either section or both."""

    model_config = STRICT
    optimize: OptimizeSection | None = None
    sensitivity: SensitivitySection | None = None


def load_design_file(path: str | Path) -> DesignFile:
    """Read and validate a study file (one ConfigError line per problem, naming the field)."""
    p = Path(path)
    data = parse_config_text(read_text_file(p, "study file", MAX_STUDY_BYTES), str(p))
    return validate_design(data, str(p))


def validate_design(data: dict[str, Any], where: str = "study") -> DesignFile:
    """Validate a parsed study; ConfigError lines prefixed with ``where``."""
    try:
        return DesignFile.model_validate(data)
    except ValidationError as err:
        raise ConfigError([f"{where}: {line}" for line in format_errors(err, DesignFile)]) from None
