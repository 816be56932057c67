"""Output folders that hold one result each: a rerun replaces the earlier run's files, nothing stale stays.

Every command that writes a folder of results (``run``, ``probe``, ``scene``) records what it wrote in
a manifest, ``.probeplan-manifest.json``, in that folder. The next command into the same folder first
removes every file the manifest lists (and the folders that leaves empty), so the result is exactly
what the new command wrote: no probe folder of an object that is not in this scene, no ``round_7.py``
of an earlier replanning.

A folder holding files that no manifest accounts for (your own files, or a run from before manifests)
is refused with one line, unless ``force`` is given; then those files are left as they are and only
the project's own earlier files are replaced. Files named in ``keep`` (a knowledge base or a cassette
that lives inside the folder) are neither removed nor counted as foreign, and never go in the manifest.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Iterable

from .fileio import write_atomically
from .model import ProbeplanError

MANIFEST = ".probeplan-manifest.json"
FORMAT = "probeplan-outputs/1"
#: Files SQLite keeps beside a database: kept with it.
_SIDECARS = ("-wal", "-shm", "-journal")


def _files(root: Path) -> set[str]:
    """Every file (or symlink) under ``root``, as POSIX paths relative to it."""
    out = set()
    for dirpath, dirnames, filenames in os.walk(root):
        base = Path(dirpath)
        # a symlinked directory is listed as an entry, never followed
        for name in [d for d in dirnames if (base / d).is_symlink()] + filenames:
            out.add((base / name).relative_to(root).as_posix())
    return out


def _inside(root: Path, rel: str) -> Path | None:
    """``root / rel`` when it stays inside ``root`` (a manifest entry cannot point elsewhere), else None."""
    path = root / rel
    try:
        path.parent.resolve().relative_to(root.resolve())
    except ValueError:
        return None
    return path


def read_manifest(root: Path) -> list[str]:
    """The files an earlier command recorded in ``root`` (empty when there is no readable manifest)."""
    try:
        data = json.loads((Path(root) / MANIFEST).read_text())
    except (OSError, ValueError):
        return []
    files = data.get("files") if isinstance(data, dict) else None
    return [f for f in files if isinstance(f, str)] if isinstance(files, list) else []


class OutputFolder:
    """One command's output folder; see the module's docstring. Use as a context manager::

        with OutputFolder(out, command="run", force=force, keep=[kb_path]):
            ...write files into out...

    Entering removes the earlier command's files (or refuses a folder of foreign files); leaving, even
    after an error, records what is now there in the manifest.
    """

    def __init__(self, root: Path | str, command: str, force: bool = False, keep: Iterable[Path | str] = ()) -> None:
        self.root = Path(root)
        self.command = command
        self.force = force
        self.keep: set[str] = set()
        for k in keep:
            self._keep(Path(k))
        self.foreign: set[str] = set()
        self.removed: list[str] = []

    def _keep(self, path: Path) -> None:
        try:
            rel = path.resolve().relative_to(self.root.resolve()).as_posix()
        except (ValueError, OSError):
            return                                  # outside the folder: nothing to protect here
        self.keep |= {rel, *(rel + s for s in _SIDECARS)}

    def prepare(self) -> None:
        """Make the folder ready: create it, remove the earlier command's files, refuse foreign ones."""
        root = self.root
        if root.exists() and not root.is_dir():
            raise ProbeplanError(f"--out {root}: exists and is not a directory")
        try:
            root.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise ProbeplanError(f"cannot create the output directory {root}: {e.strerror or e}") from None
        ours = set(read_manifest(root))
        present = _files(root) - {MANIFEST} - self.keep
        self.foreign = present - ours
        if self.foreign and not self.force:
            shown = sorted(self.foreign)
            more = f" and {len(shown) - 3} more" if len(shown) > 3 else ""
            raise ProbeplanError(f"--out {root}: holds files probeplan did not write ({', '.join(shown[:3])}{more}); "
                                 "choose an empty or new folder, or give --force to write into it anyway")
        for rel in sorted(ours & present):
            path = _inside(root, rel)
            if path is None:
                continue
            try:
                path.unlink()
                self.removed.append(rel)
            except FileNotFoundError:
                pass
            except OSError as e:
                raise ProbeplanError(f"cannot remove the earlier output {path}: {e.strerror or e}") from None
        self._prune()

    def _prune(self) -> None:
        """Remove the folders under the root that removing the old files left empty."""
        for dirpath, _, _ in os.walk(self.root, topdown=False):         # the deepest folders first
            path = Path(dirpath)
            if path != self.root and not path.is_symlink() and not any(path.iterdir()):
                path.rmdir()

    def written(self) -> list[str]:
        """The files under the folder that this command wrote (everything but foreign and kept files)."""
        return sorted(_files(self.root) - {MANIFEST} - self.foreign - self.keep)

    def commit(self) -> None:
        """Record what this command wrote in the manifest."""
        if not self.root.is_dir():
            return
        write_atomically(self.root / MANIFEST, json.dumps(
            {"format": FORMAT, "command": self.command, "files": self.written()}, indent=1) + "\n")

    def __enter__(self) -> "OutputFolder":
        self.prepare()
        return self

    def __exit__(self, *exc) -> None:
        self.commit()
