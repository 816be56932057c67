"""``probeplan execute``: carry a plan out in the lab and see whether the bin gets packed.

Exit codes: 0 every object in the bin and none damaged; 5 the execution did not succeed; 2 bad input.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from . import app

#: ``run --execute`` and ``execute``: the plan was valid (or given) but the bin was not packed.
EXIT_EXECUTION_FAILED = 5


def show_execution(ex: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(show_lines=False, title="execution")
    for col in ("#", "step", "tries", "seen", "note"):
        table.add_column(col)
    for s in ex["steps"]:
        table.add_row(str(s["index"]), s["step"], str(s["attempts"]), s["seen"] or ("ok" if s["ok"] else "failed"),
                      s["note"])
    Console().print(table)
    for o in ex["objects"]:
        state = "in the bin" if o["in_bin"] else "NOT in the bin"
        print(f"  {o['name']}: {state}{', damaged' if o['damaged'] else ''}"
              f"{' (' + o['reason'] + ')' if o['reason'] else ''}")
    inner = ex["bin_inner_m"]
    print(f"packed: {ex['in_bin']}/{ex['objects_total']} in the bin, {ex['damaged']} damaged, "
          f"fill height {ex['fill_height_m'] * 1000:.0f} mm of {inner[2] * 1000:.0f} mm, retries {ex['retries']}")
    print(f"success: {ex['success']} (simulated {ex['sim_time_s']:.1f} s in {ex['wall_time_s']:.1f} s)")
    if ex.get("files", {}).get("video"):
        print(f"film: {ex['files']['video']}")


@app.command("execute")
def execute_cmd(
    run_dir: Annotated[Optional[Path], typer.Argument(
        metavar="RUN_DIR", show_default=False, help="The --out folder of an earlier `probeplan run`: its plan is carried out.")] = None,
    scene: Annotated[Optional[Path], typer.Option(
        "--scene", metavar="FILE", show_default=False, help="Scene file to lay out instead of a run's (with --plan).")] = None,
    instance: Annotated[Optional[int], typer.Option(
        "--instance", metavar="N", show_default=False, help="Paper instance to lay out instead of a run's (with --plan).")] = None,
    plan: Annotated[Optional[Path], typer.Option(
        "--plan", metavar="PLAN.py", show_default=False,
        help="Paper-style plan script (any author, a language model's too): run in the sandbox, its trace is executed.")] = None,
    seed: Annotated[int, typer.Option("--seed", metavar="S", help="Layout seed (with --scene / --instance).")] = 0,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR", show_default=False,
        help="Where the execution is written (default: RUN_DIR, whose run.json gains the execution section).")] = None,
    no_video: Annotated[bool, typer.Option("--no-video", help="Do not film the execution.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the execution section as JSON on stdout.")] = False,
) -> None:
    """Carry a plan out in the lab: pick, bend, fold, place and push the scene's objects into the bin."""
    import json

    from ..fileio import write_atomically
    from ..lab import labs
    from ..model import ProbeplanError
    from ..reasoner.perception import perceive_targets
    from ..run.execution import execute, read_run, run_targets, scene_of_run, steps_from_lines
    from .common import emit

    if run_dir is not None and (scene is not None or instance is not None or plan is not None):
        raise ProbeplanError("give RUN_DIR, or --scene FILE / --instance N with --plan PLAN.py, not both")
    if run_dir is not None:
        data = read_run(run_dir)
        from ..model import Step

        steps = [Step.parse(s) for s in data["plan"]]
        if not steps:
            raise ProbeplanError(f"{run_dir}: the run has no plan to execute")
        lab_scene, lab_seed, targets = scene_of_run(data), int(data["scene"].get("seed", 0)), run_targets(data)
        out_dir = Path(out) if out is not None else Path(run_dir)
    else:
        if plan is None or (scene is None) == (instance is None):
            raise ProbeplanError("give RUN_DIR, or exactly one of --scene FILE / --instance N, and --plan PLAN.py")
        if seed < 0:
            raise ProbeplanError(f"--seed {seed}: must be 0 or more")
        if out is None:
            raise ProbeplanError("--out DIR is needed with --plan")
        from ..lab.simulator import instance_scene, scene_from_file
        from ..validation import validate_script
        from ..validation.script import read_script

        if instance is not None and not 1 <= instance <= 38:
            raise ProbeplanError(f"--instance {instance}: the paper has instances 1–38")
        lab_scene = instance_scene(instance) if instance is not None else scene_from_file(scene)
        verdict = validate_script(read_script(plan))
        if verdict.syntax_error or verdict.blocked:
            raise ProbeplanError(f"{plan}: the validator could not run it: {verdict.syntax_error or verdict.blocked}")
        steps = steps_from_lines(verdict.output)
        if not steps:
            raise ProbeplanError(f"{plan}: the script printed no plan steps ('<action> <object>' lines)")
        lab_seed = seed
        probe_lab = labs.create("mujoco")
        try:
            probe_lab.setup(lab_scene, seed=lab_seed)
            targets = perceive_targets(probe_lab)
        finally:
            probe_lab.close()
        unknown = sorted({s.obj for s in steps} - set(targets))
        if unknown:
            raise ProbeplanError(f"{plan}: the plan names objects perception did not find on the table: "
                                 f"{', '.join(unknown)} (found: {', '.join(sorted(targets))})")
        out_dir = Path(out)
    if out_dir.exists() and not out_dir.is_dir():
        raise ProbeplanError(f"--out {out_dir}: exists and is not a directory")
    section = execute(lambda: labs.create("mujoco"), lab_scene, lab_seed, steps, targets, out_dir, frames=not no_video)
    if run_dir is not None and out is None:
        data["execution"] = section
        data.setdefault("files", {}).update({f"execution_{k}": v for k, v in section["files"].items()})
        write_atomically(Path(run_dir) / "run.json", json.dumps(data, indent=2) + "\n")
        from ..report import write_reports

        write_reports(data, Path(run_dir))
    emit(section, as_json, show_execution)
    if not section["success"]:
        raise typer.Exit(EXIT_EXECUTION_FAILED)


from .bench import InstancesOpt, JsonOpt, OutOpt, QuietOpt, WorkersOpt, bench_app, parse_int_list  # noqa: E402


@bench_app.command("execution")
def bench_execution_cmd(
    out: OutOpt,
    instances: InstancesOpt = None,
    seeds: Annotated[int, typer.Option("--seeds", min=1, help="Layout seeds per rule-following plan.")] = 3,
    variant_seeds: Annotated[int, typer.Option(
        "--variant-seeds", min=0, help="Layout seeds per rule-breaking plan (0: none).")] = 1,
    workers: WorkersOpt = None,
    as_json: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Execute the offline plans of the paper instances, and plans that each break one rule, and compare."""
    import sys

    from ..bench.execution import bench_execution, markdown
    from .common import emit

    chosen = list(parse_int_list(instances, "instances", 1, 38)) or list(range(1, 39))

    def progress(i: int, n: int, row: dict) -> None:
        if not quiet:
            state = row.get("error") or ("ok" if row["success"] else "; ".join(row["problems"]) or "failed")
            print(f"[{i}/{n}] instance {row['instance']} seed {row['seed']} {row['variant']}: {state}",
                  file=sys.stderr, flush=True)

    data = bench_execution(out, chosen, seeds=seeds, variant_seeds=variant_seeds, workers=workers,
                           variants=variant_seeds > 0, progress=progress)
    emit(data, as_json, lambda d: print(markdown(d["summary"], d), end=""))


@bench_app.command("execute-run")
def bench_execute_run_cmd(
    out: OutOpt,
    instance: Annotated[int, typer.Option("--instance", metavar="N", min=1, max=38, help="Paper instance to run.")] = 15,
    repeats: Annotated[int, typer.Option("--repeats", "-r", metavar="N", min=1, help="Timed runs.")] = 1,
    as_json: JsonOpt = False,
) -> None:
    """Wall time of `probeplan run --instance N --execute` (a fresh process, empty K, film included): target 60 s."""
    from ..bench.execution import bench_execute_run
    from .common import emit

    data = bench_execute_run(out, instance=instance, repeats=repeats)
    emit(data, as_json, lambda d: print(f"run --instance {d['instance']} --execute: median {d['median_s']:.1f} s "
                                        f"(runs {', '.join(f'{w:.1f}' for w in d['wall_s'])}; target "
                                        f"{d['target_s']:.0f} s: {'met' if d['met'] else 'missed'})"))
    if not data["met"]:
        raise typer.Exit(1)
