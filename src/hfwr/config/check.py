"""``hfwr config check``: a configuration and what it points at, as problems and notes.

:func:`check_file` validates the file as :func:`hfwr.config.load_config` does, then reads what
the configuration refers to (with ``aero.polar = "table"``, the polar table through
:func:`hfwr.physics.aero.polar_table.load_polar_table`), and adds notes a user should know
(an empty file means "every field at its default"; a table file that is set but not used).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hfwr.config.loading import read_config_data, validate_config
from hfwr.config.schema import Config
from hfwr.errors import ConfigError

__all__ = ["CheckResult", "check_file"]


@dataclass(frozen=True)
class CheckResult:
    """What ``config check`` found.

    Attributes
    ----------
    file : str
        The file as named in messages (``prototype.toml`` for the shipped one).
    problems : list of str
        One line per problem, each naming the field (or the file, line and column); empty
        when the configuration is usable.
    notes : list of str
        Remarks that are not problems (one line each).
    config : Config or None
        The validated configuration, if the file validated.
    """

    file: str
    problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    config: Config | None = field(default=None, repr=False, compare=False)

    @property
    def ok(self) -> bool:
        """No problems."""
        return not self.problems

    def as_dict(self) -> dict[str, Any]:
        """``{"file", "ok", "problems", "notes"}`` for ``config check --json``."""
        return {
            "file": self.file,
            "ok": self.ok,
            "problems": list(self.problems),
            "notes": list(self.notes),
        }


def _settings(data: dict[str, Any]) -> int:
    """How many values the file sets (``source_dir`` added by the loader not counted)."""
    stack: list[Any] = [{k: v for k, v in data.items() if k != "source_dir"}]
    n = 0
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            stack.extend(node.values())
        else:
            n += 1
    return n


def _check_references(cfg: Config) -> tuple[list[str], list[str]]:
    """Problems and notes of the files the configuration points at."""
    aero = cfg.aero
    if not aero.table_file:
        return [], []
    path = cfg.resolve_path(aero.table_file)
    if aero.polar != "table":
        return [], [f"aero.table_file is not read: aero.polar = {aero.polar!r}"]
    from hfwr.physics.aero.polar_table import load_polar_table

    try:
        table = load_polar_table(path)
    except ConfigError as err:
        return [f"aero.table_file: {line}" for line in err.problems], []
    return [], [f"aero.table_file: {path}: {table.alpha.size} angles read"]


def check_file(path: str | Path | None = None) -> CheckResult:
    """Check a configuration file (``None``: the shipped prototype) and the files it names.

    Parameters
    ----------
    path : str or Path, optional
        The TOML file.

    Returns
    -------
    CheckResult
        ``problems`` (one line each: the file cannot be read or parsed, a field is unknown or
        outside its range, the polar table is missing or malformed) and ``notes`` (an empty
        file: every field takes its default; a table file set but not used).
    """
    where = str(path) if path is not None else "prototype.toml"
    try:
        data, where = read_config_data(path)
        cfg = validate_config(data)
    except ConfigError as err:
        return CheckResult(where, list(err.problems))
    notes: list[str] = []
    if _settings(data) == 0:
        notes.append(
            f"{where} sets no values: every field takes its default, the paper prototype's value "
            "(see 'hfwr config show')"
        )
    problems, more = _check_references(cfg)
    return CheckResult(where, problems, notes + more, cfg)
