"""Value lists written as text: ``"a,b,c"`` or ``"start:stop:step"`` (stop included).

Used by the command line (every option that takes several values) and by design-grid files.
Kept free of heavy imports so that ``hfwr power`` parses its options without loading the
model. A range is counted before any value is made: one that would give more than ``limit``
values (``0:1:1e-12``), or whose count overflows (``0:1:1e-320``), is refused in one line.
"""

from __future__ import annotations

import math

from hfwr.errors import InputError

__all__ = ["MAX_VALUES", "parse_range", "range_count"]

MAX_VALUES = 1_000_000
"""The most values one list or range gives unless the caller allows more."""


def _number(text: str) -> float:
    x = float(text)  # ValueError for text that is not a number
    if not math.isfinite(x):
        raise ValueError
    return x


def range_count(start: float, stop: float, step: float) -> float:
    """How many values ``start:stop:step`` gives (stop included to 1e-9 steps); may be inf."""
    span = (stop - start) / step
    if not math.isfinite(span):
        return math.inf
    return math.floor(span + 1e-9) + 1


def parse_range(text: str, name: str, limit: int = MAX_VALUES, hint: str = "") -> list[float]:
    """Parse ``"a,b,c"`` or ``"start:stop:step"`` (stop included) into finite floats.

    Parameters
    ----------
    text
        A comma list (a trailing comma is allowed) or ``start:stop:step`` with ``step > 0``
        and ``stop >= start``; ``stop`` is included when it lies on the grid (to 1e-9 steps).
    name
        The option or field named in the error message.
    limit
        The most values allowed (default :data:`MAX_VALUES`).
    hint
        Appended to the too-many-values message (e.g. how to allow more).

    Raises
    ------
    InputError
        When the text is neither form, a value is not finite (nan, inf, 1e309), or there
        would be more than ``limit`` values.
    """
    form = f"{name} = {text!r}: give a comma list (10,15,20) or start:stop:step (0:1:0.1)"
    if ":" in text:
        try:
            parts = [float(x) for x in text.split(":")]
        except ValueError:
            raise InputError(form) from None
        if len(parts) != 3:
            raise InputError(form)
        if not all(math.isfinite(x) for x in parts):
            raise InputError(f"{name} = {text!r}: start, stop and step must be finite numbers")
        start, stop, step = parts
        if step <= 0 or stop < start:
            raise InputError(form + "; step > 0 and stop >= start")
        n = range_count(start, stop, step)
        if n > limit:
            count = "too many" if math.isinf(n) else f"{int(n):,}" if n < 1e15 else f"about {n:.3g}"
            raise InputError(
                f"{name} = {text!r}: {count} values, more than the limit of {limit:,}{hint}"
            )
        vals = [round(start + i * step, 12) for i in range(int(n))]
    else:
        cells = [x for x in text.split(",") if x.strip()]
        if len(cells) > limit:
            raise InputError(
                f"{name}: {len(cells):,} values, more than the limit of {limit:,}{hint}"
            )
        try:
            vals = [float(x) for x in cells]
        except ValueError:
            raise InputError(form) from None
    if not vals or not all(math.isfinite(v) for v in vals):
        raise InputError(f"{name} = {text!r}: no finite values")
    return vals
