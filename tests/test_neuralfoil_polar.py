"""The NeuralFoil polar (hfwr.physics.aero.neuralfoil_polar): the table against NeuralFoil
itself at and between its nodes, against laminar flat-plate theory, the blend, the disk cache
(a second run does not import NeuralFoil) and no network use.

One small table (flat plate, Re 1e4..3e4) is built per test process into a temporary cache and
shared by the tests here; only the subprocess tests import NeuralFoil again.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from hfwr.config import Aero
from hfwr.errors import ConfigError
from hfwr.physics.aero.coefficients import make_polar
from hfwr.physics.aero.neuralfoil_polar import (
    ALPHA_NEURALFOIL_MAX_DEG,
    NeuralFoilRequest,
    alpha_grid,
    blend_table,
    neuralfoil_raw,
    neuralfoil_table,
    reynolds_grid,
)
from hfwr.physics.aero.post_stall import flat_plate as post_stall
from hfwr.physics.aero.reynolds_table import CODE_TABLE_RE, PolarTableRe, tabulated_re
from hfwr.physics.aero.sections import cambered_plate, flat_plate

RE_MIN, RE_MAX = 1e4, 3e4


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("polars")


@pytest.fixture(scope="module")
def request_flat() -> NeuralFoilRequest:
    return NeuralFoilRequest(coordinates=flat_plate(), label="flat_plate", re_min=RE_MIN,
                             re_max=RE_MAX)  # fmt: skip


@pytest.fixture(scope="module")
def table(request_flat: NeuralFoilRequest, cache: Path) -> PolarTableRe:
    return neuralfoil_table(request_flat, cache=cache)


def _neuralfoil(coords: np.ndarray, alpha_deg: np.ndarray, re: np.ndarray) -> dict:
    import aerosandbox as asb
    import neuralfoil as nf

    out = nf.get_aero_from_airfoil(asb.Airfoil(coordinates=coords), alpha=alpha_deg, Re=re,
                                   model_size="xlarge")  # fmt: skip
    return {k: np.asarray(v) for k, v in out.items()}


def test_the_grid(table: PolarTableRe):
    alpha, nf_alpha = alpha_grid()
    assert alpha[0] == -180.0 and alpha[-1] == 180.0 and np.allclose(np.diff(alpha), 0.25)
    assert nf_alpha[0] == -ALPHA_NEURALFOIL_MAX_DEG and nf_alpha[-1] == ALPHA_NEURALFOIL_MAX_DEG
    re = reynolds_grid(1e3, 1e5)
    assert re[0] == pytest.approx(1e3) and re[-1] == pytest.approx(1e5) and re.size == 49
    assert table.cl.shape == (reynolds_grid(RE_MIN, RE_MAX).size, alpha.size)


def test_table_reproduces_neuralfoil_at_its_own_nodes(table: PolarTableRe):
    """Where the blend weight is 1 the table holds NeuralFoil's values: interpolating at a node
    gives NeuralFoil's own answer there, from a separate call, within 1e-9."""
    j, i = np.nonzero(table.weight == 1.0)
    pick = np.arange(0, j.size, 17)
    j, i = j[pick], i[pick]
    a_deg, re = np.degrees(table.alpha[i]), table.re[j]
    want = _neuralfoil(flat_plate(), a_deg, re)
    cl, cd = tabulated_re(table.alpha[i], re, table)
    assert cl == pytest.approx(want["CL"], abs=1e-9)
    assert cd == pytest.approx(want["CD"], abs=1e-9)


def test_table_between_its_nodes_is_within_the_stated_tolerance(table: PolarTableRe):
    """Worst case, at cell centres (midway in alpha and in ln Re), |alpha| <= 15 deg: |dC_L| <=
    0.025 and |dC_D| / C_D <= 3 % for the flat plate (docs/model.md: 0.021 and 2.7 % over
    Re 1e3..3e5)."""
    a = np.degrees(table.alpha)
    am = 0.5 * (a[1:] + a[:-1])
    am = am[np.abs(am) <= 15.0]
    lm = np.exp(0.5 * (np.log(table.re[1:]) + np.log(table.re[:-1])))
    aa, rr = np.meshgrid(am, lm)
    want = _neuralfoil(flat_plate(), aa.ravel(), rr.ravel())
    cl, cd = tabulated_re(np.radians(aa.ravel()), rr.ravel(), table)
    assert np.max(np.abs(cl - want["CL"])) <= 0.025
    assert np.max(np.abs(cd / want["CD"] - 1.0)) <= 0.03


def test_flat_plate_drag_at_zero_lift_is_laminar_friction(table: PolarTableRe):
    """Independent reference: Blasius friction on both faces, C_D = 2 * 1.328 / sqrt(Re); a 2 %
    thick section adds a little pressure drag."""
    for re in (1e4, 2e4, 3e4):
        cd = float(tabulated_re(0.0, re, table)[1])
        assert 1.0 <= cd / (2 * 1.328 / math.sqrt(re)) <= 1.3


def test_flat_plate_is_symmetric_and_lifts_below_the_thin_aerofoil_slope(table: PolarTableRe):
    a = np.radians(np.arange(0.25, 30.0, 0.25))
    for re in (1e4, 3e4):
        cl_p, cd_p = tabulated_re(a, re, table)
        cl_m, cd_m = tabulated_re(-a, re, table)
        assert cl_p == pytest.approx(-cl_m, abs=1e-6) and cd_p == pytest.approx(cd_m, abs=1e-6)
        slope = float(tabulated_re(math.radians(1.0), re, table)[0]) / math.radians(1.0)
        assert 0.6 * 2 * math.pi < slope < 1.05 * 2 * math.pi


def test_outside_the_trusted_window_the_table_is_the_post_stall_model(table: PolarTableRe):
    assert table.weight is not None and table.confidence is not None
    inner = np.degrees(table.alpha[table.weight[0] == 1.0])
    assert -22 < inner.min() < -15 and 15 < inner.max() < 22  # ~+-25 deg window, 6 deg blend
    out = table.weight == 0.0
    cl_ps, cd_ps = post_stall(table.alpha[None, :], table.re[:, None], 1.98)
    assert np.array_equal(table.cl[out], np.broadcast_to(cl_ps, table.cl.shape)[out])
    assert np.array_equal(table.cd[out], np.broadcast_to(cd_ps, table.cd.shape)[out])
    assert np.all(table.cd > 0.0) and table.cl[:, 0] == pytest.approx(table.cl[:, -1], abs=1e-12)
    assert np.all(np.isnan(table.confidence[:, np.abs(np.degrees(table.alpha)) > 30.01]))


def test_an_unattainable_confidence_is_a_config_error(request_flat, cache, table):
    alpha_nf = alpha_grid()[1]
    re = reynolds_grid(RE_MIN, RE_MAX)
    raw, _, computed = neuralfoil_raw(request_flat, alpha_nf, re, cache=cache)
    assert not computed  # the module's table already put it in the cache
    strict = NeuralFoilRequest(**{**request_flat.__dict__, "confidence_min": 0.999})
    with pytest.raises(ConfigError, match="neuralfoil_confidence_min"):
        blend_table(strict, raw, alpha_nf, re)


def test_make_polar_neuralfoil_from_a_section_file(tmp_path, cache, monkeypatch):
    monkeypatch.setenv("HFWR_CACHE_DIR", str(cache))
    rows = ["cambered"] + [f"{x:.10f} {y:.10f}" for x, y in cambered_plate()]
    (tmp_path / "c.dat").write_text("\n".join(rows) + "\n")
    aero = Aero(polar="neuralfoil", section="file", section_file="c.dat", neuralfoil_re_min=RE_MIN,
                neuralfoil_re_max=RE_MAX)  # fmt: skip
    polar = make_polar(aero, lambda f: tmp_path / f, kinematic_viscosity_m2_s=1.5e-5)
    assert polar.code == CODE_TABLE_RE and polar.kernel_args()[1][0] == 1.5e-5
    cl, _ = polar(np.radians([-4.0, 0.0, 4.0]), 2e4)
    assert cl[1] > 0.1 and cl[2] > -cl[0]  # camber lifts at zero incidence
    assert not list(cache.glob(".tmp-*"))  # atomic writes leave nothing behind
    with pytest.raises(ConfigError, match="section_file"):
        make_polar(Aero.model_construct(**{**aero.__dict__, "section_file": None}))


_CHILD = textwrap.dedent(
    """
    import socket, sys
    def no_network(*args, **kwargs):
        raise OSError("network use is not allowed in this test")
    socket.socket.connect = no_network
    socket.create_connection = no_network
    socket.getaddrinfo = no_network
    from hfwr.physics.aero.neuralfoil_polar import NeuralFoilRequest, neuralfoil_table
    from hfwr.physics.aero.sections import flat_plate
    t = neuralfoil_table(NeuralFoilRequest(flat_plate(), "flat_plate", re_min=1e4, re_max=3e4))
    print("neuralfoil" in sys.modules, t.cl.shape)
    """
)


def _child(cache: Path) -> str:
    env = {**os.environ, "HFWR_CACHE_DIR": str(cache)}
    out = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True,
                         check=True, timeout=300)  # fmt: skip
    return out.stdout.strip()


def test_a_cold_build_uses_no_network_and_a_second_run_does_not_import_neuralfoil(tmp_path):
    cold = _child(tmp_path)  # empty cache: NeuralFoil imported and evaluated, sockets disabled
    assert cold.startswith("True")
    assert len(list(tmp_path.glob("*.npz"))) == 1
    warm = _child(tmp_path)
    assert warm.startswith("False") and warm.split(" ", 1)[1] == cold.split(" ", 1)[1]
    # a damaged cache file is recomputed, not trusted
    (f,) = tmp_path.glob("*.npz")
    f.write_bytes(b"not a zip file")
    assert _child(tmp_path).startswith("True")


def test_config_fields_are_checked():
    from hfwr.config import default_config

    cfg = default_config()
    assert cfg.environment.kinematic_viscosity_m2_s == pytest.approx(1.4607e-5, rel=1e-4)
    with pytest.raises(ConfigError, match="neuralfoil_re_min"):
        cfg.with_updates({"aero.neuralfoil_re_min": 5e5})
    with pytest.raises(ConfigError, match="section_file"):
        cfg.with_updates({"aero.polar": "neuralfoil", "aero.section": "file"})
    for key, value in [("aero.neuralfoil_n_crit", 20.0), ("aero.post_stall_cn90", 0.0),
                       ("environment.air_dynamic_viscosity_pa_s", 0.0),
                       ("aero.neuralfoil_model_size", "huge")]:  # fmt: skip
        with pytest.raises(ConfigError, match=key.split(".")[1]):
            cfg.with_updates({key: value})
