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
from ..reasoner.perception.detectors import resolve_detector
from ..reasoner.probing import probers
from ..images import save_png
from ..reasoner.reasoner import PropertyReasoner, Reasoning
from .options import RunOptions
from .planning import PlanningOutcome, plan_with_replanning, save_plan
from .progress import Progress

#: The run JSON's format name.
RUN_FORMAT = "probeplan-run/1"


def load_scene(options: RunOptions) -> tuple[LabScene, str]:
    """The scene to lay out, and where it came from (for the report)."""
    from ..lab.simulator import instance_scene, scene_from_file

    if options.instance is not None:
        return instance_scene(options.instance), f"paper instance {options.instance}"
    return scene_from_file(options.scene), str(options.scene)


def run(options: RunOptions, progress: Progress | None = None,
        lab_factory: Callable[[], Lab] | None = None) -> dict:
    """Carry out one run and write its files; returns the run JSON (also written to ``out/run.json``).

    ``lab_factory`` makes the lab (default: ``labs.create(options.lab)``).
    """
    from ..lab import labs
    from ..llm.spec import chat_model_or_none
    from ..llm.usage import UsageLedger

    started = time.perf_counter()
    progress = progress or Progress()
    options.check()
    out = Path(options.out).resolve()
    scene, scene_source = load_scene(options)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ProbeplanError(f"cannot create the output directory {out}: {e.strerror or e}") from None

    timings: dict[str, float] = {}
    chat = chat_model_or_none(options.llm) if options.model_stages() else None
    try:
        namer = namers.create(options.naming, **({"model": chat} if options.naming == "llm" else {}))
        # a factory: the prober (and any model weights it loads) is made only when an object needs probing
        prober_options = {"model": chat, "vit_weights": options.vit_weights} if options.probing != "measured" else {}
        make_prober = partial(probers.create, options.probing, **prober_options)
        detector = resolve_detector(options.detector, weights=options.detector_weights)
        if options.probing not in probers.names():
            raise ProbeplanError(f"--probing {options.probing}: no such prober is installed "
                                 f"(available: {', '.join(probers.names())})")
        with KnowledgeBase(resolve_kb_path(options.kb)) as kb:
            lab = (lab_factory or (lambda: labs.create(options.lab)))()
            try:
                with progress.stage(f"laying out {scene_source} (seed {options.seed})"):
                    t = time.perf_counter()
                    lab.setup(scene, seed=options.seed)
                    timings["setup"] = time.perf_counter() - t
                with progress.stage("finding, naming and learning the objects", bar=True):
                    reasoner = PropertyReasoner(kb, namer, make_prober, out, progress.objects, detector=detector)
                    reasoning = reasoner.run(lab)
            finally:
                lab.close()
            kb_path = str(kb.path)
        timings.update(reasoning.timings)
        t = time.perf_counter()
        views = _save_views(reasoning, out)
        timings["save"] = timings.get("save", 0.0) + time.perf_counter() - t

        task = reasoning.task(scene.instruction)
        with progress.stage(f"planning ({options.domain} domain, {options.planner} planner)"):
            outcome = plan_with_replanning(task, planner=options.planner, domain=options.domain, chat=chat,
                                           max_replans=options.max_replans, timeout=options.timeout)
        timings.update(outcome.timings)
        plan_files = save_plan(outcome, out / "plan")
        usage = chat.usage_report() if chat is not None else {"backend": "offline", **UsageLedger().to_dict()}
    finally:
        if chat is not None:
            chat.close()

    data = _result(options, scene, scene_source, kb_path, reasoning, outcome, usage, views, plan_files, timings)
    if chat is None and options.llm.strip() != "offline":
        data["warnings"].append(f"--llm {options.llm} was given, but every stage ran offline")
    for w in data["warnings"]:
        progress.note(f"warning: {w}")
    with progress.stage("writing the report"):
        from ..report import write_reports

        t = time.perf_counter()
        data["files"].update({"run_json": str(out / "run.json"), "report_md": str(out / "report.md"),
                              "report_html": str(out / "report.html")})
        timings["total"] = time.perf_counter() - started     # the report shows the time up to itself
        data["timings"] = _rounded(timings)
        write_reports(data, out)
        timings["report"] = time.perf_counter() - t
        timings["total"] = time.perf_counter() - started
        data["timings"] = _rounded(timings)
    (out / "run.json").write_text(json.dumps(data, indent=2) + "\n")
    return data


def _rounded(timings: dict[str, float]) -> dict[str, float]:
    return {k: round(v, 3) for k, v in timings.items()}


def _save_views(reasoning: Reasoning, out: Path) -> dict[str, str]:
    d = out / "views"
    files: dict[str, str] = {}
    p = reasoning.perception
    for view in ("top", "side"):
        files[view] = str(save_png(d / f"{view}.png", p.views.images[view]))
        files[f"background_{view}"] = str(save_png(d / f"background_{view}.png", reasoning.background.images[view]))
    for view, img in p.annotated("bb+graph", labels="name").items():
        files[f"annotated_{view}"] = str(save_png(d / f"{view}_annotated.png", img))
    return files


def _result(options: RunOptions, scene: LabScene, scene_source: str, kb_path: str, reasoning: Reasoning,
            outcome: PlanningOutcome, usage: dict, views: dict, plan_files: dict, timings: dict) -> dict:
    final = outcome.final
    verdict = final.verdict
    task_objects = [o.scene_object() for o in reasoning.objects]
    objects = [o.to_dict() for o in reasoning.objects]
    warnings = list(reasoning.warnings) + list(outcome.compiled.warnings)
    if final.result.message:
        warnings.append(final.result.message)
    return {
        "format": RUN_FORMAT,
        "success": bool(outcome.loop.success),
        "scene": {"name": scene.name, "source": scene_source, "instruction": scene.instruction, "seed": options.seed,
                  "objects_laid_out": len(scene.objects)},
        "stages": options.stages(),
        "kb": kb_path,
        "objects": objects,
        "probed": sum(o.source == "probed" for o in reasoning.objects),
        "known": sum(o.source == "kb" for o in reasoning.objects),
        "naming": reasoning.naming,
        "detections": [o.to_dict() for o in reasoning.perception.objects],
        "constraints": list(outcome.compiled.domain.constraints),
        "planner": outcome.planner,
        "plan": final.result.steps,
        "plan_length": len(final.result.plan),
        "optimal_length": optimal_plan_length(task_objects),
        "validation": {
            "success": verdict.success, "case": final.case, "goal_reached": verdict.goal_reached,
            "semantic_errors": verdict.semantic_errors, "unreached": verdict.unreached,
            "syntax_error": verdict.syntax_error, "runtime_error": verdict.runtime_error,
            "blocked": verdict.blocked, "timed_out": verdict.timed_out, "output": verdict.output,
        },
        "replans": outcome.loop.replans,
        "rounds": [r.to_dict() for r in outcome.loop.rounds],
        "timings": _rounded(timings),
        "llm_calls": usage["calls"],
        "llm": usage,
        "warnings": warnings,
        "files": {**views, **plan_files},
        "out": str(Path(options.out).resolve()),
    }
