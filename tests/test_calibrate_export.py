"""Tests of hfwr.calibrate.export: the fitted configurations as TOML that load_config reads
back."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from calibrate_data import CFG, bench_file, write
from hfwr.calibrate import config_toml, fit_motor, load_bench_csv, motor_config_toml
from hfwr.config import load_config


def test_motor_toml_is_a_whole_config_load_config_accepts(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 10.0), {"current": 0.01})
    fit = fit_motor(load_bench_csv(path), CFG)
    out = write(tmp_path / "motor.toml", motor_config_toml(fit))
    cfg = load_config(out)
    for f in fit.fits.values():
        assert getattr(cfg.motors, f.slope_field) == pytest.approx(f.slope, rel=1e-9)
        assert getattr(cfg.motors, f.offset_field) == pytest.approx(f.offset, rel=1e-9, abs=1e-15)
    base = CFG.model_dump(exclude={"motors", "source_dir"})
    assert cfg.model_dump(exclude={"motors", "source_dir"}) == base
    text = out.read_text()
    assert "± " in text and "[motors]" in text


def test_config_toml_round_trips_nested_and_unset_fields(tmp_path: Path) -> None:
    cfg = CFG.with_updates(
        {
            "name": 'odd "name" ϑ',
            "geometry.chord_table": {"r_frac": [0.0, 0.5, 1.0], "chord_m": [0.05, 0.06, 0.04]},
            "flap.stroke": "custom",
            "flap.beta_min_deg": -10.0,
            "flap.beta_max_deg": 35.0,
            "environment.hub_inflow_m_s": (1.0, 0.0, -0.5),
        }
    )
    text = config_toml(cfg, ["a header"])
    assert text.startswith("# a header\n")
    back = load_config(write(tmp_path / "c.toml", text))
    assert back.model_dump(exclude={"source_dir"}) == cfg.model_dump(exclude={"source_dir"})
    tomllib.loads(text)
