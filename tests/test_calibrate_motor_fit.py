"""Tests of hfwr.calibrate.motor_fit: the Eq 17-18 line fits (paper coefficients back to 4
significant figures, intervals that cover the truth, the refit through the origin)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from calibrate_data import CFG, EQ, bench_file, one_line, sig, write
from hfwr.calibrate import fit_line, fit_motor, load_bench_csv
from hfwr.errors import DataError


def test_noiseless_eq17_18_returns_paper_coefficients_to_4_sf(tmp_path: Path) -> None:
    path = bench_file(tmp_path / "bench.csv", np.arange(0.0, 100.1, 10.0))
    fit = fit_motor(load_bench_csv(path), CFG)
    for q, (a, b) in EQ.items():
        f = fit.fits[q]
        assert sig(f.slope) == sig(a), (q, f.slope)
        if q == "frequency":  # printed 3.386e-16: zero to machine precision
            assert abs(f.offset) < 1e-12
        else:
            assert sig(f.offset) == sig(b), (q, f.offset)
        assert f.r2 == pytest.approx(1.0, abs=1e-12)
    m = fit.config.motors
    assert sig(m.current_slope_a_per_pct) == sig(0.08811)
    assert sig(m.voltage_offset_v) == sig(0.1742)
    assert sig(m.torque_slope_nm_per_pct) == sig(0.00143)
    assert fit.kept == ()


def test_noisy_motor_fit_covers_true_values_with_its_95pct_intervals(tmp_path: Path) -> None:
    noise = {"current": 0.02, "voltage": 0.01, "frequency": 0.15, "torque": 3e-5}
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 5.0), noise, seed=20261214)
    fit = fit_motor(load_bench_csv(path), CFG)
    for q, (a, b) in EQ.items():
        f = fit.fits[q]
        assert f.slope_ci95[0] <= a <= f.slope_ci95[1], (q, a, f.slope_ci95)
        assert f.offset_ci95[0] <= max(b, 0.0) <= f.offset_ci95[1] or f.offset_fixed, q
        assert f.slope_ci95[0] < f.slope < f.slope_ci95[1]
        assert f.r2 > 0.99
        # standard errors agree with scipy's linregress
        if not f.offset_fixed:
            lr = stats.linregress(f.throttle, f.measured)
            assert f.slope == pytest.approx(lr.slope, rel=1e-10)
            assert f.offset == pytest.approx(lr.intercept, rel=1e-8, abs=1e-14)
            assert f.slope_stderr == pytest.approx(lr.stderr, rel=1e-8)
            assert f.offset_stderr == pytest.approx(lr.intercept_stderr, rel=1e-8)
            assert f.r2 == pytest.approx(lr.rvalue**2, rel=1e-10)


def test_negative_offset_consistent_with_zero_is_fitted_through_origin(tmp_path: Path) -> None:
    thr = np.array([10.0, 20.0, 30.0, 40.0])
    f_meas = 0.2 * thr + np.array([-0.05, 0.04, -0.06, 0.02])  # offset about -0.04 +- 0.07
    text = "throttle_pct,current_a,voltage_v,frequency_hz\n" + "".join(
        f"{t},{0.08811 * t + 0.5217},{0.02817 * t + 0.1742},{f}\n"
        for t, f in zip(thr, f_meas, strict=True)
    )
    fit = fit_motor(load_bench_csv(write(tmp_path / "b.csv", text)), CFG)
    f = fit.fits["frequency"]
    assert f.offset_fixed and f.offset == 0.0 and f.offset_stderr is None
    assert f.slope == pytest.approx(float(thr @ f_meas / (thr @ thr)))
    assert any("frequency_hz" in w for w in fit.warnings)
    assert fit.config.motors.frequency_offset_hz == 0.0
    # torque not measured: kept from the base configuration
    assert fit.kept == ("torque_slope_nm_per_pct", "torque_offset_nm")
    assert fit.config.motors.torque_slope_nm_per_pct == CFG.motors.torque_slope_nm_per_pct


def test_significantly_negative_offset_is_a_clear_error(tmp_path: Path) -> None:
    text = "throttle_pct,current_a,voltage_v\n" + "".join(
        f"{t},{0.088 * t - 0.5 + 0.001 * (-1) ** t},{0.028 * t + 0.17}\n" for t in range(10, 60, 10)
    )
    with pytest.raises(DataError) as err:
        fit_motor(load_bench_csv(write(tmp_path / "b.csv", text)), CFG)
    msg = one_line(err)
    assert "current_a" in msg and "negative" in msg and "current_offset_a" in msg


def test_motor_fit_needs_three_rows_and_two_throttles(tmp_path: Path) -> None:
    two = write(tmp_path / "two.csv", "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n20,2.3,0.7\n")
    with pytest.raises(DataError, match="at least 3"):
        fit_motor(load_bench_csv(two), CFG)
    same = write(
        tmp_path / "same.csv", "throttle_pct,current_a,voltage_v\n10,1.4,0.46\n10,1.5,0.5\n10,1,1\n"
    )
    with pytest.raises(DataError, match="two throttles"):
        fit_line(load_bench_csv(same), "current")
    flat = write(
        tmp_path / "flat.csv", "throttle_pct,current_a,voltage_v\n10,3,0.46\n20,2,0.7\n30,1,1\n"
    )
    with pytest.raises(DataError, match="slope"):
        fit_motor(load_bench_csv(flat), CFG)


# --------------------------------------------------------------------------- issue 17


def test_json_summarises_residuals_and_lists_rows_on_request(tmp_path: Path) -> None:
    """Item 14: the JSON held every row's residual (77 MB at 10^5 rows)."""
    path = bench_file(tmp_path / "bench.csv", np.arange(10.0, 100.1, 5.0), {"current": 0.02})
    fit = fit_motor(load_bench_csv(path), CFG)
    line = fit.fits["current"]
    summary = fit.to_dict()["fits"]["current"]["residuals"]
    k = int(np.argmax(np.abs(line.residuals)))
    assert summary == {
        "n": line.n,
        "rms": pytest.approx(float(np.sqrt(np.mean(line.residuals**2))), rel=1e-12),
        "max_abs": pytest.approx(abs(float(line.residuals[k])), rel=1e-12),
        "max_abs_line": int(line.lines[k]),
        "unit": "A",
    }
    assert "residual_rows" not in fit.to_dict()["fits"]["current"]
    rows = fit.to_dict(rows=True)["fits"]["current"]["residual_rows"]
    assert len(rows) == line.n and rows[k]["line"] == summary["max_abs_line"]


def test_a_column_that_does_not_change_is_refused(tmp_path: Path) -> None:
    """Item 11: a constant column fitted a slope of rounding noise with R² null."""
    text = "throttle_pct,current_a,voltage_v\n" + "".join(
        f"{t},1.5,{0.5 + 0.01 * t}\n" for t in (10, 20, 30, 40)
    )
    with pytest.raises(DataError, match=r"current_a = 1\.5 A") as err:
        fit_line(load_bench_csv(write(tmp_path / "flat.csv", text)), "current")
    assert "change with the throttle" in one_line(err)


def test_tiny_values_give_finite_statistics_or_one_line(tmp_path: Path) -> None:
    """Item 11: values near the floating-point limits gave a null R² (finite statistics or a
    one-line DataError, never a NaN)."""
    for scale in (1e-150, 1e-300):
        text = "throttle_pct,current_a,voltage_v\n" + "".join(
            f"{t},{t * scale * (1 + 0.01 * (t % 3))},{t * scale}\n" for t in (10, 20, 30, 40, 50)
        )
        data = load_bench_csv(write(tmp_path / "tiny.csv", text))
        try:
            fit = fit_line(data, "current")
        except DataError as err:
            assert "\n" not in str(err) and "current_a" in str(err)
            continue
        assert np.isfinite([fit.slope, fit.offset, fit.slope_stderr, fit.r2]).all()
        assert 0.9 < fit.r2 <= 1.0
