"""Value lists written as text: ``"a,b,c"`` or ``"start:stop:step"`` (stop included).

Used by the command line (every option that takes several values) and by design-grid files.
Kept free of heavy imports so that ``hfwr power`` parses its options without loading the
model.
"""

from __future__ import annotations

import numpy as np

from hfwr.errors import InputError

__all__ = ["parse_range"]


def parse_range(text: str, name: str) -> list[float]:
    """Parse ``"a,b,c"`` or ``"start:stop:step"`` (stop included) into floats.

    Parameters
    ----------
    text
        A comma list (a trailing comma is allowed) or ``start:stop:step`` with ``step > 0``
        and ``stop >= start``; ``stop`` is included when it lies on the grid (to 1e-9 steps).
    name
        The option or field named in the error message.

    Raises
    ------
    InputError
        When the text is neither form, or a value is not finite.
    """
    try:
        if ":" in text:
            parts = [float(x) for x in text.split(":")]
            if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
                raise ValueError
            n = int(np.floor((parts[1] - parts[0]) / parts[2] + 1e-9)) + 1
            vals = [round(parts[0] + i * parts[2], 12) for i in range(n)]
        else:
            vals = [float(x) for x in text.split(",") if x.strip()]
    except (ValueError, OverflowError):
        raise InputError(
            f"{name} = {text!r}: give a comma list (10,15,20) or start:stop:step (0:1:0.1)"
        ) from None
    if not vals or not all(np.isfinite(vals)):
        raise InputError(f"{name} = {text!r}: no finite values")
    return vals
