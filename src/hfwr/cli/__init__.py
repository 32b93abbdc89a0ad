"""The ``hfwr`` command line: configuration, power split, kinematics, operating points, sweeps,
the DC motor, constant-lift efficiency, the paper's reproduction, and calibration.

One module per command group (``power_cmd``, ``kinematics_cmd``, ``point_cmd``, ``sweep_cmd``,
``motor_cmd``, ``efficiency_cmd``, ``reproduce_cmd``, ``config_cmd``, ``calibrate``), the root
app in :mod:`hfwr.cli.app`, and one renderer (:mod:`hfwr.cli.render`) for what every command
prints: a table, JSON (``--json``) or the "wrote" lines.

Every command takes ``--config FILE`` (default: the shipped prototype), ``--json`` and
``--quiet``. Inputs and outputs use degrees and grams where the names say so (``beta_deg``,
``lift_g``); the models underneath are SI. Exit status: 0 on success (an infeasible operating
point is a valid answer), 2 for bad input (an :class:`hfwr.errors.ConfigError`, or a usage
error) with one line on stderr and no traceback, 1 for any other
:class:`hfwr.errors.HfwrError` or a file that cannot be written. JSON never holds NaN:
undefined values are ``null``.
"""

from __future__ import annotations

from hfwr.cli.app import app, main

__all__ = ["app", "main"]
