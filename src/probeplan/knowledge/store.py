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
import time
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Iterator, Mapping

from ..model import ObjectName, ProbeplanError
from .entry import EXPORT_FORMAT, READABLE_FORMATS, Entry, Provenance, utc_now
from .location import resolve_kb_path
from .schema import SCHEMA_VERSION, current_version, migrate, signature_from_evidence
from .signature import VISUAL_MATCH, visual_similarity

_COLUMNS = "name, variant, properties, provenance, evidence, signature, checks, created_at, updated_at"
_ORDER = "ORDER BY name, variant"
#: A variant keeps this many of its latest confirming checks.
MAX_CHECKS = 20


@dataclass(frozen=True)
class Match:
    """The result of a lookup: the best variant of a name, how similar it looks, and every variant of the name.

    ``similarity`` is the visual similarity (size and colour) of the object as
    measured now to the variant's signature, or None when either has none.
    ``ranked`` lists every variant with its similarity, best first.
    """

    entry: Entry
    similarity: float | None
    ranked: tuple[tuple[Entry, float | None], ...]

    @property
    def variants(self) -> list[Entry]:
        return sorted((e for e, _ in self.ranked), key=lambda e: e.variant or 0)

    @property
    def mismatch(self) -> bool:
        """The measured size or colour does not fit the best variant's signature."""
        return self.similarity is not None and self.similarity < VISUAL_MATCH


class KnowledgeBase:
    """Known objects and their properties, keyed by object base name; a name may hold several variants.

    ``path`` defaults to :func:`~probeplan.knowledge.location.resolve_kb_path`
    (``$PROBEPLAN_KB``, else the user's data directory); the file and its
    directory are created when missing, and a file of an older schema is
    migrated in place, in one transaction. ``timeout`` is how long, in
    seconds, a write waits for another process to finish its own.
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
                _use_wal(self._conn, timeout)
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
        """The first variant of ``name`` (a duplicate such as ``red_3D_cuboid_2`` finds ``red_3D_cuboid``), or None.

        A name with several variants is better read with :meth:`lookup` or :meth:`variants`.
        """
        found = self.variants(name)
        return found[0] if found else None

    def variants(self, name: str) -> list[Entry]:
        """Every variant of ``name``, by variant number."""
        key = ObjectName.parse(name).base
        with self._sqlite_errors("read"):
            rows = self._db.execute(f"SELECT {_COLUMNS} FROM variants WHERE name = ? {_ORDER}", (key,)).fetchall()
        return [_entry(r) for r in rows]

    def lookup(self, name: str, signature: Mapping[str, Any] | None = None) -> Match | None:
        """The variant of ``name`` that best matches the measured ``signature``, with its similarity; None if unknown.

        Variants are ranked by visual similarity (those without a signature
        count as 0.5), then by how often the robot confirmed them, then by age.
        """
        found = self.variants(name)
        if not found:
            return None
        scored = [(e, visual_similarity(signature, e.signature)) for e in found]
        scored.sort(key=lambda es: (-(es[1] if es[1] is not None else VISUAL_MATCH), -len(es[0].checks),
                                    es[0].variant or 0))
        return Match(scored[0][0], scored[0][1], tuple(scored))

    def entries(self) -> list[Entry]:
        """All variants, sorted by name and variant."""
        with self._sqlite_errors("read"):
            rows = self._db.execute(f"SELECT {_COLUMNS} FROM variants {_ORDER}").fetchall()
        return [_entry(r) for r in rows]

    def names(self) -> list[str]:
        """The distinct names in K, sorted."""
        with self._sqlite_errors("read"):
            return [r[0] for r in self._db.execute("SELECT DISTINCT name FROM variants ORDER BY name")]

    def __contains__(self, name: str) -> bool:
        return self.get(name) is not None

    def __len__(self) -> int:
        """The number of variants (one per name unless look-alikes were found)."""
        with self._sqlite_errors("read"):
            return int(self._db.execute("SELECT COUNT(*) FROM variants").fetchone()[0])

    # ---- writing ---------------------------------------------------------------

    def put(self, entry: Entry) -> Entry:
        """Insert or replace one variant; returns it as stored.

        ``entry.variant`` names the variant to write. Without one, the name's
        only variant is replaced (or variant 1 created); a name with several
        variants then refuses, since it is unclear which one is meant.
        Properties, provenance, evidence, signature and checks are replaced as
        a whole; an existing variant keeps its ``created_at``, and
        ``updated_at`` becomes now.
        """
        if not isinstance(entry, Entry):
            raise TypeError(f"put() takes an Entry, not {type(entry).__name__}")
        now = utc_now()
        with self._transaction() as conn:
            number = entry.variant
            if number is None:
                numbers = [r[0] for r in conn.execute("SELECT variant FROM variants WHERE name = ?", (entry.name,))]
                if len(numbers) > 1:
                    raise ProbeplanError(f"{entry.name} has {len(numbers)} variants in the knowledge base "
                                         f"({', '.join(map(str, sorted(numbers)))}); say which one to replace")
                number = numbers[0] if numbers else 1
            conn.execute(
                f"INSERT INTO variants ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) "
                "ON CONFLICT (name, variant) DO UPDATE SET properties = excluded.properties, "
                "provenance = excluded.provenance, evidence = excluded.evidence, signature = excluded.signature, "
                "checks = excluded.checks, updated_at = excluded.updated_at",
                _row(replace(entry, variant=number), created_at=now, updated_at=now))
            return self._read(conn, entry.name, number)

    def add_variant(self, entry: Entry) -> Entry:
        """Store ``entry`` as a new variant of its name (the next free number); returns it as stored."""
        now = utc_now()
        with self._transaction() as conn:
            number = self._next_variant(conn, entry.name)
            conn.execute(f"INSERT INTO variants ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                         _row(replace(entry, variant=number), created_at=now, updated_at=now))
            return self._read(conn, entry.name, number)

    def learn(self, entry: Entry) -> tuple[Entry, bool]:
        """Store what probing found: the variant with the same properties is updated, else a new one is added.

        Returns the stored variant and whether it is new. An update replaces
        the evidence and signature with the newer ones and keeps the checks.
        """
        now = utc_now()
        with self._transaction() as conn:
            same = [e for e in (_entry(r) for r in conn.execute(
                f"SELECT {_COLUMNS} FROM variants WHERE name = ? {_ORDER}", (entry.name,)))
                    if e.properties == entry.properties]
            if same:
                old = same[0]
                conn.execute("UPDATE variants SET provenance = ?, evidence = ?, signature = ?, updated_at = ? "
                             "WHERE name = ? AND variant = ?",
                             (entry.provenance.value, json.dumps(entry.evidence, sort_keys=True),
                              json.dumps(entry.signature, sort_keys=True), now, entry.name, old.variant))
                return self._read(conn, entry.name, old.variant), False
            number = self._next_variant(conn, entry.name)
            conn.execute(f"INSERT INTO variants ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                         _row(replace(entry, variant=number), created_at=now, updated_at=now))
            return self._read(conn, entry.name, number), True

    def confirm(self, name: str, variant: int, check: Mapping[str, Any], signature: Mapping[str, Any] | None = None) -> Entry:
        """Record a check that agreed with variant ``variant`` of ``name`` (its latest :data:`MAX_CHECKS` are kept).

        Parts of ``signature`` (size, colour, fingerprint) the variant lacks — an
        entry made by hand or by an older release — are filled in from it.
        """
        key = ObjectName.parse(name).base
        now = utc_now()
        with self._transaction() as conn:
            current = self._read(conn, key, variant)
            checks = (current.checks + [dict(check, at=now)])[-MAX_CHECKS:]
            merged = {**dict(signature or {}), **current.signature}
            stored = replace(current, checks=checks, signature=merged)     # validates both as JSON data
            conn.execute("UPDATE variants SET checks = ?, signature = ?, updated_at = ? WHERE name = ? AND variant = ?",
                         (json.dumps(stored.checks, sort_keys=True), json.dumps(stored.signature, sort_keys=True),
                          now, key, variant))
            return self._read(conn, key, variant)

    def forget(self, name: str, variant: int | None = None) -> bool:
        """Remove every variant of ``name`` (or just ``variant``); False when there was none."""
        key = ObjectName.parse(name).base
        with self._transaction() as conn:
            if variant is None:
                return conn.execute("DELETE FROM variants WHERE name = ?", (key,)).rowcount > 0
            return conn.execute("DELETE FROM variants WHERE name = ? AND variant = ?", (key, variant)).rowcount > 0

    # ---- export / import ---------------------------------------------------------

    def export(self) -> dict[str, Any]:
        """Every variant, as ``{"format": "probeplan-kb/2", "entries": [Entry.to_dict(), …]}``."""
        return {"format": EXPORT_FORMAT, "entries": [e.to_dict() for e in self.entries()]}

    def import_(self, data: Any, replace: bool = False) -> dict[str, int]:
        """Read entries in the :meth:`export` format (or the older ``probeplan-kb/1``), all or nothing.

        Merge (default): nothing in K is overwritten. A variant whose name is not in K is added; one whose
        name is in K is added as a new variant of that name (numbered after K's own) when K holds no variant
        of it with the same properties (another look-alike, learned elsewhere), and skipped when K does
        (``skipped``, counted per entry). ``replace=True``: K afterwards holds exactly the file's entries
        (``removed`` counts the variants that were dropped, ``updated`` the ones that were overwritten).
        Entries keep the provenance, timestamps, variant numbers (a variant added under a known name is
        renumbered), signatures and checks the file gives; entries without a provenance become
        ``imported``, missing timestamps become now.

        Returns the counts ``added``, ``updated``, ``skipped``, ``removed``.
        """
        incoming = parse_export(data)
        now = utc_now()
        counts = {"added": 0, "updated": 0, "skipped": 0, "removed": 0}
        with self._transaction() as conn:
            existing = {(r[0], r[1]) for r in conn.execute("SELECT name, variant FROM variants")}
            held: dict[str, list[frozenset[str]]] = {}
            for e in self.entries():
                held.setdefault(e.name, []).append(frozenset(p.value for p in e.properties))
            if replace:
                counts["removed"] = len(existing - {(e.name, e.variant) for e in incoming})
                conn.execute("DELETE FROM variants")
            for entry in incoming:
                if entry.name in held and not replace:
                    props = frozenset(p.value for p in entry.properties)
                    if props in held[entry.name]:
                        counts["skipped"] += 1
                        continue
                    entry = _with_variant(entry, self._next_variant(conn, entry.name))
                    held[entry.name].append(props)
                    counts["added"] += 1
                    self._insert(conn, entry, now)
                    continue
                counts["updated" if (entry.name, entry.variant) in existing else "added"] += 1
                self._insert(conn, entry, now)
        return counts

    def _insert(self, conn: sqlite3.Connection, entry: Entry, now: str) -> None:
        conn.execute(f"INSERT INTO variants ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     _row(entry, created_at=entry.created_at or now, updated_at=entry.updated_at or now))

    def _next_variant(self, conn: sqlite3.Connection, name: str) -> int:
        return int(conn.execute("SELECT COALESCE(MAX(variant), 0) + 1 FROM variants WHERE name = ?",
                                (name,)).fetchone()[0])

    def _read(self, conn: sqlite3.Connection, name: str, variant: int | None) -> Entry:
        row = conn.execute(f"SELECT {_COLUMNS} FROM variants WHERE name = ? AND variant = ?",
                           (name, variant)).fetchone()
        if row is None:
            raise ProbeplanError(f"{name} has no variant {variant} in the knowledge base {self.path}")
        return _entry(row)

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


def _use_wal(conn: sqlite3.Connection, timeout: float) -> None:
    """Switch the file to write-ahead logging, waiting up to ``timeout`` for another process doing the same.

    Two processes opening a new file at once both try to switch it; SQLite answers the second one's switch
    "database is locked" at once, without waiting its busy timeout, so the wait is done here.
    """
    deadline = time.monotonic() + timeout
    while True:
        try:
            conn.execute("PRAGMA journal_mode = WAL")
            return
        except sqlite3.OperationalError as e:
            if "locked" not in str(e) and "busy" not in str(e) or time.monotonic() > deadline:
                raise
            time.sleep(0.01)


def _with_variant(entry: Entry, variant: int) -> Entry:
    return replace(entry, variant=variant)


def parse_export(data: Any) -> list[Entry]:
    """Validate an export document and return its entries, each with its variant number.

    In ``probeplan-kb/1`` files a name appears once (it becomes variant 1); in
    ``probeplan-kb/2`` files a (name, variant) pair appears once, and entries
    without a variant number get the next free one of their name. The first
    problem raises ProbeplanError.
    """
    if not isinstance(data, Mapping):
        raise ProbeplanError(f"a knowledge base export must be a JSON object, not {type(data).__name__}")
    fmt = data.get("format")
    if fmt not in READABLE_FORMATS:
        raise ProbeplanError(f"unsupported knowledge base format {fmt!r} (expected {EXPORT_FORMAT!r})")
    items = data.get("entries")
    if not isinstance(items, list):
        raise ProbeplanError("a knowledge base export needs an 'entries' list")
    old = fmt != EXPORT_FORMAT
    parsed: list[tuple[str, Entry]] = []
    for i, item in enumerate(items, start=1):
        label = f"entry {i}" + (f" ({item['name']})" if isinstance(item, Mapping) and "name" in item else "")
        try:
            if old and isinstance(item, Mapping):
                extra = sorted(set(item) & {"variant", "signature", "checks"})
                if extra:
                    raise ProbeplanError(f"unknown field(s) in entry: {', '.join(extra)}")
            entry = Entry.from_dict(item, default_provenance=Provenance.IMPORTED)
            if old:
                props = sorted(p.value for p in entry.properties)
                entry = replace(entry, variant=1, signature=signature_from_evidence(props, entry.evidence))
        except ProbeplanError as e:
            raise ProbeplanError(f"{label}: {e}") from None
        parsed.append((label, entry))
    entries, seen = [], set()
    taken = {(e.name, e.variant) for _, e in parsed if e.variant is not None}
    for label, entry in parsed:
        if entry.variant is None:
            number = 1
            while (entry.name, number) in taken:
                number += 1
            taken.add((entry.name, number))
            entry = replace(entry, variant=number)
        key = (entry.name, entry.variant)
        if key in seen:
            what = entry.name if old else f"{entry.name} variant {entry.variant}"
            raise ProbeplanError(f"{label}: {what} appears more than once")
        seen.add(key)
        entries.append(entry)
    return entries


def _row(entry: Entry, created_at: str, updated_at: str) -> tuple[Any, ...]:
    return (entry.name, entry.variant, json.dumps(sorted(p.value for p in entry.properties)),
            entry.provenance.value, json.dumps(entry.evidence, sort_keys=True),
            json.dumps(entry.signature, sort_keys=True), json.dumps(entry.checks, sort_keys=True),
            created_at, updated_at)


def _entry(row: tuple[Any, ...]) -> Entry:
    name, variant, props, provenance, evidence, signature, checks, created_at, updated_at = row
    try:
        return Entry(name, frozenset(json.loads(props)), Provenance.parse(provenance), json.loads(evidence),
                     created_at, updated_at, int(variant), json.loads(signature), json.loads(checks))
    except (ValueError, ProbeplanError) as e:
        raise ProbeplanError(f"stored entry {name!r} is damaged: {e}") from None
