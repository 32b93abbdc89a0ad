"""Aerofoil coefficients C_L(alpha*), C_D(alpha*) of a flapping/rotating wing section.

Every model takes the local angle of attack ``alpha`` in radians as an array of any shape and
returns ``(cl, cd)``, two float64 arrays of the same shape (0-d for a scalar). No printing and no
file I/O: :func:`load_polar_table` (:mod:`hfwr.physics.aero.polar_table`, re-exported here)
reads a CSV polar.

Each formula is written once, as a scalar function compiled by numba (``*_scalar``), and
:func:`polar_scalar` picks one by its code. The array functions apply that scalar form
elementwise (:func:`hfwr.physics.elementwise.apply`), and the fused cycle kernel
(:mod:`hfwr.physics.aero.kernel`) calls it per blade element and time sample, so both paths evaluate
the same formula.

Models
------
``dickinson``
    Dickinson, Lehmann & Sane (1999), *Science* 284:1954-1960, fit to a robotic fruit-fly wing,
    with an odd/even flat-plate extension outside 0..90 deg (or the raw formula).
``sinusoidal``
    Flat-plate sinusoidal polar, C_L = cl_max sin 2a, C_D = cd0 + (cd90 - cd0) sin^2 a.
``linear``
    Thin-aerofoil lift slope with constant drag; for validation only.
``table``
    A tabulated polar over -180..180 deg, linearly interpolated; with an ``re`` column a grid
    over alpha and Reynolds number (:mod:`hfwr.physics.aero.reynolds_table`).
``neuralfoil``
    NeuralFoil at each element's Reynolds number, tabulated once per configuration and blended
    into a flat-plate post-stall model (:mod:`hfwr.physics.aero.neuralfoil_polar`).

:func:`make_polar` picks one from the :class:`hfwr.config.Aero` configuration.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from hfwr.errors import ConfigError
from hfwr.physics.aero.polar_table import (
    TABLE_COLUMNS,
    TABLE_MAX_ABS,
    TABLE_MAX_BYTES,
    PolarTable,
    load_polar_table,
)
from hfwr.physics.aero.reynolds_table import (
    CODE_TABLE_RE,
    KINEMATIC_VISCOSITY_ISA_M2_S,
    PolarTableRe,
    has_re_column,
    load_polar_table_re,
    tabulated_re,
)
from hfwr.physics.elementwise import apply
from hfwr.physics.trig import REDUCE_MAX, sincos_lanes, sincos_scalar

if TYPE_CHECKING:
    from hfwr.config import Aero

__all__ = [
    "TABLE_COLUMNS",
    "TABLE_MAX_ABS",
    "TABLE_MAX_BYTES",
    "Polar",
    "PolarTable",
    "dickinson",
    "linear",
    "load_polar_table",
    "make_polar",
    "polar_scalar",
    "sinusoidal",
    "tabulated",
]

FloatArray = NDArray[np.float64]
Coefficients = tuple[FloatArray, FloatArray]

# Dickinson, Lehmann & Sane (1999), Fig. 3 fits, alpha in degrees.
_DLS_CL0 = 0.225
_DLS_CL_AMP = 1.58
_DLS_CL_FREQ = 2.13
_DLS_CL_PHASE_DEG = 7.2
_DLS_CD0 = 1.92
_DLS_CD_AMP = 1.55
_DLS_CD_FREQ = 2.04
_DLS_CD_PHASE_DEG = 9.82

def _require_finite(**params: float) -> None:
    bad = [
        f"{name} = {value!r}: must be a finite number"
        for name, value in params.items()
        if not (isinstance(value, int | float | np.number) and math.isfinite(float(value)))
    ]
    if bad:
        raise ConfigError(bad)


# Polar codes: which scalar formula :func:`polar_scalar` evaluates.
CODE_DICKINSON_ODD = 0
CODE_DICKINSON_RAW = 1
CODE_SINUSOIDAL = 2
CODE_LINEAR = 3
CODE_TABLE = 4

_DEG_PER_RAD = 180.0 / math.pi  # as numpy.degrees
_RAD_PER_DEG = math.pi / 180.0  # as numpy.radians
_TWO_PI = 2.0 * math.pi
_NO_TABLE = np.zeros(2)  # placeholder table column for polars without a table
# read-only as every table's columns are (polar_table, reynolds_table): the kernels then see one
# array type for every polar and numba compiles one specialisation for all of them
_NO_TABLE.setflags(write=False)


@njit(cache=True, inline="always")
def _dickinson_arguments(alpha_deg: float) -> tuple[float, float]:
    """(x_l, x_d) [rad]: the arguments of the raw Dickinson fit's C_L sine and C_D cosine at
    alpha [deg]."""
    x_l = (_DLS_CL_FREQ * alpha_deg - _DLS_CL_PHASE_DEG) * _RAD_PER_DEG
    x_d = (_DLS_CD_FREQ * alpha_deg - _DLS_CD_PHASE_DEG) * _RAD_PER_DEG
    return x_l, x_d


@njit(cache=True, inline="always")
def _dickinson_from(sin_l: float, cos_d: float) -> tuple[float, float]:
    """(C_L, C_D) of the raw Dickinson fit from sin x_l and cos x_d."""
    return _DLS_CL0 + _DLS_CL_AMP * sin_l, _DLS_CD0 - _DLS_CD_AMP * cos_d


@njit(cache=True)
def _dickinson_fit_parts(alpha_deg: float) -> tuple[float, float, float, float]:
    """The raw Dickinson et al. (1999) fit at alpha [deg] with the other half of its sines and
    cosines: (C_L, C_D, cos x_l, sin x_d), x_l and x_d the arguments of C_L's sine and C_D's
    cosine (the slopes' factors, hfwr.physics.aero.tangents); one sincos per argument."""
    x_l, x_d = _dickinson_arguments(alpha_deg)
    sin_l, cos_l = sincos_scalar(x_l)
    sin_d, cos_d = sincos_scalar(x_d)
    cl, cd = _dickinson_from(sin_l, cos_d)
    return cl, cd, cos_l, sin_d


@njit(cache=True, inline="always")
def dickinson_fit_parts_lanes(alpha_deg: float) -> tuple[float, float, float, float, bool]:
    """:func:`_dickinson_fit_parts` in branch-free form for vectorised loops
    (:func:`hfwr.physics.trig.sincos_lanes`), and whether both arguments are in that
    function's range (where not, the values are wrong and the caller takes the scalar path)."""
    x_l, x_d = _dickinson_arguments(alpha_deg)
    sin_l, cos_l = sincos_lanes(x_l)
    sin_d, cos_d = sincos_lanes(x_d)
    cl, cd = _dickinson_from(sin_l, cos_d)
    return cl, cd, cos_l, sin_d, (abs(x_l) < REDUCE_MAX) & (abs(x_d) < REDUCE_MAX)


@njit(cache=True)
def _dickinson_fit_deg(alpha_deg: float) -> tuple[float, float]:
    """The raw Dickinson et al. (1999) formulas with alpha in degrees."""
    cl, cd, _, _ = _dickinson_fit_parts(alpha_deg)
    return cl, cd


@njit(cache=True, inline="always")
def odd_fold(x: float) -> tuple[float, float]:
    """The "odd" extension's fold of alpha = 180 deg - x, x [deg] in [0, 360): (the factor
    +-1 of C_L and of dC_D/dalpha, the angle in [0, 90] deg at which the fit is taken)."""
    wrapped = 180.0 - x  # in (-180, 180]
    sign = 1.0 if wrapped >= 0.0 else -1.0
    mag = abs(wrapped)
    beyond = mag > 90.0
    return sign * (-1.0 if beyond else 1.0), (180.0 - mag if beyond else mag)


@njit(cache=True, inline="always")
def odd_extension(alpha: float, odd: bool) -> tuple[float, float]:
    """(the angle [deg] at which the raw fit is taken, the factor +-1 of C_L and of
    dC_D/dalpha) at alpha [rad]: alpha itself and 1 for the raw fit, the fold
    (:func:`odd_fold`) under ``odd``."""
    a_deg = alpha * _DEG_PER_RAD
    if not odd:
        return a_deg, 1.0
    x = 180.0 - a_deg
    # x % 360 is x itself on [0, 360): skip the slow fmod there
    factor, folded = odd_fold(x if 0.0 <= x < 360.0 else x % 360.0)
    return folded, factor


@njit(cache=True, inline="always")
def odd_extension_lanes(alpha: float, odd: bool) -> tuple[float, float, bool]:
    """:func:`odd_extension` in branch-free form for vectorised loops, and whether alpha is
    within (-180, 180] deg, where the fold needs no wrap (elsewhere, NaN included, the caller
    takes the scalar path)."""
    a_deg = alpha * _DEG_PER_RAD
    x = 180.0 - a_deg
    factor, folded = odd_fold(x)
    if odd:
        return folded, factor, (0.0 <= x) & (x < 360.0)
    return a_deg, 1.0, True


@njit(cache=True)
def dickinson_scalar(alpha: float, odd: bool) -> tuple[float, float]:
    """(C_L, C_D) [-] of the Dickinson fit at alpha [rad]; ``odd`` selects the extension
    (see :func:`dickinson`)."""
    angle, factor = odd_extension(alpha, odd)
    cl_fit, cd_fit = _dickinson_fit_deg(angle)
    return factor * cl_fit, cd_fit  # NaN alpha stays NaN; 1.0 * x is x (the raw fit)


@njit(cache=True, inline="always")
def dickinson_lanes(alpha: float, odd: bool) -> tuple[float, float, bool]:
    """:func:`dickinson_scalar` in branch-free form for vectorised loops: (C_L, C_D, in
    range), the values those of :func:`dickinson_scalar` bit for bit where ``in range``
    (alpha within (-180, 180] deg and the fit's arguments within
    :func:`hfwr.physics.trig.sincos_lanes`' range; elsewhere, NaN included, the caller
    takes the scalar path)."""
    angle, factor, ok_fold = odd_extension_lanes(alpha, odd)
    cl_fit, cd_fit, _, _, ok = dickinson_fit_parts_lanes(angle)
    return factor * cl_fit, cd_fit, ok & ok_fold


@njit(cache=True)
def sinusoidal_scalar(alpha: float, cl_max: float, cd0: float, cd90: float) -> tuple[float, float]:
    """(C_L, C_D) [-] of the flat-plate sinusoidal polar at alpha [rad] (see
    :func:`sinusoidal`)."""
    s = math.sin(alpha)
    return cl_max * math.sin(2.0 * alpha), cd0 + (cd90 - cd0) * (s * s)


@njit(cache=True)
def linear_scalar(alpha: float, lift_slope: float, cd0: float) -> tuple[float, float]:
    """(C_L, C_D) [-] of the linear polar at alpha [rad], wrapped into (-pi, pi] (see
    :func:`linear`)."""
    a = math.pi - (math.pi - alpha) % _TWO_PI
    return lift_slope * a, (math.nan if math.isnan(a) else cd0)


@njit(cache=True)
def _interp(x: float, xp: FloatArray, fp: FloatArray) -> float:
    """numpy.interp at one point: linear between the bracketing entries, end values beyond."""
    n = xp.size
    if x < xp[0]:
        return float(fp[0])
    if x > xp[n - 1]:
        return float(fp[n - 1])
    j = int(np.searchsorted(xp, x, side="right")) - 1
    if j >= n - 1 or xp[j] == x:
        return float(fp[min(j, n - 1)])
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    y = slope * (x - xp[j]) + fp[j]
    if math.isnan(y):
        y = slope * (x - xp[j + 1]) + fp[j + 1]
        if math.isnan(y) and fp[j] == fp[j + 1]:
            y = fp[j]
    return float(y)


@njit(cache=True)
def tabulated_scalar(
    alpha: float, t_alpha: FloatArray, t_cl: FloatArray, t_cd: FloatArray
) -> tuple[float, float]:
    """(C_L, C_D) [-] interpolated in a table at alpha [rad], wrapped into [-pi, pi) (see
    :func:`tabulated`)."""
    a = (alpha + math.pi) % _TWO_PI - math.pi
    return _interp(a, t_alpha, t_cl), _interp(a, t_alpha, t_cd)


@njit(cache=True)
def polar_scalar(
    code: int,
    params: FloatArray,
    t_alpha: FloatArray,
    t_cl: FloatArray,
    t_cd: FloatArray,
    alpha: float,
) -> tuple[float, float]:
    """(C_L, C_D) [-] at alpha [rad] of the polar with this code and parameters.

    ``params``: sinusoidal (cl_max, cd0, cd90), linear (lift_slope, cd0), else unused;
    ``t_alpha`` [rad], ``t_cl``, ``t_cd``: the table (CODE_TABLE only).
    """
    if code == CODE_DICKINSON_ODD:
        return dickinson_scalar(alpha, True)
    if code == CODE_DICKINSON_RAW:
        return dickinson_scalar(alpha, False)
    if code == CODE_SINUSOIDAL:
        return sinusoidal_scalar(alpha, params[0], params[1], params[2])
    if code == CODE_LINEAR:
        return linear_scalar(alpha, params[0], params[1])
    return tabulated_scalar(alpha, t_alpha, t_cl, t_cd)


@njit(cache=True)
def _polar_loop(alpha, code, params, t_alpha, t_cl, t_cd):
    out = np.empty((2, alpha.size))
    for i in range(alpha.size):
        out[0, i], out[1, i] = polar_scalar(code, params, t_alpha, t_cl, t_cd, alpha[i])
    return out[0], out[1]


def _apply(
    alpha: ArrayLike,
    code: int,
    params: tuple[float, ...] = (0.0,),
    table: PolarTable | None = None,
) -> Coefficients:
    """Evaluate the scalar polar ``code`` elementwise over ``alpha`` [rad]."""
    cols = (_NO_TABLE,) * 3 if table is None else (table.alpha, table.cl, table.cd)
    cl, cd = apply(_polar_loop, (alpha,), (code, np.asarray(params, dtype=np.float64), *cols))
    return cl, cd


def dickinson(alpha: ArrayLike, extension: Literal["odd", "raw"] = "odd") -> Coefficients:
    """Dickinson, Lehmann & Sane (1999) lift and drag coefficients.

    With ``a`` the angle of attack in degrees::

        C_L = 0.225 + 1.58 sin(2.13 a - 7.2 deg)
        C_D = 1.92 - 1.55 cos(2.04 a - 9.82 deg)

    fitted to a dynamically scaled robotic *Drosophila* wing at Re ~ 10^2 for ``a`` in
    0..90 deg.

    Parameters
    ----------
    alpha : array_like
        Angle of attack [rad], any shape.
    extension : {"odd", "raw"}, default "odd"
        How to continue the fit outside its 0..90 deg range.

        ``"raw"``: evaluate the formulas as they are for any alpha.

        ``"odd"``: flat-plate symmetry. Alpha is wrapped into (-180, 180] deg; with
        ``s = sign(alpha)`` (``sign(0) = +1``) and ``a = |alpha|``, a wing beyond 90 deg moves
        trailing edge first, so ``a' = 180 - a`` is used and C_L changes sign
        (``C_L(180 - a) = -C_L(a)``). Then ``C_L = s * (+-1) * CL_fit(a')`` and
        ``C_D = CD_fit(a')``: C_L is odd, C_D even, both 360-deg periodic. The fit does not
        vanish at its ends (``CL_fit(0) ~ 0.027``, ``CL_fit(90) ~ 0.101``), so C_L jumps by
        ``2 * 0.027`` at 0 and 180 deg and by ``2 * 0.101`` at +-90 deg. C_D depends on
        ``a'`` only, which is continuous, so C_D has no jumps (only slope kinks).

    Returns
    -------
    cl, cd : ndarray of float64
        Lift and drag coefficients [-], shaped like ``alpha``.

    Raises
    ------
    ConfigError
        If ``extension`` is not ``"odd"`` or ``"raw"``.

    References
    ----------
    Dickinson, M. H., Lehmann, F.-O. & Sane, S. P. (1999). Wing rotation and the aerodynamic
    basis of insect flight. *Science* 284(5422), 1954-1960.
    """
    return _apply(alpha, _dickinson_code(extension))


def _dickinson_code(extension: str) -> int:
    if extension == "raw":
        return CODE_DICKINSON_RAW
    if extension != "odd":
        raise ConfigError(f"extension = {extension!r}: must be 'odd' or 'raw'")
    return CODE_DICKINSON_ODD


def sinusoidal(alpha: ArrayLike, cl_max: float, cd0: float, cd90: float) -> Coefficients:
    """Flat-plate sinusoidal polar.

    ``C_L = cl_max sin 2 alpha``, ``C_D = cd0 + (cd90 - cd0) sin^2 alpha``: the shape of the
    Dickinson et al. (1999) fit with its offsets removed, so C_L is odd and vanishes at 0 and
    90 deg, C_D is even; both are pi-periodic and valid for any alpha.

    Parameters
    ----------
    alpha : array_like
        Angle of attack [rad], any shape.
    cl_max : float
        Peak lift coefficient, reached at 45 deg [-] (config ``aero.cl_max``).
    cd0 : float
        Drag coefficient at alpha = 0 [-] (config ``aero.cd0``).
    cd90 : float
        Drag coefficient at alpha = 90 deg [-] (config ``aero.cd90``).

    Returns
    -------
    cl, cd : ndarray of float64
        Lift and drag coefficients [-], shaped like ``alpha``.

    Raises
    ------
    ConfigError
        If a parameter is not a finite number.

    References
    ----------
    Dickinson, M. H., Lehmann, F.-O. & Sane, S. P. (1999). *Science* 284, 1954-1960;
    Wang, Z. J., Birch, J. M. & Dickinson, M. H. (2004). *J. Exp. Biol.* 207, 449-460.
    """
    _require_finite(cl_max=cl_max, cd0=cd0, cd90=cd90)
    return _apply(alpha, CODE_SINUSOIDAL, (cl_max, cd0, cd90))


def linear(alpha: ArrayLike, lift_slope: float, cd0: float) -> Coefficients:
    """Linear lift with constant drag, for validation only.

    ``C_L = lift_slope * alpha`` with alpha wrapped into (-pi, pi], ``C_D = cd0`` (broadcast
    to alpha's shape; NaN where alpha is NaN). Thin-aerofoil
    theory gives ``lift_slope = 2 pi`` per radian for small alpha (attached flow); there is no
    stall, so it is unphysical beyond about 10 deg.

    Parameters
    ----------
    alpha : array_like
        Angle of attack [rad], any shape.
    lift_slope : float
        dC_L/dalpha [1/rad] (config ``aero.lift_slope_per_rad``).
    cd0 : float
        Constant drag coefficient [-] (config ``aero.cd0_linear``).

    Returns
    -------
    cl, cd : ndarray of float64
        Lift and drag coefficients [-], shaped like ``alpha``.

    Raises
    ------
    ConfigError
        If a parameter is not a finite number.

    References
    ----------
    Anderson, J. D. (2017). *Fundamentals of Aerodynamics*, 6th ed., Sec. 4.7 (thin aerofoil).
    """
    _require_finite(lift_slope=lift_slope, cd0=cd0)
    return _apply(alpha, CODE_LINEAR, (lift_slope, cd0))


def tabulated(alpha: ArrayLike, table: PolarTable) -> Coefficients:
    """Linearly interpolated tabulated polar.

    Alpha is wrapped into [-pi, pi) and interpolated as :func:`numpy.interp` does; beyond the
    table's ends (only possible within the 1e-9 deg coverage tolerance) the end values hold.

    Parameters
    ----------
    alpha : array_like
        Angle of attack [rad], any shape.
    table : PolarTable
        The tabulated polar, e.g. from :func:`load_polar_table`.

    Returns
    -------
    cl, cd : ndarray of float64
        Lift and drag coefficients [-], shaped like ``alpha``.
    """
    return _apply(alpha, CODE_TABLE, table=table)


@dataclass(frozen=True)
class Polar:
    """A chosen coefficient model: call it with alpha [rad] to get ``(cl, cd)``.

    Attributes
    ----------
    name : str
        The model's name, as in ``aero.polar``.
    function : callable
        ``alpha [rad] -> (cl, cd)`` (``(alpha, re)`` if Reynolds-aware), parameters bound.
    code, params : int, tuple of float
        The scalar formula :func:`polar_scalar` evaluates (``CODE_*``) and its parameters.
    table, table_re : PolarTable or None, PolarTableRe or None
        The table, for ``CODE_TABLE``; the (alpha, Re) table, for ``CODE_TABLE_RE``.
    kinematic_viscosity_m2_s : float
        nu [m^2/s] of the element Reynolds number |W| c / nu (Reynolds-aware polars).
    """

    name: str
    function: Callable[..., Coefficients] = field(repr=False, compare=False)
    code: int = CODE_DICKINSON_ODD
    params: tuple[float, ...] = (0.0,)
    table: PolarTable | None = field(default=None, repr=False, compare=False)
    table_re: PolarTableRe | None = field(default=None, repr=False, compare=False)
    kinematic_viscosity_m2_s: float = KINEMATIC_VISCOSITY_ISA_M2_S

    @property
    def reynolds_aware(self) -> bool:
        """Whether C_L, C_D depend on the Reynolds number (an (alpha, Re) table)."""
        return self.table_re is not None

    def __call__(self, alpha: ArrayLike, re: ArrayLike | None = None) -> Coefficients:
        """Lift and drag coefficients [-] at angle of attack ``alpha`` [rad] and, for a
        Reynolds-aware polar (required there, ignored otherwise), Reynolds number ``re``."""
        if self.table_re is None:
            return self.function(alpha)
        if re is None:
            raise ConfigError(f"aero.polar = {self.name!r} depends on Re: give re")
        return self.function(alpha, re)

    def kernel_args(self) -> tuple[int, FloatArray, FloatArray, FloatArray, FloatArray]:
        """(code, params, table alpha [rad], table cl, table cd) for :func:`polar_scalar`
        (an (alpha, Re) table: :meth:`PolarTableRe.kernel_arrays` with this polar's nu)."""
        if self.table_re is not None:
            return (self.code, *self.table_re.kernel_arrays(self.kinematic_viscosity_m2_s))
        t = self.table
        cols = (_NO_TABLE,) * 3 if t is None else (t.alpha, t.cl, t.cd)
        return (self.code, np.asarray(self.params, dtype=np.float64), *cols)


def _polar_re(name: str, table: PolarTableRe, nu: float | None) -> Polar:
    nu = KINEMATIC_VISCOSITY_ISA_M2_S if nu is None else float(nu)
    if not (math.isfinite(nu) and nu > 0.0):
        raise ConfigError(f"kinematic viscosity = {nu!r}: must be a finite number > 0 m^2/s")
    fn = partial(tabulated_re, table=table)
    return Polar(name, fn, CODE_TABLE_RE, table_re=table, kinematic_viscosity_m2_s=nu)


def make_polar(
    aero: Aero,
    resolve: Callable[[str], Path] | None = None,
    *,
    kinematic_viscosity_m2_s: float | None = None,
) -> Polar:
    """Build the coefficient model named by ``aero.polar`` with its configured parameters.

    Parameters
    ----------
    aero : hfwr.config.Aero
        ``polar`` selects the model; ``dickinson_extension`` (dickinson), ``cl_max``, ``cd0``,
        ``cd90`` (sinusoidal), ``lift_slope_per_rad``, ``cd0_linear`` (linear),
        ``table_file`` (table) and ``section``, ``neuralfoil_*``, ``post_stall_cn90``
        (neuralfoil) give its parameters.
    resolve : callable, optional
        Maps ``aero.table_file`` (and ``aero.section_file``) to a path; pass
        ``Config.resolve_path`` so that relative paths are read against the configuration
        file's folder. Default :class:`pathlib.Path` (relative to the working directory).
    kinematic_viscosity_m2_s : float, optional
        nu [m^2/s] of a Reynolds-aware polar (``neuralfoil``, a table with ``re``):
        ``Config.environment.kinematic_viscosity_m2_s``. Default: 15 deg C at sea level.

    Returns
    -------
    Polar
        The model; a table is read once, here.

    Raises
    ------
    ConfigError
        Unknown model name, or ``polar = "table"`` without ``table_file``.
    DataError
        The table file is missing or malformed (see :func:`load_polar_table`).
    """
    name = aero.polar
    if name == "dickinson":
        code = _dickinson_code(aero.dickinson_extension)
        return Polar(name, partial(dickinson, extension=aero.dickinson_extension), code)
    if name == "sinusoidal":
        _require_finite(cl_max=aero.cl_max, cd0=aero.cd0, cd90=aero.cd90)
        fn = partial(sinusoidal, cl_max=aero.cl_max, cd0=aero.cd0, cd90=aero.cd90)
        return Polar(name, fn, CODE_SINUSOIDAL, (aero.cl_max, aero.cd0, aero.cd90))
    if name == "linear":
        _require_finite(lift_slope_per_rad=aero.lift_slope_per_rad, cd0_linear=aero.cd0_linear)
        fn = partial(linear, lift_slope=aero.lift_slope_per_rad, cd0=aero.cd0_linear)
        return Polar(name, fn, CODE_LINEAR, (aero.lift_slope_per_rad, aero.cd0_linear))
    if name == "table":
        if not aero.table_file:
            raise ConfigError("aero.polar = 'table' needs aero.table_file (a CSV polar)")
        path = (resolve or Path)(aero.table_file)
        if has_re_column(path):
            return _polar_re(name, load_polar_table_re(path), kinematic_viscosity_m2_s)
        table = load_polar_table(path)
        return Polar(name, partial(tabulated, table=table), CODE_TABLE, table=table)
    if name == "neuralfoil":
        from hfwr.physics.aero.neuralfoil_polar import (  # only this polar imports it
            neuralfoil_table,
            request_from_aero,
        )

        table_re = neuralfoil_table(request_from_aero(aero, resolve))
        return _polar_re(name, table_re, kinematic_viscosity_m2_s)
    raise ConfigError(
        f"aero.polar = {name!r}: must be one of 'dickinson', 'sinusoidal', 'linear', 'table', "
        "'neuralfoil'"
    )
