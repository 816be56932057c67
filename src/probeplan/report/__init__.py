"""A run's report: ``report.md`` (images as files beside it) and ``report.html`` (one page, images inline).

Both are made from the run JSON (``run.json``) and the files the run wrote, so
a report can be rebuilt from a finished run with :func:`write_reports`.
"""

from __future__ import annotations

from pathlib import Path

from ..model import ProbeplanError
from .blocks import to_html, to_markdown
from .content import build


def write_reports(run: dict, out_dir: Path) -> dict[str, Path]:
    """Write ``report.md`` and ``report.html`` for ``run`` into ``out_dir``; return their paths."""
    out_dir = Path(out_dir)
    title, blocks = build(run)
    paths = {"report_md": out_dir / "report.md", "report_html": out_dir / "report.html"}
    try:
        paths["report_md"].write_text(to_markdown(blocks, out_dir))
        paths["report_html"].write_text(to_html(blocks, title))
    except OSError as e:
        raise ProbeplanError(f"cannot write the report into {out_dir}: {e.strerror or e}") from None
    return paths


__all__ = ["write_reports"]
