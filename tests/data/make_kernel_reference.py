"""Write tests/data/kernel_reference.json: span_sums of the 1-D polars, bit for bit (float.hex),
on fixed inputs. Generated once with the kernel as it was before issue 13 (commit a6b5d71):

    git archive a6b5d71 src | tar -x -C /tmp/base
    PYTHONPATH=/tmp/base/src python tests/data/make_kernel_reference.py

tests/test_kernel_terms.py checks that today's kernel reproduces every number exactly.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from hfwr.config import default_config
from hfwr.physics.aero.blade_element import discretise
from hfwr.physics.aero.coefficients import (
    Polar,
    PolarTable,
    dickinson,
    linear,
    sinusoidal,
    tabulated,
)
from hfwr.physics.aero.kernel import span_sums
from hfwr.physics.kinematics import cycle_motion, stroke_phases

HERE = Path(__file__).parent


def inputs() -> dict[str, np.ndarray]:
    cfg = default_config()
    f = np.array([0.0, 7.5, 15.0, 20.0])
    mu = np.array([0.5, 0.35, 0.5, 0.62])
    s, _ = stroke_phases(mu, 6)
    mo = cycle_motion(cfg.flap, cfg.pitch, f, mu, s)
    return {
        "omega": np.array([180.0, 0.0, 95.0, 40.0]),
        "v_i": np.array([2.5, 0.8, 1.7, -0.3]),
        "beta": mo.beta,
        "beta_dot": mo.beta_dot,
        "phi": mo.phi,
    }


def table() -> PolarTable:
    a = np.radians(np.linspace(-180.0, 180.0, 73))
    return PolarTable(
        alpha=a, cl=1.5 * np.sin(2 * a) + 0.1 * np.cos(a), cd=0.3 + 2.9 * np.sin(a) ** 2
    )


def polars() -> dict[str, Polar]:
    from functools import partial

    t = table()
    return {
        "dickinson_odd": Polar("dickinson", partial(dickinson, extension="odd"), 0),
        "dickinson_raw": Polar("dickinson", partial(dickinson, extension="raw"), 1),
        "sinusoidal": Polar(
            "sinusoidal", partial(sinusoidal, cl_max=1.7, cd0=0.3, cd90=3.1), 2, (1.7, 0.3, 3.1)
        ),
        "linear": Polar("linear", partial(linear, lift_slope=5.9, cd0=0.02), 3, (5.9, 0.02)),
        "table": Polar("table", partial(tabulated, table=t), 4, table=t),
    }


def run(polar: Polar, x: dict[str, np.ndarray]) -> list[np.ndarray]:
    blade = discretise(default_config().geometry)
    return list(
        span_sums(
            blade.r,
            blade.chord,
            blade.dr,
            blade.hinge_offset,
            float(blade.n_wings),
            1.225,
            np.array([0.4, -0.2, 0.3]),
            math.radians(30.0),
            x["omega"],
            x["v_i"],
            x["beta"],
            x["beta_dot"],
            x["phi"],
            *polar.kernel_args(),
            False,
            np.empty((1, 1, 1, 1)),
        )
    )


def main() -> None:
    x = inputs()
    doc = {
        "inputs": {k: [float(v).hex() for v in a.ravel()] for k, a in x.items()},
        "shape": list(x["beta"].shape),
    }
    doc["sums"] = {
        name: [[float(v).hex() for v in a.ravel()] for a in run(p, x)]
        for name, p in polars().items()
    }
    (HERE / "kernel_reference.json").write_text(json.dumps(doc, indent=0))


if __name__ == "__main__":
    main()
