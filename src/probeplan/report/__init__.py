"""A run's report: ``report.md`` (images as files beside it) and ``report.html`` (one page, images inline).

Both are made from the run's :class:`~probeplan.result.RunResult` and the files
the run wrote; a report can be rebuilt from a finished run by passing its
``run.json`` (as a dict) to :func:`write_reports`.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from ..fileio import write_atomically
from ..model import ProbeplanError
from ..result import RunResult
from .blocks import ImagePolicy, to_html, to_markdown
from .content import build


def image_roots(run: dict[str, Any], out_dir: Path) -> tuple[Path, ...]:
    """The folders a report may take images from: the run's output folder and the knowledge base's."""
    roots = [Path(out_dir)]
    if run.get("out"):
        roots.append(Path(run["out"]))
    if run.get("kb"):
        roots.append(Path(run["kb"]).parent)
    return tuple(roots)


def write_reports(run: RunResult | dict[str, Any], out_dir: Path, warnings: list[str] | None = None) -> dict[str, Path]:
    """Write ``report.md`` and ``report.html`` for ``run`` (a result, or a run JSON) into ``out_dir``; return their paths.

    Images outside the run's and the knowledge base's folders, and files that are not PNGs,
    are left out with a warning (printed on stderr and appended to ``warnings``). The files
    are written atomically: a symlink in their place is replaced, never written through.
    """
    out_dir = Path(out_dir)
    title, blocks = build(run if isinstance(run, RunResult) else RunResult.from_dict(run))
    paths = {"report_md": out_dir / "report.md", "report_html": out_dir / "report.html"}
    policy = ImagePolicy(image_roots(run.to_dict() if isinstance(run, RunResult) else run, out_dir))
    if not out_dir.is_dir():
        raise ProbeplanError(f"cannot write the report into {out_dir}: no such directory")
    try:
        write_atomically(paths["report_md"], to_markdown(blocks, out_dir, policy))
        write_atomically(paths["report_html"], to_html(blocks, title, policy))
    except OSError as e:
        raise ProbeplanError(f"cannot write the report into {out_dir}: {e.strerror or e}") from None
    for why in policy.refused:
        message = f"report: image left out: {why}"
        print(f"probeplan: warning: {message}", file=sys.stderr)
        if warnings is not None:
            warnings.append(message)
    return paths


__all__ = ["write_reports"]
