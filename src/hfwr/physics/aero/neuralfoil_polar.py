"""The Reynolds-aware section polar ``aero.polar = "neuralfoil"`` (issue 13).

NeuralFoil (Sharpe & Hansman 2025; a neural network trained on XFoil, pure numpy, its weights
ship with the package) is evaluated **once per configuration** on an (alpha, Re) grid, blended
into a flat-plate post-stall model outside the alpha range where it is confident, and stored as
a :class:`~hfwr.physics.aero.reynolds_table.PolarTableRe` that the compiled kernel
interpolates. The raw NeuralFoil output is cached on disk, so a second run with the same
section, grid, NeuralFoil version, model size and n_crit does not import NeuralFoil (whose
import takes seconds: it imports AeroSandbox).

Grid (chosen by the interpolation-error study in docs/model.md, "Reynolds-aware polar"):
alpha every 0.25 deg over -180..180 deg, NeuralFoil evaluated on |alpha| <= 30 deg; Re
log-uniform, 24 nodes per decade, from
``aero.neuralfoil_re_min`` to ``aero.neuralfoil_re_max``.

Blend: NeuralFoil's ``analysis_confidence`` falls to zero beyond about +-24 deg at every Re
(the edge of its training data). The trusted window [alpha_lo, alpha_hi] is the contiguous
range around 0 deg where the confidence, maximised over the table's Re nodes, is at least
``aero.neuralfoil_confidence_min``; one window for all Re, so the blend adds no Re dependence
of its own. Inside the window the NeuralFoil values are kept; over its outer
``aero.neuralfoil_blend_deg`` they fade into :func:`hfwr.physics.aero.post_stall.flat_plate`
with a raised-cosine weight; outside, the post-stall model alone.

Cache: ``$HFWR_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/hfwr/polars``, else
``~/.cache/hfwr/polars``; one ``<sha256>.npz`` per key, written atomically (a temporary file in
the same folder, then :func:`os.replace`). An unwritable folder only costs the cache.

References
----------
Sharpe, P. D. & Hansman, R. J. (2025). NeuralFoil: an airfoil aerodynamics analysis tool using
physics-informed machine learning. arXiv:2503.16323.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hfwr.errors import ConfigError, DataError
from hfwr.physics.aero.post_stall import CN90_FLAT_PLATE, blend_weight, flat_plate
from hfwr.physics.aero.reynolds_table import PolarTableRe
from hfwr.physics.aero.sections import named_section, read_section_file

if TYPE_CHECKING:
    from hfwr.config import Aero

__all__ = [
    "ALPHA_NEURALFOIL_MAX_DEG",
    "ALPHA_STEP_DEG",
    "CACHE_FORMAT",
    "RE_PER_DECADE",
    "NeuralFoilRequest",
    "blend_table",
    "cache_dir",
    "neuralfoil_raw",
    "neuralfoil_table",
    "request_from_aero",
    "reynolds_grid",
    "trusted_window",
]

FloatArray = NDArray[np.float64]

ALPHA_STEP_DEG = 0.25
"""Spacing of the alpha nodes [deg]."""

ALPHA_NEURALFOIL_MAX_DEG = 30.0
"""NeuralFoil is evaluated on |alpha| <= this [deg] (its confidence is ~0 beyond 26 deg)."""

RE_PER_DECADE = 24
"""Reynolds nodes per decade (log-uniform)."""

CACHE_FORMAT = 1
"""Version of the cache file layout (part of the key)."""

_RAW_FIELDS = ("cl", "cd", "cm", "confidence")


@dataclass(frozen=True)
class NeuralFoilRequest:
    """What one NeuralFoil table depends on.

    ``coordinates`` the section contour (Selig order, (N, 2)); ``label`` its name for messages;
    ``re_min``, ``re_max`` the Reynolds range of the table [-]; ``model_size`` and ``n_crit``
    NeuralFoil's own settings; ``confidence_min`` [-], ``blend_deg`` [deg] and ``cn90`` [-]
    the blend into the post-stall model (not part of the cache key: applied after loading).
    """

    coordinates: FloatArray
    label: str
    re_min: float = 1e3
    re_max: float = 3e5
    model_size: str = "xlarge"
    n_crit: float = 9.0
    confidence_min: float = 0.5
    blend_deg: float = 6.0
    cn90: float = CN90_FLAT_PLATE


def request_from_aero(
    aero: Aero, resolve: Callable[[str], Path] | None = None
) -> NeuralFoilRequest:
    """The request named by the ``[aero]`` fields (``section``, ``section_file`` read against
    the configuration's folder through ``resolve``, and the ``neuralfoil_*`` fields)."""
    if aero.section == "file":
        if not aero.section_file:
            raise ConfigError("aero.section = 'file' needs aero.section_file (a .dat file)")
        path = (resolve or Path)(aero.section_file)
        coords, label = read_section_file(path), str(path)
    else:
        coords, label = named_section(aero.section), aero.section
    return NeuralFoilRequest(
        coordinates=coords,
        label=label,
        re_min=aero.neuralfoil_re_min,
        re_max=aero.neuralfoil_re_max,
        model_size=aero.neuralfoil_model_size,
        n_crit=aero.neuralfoil_n_crit,
        confidence_min=aero.neuralfoil_confidence_min,
        blend_deg=aero.neuralfoil_blend_deg,
        cn90=aero.post_stall_cn90,
    )


def reynolds_grid(re_min: float, re_max: float, per_decade: int = RE_PER_DECADE) -> FloatArray:
    """Log-uniform Reynolds nodes from re_min to re_max inclusive, at least ``per_decade``
    per decade and at least 2 [-]."""
    if not (0.0 < re_min < re_max and math.isfinite(re_max)):
        raise ConfigError(f"Reynolds range {re_min:g}..{re_max:g}: need 0 < re_min < re_max")
    n = max(2, math.ceil(per_decade * math.log10(re_max / re_min) - 1e-9) + 1)
    return np.exp(np.linspace(math.log(re_min), math.log(re_max), n))


def alpha_grid() -> tuple[FloatArray, FloatArray]:
    """(all alpha nodes, the NeuralFoil ones) [deg]: -180..180 every ALPHA_STEP_DEG (uniform,
    so the kernel finds a cell by one multiplication); NeuralFoil's on |alpha| <=
    ALPHA_NEURALFOIL_MAX_DEG."""
    alpha = np.linspace(-180.0, 180.0, round(360.0 / ALPHA_STEP_DEG) + 1)
    return alpha, alpha[np.abs(alpha) <= ALPHA_NEURALFOIL_MAX_DEG + 1e-9]


def neuralfoil_version() -> str:
    """The installed NeuralFoil's version, read without importing it."""
    try:
        return metadata.version("NeuralFoil")
    except metadata.PackageNotFoundError:
        raise ConfigError(
            "aero.polar = 'neuralfoil' needs the neuralfoil package (pip install neuralfoil)"
        ) from None


def cache_dir() -> Path:
    """Folder of the cached NeuralFoil tables (see the module docstring)."""
    if os.environ.get("HFWR_CACHE_DIR"):
        return Path(os.environ["HFWR_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "hfwr" / "polars"


def _key(req: NeuralFoilRequest, alpha_deg: FloatArray, re: FloatArray, version: str) -> str:
    h = hashlib.sha256()
    meta = {
        "format": CACHE_FORMAT,
        "neuralfoil": version,
        "model_size": req.model_size,
        "n_crit": float(req.n_crit),
    }
    h.update(json.dumps(meta, sort_keys=True).encode())
    for arr in (req.coordinates, alpha_deg, re):
        a = np.ascontiguousarray(arr, dtype=np.float64)
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _evaluate(
    req: NeuralFoilRequest, alpha_deg: FloatArray, re: FloatArray
) -> dict[str, FloatArray]:
    """NeuralFoil on the grid (re x alpha): the one place that imports it."""
    import aerosandbox as asb  # only when a table is computed
    import neuralfoil as nf

    aa, rr = np.meshgrid(alpha_deg, re)
    try:
        out = nf.get_aero_from_airfoil(
            asb.Airfoil(name=req.label, coordinates=req.coordinates),
            alpha=aa.ravel(),
            Re=rr.ravel(),
            n_crit=float(req.n_crit),
            model_size=req.model_size,
        )
    except (ValueError, np.linalg.LinAlgError) as err:
        raise DataError(f"{req.label}: NeuralFoil cannot analyse this section ({err})") from None
    keys = {"cl": "CL", "cd": "CD", "cm": "CM", "confidence": "analysis_confidence"}
    raw = {k: np.asarray(out[v], dtype=np.float64).reshape(aa.shape) for k, v in keys.items()}
    bad = [k for k, v in raw.items() if not np.all(np.isfinite(v))]
    if bad:
        raise DataError(f"{req.label}: NeuralFoil returned non-finite {', '.join(bad)}")
    return raw


def _load(path: Path, key: str) -> dict[str, FloatArray] | None:
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["key"]) != key:
                return None
            return {k: np.array(z[k], dtype=np.float64) for k in _RAW_FIELDS}
    except (OSError, KeyError, ValueError, zipfile.BadZipFile, EOFError):
        return None


def _store(path: Path, key: str, raw: dict[str, FloatArray], meta: dict[str, object]) -> bool:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".npz", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as fh:
                np.savez(
                    fh,
                    key=np.array(key),
                    meta=np.array(json.dumps(meta)),
                    cl=raw["cl"],
                    cd=raw["cd"],
                    cm=raw["cm"],
                    confidence=raw["confidence"],
                )
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    except OSError:
        return False
    return True


def neuralfoil_raw(
    req: NeuralFoilRequest,
    alpha_deg: FloatArray,
    re: FloatArray,
    *,
    cache: Path | None = None,
) -> tuple[dict[str, FloatArray], Path, bool]:
    """NeuralFoil's cl, cd, cm, confidence on (re x alpha_deg), from the cache or computed and
    cached. Returns (arrays, cache file, computed now)."""
    version = neuralfoil_version()
    key = _key(req, alpha_deg, re, version)
    path = (cache or cache_dir()) / f"{key}.npz"
    raw = _load(path, key) if path.is_file() else None
    if raw is not None and all(v.shape == (re.size, alpha_deg.size) for v in raw.values()):
        return raw, path, False
    raw = _evaluate(req, alpha_deg, re)
    meta = {
        "section": req.label,
        "neuralfoil": version,
        "model_size": req.model_size,
        "n_crit": float(req.n_crit),
        "format": CACHE_FORMAT,
    }
    _store(path, key, raw, meta)
    return raw, path, True


def trusted_window(
    alpha_deg: FloatArray, confidence: FloatArray, confidence_min: float
) -> tuple[float, float]:
    """(alpha_lo, alpha_hi) [deg]: the contiguous range around 0 deg where the confidence,
    maximised over the Reynolds nodes (axis 0), is at least ``confidence_min``."""
    best = np.max(confidence, axis=0)
    i0 = int(np.argmin(np.abs(alpha_deg)))
    if best[i0] < confidence_min:
        raise ConfigError(
            f"aero.neuralfoil_confidence_min = {confidence_min:g}: NeuralFoil's confidence for "
            f"this section is {best[i0]:.3f} at alpha = 0; lower the threshold or choose "
            "another section"
        )
    lo = i0
    while lo > 0 and best[lo - 1] >= confidence_min:
        lo -= 1
    hi = i0
    while hi < alpha_deg.size - 1 and best[hi + 1] >= confidence_min:
        hi += 1
    return float(alpha_deg[lo]), float(alpha_deg[hi])


def blend_table(
    req: NeuralFoilRequest,
    raw: dict[str, FloatArray],
    alpha_nf_deg: FloatArray,
    re: FloatArray,
    source: str = "",
) -> PolarTableRe:
    """The full -180..180 deg table: NeuralFoil inside the trusted window, the flat-plate
    post-stall model outside, a raised-cosine blend of ``req.blend_deg`` inside each edge."""
    lo, hi = trusted_window(alpha_nf_deg, raw["confidence"], req.confidence_min)
    if hi - lo < 2.0 * req.blend_deg:
        raise ConfigError(
            f"aero.neuralfoil_blend_deg = {req.blend_deg:g}: the trusted window "
            f"{lo:g}..{hi:g} deg is narrower than two blend widths"
        )
    alpha_deg, _ = alpha_grid()
    inside = np.abs(alpha_deg) <= ALPHA_NEURALFOIL_MAX_DEG + 1e-9
    if int(np.count_nonzero(inside)) != alpha_nf_deg.size:
        raise ValueError("alpha_nf_deg must be the NeuralFoil nodes of alpha_grid()")
    a = np.radians(alpha_deg)[None, :]
    weight = np.broadcast_to(
        blend_weight(a, math.radians(lo), math.radians(hi), math.radians(req.blend_deg)),
        (re.size, alpha_deg.size),
    )
    cl_ps, cd_ps = flat_plate(a, re[:, None], req.cn90)
    full = {}
    for name in ("cl", "cd", "confidence"):
        arr = np.full((re.size, alpha_deg.size), np.nan if name == "confidence" else 0.0)
        arr[:, inside] = raw[name]
        full[name] = arr
    return PolarTableRe(
        alpha=np.radians(alpha_deg),
        re=re,
        cl=weight * full["cl"] + (1.0 - weight) * cl_ps,
        cd=weight * full["cd"] + (1.0 - weight) * cd_ps,
        source=source or req.label,
        confidence=full["confidence"],
        weight=weight,
    )


def neuralfoil_table(req: NeuralFoilRequest, *, cache: Path | None = None) -> PolarTableRe:
    """The blended (alpha, Re) table of a request, NeuralFoil evaluated at most once (cached)."""
    _, alpha_nf = alpha_grid()
    re = reynolds_grid(req.re_min, req.re_max)
    raw, path, _ = neuralfoil_raw(req, alpha_nf, re, cache=cache)
    return blend_table(req, raw, alpha_nf, re, source=f"{req.label} (NeuralFoil, {path.name})")
