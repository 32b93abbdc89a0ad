"""The command line's start and its help: light commands import nothing heavy (issue 12 item 6),
every help text shows its units in brackets as written (issue 18 item 5), --version and
--quiet everywhere (issue 18 item 7)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

from hfwr import cli

SRC = Path(__file__).resolve().parents[1] / "src"
runner = CliRunner()

HEAVY = ("xarray", "matplotlib", "numba", "dask", "scipy.stats", "hfwr.calibrate")
"""What a light command must not import (issue 12's list)."""
MODEL = ("scipy", "hfwr.point", "hfwr.analysis", "hfwr.physics.kinematics", "hfwr.physics.aero")
"""The model and the solvers: not needed to split a power or to read a configuration."""

# Runs a command through the installed console-script entry point (hfwr.cli:main if the
# distribution is not installed) with sys.argv set, and reports which modules were loaded.
_PROBE = """
import json, sys
from importlib.metadata import entry_points
sys.argv = ["hfwr", *json.loads(sys.argv[1])]
found = [e for e in entry_points(group="console_scripts") if e.name == "hfwr"]
if found:
    main = found[0].load()
else:
    from hfwr.cli import main
try:
    main()
    code = 0
except SystemExit as exc:
    code = exc.code or 0
sys.stdout.flush()
print("\\nPROBE " + json.dumps({"code": code, "modules": sorted(sys.modules)}), file=sys.stderr)
"""


def _probe(args: list[str]) -> tuple[int, set[str], str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(SRC), env.get("PYTHONPATH")]))
    proc = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps(args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    line = next(ln for ln in proc.stderr.splitlines() if ln.startswith("PROBE "))
    report = json.loads(line.removeprefix("PROBE "))
    return report["code"], set(report["modules"]), proc.stdout


def _loaded(modules: set[str], names: tuple[str, ...]) -> list[str]:
    return [n for n in names if n in modules or any(m.startswith(n + ".") for m in modules)]


LIGHT_COMMANDS = {
    "power": ["power", "--power", "15", "--ratio", "0.5", "--json"],
    "config show": ["config", "show"],
    "config check": ["config", "check"],
    "--help": ["--help"],
}


@pytest.mark.parametrize("args", LIGHT_COMMANDS.values(), ids=LIGHT_COMMANDS.keys())
def test_light_commands_import_nothing_heavy(args: list[str]) -> None:
    code, modules, stdout = _probe(args)
    assert code == 0, stdout
    assert stdout.strip()
    assert _loaded(modules, HEAVY) == []
    assert _loaded(modules, MODEL) == []


def test_power_json_through_the_probe_is_the_answer() -> None:
    _, _, stdout = _probe(LIGHT_COMMANDS["power"])
    out = json.loads(stdout)
    assert out["power_w"] == 15.0 and out["feasible"] is True


def test_help_loads_neither_numpy_nor_the_configuration() -> None:
    _, modules, _ = _probe(["--help"])
    assert _loaded(modules, ("numpy", "pydantic", "hfwr.config", "rich")) == []


def test_a_model_command_still_loads_the_model() -> None:
    """The probe can fail: point does import the model."""
    code, modules, _ = _probe(["point", "--power", "15", "--ratio", "0.5", "--json"])
    assert code == 0
    assert _loaded(modules, ("hfwr.point", "numba")) == ["hfwr.point", "numba"]


# --------------------------------------------------------------------------- --version


def test_version_is_the_package_version() -> None:
    from importlib.metadata import version

    result = runner.invoke(cli.app, ["--version"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.strip() == f"hfwr {version('hfwr')}"
    code, _, stdout = _probe(["--version"])
    assert code == 0 and stdout.strip() == result.stdout.strip()


# --------------------------------------------------------------------------- help texts


def _commands() -> Iterator[tuple[list[str], Any]]:
    """Every (path, click command) of the tree, the root included."""
    root = typer.main.get_command(cli.app)

    def walk(path: list[str], cmd: Any) -> Iterator[tuple[list[str], Any]]:
        yield path, cmd
        for name, sub in getattr(cmd, "commands", {}).items():
            yield from walk([*path, name], sub)

    yield from walk([], root)


COMMANDS = list(_commands())
LEAVES = [(path, cmd) for path, cmd in COMMANDS if not hasattr(cmd, "commands")]

UNITS = {
    "--power": "[W]",
    "--lift": "[g]",
    "--omega": "[rad/s]",
    "--frequency": "[Hz]",
    "--throttle": "[%]",
    "--load-torque": "[N m]",
}
"""Options that carry a physical quantity, and the unit their help must show."""


def _help(path: list[str]) -> str:
    result = runner.invoke(cli.app, [*path, "--help"])
    assert result.exit_code == 0, (path, result.stderr)
    return result.stdout


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_the_tree_has_every_command() -> None:
    names = {" ".join(p) for p, _ in COMMANDS}
    assert {"power", "point", "sweep", "motor", "efficiency", "reproduce", "kinematics"} <= names
    assert {"config show", "config check", "calibrate motor", "calibrate model"} <= names


@pytest.mark.parametrize("path,cmd", COMMANDS, ids=[" ".join(p) or "hfwr" for p, _ in COMMANDS])
def test_help_shows_brackets_as_written(path: list[str], cmd: Any) -> None:
    page = _help(path)
    flat = _flat(page)
    assert "()" not in page, page
    assert "``" not in page, page
    assert not re.search(r"\s\.(\s|$)", page), page  # "Speed at the gear output ."
    texts = [cmd.help or ""] + [p.help or "" for p in cmd.params]
    for text in texts:
        for bracket in re.findall(r"\[[^\[\]]*\]", text):
            assert _flat(bracket) in flat, (path, bracket)


def test_help_shows_the_units_that_vanished() -> None:
    """The three cases of issue 18 item 5, as written."""
    assert "Design-grid TOML ([grid], [montecarlo])" in _flat(_help(["sweep"]))
    assert "Speed at the gear output [rad/s]" in _flat(_help(["motor"]))
    assert "into [motor]" in _flat(_help(["calibrate", "motor"]))
    assert "[W]" in _help([])  # the root help says how units are written


@pytest.mark.parametrize("option,unit", UNITS.items())
def test_every_option_with_a_unit_shows_it(option: str, unit: str) -> None:
    having = [
        (path, p) for path, cmd in LEAVES for p in cmd.params if option in getattr(p, "opts", [])
    ]
    assert having, option
    for path, param in having:
        assert unit in (param.help or ""), (path, option)
        assert unit in _flat(_help(path)), (path, option)


@pytest.mark.parametrize("path,cmd", LEAVES, ids=[" ".join(p) for p, _ in LEAVES])
def test_every_command_takes_quiet_and_json(path: list[str], cmd: Any) -> None:
    opts = {o for p in cmd.params for o in getattr(p, "opts", [])}
    assert {"--quiet", "-q", "--json"} <= opts, path


def test_defaults_written_as_text_match_the_analysis() -> None:
    """Option defaults kept as text so the app builds without the model."""
    from hfwr.analysis.grid import DEFAULT_LIFTS, DEFAULT_POWERS
    from hfwr.calibrate import PARAMETERS
    from hfwr.cli.calibrate import FIT_PARAMETERS
    from hfwr.cli.efficiency_cmd import DEFAULT_LIFTS_TEXT
    from hfwr.cli.sweep_cmd import DEFAULT_POWERS_TEXT
    from hfwr.ranges import parse_range

    assert parse_range(DEFAULT_POWERS_TEXT, "p") == list(DEFAULT_POWERS)
    assert parse_range(DEFAULT_LIFTS_TEXT, "l") == list(DEFAULT_LIFTS)
    assert FIT_PARAMETERS == tuple(PARAMETERS)


@pytest.mark.parametrize(
    "text", ["10,15,20", "0:1:0.1", "0:1:0.25", "5:30:0.5", "10,", "15", "0:0.3:0.1", "1e1,2e1"]
)
def test_parse_range_is_the_analysis_one(text: str) -> None:
    """hfwr.ranges.parse_range (light) and hfwr.analysis.sweeps.parse_range agree."""
    from hfwr.analysis.grid import parse_range as analysis_parse_range
    from hfwr.ranges import parse_range

    assert parse_range(text, "x") == analysis_parse_range(text, "x")


@pytest.mark.parametrize("text", ["abc", "1:0:0.1", "0:1", "0:1:0", "nan", ",", "0:inf:1"])
def test_parse_range_rejects_with_one_line(text: str) -> None:
    from hfwr.errors import InputError
    from hfwr.ranges import parse_range

    with pytest.raises(InputError, match="--x"):
        parse_range(text, "--x")
