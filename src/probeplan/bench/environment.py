"""The versions and machine behind a set of results, for the report."""

from __future__ import annotations

import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path


def _version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def _git_commit() -> str:
    """The checkout's commit when probeplan runs from a git work tree (an editable install), else ""."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "-C", str(here), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, timeout=5)
        if out.returncode != 0:
            return ""
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):   # no git, or a slow status (a large tree) timed out
        return ""
    return out.stdout.strip() + ("+local changes" if dirty else "")


def environment(executor: dict | None = None, llm: str = "offline") -> dict:
    from .. import __version__

    env = {
        "probeplan": __version__,
        "git_commit": _git_commit(),
        "python": platform.python_version(),
        "mujoco": _version("mujoco"),
        "numpy": _version("numpy"),
        "unified-planning": _version("unified-planning"),
        "openai": _version("openai"),
        "platform": platform.platform(),
        "cpus": os.cpu_count() or 0,
        "llm": llm,
        "model": describe_model(llm),
    }
    if executor:
        env["executor"] = executor
        if executor.get("executor") == "ray":
            env["ray"] = _version("ray")
    env["argv0"] = Path(sys.argv[0]).name if sys.argv else ""
    return env


def describe_model(llm: str) -> str:
    """The model behind an --llm value, as far as it can be told without a network call."""
    from ..llm.spec import parse_llm_spec

    if llm.strip() in ("", "offline"):
        return "none (offline methods)"
    spec = parse_llm_spec(llm)
    if spec.backend == "openai":
        return spec.target
    if spec.backend == "record" and spec.inner is not None:
        return describe_model(str(spec.inner))
    if spec.backend == "replay":
        return _replayed_model(Path(spec.target))
    return str(spec)


def _replayed_model(directory: Path) -> str:
    """The backend recorded in the cassettes of a replay directory."""
    import json

    models = set()
    for p in sorted(directory.glob("*.json"))[:50]:
        try:
            models.add(str(json.loads(p.read_text()).get("meta", {}).get("backend", "unknown")))
        except (OSError, ValueError):
            continue
    return "replay of " + (", ".join(sorted(models)) if models else "an empty cassette directory")
