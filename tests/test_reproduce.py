"""`hfwr reproduce --json` end to end: every file, valid PNGs, an HTML page that embeds them,
and claims whose `holds` follow from the model's own numbers."""

from __future__ import annotations

import base64
import html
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
    "lift_vs_ratio",
    "lift_vs_power",
    "gain_decomposition",
    "mu_vs_ratio_simulated",
    "fig14_simulated",
]
CLAIM_IDS = [f"C{i}" for i in range(1, 10)]
# one worker runs every test here, so the module fixture runs reproduce once, not per worker
pytestmark = pytest.mark.xdist_group("reproduce")
READING_NAMES = [
    "one-pass",
    "self-consistent",
    "self-consistent-printed",
    "one-pass-rest-max",
    "one-pass-dc",
    "one-pass-neuralfoil",
    "simulated",
]
NEW_READINGS = ("one-pass-neuralfoil", "simulated")
"""Readings added after tests/regression/claims.json was stored (issues 13, 14): their claims
are known additions to the document; every stored reading's are compared exactly."""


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
    for stem in ("fig14_kinematics", "fig18_inflow_angle", "sweep_one-pass", "efficiency_one-pass",
                 "mu_vs_ratio_simulated", "fig14_simulated", "sweep_simulated",
                 "efficiency_one-pass-neuralfoil"):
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
    1e-12 relative, 1e-9 where the solver path changed; verdicts identical)."""
    from test_regression import HERE, assert_same

    out, _ = run
    doc = json.loads((out / "claims.json").read_text())
    doc.pop("timing_s", None)
    stored = json.loads((HERE / "claims.json").read_text())
    _drop_new_fields_at_their_defaults(doc["config"], stored["config"], DEFAULTS, "config")
    _drop_new_readings(doc, stored)
    assert_same(doc, stored, "claims")


def _reading_of(key: str) -> str:
    return key.split(":")[0]


def _drop_new_readings(got: dict, stored: dict) -> None:
    """Remove the claims of :data:`NEW_READINGS` (and nothing else) from ``got``: each of them
    must be there, in the readings and in every claim's model, holds and evaluable, and every
    other key of those tables must be a stored one (checked by assert_same afterwards)."""
    known = {_reading_of(k) for k in stored["readings"]}
    assert not known & set(NEW_READINGS), "a new reading is in the fixture: drop it from the list"
    added = {_reading_of(k) for k in got["readings"]} - known
    assert added == set(NEW_READINGS), f"readings not in the fixture: {sorted(added)}"
    tables = [got["readings"]] + [
        c[part] for c in got["claims"] for part in ("model", "holds", "evaluable", "why_not")
    ]
    for table in tables:
        for key in [k for k in table if _reading_of(k) in NEW_READINGS]:
            del table[key]


def test_the_fixture_comparison_allows_only_the_new_readings() -> None:
    """The extension cannot hide a change: a stored reading's changed or missing verdict, or a
    reading that is neither stored nor listed, still fails."""
    from test_regression import assert_same

    stored = {"readings": {"a:cz": {}}, "claims": [{"model": {"a:cz": 1.0}, "holds": {"a:cz": True},
                                                     "evaluable": {"a:cz": True}, "why_not": {}}]}
    got = json.loads(json.dumps(stored))
    for name in NEW_READINGS:
        got["readings"][f"{name}:cz"] = {}
        for part, v in (("model", 2.0), ("holds", False), ("evaluable", True), ("why_not", "x")):
            got["claims"][0][part][f"{name}:cz"] = v
    ok = json.loads(json.dumps(got))
    _drop_new_readings(ok, stored)
    assert_same(ok, stored)
    changed = json.loads(json.dumps(got))
    changed["claims"][0]["holds"]["a:cz"] = False
    _drop_new_readings(changed, stored)
    with pytest.raises(AssertionError):
        assert_same(changed, stored)
    stray = json.loads(json.dumps(got))
    stray["readings"]["b:cz"] = {}
    with pytest.raises(AssertionError):
        _drop_new_readings(stray, stored)


DEFAULTS = json.loads(json.dumps(__import__("hfwr").load_config().model_dump()))
"""The shipped configuration: a field added after the fixture was stored must hold this."""


def _drop_new_fields_at_their_defaults(
    got: dict, stored: dict, default: dict, where: str
) -> None:
    """Remove from the recorded configuration the fields the stored fixture does not know,
    each checked to be at its default (a new field that changed a number would show in the
    claims; one at its default changes nothing). Every stored field is still compared."""
    for key in list(got):
        if key not in stored:
            assert got[key] == default[key], f"{where}.{key}: new field not at its default"
            del got[key]
        elif isinstance(got[key], dict) and isinstance(stored[key], dict):
            sub = f"{where}.{key}"
            _drop_new_fields_at_their_defaults(got[key], stored[key], default[key], sub)



# --------------------------------------------------------------------------- issue 18


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_figures_are_grids_of_readable_panels(run: tuple[Path, dict]) -> None:
    """Fig 16 is no longer five panels in a row at 3150 × 570 px (item 11)."""
    out, _ = run
    for stem in ("fig16_cz_vs_ratio", "lift_vs_ratio", "lift_vs_power", "fig21_efficiency"):
        w, h = _png_size(out / f"{stem}.png")
        assert w / h < 2.0 and w <= 2000, (stem, w, h)


def test_fig17_names_the_readings_that_coincide(run: tuple[Path, dict]) -> None:
    from hfwr.output import figures

    out, _ = run
    sweeps = {n: xr.load_dataset(out / f"sweep_{n}.nc", engine="h5netcdf") for n in READING_NAMES}
    fig = figures.fig17_15w(sweeps)
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    same = "equal to one-pass except at ϑ = 0"
    assert any(t.startswith("one-pass-rest-max") and same in t for t in labels)
    # the reading underneath is drawn wide so that it shows
    widths = {ln.get_label(): ln.get_linewidth() for ln in fig.axes[0].lines if ln.get_label()}
    one_pass = next(v for k, v in widths.items() if k.startswith("one-pass ("))
    rest_max = next(v for k, v in widths.items() if k.startswith("one-pass-rest-max"))
    assert one_pass > rest_max


def test_fig18_marks_the_upstroke_end_at_the_kinematic_mu(run: tuple[Path, dict]) -> None:
    from hfwr.output import figures

    out, _ = run
    f18 = xr.load_dataset(out / "fig18_inflow_angle.nc", engine="h5netcdf")
    d15 = xr.load_dataset(out / "sweep_one-pass.nc", engine="h5netcdf").sel(power=15.0)
    r = [0.3, 0.7]
    idx = [int(abs(f18["ratio"].values - x).argmin()) for x in r]
    kin = {x: float(d15["mu_kinematic"].values[i]) for x, i in zip(r, idx, strict=True)}
    w = {x: float(d15["mu"].values[i]) for x, i in zip(r, idx, strict=True)}
    fig = figures.fig18_inflow(
        {x: f18["phase"].values[i] for x, i in zip(r, idx, strict=True)},
        {x: f18["beta_star_deg"].values[i] for x, i in zip(r, idx, strict=True)},
        {x: f18["phi_deg"].values[i] for x, i in zip(r, idx, strict=True)},
        kin,
        list(f18["ratio"].values),
        list(f18["alpha_up_integral_deg"].values),
        15.0,
        w,
    )
    a = fig.axes[0]
    marks = {round(float(ln.get_xdata()[0]), 9) for ln in a.lines if ln.get_linestyle() == ":"}
    assert marks == {round(v, 9) for v in kin.values()} == {0.5}  # not Eq 25's 0.29
    labels = [t.get_text() for t in a.get_legend().get_texts()]
    assert any("ϑ = 0.7, Eq 25 μ = 0.29" in t for t in labels)


def test_report_is_summary_first_with_details_folded(run: tuple[Path, dict]) -> None:
    out, doc = run
    page = (out / "report.html").read_text("utf-8")
    order = [
        "Summary: the paper's claims",
        "Key numbers",
        "Figures",
        "Claims in detail",
        "Model assumptions",
    ]
    at = [page.index(f"<h2>{h}") for h in order]
    assert at == sorted(at)
    summary = page[at[0] : at[1]]
    for c in doc["claims"]:
        assert f"<b>{c['id']}</b>" in summary
    assert page.count("<details") >= len(doc["claims"]) + 8  # claims, figures, configuration
    body = re.sub(r"<pre>.*?</pre>", "", page, flags=re.S)
    assert "{&quot;" not in body and '{"' not in body  # no raw JSON dicts in cells
    # numbers with units; ε as in the efficiency data
    eff = xr.load_dataset(out / "efficiency_one-pass.nc", engine="h5netcdf")
    e30 = eff["efficiency_g_per_w"].sel(lift=30.0).where(eff["feasible"].sel(lift=30.0))
    assert f"{float(e30.max()):.3g} g/W" in summary + page[at[1] : at[2]]
    # the assumptions are the run's (the prototype): its geometry
    assert "span 0.15 m, chord 0.055 m" in page


def test_report_states_the_configuration_it_was_given(run: tuple[Path, dict]) -> None:
    """report.html's assumptions come from the run's configuration (item 2): a modified
    configuration, given or recorded in the document, is what the page states."""
    from hfwr.config import load_config
    from hfwr.output.report_html import render_html

    out, doc = run
    mine = load_config().with_updates({"geometry.span_m": 0.12, "geometry.chord_m": 0.045})
    page = render_html(doc, {}, out, cfg=mine)
    section = page.split("<h2>Model assumptions</h2>")[1].split("<h2>")[0]
    assert "span 0.12 m, chord 0.045 m" in section and "0.15 m" not in section
    recorded = json.loads(json.dumps(doc))
    recorded["config"]["geometry"]["span_m"] = 0.2
    recorded["config"]["pitch"]["rest_stop"] = "max"
    section = render_html(recorded, {}, out).split("<h2>Model assumptions</h2>")[1]
    assert "span 0.2 m" in section and "φ_max = 25° stop" in section


def test_docs_figures_match_reproduce(run: tuple[Path, dict]) -> None:
    """docs/figures (README) are what reproduce draws (item 12): the same numbers
    (docs/figures/figures.json) and images of the same size that look the same
    (block-averaged grey levels, robust to matplotlib's anti-aliasing). `make figures`."""
    import numpy as np
    from PIL import Image

    from hfwr.output.reproduce import DOC_FIGURES, docs_figure_data

    out, _ = run
    docs = Path(__file__).resolve().parents[1] / "docs" / "figures"
    stored = json.loads((docs / "figures.json").read_text("utf-8"))
    assert stored == json.loads(json.dumps(docs_figure_data(out))), "run `make figures`"
    for stem in DOC_FIGURES:
        a, b = Image.open(docs / f"{stem}.png"), Image.open(out / f"{stem}.png")
        assert a.size == b.size, (stem, a.size, b.size)
        small = (a.size[0] // 8, a.size[1] // 8)
        ga = np.asarray(a.convert("L").resize(small, Image.Resampling.BOX), float)
        gb = np.asarray(b.convert("L").resize(small, Image.Resampling.BOX), float)
        assert np.mean(np.abs(ga - gb)) < 2.0, stem
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text("utf-8")
    for stem in re.findall(r"docs/figures/(\w+)\.png", readme):
        assert stem in DOC_FIGURES, stem


def test_report_screenshot_in_a_headless_browser(run: tuple[Path, dict], tmp_path: Path) -> None:
    """report.html renders in Chromium, summary on the first screen, about 5,000 px long
    (it was 8,400). Skipped where Debian's chromium is not installed."""
    import shutil
    import subprocess

    import numpy as np
    from PIL import Image

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("chromium not installed")
    out, _ = run
    png = tmp_path / "page.png"
    subprocess.run(
        [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={tmp_path / 'profile'}", f"--screenshot={png}",
         "--window-size=1280,9000", (out / "report.html").as_uri()],
        check=True, capture_output=True, timeout=120,
    )  # fmt: skip
    grey = np.asarray(Image.open(png).convert("L"))
    used = np.flatnonzero((grey < 250).any(axis=1))
    assert 1500 < used.max() < 7000, used.max()


def test_reproduce_writes_the_robustness_screen_and_its_section(run: tuple[Path, dict]) -> None:
    """Issue 15 item 3: a seeded screen of C1, C6 and C7 and the optimised prototype, in
    robustness.json and in the report; the table's numbers are the JSON's."""
    out, _ = run
    rob = json.loads((out / "robustness.json").read_text())
    assert set(rob["claims"]) == {"C1", "C6", "C7"}
    for c in rob["claims"].values():
        assert 0.0 <= c["holds_share"] <= 1.0 and c["drivers"]
    page = (out / "report.html").read_text("utf-8")
    section = page.split("<h2>Robustness")[1].split("<h2>")[0]
    for t in rob["prototype"]["targets"]:
        assert f"{t['optimized']['efficiency_g_per_w']:.3g} g/W" in section
        assert f"{t['paper_prototype']['efficiency_g_per_w']:.3g} g/W" in section
    top = max(rob["claims"]["C7"]["drivers"], key=lambda d: d["relative_effect"])
    assert top["input"] in section


def test_the_new_readings_have_columns_outputs_and_timings_of_their_own(
    run: tuple[Path, dict],
) -> None:
    """Issues 13 and 14 in reproduce: the NeuralFoil and simulated readings have a verdict with
    a reason for every claim, their records name what makes them and what the simulated one
    computes less, Eq 26 is timed on its own, and the written data are their sweeps' numbers."""
    import numpy as np

    from hfwr.output.runs import READINGS, SIMULATED_EFFICIENCY_RATIOS

    out, doc = run
    for name in NEW_READINGS:
        for crit in ("cz", "lift"):
            key = f"{name}:{crit}"
            rec = doc["readings"][key]
            assert rec["mu_converged"] is True
            assert rec["other_changes"] == {
                k: v for k, v in READINGS[name].items()
                if k not in ("readings.mu_coupling", "readings.kinematics")
            }
            for c in doc["claims"]:
                assert c["evaluable"][key] is True, (c["id"], key)
                assert c["holds"][key] or len(c["why_not"][key]) > 40, (c["id"], key)
    assert "coarser grid" in doc["readings"]["simulated:cz"]["computed"]
    assert "computed" not in doc["readings"]["one-pass-neuralfoil:cz"]
    t = doc["timing_s"]
    assert 0.0 < t["simulated:efficiency"] < t["simulated"]
    assert 0.0 < t["one-pass-neuralfoil:efficiency"] < t["one-pass-neuralfoil"]

    def sweep(name: str) -> xr.Dataset:
        return xr.load_dataset(out / f"sweep_{name}.nc", engine="h5netcdf").sel(power=15.0)

    sim, base, nf = sweep("simulated"), sweep("one-pass"), sweep("one-pass-neuralfoil")
    # the NeuralFoil plain rotor at 15 W (phase 1: FM 0.477 over Re 3.2e4-1.41e5, 237 g)
    at0 = nf.sel(ratio=0.0)
    assert float(at0["figure_of_merit"]) == pytest.approx(0.477, abs=0.005)
    assert float(at0["reynolds_min"]) == pytest.approx(3.2e4, rel=0.02)
    assert float(at0["reynolds_max"]) == pytest.approx(1.41e5, rel=0.02)
    assert float(at0["lift_g"]) == pytest.approx(237.3, rel=0.005)
    # C7 under NeuralFoil is the ratio of its own Eq 26 efficiencies
    eff = xr.load_dataset(out / "efficiency_one-pass-neuralfoil.nc", engine="h5netcdf")
    claims = {c["id"]: c for c in doc["claims"]}
    e30 = eff["efficiency_g_per_w"].sel(lift=30.0).where(eff["feasible"].sel(lift=30.0))
    gain = float(e30.max()) / float(e30.sel(ratio=0.0))
    assert claims["C7"]["model"]["one-pass-neuralfoil:cz"]["30"] == pytest.approx(gain, rel=1e-9)
    # the simulated Eq 26 ran on its coarser ratio grid, as its record says
    eff_sim = xr.load_dataset(out / "efficiency_simulated.nc", engine="h5netcdf")
    assert np.allclose(eff_sim["ratio"].values, SIMULATED_EFFICIENCY_RATIOS, rtol=0, atol=1e-12)
    # mu against the ratio: Eq 25 of one-pass and the emergent mu where the crank turns
    mu = xr.load_dataset(out / "mu_vs_ratio_simulated.nc", engine="h5netcdf")
    assert np.array_equal(mu["mu_eq25"].values, base["mu"].values)
    turning = sim["frequency_hz"].values > 0
    assert turning[0] == False and turning[-1] == True  # noqa: E712 (numpy bools)
    assert np.array_equal(mu["mu_simulated"].values[turning], sim["mu"].values[turning])
    assert np.all(np.isnan(mu["mu_simulated"].values[~turning]))
    # C2 under the simulated dynamics: the emergent mu's minimum where the crank turns
    r = sim["ratio"].values
    at = float(r[turning][int(np.argmin(sim["mu"].values[turning]))])
    assert claims["C2"]["model"]["simulated:cz"]["mu_min_at"] == at
    # the simulated Fig 14 is the sweep's own point at 15 W, 0.7 (no point solved twice)
    f14 = xr.load_dataset(out / "fig14_simulated.nc", engine="h5netcdf")
    point = json.loads(f14.attrs["point_json"])
    assert point["mu"] == pytest.approx(float(sim["mu"].sel(ratio=0.7)), rel=1e-12)
    assert point["frequency_hz"] == pytest.approx(float(sim["frequency_hz"].sel(ratio=0.7)),
                                                  rel=1e-12)
    assert f14["t"].size == DEFAULTS["dynamics"]["steps_per_cycle"]
    # the report's paragraph per new reading speaks from these numbers and verdicts
    page = html.unescape((out / "report.html").read_text("utf-8"))
    fm = float(at0["figure_of_merit"])
    assert f"lifts {float(at0['lift_g']):.0f} g at 15 W with a figure of merit of {fm:.3g}" in page
    para = page.split("Under the simulated wing dynamics")[1].split("</p>")[0]
    said = para.split("Claims the physics supports: ")[1].split(".")[0]
    holding = {c["id"] for c in doc["claims"]
               if c["holds"]["simulated:cz"] or c["holds"]["simulated:lift"]}
    assert set(re.findall(r"C\d", said)) == holding
    assert "no longer rests on pitch.rest_stop" in para and "coarser grid" in para
