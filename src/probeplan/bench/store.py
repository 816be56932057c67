"""The trial store: one JSON line per finished trial, appended and fsync'd as each trial ends.

Only the process driving a sweep writes, one whole line per ``os.write`` on a
file opened for appending, followed by ``fsync``: a run killed at any moment
leaves every finished trial on disk, and at worst one torn last line, which the
next open cuts off (it was not a finished trial). An exclusive lock on the file
keeps two sweeps from writing to the same directory at once.
"""

from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path
from typing import Iterable, Iterator

from ..model import ProbeplanError

STORE_NAME = "results.jsonl"


def _parse_lines(data: bytes) -> tuple[list[dict], int]:
    """The complete records in ``data`` and the byte length of the part that holds them."""
    records: list[dict] = []
    good = 0
    pos = 0
    while pos < len(data):
        end = data.find(b"\n", pos)
        if end < 0:
            break                       # torn last line: no newline yet
        line = data[pos:end]
        try:
            rec = json.loads(line)
        except (json.JSONDecodeError, UnicodeDecodeError):
            break                       # torn or garbled: everything after it is suspect
        if isinstance(rec, dict) and "key" in rec:
            records.append(rec)
        pos = good = end + 1
    return records, good


def read_records(path: Path) -> list[dict]:
    """Every complete record in a store file (read-only; a torn tail is ignored)."""
    path = Path(path)
    if not path.exists():
        return []
    return _parse_lines(path.read_bytes())[0]


class TrialStore:
    """``DIR/results.jsonl``, opened for one sweep. Use as a context manager."""

    def __init__(self, out_dir: Path) -> None:
        self.dir = Path(out_dir)
        self.path = self.dir / STORE_NAME
        self._fd: int | None = None
        self._records: dict[str, dict] = {}

    def open(self) -> "TrialStore":
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        except OSError as e:
            raise ProbeplanError(f"cannot open the trial store {self.path}: {e.strerror}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise ProbeplanError(f"another benchmark run is writing to {self.dir} (its {STORE_NAME} is locked)") from None
        data = self.path.read_bytes()
        records, good = _parse_lines(data)
        if good < len(data):
            # Cut the torn tail so the next line starts cleanly.
            os.ftruncate(fd, good)
            os.fsync(fd)
        self._fd = fd
        # A later record of a key replaces an earlier one (a failed trial retried).
        self._records = {r["key"]: r for r in records}
        return self

    def close(self) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> "TrialStore":
        return self.open()

    def __exit__(self, *exc) -> None:
        self.close()

    def finished(self, key: str) -> bool:
        """True when the trial has a successful record; failed trials are run again on restart."""
        rec = self._records.get(key)
        return rec is not None and rec.get("status") == "ok"

    def get(self, key: str) -> dict | None:
        return self._records.get(key)

    def append(self, rec: dict) -> None:
        if self._fd is None:
            raise RuntimeError("trial store is not open")
        line = (json.dumps(rec, separators=(",", ":"), sort_keys=True, default=str) + "\n").encode()
        written = os.write(self._fd, line)
        if written != len(line):            # a short write on a regular file means the disk is full
            raise ProbeplanError(f"could not write a whole record to {self.path} (disk full?)")
        os.fsync(self._fd)
        self._records[rec["key"]] = rec

    def select(self, keys: Iterable[str]) -> Iterator[dict]:
        """The stored records of ``keys``, in that order, skipping keys with none."""
        for k in keys:
            if k in self._records:
                yield self._records[k]
