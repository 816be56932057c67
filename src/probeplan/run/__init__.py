"""The end-to-end run (paper Fig. 2): :func:`run` with :class:`RunOptions` → the run JSON, files and report."""

from __future__ import annotations

from typing import Any

from .options import RunOptions

__all__ = ["RUN_FORMAT", "RunOptions", "run"]


def __getattr__(name: str) -> Any:
    # The pipeline loads the lab and perception; `probeplan plan`, which needs only .planning, should not pay for them.
    if name in ("RUN_FORMAT", "run"):
        from . import pipeline

        return getattr(pipeline, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
