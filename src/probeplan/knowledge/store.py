"""The knowledge base K as an SQLite file.

Safety with several processes and crashes comes from SQLite itself, set up so:
write-ahead logging (readers never block the one writer, and a killed process
leaves at most an uncommitted tail of the log that the next opener discards),
``synchronous = FULL`` (a commit is on disk before it returns), a busy timeout
(a second writer waits instead of failing), and every write inside
``BEGIN IMMEDIATE`` (the write lock is taken up front, so a read-then-write
sequence cannot be interleaved with another process's write).
"""

from __future__ import annotations

import json
import os
import sqlite3
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping

from ..model import ObjectName, ProbeplanError
from .entry import EXPORT_FORMAT, Entry, Provenance, utc_now
from .location import resolve_kb_path
from .schema import SCHEMA_VERSION, current_version, migrate

_COLUMNS = "name, properties, provenance, evidence, created_at, updated_at"


class KnowledgeBase:
    """Known objects and their properties, keyed by object base name.

    ``path`` defaults to :func:`~probeplan.knowledge.location.resolve_kb_path`
    (``$PROBEPLAN_KB``, else the user's data directory); the file and its
    directory are created when missing. ``timeout`` is how long, in seconds, a
    write waits for another process to finish its own.
    """

    def __init__(self, path: str | os.PathLike[str] | None = None, *, timeout: float = 30.0) -> None:
        self.path: Path = resolve_kb_path(path)
        if self.path.is_dir():
            raise ProbeplanError(f"knowledge base path {self.path} is a directory, not a file")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise ProbeplanError(f"cannot create the directory of knowledge base {self.path}: {e.strerror}") from None
        self._conn: sqlite3.Connection | None = None
        try:
            with self._sqlite_errors("open"):
                # isolation_level=None: no implicit transactions; every write opens its own below.
                self._conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
                self._conn.execute(f"PRAGMA busy_timeout = {int(timeout * 1000)}")
                self._conn.execute("PRAGMA journal_mode = WAL")
                self._conn.execute("PRAGMA synchronous = FULL")
                # Only a missing or older schema needs the write lock, so opening never waits for a writer.
                if current_version(self._conn) != SCHEMA_VERSION:
                    with self._transaction() as conn:
                        migrate(conn, str(self.path))
        except BaseException:
            self.close()
            raise

    # ---- lifecycle -------------------------------------------------------------

    def close(self) -> None:
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> "KnowledgeBase":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"KnowledgeBase({str(self.path)!r})"

    # ---- reading ---------------------------------------------------------------

    def get(self, name: str) -> Entry | None:
        """The entry for ``name`` (a duplicate such as ``red_3D_cuboid_2`` finds ``red_3D_cuboid``), or None."""
        key = ObjectName.parse(name).base
        with self._sqlite_errors("read"):
            row = self._db.execute(f"SELECT {_COLUMNS} FROM entries WHERE name = ?", (key,)).fetchone()
        return _entry(row) if row else None

    def entries(self) -> list[Entry]:
        """All entries, sorted by name."""
        with self._sqlite_errors("read"):
            rows = self._db.execute(f"SELECT {_COLUMNS} FROM entries ORDER BY name").fetchall()
        return [_entry(r) for r in rows]

    def __contains__(self, name: str) -> bool:
        return self.get(name) is not None

    def __len__(self) -> int:
        with self._sqlite_errors("read"):
            return int(self._db.execute("SELECT COUNT(*) FROM entries").fetchone()[0])

    # ---- writing ---------------------------------------------------------------

    def put(self, entry: Entry) -> Entry:
        """Insert or replace the entry of ``entry.name``; returns it as stored.

        Properties, provenance and evidence are replaced as a whole; an existing
        entry keeps its ``created_at``, and ``updated_at`` becomes now.
        """
        if not isinstance(entry, Entry):
            raise TypeError(f"put() takes an Entry, not {type(entry).__name__}")
        now = utc_now()
        with self._transaction() as conn:
            conn.execute(
                f"INSERT INTO entries ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?) "
                "ON CONFLICT (name) DO UPDATE SET properties = excluded.properties, "
                "provenance = excluded.provenance, evidence = excluded.evidence, updated_at = excluded.updated_at",
                _row(entry, created_at=now, updated_at=now))
            row = conn.execute(f"SELECT {_COLUMNS} FROM entries WHERE name = ?", (entry.name,)).fetchone()
        return _entry(row)

    def forget(self, name: str) -> bool:
        """Remove the entry of ``name``; False when there was none."""
        key = ObjectName.parse(name).base
        with self._transaction() as conn:
            return conn.execute("DELETE FROM entries WHERE name = ?", (key,)).rowcount > 0

    # ---- export / import ---------------------------------------------------------

    def export(self) -> dict[str, Any]:
        """Every entry, as ``{"format": "probeplan-kb/1", "entries": [Entry.to_dict(), …]}``."""
        return {"format": EXPORT_FORMAT, "entries": [e.to_dict() for e in self.entries()]}

    def import_(self, data: Any, replace: bool = False) -> dict[str, int]:
        """Read entries in the :meth:`export` format, all or nothing.

        Merge (default): names not in K are added, names already in K are left
        as they are (``skipped``). ``replace=True``: K afterwards holds exactly
        the file's entries (``removed`` counts the names that were dropped,
        ``updated`` the ones that were overwritten). Entries keep the provenance
        and timestamps the file gives; entries without a provenance become
        ``imported``, missing timestamps become now.

        Returns the counts ``added``, ``updated``, ``skipped``, ``removed``.
        """
        incoming = parse_export(data)
        now = utc_now()
        counts = {"added": 0, "updated": 0, "skipped": 0, "removed": 0}
        with self._transaction() as conn:
            existing = {r[0] for r in conn.execute("SELECT name FROM entries")}
            if replace:
                counts["removed"] = len(existing - {e.name for e in incoming})
                conn.execute("DELETE FROM entries")
            for entry in incoming:
                if entry.name in existing and not replace:
                    counts["skipped"] += 1
                    continue
                counts["updated" if entry.name in existing else "added"] += 1
                self._insert(conn, entry, now)
        return counts

    def _insert(self, conn: sqlite3.Connection, entry: Entry, now: str) -> None:
        conn.execute(f"INSERT INTO entries ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?)",
                     _row(entry, created_at=entry.created_at or now, updated_at=entry.updated_at or now))

    # ---- plumbing ----------------------------------------------------------------

    @property
    def _db(self) -> sqlite3.Connection:
        if self._conn is None:
            raise ProbeplanError(f"knowledge base {self.path} is closed")
        return self._conn

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed when the block ends, rolled back if it raises."""
        with self._sqlite_errors("write"):
            conn = self._db
            conn.execute("BEGIN IMMEDIATE")
            try:
                yield conn
            except BaseException:
                if conn.in_transaction:
                    conn.execute("ROLLBACK")
                raise
            conn.execute("COMMIT")

    @contextmanager
    def _sqlite_errors(self, doing: str) -> Iterator[None]:
        """SQLite failures (locked too long, not a database, disk full …) become one-line user errors."""
        try:
            yield
        except sqlite3.Error as e:
            raise ProbeplanError(f"cannot {doing} knowledge base {self.path}: {e}") from None


def parse_export(data: Any) -> list[Entry]:
    """Validate an export document and return its entries; the first problem raises ProbeplanError."""
    if not isinstance(data, Mapping):
        raise ProbeplanError(f"a knowledge base export must be a JSON object, not {type(data).__name__}")
    if data.get("format") != EXPORT_FORMAT:
        raise ProbeplanError(f"unsupported knowledge base format {data.get('format')!r} (expected {EXPORT_FORMAT!r})")
    items = data.get("entries")
    if not isinstance(items, list):
        raise ProbeplanError("a knowledge base export needs an 'entries' list")
    entries, seen = [], set()
    for i, item in enumerate(items, start=1):
        label = f"entry {i}" + (f" ({item['name']})" if isinstance(item, Mapping) and "name" in item else "")
        try:
            entry = Entry.from_dict(item, default_provenance=Provenance.IMPORTED)
        except ProbeplanError as e:
            raise ProbeplanError(f"{label}: {e}") from None
        if entry.name in seen:
            raise ProbeplanError(f"{label}: {entry.name} appears more than once")
        seen.add(entry.name)
        entries.append(entry)
    return entries


def _row(entry: Entry, created_at: str, updated_at: str) -> tuple[str, str, str, str, str, str]:
    return (entry.name, json.dumps(sorted(p.value for p in entry.properties)), entry.provenance.value,
            json.dumps(entry.evidence, sort_keys=True), created_at, updated_at)


def _entry(row: tuple[Any, ...]) -> Entry:
    name, props, provenance, evidence, created_at, updated_at = row
    try:
        return Entry(name, frozenset(json.loads(props)), Provenance.parse(provenance), json.loads(evidence),
                     created_at, updated_at)
    except (ValueError, ProbeplanError) as e:
        raise ProbeplanError(f"stored entry {name!r} is damaged: {e}") from None
