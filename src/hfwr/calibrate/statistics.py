"""The statistics every calibration fit reports: ordinary least squares (written once), standard
errors, t and normal quantiles, confidence intervals and R².

Least squares ``y = X c`` (``X`` the design matrix, n rows by p columns): ``c`` from
:func:`numpy.linalg.lstsq`, residuals ``y - X c``, ``dof = n - p``, ``s² = SSR / dof`` and the
covariance ``s² (XᵀX)⁻¹`` (:func:`covariance`, also used with the Jacobian of a nonlinear fit).
Intervals are two-sided at :data:`CONFIDENCE` (95 %), from the t distribution with ``dof``
degrees of freedom. :mod:`scipy.stats` is imported inside the quantile functions only, so that
importing the fitting code stays fast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "CONFIDENCE",
    "Estimate",
    "LeastSquares",
    "covariance",
    "normal_quantile",
    "normal_two_sided_p",
    "ols",
    "r_squared",
    "residual_summary",
    "significant",
    "t_interval",
    "t_quantile",
]

FloatArray = NDArray[np.float64]

#: two-sided confidence level of every interval the calibration reports [-].
CONFIDENCE = 0.95


def t_quantile(dof: int, confidence: float = CONFIDENCE) -> float:
    """The t quantile ``t_{(1 + confidence)/2, dof}`` of a two-sided interval [-]."""
    from scipy import stats

    return float(stats.t.ppf(0.5 + confidence / 2.0, dof))


def normal_quantile(confidence: float = CONFIDENCE) -> float:
    """The standard normal quantile ``z_{(1 + confidence)/2}`` of a two-sided interval [-]."""
    from scipy import stats

    return float(stats.norm.ppf(0.5 + confidence / 2.0))


def normal_two_sided_p(z: float) -> float:
    """Two-sided p-value ``2 P(Z > |z|)`` of a standard normal score ``z`` [-]."""
    from scipy import stats

    return float(2.0 * stats.norm.sf(abs(z)))


def t_interval(value: float, stderr: float, tq: float) -> tuple[float, float]:
    """``(value - tq stderr, value + tq stderr)``, in the unit of ``value``."""
    return (value - tq * stderr, value + tq * stderr)


def covariance(design: FloatArray, s2: float) -> FloatArray:
    """``s² (XᵀX)⁻¹`` for a design (or Jacobian) ``X`` and a residual variance ``s²``."""
    return np.asarray(s2 * np.linalg.inv(design.T @ design), dtype=float)


@dataclass(frozen=True)
class LeastSquares:
    """An ordinary least-squares fit ``y = X coef`` (:func:`ols`).

    ``coef`` in the units of y per unit of each design column; ``cov`` = ``s² (XᵀX)⁻¹``;
    ``resid`` = ``y - X coef`` (in the unit of y); ``dof`` = n - p.
    """

    coef: FloatArray
    cov: FloatArray
    resid: FloatArray
    dof: int

    @property
    def ssr(self) -> float:
        """Sum of squared residuals [unit of y squared]."""
        return float(self.resid @ self.resid)

    def stderr(self, j: int) -> float:
        """Standard error of ``coef[j]``, ``sqrt(cov[j, j])`` (0 if rounding made it negative)."""
        return math.sqrt(max(self.cov[j, j], 0.0))

    def rmse(self) -> float:
        """Root-mean-square residual ``sqrt(SSR / n)`` [unit of y]."""
        return math.sqrt(self.ssr / self.resid.size)


def ols(design: FloatArray, y: FloatArray) -> LeastSquares:
    """Least squares ``y = design @ coef`` with its covariance ``s² (XᵀX)⁻¹``, ``s² = SSR / dof``.

    ``design`` is n x p with full column rank and n > p; ``dof = n - p``.
    """
    coef = np.asarray(np.linalg.lstsq(design, y, rcond=None)[0], dtype=float)
    resid = np.asarray(y - design @ coef, dtype=float)
    dof = int(y.size - design.shape[1])
    s2 = float(resid @ resid) / dof
    return LeastSquares(coef=coef, cov=covariance(design, s2), resid=resid, dof=dof)


def r_squared(y: FloatArray, resid: FloatArray) -> float:
    """``R² = 1 - SSR / SST``, SST about the mean of ``y``; NaN when y is constant [-].

    Computed on ``y`` scaled by its largest magnitude (R² does not depend on the scale), so
    that values near the limits of floating point neither overflow nor underflow.
    """
    scale = float(np.max(np.abs(y))) if y.size else 0.0
    if not math.isfinite(scale) or scale == 0.0:
        return float("nan")
    ys, rs = y / scale, resid / scale
    sst = float(np.sum((ys - ys.mean()) ** 2))
    return 1.0 - float(rs @ rs) / sst if sst > 0 else float("nan")


def residual_summary(residuals: FloatArray, lines: NDArray[np.int_], unit: str) -> dict[str, Any]:
    """The residuals of a fit in a few numbers: how many, their RMS and the largest one.

    ``max_abs_line`` is the file line of the largest |residual| (``None`` without rows).
    """
    n = int(residuals.size)
    if n == 0:
        return {"n": 0, "rms": None, "max_abs": None, "max_abs_line": None, "unit": unit}
    k = int(np.argmax(np.abs(residuals)))
    return {
        "n": n,
        "rms": float(np.sqrt(np.mean(residuals**2))),
        "max_abs": float(abs(residuals[k])),
        "max_abs_line": int(lines[k]),
        "unit": unit,
    }


@dataclass(frozen=True)
class Estimate:
    """A fitted value with its standard error (1 s.e.) and 95 % confidence interval, in ``unit``."""

    value: float
    stderr: float
    ci95: tuple[float, float]
    unit: str

    def covers(self, x: float) -> bool:
        """Whether ``x`` lies in the 95 % interval."""
        return self.ci95[0] <= x <= self.ci95[1]

    def to_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "stderr": self.stderr,
            "ci95": list(self.ci95),
            "unit": self.unit,
        }


def significant(x: float, digits: int = 10) -> float:
    """``x`` rounded to ``digits`` significant figures (how fitted values are written to TOML)."""
    return float(f"{x:.{digits}g}")
