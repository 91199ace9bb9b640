"""Figures: the whole benchmark window shown, nothing clipped, units on every axis, phase
bands named, a colour bar where colour means time, integer count ticks, legends off the data.

Checks run on the matplotlib Figure each plotting module builds (``*_figure``).
"""

from __future__ import annotations

import re

import numpy as np
import pyarrow as pa
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from rh2_sim.planning.figure import plan_figure
from rh2_sim.studies.benchmark import run_benchmark
from rh2_sim.studies.figures import fig5_figure
from rh2_sim.studies.robustness.report import fig6_figure
from rh2_sim.studies.scenario import load_scenario
from rh2_sim.walk.figures import fig8_figure, fig9_figure

UNIT = re.compile(r"\[[^\]]+\]")


def _drawn(fig):
    canvas = FigureCanvasAgg(fig)  # what savefig renders PNGs with
    canvas.draw()
    return canvas.get_renderer()


def _data_axes(fig):
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]


def assert_legends_off_data(fig):
    renderer = _drawn(fig)
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    assert legends, "the figure has no legend"
    for leg in legends:
        box = leg.get_window_extent(renderer)
        for ax in fig.axes:
            assert not box.overlaps(ax.bbox), (
                f"legend {[t.get_text() for t in leg.get_texts()][:3]} lies on the axes "
                f"{ax.get_ylabel()!r}")


def assert_units_on_y(fig):
    for ax in _data_axes(fig):
        if ax.lines or ax.patches:
            assert UNIT.search(ax.get_ylabel()), f"no [unit] in y-label {ax.get_ylabel()!r}"


def band_names(fig) -> set[str]:
    """Names written along the axes' tops (secondary x-axes), whitespace normalised."""
    _drawn(fig)
    return {" ".join(t.get_text().split()) for ax in fig.axes for child in ax.child_axes
            for t in child.get_xticklabels() if t.get_text()}


def assert_nothing_clipped(fig):
    for ax in _data_axes(fig):
        lo, hi = sorted(ax.get_ylim())
        for line in ax.lines:
            y = np.asarray(line.get_ydata(), float)
            x = np.asarray(line.get_xdata(), float)
            x0, x1 = sorted(ax.get_xlim())
            y = y[np.isfinite(y) & (x >= x0) & (x <= x1)] if x.shape == y.shape else y
            if y.size:
                assert lo <= y.min() and y.max() <= hi, (
                    f"{line.get_label()!r} leaves {ax.get_ylabel()!r}: "
                    f"[{y.min():.3g}, {y.max():.3g}] vs ylim [{lo:.3g}, {hi:.3g}]")


@pytest.fixture(scope="module")
def fig5():
    result = run_benchmark(load_scenario("feasible"), ["pid", "ipid"], duration_s=1.6,
                           pre_roll_s=0.5)
    fig = fig5_figure(result)
    yield result, fig


def test_fig5_shows_the_whole_run(fig5):
    result, fig = fig5
    stop = result.scenario.pre_roll_s + result.scenario.duration_s
    assert stop > 2.0  # longer than the detail span, so the check means something
    spans = [sorted(ax.get_xlim()) for ax in _data_axes(fig)]
    assert any(a <= 1e-9 and b >= stop - 1e-9 for a, b in spans), spans


def test_fig5_clips_nothing_and_uses_degrees(fig5):
    _, fig = fig5
    assert_nothing_clipped(fig)
    assert_units_on_y(fig)
    angles = [ax.get_ylabel() for ax in _data_axes(fig) if "θ" in ax.get_ylabel()
              or "|e|" in ax.get_ylabel()]
    assert angles and all("[deg]" in lab for lab in angles), angles


def test_fig5_names_its_bands_and_keeps_legends_off_the_data(fig5):
    _, fig = fig5
    assert {"pre-roll", "Table 1 window"} <= band_names(fig)
    assert_legends_off_data(fig)


def test_fig6_counts_on_integer_ticks():
    rng = np.random.default_rng(1)
    j = np.r_[rng.uniform(0.0, 0.9, 5), 1.5, np.inf]  # a few samples: counts of 0..3
    table = pa.table({"controller": ["pidff"] * 7 + ["ipid"] * 7,
                      "j_tot": np.r_[j, j[::-1]]})
    fig = fig6_figure(table, ["pidff", "ipid"], 0.2)
    _drawn(fig)
    for ax in _data_axes(fig):
        lo, hi = ax.get_ylim()
        ticks = [v for v in ax.get_yticks() if lo <= v <= hi]
        assert len(ticks) >= 2 and all(float(v).is_integer() for v in ticks), ticks
    assert_units_on_y(fig)
    assert_legends_off_data(fig)


@pytest.fixture(scope="module")
def walk(default_walk_result):
    """The default walk, whole (shared with other files: tests/conftest.py)."""
    return default_walk_result


def test_fig8_names_every_phase_in_degrees_legend_off_data(walk):
    fig = fig8_figure(walk)
    names = {n.replace("_", " ") for n in walk.phase_windows_s}
    assert names <= band_names(fig)
    assert_units_on_y(fig)
    assert_legends_off_data(fig)


def test_fig9_has_a_time_colour_bar_and_named_phases(walk):
    fig = fig9_figure(walk)
    bars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert len(bars) == 1 and "time [s]" in bars[0].get_ylabel()
    w = walk.phase_windows_s
    lo, hi = bars[0].get_ylim()
    assert lo == pytest.approx(w["pre_roll"][0]) and hi >= w["final_double_support"][1] - 0.1
    names = {n.replace("_", " ") for n in w}
    assert names <= band_names(fig)
    assert_units_on_y(fig)
    assert_legends_off_data(fig)


def test_plan_figure_joint_references_in_degrees(walk):
    fig = plan_figure(walk.plan)
    refs = [ax.get_ylabel() for ax in fig.axes if "θ_d" in ax.get_ylabel()]
    assert len(refs) == 2 and all("[deg]" in r for r in refs)
    assert {"single support", "final double support"} <= band_names(fig)
    assert_units_on_y(fig)
    assert_legends_off_data(fig)


def test_fig8_of_the_papers_step_is_the_swing_legs_three_joints(walk):
    fig = fig8_figure(walk)
    side = walk.plan.gait.footsteps[0].foot
    angles = [ax.get_ylabel() for ax in fig.axes if ax.get_ylabel().endswith("[deg]")
              and not ax.get_ylabel().startswith("error")]
    assert angles == [f"{side} knee [deg]", f"{side} ankle roll [deg]",
                      f"{side} ankle pitch [deg]"]
