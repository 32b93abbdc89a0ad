"""Strict types, finite physical ranges and readable messages of every configuration field
(issue 17 items 7-8, issue 18 item 8)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel

from hfwr.config import Config, default_config, validate_config
from hfwr.config.messages import section_type
from hfwr.errors import ConfigError

PROTOTYPE = default_config()


def _numeric_fields(model: type[BaseModel], prefix: str = "") -> dict[str, Any]:
    """dotted path -> FieldInfo of every numeric field (scalar, list or tuple) below model."""
    out: dict[str, Any] = {}
    for name, info in model.model_fields.items():
        sub = section_type(info)
        if sub is not None:
            out.update(_numeric_fields(sub, f"{prefix}{name}."))
        elif isinstance(info.json_schema_extra, dict) and "allowed" in info.json_schema_extra:
            out[f"{prefix}{name}"] = info
    return out


NUMERIC = _numeric_fields(Config)
SCALARS = {k: v for k, v in NUMERIC.items() if not v.json_schema_extra.get("entries")}
INTEGERS = {k for k, v in SCALARS.items() if v.annotation is int}


def _bounds(info: Any) -> tuple[float, float, bool, bool]:
    lo = hi = math.nan
    lo_open = hi_open = False
    for m in info.metadata:
        if getattr(m, "ge", None) is not None:
            lo = float(m.ge)
        if getattr(m, "gt", None) is not None:
            lo, lo_open = float(m.gt), True
        if getattr(m, "le", None) is not None:
            hi = float(m.le)
        if getattr(m, "lt", None) is not None:
            hi, hi_open = float(m.lt), True
    return lo, hi, lo_open, hi_open


_CUSTOM = {
    "flap.beta_init_deg": ("beta_init_deg", "beta_amp_deg"),
    "flap.beta_amp_deg": ("beta_init_deg", "beta_amp_deg"),
    "flap.beta_min_deg": ("beta_min_deg", "beta_max_deg"),
    "flap.beta_max_deg": ("beta_min_deg", "beta_max_deg"),
}
_PAIR = {"beta_init_deg": 27.5, "beta_amp_deg": 17.5, "beta_min_deg": 10.0, "beta_max_deg": 45.0}


def _data(path: str, value: Any) -> dict[str, Any]:
    """The prototype's data with ``path`` set to ``value`` (a custom stroke for its fields)."""
    data = PROTOTYPE.model_dump(exclude={"source_dir"})
    if path in _CUSTOM:
        data["flap"]["stroke"] = "custom"
        for name in _CUSTOM[path]:
            data["flap"][name] = _PAIR[name]
    *parents, last = path.split(".")
    node = data
    for part in parents:
        if node.get(part) is None:
            node[part] = {}
        node = node[part]
    node[last] = value
    return data


def _one_problem(path: str, value: Any) -> str:
    with pytest.raises(ConfigError) as exc:
        validate_config(_data(path, value))
    (line,) = exc.value.problems
    return line


# --------------------------------------------------------------------------- coverage


def test_every_numeric_field_has_a_finite_range_and_a_reason() -> None:
    assert len(NUMERIC) >= 60  # the 48 fields the issue counted, and the rest
    for path, info in NUMERIC.items():
        lo, hi, _, _ = _bounds(info) if not info.json_schema_extra.get("entries") else (0, 1, 0, 0)
        assert math.isfinite(lo) and math.isfinite(hi) and lo < hi, path
        desc = info.description or ""
        assert "allowed " + info.json_schema_extra["allowed"] in desc, path
        assert "[" in desc.split(";")[0], f"{path}: the description gives the unit first"
        assert len(desc.split(";")) >= 3, f"{path}: the description says why the range is"


def test_the_prototype_is_unchanged_and_inside_every_range() -> None:
    assert PROTOTYPE == validate_config(PROTOTYPE.model_dump())
    data = PROTOTYPE.model_dump()
    for path, info in SCALARS.items():
        node: Any = data
        for part in path.split("."):
            node = node[part]
        if node is None:
            continue
        lo, hi, lo_open, hi_open = _bounds(info)
        assert (lo < node if lo_open else lo <= node) and (node < hi if hi_open else node <= hi)


def test_builtin_defaults_are_the_prototype_but_for_its_name() -> None:
    """What an empty file means (config check's note says so)."""
    assert Config().model_dump(exclude={"name"}) == PROTOTYPE.model_dump(
        exclude={"name", "source_dir"}
    ) | {"source_dir": None}


def test_json_round_trip_keeps_strictness_working() -> None:
    """Workers receive the configuration as JSON (tuples become lists, 1.0 stays a float)."""
    cfg = PROTOTYPE.with_updates({"environment.hub_inflow_m_s": [1, 0.5, -2]})
    assert cfg.environment.hub_inflow_m_s == (1.0, 0.5, -2.0)
    assert validate_config(json.loads(cfg.model_dump_json())) == cfg


# --------------------------------------------------------------------------- strict types


@pytest.mark.parametrize("path", sorted(SCALARS))
@pytest.mark.parametrize(
    ("value", "shown", "hint"),
    [
        (True, "true", "not a boolean"),
        (False, "false", "not a boolean"),
        ("1", '"1"', "not a string"),
        (math.nan, "nan", "finite"),
        (math.inf, "inf", "finite"),
        (-math.inf, "-inf", "finite"),
        (1e308, "1e+308", None),
        (-1e308, "-1e+308", None),
        ([1.0], "an array of 1 entries", "not an array"),
        ({"x": 1.0}, "a table", "not a table"),
    ],
)
def test_bad_values_are_refused_naming_field_value_and_range(
    path: str, value: Any, shown: str, hint: str | None
) -> None:
    if path in INTEGERS and value in (math.nan, math.inf, -math.inf):
        hint = "integer"
    line = _one_problem(path, value)
    allowed = SCALARS[path].json_schema_extra["allowed"]
    assert line.startswith(f"{path} = {shown}: must be "), line
    assert f"in {allowed}" in line, line
    if hint is not None:
        assert hint in line, line
    assert "{" not in line and "Input should" not in line


@pytest.mark.parametrize("path", sorted(INTEGERS))
@pytest.mark.parametrize("value", [12.5, 12.0, 2.0**70])
def test_floats_are_not_integers(path: str, value: float) -> None:
    line = _one_problem(path, value)
    assert line.startswith(f"{path} = {value!r}: must be an integer in "), line


@pytest.mark.parametrize("path", sorted(set(SCALARS) - INTEGERS))
def test_toml_integers_are_accepted_for_float_fields(path: str) -> None:
    lo, hi, lo_open, _ = _bounds(SCALARS[path])
    value = math.floor(hi) if math.floor(hi) > lo or (math.floor(hi) == lo and not lo_open) else 0
    if not lo <= value <= hi or (value == lo and lo_open):
        pytest.skip("no integer inside the range")
    try:
        cfg = validate_config(_data(path, int(value)))
    except ConfigError as err:  # only a cross-field rule may object, never the type
        assert all("must be a" not in p and "number" not in p for p in err.problems)
        return
    node: Any = cfg
    for part in path.split("."):
        node = getattr(node, part)
    assert node == value and isinstance(node, float)


def test_span_is_a_number_not_a_boolean() -> None:
    """The issue's case: span_m = true was 1 m."""
    assert _one_problem("geometry.span_m", True) == (
        "geometry.span_m = true: must be a number in [0.01, 2] m, not a boolean"
    )
    assert validate_config(_data("geometry.span_m", 1)).geometry.span_m == 1.0


def test_with_updates_is_strict_too() -> None:
    with pytest.raises(ConfigError, match=r"^geometry\.n_elements = 12\.5: must be an integer"):
        PROTOTYPE.with_updates({"geometry.n_elements": 12.5})
    with pytest.raises(ConfigError, match="not a boolean"):
        PROTOTYPE.with_updates({"motors.efficiency": True})


# --------------------------------------------------------------------------- ranges


@pytest.mark.parametrize("path", sorted(SCALARS))
def test_just_outside_the_range_is_refused(path: str) -> None:
    lo, hi, lo_open, hi_open = _bounds(SCALARS[path])
    step = 1 if path in INTEGERS else 1e-9 * max(1.0, abs(lo), abs(hi))
    below = lo if lo_open else lo - step
    above = hi if hi_open else hi + step
    allowed = SCALARS[path].json_schema_extra["allowed"]
    for value in (int(below), int(above)) if path in INTEGERS else (below, above):
        line = _one_problem(path, value)
        assert line.startswith(f"{path} = ") and line.endswith(f"must be in {allowed}"), line


CROSS_FIELD = ("flap.", "pitch.phi_", "motors.throttle_")


@pytest.mark.parametrize("path", sorted(p for p in SCALARS if not p.startswith(CROSS_FIELD)))
def test_the_range_itself_is_accepted(path: str) -> None:
    lo, hi, lo_open, hi_open = _bounds(SCALARS[path])
    for value in (lo, hi):
        if (value == lo and lo_open) or (value == hi and hi_open):
            value = lo + 0.5 * (hi - lo)
        validate_config(_data(path, int(value) if path in INTEGERS else value))


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("motors.current_slope_a_per_pct", math.inf, "must be a finite number in [0.0001, 1] A/%"),
        ("motors.friction_torque_nm", 1e308, "must be in [0, 1] N m"),
        ("cycle.mu_fixed", 1e-300, "must be in [0.01, 0.99]"),
        ("numerics.omega_xtol_rad_s", 0.0, "must be in [1e-15, 1] rad/s"),
    ],
)
def test_issue_cases(path: str, value: float, expected: str) -> None:
    assert _one_problem(path, value) == f"{path} = {value!r}: {expected}"


@pytest.mark.parametrize(
    ("vector", "expected"),
    [
        (
            [math.nan, 0, 0],
            "environment.hub_inflow_m_s[0] = nan: must be a finite number in [-50, 50] m/s",
        ),
        ([0, 0, 51], "environment.hub_inflow_m_s[2] = 51: must be in [-50, 50] m/s"),
        (
            [0, True, 0],
            "environment.hub_inflow_m_s[1] = true: must be a number in [-50, 50] m/s, "
            "not a boolean",
        ),
        ([0, 0], "environment.hub_inflow_m_s: must have at least 3 entries"),
        (
            [0, 0, 0, 0],
            "environment.hub_inflow_m_s = an array of 4 entries: must have at most 3 entries",
        ),
        ("abc", 'environment.hub_inflow_m_s = "abc": must be an array of numbers in [-50, 50] m/s'),
    ],
)
def test_hub_inflow_entries(vector: Any, expected: str) -> None:
    assert _one_problem("environment.hub_inflow_m_s", vector) == expected


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        (
            {"r_frac": [0, 0.5, 1], "chord_m": [0.05, math.nan, 0.04]},
            "geometry.chord_table.chord_m[1] = nan: must be a finite number in [0, 1] m",
        ),
        (
            {"r_frac": [0, math.inf, 1], "chord_m": [0.05, 0.05, 0.04]},
            "geometry.chord_table.r_frac[1] = inf: must be a finite number in [-1, 2]",
        ),
        (
            {"r_frac": [0, 1], "chord_m": [0.05, -0.01]},
            "geometry.chord_table.chord_m[1] = -0.01: must be in [0, 1] m",
        ),
        (
            {"r_frac": [0.0, *(i / 2000 for i in range(1, 2000)), 1.0], "chord_m": [0.05] * 2001},
            "geometry.chord_table.r_frac = an array of 2001 entries: "
            "must have at most 1000 entries",
        ),
    ],
)
def test_chord_table_entries(table: dict[str, Any], expected: str) -> None:
    with pytest.raises(ConfigError) as exc:
        validate_config(_data("geometry.chord_table", table))
    assert exc.value.problems[0] == expected


def test_custom_stroke_stays_within_ninety_degrees() -> None:
    data = _data("flap.beta_init_deg", 60.0)
    data["flap"]["beta_amp_deg"] = 40.0
    with pytest.raises(ConfigError) as exc:
        validate_config(data)
    (line,) = exc.value.problems
    assert line.startswith("flap.beta_init_deg +- flap.beta_amp_deg = 60 +- 40 must stay within")
    data["flap"]["beta_amp_deg"] = 30.0
    assert validate_config(data).flap.centre_amplitude_deg == (60.0, 30.0)


@pytest.mark.parametrize(
    ("path", "value", "fragment"),
    [
        ("name", "a\nb", 'name = "a\\nb": holds a control character'),
        ("name", "x" * 201, "has 201 characters, at most 200"),
        ("aero.table_file", "a\x00b", 'aero.table_file = "a\\u0000b": holds a control character'),
        ("aero.table_file", "", 'aero.table_file = "": must be a non-empty string'),
        ("aero.table_file", 3, "aero.table_file = 3: must be a string"),
    ],
)
def test_text_fields(path: str, value: Any, fragment: str) -> None:
    line = _one_problem(path, value)
    assert fragment in line
    assert len(line) < 200


# --------------------------------------------------------------------------- messages


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        ({"geometry": {"chrod_m": 0.05}}, "geometry.chrod_m: unknown field; did you mean chord_m?"),
        ({"geomtery": {"chord_m": 0.05}}, "geomtery: unknown section; did you mean geometry?"),
        (
            {"geometry": {"mu_fixed": 0.3}},
            "geometry.mu_fixed: unknown field; did you mean [cycle] mu_fixed?",
        ),
        ({"span_m": 0.1}, "span_m: unknown field; did you mean [geometry] span_m?"),
        (
            {"numerics": {"omega_max": 100.0}},
            "numerics.omega_max: unknown field; did you mean omega_max_rad_s?",
        ),
        (
            {"readings": {"inflow": "nope"}},
            "readings.inflow = \"nope\": must be one of 'momentum' or 'none'",
        ),
        ({"geometry": 3}, "geometry = 3: must be a table ([geometry] section)"),
        (
            {"pitch": {"phi_min_deg": 30.0, "phi_max_deg": 20.0}},
            "pitch.phi_min_deg = 30.0 must be <= pitch.phi_max_deg = 20.0",
        ),
        (
            {"motors": {"throttle_min_pct": 50.0, "throttle_max_pct": 40.0}},
            "motors.throttle_min_pct = 50.0 must be < motors.throttle_max_pct = 40.0",
        ),
        (
            {"geometry": {"span_m": 10**100}},
            "geometry.span_m = an integer of 101 digits: must be in [0.01, 2] m",
        ),
        ({"geometry": {"span_m": "x" * 500}}, None),
        (
            {"geometry": {"chord_table": {"r_frac": [0.0, 1.0]}}},
            "geometry.chord_table.chord_m: missing (required)",
        ),
    ],
)
def test_messages(data: dict[str, Any], expected: str | None) -> None:
    with pytest.raises(ConfigError) as exc:
        validate_config(data)
    (line,) = exc.value.problems
    if expected is not None:
        assert line == expected
    assert "{" not in line and len(line) < 160, line  # never a section dict, never a long value


def test_unknown_field_without_a_near_name_lists_the_known_ones() -> None:
    with pytest.raises(ConfigError) as exc:
        validate_config({"geometry": {"zzz": 1}})
    (line,) = exc.value.problems
    assert line.startswith("geometry.zzz: unknown field; known fields: n_wings, span_m, chord_m")
    with pytest.raises(ConfigError) as exc:
        validate_config({"zzz": {}})
    assert exc.value.problems[0].startswith("zzz: unknown section; known sections: geometry, ")


def test_many_problems_are_capped() -> None:
    table = {"r_frac": [math.nan] * 100, "chord_m": [math.nan] * 100}
    with pytest.raises(ConfigError) as exc:
        validate_config({"geometry": {"chord_table": table}})
    problems = exc.value.problems
    assert len(problems) == 21
    assert problems[-1] == "... and 180 more problems"


def test_not_a_table_at_all() -> None:
    with pytest.raises(ConfigError, match="must be a table of sections"):
        validate_config([1, 2])  # type: ignore[arg-type]


def test_the_reference_document_is_up_to_date() -> None:
    """docs/configuration.md lists every field with its range: regenerate it with
    ``python -m hfwr.config.reference > docs/configuration.md``."""
    from hfwr.config.reference import field_rows, markdown

    doc = Path(__file__).resolve().parents[1] / "docs" / "configuration.md"
    assert doc.read_text(encoding="utf-8") == markdown()
    documented = {row[0] for row in field_rows()}
    assert set(NUMERIC) <= documented
