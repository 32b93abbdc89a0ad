"""A design space: the variables of an optimisation or the inputs of a sensitivity run, checked
against a configuration, and the map from a vector of numbers to configuration updates.

A variable is a dotted configuration field (``geometry.span_m``), or ``ratio`` (the hybrid
ratio of the operating point, Eq 19) or ``power`` (its total power P_total [W]). Each is
``real`` (a float field within [lower, upper]), ``int`` (an integer field, rounded) or
``choice`` (one of listed values or tables, by index). Bounds are in the field's unit, as in
the configuration file (degrees for ``*_deg`` fields).

:func:`resolve_variable` refuses, with one :class:`~hfwr.errors.ConfigError` line, a name that
is no configuration field (with the nearest field), a field this configuration does not have
(unset, or not a number), and bounds outside the field's own allowed range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from hfwr.config import Config
from hfwr.config.messages import section_type, suggest
from hfwr.errors import ConfigError

__all__ = [
    "OPERATING",
    "DesignSpace",
    "Variable",
    "field_range",
    "resolve_variable",
    "space_from_bounds",
]

OPERATING = ("ratio", "power")
"""Variables of the operating point rather than of the configuration."""

Kind = Literal["real", "int", "choice"]
FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Variable:
    """One variable: its name, kind, bounds (choice: 0 .. n-1) and, for a choice, the values."""

    name: str
    kind: Kind
    lower: float
    upper: float
    values: tuple[Any, ...] = ()

    @property
    def fixed(self) -> bool:
        """lower == upper: not searched, applied as is."""
        return self.lower == self.upper

    def value(self, x: float) -> Any:
        """The configuration value at the coordinate ``x`` (rounded for int and choice)."""
        if self.kind == "real":
            return float(min(max(x, self.lower), self.upper))
        i = int(min(max(round(x), self.lower), self.upper))
        return self.values[i] if self.kind == "choice" else i


def _walk(path: str) -> tuple[type[BaseModel], FieldInfo | None, str]:
    """(the model holding the last name, its FieldInfo or None, the dotted prefix found)."""
    model: type[BaseModel] = Config
    info: FieldInfo | None = None
    parts = path.split(".")
    for i, part in enumerate(parts):
        info = model.model_fields.get(part)
        if info is None:
            where = ".".join(parts[:i]) or "config"
            raise ConfigError(
                f"{path}: unknown variable (no field {part!r} in {where})"
                + suggest(part, model, Config if model is Config else None)
            )
        if i < len(parts) - 1:
            sub = section_type(info)
            if sub is None:
                head = ".".join(parts[: i + 1])
                raise ConfigError(f"{path}: unknown variable ({head} is no section)")
            model = sub
    return model, info, path


def _current(cfg: Config, path: str) -> Any:
    node: Any = cfg.model_dump()
    for part in path.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def field_range(info: FieldInfo) -> tuple[float, float, bool, bool]:
    """(lo, hi, lo_open, hi_open) of a bounded numeric field (infinite where unbounded)."""
    lo, hi, lo_open, hi_open = -math.inf, math.inf, False, False
    for m in info.metadata:
        if getattr(m, "ge", None) is not None:
            lo = float(m.ge)
        if getattr(m, "gt", None) is not None:
            lo, lo_open = float(m.gt), True
        if getattr(m, "le", None) is not None:
            hi = float(m.le)
        if getattr(m, "lt", None) is not None:
            hi, hi_open = float(m.lt), True
    return lo, hi, lo_open, hi_open


def _allowed(info: FieldInfo) -> str:
    extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
    return str(extra.get("allowed", "its range"))


def _check_in_range(where: str, path: str, info: FieldInfo, bounds: Sequence[float]) -> None:
    lo, hi, lo_open, hi_open = field_range(info)
    for b in bounds:
        below = b < lo or (lo_open and b == lo)
        above = b > hi or (hi_open and b == hi)
        if below or above:
            raise ConfigError(
                f"{where}.{path}: bound {b:g} outside the field's allowed {_allowed(info)}"
            )


def _operating(where: str, name: str, lower: float, upper: float, cfg: Config) -> Variable:
    if name == "ratio" and not (0.0 <= lower <= upper <= 1.0):
        raise ConfigError(f"{where}.ratio: [{lower:g}, {upper:g}] must lie within [0, 1]")
    if name == "power":
        from hfwr.physics.power import idle_power

        idle = idle_power(cfg.motors)
        if lower <= idle:
            raise ConfigError(
                f"{where}.power: lower {lower:g} W must be above the idle draw {idle:.3g} W"
            )
    return Variable(name, "real", float(lower), float(upper))


def resolve_variable(
    cfg: Config,
    name: str,
    bounds: Sequence[float] | None = None,
    values: Sequence[Any] | None = None,
    where: str = "optimize.variables",
) -> Variable:
    """A checked :class:`Variable` of ``cfg``: ``bounds`` [lower, upper] or choice ``values``.

    Raises ConfigError (one line) for an unknown name, a field the configuration does not have
    (unset or not a number), lower > upper, or a bound outside the field's allowed range.
    """
    if bounds is not None:
        lower, upper = float(bounds[0]), float(bounds[1])
        if not (math.isfinite(lower) and math.isfinite(upper)):
            raise ConfigError(f"{where}.{name}: bounds must be finite numbers")
        if lower > upper:
            raise ConfigError(f"{where}.{name}: lower {lower:g} > upper {upper:g}")
    if name in OPERATING:
        if bounds is None:
            raise ConfigError(f"{where}.{name}: give [lower, upper], not a choice")
        return _operating(where, name, lower, upper, cfg)
    try:
        _model, info, _ = _walk(name)
    except ConfigError as err:
        raise ConfigError(f"{where}.{err.problems[0]}") from None
    assert info is not None
    current = _current(cfg, name)
    if values is not None:
        return _choice(cfg, name, list(values), where)
    assert bounds is not None
    if current is None:
        raise ConfigError(
            f"{where}.{name}: the configuration does not have this field (it is unset here; "
            "set it in the configuration first)"
        )
    if isinstance(current, bool) or not isinstance(current, int | float):
        raise ConfigError(
            f"{where}.{name}: not a number in the configuration ({type(current).__name__}); "
            "give it as a choice instead"
        )
    _check_in_range(where, name, info, (lower, upper))
    kind: Kind = "int" if isinstance(current, int) else "real"
    if kind == "int" and (lower != math.floor(lower) or upper != math.floor(upper)):
        raise ConfigError(f"{where}.{name}: an integer field needs integer bounds")
    return Variable(name, kind, lower, upper)


def choice_updates(name: str, value: Any) -> dict[str, Any]:
    """The configuration updates of one choice: a value, or a table merged into a section."""
    if isinstance(value, Mapping):
        return {f"{name}.{k}": v for k, v in value.items()}
    return {name: value}


def _choice(cfg: Config, name: str, values: list[Any], where: str) -> Variable:
    for v in values:
        try:
            cfg.with_updates(choice_updates(name, v))
        except ConfigError as err:
            raise ConfigError(f"{where}.{name}: choice refused: {err.problems[0]}") from None
    return Variable(name, "choice", 0.0, float(len(values) - 1), tuple(values))


@dataclass(frozen=True)
class DesignSpace:
    """The variables, in order; the searched ones form the vector ``x``."""

    variables: tuple[Variable, ...]
    defaults: dict[str, float] = field(default_factory=dict)

    @property
    def free(self) -> tuple[Variable, ...]:
        """The searched variables (lower < upper), the coordinates of ``x``."""
        return tuple(v for v in self.variables if not v.fixed)

    @property
    def names(self) -> list[str]:
        return [v.name for v in self.free]

    @property
    def lower(self) -> FloatArray:
        return np.array([v.lower for v in self.free], float)

    @property
    def upper(self) -> FloatArray:
        return np.array([v.upper for v in self.free], float)

    @property
    def integrality(self) -> NDArray[np.bool_]:
        return np.array([v.kind != "real" for v in self.free], bool)

    def has(self, name: str) -> bool:
        return any(v.name == name for v in self.variables)

    def decode(self, x: Sequence[float]) -> tuple[dict[str, Any], dict[str, Any]]:
        """(configuration updates, operating values {ratio, power}) of the vector ``x``."""
        updates: dict[str, Any] = {}
        operating: dict[str, Any] = dict(self.defaults)
        coords = iter(x)
        for v in self.variables:
            value = v.value(v.lower if v.fixed else float(next(coords)))
            if v.name in OPERATING:
                operating[v.name] = value
            elif v.kind == "choice":
                updates.update(choice_updates(v.name, value))
            else:
                updates[v.name] = value
        return updates, operating

    def design(self, x: Sequence[float]) -> dict[str, Any]:
        """``{variable: value}`` of ``x`` (a choice by its value; a table choice by index)."""
        out: dict[str, Any] = {}
        coords = iter(x)
        for v in self.variables:
            value = v.value(v.lower if v.fixed else float(next(coords)))
            out[v.name] = value if not isinstance(value, Mapping) else v.values.index(value)
        return out


def space_from_bounds(
    cfg: Config,
    variables: Mapping[str, Sequence[float]],
    choices: Mapping[str, Sequence[Any]] | None = None,
    where: str = "optimize.variables",
) -> DesignSpace:
    """A checked :class:`DesignSpace` of ``cfg`` (variables first, then choices)."""
    out = [resolve_variable(cfg, k, bounds=b, where=where) for k, b in variables.items()]
    where_c = where.replace("variables", "choices")
    out += [resolve_variable(cfg, k, values=v, where=where_c) for k, v in (choices or {}).items()]
    return DesignSpace(tuple(out))
