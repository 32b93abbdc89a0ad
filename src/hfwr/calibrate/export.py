"""The fitted configurations as TOML that :func:`hfwr.config.load_config` (and so every other
command's ``--config``) reads back, the fit summarised in comments.

Fitted values are written to 10 significant figures
(:func:`hfwr.calibrate.statistics.significant`), in the configuration's units.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from hfwr.calibrate.model_fit import ModelFit
from hfwr.calibrate.motor_fit import MotorFit
from hfwr.calibrate.statistics import significant
from hfwr.config import Config
from hfwr.output.io import toml_lines

__all__ = ["config_toml", "model_config_toml", "motor_config_toml"]


def config_toml(
    cfg: Config, header: Sequence[str] = (), comments: Mapping[str, str] | None = None
) -> str:
    """The whole configuration as TOML that :func:`hfwr.config.load_config` accepts.

    ``header`` lines become leading comments; ``comments`` maps dotted field names to trailing
    comments. ``source_dir`` is dropped and a relative ``aero.table_file`` made absolute, so the
    file may be written to any folder.
    """
    data = cfg.model_dump()
    data.pop("source_dir", None)
    table_file = data.get("aero", {}).get("table_file")
    if table_file:
        data["aero"]["table_file"] = str(cfg.resolve_path(table_file).resolve())
    lines = [f"# {h}" if h else "#" for h in header]
    lines += toml_lines(data, comments or {})
    return "\n".join(lines).strip("\n") + "\n"


def motor_config_toml(fit: MotorFit) -> str:
    """The base configuration with the fitted motors, the fit summarised in comments."""
    header = [
        f"hfwr calibrate motor: Eq 17-18 lines fitted to {fit.data.path} ({fit.data.n_rows} rows)",
        "by ordinary least squares; 95 % intervals from the t distribution.",
    ]
    updates: dict[str, Any] = {}
    comments: dict[str, str] = {}
    for f in fit.fits.values():
        updates[f"motors.{f.slope_field}"] = significant(f.slope)
        updates[f"motors.{f.offset_field}"] = significant(f.offset)
        comments[f"motors.{f.slope_field}"] = (
            f"fitted, ± {f.slope_stderr:.3g} (1 s.e.), R² = {f.r2:.6f}, n = {f.n}"
        )
        comments[f"motors.{f.offset_field}"] = (
            "fitted, fixed at 0 (negative offset consistent with zero)"
            if f.offset_fixed
            else f"fitted, ± {f.offset_stderr:.3g} (1 s.e.)"
        )
    for k in fit.kept:
        comments[f"motors.{k}"] = "not measured: kept from the base configuration"
    if fit.dc is not None:
        d = fit.dc
        where_u = "motor terminals" if d.voltage_at == "terminals" else "source"
        header.append(
            f"DC motor [motor]: U = R I + V_b + omega_m/Kv (V_b = {d.brush_drop_v:g} V fixed) "
            f"over {d.voltage_n} rows with rpm"
            + (f", I = I0 + Kv Q_m over {d.current_n} rows with torque_nm" if d.current_n else "")
            + f" (voltage_v read at the {where_u})."
        )
        header += [f"  {note}" for note in fit.dc_notes]
        updates.update(fit.dc_fields)
        comments.update(fit.dc_comments)
    cfg = fit.config.with_updates(updates)
    return config_toml(cfg, header, comments)


def model_config_toml(fit: ModelFit) -> str:
    """The configuration with the fitted model parameters, the fit summarised in comments."""
    header = [
        f"hfwr calibrate model: {', '.join(fit.names)} fitted to the lift in {fit.data.path} "
        f"({fit.data.n_rows} rows)",
        f"by bounded least squares (scipy.optimize.least_squares); RMSE {fit.rmse_g:.3g} g, "
        f"R² = {fit.r2:.4f}; 95 % intervals from the t distribution ({fit.dof} dof).",
    ]
    updates: dict[str, Any] = {}
    comments: dict[str, str] = {}
    for i, name in enumerate(fit.names):
        updates[fit.fields[i]] = significant(float(fit.values[i]))
        se = fit.stderr[i]
        ci = (
            f", 95 % CI [{fit.ci_low[i]:.4g}, {fit.ci_high[i]:.4g}]"
            if math.isfinite(se)
            else ", not identifiable"
        )
        comments[fit.fields[i]] = f"fitted ({name}), ± {se:.3g} (1 s.e.){ci}"
    cfg = fit.config.with_updates(updates)
    return config_toml(cfg, header, comments)
