"""``probeplan run``: from a scene on the table to a validated plan and a report (paper Fig. 2).

scene → capture → detect → name → K lookup / probe → domain → instance → plan →
validate (replanning loop) → report. Each stage's backend is chosen by name
(:class:`~.options.RunOptions`); one language model, if any, serves every
stage that asks for one, so a cassette replays a whole run.
"""

from __future__ import annotations

import json
import time
from functools import partial
from pathlib import Path
from typing import Callable

from ..knowledge import KnowledgeBase, resolve_kb_path
from ..lab.base import Lab, LabScene
from ..model import ProbeplanError, optimal_plan_length
from ..reasoner.namers import namers
from ..reasoner.perception import prepare_perception
from ..reasoner.perception.detectors import resolve_detector
from ..reasoner.probing import probers
from ..fileio import BackgroundWrites, write_atomically
from ..images import save_png
from ..planning import PlanningConfig, PlanningOutcome, solve
from ..reasoner.reasoner import PropertyReasoner, Reasoning
from ..result import RUN_FORMAT, ObjectOutcome, RunResult, SceneInfo, StageChoices, ValidationSummary
from .options import RunOptions
from .progress import Progress

__all__ = ["RUN_FORMAT", "run"]


def _lab_scene(options: RunOptions) -> tuple[LabScene, str]:
    """The scene to lay out (a paper instance, or a lab scene file), and where it came from (for the report)."""
    from ..lab.simulator import instance_scene, scene_from_file

    if options.instance is not None:
        return instance_scene(options.instance), f"paper instance {options.instance}"
    return scene_from_file(options.scene), str(options.scene)


#: The pipeline steps a failure is reported at when no language-model stage names itself.
STEP_SETUP, STEP_LAYOUT, STEP_PROPERTIES, STEP_PLANNING = "setup", "layout", "properties", "planning"


def run(options: RunOptions, progress: Progress | None = None,
        lab_factory: Callable[[], Lab] | None = None) -> RunResult:
    """Carry out one run and write its files; returns the result (also written to ``out/run.json``).

    ``lab_factory`` makes the lab (default: ``labs.create(options.lab)``). The files of an earlier run in
    ``options.out`` are replaced, and a folder of other files is refused unless ``options.force``
    (:class:`probeplan.outputs.OutputFolder`). Bad input raises :class:`ProbeplanError`. A stage that
    fails later does not: the run JSON (``status: failed``, the failed stage, the error, the
    language-model calls, tokens and cost so far), the report and the transcript are written, and the
    returned result says so.
    """
    from ..outputs import OutputFolder

    options.check()
    with OutputFolder(options.out, command="run", force=options.force, keep=options.kept_files()):
        return _run(options, progress, lab_factory)


def _run(options: RunOptions, progress: Progress | None, lab_factory: Callable[[], Lab] | None) -> RunResult:
    from ..lab import labs, prepare_lab
    from ..llm.spec import chat_model_or_none
    from ..llm.transcript import Transcript
    from ..llm.usage import UsageLedger

    started = time.perf_counter()
    if lab_factory is None:
        prepare_lab(options.lab)          # (the CLI has usually done so already: it is done once)
    progress = progress or Progress()
    options.check()
    out = Path(options.out).resolve()
    scene, scene_source = _lab_scene(options)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ProbeplanError(f"cannot create the output directory {out}: {e.strerror or e}") from None

    timings: dict[str, float] = {}
    chat = chat_model_or_none(options.llm) if options.model_stages() else None
    if chat is not None:
        _ = chat.prices                  # a bad $PROBEPLAN_PRICES file is bad input: refused before any stage
        chat.transcript = Transcript(out)
    step = STEP_SETUP
    reasoning: Reasoning | None = None
    kb_path = ""
    failure: ProbeplanError | None = None
    physics: list[str] = []
    try:
        namer = namers.create(options.naming, **({"model": chat} if options.naming == "llm" else {}))
        # a factory: the prober (and any model weights it loads) is made only when an object needs probing
        prober_options = {"model": chat, "vit_weights": options.vit_weights} if options.probing != "measured" else {}
        make_prober = partial(probers.create, options.probing, **prober_options)
        detector = resolve_detector(options.detector, weights=options.detector_weights)
        if options.probing not in probers:           # another package's prober is looked up only if asked for
            raise ProbeplanError(f"--probing {options.probing}: no such prober is installed "
                                 f"(available: {', '.join(probers.names())})")
        with KnowledgeBase(resolve_kb_path(options.kb)) as kb:
            kb_path = str(kb.path)
            lab = (lab_factory or (lambda: labs.create(options.lab)))()
            lab.frames_per_probe = options.probe_frames     # the report shows each probe as it happened
            try:
                step = STEP_LAYOUT
                prepare_perception()      # its set-up runs beside the lab's
                with progress.stage(f"laying out {scene_source} (seed {options.seed})"):
                    t = time.perf_counter()
                    lab.setup(scene, seed=options.seed)
                    timings["setup"] = time.perf_counter() - t
                step = STEP_PROPERTIES
                with progress.stage("finding, naming and learning the objects", bar=True):
                    # a model's probing decision is checked against the measured one from the same probe
                    check = partial(probers.create, "measured") if options.probing != "measured" else None
                    reasoner = PropertyReasoner(kb, namer, make_prober, out, progress.objects, detector=detector,
                                                cross_check=check, policy=options.policy())
                    reasoning = reasoner.run(lab)
                physics = [f"physics: {w}" for w in lab.physics_warnings()]
            finally:
                lab.close()
        timings.update(reasoning.timings)
        # The views are written while the planner runs, which is mostly other processes (Fast Downward,
        # the sandbox), so the two share the machine.
        writes = BackgroundWrites("views")
        saved = writes.submit(_save_views, reasoning, out)
        try:
            step = STEP_PLANNING
            task = reasoning.task(scene.instruction)
            with progress.stage(f"planning ({options.domain} domain, {options.planner} planner)"):
                config = PlanningConfig(options.planner, domain=options.domain, chat=chat,
                                        max_replans=options.max_replans, timeout=options.timeout)
                outcome = solve(task, config)
            timings.update({k: v for k, v in outcome.timings.items() if k != "total"})
            plan_files = outcome.write(out / "plan")
        finally:
            planning_step, step = step, STEP_PROPERTIES      # views that cannot be written fail the step that took them
            writes.close()
            step = planning_step
        views, seconds = saved.result()
        timings["save"] = timings.get("save", 0.0) + seconds
    except ProbeplanError as e:
        if step == STEP_SETUP:
            raise                        # bad options: nothing was done yet
        failure = e
    finally:
        usage = chat.usage_report() if chat is not None else {"backend": "offline", **UsageLedger().to_dict()}
        if chat is not None:
            chat.close()

    if failure is not None:
        result = _failed(options, scene, scene_source, kb_path, reasoning, usage, timings,
                         getattr(failure, "stage", step), str(failure))
    else:
        result = _result(options, scene, scene_source, kb_path, reasoning, outcome, usage, views, plan_files,
                         timings)
    result.warnings += physics
    if chat is None and options.llm.strip() != "offline":
        result.warnings.append(f"--llm {options.llm} was given, but every stage ran offline")
    if options.execute and failure is None:
        _execute(options, scene, reasoning, outcome, result, out, progress, lab_factory, timings)
    if chat is not None:
        result.warnings += [w for w in chat.warnings if w not in result.warnings]
        result.files["llm_transcript"] = str(chat.transcript.path)
        left = chat.unused_answers() if failure is None else {}
        if left:
            result.warnings.append(f"{chat.spec}: {sum(left.values())} answer(s) of the cassette were never used ("
                                   + ", ".join(f"{k}: {v}" for k, v in left.items())
                                   + "); the cassette and the run disagree")
        if usage.get("unpriced_models"):
            result.warnings.append("no price for the model(s) " + ", ".join(usage["unpriced_models"])
                                   + " in the price table; their tokens are not in the cost (see $PROBEPLAN_PRICES)")
    for w in result.warnings:
        progress.note(f"warning: {w}")
    with progress.stage("writing the report"):
        from ..report import write_reports

        t = time.perf_counter()
        result.files.update({"run_json": str(out / "run.json"), "report_md": str(out / "report.md"),
                             "report_html": str(out / "report.html")})
        timings["total"] = time.perf_counter() - started     # the report shows the time up to itself
        result.timings = _rounded(timings)
        write_reports(result, out)
        timings["report"] = time.perf_counter() - t
        timings["total"] = time.perf_counter() - started
        result.timings = _rounded(timings)
    try:
        write_atomically(out / "run.json", json.dumps(result.to_dict(), indent=2) + "\n")
    except OSError as e:
        raise ProbeplanError(f"cannot write {out / 'run.json'}: {e.strerror or e}") from None
    return result


def _execute(options: RunOptions, scene: LabScene, reasoning: Reasoning, outcome: PlanningOutcome, result: RunResult,
             out: Path, progress: Progress, lab_factory, timings: dict) -> None:
    """``--execute``: carry a valid plan out in the lab; the run JSON gains its ``execution`` section."""
    from ..lab import labs
    from ..model import Step
    from .execution import execute

    if not outcome.loop.success:
        result.execution = {"success": False, "skipped": "the plan is not valid, so it was not executed"}
        return
    steps = [Step.parse(s) for s in outcome.final.result.steps]
    targets = {o.name: o.detection.probe_target() for o in reasoning.objects}
    t = time.perf_counter()
    with progress.stage(f"executing the plan in the lab ({len(steps)} steps)"):
        section = execute(lab_factory or (lambda: labs.create(options.lab)), scene, options.seed, steps, targets, out,
                          frames=options.video)
    timings["execute"] = time.perf_counter() - t
    result.execution = section
    result.files.update({f"execution_{k}": v for k, v in section["files"].items()})


def _failed(options: RunOptions, scene: LabScene, scene_source: str, kb_path: str, reasoning: Reasoning | None,
            usage: dict, timings: dict, stage: str, error: str) -> RunResult:
    """The result of a run that stopped at ``stage``: what was done, what it cost, and why it stopped."""
    objects = reasoning.objects if reasoning is not None else []
    return RunResult(
        success=False,
        scene=SceneInfo(scene.name, scene_source, scene.instruction, options.seed, len(scene.objects)),
        stages=StageChoices(**options.stages()),
        kb=kb_path,
        objects=[ObjectOutcome.from_dict(o.to_dict()) for o in objects],
        probed=sum(o.source == "probed" for o in objects),
        known=sum(o.source == "kb" for o in objects),
        naming=reasoning.naming if reasoning is not None else {},
        detections=[o.to_dict() for o in reasoning.perception.objects] if reasoning is not None else [],
        constraints=[],
        planner="",
        plan=[],
        plan_length=0,
        optimal_length=0,
        validation=ValidationSummary(False, None, False, [], [], None, None, None, False, []),
        replans=0,
        rounds=[],
        timings=_rounded(timings),
        llm_calls=usage["calls"],
        llm=usage,
        warnings=list(reasoning.warnings) if reasoning is not None else [],
        files={},
        out=str(Path(options.out).resolve()),
        status="failed",
        failed_stage=stage,
        error=error,
    )


def _rounded(timings: dict[str, float]) -> dict[str, float]:
    return {k: round(v, 3) for k, v in timings.items()}


def _save_views(reasoning: Reasoning, out: Path) -> tuple[dict[str, str], float]:
    """The run's captures and annotated views as PNGs in ``out/views``: their paths, and the seconds it took."""
    t = time.perf_counter()
    d = out / "views"
    files: dict[str, str] = {}
    p = reasoning.perception
    for view in ("top", "side"):
        files[view] = str(save_png(d / f"{view}.png", p.views.images[view]))
        files[f"background_{view}"] = str(save_png(d / f"background_{view}.png", reasoning.background.images[view]))
    for view, img in p.annotated("bb+graph", labels="name").items():
        files[f"annotated_{view}"] = str(save_png(d / f"{view}_annotated.png", img))
    return files, time.perf_counter() - t


def _result(options: RunOptions, scene: LabScene, scene_source: str, kb_path: str, reasoning: Reasoning,
            outcome: PlanningOutcome, usage: dict, views: dict, plan_files: dict, timings: dict) -> RunResult:
    final = outcome.final
    task_objects = [o.scene_object() for o in reasoning.objects]
    warnings = list(reasoning.warnings) + list(outcome.compiled.warnings)
    if final.result.message:
        warnings.append(final.result.message)
    return RunResult(
        success=bool(outcome.loop.success),
        scene=SceneInfo(scene.name, scene_source, scene.instruction, options.seed, len(scene.objects)),
        stages=StageChoices(**options.stages()),
        kb=kb_path,
        objects=[ObjectOutcome.from_dict(o.to_dict()) for o in reasoning.objects],
        probed=sum(o.source == "probed" for o in reasoning.objects),
        known=sum(o.source == "kb" for o in reasoning.objects),
        kb_policy=reasoning.kb_policy,
        kb_counts=reasoning.kb_counts(),
        kb_checks=reasoning.check_cost(),
        naming=reasoning.naming,
        detections=[o.to_dict() for o in reasoning.perception.objects],
        constraints=list(outcome.compiled.domain.constraints),
        planner=outcome.planner,
        plan=final.result.steps,
        plan_length=len(final.result.plan),
        optimal_length=optimal_plan_length(task_objects),
        validation=ValidationSummary.of(final),
        replans=outcome.loop.replans,
        rounds=[r.to_dict() for r in outcome.loop.rounds],
        timings=_rounded(timings),
        llm_calls=usage["calls"],
        llm=usage,
        warnings=warnings,
        files={**views, **plan_files},
        out=str(Path(options.out).resolve()),
        unknown=[o.name for o in reasoning.objects if o.source == "unknown"],
    )
