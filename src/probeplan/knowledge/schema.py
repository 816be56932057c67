"""The SQLite schema of K and its migrations.

The schema version lives in its own table. Each migration is a script that
takes the database from version ``n - 1`` to ``n``; opening a database applies
the missing ones in order, inside the caller's write transaction, so a
half-migrated file never exists.
"""

from __future__ import annotations

import sqlite3

from ..model import ProbeplanError

#: MIGRATIONS[n - 1] takes the schema from version n - 1 to version n.
MIGRATIONS: tuple[str, ...] = (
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
        for statement in _statements(MIGRATIONS[target - 1]):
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
