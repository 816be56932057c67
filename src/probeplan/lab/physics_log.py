"""MuJoCo's own warnings (an ill-conditioned flex, an unstable step), collected instead of lost.

Left alone, MuJoCo prints a warning and appends it to ``MUJOCO_LOG.TXT`` in whatever directory the
process runs in, where nobody looks. :func:`install` routes every warning to this module instead
(through MuJoCo's warning callback), and :func:`take` hands the ones gathered since the last call to
whoever reports them: the run's progress log, its JSON and its report, or the ``probe`` command.

A warning repeated at every step differs only in its time stamp; it is counted once, with how many
times it came.
"""

from __future__ import annotations

import re
import threading

_lock = threading.Lock()
_counts: dict[str, int] = {}
_installed = False
#: The time stamp MuJoCo appends to a step's warning ("… Time = 0.0120."): not part of what it says.
_TIME = re.compile(r"\s*Time = [-+0-9.eE]+\.?\s*$")


def _collect(message: str) -> None:
    text = _TIME.sub("", str(message)).strip()
    with _lock:
        _counts[text] = _counts.get(text, 0) + 1


def install() -> None:
    """Route MuJoCo's warnings here, once per process (before the first model is built)."""
    global _installed
    if _installed:
        return
    import mujoco

    mujoco.set_mju_user_warning(_collect)
    _installed = True


def take() -> list[str]:
    """The warnings gathered since the last call, oldest first, each once (``… (×12)`` when repeated)."""
    with _lock:
        items = list(_counts.items())
        _counts.clear()
    return [text if n == 1 else f"{text} (×{n})" for text, n in items]
