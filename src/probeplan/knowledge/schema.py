"""The SQLite schema of K and its migrations.

The schema version lives in its own table. Each migration is a script (or a
function of the connection) that takes the database from version ``n - 1`` to
``n``; opening a database applies the missing ones in order, inside the
caller's write transaction, so a half-migrated file never exists.

Version 1 held one row per name. Version 2 holds variants: one row per
(name, variant number), each with its measured signature and the checks that
confirmed it; a version-1 row becomes variant 1 of its name, with the
mechanical fingerprint recovered from its probe evidence where there is one.
"""

from __future__ import annotations

import json
import sqlite3
from typing import Any, Callable, Union

from ..model import ProbeplanError
from .signature import fingerprint

_VARIANTS_TABLE = """
    CREATE TABLE variants (
        name        TEXT NOT NULL,
        variant     INTEGER NOT NULL CHECK (variant >= 1),
        properties  TEXT NOT NULL,   -- JSON array of property values, sorted
        provenance  TEXT NOT NULL CHECK (provenance IN ('probed', 'manual', 'imported')),
        evidence    TEXT NOT NULL,   -- JSON object
        signature   TEXT NOT NULL,   -- JSON object: size, colour, fingerprint (each optional)
        checks      TEXT NOT NULL,   -- JSON array of the checks that confirmed this variant
        created_at  TEXT NOT NULL,   -- ISO 8601, UTC
        updated_at  TEXT NOT NULL,   -- ISO 8601, UTC
        PRIMARY KEY (name, variant)
    ) WITHOUT ROWID;
"""


def signature_from_evidence(properties: list[str], evidence: dict[str, Any]) -> dict[str, Any]:
    """The signature an entry written before signatures existed can still give: its probe's fingerprint."""
    prober = evidence.get("prober") if isinstance(evidence, dict) else None
    if len(properties) != 1 or not isinstance(prober, dict):
        return {}
    return {"fingerprint": fingerprint(properties[0], str(evidence.get("method", "")),
                                       str(evidence.get("action", "")), prober)}


def _to_variants(conn: sqlite3.Connection) -> None:
    for statement in _statements(_VARIANTS_TABLE):
        conn.execute(statement)
    rows = conn.execute("SELECT name, properties, provenance, evidence, created_at, updated_at FROM entries")
    for name, props, provenance, evidence, created_at, updated_at in rows.fetchall():
        try:
            signature = signature_from_evidence(json.loads(props), json.loads(evidence))
        except ValueError:
            signature = {}   # a damaged row keeps its text; reading it later says so
        conn.execute("INSERT INTO variants VALUES (?, 1, ?, ?, ?, ?, '[]', ?, ?)",
                     (name, props, provenance, evidence, json.dumps(signature, sort_keys=True), created_at,
                      updated_at))
    conn.execute("DROP TABLE entries")


Migration = Union[str, Callable[[sqlite3.Connection], None]]

#: MIGRATIONS[n - 1] takes the schema from version n - 1 to version n.
MIGRATIONS: tuple[Migration, ...] = (
    # 1: one row per object base name; properties and evidence as JSON text.
    """
    CREATE TABLE schema_version (
        version INTEGER NOT NULL
    );
    INSERT INTO schema_version (version) VALUES (0);
    CREATE TABLE entries (
        name        TEXT PRIMARY KEY,
        properties  TEXT NOT NULL,   -- JSON array of property values, sorted
        provenance  TEXT NOT NULL CHECK (provenance IN ('probed', 'manual', 'imported')),
        evidence    TEXT NOT NULL,   -- JSON object
        created_at  TEXT NOT NULL,   -- ISO 8601, UTC
        updated_at  TEXT NOT NULL    -- ISO 8601, UTC
    ) WITHOUT ROWID;
    """,
    # 2: one row per (name, variant), with a measured signature and the confirming checks.
    _to_variants,
)

SCHEMA_VERSION = len(MIGRATIONS)


def current_version(conn: sqlite3.Connection) -> int:
    """The schema version of the open database; 0 for a new, empty file."""
    has_table = conn.execute(
        "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'").fetchone()
    if not has_table:
        return 0
    row = conn.execute("SELECT version FROM schema_version").fetchone()
    return int(row[0]) if row else 0


def migrate(conn: sqlite3.Connection, where: str) -> None:
    """Bring the schema up to :data:`SCHEMA_VERSION`; call inside a write transaction."""
    version = current_version(conn)
    if version > SCHEMA_VERSION:
        raise ProbeplanError(
            f"knowledge base {where} has schema version {version}, newer than this probeplan supports "
            f"({SCHEMA_VERSION})")
    if version == 0 and conn.execute("SELECT 1 FROM sqlite_master").fetchone():
        raise ProbeplanError(f"{where} is an SQLite database but not a probeplan knowledge base")
    for target in range(version + 1, SCHEMA_VERSION + 1):
        # executescript() would commit the open transaction; run the statements one by one instead.
        step = MIGRATIONS[target - 1]
        if callable(step):
            step(conn)
        else:
            for statement in _statements(step):
                conn.execute(statement)
        conn.execute("UPDATE schema_version SET version = ?", (target,))


def _statements(script: str) -> list[str]:
    out, buf = [], ""
    for line in script.splitlines(keepends=True):
        buf += line
        if sqlite3.complete_statement(buf):
            out.append(buf.strip())
            buf = ""
    if buf.strip():
        out.append(buf.strip())
    return out
