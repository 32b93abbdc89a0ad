"""A polar tabulated over angle of attack and Reynolds number, C_L(alpha, Re), C_D(alpha, Re)
(issue 13): the form of the NeuralFoil polar and of a CSV table with an ``re`` column.

Interpolation is bilinear in alpha and ln(Re) (:func:`tabulated_re_scalar`). Bilinear is
exact at the nodes, continuous, and stays within the four corner values of each cell, so it
never overshoots near stall the way a cubic spline through a sharp C_L peak does; ln(Re)
because section coefficients change by similar amounts per factor of Re (C_D ~ Re^-1/2 in
laminar flow). Alpha is wrapped into [-pi, pi) as in the 1-D table; Re outside the table is
held at the nearest end (no extrapolation; the Reynolds range met is reported separately).

The kernel form (:meth:`PolarTableRe.kernel_arrays`) fits the 1-D polars' argument slots
``(params, t_alpha, t_cl, t_cd)``: ``params = [nu, 1/d_alpha, 1/d_lnRe, ln Re_0, ...,
ln Re_{m-1}]`` (an inverse spacing of 0 marks non-uniform nodes, found by bisection; uniform
ones by one multiplication), ``t_alpha`` the alpha nodes [rad] and ``t_cl``, ``t_cd`` the
coefficients flattened Reynolds-major (``cl[j * n_alpha + i]`` at Re_j, alpha_i).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.errors import DataError
from hfwr.physics.elementwise import apply

__all__ = [
    "AIR_DENSITY_ISA_KG_M3",
    "AIR_DYNAMIC_VISCOSITY_ISA_PA_S",
    "CODE_TABLE_RE",
    "KINEMATIC_VISCOSITY_ISA_M2_S",
    "TABLE_RE_COLUMNS",
    "TABLE_RE_MAX_BYTES",
    "PolarTableRe",
    "has_re_column",
    "load_polar_table_re",
    "reynolds_number_scalar",
    "tabulated_re",
    "tabulated_re_scalar",
]

FloatArray = NDArray[np.float64]

CODE_TABLE_RE = 5
"""Polar code of a (alpha, Re) table (after the 1-D codes 0-4 of
:mod:`hfwr.physics.aero.coefficients`)."""

AIR_DYNAMIC_VISCOSITY_ISA_PA_S = 1.7894e-5
"""Dynamic viscosity of air at 15 deg C, sea level [Pa s] (ISO 2533:1975 Standard Atmosphere)."""

AIR_DENSITY_ISA_KG_M3 = 1.225
"""Density of air at 15 deg C, sea level [kg/m^3] (ISO 2533:1975)."""

KINEMATIC_VISCOSITY_ISA_M2_S = AIR_DYNAMIC_VISCOSITY_ISA_PA_S / AIR_DENSITY_ISA_KG_M3
"""nu = mu / rho at 15 deg C, sea level, 1.4607e-5 m^2/s."""

TABLE_RE_COLUMNS: tuple[str, ...] = ("alpha_deg", "re", "cl", "cd")
"""Required (and only allowed) header columns of a CSV polar with a Reynolds column."""

TABLE_RE_MAX_BYTES = 32 << 20
"""Largest (alpha, Re) table file read [bytes] (a 0.25 deg x 60 Re grid is about 3 MB)."""

_MAX_ABS = 10.0  # as hfwr.physics.aero.coefficients.TABLE_MAX_ABS (tested equal)
_ALPHA_TOL_DEG = 1e-9
_MAX_PROBLEMS = 25
_TWO_PI = 2.0 * math.pi


@njit(cache=True)
def reynolds_number_scalar(w_x: float, w_z: float, chord: float, nu: float) -> float:
    """Chord Reynolds number Re = |W| c / nu [-] of an element from its in-section air speed
    (W_x, W_z) [m/s] (the speed Eq 16 uses), chord [m] and kinematic viscosity [m^2/s]."""
    return math.sqrt(w_x * w_x + w_z * w_z) * chord / nu


@njit(cache=True)
def _bracket(xp: FloatArray, off: int, n: int, x: float, inv_step: float) -> tuple[int, float]:
    """(j, t) with x = xp[off + j] + t (xp[off + j + 1] - xp[off + j]), 0 <= t < 1, on the n
    nodes xp[off:off + n]; held at the ends (t = 0). ``inv_step`` > 0 marks uniform nodes
    (1 / spacing): the cell is then found by one multiplication, else by bisection; t is
    computed from the nodes either way, so both give the same result."""
    x0 = xp[off]
    if not x > x0:  # also NaN: the first node (a NaN alpha is handled by the caller)
        return 0, 0.0
    if x >= xp[off + n - 1]:
        return n - 1, 0.0
    if inv_step > 0.0:
        j = min(int((x - x0) * inv_step), n - 2)
        while j > 0 and x < xp[off + j]:
            j -= 1
        while j < n - 2 and x >= xp[off + j + 1]:
            j += 1
    else:
        lo, hi = 0, n - 1  # xp[off + lo] <= x < xp[off + hi]
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if x >= xp[off + mid]:
                lo = mid
            else:
                hi = mid
        j = lo
    a = xp[off + j]
    return j, (x - a) / (xp[off + j + 1] - a)


@njit(cache=True)
def _row(values: FloatArray, base: int, i: int, ta: float) -> float:
    v = values[base + i]
    if ta == 0.0:
        return v
    return v + ta * (values[base + i + 1] - v)


@njit(cache=True)
def tabulated_re_scalar(
    alpha: float,
    re: float,
    re_table: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
) -> tuple[float, float]:
    """(C_L, C_D) [-] at alpha [rad] and Reynolds number ``re`` [-], bilinear in alpha and
    ln Re on the table: ``re_table`` = (1 / alpha spacing or 0, 1 / ln Re spacing or 0,
    ln Re nodes...) (0 marks non-uniform nodes; see :meth:`PolarTableRe.kernel_arrays`),
    ``t_alpha`` [rad], ``t_cl``, ``t_cd`` Reynolds-major. Exact at the nodes; Re <= 0 is
    taken as the lowest node."""
    if math.isnan(alpha) or math.isnan(re):
        return math.nan, math.nan
    # into [-pi, pi); the modulo only where alpha is outside (it is rare and slow)
    a = alpha if -math.pi <= alpha < math.pi else (alpha + math.pi) % _TWO_PI - math.pi
    n_a = t_alpha.size
    i, ta = _bracket(t_alpha, 0, n_a, a, re_table[0])
    x = math.log(re) if re > 0.0 else re_table[2]
    j, tr = _bracket(re_table, 2, re_table.size - 2, x, re_table[1])
    cl0 = _row(t_cl, j * n_a, i, ta)
    cd0 = _row(t_cd, j * n_a, i, ta)
    if tr == 0.0:
        return cl0, cd0
    cl1 = _row(t_cl, (j + 1) * n_a, i, ta)
    cd1 = _row(t_cd, (j + 1) * n_a, i, ta)
    return cl0 + tr * (cl1 - cl0), cd0 + tr * (cd1 - cd0)


@njit(cache=True)
def _tabulated_re_loop(alpha, re, re_table, t_alpha, t_cl, t_cd):
    out = np.empty((2, alpha.size))
    for k in range(alpha.size):
        out[0, k], out[1, k] = tabulated_re_scalar(alpha[k], re[k], re_table, t_alpha, t_cl, t_cd)
    return out[0], out[1]


def _inverse_step(nodes: FloatArray) -> float:
    """1 / spacing if the nodes are uniform (to 1e-9 of a spacing), else 0."""
    d = np.diff(nodes)
    step = (nodes[-1] - nodes[0]) / d.size
    return float(1.0 / step) if np.all(np.abs(d - step) <= 1e-9 * step) else 0.0


@dataclass(frozen=True, eq=False)
class PolarTableRe:
    """A polar tabulated over alpha x Re.

    Attributes
    ----------
    alpha : ndarray, shape (n_alpha,)
        Angle-of-attack nodes [rad], strictly increasing, covering -pi..pi.
    re : ndarray, shape (n_re,)
        Reynolds-number nodes [-], strictly increasing, > 0, at least 2.
    cl, cd : ndarray, shape (n_re, n_alpha)
        Coefficients [-] at (re[j], alpha[i]).
    source : str
        Where the table came from (file, or the NeuralFoil section and cache file).
    confidence : ndarray or None, shape (n_re, n_alpha)
        NeuralFoil's analysis confidence where it was evaluated (NaN elsewhere), or None.
    weight : ndarray or None, shape (n_re, n_alpha)
        The blend weight of the section polar against the post-stall model, or None.

    Arrays are stored as read-only float64 copies; shapes and ordering are checked here.
    """

    alpha: FloatArray
    re: FloatArray
    cl: FloatArray
    cd: FloatArray
    source: str = field(default="")
    confidence: FloatArray | None = field(default=None, repr=False)
    weight: FloatArray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("alpha", "re", "cl", "cd", "confidence", "weight"):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.array(value, dtype=np.float64, copy=True)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        where = self.source or "polar table"
        n_a, n_r = self.alpha.size, self.re.size
        problems = []
        if self.alpha.ndim != 1 or n_a < 2 or not np.all(np.diff(self.alpha) > 0):
            problems.append(f"{where}: alpha must be 1-D, strictly increasing, >= 2 entries")
        if self.re.ndim != 1 or n_r < 2 or not np.all(np.diff(self.re) > 0):
            problems.append(f"{where}: re must be 1-D, strictly increasing, >= 2 entries")
        elif not self.re[0] > 0:
            problems.append(f"{where}: re must be > 0")
        for name in ("cl", "cd", "confidence", "weight"):
            arr = getattr(self, name)
            if arr is not None and arr.shape != (n_r, n_a):
                problems.append(f"{where}: {name} has shape {arr.shape}, expected ({n_r}, {n_a})")
        if problems:
            raise DataError(problems)

    @property
    def log_re(self) -> FloatArray:
        """ln of the Reynolds nodes [-]."""
        return np.log(self.re)

    def kernel_arrays(self, nu: float) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """(params, t_alpha, t_cl, t_cd) for the kernel with kinematic viscosity ``nu``
        [m^2/s]: params = [nu, 1 / alpha spacing, 1 / ln Re spacing, ln Re_0, ...] (a
        spacing's inverse is 0 where the nodes are not uniform), coefficients flattened
        Reynolds-major. ``params[1:]`` is :func:`tabulated_re_scalar`'s ``re_table``."""
        log_re = self.log_re
        grid = [float(nu), _inverse_step(self.alpha), _inverse_step(log_re)]
        params = np.concatenate([grid, log_re])
        return (
            params,
            self.alpha,
            np.ascontiguousarray(self.cl.ravel()),
            np.ascontiguousarray(self.cd.ravel()),
        )


def tabulated_re(
    alpha: ArrayLike, re: ArrayLike, table: PolarTableRe
) -> tuple[FloatArray, FloatArray]:
    """(C_L, C_D) [-] at alpha [rad] and Reynolds number ``re`` [-] (broadcast), bilinear in
    alpha and ln Re on ``table`` (see :func:`tabulated_re_scalar`)."""
    params, t_alpha, t_cl, t_cd = table.kernel_arrays(1.0)
    cl, cd = apply(_tabulated_re_loop, (alpha, re), (params[1:], t_alpha, t_cl, t_cd))
    return cl, cd


def has_re_column(path: str | Path) -> bool:
    """Whether the CSV polar's header names an ``re`` column (False if unreadable: the
    1-D loader then reports the problem)."""
    try:
        with Path(path).open(encoding="utf-8-sig", newline="") as fh:
            header = next(csv.reader(fh), [])
    except (OSError, UnicodeDecodeError):
        return False
    return "re" in (h.strip() for h in header)


def _at(line: int, col: str) -> str:
    """``row N, column col (line L)``: rows count from the header (row 0), as the 1-D table's
    messages do; lines count from 1."""
    return f"row {line - 1}, column {col} (line {line})"


def _read_rows(p: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    if not p.is_file():
        raise DataError(f"{p}: no such polar table file")
    if p.stat().st_size > TABLE_RE_MAX_BYTES:
        raise DataError(f"{p}: larger than {TABLE_RE_MAX_BYTES >> 20} MiB, not read")
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as err:
        raise DataError(f"{p}: cannot read polar table ({type(err).__name__})") from None
    rows = [(no, r) for no, r in enumerate(csv.reader(text.splitlines()), start=1)]
    if not rows or all(not "".join(r).strip() for _, r in rows):
        raise DataError(f"{p}: empty file (expected header {','.join(TABLE_RE_COLUMNS)})")
    header = [h.strip() for h in rows[0][1]]
    problems = [
        f"{p}: header (line 1): missing column {c}" for c in TABLE_RE_COLUMNS if c not in header
    ]
    problems += [
        f"{p}: header (line 1): column {c} appears {header.count(c)} times"
        for c in TABLE_RE_COLUMNS
        if header.count(c) > 1
    ]
    problems += [
        f"{p}: header (line 1), position {i + 1}: unexpected column; allowed are "
        f"{', '.join(TABLE_RE_COLUMNS)}"
        for i, h in enumerate(header)
        if h not in TABLE_RE_COLUMNS
    ]
    if problems:
        raise DataError(problems)
    return header, [(no, r) for no, r in rows[1:] if "".join(r).strip()]


def _parse_cells(
    p: Path, header: list[str], rows: list[tuple[int, list[str]]], problems: list[str]
) -> list[tuple[int, dict[str, float]]]:
    """Every row's four numbers, checked one by one; rows with a bad cell are left out."""
    good = []
    for no, row in rows:
        if len(row) != len(header):
            n_cells = len(header)
            problems.append(f"{p}: row {no - 1} (line {no}): {len(row)} cells, expected {n_cells}")
            continue
        vals: dict[str, float] = {}
        for col in TABLE_RE_COLUMNS:
            try:
                v = float(row[header.index(col)].strip())
            except ValueError:
                problems.append(f"{p}: {_at(no, col)}: not a number")
                continue
            if not math.isfinite(v):
                problems.append(f"{p}: {_at(no, col)}: not finite")
            elif col in ("cl", "cd") and abs(v) > _MAX_ABS:
                problems.append(f"{p}: {_at(no, col)}: outside [-10, 10]")
            elif col == "cd" and v < 0.0:
                problems.append(f"{p}: {_at(no, 'cd')}: must be >= 0")
            elif col == "re" and not v > 0.0:
                problems.append(f"{p}: {_at(no, 're')}: must be > 0")
            else:
                vals[col] = v
        if len(vals) == len(TABLE_RE_COLUMNS):
            good.append((no, vals))
    return good


def _grid_problems(p: Path, good: list[tuple[int, dict[str, float]]]) -> list[str]:
    """Blocks of equal re in increasing order, each with the first block's alpha column,
    strictly increasing and covering -180..180 deg."""
    problems: list[str] = []
    blocks: list[list[tuple[int, dict[str, float]]]] = []
    for item in good:
        if blocks and item[1]["re"] == blocks[-1][0][1]["re"]:
            blocks[-1].append(item)
        elif blocks and item[1]["re"] < blocks[-1][0][1]["re"]:
            problems.append(
                f"{p}: {_at(item[0], 're')}: smaller than the block before; "
                "rows must be grouped by re in increasing order"
            )
        else:
            blocks.append([item])
    if problems:
        return problems
    if len(blocks) < 2:
        return [f"{p}: column re: {len(blocks)} distinct value(s), expected at least 2"]
    ref = [v["alpha_deg"] for _, v in blocks[0]]
    for block in blocks:
        alpha = [v["alpha_deg"] for _, v in block]
        for k in range(1, len(block)):
            if not alpha[k] > alpha[k - 1]:
                problems.append(
                    f"{p}: {_at(block[k][0], 'alpha_deg')}: not greater than "
                    "the row before; must be strictly increasing within each re"
                )
        if alpha[0] > -180.0 + _ALPHA_TOL_DEG or alpha[-1] < 180.0 - _ALPHA_TOL_DEG:
            problems.append(
                f"{p}: {_at(block[0][0], 'alpha_deg')}: the block of this re "
                "must cover -180..180 deg"
            )
        if len(alpha) != len(ref) or any(
            abs(a - b) > _ALPHA_TOL_DEG for a, b in zip(alpha, ref, strict=False)
        ):
            problems.append(
                f"{p}: {_at(block[0][0], 'alpha_deg')}: the block of this re "
                "must list the same angles as the first block"
            )
    return problems


def load_polar_table_re(path: str | Path) -> PolarTableRe:
    """Read a CSV polar over alpha and Reynolds number.

    Header: exactly ``alpha_deg``, ``re``, ``cl``, ``cd`` in any order (UTF-8, a BOM is
    accepted; blank lines skipped). Rows: grouped by ``re`` in increasing order; within each
    group ``alpha_deg`` strictly increasing and covering -180..180 deg, every group with the
    same angles (within 1e-9 deg); at least two groups. Each cell a finite number;
    ``re > 0``; ``|cl|, |cd| <= 10``; ``cd >= 0``.

    Raises
    ------
    DataError
        One line per problem naming the file, the row (header = row 0), the column and the
        line, never the cell's content; at most 25 are listed, then a count of the rest. A file
        over TABLE_RE_MAX_BYTES is not read.
    """
    p = Path(path)
    header, rows = _read_rows(p)
    problems: list[str] = []
    good = _parse_cells(p, header, rows, problems)
    if not rows:
        problems.append(f"{p}: no data rows after the header")
    if not problems:
        problems = _grid_problems(p, good)
    if problems:
        extra = len(problems) - _MAX_PROBLEMS
        if extra > 0:
            problems = [*problems[:_MAX_PROBLEMS], f"{p}: ... and {extra} more problems"]
        raise DataError(problems)
    re_nodes = sorted({v["re"] for _, v in good})
    n_a = len(good) // len(re_nodes)
    grid = np.array([[v["cl"], v["cd"]] for _, v in good]).reshape(len(re_nodes), n_a, 2)
    alpha = np.radians([v["alpha_deg"] for _, v in good[:n_a]])
    return PolarTableRe(
        alpha=alpha, re=np.array(re_nodes), cl=grid[..., 0], cd=grid[..., 1], source=str(p)
    )
