"""Tests of hfwr.config: the shipped prototype and the one-line-per-problem validation."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hfwr.config import Config, default_config, load_config, validate_config
from hfwr.errors import ConfigError, InputError


def write(tmp_path: Path, text: str, name: str = "cfg.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def problems_of(tmp_path: Path, text: str) -> list[str]:
    with pytest.raises(ConfigError) as exc:
        load_config(write(tmp_path, text))
    err = exc.value
    assert not isinstance(err, InputError)
    assert err.problems, "a ConfigError carries at least one problem line"
    for line in err.problems:
        assert "\n" not in line
    assert str(err) == "; ".join(err.problems)
    return err.problems


# --------------------------------------------------------------------------- the default config


def test_default_config_matches_paper() -> None:
    cfg = default_config()
    assert isinstance(cfg, Config)
    assert cfg.name == "paper prototype"
    # pitch stops (Sec 3.2 / Fig 7) and k (below Eq 12)
    assert cfg.pitch.phi_min_deg == 10.0
    assert cfg.pitch.phi_max_deg == 25.0
    assert cfg.pitch.phi_min == pytest.approx(10.0 * math.pi / 180.0, rel=1e-15)
    assert cfg.pitch.phi_max == pytest.approx(25.0 * math.pi / 180.0, rel=1e-15)
    assert cfg.pitch.k == 0.9
    assert cfg.pitch.rest_stop == "min"
    assert cfg.pitch.phi_rest == cfg.pitch.phi_min
    # Eq 17 and Eq 18
    m = cfg.motors
    assert m.current_slope_a_per_pct == 0.08811
    assert m.current_offset_a == 0.5217
    assert m.voltage_slope_v_per_pct == 0.02817
    assert m.voltage_offset_v == 0.1742
    assert m.frequency_slope_hz_per_pct == 0.2
    assert m.frequency_offset_hz == 3.386e-16
    assert m.torque_slope_nm_per_pct == 0.00143
    assert m.torque_offset_nm == 0.000108
    assert (m.throttle_min_pct, m.throttle_max_pct) == (0.0, 100.0)
    # printed stroke below Eq 4: 27.5 +- 17.5 deg
    assert cfg.flap.stroke == "printed"
    assert cfg.flap.centre_amplitude_deg == (27.5, 17.5)
    assert cfg.flap.beta_init == pytest.approx(27.5 * math.pi / 180.0, rel=1e-15)
    assert cfg.flap.beta_amp == pytest.approx(17.5 * math.pi / 180.0, rel=1e-15)
    assert cfg.flap.beta_rest == pytest.approx(10.0 * math.pi / 180.0, rel=1e-14)
    # readings defaults
    assert cfg.readings.kinematics == "periodic"
    assert cfg.readings.mu_coupling == "weight"


def test_default_geometry() -> None:
    g = default_config().geometry
    assert g.n_wings == 2
    assert g.span_m == 0.15
    assert g.chord_m == 0.055
    assert g.hinge_offset_m == 0.03
    assert g.chord_table is None
    assert g.tip_radius_m == pytest.approx(0.18, rel=1e-15)


def test_load_config_none_is_default() -> None:
    assert load_config(None) == default_config()
    assert load_config().source_dir is None


def test_mechanical_stroke(tmp_path: Path) -> None:
    cfg = load_config(write(tmp_path, '[flap]\nstroke = "mechanical"\n'))
    assert cfg.flap.centre_amplitude_deg == (12.5, 22.5)
    assert cfg.flap.beta_init == pytest.approx(math.radians(12.5), rel=1e-15)
    assert cfg.flap.beta_amp == pytest.approx(math.radians(22.5), rel=1e-15)
    # stop range -10 .. 35 deg; a static wing rests at the bottom
    assert cfg.flap.beta_rest == pytest.approx(math.radians(-10.0), rel=1e-14)
    assert cfg.source_dir == str(tmp_path.resolve())
    via_update = default_config().with_updates({"flap.stroke": "mechanical"})
    assert via_update.flap.centre_amplitude_deg == (12.5, 22.5)


def test_custom_stroke_by_range(tmp_path: Path) -> None:
    cfg = load_config(
        write(tmp_path, '[flap]\nstroke = "custom"\nbeta_min_deg = 0.0\nbeta_max_deg = 40.0\n')
    )
    assert cfg.flap.centre_amplitude_deg == (20.0, 20.0)


def test_partial_file_keeps_other_defaults(tmp_path: Path) -> None:
    cfg = load_config(write(tmp_path, "[pitch]\nk = 0.75\n"))
    assert cfg.pitch.k == 0.75
    assert cfg.pitch.phi_min_deg == 10.0
    assert cfg.geometry.span_m == 0.15


# --------------------------------------------------------------------------- errors


def test_malformed_toml(tmp_path: Path) -> None:
    (line,) = problems_of(tmp_path, "[pitch\nk = 0.9\n")
    assert "malformed TOML" in line
    assert "cfg.toml" in line


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such configuration file"):
        load_config(tmp_path / "absent.toml")


def test_phi_min_above_phi_max(tmp_path: Path) -> None:
    (line,) = problems_of(tmp_path, "[pitch]\nphi_min_deg = 30.0\nphi_max_deg = 20.0\n")
    assert "pitch.phi_min_deg" in line
    assert "pitch.phi_max_deg" in line
    assert "30" in line and "20" in line


def test_k_above_one(tmp_path: Path) -> None:
    (line,) = problems_of(tmp_path, "[pitch]\nk = 1.5\n")
    assert line.startswith("pitch.k")
    assert line == "pitch.k = 1.5: must be in [0, 1]"


@pytest.mark.parametrize(
    ("text", "field"),
    [("[geometry]\nfoo = 1\n", "geometry.foo"), ("bogus = 3\n", "bogus")],
)
def test_unknown_field(tmp_path: Path, text: str, field: str) -> None:
    (line,) = problems_of(tmp_path, text)
    assert line.startswith(field + ": unknown ")


def test_several_problems_one_line_each(tmp_path: Path) -> None:
    text = (
        "[pitch]\nk = 1.5\n[geometry]\nspan_m = -1.0\nfoo = 2\n[motors]\nthrottle_max_pct = 150.0\n"
    )
    lines = problems_of(tmp_path, text)
    assert len(lines) == 4
    for field in ("pitch.k", "geometry.span_m", "geometry.foo", "motors.throttle_max_pct"):
        assert sum(line.startswith(field) for line in lines) == 1, field


@pytest.mark.parametrize(
    ("r_frac", "chord"),
    [("[0.2, 1.0]", "[0.05, 0.04]"), ("[0.0, 0.8]", "[0.05, 0.04]")],
)
def test_chord_table_must_cover_span(tmp_path: Path, r_frac: str, chord: str) -> None:
    text = f"[geometry.chord_table]\nr_frac = {r_frac}\nchord_m = {chord}\n"
    (line,) = problems_of(tmp_path, text)
    assert line.startswith("geometry.chord_table")
    assert "0..1" in line


def test_chord_table_covering_span_is_accepted(tmp_path: Path) -> None:
    text = "[geometry.chord_table]\nr_frac = [0.0, 0.5, 1.0]\nchord_m = [0.06, 0.05, 0.03]\n"
    cfg = load_config(write(tmp_path, text))
    assert cfg.geometry.chord_table is not None
    assert cfg.geometry.chord_table.r_frac == [0.0, 0.5, 1.0]
    assert cfg.geometry.chord_table.chord_m == [0.06, 0.05, 0.03]


def test_chord_table_length_mismatch(tmp_path: Path) -> None:
    text = "[geometry.chord_table]\nr_frac = [0.0, 0.5, 1.0]\nchord_m = [0.06, 0.05]\n"
    (line,) = problems_of(tmp_path, text)
    assert "r_frac has 3 entries but chord_m has 2" in line


# --------------------------------------------------------------------------- with_updates


def test_with_updates() -> None:
    cfg = default_config()
    new = cfg.with_updates({"readings.mu_coupling": "weight"})
    assert new.readings.mu_coupling == "weight"
    assert cfg.readings.mu_coupling == "weight"  # the original is untouched (frozen)
    assert new.pitch == cfg.pitch and new.motors == cfg.motors
    two = cfg.with_updates({"pitch.k": 0.5, "geometry.n_wings": 3})
    assert (two.pitch.k, two.geometry.n_wings) == (0.5, 3)


@pytest.mark.parametrize(
    "key", ["readings.nope", "nope.x", "geometry.chord_table.r_frac", "readings.kinematics.x"]
)
def test_with_updates_unknown_key(key: str) -> None:
    with pytest.raises(ConfigError) as exc:
        default_config().with_updates({key: 1})
    assert exc.value.problems == [f"{key}: no such configuration field"]


def test_with_updates_invalid_value_is_validated() -> None:
    with pytest.raises(ConfigError) as exc:
        default_config().with_updates({"pitch.k": 2.0})
    (line,) = exc.value.problems
    assert line.startswith("pitch.k = 2.0")
    with pytest.raises(ConfigError, match=r"readings\.mu_coupling"):
        default_config().with_updates({"readings.mu_coupling": "both"})


def test_validate_config_dict() -> None:
    cfg = validate_config({"pitch": {"phi_min_deg": 5.0}})
    assert cfg.pitch.phi_min_deg == 5.0
    with pytest.raises(ConfigError, match=r"geometry\.n_wings"):
        validate_config({"geometry": {"n_wings": 0}})
