"""The end-to-end run (paper Fig. 2): :func:`run` with :class:`RunOptions` → the run JSON, files and report."""

from .options import RunOptions
from .pipeline import RUN_FORMAT, run

__all__ = ["RUN_FORMAT", "RunOptions", "run"]
