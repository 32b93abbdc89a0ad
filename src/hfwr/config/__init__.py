"""Validated configuration: pydantic models loaded from TOML.

This is the one place that validates input. Angles are given in degrees in the file
(fields ending ``_deg``) and exposed in radians through properties; every other quantity is SI.
The paper's prototype ships as ``hfwr/data/prototype.toml`` and is the default everywhere.

Every numeric field is strict (a boolean or a string is not a number, a fraction not an
integer), finite and inside a range its description justifies; a file that cannot be read,
is not UTF-8 TOML or is absurdly large or deep is refused with one line naming it
(:func:`load_config`). :func:`check_file` also reads what the configuration points at (the
polar table) for ``hfwr config check``.

Modules: :mod:`~hfwr.config.fields` (strict bounded field types), :mod:`~hfwr.config.sections`
(geometry, flap, pitch), :mod:`~hfwr.config.motors`, :mod:`~hfwr.config.air` (aero,
environment), :mod:`~hfwr.config.solving` (readings, cycle, numerics),
:mod:`~hfwr.config.schema` (:class:`Config`), :mod:`~hfwr.config.messages` (one line per
problem), :mod:`~hfwr.config.loading` (files), :mod:`~hfwr.config.check` (``config check``).
"""

from __future__ import annotations

from hfwr.config.air import Aero, Environment
from hfwr.config.check import CheckResult, check_file
from hfwr.config.dynamics import Dynamics  # issue 14 hook
from hfwr.config.fields import Range
from hfwr.config.loading import (
    MAX_CONFIG_BYTES,
    MAX_DEPTH,
    default_config,
    load_config,
    read_config_data,
    validate_config,
)
from hfwr.config.motors import DCMotors, Motors
from hfwr.config.schema import Config
from hfwr.config.sections import ChordTable, Flap, Geometry, Pitch
from hfwr.config.solving import Cycle, Numerics, Readings

__all__ = [
    "MAX_CONFIG_BYTES",
    "MAX_DEPTH",
    "Aero",
    "CheckResult",
    "ChordTable",
    "Config",
    "Cycle",
    "DCMotors",
    "Dynamics",
    "Environment",
    "Flap",
    "Geometry",
    "Motors",
    "Numerics",
    "Pitch",
    "Range",
    "Readings",
    "check_file",
    "default_config",
    "load_config",
    "read_config_data",
    "validate_config",
]
