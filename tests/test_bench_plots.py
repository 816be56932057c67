"""Bench figures: 95 % Wilson intervals, trial counts, an explicit "no data" mark, and curves that stay
distinguishable where they coincide."""

from __future__ import annotations

import pytest
from PIL import Image

from probeplan.bench import plots
from probeplan.bench.plots import NO_DATA, curves, grouped_bars, wilson


@pytest.mark.parametrize("rate, n, low, high", [
    (0.0, 10, 0.0, 27.75), (100.0, 10, 72.25, 100.0), (50.0, 10, 23.66, 76.34), (90.0, 100, 82.56, 94.48),
])
def test_wilson_intervals_match_the_formula(rate, n, low, high):
    lo, hi = wilson(rate, n)
    assert lo == pytest.approx(low, abs=0.01) and hi == pytest.approx(high, abs=0.01)


def test_wilson_without_trials_says_nothing():
    assert wilson(50.0, 0) == (0.0, 100.0)


@pytest.fixture
def captured(monkeypatch):
    """The axes each plot draws, kept before the figure is saved and closed."""
    axes = []
    save = plots._save

    def keep(fig, ax, path, *, legend_size):
        axes.append(ax)
        return save(fig, ax, path, legend_size=legend_size)

    monkeypatch.setattr(plots, "_save", keep)
    return axes


def test_bars_carry_intervals_counts_and_mark_missing_data(tmp_path, captured):
    path = grouped_bars(tmp_path / "bars.png", "probing", ["1", "2", "3"], {"measured": [100.0, 0.0, None]},
                        paper_series={"robot": [80.0, None, 60.0]}, counts={"measured": [10, 10, None]})
    with Image.open(path) as img:
        assert img.format == "PNG" and img.size[0] > 300
    ax = captured[0]
    texts = [t.get_text() for t in ax.texts]
    assert texts.count(NO_DATA) == 2                      # ours at 3, the paper's at 2
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks[:2] == ["1\nn=10", "2\nn=10"] and ticks[2] == "3"
    # the 0 % bar has an interval reaching up to Wilson's upper bound and a visible stub
    segments = [seg for coll in ax.collections for seg in coll.get_segments()]
    assert any(abs(s[0][1] - 0.0) < 1e-9 and abs(s[1][1] - 27.75) < 0.01 for s in segments)
    stubs = [line for line in ax.lines if list(line.get_ydata()) == [0.6, 0.6]]
    assert len(stubs) == 1
    assert "Wilson" in ax.get_title()


def test_bars_of_different_counts_in_one_group_are_labelled_one_by_one(tmp_path, captured):
    grouped_bars(tmp_path / "bars.png", "t", ["A"], {"x": [50.0], "y": [70.0]}, counts={"x": [10], "y": [20]})
    ax = captured[0]
    assert {"10", "20"} <= {t.get_text() for t in ax.texts}
    assert [t.get_text() for t in ax.get_xticklabels()] == ["A"]


def test_coinciding_curves_stay_apart_and_show_their_bands(tmp_path, captured):
    same = [100.0, 100.0, 100.0]
    curves(tmp_path / "c.png", "replanning", [0, 1, 2], {"offline: Case I kept": same, "offline: success": same},
           paper_series={"success": [76.0, 90.0, 96.0]}, counts={"offline: Case I kept": [10] * 3,
                                                               "offline: success": [10] * 3})
    ax = captured[0]
    ours = [line for line in ax.lines if line.get_label().startswith("offline")]
    assert len(ours) == 2
    a, b = (list(line.get_xdata()) for line in ours)
    assert all(x != y for x, y in zip(a, b))              # shifted sideways: neither hides the other
    assert ours[0].get_marker() != ours[1].get_marker() and ours[0].get_linestyle() != ours[1].get_linestyle()
    assert len(ax.collections) >= 2                        # one Wilson band each
    assert "n = 10 trials per point" in ax.get_title()


def test_a_missing_point_on_a_curve_is_marked(tmp_path, captured):
    curves(tmp_path / "c.png", "t", [0, 1], {"llm": [50.0, None]}, counts={"llm": [4, None]})
    assert [t.get_text() for t in captured[0].texts] == [NO_DATA]
