"""Tests of hfwr.physics.aero.coefficients: every expected value is computed here independently."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hfwr.config import Aero, Config
from hfwr.errors import ConfigError, DataError
from hfwr.physics.aero.coefficients import (
    Polar,
    PolarTable,
    dickinson,
    linear,
    load_polar_table,
    make_polar,
    sinusoidal,
    tabulated,
)

D = math.radians
TOL = 1e-12


def sind(x: float) -> float:
    return math.sin(math.radians(x))


def cosd(x: float) -> float:
    return math.cos(math.radians(x))


def as_float(x: np.ndarray) -> float:
    assert x.shape == ()
    return float(x)


# --------------------------------------------------------------------------- Dickinson


# (alpha [deg], C_L argument [deg], C_D argument [deg]) = (a, 2.13 a - 7.2, 2.04 a - 9.82),
# written out by hand.
HAND_POINTS = [
    (0.0, -7.2, -9.82),
    (10.0, 14.1, 10.58),
    (45.0, 88.65, 81.98),
    (90.0, 184.5, 173.78),
]


@pytest.mark.parametrize(("alpha_deg", "cl_arg", "cd_arg"), HAND_POINTS)
@pytest.mark.parametrize("extension", ["odd", "raw"])
def test_dickinson_hand_points(alpha_deg: float, cl_arg: float, cd_arg: float, extension: str):
    cl, cd = dickinson(D(alpha_deg), extension=extension)  # type: ignore[arg-type]
    assert as_float(cl) == pytest.approx(0.225 + 1.58 * sind(cl_arg), abs=TOL)
    assert as_float(cd) == pytest.approx(1.92 - 1.55 * cosd(cd_arg), abs=TOL)


def test_dickinson_rounded_values():
    # Values read off the formula with a calculator, to 4 decimals.
    cl, cd = dickinson(np.radians([0.0, 45.0, 90.0]))
    np.testing.assert_allclose(cl, [0.0270, 1.8046, 0.1010], atol=1e-4)
    np.testing.assert_allclose(cd, [0.3927, 1.7037, 3.4609], atol=1e-4)


@pytest.mark.parametrize(
    ("alpha_deg", "cl_expected", "cd_expected"),
    [
        # raw: the formula as is; 2.13*(-30) - 7.2 = -71.1, 2.04*(-30) - 9.82 = -71.02
        (-30.0, 0.225 + 1.58 * sind(-71.1), 1.92 - 1.55 * cosd(-71.02)),
        # 2.13*120 - 7.2 = 248.4, 2.04*120 - 9.82 = 234.98
        (120.0, 0.225 + 1.58 * sind(248.4), 1.92 - 1.55 * cosd(234.98)),
    ],
)
def test_dickinson_raw_outside_fit_range(alpha_deg: float, cl_expected: float, cd_expected: float):
    cl, cd = dickinson(D(alpha_deg), extension="raw")
    assert as_float(cl) == pytest.approx(cl_expected, abs=TOL)
    assert as_float(cd) == pytest.approx(cd_expected, abs=TOL)


@pytest.mark.parametrize(
    ("alpha_deg", "cl_expected", "cd_expected"),
    [
        # -30 -> a' = 30, C_L negated: 2.13*30 - 7.2 = 56.7, 2.04*30 - 9.82 = 51.38
        (-30.0, -(0.225 + 1.58 * sind(56.7)), 1.92 - 1.55 * cosd(51.38)),
        # 120 -> a' = 60, C_L negated: 2.13*60 - 7.2 = 120.6, 2.04*60 - 9.82 = 112.58
        (120.0, -(0.225 + 1.58 * sind(120.6)), 1.92 - 1.55 * cosd(112.58)),
        # -120 -> s = -1, a' = 60, flipped twice
        (-120.0, 0.225 + 1.58 * sind(120.6), 1.92 - 1.55 * cosd(112.58)),
        # 180 -> a' = 0, C_L negated; 360 + 45 -> 45
        (180.0, -(0.225 + 1.58 * sind(-7.2)), 1.92 - 1.55 * cosd(-9.82)),
        (-180.0, -(0.225 + 1.58 * sind(-7.2)), 1.92 - 1.55 * cosd(-9.82)),
        (405.0, 0.225 + 1.58 * sind(88.65), 1.92 - 1.55 * cosd(81.98)),
    ],
)
def test_dickinson_odd_extension_points(alpha_deg: float, cl_expected: float, cd_expected: float):
    cl, cd = dickinson(D(alpha_deg))
    assert as_float(cl) == pytest.approx(cl_expected, abs=1e-9)
    assert as_float(cd) == pytest.approx(cd_expected, abs=1e-9)


def test_dickinson_odd_documented_jumps():
    eps = 1e-9
    cl0 = 0.225 + 1.58 * sind(-7.2)  # ~0.027
    cl90 = 0.225 + 1.58 * sind(184.5)  # ~0.101
    cl, cd = dickinson(np.array([-eps, 0.0, D(90.0), D(90.0) + eps]))
    assert cl[1] - cl[0] == pytest.approx(2 * cl0, abs=1e-6)
    assert cl[2] - cl[3] == pytest.approx(2 * cl90, abs=1e-6)
    assert cl0 == pytest.approx(0.027, abs=5e-4)
    # C_D has no jumps
    assert cd[1] - cd[0] == pytest.approx(0.0, abs=1e-6)
    assert cd[3] - cd[2] == pytest.approx(0.0, abs=1e-6)


# Open interval (0, 90 deg); the margin keeps round-off from moving pi - a across 90 deg.
open_quarter = st.floats(min_value=1e-9, max_value=math.pi / 2 - 1e-9)


@settings(max_examples=200, deadline=None)
@given(open_quarter)
def test_dickinson_odd_symmetries(a: float):
    cl, cd = dickinson(a)
    cl_neg, cd_neg = dickinson(-a)
    cl_sup, cd_sup = dickinson(math.pi - a)
    assert as_float(cl_neg) == pytest.approx(-as_float(cl), abs=1e-10)
    assert as_float(cd_neg) == pytest.approx(as_float(cd), abs=1e-10)
    assert as_float(cl_sup) == pytest.approx(-as_float(cl), abs=1e-10)
    assert as_float(cd_sup) == pytest.approx(as_float(cd), abs=1e-10)
    # inside the fit range the odd extension is the raw formula
    a_deg = math.degrees(a)
    assert as_float(cl) == pytest.approx(0.225 + 1.58 * sind(2.13 * a_deg - 7.2), abs=1e-10)
    assert as_float(cd) == pytest.approx(1.92 - 1.55 * cosd(2.04 * a_deg - 9.82), abs=1e-10)


@settings(max_examples=200, deadline=None)
@given(st.floats(min_value=-4 * math.pi, max_value=4 * math.pi), st.integers(-3, 3))
def test_dickinson_odd_periodic(alpha: float, turns: int):
    # stay away from the jumps at multiples of 90 deg
    quarter = math.pi / 2
    assume(abs(alpha / quarter - round(alpha / quarter)) > 1e-6)
    cl, cd = dickinson(alpha)
    cl_p, cd_p = dickinson(alpha + turns * 2 * math.pi)
    assert as_float(cl_p) == pytest.approx(as_float(cl), abs=1e-9)
    assert as_float(cd_p) == pytest.approx(as_float(cd), abs=1e-9)


def test_dickinson_bad_extension():
    with pytest.raises(ConfigError, match="extension"):
        dickinson(0.1, extension="even")  # type: ignore[arg-type]


# --------------------------------------------------------------------------- sinusoidal, linear


def test_sinusoidal_values():
    cl_max, cd0, cd90 = 1.8, 0.4, 3.4
    cl, cd = sinusoidal(np.radians([0.0, 30.0, 45.0, 90.0]), cl_max, cd0, cd90)
    np.testing.assert_allclose(cl, [0.0, 1.8 * math.sqrt(3) / 2, 1.8, 0.0], atol=1e-12)
    np.testing.assert_allclose(cd, [0.4, 0.4 + 3.0 / 4, 0.4 + 3.0 / 2, 3.4], atol=1e-12)
    grid = np.linspace(-math.pi, math.pi, 3601)
    cl_grid, cd_grid = sinusoidal(grid, cl_max, cd0, cd90)
    assert cl_grid.max() <= cl_max + 1e-12
    assert cd_grid.min() >= cd0 - 1e-12
    assert cd_grid.max() <= cd90 + 1e-12


def test_sinusoidal_rejects_non_finite():
    with pytest.raises(ConfigError, match="cd90"):
        sinusoidal(0.1, 1.8, 0.4, math.nan)


def test_linear_slope_wrap_and_constant_drag():
    cl, cd = linear([0.1, -0.2, 2 * math.pi + 0.1, math.pi, -math.pi], 5.0, 0.02)
    np.testing.assert_allclose(cl, [0.5, -1.0, 0.5, 5 * math.pi, 5 * math.pi], atol=1e-12)
    np.testing.assert_array_equal(cd, [0.02] * 5)


@pytest.mark.parametrize(
    "model",
    [
        lambda a: dickinson(a),
        lambda a: dickinson(a, extension="raw"),
        lambda a: sinusoidal(a, 1.8, 0.4, 3.4),
        lambda a: linear(a, 2 * math.pi, 0.0),
    ],
    ids=["dickinson-odd", "dickinson-raw", "sinusoidal", "linear"],
)
@pytest.mark.parametrize("shape", [(), (5,), (3, 4), (2, 1, 3)])
def test_broadcasting_shapes(model, shape):
    alpha = np.linspace(-3.0, 3.0, max(1, math.prod(shape))).reshape(shape)
    cl, cd = model(alpha)
    assert cl.shape == shape and cd.shape == shape
    assert cl.dtype == np.float64 and cd.dtype == np.float64


# --------------------------------------------------------------------------- tables


def write(tmp_path: Path, text: str, name: str = "polar.csv") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def sinusoidal_csv(cl_max: float, cd0: float, cd90: float, order=("alpha_deg", "cl", "cd")) -> str:
    lines = [",".join(order)]
    for deg in range(-180, 181):
        a = math.radians(deg)
        row = {
            "alpha_deg": repr(float(deg)),
            "cl": repr(cl_max * math.sin(2 * a)),
            "cd": repr(cd0 + (cd90 - cd0) * math.sin(a) ** 2),
        }
        lines.append(",".join(row[c] for c in order))
    return "\n".join(lines) + "\n"


def test_table_reproduces_sinusoidal(tmp_path: Path):
    cl_max, cd0, cd90 = 1.8, 0.4, 3.4
    table = load_polar_table(write(tmp_path, sinusoidal_csv(cl_max, cd0, cd90)))
    assert table.alpha.shape == (361,)
    assert table.alpha[0] == pytest.approx(-math.pi) and table.alpha[-1] == pytest.approx(math.pi)
    # Linear interpolation error <= h^2/8 max|f''| with h = 1 deg:
    # C_L'' = -4 cl_max sin 2a, C_D'' = 2 (cd90 - cd0) cos 2a.
    h = math.radians(1.0)
    tol_cl = h**2 / 8 * 4 * cl_max  # ~2.7e-4
    tol_cd = h**2 / 8 * 2 * (cd90 - cd0)  # ~2.3e-4
    alpha = np.random.default_rng(1).uniform(-3 * math.pi, 3 * math.pi, 2000).reshape(40, 50)
    cl, cd = tabulated(alpha, table)
    assert cl.shape == alpha.shape
    cl_ref = cl_max * np.sin(2 * alpha)
    cd_ref = cd0 + (cd90 - cd0) * np.sin(alpha) ** 2
    assert np.max(np.abs(cl - cl_ref)) <= tol_cl * (1 + 1e-9)
    assert np.max(np.abs(cd - cd_ref)) <= tol_cd * (1 + 1e-9)
    # at the nodes it is exact
    nodes = np.radians(np.arange(-180.0, 180.0, 7.0))
    cl_n, cd_n = tabulated(nodes, table)
    np.testing.assert_allclose(cl_n, cl_max * np.sin(2 * nodes), atol=1e-12)
    np.testing.assert_allclose(cd_n, cd0 + (cd90 - cd0) * np.sin(nodes) ** 2, atol=1e-12)


def test_table_column_order_is_free(tmp_path: Path):
    text = sinusoidal_csv(1.5, 0.1, 2.0, order=("cd", "alpha_deg", "cl"))
    table = load_polar_table(write(tmp_path, text))
    cl, cd = tabulated(math.radians(30.0), table)
    assert as_float(cl) == pytest.approx(1.5 * math.sqrt(3) / 2, abs=1e-12)
    assert as_float(cd) == pytest.approx(0.1 + 1.9 / 4, abs=1e-12)


def test_table_wrap_around(tmp_path: Path):
    text = "alpha_deg,cl,cd\n-180,-0.5,1.0\n-179,0.25,1.5\n0,1.0,2.0\n180,0.5,1.0\n"
    table = load_polar_table(write(tmp_path, text))
    cl, cd = tabulated(np.radians([181.0, -179.0, 180.0, -180.0, 540.0]), table)
    np.testing.assert_allclose(cl, [0.25, 0.25, -0.5, -0.5, -0.5], atol=1e-12)
    np.testing.assert_allclose(cd, [1.5, 1.5, 1.0, 1.0, 1.0], atol=1e-12)
    # halfway between -179 and 0 deg: linear
    cl_mid, cd_mid = tabulated(math.radians(-89.5), table)
    assert as_float(cl_mid) == pytest.approx(0.625) and as_float(cd_mid) == pytest.approx(1.75)


def test_table_blank_lines_bom_spaces_tolerance(tmp_path: Path):
    text = "\ufeff alpha_deg , cl , cd\n-179.9999999999, 0, 0\n\n 180 , 1 , 1\n\n"
    table = load_polar_table(write(tmp_path, text))
    np.testing.assert_allclose(table.cl, [0.0, 1.0])


GOOD_HEADER = "alpha_deg,cl,cd"


def rows(*lines: str) -> str:
    return "\n".join(lines) + "\n"


MALFORMED = {
    "empty": ("", ["empty file"]),
    "blank only": ("\n  \n", ["empty file"]),
    "header only": (rows(GOOD_HEADER), ["no data rows"]),
    "missing column": (rows("alpha_deg,cl", "-180,0", "180,0"), ["header", "missing column 'cd'"]),
    "extra column": (
        rows("alpha_deg,cl,cd,cm", "-180,0,1,0", "180,0,1,0"),
        ["header (line 1), column 4", "unexpected column name"],  # its text is not quoted
    ),
    "duplicate column": (rows("alpha_deg,cl,cd,cl", "-180,0,1,0"), ["header", "'cl' appears 2"]),
    "wrong cell count": (rows(GOOD_HEADER, "-180,0,1", "0,1", "180,0,1"), ["row 2", "2 cells"]),
    "non-numeric": (
        rows(GOOD_HEADER, "-180,0,1", "0,abc,1", "180,0,1"),
        ["row 2, column cl (line 3)", "not a number"],  # the cell's text is not quoted
    ),
    "empty cell": (rows(GOOD_HEADER, "-180,0,", "180,0,1"), ["row 1, column cd", "not a number"]),
    "nan": (rows(GOOD_HEADER, "-180,0,1", "0,0,nan", "180,0,1"), ["row 2, column cd", "finite"]),
    "inf": (rows(GOOD_HEADER, "-180,0,1", "0,-inf,1", "180,0,1"), ["row 2, column cl", "finite"]),
    "nan alpha": (
        rows(GOOD_HEADER, "-180,0,1", "NaN,0,1", "180,0,1"),
        ["row 2, column alpha_deg", "finite"],
    ),
    "not increasing": (
        rows(GOOD_HEADER, "-180,0,1", "10,0,1", "10,0,1", "180,0,1"),
        ["row 3, column alpha_deg", "strictly increasing"],
    ),
    "decreasing": (
        rows(GOOD_HEADER, "-180,0,1", "10,0,1", "5,0,1", "180,0,1"),
        ["row 3, column alpha_deg", "not greater than 10 (row 2)"],
    ),
    "first above -180": (
        rows(GOOD_HEADER, "-170,0,1", "180,0,1"),
        ["row 1, column alpha_deg", "-170 must be <= -180"],
    ),
    "first just above -180": (
        rows(GOOD_HEADER, "-179.999999,0,1", "180,0,1"),
        ["row 1, column alpha_deg", "must be <= -180"],
    ),
    "last below 180": (
        rows(GOOD_HEADER, "-180,0,1", "0,0,1", "170,0,1"),
        ["row 3, column alpha_deg", "170 must be >= 180"],
    ),
    "cl too large": (
        rows(GOOD_HEADER, "-180,0,1", "0,10.5,1", "180,0,1"),
        ["row 2, column cl", "10.5 is outside [-10, 10]"],
    ),
    "cd too large": (
        rows(GOOD_HEADER, "-180,0,1", "0,0,11", "180,0,1"),
        ["row 2, column cd", "outside"],
    ),
    "cd negative": (
        rows(GOOD_HEADER, "-180,0,1", "0,0,-0.1", "180,0,1"),
        ["row 2, column cd", "-0.1 must be >= 0"],
    ),
}


@pytest.mark.parametrize("case", list(MALFORMED), ids=list(MALFORMED))
def test_table_malformed(tmp_path: Path, case: str):
    text, expected = MALFORMED[case]
    path = write(tmp_path, text, name="bad polar.csv")
    with pytest.raises(DataError) as info:
        load_polar_table(path)
    err = info.value
    assert len(err.problems) == 1, err.problems
    message = err.problems[0]
    assert "\n" not in message
    assert str(path) in message
    for fragment in expected:
        assert fragment in message


def test_table_missing_file(tmp_path: Path):
    path = tmp_path / "nope.csv"
    with pytest.raises(DataError, match="no such polar table file") as info:
        load_polar_table(path)
    assert str(path) in str(info.value)
    with pytest.raises(DataError, match="not a file"):
        load_polar_table(tmp_path)


def test_table_one_line_per_problem(tmp_path: Path):
    text = rows(GOOD_HEADER, "-170,0,1", "0,x,-1", "-5,20,1", "170,0,inf")
    with pytest.raises(DataError) as info:
        load_polar_table(write(tmp_path, text))
    problems = info.value.problems
    expected = [
        "row 2, column cl",  # 'x' not a number
        "row 2, column cd",  # -1 < 0
        "row 3, column cl",  # 20 outside
        "row 3, column alpha_deg",  # -5 not > 0
        "row 4, column cd",  # inf
        "row 1, column alpha_deg",  # -170 > -180
        "row 4, column alpha_deg",  # 170 < 180
    ]
    assert len(problems) == len(expected), problems
    for fragment in expected:
        assert sum(fragment in p for p in problems) >= 1, (fragment, problems)
    assert all("\n" not in p for p in problems)


def test_table_problem_list_is_capped(tmp_path: Path):
    body = [f"{d},0,-1" for d in range(-180, 181)]
    with pytest.raises(DataError) as info:
        load_polar_table(write(tmp_path, rows(GOOD_HEADER, *body)))
    problems = info.value.problems
    assert len(problems) == 26
    assert problems[-1].endswith("and 336 more problems")


def test_polar_table_direct_construction():
    table = PolarTable(alpha=np.array([-math.pi, math.pi]), cl=np.zeros(2), cd=np.ones(2))
    assert table.alpha.dtype == np.float64
    with pytest.raises(ValueError, match="read-only"):
        table.cl[0] = 1.0
    with pytest.raises(DataError, match="cd has 3 entries"):
        PolarTable(alpha=np.array([-1.0, 1.0]), cl=np.zeros(2), cd=np.ones(3))
    with pytest.raises(DataError, match="strictly increasing"):
        PolarTable(alpha=np.array([1.0, -1.0]), cl=np.zeros(2), cd=np.ones(2))


# --------------------------------------------------------------------------- make_polar


def test_make_polar_dickinson():
    polar = make_polar(Aero())
    assert isinstance(polar, Polar) and polar.name == "dickinson"
    cl, cd = polar(np.radians([45.0, 120.0]))
    np.testing.assert_allclose(cl, [0.225 + 1.58 * sind(88.65), -(0.225 + 1.58 * sind(120.6))])
    np.testing.assert_allclose(cd, [1.92 - 1.55 * cosd(81.98), 1.92 - 1.55 * cosd(112.58)])
    raw = make_polar(Aero(dickinson_extension="raw"))
    cl_raw, _ = raw(math.radians(120.0))
    assert as_float(cl_raw) == pytest.approx(0.225 + 1.58 * sind(248.4), abs=TOL)


def test_make_polar_sinusoidal():
    polar = make_polar(Aero(polar="sinusoidal", cl_max=1.5, cd0=0.2, cd90=3.0))
    assert polar.name == "sinusoidal"
    cl, cd = polar(math.radians(30.0))
    assert as_float(cl) == pytest.approx(1.5 * math.sqrt(3) / 2, abs=TOL)
    assert as_float(cd) == pytest.approx(0.2 + 2.8 / 4, abs=TOL)


def test_make_polar_linear():
    polar = make_polar(Aero(polar="linear", lift_slope_per_rad=5.0, cd0_linear=0.01))
    assert polar.name == "linear"
    cl, cd = polar([[0.1, -0.1]])
    np.testing.assert_allclose(cl, [[0.5, -0.5]], atol=TOL)
    np.testing.assert_allclose(cd, [[0.01, 0.01]], atol=TOL)


def test_make_polar_table_resolves_relative_path_and_loads_once(tmp_path: Path):
    folder = tmp_path / "polars"
    folder.mkdir()
    path = write(folder, sinusoidal_csv(1.8, 0.4, 3.4), name="flat.csv")
    config = Config(
        source_dir=str(tmp_path), aero=Aero(polar="table", table_file="polars/flat.csv")
    )
    seen: list[str] = []

    def resolver(name: str) -> Path:
        seen.append(name)
        return config.resolve_path(name)

    polar = make_polar(config.aero, resolver)
    assert polar.name == "table"
    assert seen == ["polars/flat.csv"]
    path.unlink()  # loaded once: the polar no longer needs the file
    cl, cd = polar(math.radians(45.0))
    assert as_float(cl) == pytest.approx(1.8, abs=1e-12)
    assert as_float(cd) == pytest.approx(0.4 + 3.0 / 2, abs=1e-12)


def test_make_polar_table_default_resolver_is_cwd(tmp_path: Path, monkeypatch):
    write(tmp_path, sinusoidal_csv(1.0, 0.0, 2.0), name="p.csv")
    monkeypatch.chdir(tmp_path)
    polar = make_polar(Aero(polar="table", table_file="p.csv"))
    cl, _ = polar(math.radians(-45.0))
    assert as_float(cl) == pytest.approx(-1.0, abs=1e-12)


def test_make_polar_table_errors(tmp_path: Path):
    config = Config(source_dir=str(tmp_path), aero=Aero(polar="table", table_file="missing.csv"))
    with pytest.raises(DataError, match=r"missing\.csv: no such polar table file"):
        make_polar(config.aero, config.resolve_path)
    with pytest.raises(ConfigError, match="table_file"):
        make_polar(Aero.model_construct(polar="table", table_file=None))
    with pytest.raises(ConfigError, match="must be one of"):
        make_polar(Aero.model_construct(polar="xfoil"))  # type: ignore[arg-type]
