"""The whole configuration: :class:`Config`, one section per part of the model."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field, field_validator

from hfwr.config.air import MAX_PATH_CHARS, Aero, Environment, check_text
from hfwr.config.dynamics import Dynamics  # issue 14 hook
from hfwr.config.motors import DCMotors, Motors
from hfwr.config.sections import STRICT, Flap, Geometry, Pitch
from hfwr.config.solving import Cycle, Numerics, Readings
from hfwr.errors import ConfigError

__all__ = ["MAX_NAME_CHARS", "Config"]

MAX_NAME_CHARS = 200
"""Longest ``name`` (a label in tables, file attributes and the report)."""


class Config(BaseModel):
    """The whole effective configuration (units in field names or descriptions)."""

    model_config = STRICT
    name: str = Field(
        "prototype",
        description=f"label carried into outputs (at most {MAX_NAME_CHARS} characters, one line)",
    )
    geometry: Geometry = Geometry()
    flap: Flap = Flap()
    pitch: Pitch = Pitch()
    motors: Motors = Motors()
    aero: Aero = Aero()
    motor: DCMotors = DCMotors()
    environment: Environment = Environment()
    readings: Readings = Readings()
    cycle: Cycle = Cycle()
    numerics: Numerics = Numerics()
    dynamics: Dynamics = Dynamics()  # issue 14 hook: readings.wing_dynamics = "simulated"
    source_dir: str | None = Field(
        None, description="folder relative paths in the file are resolved against"
    )

    @field_validator("name")
    @classmethod
    def _name_text(cls, value: str) -> str:
        checked = check_text(value, MAX_NAME_CHARS)
        assert checked is not None
        return checked

    @field_validator("source_dir")
    @classmethod
    def _dir_text(cls, value: str | None) -> str | None:
        return check_text(value, MAX_PATH_CHARS)

    def with_updates(self, updates: dict[str, Any]) -> Config:
        """A validated copy with dotted-key updates, e.g. ``{"readings.mu_coupling": "weight"}``."""
        from hfwr.config.loading import validate_config

        data = self.model_dump()
        for key, value in updates.items():
            node = data
            parts = key.split(".")
            for part in parts[:-1]:
                if part not in node or not isinstance(node[part], dict):
                    raise ConfigError(f"{key}: no such configuration field")
                node = node[part]
            if parts[-1] not in node:
                raise ConfigError(f"{key}: no such configuration field")
            node[parts[-1]] = value
        return validate_config(data)

    def resolve_path(self, path: str) -> Path:
        """A path from the file, relative to the file's folder."""
        p = Path(path)
        if not p.is_absolute() and self.source_dir:
            p = Path(self.source_dir) / p
        return p
