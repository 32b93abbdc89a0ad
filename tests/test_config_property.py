"""Property test (issue 17, "Done when"): no configuration that validates gives a silent null.

Hypothesis mutates fields of the shipped prototype (type, sign, NaN, inf, huge, tiny, boolean,
string, a bound, a value just outside it, any value inside it) and, for every mutated
configuration that :func:`hfwr.config.validate_config` accepts, solves
``hfwr.operating_point(cfg, 15.0, ratio)`` at ratio 0, 0.5 and 1. It must give, for each: an
hfwr error (one line), or a summary whose numbers are all finite when it is feasible, and
a non-empty reason whenever it is infeasible or has a null/NaN number. A configuration that
does not validate must say so in lines that name a field or the file.
"""

from __future__ import annotations

import math
import os
import re
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

import hfwr
from hfwr.config import Config, default_config, validate_config
from hfwr.config.messages import section_type
from hfwr.errors import ConfigError, HfwrError
from hfwr.point import FM_UNDEFINED

PROTOTYPE = default_config().model_dump(exclude={"source_dir"})
RATIOS = (0.0, 0.5, 1.0)
POWER_W = 15.0
MAX_EXAMPLES = int(os.environ.get("HFWR_PROPERTY_EXAMPLES", "150"))
# Fields that set the solver's cost per point: a valid value at their top makes one point take
# seconds (n_elements x samples_per_stroke evaluations per cycle). They are mutated like every
# other field, but valid draws stay below this fraction of their range so the test stays fast.
COST_FIELDS = {"geometry.n_elements": 48, "numerics.samples_per_stroke": 96}


def _leaves(model: type[BaseModel], prefix: str = "") -> dict[str, Any]:
    """Every settable field below ``model``: dotted path -> its FieldInfo."""
    out: dict[str, Any] = {}
    for name, info in model.model_fields.items():
        path = f"{prefix}{name}"
        sub = section_type(info)
        if sub is not None and name != "chord_table":
            out.update(_leaves(sub, path + "."))
        elif name != "source_dir":
            out[path] = info
    return out


LEAVES = _leaves(Config)
_BY_CENTRE = {"beta_init_deg": 27.5, "beta_amp_deg": 17.5}
_BY_RANGE = {"beta_min_deg": 10.0, "beta_max_deg": 45.0}
CUSTOM_STROKE = {f"flap.{k}": pair for pair in (_BY_CENTRE, _BY_RANGE) for k in pair}


def _bounds(info: Any) -> tuple[float, float] | None:
    lo = hi = None
    for m in info.metadata:
        for attr in ("ge", "gt"):
            if getattr(m, attr, None) is not None:
                lo = float(getattr(m, attr))
        for attr in ("le", "lt"):
            if getattr(m, attr, None) is not None:
                hi = float(getattr(m, attr))
    return (lo, hi) if lo is not None and hi is not None else None


BAD_VALUES = st.sampled_from(
    [
        True,
        False,
        "abc",
        "0.5",
        "",
        [],
        [1.0],
        {},
        {"x": 1},
        math.nan,
        math.inf,
        -math.inf,
        1e308,
        -1e308,
        1e30,
        1e-300,
        -1e-300,
        5e-324,
        0,
        0.0,
        -1,
        10**30,
        2**63,
    ]
)


@st.composite
def _value_for(draw: st.DrawFn, path: str) -> Any:
    """A mutated value of the field at ``path``."""
    info = LEAVES[path]
    current = _get(PROTOTYPE, path)
    if current is None:  # an optional field unset in the prototype (flap.beta_*, rest_deg)
        current = 20.0
    choices = getattr(info.annotation, "__args__", None)
    if path.endswith("hub_inflow_m_s"):
        entry = draw(st.one_of(BAD_VALUES, st.floats(-60, 60), st.sampled_from([-50.0, 50.0])))
        i = draw(st.integers(0, 2))
        vec = list(current)
        vec[i] = entry
        return draw(st.sampled_from([vec, vec[:2], [*vec, 0.0], "abc"]))
    bounds = _bounds(info)
    if bounds is None:  # a name: any allowed choice, or something else
        allowed = [c for c in (choices or ()) if isinstance(c, str)]
        return draw(st.one_of(st.sampled_from(allowed or ["x"]), st.text(max_size=8), BAD_VALUES))
    lo, hi = bounds
    is_int = info.annotation is int
    cap = COST_FIELDS.get(path, hi)
    inside: st.SearchStrategy[Any]
    if is_int:
        inside = st.integers(int(lo), int(min(hi, cap)))
    else:
        log_inside = (
            st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)
            if lo > 0
            else st.floats(lo, hi)
        )
        inside = st.one_of(st.floats(lo, hi), log_inside)
    edges = [
        lo,
        hi,
        lo - abs(lo) * 1e-9 - 1e-12,
        hi + abs(hi) * 1e-9 + 1e-12,
        -current,
        current * 1e6,
        current * 1e-6,
    ]
    if is_int:
        edges = [
            int(lo),
            int(min(hi, cap)),
            int(lo) - 1,
            int(hi) + 1,
            float(current) + 0.5,
            float(current),
        ]
    return draw(st.one_of(inside, inside, st.sampled_from(edges), BAD_VALUES))


def _get(data: dict[str, Any], path: str) -> Any:
    node: Any = data
    for part in path.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _set(data: dict[str, Any], path: str, value: Any) -> None:
    *parents, last = path.split(".")
    node = data
    for part in parents:
        node = node.setdefault(part, {})
    node[last] = value


@st.composite
def chord_tables(draw: st.DrawFn) -> Any:
    """A chord table: valid (random stations and chords) or with one entry mutated."""
    inner = draw(st.lists(st.floats(0.01, 0.99), max_size=4, unique=True))
    r_frac = [0.0, *sorted(inner), 1.0]
    chord = draw(
        st.lists(
            st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 1.0])),
            min_size=len(r_frac),
            max_size=len(r_frac),
        )
    )
    if draw(st.booleans()):
        column = draw(st.sampled_from([r_frac, chord]))
        column[draw(st.integers(0, len(column) - 1))] = draw(BAD_VALUES)
    return draw(st.sampled_from([{"r_frac": r_frac, "chord_m": chord}, r_frac, "abc"]))


@st.composite
def mutated(draw: st.DrawFn) -> tuple[dict[str, Any], list[str]]:
    """The prototype with one to three fields mutated, and which."""
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in PROTOTYPE.items()}
    paths = draw(st.lists(st.sampled_from(sorted(LEAVES)), min_size=1, max_size=3, unique=True))
    for path in paths:
        if path in CUSTOM_STROKE:  # give the stroke by the pair this field belongs to
            data["flap"]["stroke"] = "custom"
            for partner, value in CUSTOM_STROKE[path].items():
                if data["flap"].get(partner) is None:
                    data["flap"][partner] = value
    for path in paths:
        _set(data, path, draw(_value_for(path)))
    if draw(st.integers(0, 4)) == 0:
        data["geometry"]["chord_table"] = draw(chord_tables())
        paths.append("geometry.chord_table")
    if draw(st.booleans()):  # exercise the DC motor model too
        _set(data, "readings.motor_model", "dc")
    return data, paths


def _number_problems(summary: dict[str, Any]) -> list[str]:
    bad = []
    for key, value in summary.items():
        if isinstance(value, bool) or isinstance(value, str):
            continue
        if value is None or not math.isfinite(float(value)):
            bad.append(f"{key} = {value}")
    return bad


def check_point(cfg: Config, outcomes: list[str] | None = None) -> list[str]:
    """Failures of the contract at 15 W and ratios 0, 0.5, 1 (empty when it holds); what each
    point gave is appended to ``outcomes``."""
    failures = []
    outcomes = [] if outcomes is None else outcomes
    for ratio in RATIOS:
        try:
            s = hfwr.operating_point(cfg, POWER_W, ratio).summary()
        except HfwrError as err:
            outcomes.append(f"hfwr error: {type(err).__name__}")
            if not str(err) or "\n" in str(err):
                failures.append(f"ratio {ratio}: {type(err).__name__} without one line")
            continue
        outcomes.append("feasible" if s["feasible"] else "infeasible")
        bad = _number_problems(s)
        if s["reason"] == FM_UNDEFINED:  # no hover merit where the air drives the rotor
            bad = [b for b in bad if b != "figure_of_merit = None"]
        if s["feasible"] and bad:
            failures.append(f"ratio {ratio}: feasible with {', '.join(bad)}")
        unexplained = not s["feasible"] or not s["converged"] or bad
        if unexplained and not str(s["reason"]).strip():
            failures.append(
                f"ratio {ratio}: infeasible, unconverged or null ({', '.join(bad)}) without reason"
            )
    return failures


@settings(
    max_examples=MAX_EXAMPLES,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(mutated())
def test_valid_configs_give_sane_points(case: tuple[dict[str, Any], list[str]]) -> None:
    data, paths = case
    try:
        cfg = validate_config(data)
    except ConfigError as err:
        event("refused by the configuration")
        assert err.problems
        named = {p.split(".")[0] for p in paths}
        for line in err.problems:
            # no section dict dumped (a string value the user wrote may hold a brace: the
            # quoted value echoed after "field = " is not a dump)
            outside = re.sub(r"^([\w.\[\]]+ = )(\".*?\"|'.*?')(?=: )", r"\1", line)
            assert "\n" not in line and "{" not in outside, line
            head = re.match(r"[A-Za-z_]+|\.\.\. and", line)
            assert head is not None and head.group() in named | {"... and"}, (paths, line)
        return
    outcomes: list[str] = []
    failures = check_point(cfg, outcomes)
    for outcome in outcomes:
        event(outcome)
    assert not failures, (paths, {p: _get(data, p) for p in paths}, failures)


@pytest.mark.parametrize("ratio", RATIOS)
def test_prototype_passes_the_contract(ratio: float) -> None:
    """The checker itself: the prototype's points are finite and feasible."""
    s = hfwr.operating_point(default_config(), POWER_W, ratio).summary()
    assert s["feasible"] and not _number_problems(s)
    assert check_point(default_config()) == []


class _FakePoint:
    def __init__(self, **summary: Any) -> None:
        self._summary = summary

    def summary(self) -> dict[str, Any]:
        return self._summary


@pytest.mark.parametrize(
    ("summary", "expected"),
    [
        ({"feasible": True, "converged": True, "reason": "", "lift_g": math.nan}, "feasible with"),
        ({"feasible": True, "converged": True, "reason": "", "lift_g": None}, "feasible with"),
        ({"feasible": False, "converged": True, "reason": "", "lift_g": 1.0}, "without reason"),
        ({"feasible": True, "converged": False, "reason": " ", "lift_g": 1.0}, "without reason"),
    ],
)
def test_the_checker_catches_silent_answers(
    monkeypatch: pytest.MonkeyPatch, summary: dict[str, Any], expected: str
) -> None:
    """A checker that cannot fail proves nothing: feed it the answers it must refuse."""
    monkeypatch.setattr(hfwr, "operating_point", lambda *a, **k: _FakePoint(**summary))
    failures = check_point(default_config())
    assert sum(expected in f for f in failures) == len(RATIOS), failures


def test_the_checker_lets_an_exception_through(monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(*args: Any, **kwargs: Any) -> None:
        raise ZeroDivisionError("not an hfwr error")

    monkeypatch.setattr(hfwr, "operating_point", boom)
    with pytest.raises(ZeroDivisionError):
        check_point(default_config())
