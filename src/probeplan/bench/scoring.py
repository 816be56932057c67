"""Small scoring helpers shared by the benchmarks."""

from __future__ import annotations

from ..model import ObjectName


def pct(n: int | float, d: int | float) -> float | None:
    """``n / d`` in percent, rounded to two decimals; None when there is nothing to divide by."""
    return None if not d else round(100.0 * n / d, 2)


def name_parts_ok(truth: str, predicted: str | None) -> tuple[bool, bool, bool]:
    """(dimension right, shape right, colour right) of a predicted name; all False when nothing was predicted."""
    if not predicted:
        return False, False, False
    t, p = ObjectName.parse(truth), ObjectName.parse(predicted)
    return t.dimension == p.dimension, t.shape == p.shape, t.color == p.color


def index_order(index: str) -> tuple[int, str]:
    """Sort key for paper indices: 1, 2, …, 14, then A, B, C, then anything else by name."""
    return (int(index), "") if index.isdigit() else (1000, index)
