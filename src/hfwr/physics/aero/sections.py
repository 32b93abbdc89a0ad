"""Wing section shapes for the Reynolds-aware polar (``aero.section``, issue 13).

A section is a closed contour in Selig order: from the trailing edge over the upper surface
to the leading edge and back along the lower surface, x from 0 (leading edge) to 1 (trailing
edge), as an ``(N, 2)`` array.

Named sections (the prototype's wings are thin spar-and-film plates):

``flat_plate``
    Symmetric, 2 % thick: the NACA four-digit thickness envelope (round leading edge like the
    spar, sharp trailing edge like the film) scaled to t/c = 0.02, the 1.93 % thick flat plate
    of Pelletier & Mueller (2000) rounded to 2 %.
``cambered_plate``
    The same 2 % envelope about a circular-arc camber line of 4 % height at mid-chord, the
    4 %-camber plate of Pelletier & Mueller (2000); a 4-5 % circular arc is the usual best
    low-Reynolds-number plate (Laitone 1997, Okamoto et al. 1996).

``file``: a coordinates file (``aero.section_file``) in Selig or Lednicer format, read by
:func:`read_section_file`.

References
----------
Pelletier, A. & Mueller, T. J. (2000). Low Reynolds number aerodynamics of low-aspect-ratio,
thin/flat/cambered-plate wings. *J. Aircraft* 37(5), 825-832.
Laitone, E. V. (1997). Wind tunnel tests of wings at Reynolds numbers below 70 000.
*Exp. Fluids* 23, 405-409.
Okamoto, M., Yasuda, K. & Azuma, A. (1996). Aerodynamic characteristics of the wings and body
of a dragonfly. *J. Exp. Biol.* 199, 281-294.
Abbott, I. H. & von Doenhoff, A. E. (1959). *Theory of Wing Sections*, Sec. 6.4 (NACA
four-digit thickness distribution).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hfwr.errors import DataError

__all__ = [
    "CAMBER",
    "MAX_POINTS",
    "MIN_POINTS",
    "NAMED_SECTIONS",
    "THICKNESS",
    "cambered_plate",
    "flat_plate",
    "named_section",
    "read_section_file",
]

FloatArray = NDArray[np.float64]

THICKNESS = 0.02
"""Thickness-to-chord ratio of the named plates [-]."""

CAMBER = 0.04
"""Camber height of ``cambered_plate``, circular arc, at mid-chord [-]."""

NAMED_SECTIONS: tuple[str, ...] = ("flat_plate", "cambered_plate")
"""The wing sections ``aero.section`` names (besides ``file``)."""

MIN_POINTS = 10
"""Fewest contour points a coordinates file may give."""

MAX_POINTS = 2000
"""Most contour points a coordinates file may give."""

_N_SIDE = 81  # points per surface of the named sections (cosine spacing)


def _naca_half_thickness(x: FloatArray, t: float) -> FloatArray:
    """NACA four-digit half-thickness [-] at x [-] for thickness ratio t, closed trailing edge."""
    return (
        5.0 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    )


def _section(thickness: float, camber: float) -> FloatArray:
    """Selig-ordered contour of the NACA envelope about a circular-arc camber line."""
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, _N_SIDE)))
    yt = _naca_half_thickness(x, thickness)
    if camber > 0.0:
        radius = (0.25 + camber * camber) / (2.0 * camber)  # arc through (0,0), (1,0), (1/2,h)
        root = np.sqrt(radius * radius - (x - 0.5) ** 2)
        yc = root - (radius - camber)
        theta = np.arctan(-(x - 0.5) / root)
    else:
        yc = np.zeros_like(x)
        theta = np.zeros_like(x)
    xu, yu = x - yt * np.sin(theta), yc + yt * np.cos(theta)
    xl, yl = x + yt * np.sin(theta), yc - yt * np.cos(theta)
    upper = np.stack([xu[::-1], yu[::-1]], axis=1)
    lower = np.stack([xl[1:], yl[1:]], axis=1)
    return np.ascontiguousarray(np.concatenate([upper, lower]))


def flat_plate() -> FloatArray:
    """The ``flat_plate`` contour: symmetric, t/c = 2 %, shape ``(N, 2)`` in Selig order."""
    return _section(THICKNESS, 0.0)


def cambered_plate() -> FloatArray:
    """The ``cambered_plate`` contour: t/c = 2 % about a 4 % circular-arc camber line."""
    return _section(THICKNESS, CAMBER)


def named_section(name: str) -> FloatArray:
    """The contour of a named section (``flat_plate`` or ``cambered_plate``)."""
    if name == "flat_plate":
        return flat_plate()
    if name == "cambered_plate":
        return cambered_plate()
    raise DataError(f"aero.section = {name!r}: must be one of {', '.join(NAMED_SECTIONS)}")


def _parse_pairs(p: Path, lines: list[str]) -> tuple[list[tuple[int, float, float]], list[str]]:
    """(line number, x, y) of every non-blank line after the title, and the problems."""
    rows: list[tuple[int, float, float]] = []
    problems: list[str] = []
    for no, line in enumerate(lines[1:], start=2):
        cells = line.replace(",", " ").split()
        if not cells:
            continue
        if len(cells) != 2:
            problems.append(f"{p}: line {no}: {len(cells)} values, expected 2 (x y)")
            continue
        values = []
        for name, cell in zip(("x", "y"), cells, strict=True):
            try:
                v = float(cell)
            except ValueError:
                problems.append(f"{p}: line {no}, column {name}: not a number")
                continue
            if not math.isfinite(v):
                problems.append(f"{p}: line {no}, column {name}: not finite")
                continue
            values.append(v)
        if len(values) == 2:
            rows.append((no, values[0], values[1]))
    return rows, problems


def _lednicer_to_selig(
    p: Path, rows: list[tuple[int, float, float]]
) -> tuple[FloatArray | None, list[str]]:
    """Lednicer (counts line, upper LE->TE, lower LE->TE) into Selig order."""
    no, nu, nl = rows[0]
    if nu != int(nu) or nl != int(nl) or nu < 2 or nl < 2:
        return None, [f"{p}: line {no}: point counts must be whole numbers >= 2"]
    n_up, n_low = int(nu), int(nl)
    pts = rows[1:]
    if len(pts) != n_up + n_low:
        return None, [f"{p}: line {no}: counts {n_up} + {n_low} points, the file has {len(pts)}"]
    xy = np.array([(x, y) for _, x, y in pts])
    upper, lower = xy[:n_up], xy[n_up:]
    if np.array_equal(lower[0], upper[0]):  # both surfaces start at the leading edge
        lower = lower[1:]
    return np.concatenate([upper[::-1], lower]), []


def _check_contour(p: Path, xy: FloatArray, first_line: int, last_line: int) -> list[str]:
    problems = []
    n = xy.shape[0]
    if n < MIN_POINTS or n > MAX_POINTS:
        problems.append(f"{p}: {n} contour points, expected {MIN_POINTS}..{MAX_POINTS}")
        return problems
    x = xy[:, 0]
    chord = float(x.max() - x.min())
    if not chord > 0.0:
        return [f"{p}: column x: all points at one x, the section has no chord"]
    lead = int(np.argmin(x))
    if lead in (0, n - 1):
        problems.append(
            f"{p}: column x: the leading edge (smallest x) is an end of the contour; "
            "expected Selig order (trailing edge, upper surface, leading edge, lower surface)"
        )
    tail = x.min() + 0.9 * chord
    if x[0] < tail:
        problems.append(
            f"{p}: line {first_line}, column x: the contour must start at the "
            "trailing edge (within 10 % of the chord of the largest x)"
        )
    if x[-1] < tail:
        problems.append(
            f"{p}: line {last_line}, column x: the contour must end at the "
            "trailing edge (within 10 % of the chord of the largest x)"
        )
    if not problems:
        y = xy[:, 1]
        area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        if not area > 0.0:
            problems.append(
                f"{p}: the contour encloses no area counter-clockwise: expected the upper "
                "surface first (Selig order), from the trailing edge to the leading edge"
            )
    return problems


def read_section_file(path: str | Path) -> FloatArray:
    """Read a section coordinates file (Selig or Lednicer ``.dat``) into a Selig contour.

    Format: a title line, then one ``x y`` pair per line (spaces, tabs or a comma between;
    blank lines skipped). Selig: the points run from the trailing edge over the upper surface
    to the leading edge and back along the lower surface. Lednicer: the line after the title
    holds the two point counts, then the upper surface from leading to trailing edge, then the
    lower surface likewise. Any chord length and position is accepted (NeuralFoil normalises).

    Returns
    -------
    ndarray, shape (N, 2)
        The contour in Selig order.

    Raises
    ------
    DataError
        One line per problem, naming the file, the line and the column (never the content):
        missing or unreadable file; a line without exactly two numbers; a value not finite;
        Lednicer counts that do not match; fewer than 10 or more than 2000 points; a contour
        that does not start and end at the trailing edge, has its leading edge at an end, or
        runs clockwise (lower surface first).
    """
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such section coordinates file")
    try:
        lines = p.read_text(encoding="utf-8-sig").splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise DataError(f"{p}: cannot read section coordinates ({type(err).__name__})") from None
    if not lines:
        raise DataError(f"{p}: empty file (expected a title line, then x y pairs)")
    rows, problems = _parse_pairs(p, lines)
    if problems:
        raise DataError(problems[:25])
    if len(rows) < 2:
        raise DataError(f"{p}: {len(rows)} coordinate lines, expected at least {MIN_POINTS}")
    if rows[0][1] > 1.5 and rows[0][2] > 1.5:  # Lednicer: the counts line
        xy, problems = _lednicer_to_selig(p, rows)
        first, last = rows[1][0], rows[-1][0]
    else:
        xy = np.array([(x, y) for _, x, y in rows])
        first, last = rows[0][0], rows[-1][0]
    if xy is not None:
        problems += _check_contour(p, xy, first, last)
    if problems or xy is None:
        raise DataError(problems)
    return np.ascontiguousarray(xy, dtype=np.float64)
