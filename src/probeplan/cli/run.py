"""Commands: ``probeplan run`` (the whole pipeline on one scene) and ``probeplan bench run`` (its speed).

Exit codes of ``run``: 0 when the plan is valid, 1 when it is not, 2 for bad input, 3 when the plan is valid
but some object could not be probed (``unknown``, planned with the conservative assumption), 4 when a stage
failed (run.json and the report are still written; see docs/run.md), 5 when ``--execute`` was asked for
and the valid plan did not pack the bin.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app
from .bench import bench_app
from .common import ForceOption
from .kb import KbOption, KbPolicyOption
from .vision import DetectorOpt, DetectorWeightsOpt, VitWeightsOpt

InstanceOption = Annotated[Optional[int], typer.Option(
    "--instance", metavar="N", show_default=False, help="Paper instance 1–38 to lay out on the table.")]
SceneOption = Annotated[Optional[Path], typer.Option(
    "--scene", metavar="FILE", show_default=False,
    help="Scene file (YAML): objects (a list of spec names or paths), optional name and instruction.")]
SeedOption = Annotated[int, typer.Option("--seed", metavar="S", help="Layout, camera and lighting seed.")]
LlmOption = Annotated[str, typer.Option(
    "--llm", metavar="SPEC", help="Language model for the llm stages: offline, openai:MODEL, record:FILE[=SPEC] "
                                  "or replay:FILE.")]


#: ``run``'s exit code when the plan is valid but some object could not be probed (docs/run.md).
EXIT_UNKNOWN = 3


def _show(d: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(show_lines=False)
    for col in ("object", "property", "source", "knowledge base"):
        table.add_column(col)
    for o in d["objects"]:
        kb = o.get("kb") or {}
        status = o.get("kb_status", "")
        if kb.get("variant") and status != "probed":
            status += f" (#{kb['variant']})"
        if kb.get("lookalike_warning"):
            status += " look-alike?" if o.get("kb_status") == "trusted" else " look-alike"
        table.add_row(o["name"], ", ".join(o["properties"]), o["source"], status)
    Console().print(table)
    print(f"objects: {len(d['objects'])} ({d['probed']} probed, {d['known']} from the knowledge base {d['kb']}"
          + (f", {len(d['unknown'])} unknown" if d.get("unknown") else "") + ")")
    if "kb_counts" in d:
        c, k = d["kb_counts"], d["kb_checks"]
        print(f"knowledge base (policy {d['kb_policy']}): {c['trusted']} trusted, {c['confirmed']} confirmed, "
              f"{c['contradicted']} contradicted (look-alike found), {c['probed']} probed; "
              f"checks cost {k['probes']} probe(s), {k['seconds']:.1f} s ({k.get('robot_s', 0):.1f} s of robot motion)")
    print(f"plan ({d['plan_length']} steps, shortest possible {d['optimal_length']}, planner {d['planner']}):")
    for i, step in enumerate(d["plan"], 1):
        print(f"  {i:3d}. {step}")
    v = d["validation"]
    print(f"valid: {v['success']} (replans: {d['replans']})")
    for e in v["semantic_errors"]:
        print(f"  {e}")
    if d["llm_calls"]:
        print(f"language model: {d['llm_calls']} calls, {d['llm']['tokens_in']} tokens in, "
              f"{d['llm']['tokens_out']} out, cost ${d['llm'].get('cost_usd', 0):.4f}")
    if "execution" in d and "steps" in d["execution"]:
        from .execute import show_execution

        show_execution(d["execution"])
    print(f"time: {d['timings']['total']:.1f} s")
    print(f"report: {d['files']['report_html']}")


@app.command("run")
def run_cmd(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Directory for the report, images and plan.")],
    instance: InstanceOption = None,
    scene: SceneOption = None,
    seed: SeedOption = 0,
    kb: KbOption = None,
    kb_policy: KbPolicyOption = None,
    naming: Annotated[str, typer.Option("--naming", metavar="offline|llm", help="Who names the objects.")] = "offline",
    probing: Annotated[str, typer.Option(
        "--probing", metavar="measured|image|image+name|robot|robot+tree",
        help="Who decides an unseen object's property.")] = "measured",
    domain: Annotated[str, typer.Option(
        "--domain", metavar="offline|llm", help="Who writes the domain, initial state and goal.")] = "offline",
    planner: Annotated[str, typer.Option(
        "--planner", metavar="fast-downward-opt|fast-downward|llm",
        help="Who writes the plan (any registered planner name).")]
        = "fast-downward-opt",
    llm: LlmOption = "offline",
    detector: DetectorOpt = "classical",
    detector_weights: DetectorWeightsOpt = None,
    vit_weights: VitWeightsOpt = None,
    max_replans: Annotated[int, typer.Option("--max-replans", metavar="N", help="Replanning rounds at most.")] = 5,
    timeout: Annotated[float, typer.Option(
        "--timeout", metavar="S", help="Wall-clock limit for running one plan script in the sandbox.")] = 10.0,
    execute: Annotated[bool, typer.Option(
        "--execute", help="Carry a valid plan out in the lab and film it (exit 5 when the bin is not packed).")] = False,
    no_video: Annotated[bool, typer.Option("--no-video", help="With --execute: do not film the execution.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the run JSON on stdout.")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress on stderr.")] = False,
    frames: Annotated[int, typer.Option(
        "--frames", metavar="N", min=0, help="Frames recorded of each probe for its animations (0: none).")] = 30,
    force: ForceOption = False,
) -> None:
    """Run the whole method on a scene: detect, name, look up or probe, plan, validate, report."""
    from ..lab import prepare_lab
    from ..run.options import RunOptions

    prepare_lab(RunOptions.lab)         # the lab's one-off set-up runs beside the imports below
    from ..run import run
    from ..run.progress import Progress, RichProgress
    from .common import emit

    options = RunOptions(out=out, instance=instance, scene=scene, seed=seed, kb=kb, naming=naming, probing=probing,
                         domain=domain, planner=planner, llm=llm, max_replans=max_replans, timeout=timeout,
                         detector=detector, detector_weights=detector_weights, vit_weights=vit_weights,
                         probe_frames=frames, force=force, kb_policy=kb_policy,
                         execute=execute, video=not no_video)
    if quiet:
        progress = Progress()
    else:
        from .common import console

        progress = RichProgress(console)
    result = run(options, progress)
    if result.status == "failed":
        _fail(result.to_dict(), as_json)
    emit(result.to_dict(), as_json, _show)
    if not result.success:
        raise typer.Exit(1)
    if execute and not (result.execution or {}).get("success"):
        from .execute import EXIT_EXECUTION_FAILED

        raise typer.Exit(EXIT_EXECUTION_FAILED)
    if result.unknown:
        raise typer.Exit(EXIT_UNKNOWN)


#: ``probeplan run``'s exit code when a stage failed (run.json and the report are written all the same).
EXIT_STAGE_FAILED = 4


def _fail(data: dict, as_json: bool) -> None:
    """A run that stopped at a stage: its JSON (with --json), one error line, exit 4."""
    import sys

    from .common import dumps

    if as_json:
        sys.stdout.write(dumps(data) + "\n")
    llm = data["llm"]
    spent = f"; {llm['calls']} model call(s), cost ${llm.get('cost_usd', 0):.4f} so far" if llm.get("calls") else ""
    print(f"probeplan: error: {data['error']}{spent}; run.json and the report are in {data['out']}", file=sys.stderr)
    raise typer.Exit(EXIT_STAGE_FAILED)


@bench_app.command("run")
def bench_run_cmd(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Where the runs and bench.json are written.")],
    instance: Annotated[int, typer.Option("--instance", metavar="N", min=1, max=38, help="Paper instance to run.")] = 15,
    repeats: Annotated[int, typer.Option("--repeats", "-r", metavar="N", min=1, help="Timed runs of each kind.")] = 3,
    seed: SeedOption = 0,
    kb_policy: Annotated[Optional[str], typer.Option(
        "--kb-policy", metavar="LIST", show_default=False,
        help="Policies of the known-K runs, comma-separated; the first decides the target and is used for the "
             "empty run (default: $PROBEPLAN_KB_POLICY, else confirm, with trust beside it).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the figures as JSON on stdout.")] = False,
) -> None:
    """Wall time of `probeplan run` with an empty knowledge base and with every object known."""
    from ..knowledge import KbPolicy, resolve_policy
    from ..run.benchmark import bench_run, show

    from .common import emit

    if kb_policy:
        policies = tuple(KbPolicy.parse(p).value for p in kb_policy.split(",") if p.strip())
    else:
        policies = tuple(dict.fromkeys((resolve_policy().value, "trust")))
    data = bench_run(out, instance=instance, repeats=repeats, seed=seed, kb_policies=policies)
    emit(data, as_json, show)
    if not data["targets_met"]:
        raise typer.Exit(1)
