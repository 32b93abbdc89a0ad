"""The root ``hfwr`` app: every command group registered, ``--version``, and one-line errors.

Building the app imports the command modules, which import only typer and the small modules
of :mod:`hfwr.cli`; each command imports the model inside its body. So ``hfwr --help``,
``hfwr config ...`` and ``hfwr power`` start without loading the aerodynamic model, xarray,
matplotlib, numba or the calibration code.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Sequence
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from hfwr.cli import (
    compare_cmd,
    efficiency_cmd,
    explore_cmd,
    kinematics_cmd,
    motor_cmd,
    optimize_cmd,
    point_cmd,
    power_cmd,
    report_cmd,
    reproduce_cmd,
    sensitivity_cmd,
    simulate_cmd,  # issue 14 hook
    sweep_cmd,
)
from hfwr.cli.calibrate import calibrate_app
from hfwr.cli.config_cmd import config_app
from hfwr.cli.options import echo_error, error_exit_code, error_text, new_typer
from hfwr.errors import HfwrError

__all__ = ["app", "main", "package_version"]


def _click_exception_class() -> type[Exception]:
    """click's ClickException, whether typer vendors click or depends on it."""
    for cls in typer.BadParameter.__mro__:
        if cls.__name__ == "ClickException":
            return cls
    raise ImportError("typer.BadParameter does not derive from ClickException")


_ClickException = _click_exception_class()


class OneLineErrors(TyperGroup):
    """The root command: turns hfwr errors and usage errors into one line on stderr.

    Used both by the console script and by ``typer.testing.CliRunner``, so tests see exactly
    what a user sees.
    """

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        windows_expand_args: bool = True,
        **extra: Any,
    ) -> Any:
        def run() -> Any:
            return super(OneLineErrors, self).main(
                args=args,
                prog_name=prog_name,
                complete_var=complete_var,
                standalone_mode=False,
                windows_expand_args=windows_expand_args,
                **extra,
            )

        if not standalone_mode:
            return run()
        with warnings.catch_warnings(record=True) as caught:
            code = self._run_one_line(run)
        if code == 0:  # an error is one line: the warnings on the way to it are dropped
            for w in caught:
                warnings.showwarning(w.message, w.category, w.filename, w.lineno)
        sys.exit(code)

    @staticmethod
    def _run_one_line(run: Any) -> int:
        """Run the command; its exit status, hfwr and usage errors printed as one line."""
        try:
            rv = run()
        except HfwrError as err:
            echo_error(error_text(err))
            return error_exit_code(err)
        except _ClickException as err:
            return _usage_error(err)
        except typer.Abort:
            echo_error("aborted")
            return 1
        except OSError as err:
            echo_error(str(err))
            return 1
        return rv if isinstance(rv, int) else 0


def _usage_error(err: Exception) -> int:
    """Print a click usage error as one line (the help itself for a bare group); its code."""
    code = int(getattr(err, "exit_code", 2))
    if type(err).__name__ == "NoArgsIsHelpError":  # the help is the message
        text = err.format_message()  # type: ignore[attr-defined]
        if text:
            typer.echo(text)
        return code
    ctx = getattr(err, "ctx", None)
    hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
    echo_error(err.format_message() + hint)  # type: ignore[attr-defined]
    return code


def package_version() -> str:
    """The installed distribution's version, else :data:`hfwr.__version__`."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("hfwr")
    except PackageNotFoundError:
        from hfwr import __version__

        return __version__


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"hfwr {package_version()}")
        raise typer.Exit()


app = new_typer(
    cls=OneLineErrors,
    add_completion=False,
    pretty_exceptions_show_locals=False,
    help="Model of the Hybrid Flapping Wing Rotor (power split, kinematics, operating points, "
    "hybrid-ratio sweeps). Units: SI, angles in degrees, lift in grams-force; each option "
    "gives its unit in brackets, e.g. [W].",
)
"""The root ``hfwr`` typer app: every command and command group, ``--version``."""


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            callback=_print_version,
            is_eager=True,
            help="Print the version and exit.",
        ),
    ] = False,
) -> None:
    """The options before the command."""


for _command in (
    power_cmd.power,
    kinematics_cmd.kinematics,
    point_cmd.point,
    sweep_cmd.sweep,
    motor_cmd.motor,
    efficiency_cmd.efficiency,
    reproduce_cmd.reproduce,
    optimize_cmd.optimize,
    sensitivity_cmd.sensitivity,
    explore_cmd.explore,
    report_cmd.report,
    compare_cmd.compare,
    simulate_cmd.simulate,  # issue 14 hook
):
    app.command()(_command)
app.add_typer(config_app, name="config")
app.add_typer(calibrate_app, name="calibrate")


def main() -> None:
    """Entry point of the ``hfwr`` console script."""
    app(prog_name="hfwr")
