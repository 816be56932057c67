"""Where the knowledge base file lives: ``--kb PATH``, else ``$PROBEPLAN_KB``, else the user's data directory."""

from __future__ import annotations

import os
from pathlib import Path

import platformdirs

#: The environment variable that overrides the default location.
ENV_VAR = "PROBEPLAN_KB"
FILE_NAME = "kb.sqlite"


def default_kb_path() -> Path:
    """``<user data dir>/probeplan/kb.sqlite`` (e.g. ``~/.local/share/probeplan/kb.sqlite`` on Linux)."""
    return platformdirs.user_data_path("probeplan") / FILE_NAME


def resolve_kb_path(path: str | os.PathLike[str] | None = None) -> Path:
    """The file to use: ``path`` if given, else ``$PROBEPLAN_KB`` if set and non-empty, else the default."""
    if path is not None and str(path) != "":
        return Path(path).expanduser()
    env = os.environ.get(ENV_VAR, "").strip()
    if env:
        return Path(env).expanduser()
    return default_kb_path()
