"""(alpha, Re) tables, the post-stall model and section files (issue 13), against hand values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hfwr.config import Aero
from hfwr.errors import ConfigError, DataError
from hfwr.physics.aero.coefficients import TABLE_MAX_ABS, make_polar
from hfwr.physics.aero.post_stall import blend_weight, flat_plate
from hfwr.physics.aero.reynolds_table import (
    _MAX_ABS,
    CODE_TABLE_RE,
    KINEMATIC_VISCOSITY_ISA_M2_S,
    TABLE_RE_MAX_BYTES,
    PolarTableRe,
    load_polar_table_re,
    tabulated_re,
)
from hfwr.physics.aero.sections import cambered_plate, read_section_file
from hfwr.physics.aero.sections import flat_plate as flat_plate_section

D = math.radians


def _table(uniform: bool = True) -> PolarTableRe:
    alpha = np.linspace(-180.0, 180.0, 37) if uniform else np.r_[-180, -90, -10, 0, 5, 90, 180.0]
    re = np.array([1e3, 1e4, 1e5]) if uniform else np.array([1e3, 3e3, 1e5])
    a = np.radians(alpha)
    lr = np.log(re)[:, None]
    return PolarTableRe(alpha=a, re=re, cl=np.sin(2 * a) * lr, cd=1.0 + np.cos(a) ** 2 / lr)


@pytest.mark.parametrize("uniform", [True, False])
def test_bilinear_is_exact_at_the_nodes_and_linear_in_each_direction(uniform):
    t = _table(uniform)
    a, re = t.alpha, t.re
    aa, rr = np.meshgrid(a[:-1], re)  # alpha = +180 is looked up at -180
    cl, cd = tabulated_re(aa, rr, t)
    assert np.array_equal(cl, t.cl[:, :-1]) and np.array_equal(cd, t.cd[:, :-1])
    # midway in alpha and in ln Re: the mean of the four corners
    am, rm = 0.5 * (a[1] + a[2]), math.sqrt(re[0] * re[1])
    cl_m, cd_m = tabulated_re(am, rm, t)
    assert float(cl_m) == pytest.approx(0.25 * t.cl[:2, 1:3].sum(), rel=1e-13)
    assert float(cd_m) == pytest.approx(0.25 * t.cd[:2, 1:3].sum(), rel=1e-13)


def test_uniform_and_bisection_lookups_agree():
    t = _table(True)
    rng = np.random.default_rng(3)
    a = rng.uniform(-4, 4, 2000)
    re = np.exp(rng.uniform(math.log(500), math.log(3e5), 2000))
    params, t_alpha, t_cl, t_cd = t.kernel_arrays(1.0)
    assert params[1] > 0 and params[2] > 0  # uniform grids detected
    from hfwr.physics.aero.reynolds_table import _tabulated_re_loop

    slow = params[1:].copy()
    slow[:2] = 0.0
    fast_out = _tabulated_re_loop(a, re, params[1:], t_alpha, t_cl, t_cd)
    slow_out = _tabulated_re_loop(a, re, slow, t_alpha, t_cl, t_cd)
    assert np.array_equal(fast_out[0], slow_out[0]) and np.array_equal(fast_out[1], slow_out[1])


def test_reynolds_outside_the_table_is_held_and_alpha_wraps():
    t = _table()
    lo = tabulated_re(D(30), [1.0, 0.0, 1e3], t)
    hi = tabulated_re(D(30), [1e9, 1e5], t)
    assert lo[0][0] == lo[0][1] == lo[0][2] and hi[0][0] == hi[0][1]
    wrapped = tabulated_re(D(30) + 4 * math.pi, 2e4, t)
    assert float(wrapped[0]) == pytest.approx(float(tabulated_re(D(30), 2e4, t)[0]), rel=1e-12)
    assert np.isnan(tabulated_re(math.nan, 1e4, t)[0])


def test_table_shape_checks():
    t = _table()
    with pytest.raises(DataError, match="shape"):
        PolarTableRe(alpha=t.alpha, re=t.re, cl=t.cl[:, :3], cd=t.cd)
    with pytest.raises(DataError, match="re must"):
        PolarTableRe(alpha=t.alpha, re=t.re[::-1], cl=t.cl, cd=t.cd)


# --------------------------------------------------------------------------- CSV with re


def _write(tmp: Path, rows: list[str], name: str = "p.csv") -> Path:
    p = tmp / name
    p.write_text("\n".join(rows) + "\n")
    return p


GOOD = ["re,alpha_deg,cl,cd"] + [
    f"{re:g},{a:g},{0.1 * a / 180 * (1 + i):g},{0.5 + i * 0.1:g}"
    for i, re in enumerate([2e4, 5e4])
    for a in (-180, 0, 90, 180)
]


def test_csv_with_re_loads_as_a_grid(tmp_path):
    t = load_polar_table_re(_write(tmp_path, GOOD))
    assert t.re.tolist() == [2e4, 5e4]
    assert np.degrees(t.alpha).tolist() == pytest.approx([-180, 0, 90, 180])
    assert t.cl[1, 2] == pytest.approx(0.1 * 0.5 * 2) and t.cd[1, 0] == pytest.approx(0.6)


def test_make_polar_dispatches_on_the_re_column(tmp_path):
    _write(tmp_path, GOOD)
    polar = make_polar(Aero(polar="table", table_file="p.csv"), lambda f: tmp_path / f)
    assert polar.code == CODE_TABLE_RE and polar.reynolds_aware
    assert polar.kinematic_viscosity_m2_s == KINEMATIC_VISCOSITY_ISA_M2_S
    cl, _ = polar(0.0, 3e4)
    assert float(cl) == 0.0
    with pytest.raises(ConfigError, match="give re"):
        polar(0.0)
    aero = Aero(polar="table", table_file="p.csv")
    nu = make_polar(aero, lambda f: tmp_path / f, kinematic_viscosity_m2_s=2e-5)
    assert nu.kernel_args()[1][0] == 2e-5


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        (["alpha_deg,cl,cd,re,extra", "0,0,0,1,2"], "header (line 1), position 5: unexpected"),
        (["alpha_deg,cl,re"], "header (line 1): missing column cd"),
        ([GOOD[0], "1e4,-180,0,x"], "row 1, column cd (line 2): not a number"),
        ([GOOD[0], "1e4,-180,0,-1"], "row 1, column cd (line 2): must be >= 0"),
        ([GOOD[0], "0,-180,0,1"], "row 1, column re (line 2): must be > 0"),
        ([GOOD[0], "1e4,-180,11,1"], "row 1, column cl (line 2): outside"),
        ([GOOD[0], "1e4,-180,0,1,4"], "row 1 (line 2): 5 cells, expected 4"),
        ([GOOD[0], "1e4,-180,0,nan"], "row 1, column cd (line 2): not finite"),
        ([*GOOD[:5]], "column re: 1 distinct value"),
        ([*GOOD[:4], *GOOD[5:]], "column alpha_deg (line 2): the block of this re must cover"),
        ([GOOD[0], *GOOD[5:], *GOOD[1:5]], "row 5, column re (line 6): smaller than the block"),
        ([GOOD[0], GOOD[1], GOOD[3], *GOOD[2:3], *GOOD[4:]], "row 3, column alpha_deg (line 4)"),
        ([GOOD[0], *GOOD[1:5], "50000,-180,0,1", "50000,10,0,1", "50000,180,0,1"], "same angles"),
    ],
)
def test_csv_with_re_problems_are_one_line_each_naming_file_line_column(tmp_path, rows, message):
    secret = "twelve"  # a cell the messages must never echo
    rows = [r.replace("x", secret) for r in rows]
    p = _write(tmp_path, rows)
    with pytest.raises(DataError) as err:
        load_polar_table_re(p)
    text = "\n".join(err.value.problems)
    assert message in text
    assert all(line.startswith(str(p)) and "\n" not in line for line in err.value.problems)
    assert secret not in text


def test_csv_limits_match_the_one_dimensional_table(tmp_path):
    assert _MAX_ABS == TABLE_MAX_ABS
    big = tmp_path / "big.csv"
    with big.open("wb") as fh:
        fh.truncate(TABLE_RE_MAX_BYTES + 1)
    with pytest.raises(DataError, match="not read"):
        load_polar_table_re(big)


# --------------------------------------------------------------------------- post-stall


def test_flat_plate_post_stall_hand_values():
    re = 1e4
    ca0 = 2 * 1.328 / math.sqrt(re)
    cl, cd = flat_plate(np.radians([0.0, 45.0, 90.0, 180.0, -45.0]), re, 1.98)
    assert cl == pytest.approx([0.0, (1.98 - ca0) / 2, 0.0, 0.0, -(1.98 - ca0) / 2], abs=1e-15)
    assert cd == pytest.approx([ca0, 1.98 / 2 + ca0 / 2, 1.98, ca0, 1.98 / 2 + ca0 / 2], abs=1e-15)


def test_blend_weight_is_one_inside_zero_outside_and_smooth_between():
    lo, hi, width = D(-20), D(22), D(6)
    a = np.radians([-30, -20, -17, -14, 0, 16, 19, 22, 40])
    w = blend_weight(a, lo, hi, width)
    assert w.tolist() == pytest.approx([0, 0, 0.5, 1, 1, 1, 0.5, 0, 0], abs=1e-12)


# --------------------------------------------------------------------------- sections


def test_named_sections_have_the_stated_thickness_and_camber():
    flat, cambered = flat_plate_section(), cambered_plate()
    for xy in (flat, cambered):
        assert xy[0, 0] == pytest.approx(1.0) and xy[-1, 0] == pytest.approx(1.0)
        assert xy[:, 0].min() == 0.0
    n = (flat.shape[0] + 1) // 2
    upper, lower = flat[:n][::-1], flat[n - 1 :]
    assert np.max(upper[:, 1] - lower[:, 1]) == pytest.approx(0.02, rel=2e-3)
    up_c, low_c = cambered[:n][::-1], cambered[n - 1 :]
    mid = np.argmin(np.abs(up_c[:, 0] - 0.5))
    assert 0.5 * (up_c[mid, 1] + low_c[mid, 1]) == pytest.approx(0.04, rel=1e-3)


def test_selig_and_lednicer_files_give_the_same_contour(tmp_path):
    xy = cambered_plate()
    n = (xy.shape[0] + 1) // 2
    selig = ["cambered plate"] + [f"{x:.12f} {y:.12f}" for x, y in xy]
    upper, lower = xy[:n][::-1], xy[n - 1 :]
    lednicer = ["cambered plate", f"{n}. {n}.", ""]
    lednicer += [f"{x:.12f} {y:.12f}" for x, y in upper] + [""]
    lednicer += [f"{x:.12f} {y:.12f}" for x, y in lower]
    a = read_section_file(_write(tmp_path, selig, "s.dat"))
    b = read_section_file(_write(tmp_path, lednicer, "l.dat"))
    assert a == pytest.approx(xy, abs=1e-12) and b == pytest.approx(xy, abs=1e-12)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda rows: [*rows[:3], "0.5 0.1 0.2", *rows[4:]], "line 4: 3 values, expected 2"),
        (lambda rows: [*rows[:3], "0.5 zz", *rows[4:]], "line 4, column y: not a number"),
        (lambda rows: [*rows[:3], "inf 0.0", *rows[4:]], "line 4, column x: not finite"),
        (lambda rows: rows[:6], "contour points, expected 10..2000"),
        (lambda rows: [rows[0], *rows[1:][::-1]], "clockwise"),
        (lambda rows: [rows[0], *rows[60:], *rows[1:60]], "must start at the trailing edge"),
    ],
)
def test_section_file_problems_name_the_line_and_column(tmp_path, edit, message):
    rows = ["plate"] + [f"{x:.8f} {y:.8f}" for x, y in flat_plate_section()]
    p = _write(tmp_path, edit(rows), "bad.dat")
    with pytest.raises(DataError) as err:
        read_section_file(p)
    text = "\n".join(err.value.problems)
    assert message in text and "zz" not in text
    with pytest.raises(DataError, match="no such section"):
        read_section_file(tmp_path / "missing.dat")
