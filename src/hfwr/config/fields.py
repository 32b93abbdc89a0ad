"""Strict, finite, bounded field types of the configuration.

Every numeric field of :mod:`hfwr.config` is built by :func:`real` or :func:`count`: strict (a
TOML boolean or string is not a number, a float is not an integer; a TOML integer is accepted
for a float field, ``span_m = 1`` is 1 m), finite (no nan or inf) and inside a closed or
half-open range that its description justifies. The range is kept in the field's JSON-schema
extra as text (``"[0.01, 2] m"``) so that :mod:`hfwr.config.messages` can name it, with the
unit beside it (``"m"``) for the reference table (:mod:`hfwr.config.reference`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any

import annotated_types as at
from pydantic import AllowInfNan, Field, Strict

__all__ = ["Range", "count", "entries", "real", "real_item"]


def _num(x: float) -> str:
    """A bound as written in messages: ``0.01``, ``1e+05``, ``100``."""
    return f"{x:g}" if math.isfinite(x) else str(x)


@dataclass(frozen=True)
class Range:
    """An allowed interval ``lo..hi`` in the field's unit.

    Attributes
    ----------
    lo, hi : float
        The bounds (finite).
    lo_open, hi_open : bool
        Whether the bound itself is excluded.
    unit : str
        The unit as written after the interval (``"m"``, ``"N m"``; ``"-"`` for a pure number).
    integer : bool
        An integer field (no fraction).
    """

    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False
    unit: str = "-"
    integer: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo < self.hi):
            raise ValueError(f"bad range {self.lo}..{self.hi}")

    def text(self) -> str:
        """The interval in mathematical notation with its unit, e.g. ``(0, 2] m``."""
        left = "(" if self.lo_open else "["
        right = ")" if self.hi_open else "]"
        unit = "" if self.unit == "-" else f" {self.unit}"
        return f"{left}{_num(self.lo)}, {_num(self.hi)}{right}{unit}"

    def kind(self) -> str:
        """``an integer`` or ``a finite number``."""
        return "an integer" if self.integer else "a finite number"

    def constraints(self) -> list[Any]:
        """The annotated-types bounds pydantic enforces."""
        return [
            at.Gt(self.lo) if self.lo_open else at.Ge(self.lo),
            at.Lt(self.hi) if self.hi_open else at.Le(self.hi),
        ]


def _description(text: str, rng: Range) -> str:
    return f"{text}; allowed {rng.text()}"


def real(default: float | None, rng: Range, description: str) -> Any:
    """A strict finite float field in ``rng`` (a TOML integer is accepted and converted).

    ``description`` states the quantity with its unit in brackets and why the range is what it
    is (``assumption: ...`` where the bound is a judgement).
    """
    return Field(
        default,
        strict=True,
        allow_inf_nan=False,
        gt=rng.lo if rng.lo_open else None,
        ge=None if rng.lo_open else rng.lo,
        lt=rng.hi if rng.hi_open else None,
        le=None if rng.hi_open else rng.hi,
        description=_description(description, rng),
        json_schema_extra={"allowed": rng.text(), "kind": rng.kind(), "unit": rng.unit},
    )


def count(default: int, rng: Range, description: str) -> Any:
    """A strict integer field in ``rng`` (a float such as ``12.0`` or ``12.5`` is refused)."""
    assert rng.integer, "count() needs an integer Range"
    return Field(
        default,
        strict=True,
        ge=int(rng.lo) + (1 if rng.lo_open else 0),
        le=int(rng.hi) - (1 if rng.hi_open else 0),
        description=_description(description, rng),
        json_schema_extra={"allowed": rng.text(), "kind": rng.kind(), "unit": rng.unit},
    )


def real_item(rng: Range) -> Any:
    """The type of one entry of a list or tuple field: a strict finite float in ``rng``."""
    return Annotated[float, Strict(), AllowInfNan(False), *rng.constraints()]


def entries(
    default: Any,
    rng: Range,
    description: str,
    min_length: int | None = None,
    max_length: int | None = None,
) -> Any:
    """A list/tuple field whose entries are :func:`real_item` of ``rng``, with at least
    ``min_length`` and at most ``max_length`` of them. TOML arrays are accepted for tuples."""
    return Field(
        default,
        description=_description(description, rng) + " for each entry",
        json_schema_extra={
            "allowed": rng.text(),
            "kind": rng.kind(),
            "unit": rng.unit,
            "entries": True,
        },
        min_length=min_length,
        max_length=max_length,
    )
