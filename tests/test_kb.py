"""The knowledge base K: the Python API, the file format and the ``probeplan kb`` commands."""

from __future__ import annotations

import io
import json
import re
import sqlite3
import sys
from datetime import datetime

import numpy as np
import pytest

from probeplan.knowledge import (
    EXPORT_FORMAT, SCHEMA_VERSION, Entry, KnowledgeBase, Provenance, default_kb_path, resolve_kb_path,
)
from probeplan.model import ProbeplanError, Property


@pytest.fixture
def kb(tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as base:
        yield base


@pytest.fixture
def cli(cli, monkeypatch, tmp_path):
    """The shared ``cli`` runner, with stdin input and the knowledge base kept away from the user's files."""
    monkeypatch.delenv("PROBEPLAN_KB", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))  # never touch the real user data directory

    def run(*args: str, stdin: str | None = None) -> tuple[int, str, str]:
        if stdin is not None:
            monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
        return cli(*args)

    return run


def _is_utc_iso(text: str) -> bool:
    stamp = datetime.fromisoformat(text)
    return stamp.utcoffset() is not None and stamp.utcoffset().total_seconds() == 0


# ---- Entry -----------------------------------------------------------------------


def test_entry_normalises_name_properties_and_evidence(tmp_path):
    e = Entry("red_3D_cuboid_2", ["plastic", "is_compressible"], "probed",
              {"images": [tmp_path / "a.png"], "force": np.float64(1.5), "depth": np.array([1, 2])})
    assert e.name == "red_3D_cuboid"
    assert e.properties == {Property.PLASTIC, Property.COMPRESSIBLE}
    assert e.provenance is Provenance.PROBED
    assert e.evidence == {"images": [str(tmp_path / "a.png")], "force": 1.5, "depth": [1, 2]}
    assert json.loads(json.dumps(e.to_dict())) == e.to_dict()
    assert Entry.from_dict(e.to_dict()) == e


@pytest.mark.parametrize("kwargs, message", [
    ({"name": "red_cuboid", "properties": ["is_rigid"]}, "malformed object name"),
    ({"name": "red_1D_cuboid", "properties": ["is_rigid"]}, "not a 1D shape"),
    ({"name": "red_3D_cuboid", "properties": ["is_squishy"]}, "unknown property 'is_squishy'"),
    ({"name": "red_3D_cuboid", "properties": []}, "at least one property"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "provenance": "guessed"}, "unknown provenance"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "evidence": [1, 2]}, "must be a JSON object"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "evidence": {"f": float("nan")}}, "not JSON data"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "evidence": {"o": object()}}, "not JSON data"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "created_at": "yesterday"}, "not an ISO 8601"),
    ({"name": "red_3D_cuboid", "properties": ["is_rigid"], "created_at": "2024-01-01T00:00:00"}, "no UTC offset"),
])
def test_entry_rejects_bad_values(kwargs, message):
    with pytest.raises(ProbeplanError, match=message):
        Entry(**kwargs)


def test_from_dict_names_missing_and_unknown_fields():
    with pytest.raises(ProbeplanError, match="no 'properties'"):
        Entry.from_dict({"name": "red_3D_cuboid"})
    with pytest.raises(ProbeplanError, match="unknown field.*propertes"):
        Entry.from_dict({"name": "red_3D_cuboid", "properties": ["is_rigid"], "propertes": []})
    with pytest.raises(ProbeplanError, match="must be a JSON object"):
        Entry.from_dict(["red_3D_cuboid"])


def test_timestamps_are_normalised_to_utc():
    e = Entry("red_3D_cuboid", ["is_rigid"], created_at="2024-01-01T02:00:00+02:00")
    assert e.created_at == "2024-01-01T00:00:00.000000+00:00"


# ---- the store ---------------------------------------------------------------------


def test_put_get_and_duplicate_names(kb):
    assert kb.get("red_3D_cuboid") is None and len(kb) == 0
    stored = kb.put(Entry("red_3D_cuboid", [Property.PLASTIC], Provenance.PROBED, {"method": "push"}))
    assert _is_utc_iso(stored.created_at) and stored.created_at == stored.updated_at
    assert kb.get("red_3D_cuboid") == stored
    assert kb.get("red_3D_cuboid_3") == stored  # keyed by base name
    assert "red_3D_cuboid_2" in kb and "blue_3D_cuboid" not in kb
    with pytest.raises(ProbeplanError, match="malformed object name"):
        kb.get("not a name")


def test_put_is_an_upsert_that_keeps_created_at(kb):
    first = kb.put(Entry("black_1D_line", ["is_rigid"], "manual", {"v": 1}))
    second = kb.put(Entry("black_1D_line_2", ["is_bendable"], "probed", {"v": 2}))
    assert len(kb) == 1
    assert second.created_at == first.created_at
    assert second.updated_at > first.updated_at
    assert (second.properties, second.provenance, second.evidence) == (
        {Property.BENDABLE}, Provenance.PROBED, {"v": 2})
    assert kb.get("black_1D_line") == second


def test_forget_and_entries_sorted(kb):
    for name in ("yellow_2D_rectangle", "beige_1D_line", "red_3D_cuboid"):
        kb.put(Entry(name, ["is_rigid"]))
    assert [e.name for e in kb.entries()] == ["beige_1D_line", "red_3D_cuboid", "yellow_2D_rectangle"]
    assert kb.forget("red_3D_cuboid_2") is True
    assert kb.forget("red_3D_cuboid") is False
    assert [e.name for e in kb.entries()] == ["beige_1D_line", "yellow_2D_rectangle"]


def test_data_survives_reopening(tmp_path):
    path = tmp_path / "sub" / "dir" / "kb.sqlite"  # missing directories are created
    with KnowledgeBase(path) as a:
        stored = a.put(Entry("gray_1D_line", ["is_plastic"], "probed", {"images": ["x.png"]}))
    with KnowledgeBase(path) as b:
        assert b.entries() == [stored]


def test_file_is_wal_with_a_schema_version_table(kb):
    kb.put(Entry("red_3D_cuboid", ["is_rigid"]))
    con = sqlite3.connect(kb.path)
    try:
        assert con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        assert con.execute("SELECT version FROM schema_version").fetchall() == [(SCHEMA_VERSION,)]
    finally:
        con.close()


def test_newer_schema_foreign_database_and_non_database_are_refused(tmp_path):
    newer = tmp_path / "newer.sqlite"
    KnowledgeBase(newer).close()
    con = sqlite3.connect(newer)
    con.execute("UPDATE schema_version SET version = ?", (SCHEMA_VERSION + 1,))
    con.commit()
    con.close()
    with pytest.raises(ProbeplanError, match="newer than this probeplan supports"):
        KnowledgeBase(newer)

    foreign = tmp_path / "foreign.sqlite"
    con = sqlite3.connect(foreign)
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()
    with pytest.raises(ProbeplanError, match="not a probeplan knowledge base"):
        KnowledgeBase(foreign)

    text = tmp_path / "notes.txt"
    text.write_text("hello, this is not SQLite\n" * 100)
    with pytest.raises(ProbeplanError, match="file is not a database"):
        KnowledgeBase(text)
    assert text.read_text() == "hello, this is not SQLite\n" * 100

    with pytest.raises(ProbeplanError, match="is a directory"):
        KnowledgeBase(tmp_path)


def test_a_write_that_cannot_get_the_lock_is_a_user_error(tmp_path):
    path = tmp_path / "kb.sqlite"
    KnowledgeBase(path).close()
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("BEGIN IMMEDIATE")
    try:
        with KnowledgeBase(path, timeout=0.2) as kb:
            assert kb.get("red_3D_cuboid") is None  # readers are not blocked by the writer (WAL)
            with pytest.raises(ProbeplanError, match="cannot write knowledge base .*locked"):
                kb.put(Entry("red_3D_cuboid", ["is_rigid"]))
    finally:
        holder.execute("ROLLBACK")
        holder.close()


# ---- export / import ------------------------------------------------------------------


def _fill(kb: KnowledgeBase) -> list[Entry]:
    kb.put(Entry("red_3D_cuboid", ["is_plastic"], "probed", {"images": ["p/before.png"], "ratio": 0.93}))
    kb.put(Entry("black_1D_line", ["is_bendable"], "manual"))
    return kb.entries()


def test_export_import_round_trip_keeps_everything(kb, tmp_path):
    before = _fill(kb)
    data = kb.export()
    assert data["format"] == EXPORT_FORMAT and [e["name"] for e in data["entries"]] == [
        "black_1D_line", "red_3D_cuboid"]
    with KnowledgeBase(tmp_path / "other.sqlite") as other:
        assert other.import_(json.loads(json.dumps(data))) == {"added": 2, "updated": 0, "skipped": 0, "removed": 0}
        assert other.entries() == before


def test_import_merge_keeps_k_adds_new_look_alikes_and_marks_unsourced_entries(kb):
    old = _fill(kb)
    counts = kb.import_({"format": EXPORT_FORMAT, "entries": [
        {"name": "red_3D_cuboid", "properties": ["is_plastic"], "evidence": {"from": "elsewhere"}},
        {"name": "red_3D_cuboid", "variant": 1, "properties": ["is_rigid"]},
        {"name": "white_3D_cylinder", "properties": ["is_compressible"]},
    ]})
    assert counts == {"added": 2, "updated": 0, "skipped": 1, "removed": 0}
    variants = kb.variants("red_3D_cuboid")
    assert variants[0] == old[1]                        # K's own variant is untouched ...
    assert [(v.variant, v.properties) for v in variants] == [(1, {Property.PLASTIC}), (2, {Property.RIGID})]
    assert variants[1].provenance is Provenance.IMPORTED  # ... and the other look-alike is added after it
    new = kb.get("white_3D_cylinder")
    assert new.provenance is Provenance.IMPORTED and _is_utc_iso(new.created_at)


def test_import_replace_makes_the_file_the_whole_knowledge_base(kb):
    _fill(kb)
    counts = kb.import_({"format": EXPORT_FORMAT, "entries": [
        {"name": "red_3D_cuboid", "properties": ["is_rigid"], "provenance": "manual"},
        {"name": "white_3D_cylinder", "properties": ["is_compressible"]},
    ]}, replace=True)
    assert counts == {"added": 1, "updated": 1, "skipped": 0, "removed": 1}
    assert [(e.name, e.properties) for e in kb.entries()] == [
        ("red_3D_cuboid", {Property.RIGID}), ("white_3D_cylinder", {Property.COMPRESSIBLE})]


@pytest.mark.parametrize("data, message", [
    ([], "must be a JSON object"),
    ({"entries": []}, "unsupported knowledge base format None"),
    ({"format": "probeplan-kb/9", "entries": []}, "unsupported knowledge base format 'probeplan-kb/9'"),
    ({"format": EXPORT_FORMAT}, "needs an 'entries' list"),
    ({"format": EXPORT_FORMAT, "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"]},
                                           {"name": "blue_3D_cuboid", "properties": ["is_wobbly"]}]},
     r"entry 2 \(blue_3D_cuboid\): unknown property 'is_wobbly'"),
    ({"format": "probeplan-kb/1", "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"]},
                                              {"name": "red_3D_cuboid_2", "properties": ["is_plastic"]}]},
     "red_3D_cuboid appears more than once"),
    ({"format": "probeplan-kb/1", "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"], "variant": 2}]},
     r"unknown field\(s\) in entry: variant"),
    ({"format": EXPORT_FORMAT, "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"], "variant": 1},
                                           {"name": "red_3D_cuboid_2", "properties": ["is_plastic"], "variant": 1}]},
     "red_3D_cuboid variant 1 appears more than once"),
    ({"format": EXPORT_FORMAT, "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"], "variant": 0}]},
     "variant must be a whole number from 1"),
])
def test_bad_import_is_refused_and_changes_nothing(kb, data, message):
    before = _fill(kb)
    for replace in (False, True):
        with pytest.raises(ProbeplanError, match=message):
            kb.import_(data, replace=replace)
        assert kb.entries() == before


def test_import_failing_midway_is_rolled_back(kb, monkeypatch):
    before = _fill(kb)
    real_insert = KnowledgeBase._insert
    calls = []

    def failing_insert(self, conn, entry, now):
        calls.append(entry.name)
        if len(calls) == 2:
            raise sqlite3.OperationalError("disk I/O error")
        real_insert(self, conn, entry, now)

    monkeypatch.setattr(KnowledgeBase, "_insert", failing_insert)
    data = {"format": EXPORT_FORMAT, "entries": [
        {"name": f"{c}_3D_cube", "properties": ["is_rigid"]} for c in ("red", "green", "blue")]}
    with pytest.raises(ProbeplanError, match="disk I/O error"):
        kb.import_(data, replace=True)  # the old entries were already deleted inside the transaction
    assert calls == ["red_3D_cube", "green_3D_cube"]
    assert kb.entries() == before


# ---- location ---------------------------------------------------------------------


def test_location_precedence(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv("PROBEPLAN_KB", raising=False)
    assert default_kb_path() == tmp_path / "xdg" / "probeplan" / "kb.sqlite"
    assert resolve_kb_path() == default_kb_path()
    monkeypatch.setenv("PROBEPLAN_KB", str(tmp_path / "env.sqlite"))
    assert resolve_kb_path() == tmp_path / "env.sqlite"
    assert resolve_kb_path(tmp_path / "flag.sqlite") == tmp_path / "flag.sqlite"
    with KnowledgeBase() as kb:
        assert kb.path == tmp_path / "env.sqlite"
    assert (tmp_path / "env.sqlite").exists()


# ---- CLI ----------------------------------------------------------------------------


def test_cli_add_show_list_forget(cli, tmp_path):
    db = str(tmp_path / "k.sqlite")
    code, out, err = cli("kb", "add", "red_3D_cuboid_2", "--property", "plastic", "-p", "is_compressible",
                         "--evidence", '{"images": ["a.png"], "ratio": 0.9}', "--provenance", "probed",
                         "--kb", db, "--json")
    assert code == 0, err
    added = json.loads(out)
    assert added["name"] == "red_3D_cuboid" and added["properties"] == ["is_compressible", "is_plastic"]
    assert added["provenance"] == "probed" and added["evidence"] == {"images": ["a.png"], "ratio": 0.9}

    code, out, _ = cli("kb", "show", "red_3D_cuboid", "--kb", db, "--json")
    assert code == 0 and json.loads(out)["variants"] == [added] and added["variant"] == 1
    code, out, _ = cli("kb", "show", "red_3D_cuboid", "--kb", db)
    assert code == 0 and "is_compressible, is_plastic" in out and "probed" in out

    cli("kb", "add", "black_1D_line", "-p", "is_bendable", "--kb", db)
    code, out, _ = cli("kb", "list", "--kb", db, "--json")
    listed = json.loads(out)
    assert code == 0 and listed["kb"] == db
    assert [e["name"] for e in listed["entries"]] == ["black_1D_line", "red_3D_cuboid"]
    assert listed["entries"][0]["provenance"] == "manual"

    code, out, _ = cli("kb", "forget", "black_1D_line", "--kb", db, "--json")
    assert code == 0 and json.loads(out)["forgotten"] is True
    code, out, _ = cli("kb", "list", "--kb", db)
    assert code == 0 and "red_3D_cuboid" in out and "black_1D_line" not in out


def test_cli_kb_option_beats_environment_which_beats_default(cli, monkeypatch, tmp_path):
    env_db, flag_db = tmp_path / "env.sqlite", tmp_path / "flag.sqlite"
    assert cli("kb", "path") == (0, f"{tmp_path / 'xdg' / 'probeplan' / 'kb.sqlite'}\n", "")
    monkeypatch.setenv("PROBEPLAN_KB", str(env_db))
    assert cli("kb", "add", "beige_1D_line", "-p", "is_rigid")[0] == 0
    assert cli("kb", "add", "gray_1D_line", "-p", "is_plastic", "--kb", str(flag_db))[0] == 0
    with KnowledgeBase(env_db) as a, KnowledgeBase(flag_db) as b:
        assert [e.name for e in a.entries()] == ["beige_1D_line"]
        assert [e.name for e in b.entries()] == ["gray_1D_line"]
    assert not (tmp_path / "xdg").exists()


def test_cli_export_and_import(cli, tmp_path):
    src, dst = str(tmp_path / "a.sqlite"), str(tmp_path / "b.sqlite")
    cli("kb", "add", "red_3D_cuboid", "-p", "is_plastic", "--kb", src)
    cli("kb", "add", "white_3D_cuboid", "-p", "is_rigid", "--kb", src)
    code, stdout_export, _ = cli("kb", "export", "--kb", src)
    assert code == 0 and json.loads(stdout_export)["format"] == EXPORT_FORMAT
    file = tmp_path / "out" / "export.json"
    code, _, err = cli("kb", "export", str(file), "--kb", src)
    assert code == 0 and "exported 2 entries" in err
    assert json.loads(file.read_text()) == json.loads(stdout_export)

    code, out, _ = cli("kb", "import", str(file), "--kb", dst, "--json")
    assert code == 0 and json.loads(out)["added"] == 2
    code, out, _ = cli("kb", "import", "-", "--kb", dst, stdin=stdout_export)
    assert code == 0 and out.strip() == "added 0, updated 0, skipped 2, removed 0"
    with KnowledgeBase(src) as a, KnowledgeBase(dst) as b:
        assert a.entries() == b.entries()


@pytest.mark.parametrize("args, message", [
    (["kb", "show", "nope"], "malformed object name 'nope'"),
    (["kb", "show", "blue_3D_cuboid"], "no entry for 'blue_3D_cuboid'"),
    (["kb", "forget", "blue_3D_cuboid"], "no entry for 'blue_3D_cuboid'"),
    (["kb", "add", "red_3D_cube", "-p", "squishy"], "unknown property 'squishy'"),
    (["kb", "add", "red_3D_cube"], "at least one --property"),
    (["kb", "add", "red_3D_pancake", "-p", "is_rigid"], "not a 3D shape"),
    (["kb", "add", "red_3D_cube", "-p", "is_rigid", "--evidence", "{oops"], "--evidence is not valid JSON"),
    (["kb", "add", "red_3D_cube", "-p", "is_rigid", "--evidence", "[1]"], "--evidence must be a JSON object"),
    (["kb", "import", "@missing"], "cannot read import file"),
    (["kb", "import", "@garbage"], "is not valid JSON"),
    (["kb", "import", "@binary"], "is not UTF-8 text"),
    (["kb", "import", "@bad_entry"], r"entry 1 \(red_3D_cuboid\): unknown property 'is_gooey'"),
    (["kb", "list", "--kb", "@garbage"], "file is not a database"),
])
def test_cli_bad_input_is_one_line_and_changes_nothing(cli, tmp_path, args, message):
    db = tmp_path / "k.sqlite"
    files = {"missing": tmp_path / "missing.json", "garbage": tmp_path / "garbage.json",
             "binary": tmp_path / "binary.json", "bad_entry": tmp_path / "bad.json"}
    files["garbage"].write_text("{not json")
    files["binary"].write_bytes(b"\xff\xfe\x00\x81")
    files["bad_entry"].write_text(json.dumps({"format": EXPORT_FORMAT, "entries": [
        {"name": "red_3D_cuboid", "properties": ["is_gooey"]}]}))
    assert cli("kb", "add", "white_3D_cuboid", "-p", "is_rigid", "--kb", str(db))[0] == 0
    with KnowledgeBase(db) as kb:
        before = kb.entries()

    args = [str(files[a[1:]]) if a.startswith("@") else a for a in args]
    if "--kb" not in args:
        args += ["--kb", str(db)]
    code, out, err = cli(*args)
    assert code != 0
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("probeplan: error: ")
    assert "Traceback" not in err
    assert re.search(message, err), err
    with KnowledgeBase(db) as kb:
        assert kb.entries() == before
    assert files["garbage"].read_text() == "{not json"
