"""Write the regression fixtures of issue 12 ("behaviour is unchanged").

Run once, on the commit *before* a refactor, from the repository root:

    .venv/bin/python tests/regression/generate.py

It stores, as JSON in this folder:

- ``sweep_{default,dc,scp}.json``: the stdout of ``hfwr sweep --power 10,15,20 --ratios
  0:1:0.1 --json`` under the default reading, ``--motor-model dc`` and the
  self-consistent-printed reading (the issue's contract);
- ``claims.json``: ``claims.json`` of ``hfwr reproduce`` (without its timings);
- ``full.json``: every variable of the Python API's sweep under ten readings, the efficiency
  targets and the gain decomposition under two, and ``hfwr point`` summaries, so that a
  refactor that moves a variable the CLI does not print is caught too.

``tests/test_regression.py`` recomputes all of them and compares (numbers within a relative
tolerance, strings and verdicts exactly). Regenerate only when a change of the numbers is
intended, and say why in the commit.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
SWEEP_ARGS = ["sweep", "--power", "10,15,20", "--ratios", "0:1:0.1", "--json"]
SCP_TOML = '[readings]\nmu_coupling = "kinematic"\nkinematics = "paper"\n'

# readings of the full fixture: dotted config updates
READINGS: dict[str, dict[str, Any]] = {
    "default": {},
    "dc": {"readings.motor_model": "dc"},
    "dc_fit_flap": {"readings.motor_model": "dc", "readings.flap_frequency": "fit"},
    "fit_load_flap": {"readings.flap_frequency": "load"},
    "scp": {"readings.mu_coupling": "kinematic", "readings.kinematics": "paper"},
    "printed_one_pass": {"readings.kinematics": "paper"},
    "no_inflow": {"readings.inflow": "none"},
    "uniform_span": {"readings.span_weighting": "uniform"},
    "recovered_inertia_dc": {"readings.motor_model": "dc", "readings.flap_inertia": "recovered"},
    "bracket": {"numerics.cold_start": "bracket"},
    "sinusoidal_polar": {"aero.polar": "sinusoidal"},
    "rest_max": {"pitch.rest_stop": "max"},
}
POWERS = [10.0, 15.0, 20.0]
RATIOS = [round(0.1 * i, 10) for i in range(11)]
POINTS = [(15.0, 0.7), (15.0, 0.0), (10.0, 1.0), (25.0, 0.3)]


def run_cli(args: list[str], cwd: Path | None = None) -> str:
    """stdout of ``hfwr ARGS`` in a subprocess (the real entry point)."""
    cmd = [sys.executable, "-c", "from hfwr.cli import main; main()", *args]
    res = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=cwd)
    return res.stdout


def cli_sweeps() -> dict[str, Any]:
    """The issue's three sweep outputs, parsed."""
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp:
        scp = Path(tmp) / "scp.toml"
        scp.write_text(SCP_TOML)
        out["default"] = json.loads(run_cli(SWEEP_ARGS))
        out["dc"] = json.loads(run_cli([*SWEEP_ARGS, "--motor-model", "dc"]))
        out["scp"] = json.loads(run_cli([*SWEEP_ARGS, "--config", str(scp)]))
    return out


def claims() -> dict[str, Any]:
    """claims.json of ``hfwr reproduce``, without its timings."""
    with tempfile.TemporaryDirectory() as tmp:
        run_cli(["reproduce", "--out", tmp, "--quiet"])
        doc = json.loads((Path(tmp) / "claims.json").read_text())
    doc.pop("timing_s", None)
    return dict(doc)


def _jsonable(values: Any) -> Any:
    import numpy as np

    a = np.asarray(values)
    if a.dtype.kind == "f":
        return [None if not np.isfinite(x) else float(x) for x in a.ravel()]
    if a.dtype.kind == "b":
        return [bool(x) for x in a.ravel()]
    if a.dtype.kind in "iu":
        return [int(x) for x in a.ravel()]
    return [str(x) for x in a.ravel()]


def full() -> dict[str, Any]:
    """Every sweep variable under each reading, efficiency, decomposition and points."""
    import hfwr
    from hfwr.analysis import decompose_gain

    base = hfwr.load_config()
    out: dict[str, Any] = {"sweeps": {}, "efficiency": {}, "decomposition": {}, "points": {}}
    for name, updates in READINGS.items():
        cfg = base.with_updates(updates)
        ds = hfwr.sweep(cfg, powers=POWERS, ratios=RATIOS)
        out["sweeps"][name] = {k: _jsonable(ds[k].values) for k in sorted(ds.data_vars)}
        out["points"][name] = [
            {
                k: v
                for k, v in hfwr.operating_point(cfg, p, r).summary().items()
                if not isinstance(v, (list, dict))
            }
            for p, r in POINTS
        ]
    for name in ("default", "dc"):
        cfg = base.with_updates(READINGS[name])
        eff = hfwr.efficiency(cfg)
        out["efficiency"][name] = eff.targets
        out["decomposition"][name] = decompose_gain(cfg, eff=eff)
    return out


def main() -> None:
    (HERE / "sweeps.json").write_text(json.dumps(cli_sweeps(), indent=1, sort_keys=True))
    (HERE / "claims.json").write_text(json.dumps(claims(), indent=1, sort_keys=True))
    (HERE / "full.json").write_text(json.dumps(full(), indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
