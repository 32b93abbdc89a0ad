"""One registry per reading family: the ``[readings]`` string -> the strategy class."""

from __future__ import annotations

from typing import Generic, TypeVar

from hfwr.errors import ConfigError

__all__ = ["Registry"]

T = TypeVar("T")


class Registry(Generic[T]):
    """The strategies of one ``[readings]`` field (``field``, e.g. "readings.inflow"), by name.

    Adding a reading is one class and one entry here; :func:`hfwr.readings.build_model`
    resolves the configured name once.
    """

    def __init__(self, field: str, entries: dict[str, type[T]]) -> None:
        self.field = field
        self._entries = dict(entries)

    @property
    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self._entries)

    def get(self, name: str) -> type[T]:
        """The strategy class registered as ``name``; ConfigError naming the allowed ones."""
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            allowed = ", ".join(repr(n) for n in self._entries)
            raise ConfigError(f"{self.field} = {name!r}: must be one of {allowed}") from None
