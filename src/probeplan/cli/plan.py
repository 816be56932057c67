"""Commands: ``plan``, ``validate``, ``export-pddl`` and ``bench planner``.

Exit codes: 0 when the plan is valid (``plan``) or the script succeeds
(``validate``), 1 when it is not, 2 for bad input.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..model import ProbeplanError, Task
from .app import app
from .bench import bench_app
from .common import emit

JsonOption = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]
InstanceOption = Annotated[Optional[int], typer.Option(
    "--instance", metavar="N", show_default=False, help="Paper instance 1–38, with ground-truth properties.")]
TaskOption = Annotated[Optional[Path], typer.Option(
    "--task", metavar="FILE", show_default=False,
    help="Task file (YAML or JSON) of objects with known properties: "
         "{instruction: ..., objects: [{name: ..., properties: [...]}, ...]}.")]
#: The old name of --task, still read (run --scene is a different format: lab objects to probe).
OldSceneOption = Annotated[Optional[Path], typer.Option("--scene", metavar="FILE", hidden=True, show_default=False)]
TimeoutOption = Annotated[float, typer.Option(
    "--timeout", metavar="S", help="Wall-clock limit for running a script in the sandbox.")]


def _task(instance: int | None, task: Path | None, old_scene: Path | None = None) -> Task:
    if old_scene is not None:
        if task is not None:
            raise ProbeplanError("give --task FILE (--scene is its old name), not both")
        task = old_scene
    if (instance is None) == (task is None):
        raise ProbeplanError("give exactly one of --instance N or --task FILE")
    if instance is not None:
        from .. import dataset

        return dataset.instance_task(instance)
    from ..instance import load_task

    assert task is not None
    loaded = load_task(task)
    if old_scene is not None:       # after reading it: a bad file is still one line
        print("probeplan: note: --scene is deprecated here; the file is a task file, give it as --task FILE",
              file=sys.stderr)
    return loaded


def _show_plan(d: dict) -> None:
    print(f"objects: {', '.join(o['name'] + ' (' + ', '.join(o['properties']) + ')' for o in d['objects'])}")
    for w in d["warnings"]:
        print(f"warning: {w}")
    print(f"plan ({d['plan_length']} steps, planner {d['planner']}, {d['time_s']:.3f} s):")
    for i, step in enumerate(d["plan"], 1):
        print(f"  {i:3d}. {step}")
    print(f"valid: {d['valid']}   optimal: {d['optimal']} (shortest possible: {d['optimal_length']} steps)")
    for r in d.get("rounds", [])[:-1]:       # with a model: what each rejected round got wrong
        why = r["semantic_errors"] or ([r["syntax_error"]] if r["syntax_error"] else r["unreached"])
        print(f"round {r['round']} rejected (case {r['case']}): {'; '.join(map(str, why))}")
    if "llm" in d:
        print(f"replans: {d['replans']}   model calls: {d['llm']['calls']}")
    if d["pddl_validation"] and not d["pddl_validation"]["valid"]:
        print(f"PDDL validation: {d['pddl_validation']['reason']}")
    for name, path in d["files"].items():
        print(f"wrote {name}: {path}")


@app.command("plan")
def plan_cmd(
    instance: InstanceOption = None,
    task_file: TaskOption = None,
    old_scene: OldSceneOption = None,
    planner: Annotated[Optional[str], typer.Option(
        "--planner", metavar="NAME", show_default=False,
        help="Planner to use (default: fast-downward-opt), or llm.")] = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR", show_default=False,
        help="Write plan.py (the paper-style script), plan.txt, goal.md, domain.py, each round's script and "
             "(offline domain) domain.pddl and problem.pddl here.")] = None,
    timeout: TimeoutOption = 10.0,
    domain: Annotated[str, typer.Option(
        "--domain", metavar="offline|llm",
        help="Who writes the Python domain, initial state and goal: the offline generator or the language model.")
    ] = "offline",
    llm: Annotated[str, typer.Option(
        "--llm", metavar="SPEC",
        help="Language model for --planner llm / --domain llm: openai:MODEL, record:FILE, replay:FILE or offline.")
    ] = "offline",
    max_replans: Annotated[int, typer.Option("--max-replans", metavar="N", help="Replanning rounds at most.")] = 5,
    as_json: JsonOption = False,
) -> None:
    """Plan a paper instance or a task file, and validate the plan (PDDL and script; with a model, replanning)."""
    from ..fileio import check_output_dir
    from ..planning import DEFAULT_PLANNER, PlanningConfig, solve
    from ..validation import check_timeout

    check_timeout(timeout)           # options first: nothing is planned with a bad one
    if max_replans < 0:
        raise ProbeplanError(f"--max-replans {max_replans}: must be 0 or more")
    if out is not None:
        check_output_dir(out)
    task = _task(instance, task_file, old_scene)
    if domain not in ("offline", "llm"):
        raise ProbeplanError(f"unknown --domain {domain!r} (offline or llm)")
    chat = None
    if planner == "llm" or domain == "llm":
        from ..llm.spec import chat_model_or_none

        chat = chat_model_or_none(llm)
        if chat is None:
            raise ProbeplanError("--planner llm and --domain llm need a language model: "
                                 "give --llm openai:MODEL, record:FILE or replay:FILE")
        if out is not None:
            from ..llm.transcript import Transcript

            chat.transcript = Transcript(out)          # every call, as in a run folder (docs/llm.md)
    try:
        config = PlanningConfig(planner or DEFAULT_PLANNER, domain=domain, chat=chat, max_replans=max_replans,
                                timeout=timeout, check_pddl=True)
        outcome = solve(task, config)
        usage = chat.usage_report() if chat is not None else None
    finally:
        if chat is not None:
            chat.close()
    if out is not None:
        outcome.write(out)
    data = outcome.to_dict(usage)
    if chat is not None:
        data["warnings"] += chat.warnings
        left = chat.unused_answers()
        if left:
            data["warnings"].append(f"{chat.spec}: {sum(left.values())} answer(s) of the cassette were never used ("
                                    + ", ".join(f"{k}: {v}" for k, v in left.items()) + ")")
        if chat.transcript is not None:
            data["files"]["llm_transcript"] = str(chat.transcript.path)
    emit(data, as_json, _show_plan)
    if not data["valid"]:
        raise typer.Exit(1)


def _show_verdict(d: dict) -> None:
    for line in d["output"]:
        print(f"| {line}")
    print(f"success: {d['success']}")
    if d["syntax_error"]:
        print(f"syntax error: {d['syntax_error']}")
    if d["runtime_error"]:
        print(f"runtime error: {d['runtime_error']}")
    if d["blocked"]:
        print(f"blocked: {d['blocked']}")
    if d["semantic_errors"]:
        print(f"semantic errors ({len(d['semantic_errors'])}):")
        for e in d["semantic_errors"]:
            print(f"  {e}")
    if d.get("violations"):
        print(f"steps the task's domain does not allow ({len(d['violations'])}):")
        for v in d["violations"]:
            print(f"  {v}")
    print(f"goal reached: {d['goal_reached']}")
    if d["unreached"]:
        print(f"unreached: {', '.join(d['unreached'])}")
    iso = d.get("isolation") or {}
    if iso:
        print(f"judged against: {d.get('judged_against')}; sandbox: {iso.get('os_sandbox')}; "
              f"seccomp: {iso.get('seccomp')}")


@app.command("validate")
def validate_cmd(
    script: Annotated[Path, typer.Argument(metavar="SCRIPT.py", help="A paper-style Python plan script.")],
    goal: Annotated[Optional[Path], typer.Option(
        "--goal", metavar="GOAL.md", show_default=False,
        help="Goal table (Markdown); default: every Object instance ends in the bin.")] = None,
    timeout: TimeoutOption = 10.0,
    instance: Annotated[Optional[int], typer.Option(
        "--instance", metavar="N", show_default=False,
        help="Judge the plan against paper instance N (default: the objects the script declares).")] = None,
    task_file: Annotated[Optional[Path], typer.Option(
        "--task", metavar="FILE", show_default=False,
        help="Judge the plan against this task file's objects and properties.")] = None,
    old_scene: OldSceneOption = None,
    as_json: JsonOption = False,
) -> None:
    """Run a plan script in the sandbox, then judge the steps it printed against the task's domain."""
    from ..validation import TrustedWorld, check_timeout, validate_script_file

    check_timeout(timeout)
    given = instance is not None or task_file is not None or old_scene is not None
    world = TrustedWorld.from_task(_task(instance, task_file, old_scene)) if given else None
    verdict = validate_script_file(script, goal, timeout, world)
    emit(verdict.to_dict(), as_json, _show_verdict)
    if not verdict.success:
        raise typer.Exit(1)


@app.command("export-pddl")
def export_pddl_cmd(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Directory for domain.pddl and problem.pddl.")],
    instance: InstanceOption = None,
    task_file: TaskOption = None,
    old_scene: OldSceneOption = None,
    as_json: JsonOption = False,
) -> None:
    """Write the domain and the problem of a paper instance or a task file as PDDL."""
    from ..domain import build_problem, compile_domain, write_pddl
    from ..fileio import check_output_dir
    from ..instance import describe_instance

    check_output_dir(out)
    task = _task(instance, task_file, old_scene)
    domain = compile_domain(task)
    d, p = write_pddl(build_problem(domain, describe_instance(task, domain)), out)
    data = {"domain": str(d), "problem": str(p), "warnings": domain.warnings}

    def human(x: dict) -> None:
        for w in x["warnings"]:
            print(f"warning: {w}")
        print(f"wrote {x['domain']}\nwrote {x['problem']}")

    emit(data, as_json, human)


def _sizes(text: str) -> list[int]:
    try:
        sizes = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise ProbeplanError(f"--sizes must be comma-separated whole numbers, not {text!r}") from None
    if not sizes or any(s < 1 for s in sizes):
        raise ProbeplanError("--sizes needs at least one size, each at least 1")
    return sizes


@bench_app.command("planner")
def bench_planner_cmd(
    sizes: Annotated[str, typer.Option("--sizes", metavar="LIST", help="Scene sizes (objects), comma-separated.")] = "10,100,1000",
    repeat: Annotated[int, typer.Option("--repeat", metavar="N", min=1, help="Runs per size; the median is reported.")] = 3,
    planner: Annotated[str, typer.Option("--planner", metavar="NAME", help="Planner to time.")] = "fast-downward-opt",
    validate: Annotated[bool, typer.Option(
        "--validate", help="Also time both validators on each plan (not part of plan time).")] = False,
    full_search: Annotated[bool, typer.Option(
        "--full-search", help="Search the whole problem, without the symmetry reduction (for comparison).")] = False,
    as_json: JsonOption = False,
) -> None:
    """Plan time for synthetic scenes of 10, 100 and 1000 objects (target: 1000 in ≤ 5 s)."""
    from ..planning.benchmark import bench_planner

    data = bench_planner(_sizes(sizes), repeat, planner, validate, reduce_symmetry=not full_search)

    def human(d: dict) -> None:
        how = "symmetry reduction" if d["symmetry_reduction"] else "full search"
        print(f"planner {d['planner']} ({how}), target {d['target']}")
        for r in d["sizes"]:
            extra = ""
            if "pddl_validate_s" in r:
                extra = (f"  validate: pddl {r['pddl_validate_s']:.3f} s ({r['pddl_valid']}), "
                         f"script {r['script_validate_s']:.3f} s ({r['script_success']})")
            print(f"  {r['size']:6d} objects: median {r['median_s']:.3f} s (min {r['min_s']:.3f}, max {r['max_s']:.3f}),"
                  f" {r['plan_length']} steps, optimal length {r['optimal_length_reached']}{extra}")
        if d["target_met"] is not None:
            print(f"target met: {d['target_met']}")

    emit(data, as_json, human)


@bench_app.command("validate")
def bench_validate_cmd(
    repeat: Annotated[int, typer.Option("--repeat", min=1, metavar="N", help="Validations; the median is reported.")] = 10,
    script: Annotated[Optional[Path], typer.Option(
        "--script", metavar="SCRIPT.py", show_default=False,
        help="Script to validate (default: the offline plan script of paper instance 15).")] = None,
    as_json: JsonOption = False,
) -> None:
    """Wall-clock time of validating one plan script, sandbox start-up included (target: median <= 1 s)."""
    from ..planning.benchmark import bench_validate

    data = bench_validate(repeat, script)

    def human(d: dict) -> None:
        print(f"validate {d['script']}: median {d['median_s']:.3f} s (min {d['min_s']:.3f}, max {d['max_s']:.3f}) "
              f"over {d['repeat']} runs, success {d['success']}, {d['plan_length']} steps")
        print(f"os sandbox: {d['isolation'].get('os_sandbox')}; seccomp: {d['isolation'].get('seccomp')}")
        print(f"target {d['target']}: {'met' if d['target_met'] else 'NOT met'}")

    emit(data, as_json, human)
