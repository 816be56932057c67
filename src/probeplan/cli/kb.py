"""Commands: ``probeplan kb …``, the knowledge base of known objects.

Other command modules that touch the knowledge base take the same option::

    from .kb import KbOption, open_kb

    @app.command()
    def run(kb: KbOption = None) -> None:
        with open_kb(kb) as base:
            ...
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ..fileio import write_atomically
from ..knowledge import ENV_VAR, Entry, KnowledgeBase, Provenance, resolve_kb_path
from ..model import ObjectName, ProbeplanError
from .app import app
from .common import dumps, emit

#: The ``--kb PATH`` option, for every command that reads or writes the knowledge base.
KbOption = Annotated[Optional[Path], typer.Option(
    "--kb", metavar="PATH", show_default=False,
    help=f"Knowledge base file (default: ${ENV_VAR}, else kb.sqlite in the user data directory).")]
JsonOption = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]


def open_kb(kb: Path | None) -> KnowledgeBase:
    """Open the knowledge base that ``--kb`` (or the environment, or the default) names."""
    return KnowledgeBase(resolve_kb_path(kb))


kb_app = typer.Typer(help="The knowledge base K: objects whose properties are known.", no_args_is_help=True)
app.add_typer(kb_app, name="kb")


def _line(e: dict) -> str:
    return f"{e['name']:<28} {', '.join(e['properties']):<28} {e['provenance']:<9} {e['updated_at']}"


def _show_entry(e: dict) -> None:
    print(f"{e['name']}\n  properties: {', '.join(e['properties'])}\n  provenance: {e['provenance']}\n"
          f"  created:    {e['created_at']}\n  updated:    {e['updated_at']}")
    if e["evidence"]:
        print("  evidence:   " + dumps(e["evidence"]).replace("\n", "\n  "))


@kb_app.command("path")
def path_cmd(kb: KbOption = None) -> None:
    """Print the knowledge base file that would be used."""
    print(resolve_kb_path(kb))


@kb_app.command("list")
def list_cmd(kb: KbOption = None, as_json: JsonOption = False) -> None:
    """List every known object."""
    with open_kb(kb) as base:
        data = {"kb": str(base.path), "entries": [e.to_dict() for e in base.entries()]}

    def human(d: dict) -> None:
        if not d["entries"]:
            print(f"the knowledge base {d['kb']} is empty")
        for e in d["entries"]:
            print(_line(e))

    emit(data, as_json, human)


@kb_app.command("show")
def show_cmd(name: Annotated[str, typer.Argument(metavar="NAME", help="Object name, e.g. red_3D_cuboid.")],
             kb: KbOption = None, as_json: JsonOption = False) -> None:
    """Show one object's entry (a duplicate name such as red_3D_cuboid_2 shows red_3D_cuboid)."""
    with open_kb(kb) as base:
        entry = base.get(name)
        if entry is None:
            raise ProbeplanError(f"no entry for {name!r} in the knowledge base {base.path}")
    emit(entry.to_dict(), as_json, _show_entry)


@kb_app.command("add")
def add_cmd(
    name: Annotated[str, typer.Argument(metavar="NAME", help="Object name, e.g. red_3D_cuboid.")],
    properties: Annotated[Optional[list[str]], typer.Option(
        "--property", "-p", metavar="PROPERTY", help="A property such as is_plastic; repeat for more.")] = None,
    evidence: Annotated[Optional[str], typer.Option(
        "--evidence", metavar="JSON", help='Evidence as a JSON object, e.g. \'{"note": "seen bending"}\'.')] = None,
    provenance: Annotated[str, typer.Option(metavar="probed|manual|imported", help="Where the entry comes from.")] = Provenance.MANUAL.value,
    kb: KbOption = None,
    as_json: JsonOption = False,
) -> None:
    """Add an object, or replace what is known about it (its creation time is kept)."""
    if not properties:
        raise ProbeplanError("kb add needs at least one --property (e.g. --property is_rigid)")
    entry = Entry(name, frozenset(properties), Provenance.parse(provenance), _parse_evidence(evidence))
    with open_kb(kb) as base:
        stored = base.put(entry)
    emit(stored.to_dict(), as_json, _show_entry)


@kb_app.command("forget")
def forget_cmd(name: Annotated[str, typer.Argument(metavar="NAME", help="Object name, e.g. red_3D_cuboid.")],
               kb: KbOption = None, as_json: JsonOption = False) -> None:
    """Remove an object from the knowledge base."""
    with open_kb(kb) as base:
        if not base.forget(name):
            raise ProbeplanError(f"no entry for {name!r} in the knowledge base {base.path}")
        data = {"name": ObjectName.parse(name).base, "forgotten": True, "kb": str(base.path)}
    emit(data, as_json, lambda d: print(f"forgot {d['name']}"))


@kb_app.command("export")
def export_cmd(file: Annotated[Optional[Path], typer.Argument(
                   metavar="FILE", help="Where to write the JSON export; standard output when omitted or '-'.")] = None,
               kb: KbOption = None) -> None:
    """Write every entry as JSON: {"format": "probeplan-kb/1", "entries": [...]}."""
    with open_kb(kb) as base:
        data = base.export()
    text = dumps(data) + "\n"
    if file is None or str(file) == "-":
        sys.stdout.write(text)
        return
    _write_export(file, text)
    print(f"exported {len(data['entries'])} entries to {file}", file=sys.stderr)


@kb_app.command("import")
def import_cmd(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="A JSON export file; '-' reads standard input.")],
    replace: Annotated[bool, typer.Option(
        "--replace", help="Make the knowledge base hold exactly the file's entries.")] = False,
    kb: KbOption = None,
    as_json: JsonOption = False,
) -> None:
    """Import entries from a JSON export, all or nothing. Without --replace, names already known are kept."""
    data = _read_json(file)
    with open_kb(kb) as base:
        counts = base.import_(data, replace=replace)
        result = {"kb": str(base.path), **counts}
    emit(result, as_json, lambda d: print(
        f"added {d['added']}, updated {d['updated']}, skipped {d['skipped']}, removed {d['removed']}"))


def _parse_evidence(text: str | None) -> dict:
    if text is None:
        return {}
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise ProbeplanError(f"--evidence is not valid JSON: {e.msg} at column {e.colno}") from None
    except RecursionError:
        raise ProbeplanError("--evidence is nested too deeply") from None
    if not isinstance(value, dict):
        raise ProbeplanError(f"--evidence must be a JSON object, not {type(value).__name__}")
    return value


def _read_json(file: Path) -> Any:
    try:
        text = sys.stdin.read() if str(file) == "-" else file.read_text(encoding="utf-8")
    except OSError as e:
        raise ProbeplanError(f"cannot read import file {file}: {e.strerror or e}") from None
    except UnicodeDecodeError:
        raise ProbeplanError(f"import file {file} is not UTF-8 text") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ProbeplanError(f"import file {file} is not valid JSON: {e.msg} (line {e.lineno}, column {e.colno})") \
            from None
    except RecursionError:
        raise ProbeplanError(f"import file {file} is nested too deeply") from None


def _write_export(file: Path, text: str) -> None:
    # a reader (or a crash) never sees half an export
    try:
        write_atomically(file, text)
    except OSError as e:
        raise ProbeplanError(f"cannot write export file {file}: {e.strerror or e}") from None
