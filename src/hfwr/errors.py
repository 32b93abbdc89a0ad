"""Errors the CLI can print in one line: which field, what value, what is allowed."""

from __future__ import annotations

__all__ = ["ConfigError", "ConvergenceError", "DataError", "HfwrError", "InputError"]


class HfwrError(Exception):
    """Base class of every error hfwr raises on purpose."""


class ConfigError(HfwrError):
    """A configuration or input value is outside what the model accepts.

    ``problems`` holds one readable line per problem (field, value, allowed range).
    """

    def __init__(self, problems: list[str] | str) -> None:
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("; ".join(self.problems))


class InputError(ConfigError):
    """A command-line or API argument is invalid (same one-line contract as ConfigError)."""


class DataError(ConfigError):
    """A data file (CSV polar, bench data) is malformed: names the row and the column."""


class ConvergenceError(HfwrError):
    """A solver did not converge; carries its diagnostics."""

    def __init__(
        self, message: str, *, iterations: int = 0, residual: float = float("nan")
    ) -> None:
        self.iterations = iterations
        self.residual = residual
        super().__init__(message)
