"""The benchmarks' one door to the other stages of the pipeline.

Each benchmark needs some stage's public API (the planning loop, the lab,
perception, the language-model stages, the prober). They are reached only from
here, so a missing stage shows up as one clear "not available" reason for the
benchmark that needs it, and the scoring code does not depend on how the stages
are built. Expensive objects (the simulator and its renderer) are made once per
worker process.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..dataset import lookalikes, paper_objects
from ..model import NoUsableAnswer, Task
from .cassettes import trial_llm
from .trial import Trial


def _missing(*modules: str) -> str | None:
    for mod in modules:
        try:
            importlib.import_module(mod)
        except ImportError as e:
            return f"needs {mod}, which cannot be imported here ({e})"
    return None


def is_no_answer(error: BaseException) -> bool:
    """True when a language-model stage gave up on the model's answers (after its corrections).

    That is the method failing, to be scored as a wrong answer, not the benchmark failing; the
    stages raise it as :class:`~probeplan.model.NoUsableAnswer`.
    """
    return isinstance(error, NoUsableAnswer)


#: The chat models this process opened for the trial it is running (their usage goes into the trial's record).
OPENED_MODELS: list = []


def chat_model(trial: Trial):
    """The chat model of an LLM trial (its own cassette under record:/replay:)."""
    from ..llm.spec import create_chat_model

    model = create_chat_model(trial_llm(trial.llm, trial))
    OPENED_MODELS.append(model)
    return model


def trial_llm_usage() -> dict | None:
    """Calls, tokens and cost of the chat models opened since the last call (None when there were none)."""
    if not OPENED_MODELS:
        return None
    usage = {"calls": 0, "tokens_in": 0, "tokens_out": 0, "cost_usd": 0.0, "unpriced_calls": 0}
    for m in OPENED_MODELS:
        u = m.usage.to_dict()
        for k in usage:
            usage[k] += u[k]
    OPENED_MODELS.clear()
    usage["cost_usd"] = round(usage["cost_usd"], 6)
    return usage


@lru_cache
def _paper_index_by_spec() -> dict[str, str]:
    return {o.spec: o.index for o in paper_objects() + lookalikes()}


def paper_index(spec: str) -> str:
    """The paper's index (1–14, A–C) of a library spec, or the spec name for any other object."""
    return _paper_index_by_spec().get(spec, spec)


# ------------------------------------------------------------------------------------------------ planning

def planning_missing() -> str | None:
    return _missing("probeplan.planning.loop")


def plan_with_replanning(task: Task, trial: Trial, *, max_replans: int) -> list[dict]:
    """Plan ``task`` through the planning service with the trial's planner; one dict per round.

    ``offline`` is the default planner on the compiled domain; ``llm`` is the paper's method, the
    language model writing the domain and the plan, with the trial's chat model.
    Each round: ``round``, ``case`` (None for success, "I", "II", or why the script did not run:
    "syntax", "runtime", "blocked"), ``plan_length``, ``plan``, ``semantic_errors``, ``planner_time_s``.
    """
    from ..planning import DEFAULT_PLANNER, PlanningConfig, solve

    model = chat_model(trial) if trial.method != "offline" else None
    try:
        config = (PlanningConfig(DEFAULT_PLANNER, max_replans=max_replans, pddl_text=False) if model is None else
                  PlanningConfig("llm", domain="llm", chat=model, max_replans=max_replans, pddl_text=False))
        outcome = solve(task, config)
    finally:
        if model is not None:
            model.close()
    rounds = []
    for d in (rd.to_dict() for rd in outcome.loop.rounds):
        rounds.append({"round": d["round"], "case": d["case"], "plan_length": len(d["plan"]), "plan": d["plan"],
                       "constraints_ok": d["constraints_ok"], "goal_reached": d["goal_reached"],
                       "semantic_errors": d["semantic_errors"], "planner_time_s": d["planner_time_s"]})
    return rounds


# ------------------------------------------------------------------------------------------------ scenes

def perception_missing() -> str | None:
    return _missing("probeplan.lab", "probeplan.reasoner.perception")


@lru_cache(maxsize=1)
def spec_file(ref: str) -> str:
    """The spec file a trial's object comes from: the path given, or the bundled library's file of a name."""
    from ..lab.spec import is_spec_path, library_dir, library_names

    if ref in library_names():
        return str(library_dir() / f"{ref}.yaml")
    return str(Path(ref).resolve()) if is_spec_path(ref) else ref


def _lab():
    from ..lab import labs

    return labs.create("mujoco")


@dataclass
class SceneCapture:
    """One laid-out scene: what the cameras saw, what perception found, and the truth to score against."""

    views: Any                     # lab.base.Views
    background: Any
    perception: Any                # reasoner.perception.Perception
    truth_specs: list[str]         # per true object, in scene order
    truth_names: list[str]
    truth_positions: list[tuple[float, float]]
    found: list[Any] | None = None  # offline perception's objects (name and position) when images are not kept


def capture_instance(number: int, seed: int) -> SceneCapture:
    """Lay out paper instance ``number`` with ``seed``, capture it and run offline perception on it."""
    from ..dataset import instance_objects
    from ..lab.base import LabScene
    from ..reasoner.perception import perceive

    objs = instance_objects(number)
    with _lab() as lab:        # closed after the trial: its renderer holds a GL context
        lab.setup(LabScene([o.spec for o in objs], name=f"instance_{number}"), seed=seed)
        views, background = lab.capture(), lab.capture_background()
        layout = lab.layout()
    by_spec = {o.spec: o.name for o in objs}
    return SceneCapture(views, background, perceive(views, background),
                        [l.spec for l in layout], [by_spec[l.spec] for l in layout],
                        [tuple(l.position) for l in layout])


def offline_scene(number: int, seed: int, cache_dir: str = "") -> SceneCapture:
    """What offline perception found in a scene, without images: the same scene seed gives the same answer,
    so the naming and detection benchmarks share one computation through ``cache_dir``."""
    import json
    import os

    path = Path(cache_dir) / "scenes" / f"instance{number}_seed{seed}.json" if cache_dir else None
    if path is not None and path.exists():
        try:
            d = json.loads(path.read_text())
            found = [_Named(o["name"], tuple(o["position"])) for o in d["found"]]
            return SceneCapture(None, None, None, d["truth_specs"], d["truth_names"],
                                [tuple(p) for p in d["truth_positions"]], found)
        except (OSError, ValueError, KeyError):
            pass                                   # a damaged cache entry is recomputed
    cap = capture_instance(number, seed)
    cap.found = [_Named(o.name, tuple(float(v) for v in o.position)) for o in cap.perception.objects]
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"truth_specs": cap.truth_specs, "truth_names": cap.truth_names,
                                   "truth_positions": cap.truth_positions,
                                   "found": [{"name": o.name, "position": o.position} for o in cap.found]}))
        tmp.replace(path)
    return cap


@dataclass(frozen=True)
class _Named:
    """A found object reduced to what scoring needs: its name and where it lies on the table."""

    name: str
    position: tuple[float, float]


def score_found(capture: SceneCapture, found: list[Any] | None = None):
    """Score found objects (by default perception's) against the scene's true objects, by table position."""
    from ..reasoner.perception import score_scene

    if found is None:
        found = capture.found if capture.found is not None else capture.perception.objects
    return score_scene(found, capture.truth_names, truth_positions=capture.truth_positions, keys=capture.truth_specs)


def llm_named_objects(trial: Trial, capture: SceneCapture) -> tuple[list[_Named], dict]:
    """The language-model namer of the pipeline on a scene: each name tied to the detection the
    namer gave it to (so it is scored where the robot would act), and the namer's details."""
    from ..reasoner.namers import namers

    model = chat_model(trial)
    try:
        namer = namers.create("llm", model=model, variant="bb+graph", prefer="model")
        named = namer.name_objects(capture.perception)
        return [_Named(n.name, tuple(n.detection.position)) for n in named], namer.details()
    finally:
        model.close()


#: Our variant names → what name_objects is told is drawn on the annotated views.
OVERLAYS = {"none": frozenset(), "bb": frozenset({"boxes"}), "graph": frozenset({"graph"}),
            "bb+graph": frozenset({"boxes", "graph"})}


def llm_names(trial: Trial, capture: SceneCapture, variant: str, *, expected_count: int | None) -> list[str]:
    """The language model's object names for a scene shown with ``variant`` annotations."""
    from ..llm.stages import name_objects

    model = chat_model(trial)
    try:
        return name_objects(model, capture.perception.annotated(variant), capture.views.images,
                            overlays=OVERLAYS[variant], expected_count=expected_count)
    finally:
        model.close()


# ------------------------------------------------------------------------------------------------ probing

def _probers():
    from ..reasoner.probing import probers

    return probers


def probing_missing(methods: list[str]) -> str | None:
    missing = _missing("probeplan.lab", "probeplan.reasoner.perception", "probeplan.lab.probing",
                       "probeplan.reasoner.probing")
    if missing:
        return missing
    if "measured" in methods and "measured" not in _probers().names():
        return "needs the offline prober 'measured', which is not registered with probeplan.reasoner.probing"
    return None


@dataclass
class ProbeOutcome:
    name: str                      # the object's name (the paper's, or perception's for a user object)
    action: str
    target: Any                    # lab.base.ProbeTarget, from perception
    record: Any                    # lab.base.ProbeRecord
    wall_s: float


def probe_object(spec: str, seed: int, *, name: str | None = None, lab=None) -> ProbeOutcome:
    """Lay one object on the table, find it with perception and probe it with its dimension's action.

    ``lab``: an open lab to use (and leave open, for a second probe); by default one made and closed here.
    """
    import time
    from contextlib import nullcontext

    from ..reasoner.probing.calibration import probe_alone

    t0 = time.perf_counter()
    with (nullcontext(lab) if lab is not None else _lab()) as lab:
        name, target, record = probe_alone(lab, spec, seed, name=name)
    return ProbeOutcome(name, record.action.value, target, record, time.perf_counter() - t0)


def open_lab():
    """A lab for one trial (a context manager that closes it)."""
    return _lab()


def decide_property(trial: Trial, probe: ProbeOutcome, lab=None) -> tuple[Any, dict]:
    """The property the trial's method decides from the probe, and the evidence it gives for it.

    Every method is a prober registered by name: ``measured`` offline, the language-model
    variants with the trial's chat model. With the trial's open ``lab``, ``measured`` follows the
    re-probe rule (:mod:`probeplan.reasoner.probing.reprobe`): a close decision probes again, firmer.
    """
    probers = _probers()
    if trial.method == "measured":
        from ..reasoner.probing.reprobe import decide_with_reprobe, probing_again

        again = probing_again(lab, probe.target, probe.record.action) if lab is not None else None
        kept = decide_with_reprobe(probers.create("measured"), probe.record, probe.name, again)
        probe.wall_s += sum(r.wall_time_s for r in kept.records[1:])
        return kept.decision.property, kept.decision.evidence
    model = chat_model(trial)
    try:
        d = probers.create(trial.method, model=model).decide(probe.record, probe.name)
        return d.property, d.evidence
    finally:
        model.close()
