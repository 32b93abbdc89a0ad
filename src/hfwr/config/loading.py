"""Reading configuration files: safely, or one :class:`~hfwr.errors.ConfigError` line.

A configuration file must be a regular file of at most :data:`MAX_CONFIG_BYTES`, UTF-8 text (a
byte-order mark is accepted), valid TOML, and nested at most :data:`MAX_DEPTH` levels. Anything
else (a folder, a device, a pipe, a binary or huge file, TOML nested thousands deep) is refused
with one line naming the file and, for text problems, the line and column; the file's content
is never quoted (tomllib's few messages that quote a character or key are reworded).
"""

from __future__ import annotations

import os
import re
import stat
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from hfwr.config.messages import format_errors
from hfwr.config.schema import Config
from hfwr.errors import ConfigError

__all__ = [
    "MAX_CONFIG_BYTES",
    "MAX_DEPTH",
    "PROTOTYPE",
    "default_config",
    "load_config",
    "parse_config_text",
    "read_config_data",
    "read_text_file",
    "validate_config",
]

MAX_CONFIG_BYTES = 1 << 20
"""Largest configuration file read [bytes] (1 MiB; the prototype is 4 KB)."""

MAX_DEPTH = 8
"""Deepest nesting of tables and arrays accepted (a configuration needs 3:
``geometry.chord_table.r_frac``)."""

PROTOTYPE = "prototype.toml"
"""How the shipped prototype is named in messages."""

# tomllib messages that quote the file's text, reworded without it
_QUOTING = (
    (re.compile(r"^Found invalid character .*"), "invalid character"),
    (re.compile(r"^Illegal character .*"), "illegal character (a control character)"),
    (re.compile(r"^Cannot declare .* twice$"), "a table or key declared twice"),
    (re.compile(r"^Cannot mutate immutable namespace .*"), "a key redefines an inline value"),
    (re.compile(r"^Cannot redefine namespace .*"), "a key redefines a table"),
    (re.compile(r"^Duplicate inline table key .*"), "a key repeated in an inline table"),
)
_POSITION = re.compile(r"^(?P<msg>.*) \(at (?P<where>line \d+, column \d+|end of document)\)$")


def read_text_file(path: Path, what: str, max_bytes: int) -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes``, or a ConfigError line.

    ``what`` names the file's role in messages ("configuration file", "polar table file").
    Folders, devices, pipes and sockets are refused before opening (a FIFO would block, a
    device may never end); the file is then opened non-blocking and checked again.
    """
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such {what}") from None
    except (OSError, ValueError) as err:  # ValueError: a NUL byte in the path
        raise ConfigError(f"{path}: cannot read the {what} ({_reason(err)})") from None
    if stat.S_ISDIR(st.st_mode):
        raise ConfigError(f"{path}: not a file but a folder (a {what} is expected)")
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(
            f"{path}: not a regular file but a device, pipe or socket (a {what} is expected)"
        )
    limit = f"at most {max_bytes} bytes ({max_bytes >> 10} KiB) are read"
    if st.st_size > max_bytes:
        raise ConfigError(f"{path}: {st.st_size} bytes, too large for a {what}; {limit}")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        # non-blocking: should the path have turned into a pipe since the stat, do not hang
        with os.fdopen(os.open(path, flags), "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                raise ConfigError(f"{path}: not a regular file (a {what} is expected)")
            data = fh.read(max_bytes + 1)
    except OSError as err:
        raise ConfigError(f"{path}: cannot read the {what} ({_reason(err)})") from None
    if len(data) > max_bytes:
        raise ConfigError(f"{path}: too large for a {what}; {limit}")
    return decode_utf8(data, f"{path}", what)


def _reason(err: Exception) -> str:
    return (err.strerror if isinstance(err, OSError) and err.strerror else str(err)).lower()


def decode_utf8(data: bytes, where: str, what: str) -> str:
    """``data`` decoded as UTF-8 (a leading byte-order mark dropped), or a ConfigError naming
    the line and column of the first NUL byte (binary data) or byte that is not UTF-8."""
    bad, kind = data.find(b"\0"), "binary data (a NUL byte)"
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        if not 0 <= bad < err.start:
            bad, kind = err.start, "not UTF-8 text"
    else:
        if bad < 0:
            return text.removeprefix("\ufeff")
    line = data.count(b"\n", 0, bad) + 1
    column = bad - (data.rfind(b"\n", 0, bad) + 1) + 1
    raise ConfigError(f"{where}: line {line}, column {column}: {kind}; a {what} must be UTF-8 text")


def _toml_message(err: tomllib.TOMLDecodeError) -> str:
    text = str(err)
    m = _POSITION.match(text)
    msg, where = (m["msg"], m["where"]) if m else (text, "")
    for pattern, plain in _QUOTING:
        if pattern.match(msg):
            msg = plain
            break
    return f"{where}: {msg}" if where else msg


def _depth_problem(data: dict[str, Any]) -> str | None:
    """The dotted path of the first value nested deeper than :data:`MAX_DEPTH`, if any."""
    stack: list[tuple[Any, str, int]] = [(data, "", 0)]
    while stack:
        node, path, depth = stack.pop()
        if depth > MAX_DEPTH:
            return path
        if isinstance(node, dict):
            stack.extend((v, f"{path}.{k}" if path else str(k), depth + 1) for k, v in node.items())
        elif isinstance(node, list):
            stack.extend((v, f"{path}[{i}]", depth + 1) for i, v in enumerate(node))
    return None


def parse_config_text(text: str, where: str) -> dict[str, Any]:
    """TOML ``text`` of the file ``where`` as a dict, or one ConfigError line."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{where}: malformed TOML: {_toml_message(err)}") from None
    except RecursionError:
        raise ConfigError(
            f"{where}: malformed TOML: arrays or inline tables nested too deeply "
            f"(a configuration needs at most {MAX_DEPTH} levels)"
        ) from None
    except ValueError:  # int() of more than sys.get_int_max_str_digits() digits
        raise ConfigError(f"{where}: malformed TOML: a number with too many digits") from None
    deep = _depth_problem(data)
    if deep is not None:
        cut = deep if len(deep) <= 60 else deep[:59] + "…"
        raise ConfigError(
            f"{where}: {cut}: nested more than {MAX_DEPTH} levels deep "
            "(a configuration needs at most 3)"
        )
    return data


def read_config_data(path: str | Path | None) -> tuple[dict[str, Any], str]:
    """The parsed TOML of a configuration file (``None``: the shipped prototype) and the name
    used for it in messages. ``source_dir`` is set to the file's folder unless the file sets it.
    """
    if path is None:
        text = resources.files("hfwr").joinpath("data/prototype.toml").read_text("utf-8")
        return parse_config_text(text, PROTOTYPE), PROTOTYPE
    p = Path(path)
    data = parse_config_text(read_text_file(p, "configuration file", MAX_CONFIG_BYTES), str(p))
    data.setdefault("source_dir", str(p.resolve().parent))
    return data, str(p)


def validate_config(data: dict[str, Any]) -> Config:
    """Validate a dict as a Config; raise ConfigError with one line per problem."""
    if not isinstance(data, dict):
        raise ConfigError(f"config: must be a table of sections, got {type(data).__name__}")
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_errors(err, Config)) from None


def load_config(path: str | Path | None = None) -> Config:
    """Load and validate a TOML configuration; ``None`` loads the shipped prototype.

    Raises
    ------
    ConfigError
        One line per problem: the file cannot be read (missing, a folder or device, larger
        than :data:`MAX_CONFIG_BYTES`, not UTF-8), is not TOML (line and column), or a field is
        unknown or out of its range (the field, the value and the allowed range).
    """
    data, _where = read_config_data(path)
    return validate_config(data)


def default_config() -> Config:
    """The paper's prototype (``hfwr/data/prototype.toml``)."""
    return load_config(None)
