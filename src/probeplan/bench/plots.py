"""Plot helpers shared by the benchmarks: grouped bars and curves, ours beside the paper's."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

#: Our series in solid colours; the paper's in grey with hatching, so the two never get confused.
OURS_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")
PAPER_STYLE = {"color": "#bbbbbb", "edgecolor": "#555555", "hatch": "//"}


def use_agg() -> None:
    try:
        import matplotlib
    except ImportError:
        from ..model import ProbeplanError

        raise ProbeplanError("the benchmarks' figures need matplotlib: pip install 'probeplan[bench]' "
                             "(make test and make bench install it)") from None
    matplotlib.use("Agg", force=True)


def _save(fig, ax, path: Path, *, legend_size: int) -> Path:
    """Put the legend beside the axes (so it never hides a bar or a point), write the PNG, free the figure."""
    import matplotlib.pyplot as plt

    ax.legend(fontsize=legend_size, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def wilson(rate_pct: float, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval (95 % for z = 1.96) of a success rate given in percent over ``n`` trials,
    in percent. Unlike the normal approximation it stays inside 0–100 and is not empty at 0 % or 100 %."""
    import math

    if n <= 0:
        return (0.0, 100.0)
    p = min(max(rate_pct / 100.0, 0.0), 1.0)
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (100.0 * max(0.0, centre - half), 100.0 * min(1.0, centre + half))


#: How a missing value is drawn: a grey cross on the baseline and the words, so it never looks like 0 %.
NO_DATA = "no data"


def _no_data(ax, x: float, y0: float) -> None:
    ax.plot([x], [y0], marker="x", color="#888888", markersize=5, zorder=4)
    ax.text(x, y0 + 2, NO_DATA, rotation=90, ha="center", va="bottom", fontsize=6, color="#777777", zorder=4)


def _intervals(values: Sequence[float | None], counts: Sequence[int | None]) -> tuple[list[float], list[float]]:
    """The Wilson intervals of ``values`` as (below, above) error-bar lengths; 0 where there is no interval."""
    lo, hi = [], []
    for v, n in zip(values, counts):
        if v is None or not n:
            lo.append(0.0)
            hi.append(0.0)
            continue
        a, b = wilson(v, n)
        lo.append(max(0.0, v - a))
        hi.append(max(0.0, b - v))
    return lo, hi


def grouped_bars(path: Path, title: str, groups: Sequence[str], series: dict[str, Sequence[float | None]],
                 *, paper_series: dict[str, Sequence[float | None]] | None = None, ylabel: str = "success rate (%)",
                 xlabel: str = "", ylim: tuple[float, float] = (0, 105),
                 counts: dict[str, Sequence[int | None]] | None = None) -> Path:
    """One group of bars per entry of ``groups``: our series, then the paper's (hatched grey).

    ``counts`` gives, per series of ours, the trials behind each bar: the bar then carries its 95 % Wilson
    interval, and the trial count is written under the group (``n=10``) or, where the series of a group
    differ, above each bar. A missing value is marked "no data"; a 0 % bar with trials shows a dark stub.
    """
    use_agg()
    import matplotlib.pyplot as plt
    import numpy as np

    paper_series = paper_series or {}
    counts = counts or {}
    names = list(series) + [f"paper: {k}" for k in paper_series]
    n = max(1, len(names))
    width = 0.8 / n
    x = np.arange(len(groups))
    fig, ax = plt.subplots(figsize=(min(14.0, max(6.0, 0.3 * len(groups) * n + 3)), 4.0), dpi=120)
    per_bar_counts = False
    shared: list[int | None] = []
    for g in range(len(groups)):
        ns = {c[g] for c in counts.values() if g < len(c) and c[g]}
        shared.append(ns.pop() if len(ns) == 1 else None)
        per_bar_counts |= len(ns) > 0
    for i, (label, values) in enumerate(series.items()):
        xs = x - 0.4 + width * (i + 0.5)
        vals = [np.nan if v is None else v for v in values]
        colour = OURS_COLOURS[i % len(OURS_COLOURS)]
        ax.bar(xs, vals, width, label=label, color=colour)
        ns = counts.get(label)
        if ns is not None:
            lo, hi = _intervals(values, ns)
            ax.errorbar(xs, [0 if v is None else v for v in values], yerr=[lo, hi], fmt="none", ecolor="#222222",
                        elinewidth=0.8, capsize=2, zorder=3)
        for k, v in enumerate(values):
            if v is None:
                _no_data(ax, xs[k], ylim[0])
            elif v == 0:
                ax.plot([xs[k] - width * 0.4, xs[k] + width * 0.4], [0.6, 0.6], color=colour, lw=2.5, zorder=3)
            if ns is not None and per_bar_counts and k < len(ns) and ns[k] and v is not None:
                top = wilson(v, ns[k])[1]
                ax.text(xs[k], min(top + 1, ylim[1] - 4), f"{ns[k]}", ha="center", va="bottom", fontsize=5.5)
    for j, (label, values) in enumerate(paper_series.items()):
        i = len(series) + j
        xs = x - 0.4 + width * (i + 0.5)
        vals = [np.nan if v is None else v for v in values]
        style = dict(PAPER_STYLE)
        if len(paper_series) > 1:   # several paper series: keep them apart by hatch density
            style["hatch"] = ["//", "\\\\", "xx", "..", "++", "oo"][j % 6]
        ax.bar(xs, vals, width, label=f"paper: {label}", **style)
        for k, v in enumerate(values):
            if v is None:
                _no_data(ax, xs[k], ylim[0])
    labels = [f"{g}\nn={shared[k]}" if counts and shared[k] else str(g) for k, g in enumerate(groups)]
    ax.set_xticks(x, labels, fontsize=8 if len(groups) > 8 else 9)
    ax.set_ylim(*ylim)
    ax.set_ylabel(ylabel)
    if xlabel:
        ax.set_xlabel(xlabel)
    ax.set_title(title + ("\n(bars: 95 % Wilson intervals; n: trials)" if counts else ""), fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, ax, path, legend_size=7)


#: Markers and line styles of our curves, so series that coincide stay distinguishable.
_MARKERS = ("o", "s", "^", "D", "v", "P")
_LINES = ("-", "--", "-.", ":")


def curves(path: Path, title: str, x: Sequence[int], series: dict[str, Sequence[float | None]],
           *, paper_series: dict[str, Sequence[float]] | None = None, xlabel: str = "replans",
           ylabel: str = "success rate (%)", ylim: tuple[float, float] = (0, 102),
           counts: dict[str, Sequence[int | None]] | None = None) -> Path:
    """Success against a count (e.g. replans): ours solid with markers, the paper's dashed grey.

    Series that lie on top of each other stay visible: each of ours is shifted a little sideways, with
    its own marker and line style. ``counts`` (trials per point) adds each point's 95 % Wilson interval
    as a shaded band and the trial count to the title; a missing point is marked "no data".
    """
    use_agg()
    import matplotlib.pyplot as plt

    counts = counts or {}
    fig, ax = plt.subplots(figsize=(7.5, 4.0), dpi=120)
    k = len(series)
    xs_all = list(x)
    trials = sorted({c for ns in counts.values() for c in ns if c})
    for i, (label, ys) in enumerate(series.items()):
        dx = (i - (k - 1) / 2) * 0.07 if k > 1 else 0.0
        xs = [v + dx for v in xs_all]
        colour = OURS_COLOURS[i % len(OURS_COLOURS)]
        pts = [(a, y) for a, y in zip(xs, ys) if y is not None]
        ax.plot([a for a, _ in pts], [y for _, y in pts], marker=_MARKERS[i % len(_MARKERS)],
                linestyle=_LINES[i % len(_LINES)], color=colour, label=label, markersize=5,
                markerfacecolor="white" if i % 2 else colour, zorder=3 + i)
        ns = counts.get(label)
        if ns is not None:
            band = [(a, *wilson(y, n)) for a, y, n in zip(xs, ys, ns) if y is not None and n]
            if band:
                ax.fill_between([b[0] for b in band], [b[1] for b in band], [b[2] for b in band], color=colour,
                                alpha=0.12, lw=0)
        for a, y in zip(xs, ys):
            if y is None:
                _no_data(ax, a, ylim[0])
    paper_series = paper_series or {}
    for i, (label, ys) in enumerate(paper_series.items()):
        dx = (i - (len(paper_series) - 1) / 2) * 0.07 if len(paper_series) > 1 else 0.0
        ax.plot([v + dx for v in xs_all], ys, marker=("s", "^", "v", "D")[i % 4], linestyle=("--", ":")[i % 2],
                color="#777777", alpha=0.5 + 0.5 * (i % 2), label=f"paper: {label}")
    ax.set_xticks(xs_all)
    ax.set_ylim(*ylim)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    note = ""
    if trials:
        note = f"\n(n = {trials[0]} trials per point" if len(trials) == 1 else f"\n(n = {trials[0]}–{trials[-1]} trials"
        note += "; bands: 95 % Wilson intervals)"
    ax.set_title(title + note, fontsize=10)
    ax.grid(alpha=0.3)
    return _save(fig, ax, path, legend_size=8)
