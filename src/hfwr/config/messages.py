"""One readable line per configuration problem: the field, the value, what is allowed.

pydantic's errors are translated here. A line names the field as a dotted path (list entries
in brackets, ``geometry.chord_table.r_frac[1]``), shows the value short and TOML-like (never a
whole section: a table is "a table", an array "an array of N entries"), and says what is
allowed: the range and unit of a number (from :mod:`hfwr.config.fields`), the choices of a
name, or the nearest known field for a typo (``geometry.chrod_m: unknown field; did you mean
chord_m?``).
"""

from __future__ import annotations

import difflib
import json
import math
import types
import typing
from typing import Any

from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

__all__ = [
    "MAX_PROBLEMS",
    "MAX_VALUE_CHARS",
    "format_errors",
    "render_value",
    "section_type",
    "suggest",
]

MAX_VALUE_CHARS = 40
"""A value longer than this is cut (with an ellipsis) in a message."""

MAX_PROBLEMS = 20
"""At most this many problem lines, then one line counting the rest."""

_RANGE_TYPES = {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}
_NUMBER_TYPES = {
    "float_type",
    "float_parsing",
    "int_type",
    "int_parsing",
    "int_from_float",
    "finite_number",
    *_RANGE_TYPES,
}


def render_value(value: Any) -> str:
    """``value`` as a short TOML-like text: ``true``, ``"abc"``, ``1e+308``, ``a table``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        if abs(value) < 10**20:
            return str(value)
        if value.bit_length() < 13_000:  # str() refuses more than 4300 digits
            return f"an integer of {len(str(abs(value)))} digits"
        return f"an integer of about {math.floor(value.bit_length() * math.log10(2)) + 1} digits"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list | tuple):
        return f"an array of {len(value)} entries"
    if isinstance(value, str):
        text = json.dumps(value, ensure_ascii=True)
    else:
        text = type(value).__name__
    if len(text) > MAX_VALUE_CHARS:
        text = text[: MAX_VALUE_CHARS - 1] + "…"
    return text


def section_type(info: FieldInfo) -> type[BaseModel] | None:
    """The model class of a section field (``Geometry``, or ``ChordTable | None``)."""
    ann = info.annotation
    candidates = typing.get_args(ann) if isinstance(ann, types.UnionType) else (ann,)
    for c in candidates:
        if isinstance(c, type) and issubclass(c, BaseModel):
            return c
    return None


def _walk(root: type[BaseModel], loc: tuple[Any, ...]) -> tuple[str, type[BaseModel], Any]:
    """(dotted path, the model that holds the last named field, that field's FieldInfo or None)."""
    model: type[BaseModel] = root
    info: FieldInfo | None = None
    path = ""
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
            continue
        path = f"{path}.{part}" if path else str(part)
        if info is not None:
            sub = section_type(info)
            if sub is None:  # a name below a plain field (e.g. a union tag): stop descending
                continue
            model = sub
        info = model.model_fields.get(str(part))
        if info is None:
            break
    return path, model, info


def _holder(root: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel]:
    """The model whose field the last element of ``loc`` would be."""
    if len(loc) <= 1:
        return root
    _, model, info = _walk(root, loc[:-1])
    sub = section_type(info) if info is not None else None
    return sub if sub is not None else model


def _all_fields(root: type[BaseModel]) -> dict[str, str]:
    """Every field name of every section, mapped to ``[section] name`` (the first section that
    has it)."""
    out: dict[str, str] = {}
    for sname, sinfo in root.model_fields.items():
        sub = section_type(sinfo)
        if sub is not None:
            for fname in sub.model_fields:
                out.setdefault(fname, f"[{sname}] {fname}")
    return out


def suggest(name: str, model: type[BaseModel], root: type[BaseModel] | None = None) -> str:
    """``; did you mean X?`` for the nearest field of ``model`` (or of any section of ``root``),
    else ``; known fields: ...``."""
    known = list(model.model_fields)
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    if close:
        return f"; did you mean {close[0]}?"
    if root is not None:
        elsewhere = _all_fields(root)
        close = difflib.get_close_matches(name, list(elsewhere), n=1, cutoff=0.8)
        if close:
            return f"; did you mean {elsewhere[close[0]]}?"
    if root is None or model is not root:
        return f"; known fields: {', '.join(known)}"
    sections = [n for n, info in model.model_fields.items() if section_type(info) is not None]
    others = [n for n in known if n not in sections]
    return f"; known sections: {', '.join(sections)} (and fields {', '.join(others)})"


def _extra(path: str, value: Any, loc: tuple[Any, ...], root: type[BaseModel]) -> str:
    holder = _holder(root, loc)
    if len(path) > 2 * MAX_VALUE_CHARS:
        path = path[: 2 * MAX_VALUE_CHARS - 1] + "…"
    what = "section" if isinstance(value, dict) and holder is root else "field"
    return f"{path}: unknown {what}" + suggest(str(loc[-1]), holder, root)


def _number(path: str, value: Any, etype: str, extra: dict[str, Any]) -> str:
    allowed = extra.get("allowed", "")
    kind = extra.get("kind", "a finite number")
    within = f" in {allowed}" if allowed else ""
    if etype in _RANGE_TYPES:
        need = f"must be{within}" if allowed else str(etype)
    elif etype == "finite_number":
        need = f"must be a finite number{within}"
    else:
        need = f"must be {kind.replace('a finite number', 'a number')}{within}"
    if isinstance(value, bool):
        need += ", not a boolean"
    elif isinstance(value, str):
        need += ", not a string (write it without quotes)"
    elif isinstance(value, float) and etype in {"int_type", "int_from_float"}:
        need += ", not a fraction" if not value.is_integer() else " (write it without '.0')"
    elif isinstance(value, dict | list | tuple):
        need += ", not " + render_value(value)
    return f"{path} = {render_value(value)}: {need}"


def _line(e: Any, root: type[BaseModel]) -> str:
    loc = tuple(e["loc"])
    etype = e["type"]
    value = e.get("input")
    path, _model, info = _walk(root, loc)
    path = path or "config"
    extra = info.json_schema_extra if info is not None and info.json_schema_extra else {}
    assert isinstance(extra, dict)
    if etype == "extra_forbidden":
        return _extra(path, value, loc, root)
    if etype == "missing" and loc and isinstance(loc[-1], int):
        return f"{path.rsplit('[', 1)[0]}: must have at least {loc[-1] + 1} entries"
    if etype == "missing":
        return f"{path}: missing (required)"
    if etype in _NUMBER_TYPES:
        return _number(path, value, etype, extra)
    if etype == "literal_error":
        return f"{path} = {render_value(value)}: must be one of {e['ctx']['expected']}"
    if etype in {"model_type", "model_attributes_type", "dict_type"}:
        return f"{path} = {render_value(value)}: must be a table ([{path}] section)"
    if etype in {"list_type", "tuple_type"}:
        allowed = extra.get("allowed")
        each = f" of numbers in {allowed}" if allowed else ""
        return f"{path} = {render_value(value)}: must be an array{each}"
    if etype in {"too_short", "too_long"}:
        ctx = e.get("ctx", {})
        bound = ctx.get("min_length") if etype == "too_short" else ctx.get("max_length")
        word = "at least" if etype == "too_short" else "at most"
        return f"{path} = {render_value(value)}: must have {word} {bound} entries"
    if etype in {"string_type", "string_too_short", "string_too_long"}:
        need = "a non-empty string" if etype == "string_too_short" else "a string"
        return f"{path} = {render_value(value)}: must be {need}"
    msg = str(e["msg"]).removeprefix("Value error, ")
    if etype == "value_error" and isinstance(value, dict):  # a section's cross-field check
        section = path.split("[")[0]
        return msg if msg.startswith(section + ".") else f"{path}: {msg}"
    if etype == "value_error":
        return f"{path} = {render_value(value)}: {msg}"
    return f"{path}: {msg}"


def format_errors(err: ValidationError, root: type[BaseModel]) -> list[str]:
    """One line per problem of ``err`` (validating ``root``), each naming its field; repeated
    lines once, at most :data:`MAX_PROBLEMS` and a count of the rest."""
    lines: list[str] = []
    for e in err.errors():
        line = _line(e, root)
        if line not in lines:
            lines.append(line)
    if len(lines) > MAX_PROBLEMS:
        rest = len(lines) - MAX_PROBLEMS
        lines = [*lines[:MAX_PROBLEMS], f"... and {rest} more problems"]
    return lines
