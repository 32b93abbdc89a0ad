"""The configuration reference: every field, its default, unit, range, source and meaning.

``python -m hfwr.config.reference`` prints it as Markdown; ``docs/configuration.md`` is that
output (a test keeps them equal) and the documentation site generates its configuration page
from :func:`markdown` at build time, so neither can drift from the schema.

The *source* of a value is the comment beside it in the shipped prototype
(``hfwr/data/prototype.toml``: ``paper <where>``, ``assumption: <why>`` or ``numerical``); a
field the prototype does not set takes the schema's default, whose reasons are in the field's
description.
"""

from __future__ import annotations

import re
import typing
from dataclasses import dataclass
from importlib import resources
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from hfwr.config.messages import section_type
from hfwr.config.schema import Config

__all__ = ["FieldDoc", "field_docs", "field_rows", "markdown", "prototype_sources"]

NOT_IN_PROTOTYPE = "schema default (not set in prototype.toml)"
"""The source named for a field the shipped prototype does not set."""

_SECTION = re.compile(r"^\s*\[([A-Za-z0-9_.]+)\]\s*(?:#\s*(.*))?$")
_KEY = re.compile(r"""^\s*([A-Za-z0-9_]+)\s*=\s*("[^"]*"|'[^']*'|[^#]*?)\s*(?:#\s*(.*))?$""")


@dataclass(frozen=True)
class FieldDoc:
    """One row of the reference.

    Attributes
    ----------
    path : str
        Dotted field name as a TOML file writes it (``geometry.span_m``).
    default : str
        The default as TOML writes it (``required``, ``unset`` when it has none).
    unit : str
        The field's unit (``m``, ``N m``; ``-`` for a pure number, ``—`` for a choice or text).
    allowed : str
        The closed or half-open range without the unit, the choices, or ``text``.
    source : str
        Where the prototype's value comes from (the comment beside it in prototype.toml).
    meaning : str
        The field's description: the quantity and why the bounds are what they are.
    """

    path: str
    default: str
    unit: str
    allowed: str
    source: str
    meaning: str


def _choices(annotation: Any) -> list[Any]:
    return [a for a in typing.get_args(annotation) if isinstance(a, str)]


def _allowed(info: Any) -> str:
    extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
    if "allowed" in extra:
        each = " each" if extra.get("entries") else ""
        return f"{extra['allowed']}{each}"
    if info.annotation is bool:
        return "`true`, `false`"
    choices = _choices(info.annotation)
    if choices:
        return ", ".join(f"`{c}`" for c in choices)
    return "text"


def _unit(info: Any) -> str:
    extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
    return str(extra.get("unit", "—"))


def _range(allowed: str, unit: str) -> str:
    """``allowed`` without the unit after the interval (``[0.01, 2] m each`` -> ``[0.01, 2]
    each``)."""
    if unit in ("-", "—"):
        return allowed
    return allowed.replace(f" {unit}", "", 1)


def _default(value: Any) -> str:
    if value is PydanticUndefined:
        return "required"
    if value is None:
        return "unset"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return f'"{value}"'
    return str(value)


def field_rows(model: type[BaseModel] = Config, prefix: str = "") -> list[tuple[str, ...]]:
    """(dotted field, default, allowed, description) of every field below ``model``."""
    rows: list[tuple[str, ...]] = []
    for name, info in model.model_fields.items():
        if name == "source_dir":
            continue
        sub = section_type(info)
        if sub is not None:
            rows += field_rows(sub, f"{prefix}{name}.")
            continue
        desc = (info.description or "").split("; allowed ")[0]
        rows.append((f"{prefix}{name}", _default(info.default), _allowed(info), desc))
    return rows


def _units(model: type[BaseModel] = Config, prefix: str = "") -> dict[str, str]:
    units: dict[str, str] = {}
    for name, info in model.model_fields.items():
        sub = section_type(info)
        if sub is not None:
            units |= _units(sub, f"{prefix}{name}.")
        else:
            units[f"{prefix}{name}"] = _unit(info)
    return units


def prototype_sources(text: str | None = None) -> dict[str, str]:
    """The comment beside every value of a configuration file, by dotted field name.

    Parameters
    ----------
    text : str, optional
        The TOML text; by default the shipped prototype (``hfwr/data/prototype.toml``).

    Returns
    -------
    dict of str to str
        ``{"geometry.span_m": "assumption: size of ...", ...}`` for every key the file sets
        (an empty comment where the line has none).
    """
    if text is None:
        text = resources.files("hfwr").joinpath("data/prototype.toml").read_text("utf-8")
    sources: dict[str, str] = {}
    section = ""
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        head = _SECTION.match(line)
        if head:
            section = head.group(1) + "."
            continue
        key = _KEY.match(line)
        if key:
            sources[section + key.group(1)] = (key.group(3) or "").strip()
    return sources


def field_docs() -> list[FieldDoc]:
    """Every field of :class:`~hfwr.config.schema.Config` with unit, range and source."""
    units = _units()
    sources = prototype_sources()
    docs = []
    for path, default, allowed, desc in field_rows():
        unit = units[path]
        source = sources.get(path, NOT_IN_PROTOTYPE) or "prototype.toml (no comment)"
        docs.append(FieldDoc(path, default, unit, _range(allowed, unit), source, desc))
    return docs


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown() -> str:
    """The reference as a Markdown document."""
    lines = [
        "# Configuration reference",
        "",
        "Generated by `python -m hfwr.config.reference` from `hfwr.config`; every value a TOML",
        "file may set, its default (the paper prototype, `src/hfwr/data/prototype.toml`), its",
        "unit, what is allowed and why, and the source of the prototype's value (the comment",
        "beside it in prototype.toml). Numbers are strict: `true` or `\"0.1\"` is not a number",
        "and `12.5` (or `12.0`) is not an integer; a TOML integer fills a number field",
        "(`span_m = 1` is 1 m). nan and inf are refused everywhere. `hfwr config check FILE`",
        "names the field, the value and the allowed range of every problem, and reads the polar",
        "table the file points at. A bound marked *assumption* is a judgement about what a",
        "flapping-wing rotor can be. Units: `-` is a pure number, `—` a choice or a text.",
        "",
        "| field | default | unit | allowed | source of the default | meaning and reason for "
        "the bounds |",
        "|---|---|---|---|---|---|",
    ]
    for row in field_docs():
        cells = (row.default, row.unit, row.allowed, row.source, row.meaning)
        lines.append(f"| `{row.path}` | " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown(), end="")
