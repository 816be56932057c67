"""Writing files so that nothing is lost: a reader, or a crash, never sees half a file."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

if TYPE_CHECKING:
    from concurrent.futures import Future


#: Pseudo file systems no output may go to (``--out /proc/...`` would only ever fail, half-way through a run).
_PSEUDO_FS = ("/proc", "/sys", "/dev")


def check_output_dir(path: Path | str, option: str = "--out") -> Path:
    """Refuse an output directory that cannot be written, before any work starts.

    The directory need not exist yet: its nearest existing ancestor must be a writable directory.
    """
    from .model import ProbeplanError

    path = Path(path)
    absolute = Path(os.path.abspath(path))
    for pseudo in _PSEUDO_FS:
        if absolute == Path(pseudo) or Path(pseudo) in absolute.parents:
            raise ProbeplanError(f"{option} {path}: {pseudo} is not a place for output files")
    if absolute.exists() and not absolute.is_dir():
        raise ProbeplanError(f"{option} {path}: exists and is not a directory")
    ancestor = absolute
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ProbeplanError(f"{option} {path}: {ancestor} is not a directory")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ProbeplanError(f"{option} {path}: {ancestor} is not writable")
    return path


def write_atomically(path: Path | str, text: str) -> None:
    """Replace ``path`` with ``text`` in one step.

    The text goes to a temporary sibling, is flushed to disk, and is then
    renamed over ``path`` (a rename within one directory is atomic). On any
    failure the temporary file is removed and the old ``path`` is untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_yaml(text: str, where: str | None = None) -> Any:
    """``yaml.safe_load``, through libyaml's C parser when PyYAML has it.

    The same safe constructors and resolvers build the same values; only the parsing is done in C, which
    is several times faster on the bundled configuration files every command reads. Bad YAML raises
    ``yaml.YAMLError``, or, given ``where`` (the file it came from), one :class:`ProbeplanError`
    ``WHERE: not valid YAML (…)``.
    """
    import yaml

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    if where is None:
        return yaml.load(text, Loader=loader)  # noqa: S506 (a safe loader)
    try:
        return yaml.load(text, Loader=loader)  # noqa: S506
    except yaml.YAMLError as e:
        from .model import ProbeplanError

        raise ProbeplanError(f"{where}: not valid YAML ({str(e).splitlines()[0]})") from None


class BackgroundWrites:
    """Writing files on a thread of its own (named ``probeplan-<name>``) while the caller goes on.

    Encoding images and drawing plots spend most of their time in libraries that release Python's lock,
    so they share the machine with the caller's own work. :meth:`submit` returns the write's future;
    :meth:`wait` returns once every write submitted so far is done and raises the first one's error;
    :meth:`close` waits, then ends the thread.
    """

    def __init__(self, name: str) -> None:
        from concurrent.futures import ThreadPoolExecutor

        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix=f"probeplan-{name}")
        self._pending: list[Future[Any]] = []

    def submit(self, write: Callable[..., Any], *args: Any) -> "Future[Any]":
        future = self._pool.submit(write, *args)
        self._pending.append(future)
        return future

    def wait(self) -> None:
        pending, self._pending = self._pending, []
        errors = [e for e in (f.exception() for f in pending) if e is not None]
        if errors:
            raise errors[0]

    def close(self) -> None:
        try:
            self.wait()
        finally:
            self._pool.shutdown(wait=True)
