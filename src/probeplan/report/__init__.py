"""A run's report: ``report.md`` (images as files beside it) and ``report.html`` (one page, images inline).

Both are made from the run's :class:`~probeplan.result.RunResult` and the files
the run wrote; a report can be rebuilt from a finished run by passing its
``run.json`` (as a dict) to :func:`write_reports`.
"""

from __future__ import annotations

from pathlib import Path

from typing import Any

from ..fileio import write_atomically
from ..model import ProbeplanError
from ..result import RunResult
from .blocks import to_html, to_markdown
from .content import build


def write_reports(run: RunResult | dict[str, Any], out_dir: Path) -> dict[str, Path]:
    """Write ``report.md`` and ``report.html`` for ``run`` (a result, or a run JSON) into ``out_dir``; return their paths."""
    out_dir = Path(out_dir)
    title, blocks = build(run if isinstance(run, RunResult) else RunResult.from_dict(run))
    paths = {"report_md": out_dir / "report.md", "report_html": out_dir / "report.html"}
    try:
        if not out_dir.is_dir():
            raise NotADirectoryError(2, "No such directory")
        write_atomically(paths["report_md"], to_markdown(blocks, out_dir))
        write_atomically(paths["report_html"], to_html(blocks, title))
    except OSError as e:
        raise ProbeplanError(f"cannot write the report into {out_dir}: {e.strerror or e}") from None
    return paths


__all__ = ["write_reports"]
