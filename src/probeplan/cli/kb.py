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
from ..knowledge import ENV_VAR, POLICY_ENV_VAR, Entry, KnowledgeBase, Provenance, resolve_kb_path
from ..model import ObjectName, ProbeplanError
from .app import app
from .common import dumps, emit

#: The ``--kb PATH`` option, for every command that reads or writes the knowledge base.
KbOption = Annotated[Optional[Path], typer.Option(
    "--kb", metavar="PATH", show_default=False,
    help=f"Knowledge base file (default: ${ENV_VAR}, else kb.sqlite in the user data directory).")]
#: The ``--kb-policy`` option, for every command that decides properties with the knowledge base.
KbPolicyOption = Annotated[Optional[str], typer.Option(
    "--kb-policy", metavar="trust|confirm|probe", show_default=False,
    help=f"What a knowledge-base hit is worth: trust it (the paper's Alg. 1, with warnings), confirm it with a "
         f"check by the robot first, or probe every object (default: ${POLICY_ENV_VAR}, else confirm).")]
JsonOption = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]


def open_kb(kb: Path | None) -> KnowledgeBase:
    """Open the knowledge base that ``--kb`` (or the environment, or the default) names."""
    return KnowledgeBase(resolve_kb_path(kb))


kb_app = typer.Typer(help="The knowledge base K: objects whose properties are known.", no_args_is_help=True)
app.add_typer(kb_app, name="kb")


VariantOption = Annotated[Optional[int], typer.Option(
    "--variant", metavar="N", min=1, show_default=False, help="Only this variant of the name.")]


def _line(e: dict) -> str:
    name = f"{e['name']}#{e['variant']}" if e.get("variant") else e["name"]
    return f"{name:<30} {', '.join(e['properties']):<28} {e['provenance']:<9} {e['updated_at']}"


def _signature_lines(sig: dict) -> list[str]:
    lines = []
    size = sig.get("size") or {}
    if size:
        lines.append("size:        " + ", ".join(f"{k[:-2]} {v * 100:.1f} cm" for k, v in size.items()
                                                 if isinstance(v, (int, float))))
    colour = sig.get("colour") or {}
    if colour:
        lines.append(f"colour:      {colour.get('name', '')} (sRGB {', '.join(f'{c:.0f}' for c in colour.get('rgb', []))})")
    fp = sig.get("fingerprint") or {}
    if fp:
        decisive = "; ".join(f"{m} {d['value']:.4g} (threshold {d['threshold']:.4g})"
                             for m, d in (fp.get("decisive") or {}).items())
        lines.append(f"fingerprint: {fp.get('property')} by {fp.get('method') or '?'} ({fp.get('action') or '?'})"
                     + (f": {decisive}" if decisive else "")
                     + (f"; {len(fp.get('measures') or {})} measures stored" if fp.get("measures") else ""))
    return lines or ["signature:   none measured"]


def _show_entry(e: dict) -> None:
    title = f"{e['name']}" + (f"  variant {e['variant']}" if e.get("variant") else "")
    print(f"{title}\n  properties:  {', '.join(e['properties'])}\n  provenance:  {e['provenance']}\n"
          f"  created:     {e['created_at']}\n  updated:     {e['updated_at']}")
    for line in _signature_lines(e.get("signature") or {}):
        print("  " + line)
    checks = e.get("checks") or []
    if checks:
        last = checks[-1]
        print(f"  checks:      {len(checks)} agreeing check(s) kept; last {last.get('at', '')} "
              f"({last.get('action', '')}, {last.get('probes', '?')} probe(s), {last.get('seconds', 0):.2f} s)")
    if e["evidence"]:
        print("  evidence:    " + dumps(e["evidence"]).replace("\n", "\n  "))


def _show_variants(d: dict) -> None:
    n = len(d["variants"])
    print(f"{d['name']}: {n} variant{'s' if n != 1 else ''}"
          + (" (look-alikes: same name, different behaviour)" if n > 1 else ""))
    for e in d["variants"]:
        print()
        _show_entry(e)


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
    """Show every variant of one object with its signature and evidence (red_3D_cuboid_2 shows red_3D_cuboid)."""
    with open_kb(kb) as base:
        found = base.variants(name)
        if not found:
            raise ProbeplanError(f"no entry for {name!r} in the knowledge base {base.path}")
    data = {"name": found[0].name, "kb": str(base.path), "variants": [e.to_dict() for e in found]}
    emit(data, as_json, _show_variants)


@kb_app.command("add")
def add_cmd(
    name: Annotated[str, typer.Argument(metavar="NAME", help="Object name, e.g. red_3D_cuboid.")],
    properties: Annotated[Optional[list[str]], typer.Option(
        "--property", "-p", metavar="PROPERTY", help="A property such as is_plastic; repeat for more.")] = None,
    evidence: Annotated[Optional[str], typer.Option(
        "--evidence", metavar="JSON", help='Evidence as a JSON object, e.g. \'{"note": "seen bending"}\'.')] = None,
    provenance: Annotated[str, typer.Option(metavar="probed|manual|imported", help="Where the entry comes from.")] = Provenance.MANUAL.value,
    variant: VariantOption = None,
    new_variant: Annotated[bool, typer.Option(
        "--new-variant", help="Add a further variant of the name (a look-alike) instead of replacing one.")] = False,
    kb: KbOption = None,
    as_json: JsonOption = False,
) -> None:
    """Add an object, or replace what is known about it (its creation time is kept).

    A name with several variants needs --variant N (replace that one) or --new-variant (add one more).
    """
    if not properties:
        raise ProbeplanError("kb add needs at least one --property (e.g. --property is_rigid)")
    if variant is not None and new_variant:
        raise ProbeplanError("give --variant N or --new-variant, not both")
    entry = Entry(name, frozenset(properties), Provenance.parse(provenance), _parse_evidence(evidence),
                  variant=variant)
    with open_kb(kb) as base:
        stored = base.add_variant(entry) if new_variant else base.put(entry)
    emit(stored.to_dict(), as_json, _show_entry)


@kb_app.command("forget")
def forget_cmd(name: Annotated[str, typer.Argument(metavar="NAME", help="Object name, e.g. red_3D_cuboid.")],
               variant: VariantOption = None, kb: KbOption = None, as_json: JsonOption = False) -> None:
    """Remove an object (every variant, or just --variant N) from the knowledge base."""
    with open_kb(kb) as base:
        if not base.forget(name, variant):
            which = f" variant {variant}" if variant is not None else ""
            raise ProbeplanError(f"no entry for {name!r}{which} in the knowledge base {base.path}")
        data = {"name": ObjectName.parse(name).base, "variant": variant, "forgotten": True, "kb": str(base.path)}
    emit(data, as_json, lambda d: print(f"forgot {d['name']}" + (f" variant {variant}" if variant else "")))


@kb_app.command("export")
def export_cmd(file: Annotated[Optional[Path], typer.Argument(
                   metavar="FILE", help="Where to write the JSON export; standard output when omitted or '-'.")] = None,
               kb: KbOption = None) -> None:
    """Write every variant as JSON: {"format": "probeplan-kb/2", "entries": [...]}."""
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


# ---- bench kb -------------------------------------------------------------------------

def _register_bench() -> None:
    from .bench import bench_app

    @bench_app.command("kb")
    def bench_kb_cmd(
        out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Where bench.json, report.md and the "
                                                                             "knowledge bases are written.")],
        seeds: Annotated[int, typer.Option("--seeds", metavar="N", min=1, help="Seeds per policy.")] = 10,
        seed: Annotated[int, typer.Option("--seed", metavar="S", min=0, help="First seed.")] = 0,
        policies: Annotated[str, typer.Option(
            "--policies", metavar="LIST", help="Comma-separated policies to compare.")] = "trust,confirm,probe",
        kb_policy: KbPolicyOption = None,
        sequence: Annotated[Optional[Path], typer.Option(
            "--sequence", metavar="FILE", show_default=False,
            help="A sequence file (YAML: scenes, optional name and truth); default: the look-alike sequence.")]
            = None,
        as_json: JsonOption = False,
        quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress on stderr.")] = False,
    ) -> None:
        """Look-alike sequences on one knowledge base: accuracy and probes spent per policy."""
        from ..bench.kb import bench_kb, load_sequence, show

        chosen = tuple(p.strip() for p in (kb_policy or policies).split(",") if p.strip())
        if not chosen:
            raise ProbeplanError("--policies: give at least one of trust, confirm, probe")
        seq = load_sequence(sequence) if sequence is not None else None
        say = None if quiet else (lambda text: print(text, file=sys.stderr))
        data = bench_kb(out, seeds=seeds, seed=seed, policies=chosen, sequence=seq, progress=say)
        emit(data, as_json, show)
        if not data["targets_met"] and "confirm" in chosen:
            raise typer.Exit(1)


_register_bench()
