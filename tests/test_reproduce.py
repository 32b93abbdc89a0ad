"""`hfwr reproduce --json` end to end: every file, valid PNGs, an HTML page that embeds them,
and claims whose `holds` follow from the model's own numbers."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

from hfwr.cli import app

FIGURES = [
    "fig14_kinematics",
    "fig16_cz_vs_ratio",
    "fig17_15W",
    "fig18_inflow_angle",
    "fig19_coefficients",
    "fig21_efficiency",
    "lift_vs_power",
    "gain_decomposition",
]
CLAIM_IDS = [f"C{i}" for i in range(1, 10)]
# one worker runs every test here, so the module fixture runs reproduce once, not per worker
pytestmark = pytest.mark.xdist_group("reproduce")


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("reproduce")
    res = CliRunner().invoke(app, ["reproduce", "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    return out, json.loads(res.stdout)


def test_every_file_exists_and_pngs_are_valid(run: tuple[Path, dict]) -> None:
    out, _ = run
    for stem in FIGURES:
        data = (out / f"{stem}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        width = int.from_bytes(data[16:20], "big")
        height = int.from_bytes(data[20:24], "big")
        assert width >= 600 and height >= 400, (stem, width, height)
        assert len(data) > 20_000, stem
    for stem in ("fig14_kinematics", "fig18_inflow_angle", "sweep_one-pass", "efficiency_one-pass"):
        ds = xr.open_dataset(out / f"{stem}.nc", engine="h5netcdf")
        assert ds.data_vars
        ds.close()
        assert (out / f"{stem}.csv").stat().st_size > 100
    assert not list(out.glob("*.tmp*")), "a temporary file was left behind"


def test_report_embeds_every_figure(run: tuple[Path, dict]) -> None:
    out, _ = run
    html = (out / "report.html").read_text("utf-8")
    images = re.findall(r'<img alt="([^"]+)" src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert {name for name, _ in images} == set(FIGURES)
    for name, b64 in images:
        assert base64.b64decode(b64) == (out / f"{name}.png").read_bytes()
    for cid in CLAIM_IDS:
        assert f"<b>{cid}</b>" in html
    assert "Model assumptions" in html and "Configuration used" in html


def test_claims_json_matches_file_and_has_every_claim(run: tuple[Path, dict]) -> None:
    out, doc = run
    assert json.loads((out / "claims.json").read_text("utf-8")) == doc
    assert [c["id"] for c in doc["claims"]] == CLAIM_IDS
    keys = set(doc["readings"])
    assert {"one-pass:cz", "one-pass:lift", "self-consistent:cz", "self-consistent:lift"} <= keys
    for c in doc["claims"]:
        assert set(c["holds"]) == keys and set(c["model"]) == keys
        assert all(isinstance(v, bool) for v in c["holds"].values())
        for k, holds in c["holds"].items():
            if not holds:
                assert c["why_not"][k], (c["id"], k)
    assert doc["config"]["name"] == "paper prototype"
    assert doc["version"]


def test_holds_follow_from_the_model_numbers(run: tuple[Path, dict]) -> None:
    """Recompute a few verdicts from the written data, not from the claims table."""
    out, doc = run
    claims = {c["id"]: c for c in doc["claims"]}
    ds = xr.open_dataset(out / "sweep_one-pass.nc", engine="h5netcdf")
    cz_down = ds["cz_down"].sel(power=15.0).values[1:]
    increasing = bool((cz_down[1:] > cz_down[:-1]).all())
    assert claims["C4"]["holds"]["one-pass:cz"] is increasing
    eff = xr.open_dataset(out / "efficiency_one-pass.nc", engine="h5netcdf")
    gains = {}
    for lift in (30.0, 40.0):
        e = eff["efficiency_g_per_w"].sel(lift=lift).where(eff["feasible"].sel(lift=lift))
        gains[lift] = float(e.max()) / float(e.sel(ratio=0.0))
    assert claims["C7"]["model"]["one-pass:cz"]["30"] == pytest.approx(gains[30.0], rel=1e-9)
    expected = abs(gains[30.0] / 1.743 - 1) <= 0.1 and abs(gains[40.0] / 2.148 - 1) <= 0.1
    assert claims["C7"]["holds"]["one-pass:cz"] is expected
    # the periodic self-consistent reading has no fixed point: not evaluable, not "holds"
    assert doc["readings"]["self-consistent:cz"]["mu_converged"] is False
    assert claims["C1"]["evaluable"]["self-consistent:cz"] is False
    assert claims["C1"]["holds"]["self-consistent:cz"] is False
    ds.close()
    eff.close()


def test_report_explains_the_decomposition_from_its_numbers(run: tuple[Path, dict]) -> None:
    """Two sentences per motor model, whose shares are C9's own numbers."""
    out, doc = run
    page = (out / "report.html").read_text("utf-8")
    section = page.split("Where the gain comes from (C9)</h2>")[1].split("<h2>")[0]
    paras = re.findall(r"<p>(.*?)</p>", section, re.S)
    assert len(paras) == 2
    assert "Eq 17–18 bench fits" in paras[0] and "DC motor models" in paras[1]
    c9 = next(c for c in doc["claims"] if c["id"] == "C9")
    for para, reading in zip(paras, ("one-pass", "one-pass-dc"), strict=True):
        assert para.count(". ") + para.endswith(".") == 2  # two sentences
        shares = c9["model"][f"{reading}:cz"]["load_sharing_share_of_log_gain"].values()
        lo, hi = round(100 * min(shares)), round(100 * max(shares))
        assert f"{lo} %–{hi} % of the log-gain" in para
    # the DC reading flaps where its flap motor meets the load, recorded as such
    assert doc["readings"]["one-pass-dc:cz"]["flap_frequency"] == "load"
    assert doc["readings"]["one-pass:cz"]["flap_frequency"] == "fit"


def test_claims_are_unchanged_from_the_stored_fixture(run: tuple[Path, dict]) -> None:
    """Issue 12: claims.json of reproduce equals tests/regression/claims.json (numbers within
    1e-12 relative, verdicts identical)."""
    from test_regression import HERE, assert_same

    out, _ = run
    doc = json.loads((out / "claims.json").read_text())
    doc.pop("timing_s", None)
    _drop_fields_added_after_the_fixture(doc["config"])
    assert_same(doc, json.loads((HERE / "claims.json").read_text()), "claims")


# Configuration fields added after tests/regression/claims.json was stored (issue 13). The
# recorded configuration must hold exactly these on top of the stored keys, each at its default;
# every stored key is still compared by assert_same.
ADDED_FIELDS = {
    "aero": {
        "section": "flat_plate",
        "section_file": None,
        "neuralfoil_model_size": "xlarge",
        "neuralfoil_n_crit": 9.0,
        "neuralfoil_re_min": 1e3,
        "neuralfoil_re_max": 3e5,
        "neuralfoil_confidence_min": 0.5,
        "neuralfoil_blend_deg": 6.0,
        "post_stall_cn90": 1.98,
        "rotational_circulation": False,
        "added_mass": False,
        "centre_of_pressure": "dickinson",
    },
    "environment": {"air_dynamic_viscosity_pa_s": 1.7894e-5},
    # issue 14: the wing dynamics reading (its default is today's path)
    "readings": {"wing_dynamics": "prescribed"},
}
# Whole sections added after the fixture (issue 14: [dynamics]), each at its defaults.
ADDED_SECTIONS = ("dynamics",)


def _drop_fields_added_after_the_fixture(config: dict) -> None:
    from hfwr.config import Config

    defaults = Config().model_dump()
    for section in ADDED_SECTIONS:
        assert config.pop(section) == defaults[section], f"config.{section} is not its default"
    for section, fields in ADDED_FIELDS.items():
        got = {k: config[section].pop(k) for k in fields if k in config[section]}
        assert got == fields, f"config.{section}: added fields {got} != {fields}"
