"""Commands: ``probeplan bench …``, the benchmarks.

This module defines :data:`bench_app` and the paper-evaluation sweeps
(``detection``, ``naming``, ``probing``, ``planning``, ``all``); other stages
add their own speed and memory benchmarks to :data:`bench_app` from their modules.
"""

from __future__ import annotations

import inspect
import shlex
import sys
from pathlib import Path
from typing import Annotated, Optional, get_type_hints

import typer

from ..model import ProbeplanError
from .app import app

bench_app = typer.Typer(help="Benchmarks: speed, memory and the paper's evaluation.", no_args_is_help=True)
app.add_typer(bench_app, name="bench")

TrialsOpt = Annotated[int, typer.Option("--trials", "-T", metavar="N", min=1, help="Trials per case (the paper used 10).")]
InstancesOpt = Annotated[Optional[str], typer.Option(
    "--instances", metavar="LIST", help="Paper instances, e.g. 1-5,9 (default: all 38).")]
MethodsOpt = Annotated[Optional[str], typer.Option(
    "--methods", metavar="LIST",
    help="Comma-separated methods (default: the offline ones, plus the language-model ones when --llm is given).")]
LlmOpt = Annotated[str, typer.Option(
    "--llm", metavar="SPEC", help="offline, openai:MODEL, record:DIR[=openai:MODEL] or replay:DIR (one cassette per trial).")]
SeedOpt = Annotated[int, typer.Option("--seed", metavar="S", min=0, help="Master seed; every trial's seed derives from it.")]
WorkersOpt = Annotated[Optional[int], typer.Option("--workers", "-w", metavar="N", min=1, help="Parallel workers (default: one per core).")]
ExecutorOpt = Annotated[str, typer.Option("--executor", metavar="local|ray", help="Where trials run.")]
AddressOpt = Annotated[Optional[str], typer.Option(
    "--address", metavar="ADDR", help="Ray cluster address (with --executor ray; default: start Ray on this machine).")]
OutOpt = Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Output directory; rerunning resumes.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")]
ObjectsOpt = Annotated[Optional[str], typer.Option(
    "--objects", metavar="DIR|LIST",
    help="A directory of object spec files, or paper object indices, e.g. 1,5,A (default: 1–14 and the look-alikes).")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bars.")]


def parse_int_list(text: str | None, what: str, low: int, high: int) -> tuple[int, ...]:
    """``1-5,9`` → (1, 2, 3, 4, 5, 9), each within [low, high]."""
    if not text:
        return ()
    out: list[int] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        lo, dash, hi = part.partition("-")
        try:
            a, b = int(lo), int(hi) if dash else int(lo)
        except ValueError:
            raise ProbeplanError(f"--{what}: {part!r} is not a number or a range like 3-7") from None
        if a > b:
            raise ProbeplanError(f"--{what}: range {part!r} runs backwards")
        for n in range(a, b + 1):
            if not low <= n <= high:
                raise ProbeplanError(f"--{what}: {n} is outside {low}–{high}")
            if n not in out:
                out.append(n)
    return tuple(out)


def _split(text: str | None) -> tuple[str, ...]:
    return tuple(s.strip() for s in (text or "").split(",") if s.strip())


def _command_line() -> str:
    return "probeplan " + shlex.join(sys.argv[1:])


def _show(summary: dict) -> None:
    from .common import console

    for name, b in summary["benchmarks"].items():
        if b.get("skipped_reason"):
            console.print(f"[yellow]{name}: not run: {b['skipped_reason']}[/yellow]")
            continue
        console.print(f"[bold]{name}[/bold]: {b['trials']} trials ({b['ran']} run, {b['reused']} reused, "
                      f"{b['failed']} failed), trial time {b['trial_time_s']:.1f} s")
        for line in b.get("metrics", {}).get("headline", []):
            console.print(f"  {line}")
    console.print(f"wall time {summary['wall_s']:.1f} s")
    print(f"report: {Path(summary['out_dir']) / 'report.md'}")


def _run(names: list[str], *, trials: int, instances: str | None, methods: str | None, llm: str, seed: int,
         workers: int | None, executor: str, address: str | None, out: Path, as_json: bool,
         objects: str | None = None, quiet: bool = False, skip_unavailable: bool = False) -> None:
    from ..bench.benchmark import SweepOptions
    from ..bench.harness import run_sweep
    from .common import console, emit

    objects_dir, object_ids = "", ()
    if objects:
        p = Path(objects)
        if p.is_dir():
            objects_dir = str(p.resolve())
        elif p.exists() or "/" in objects:
            raise ProbeplanError(f"--objects {objects}: not a directory of object spec files")
        else:
            object_ids = _split(objects)
    opts = SweepOptions(trials=trials, seed=seed, methods=_split(methods),
                        instances=parse_int_list(instances, "instances", 1, 38),
                        objects=object_ids, objects_dir=objects_dir, llm=llm)
    result = run_sweep(names, opts, out, executor=executor, workers=workers, address=address,
                       command=_command_line(), progress=not quiet, console=console,
                       skip_unavailable=skip_unavailable)
    summary = result.to_dict()
    emit(summary, as_json, _show)
    for note in result.notes:
        console.print(f"probeplan: warning: {note}", markup=False, highlight=False)
    if result.failed:
        console.print(f"probeplan: {result.failed} trial(s) failed; each is listed with its error in "
                      f"{out / 'report.md'}. The same command with the same --out runs only those again once their "
                      "cause is fixed (a missing cassette, a killed worker); the seeds are deterministic, so with "
                      "nothing changed they fail the same way.")
        raise typer.Exit(1)


def _register(name: str, doc: str, *, instances: bool = True, objects: bool = False) -> None:
    """Add ``bench NAME``, showing only the options that apply to it (--instances, --objects)."""
    def command(out: OutOpt, trials: TrialsOpt = 10, instances: InstancesOpt = None, methods: MethodsOpt = None,
                llm: LlmOpt = "offline", seed: SeedOpt = 0, workers: WorkersOpt = None,
                executor: ExecutorOpt = "local", address: AddressOpt = None, objects: ObjectsOpt = None,
                as_json: JsonOpt = False, quiet: QuietOpt = False) -> None:
        from ..bench.benchmark import ALL_ORDER

        names = list(ALL_ORDER) if name == "all" else [name]
        _run(names, trials=trials, instances=instances, methods=methods, llm=llm, seed=seed, workers=workers,
             executor=executor, address=address, out=out, as_json=as_json, objects=objects, quiet=quiet,
             skip_unavailable=name == "all")

    signature = inspect.signature(command)
    hints = get_type_hints(command, include_extras=True)
    dropped = {option for option, shown in (("instances", instances), ("objects", objects)) if not shown}
    command.__signature__ = signature.replace(parameters=[  # type: ignore[attr-defined]
        p.replace(annotation=hints[p.name]) for p in signature.parameters.values() if p.name not in dropped])
    command.__doc__ = doc
    bench_app.command(name)(command)


_register("planning", "Fig. 9a: planning success after 0–5 replans (Case I, overall) and Case II, per planner.")
_register("detection", "Table 1b: detection success, missing and hallucinated objects per input variant.")
_register("naming", "Table 1a: naming accuracy (dimension, shape, both) per paper object.")
_register("probing", "Table 1c and Fig. 8: property-probing accuracy per object and method.", instances=False,
          objects=True)
_register("all", "Every benchmark above, into one report.", objects=True)
