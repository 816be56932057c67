"""The knowledge base under several processes: a writer killed mid-loop, and two writers at once."""

from __future__ import annotations

import inspect
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

from probeplan.knowledge import Entry, KnowledgeBase


def name_for(i: int, prefix: str) -> str:
    """A valid object name for any integer: the colour spells the number in letters."""
    letters = ""
    while True:
        letters = chr(97 + i % 26) + letters
        i //= 26
        if i == 0:
            return f"{prefix}{letters}_3D_cube"


# The child processes below get the same function as source text.
_NAMES = inspect.getsource(name_for)

# Upserts entries forever, printing each index only after put() has returned, i.e. after the commit.
WRITER = _NAMES + r"""
import sys
from probeplan.knowledge import Entry, KnowledgeBase

kb = KnowledgeBase(sys.argv[1])
i = int(sys.argv[2])
while True:
    kb.put(Entry(name_for(i, "k"), ["is_rigid"], "probed", {"i": i, "padding": "x" * 4000}))
    print(i, flush=True)
    i += 1
"""

# Two of these run at once: each writes its own entries and, every time, also upserts one shared entry.
RACER = _NAMES + r"""
import sys, time
from pathlib import Path
from probeplan.knowledge import Entry, KnowledgeBase

path, prefix, count, go = sys.argv[1], sys.argv[2], int(sys.argv[3]), Path(sys.argv[4])
kb = KnowledgeBase(path)
while not go.exists():
    time.sleep(0.005)
for i in range(count):
    kb.put(Entry(name_for(i, prefix), ["is_plastic"], "probed", {"writer": prefix, "i": i}))
    kb.put(Entry("shared_3D_cube", ["is_compressible"], "probed", {"writer": prefix, "i": i}))
kb.close()
"""

# Imports a large file in one transaction and says when it starts.
IMPORTER = _NAMES + r"""
import sys
from probeplan.knowledge import EXPORT_FORMAT, KnowledgeBase
kb = KnowledgeBase(sys.argv[1])
n = int(sys.argv[2])
data = {"format": EXPORT_FORMAT, "entries": [
    {"name": name_for(i, "imp"), "properties": ["is_rigid"], "evidence": {"padding": "y" * 2000}} for i in range(n)]}
print("start", flush=True)
kb.import_(data)
print("done", flush=True)
"""


def _integrity(path: Path) -> str:
    con = sqlite3.connect(path)
    try:
        return con.execute("PRAGMA integrity_check").fetchone()[0]
    finally:
        con.close()


def test_a_writer_killed_mid_loop_loses_no_committed_entry(tmp_path):
    path = tmp_path / "kb.sqlite"
    committed: list[int] = []
    start = 0
    for stop_after in (40, 90, 25):  # kill at a few different points, reusing the same file
        proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path), str(start)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seen = 0
        for line in proc.stdout:
            committed.append(int(line))
            seen += 1
            if seen >= stop_after:
                proc.send_signal(signal.SIGKILL)
                break
        rest, err = proc.communicate(timeout=30)
        assert proc.returncode == -signal.SIGKILL, err
        committed += [int(x) for x in rest.split()]  # printed before the kill, so committed too
        start = committed[-1] + 1

        assert _integrity(path) == "ok"
        with KnowledgeBase(path) as kb:
            stored = {e.name: e for e in kb.entries()}
        for i in committed:
            entry = stored[name_for(i, "k")]
            assert entry.evidence == {"i": i, "padding": "x" * 4000}
        # At most the one put() that returned but had not printed yet is stored beyond the reported ones.
        assert len(committed) <= len(stored) <= len(committed) + 1


def test_an_import_killed_midway_is_all_or_nothing(tmp_path):
    path = tmp_path / "kb.sqlite"
    with KnowledgeBase(path) as kb:
        kb.put(Entry("white_3D_cuboid", ["is_rigid"]))
        before = kb.entries()
    n = 3000
    proc = subprocess.Popen([sys.executable, "-c", IMPORTER, str(path), str(n)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "start"
    time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)

    assert _integrity(path) == "ok"
    with KnowledgeBase(path) as kb:
        names = {e.name for e in kb.entries()}
        assert kb.get("white_3D_cuboid") == before[0]
    assert len(names) in (1, 1 + n)


def test_two_processes_write_at_once_without_losing_anything(tmp_path):
    path, go = tmp_path / "kb.sqlite", tmp_path / "go"
    count = 120
    procs = [subprocess.Popen([sys.executable, "-c", RACER, str(path), prefix, str(count), str(go)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for prefix in ("p", "q")]
    time.sleep(0.3)  # let both open the (new) file, racing to create the schema
    go.touch()
    for proc in procs:
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
        assert err == ""

    assert _integrity(path) == "ok"
    with KnowledgeBase(path) as kb:
        entries = {e.name: e for e in kb.entries()}
        assert len(entries) == 2 * count + 1
        for prefix in ("p", "q"):
            for i in range(count):
                assert entries[name_for(i, prefix)].evidence == {"writer": prefix, "i": i}
        shared = entries["shared_3D_cube"]
        assert shared.evidence["i"] == count - 1  # the last upsert of whichever writer finished last
        assert shared.created_at < shared.updated_at
    con = sqlite3.connect(path)
    try:
        assert con.execute("SELECT COUNT(*) FROM schema_version").fetchone()[0] == 1
    finally:
        con.close()


# Opens the knowledge base once the go file appears, as several processes starting at once would.
OPENER = r"""
import os, sys, time
from probeplan.knowledge import KnowledgeBase

path, go = sys.argv[1], sys.argv[2]
while not os.path.exists(go):
    time.sleep(0.0005)
KnowledgeBase(path).close()
"""


def test_several_processes_opening_a_new_file_at_once_all_open_it(tmp_path):
    """Four processes open a file that does not exist yet at the same instant, five times over: each switches it
    to write-ahead logging, and none is told the database is locked (SQLite does not wait for that itself)."""
    for round_ in range(5):
        d = tmp_path / f"round{round_}"
        d.mkdir()
        procs = [subprocess.Popen([sys.executable, "-c", OPENER, str(d / "kb.sqlite"), str(d / "go")],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(4)]
        time.sleep(0.3)
        (d / "go").touch()
        for proc in procs:
            _, err = proc.communicate(timeout=120)
            assert proc.returncode == 0, err[-500:]
        with KnowledgeBase(d / "kb.sqlite") as kb:
            assert kb.path.is_file()
        assert sqlite3.connect(d / "kb.sqlite").execute("PRAGMA journal_mode").fetchone()[0] == "wal"
