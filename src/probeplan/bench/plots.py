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


def grouped_bars(path: Path, title: str, groups: Sequence[str], series: dict[str, Sequence[float | None]],
                 *, paper_series: dict[str, Sequence[float | None]] | None = None, ylabel: str = "success rate (%)",
                 xlabel: str = "", ylim: tuple[float, float] = (0, 105)) -> Path:
    """One group of bars per entry of ``groups``: our series, then the paper's (hatched grey)."""
    use_agg()
    import matplotlib.pyplot as plt
    import numpy as np

    paper_series = paper_series or {}
    names = list(series) + [f"paper: {k}" for k in paper_series]
    n = max(1, len(names))
    width = 0.8 / n
    x = np.arange(len(groups))
    fig, ax = plt.subplots(figsize=(min(14.0, max(6.0, 0.3 * len(groups) * n + 3)), 3.8), dpi=120)
    for i, (label, values) in enumerate(series.items()):
        vals = [np.nan if v is None else v for v in values]
        ax.bar(x - 0.4 + width * (i + 0.5), vals, width, label=label, color=OURS_COLOURS[i % len(OURS_COLOURS)])
    for j, (label, values) in enumerate(paper_series.items()):
        i = len(series) + j
        vals = [np.nan if v is None else v for v in values]
        style = dict(PAPER_STYLE)
        if len(paper_series) > 1:   # several paper series: keep them apart by hatch density
            style["hatch"] = ["//", "\\\\", "xx", "..", "++", "oo"][j % 6]
        ax.bar(x - 0.4 + width * (i + 0.5), vals, width, label=f"paper: {label}", **style)
    ax.set_xticks(x, groups)
    ax.set_ylim(*ylim)
    ax.set_ylabel(ylabel)
    if xlabel:
        ax.set_xlabel(xlabel)
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, ax, path, legend_size=7)


def curves(path: Path, title: str, x: Sequence[int], series: dict[str, Sequence[float]],
           *, paper_series: dict[str, Sequence[float]] | None = None, xlabel: str = "replans",
           ylabel: str = "success rate (%)", ylim: tuple[float, float] = (0, 102)) -> Path:
    """Success against a count (e.g. replans): ours solid with markers, the paper's dashed."""
    use_agg()
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 3.8), dpi=120)
    for i, (label, ys) in enumerate(series.items()):
        ax.plot(x, ys, marker="o", color=OURS_COLOURS[i % len(OURS_COLOURS)], label=label)
    for i, (label, ys) in enumerate((paper_series or {}).items()):
        ax.plot(x, ys, marker="s", linestyle="--", color="#777777", alpha=0.5 + 0.5 * (i % 2),
                label=f"paper: {label}")
    ax.set_xticks(list(x))
    ax.set_ylim(*ylim)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return _save(fig, ax, path, legend_size=8)
