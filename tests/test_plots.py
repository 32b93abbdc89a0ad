"""The figures a user draws next (issue 18 items 10, 11): `--plot` on sweep and efficiency,
infeasible points as gaps with markers, legends clear of the curves."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure
from typer.testing import CliRunner

import hfwr
from hfwr import cli
from hfwr.output import plots

runner = CliRunner()


def legends_clear_of_axes(fig: Figure) -> None:
    """Every legend lies outside every axes that draws data (a spare, hidden axes may hold
    one)."""
    fig.draw_without_rendering()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    assert legends
    for leg in legends:
        box = leg.get_window_extent()
        for ax in fig.axes:
            if not ax.axison or not (ax.lines or ax.patches or ax.collections):
                continue
            assert not box.overlaps(ax.get_window_extent()), (leg, ax.get_title())


@pytest.fixture(scope="module")
def small_sweep() -> Any:
    cfg = hfwr.load_config()
    from hfwr.analysis.optimal_ratio import sweep_with_optimum

    return sweep_with_optimum(cfg, [15.0, 30.0], [0.0, 0.1, 0.5, 0.9, 1.0])


def test_gapped_never_joins_an_infeasible_point() -> None:
    fig = Figure()
    ax = fig.subplots()
    x = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    y = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    ok = np.array([True, True, False, True, True])
    conv = np.array([True, True, True, True, False])
    counts = plots.gapped(ax, x, y, ok, conv, color="C0")
    line, crosses, circles = ax.lines
    np.testing.assert_array_equal(np.isnan(line.get_ydata()), [False, False, True, False, True])
    np.testing.assert_array_equal(crosses.get_xdata(), [0.5])
    assert crosses.get_marker() == "x" and crosses.get_linestyle() == "None"
    np.testing.assert_array_equal(circles.get_xdata(), [1.0])
    assert counts == {"infeasible": 1, "unconverged": 1}


def test_sweep_figure_gaps_and_legend(small_sweep: Any) -> None:
    ds, opt = small_sweep
    fig = plots.sweep_figure(ds, opt)
    assert len(fig.axes) == 3
    lift_ax = fig.axes[0]
    feasible30 = ds["feasible"].sel(power=30.0).values
    assert not feasible30.all()  # 30 W has infeasible points: they must be gaps
    line30 = next(ln for ln in lift_ax.lines if ln.get_label() == "30 W")
    np.testing.assert_array_equal(np.isnan(line30.get_ydata()), ~feasible30)
    legends_clear_of_axes(fig)


def test_efficiency_figure_marks_unreachable_targets_along_the_bottom() -> None:
    cfg = hfwr.load_config()
    eff = hfwr.efficiency(cfg, lifts=[30.0, 40.0], ratios=[0.0, 0.5, 0.9])
    fig = plots.efficiency_figure(eff.dataset, eff.targets)
    ax = fig.axes[0]
    ok = eff.dataset["feasible"].sel(lift=40.0).values
    assert not ok.all()
    line = next(ln for ln in ax.lines if ln.get_label() == "40 g")
    np.testing.assert_array_equal(np.isnan(line.get_ydata()), ~ok)
    legends_clear_of_axes(fig)


def test_point_figure_legends_are_beside_the_panels() -> None:
    op = hfwr.operating_point(hfwr.load_config(), 15.0, 0.7)
    legends_clear_of_axes(plots.point_figure(op))


@pytest.mark.parametrize("command", [["sweep", "--power", "15"], ["efficiency", "--lift", "30"]])
def test_plot_option_writes_a_png(command: list[str], tmp_path: Path) -> None:
    png = tmp_path / "f.png"
    res = runner.invoke(cli.app, [*command, "--ratios", "0,0.5,1", "--plot", str(png), "-q"])
    assert res.exit_code == 0, res.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("command", [["sweep", "--power", "15"], ["efficiency", "--lift", "30"]])
def test_plot_suffix_is_checked_before_solving(
    command: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The bad suffix is refused before any model is built (no model: nothing was solved;
    checked by a build_model that fails, not by a time limit)."""
    import hfwr.readings

    def no_model(*args: object, **kwargs: object) -> None:
        raise AssertionError("a model was built before --plot was checked")

    monkeypatch.setattr(hfwr.readings, "build_model", no_model)
    res = runner.invoke(cli.app, [*command, "--plot", str(tmp_path / "f.txt")])
    assert res.exit_code == 2 and "--plot" in res.stderr and ".png" in res.stderr
    assert not list(tmp_path.iterdir())
    ok = runner.invoke(cli.app, [*command, "--ratios", "0,1", "--plot", str(tmp_path / "f.png")])
    assert isinstance(ok.exception, AssertionError)  # the guard does see a real solve
