"""The property reasoner (paper Alg. 1): known objects are looked up, unseen ones are probed and learned.

For every object on the table, in the namer's order:

1. look its base name up in the knowledge base K — a hit gives its properties
   with no action (source ``kb``);
2. otherwise act on it: the probing action follows from its dimension (bend a
   1D object, fold a 2D one, push a 3D one), the prober decides the property
   from what the robot saw and felt, and the result goes into K with its
   evidence (source ``probed``), so the next run needs no action.

Repeated objects (``red_3D_cuboid_2``) share their base entry: the first is
probed, the others are found in K.

A probe can fail and still be worth another try: the lab reports an unstable
simulation, or the prober refuses a record in which the grippers did not hold
the object well enough (both raise :class:`~probeplan.lab.base.ProbeFailed`).
The reasoner then probes the object again, each time a new attempt, up to
``retries`` more times; the failed attempts go into the evidence, and only when
every attempt failed does the run stop with the last error.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

from ..images import save_png
from ..knowledge import Entry, KnowledgeBase, Provenance
from ..lab.base import PHASES, Lab, ProbeFailed, ProbeRecord, Views
from ..model import (
    ObjectName, ProbeAction, ProbeplanError, Property, SceneObject, Task, possible_properties,
)
from .namers import Namer, NamedObject
from .perception import DetectedObject, Perception, perceive
from .probing import ProbeDecision, Prober

#: Where an object's properties came from in this run.
SOURCE_KB = "kb"
SOURCE_PROBED = "probed"

#: How many times an object is probed again after a failed attempt before the reasoner gives up.
PROBE_RETRIES = 2

#: ``progress(description, done, total)``: called as the reasoner works through the objects.
Progress = Callable[[str, int, int], None]


@dataclass
class ProbeFiles:
    """Where one probe's images and sensing series were saved, and what the robot felt."""

    action: ProbeAction
    images: dict[str, dict[str, Path]]       # phase → view → PNG
    sensing: Path
    sensing_summary: dict
    sim_time_s: float
    wall_time_s: float

    def to_dict(self) -> dict:
        return {"action": self.action.value,
                "images": {ph: {v: str(p) for v, p in views.items()} for ph, views in self.images.items()},
                "sensing": str(self.sensing), "sensing_summary": self.sensing_summary,
                "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3)}


@dataclass
class ReasonedObject:
    """One object with the properties the reasoner settled on, and why."""

    name: str
    detection: DetectedObject
    properties: frozenset[Property]
    source: str                              # SOURCE_KB or SOURCE_PROBED
    provenance: str                          # of the K entry: probed, manual or imported
    evidence: dict
    probe: ProbeFiles | None = None          # only when probed in this run
    decision: ProbeDecision | None = None

    def scene_object(self) -> SceneObject:
        return SceneObject(self.name, self.properties)

    def to_dict(self) -> dict:
        return {"name": self.name, "properties": sorted(p.value for p in self.properties), "source": self.source,
                "provenance": self.provenance, "evidence": self.evidence,
                "detection": {"index": self.detection.index, "perception_name": self.detection.name,
                              "position": [round(v, 4) for v in self.detection.position],
                              "extent": [round(v, 4) for v in self.detection.extent],
                              "height": round(self.detection.height, 4)}}


@dataclass
class Reasoning:
    """What the reasoner saw and decided for one scene."""

    objects: list[ReasonedObject]
    perception: Perception
    background: Views
    naming: dict = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)

    def task(self, instruction: str) -> Task:
        return Task([o.scene_object() for o in self.objects], instruction)


def save_probe(record: ProbeRecord, directory: Path) -> ProbeFiles:
    """The probe's images as ``<phase>_<view>.png`` and its sensing series as ``sensing.csv`` in ``directory``."""
    from ..lab.probing import summarize

    directory = directory.resolve()
    directory.mkdir(parents=True, exist_ok=True)
    images = {ph: {v: save_png(directory / f"{ph}_{v}.png", img) for v, img in record.images[ph].items()}
              for ph in PHASES if ph in record.images}
    sensing = record.sensing.save(directory / "sensing.csv")
    return ProbeFiles(record.action, images, sensing, summarize(record), record.sim_time_s, record.wall_time_s)


class PropertyReasoner:
    """Paper Alg. 1 over a lab: observe, name, then look up or probe every object.

    ``prober`` may be a zero-argument factory, called only when the first
    unseen object needs it, so a scene of known objects never loads a prober.
    ``out_dir`` (optional) receives, per probed object, its images and sensing
    series under ``probes/<name>/``; their paths go into the object's evidence
    in K. ``progress`` is told about each step. A failed probe is tried again
    up to ``retries`` times.
    """

    def __init__(self, kb: KnowledgeBase, namer: Namer, prober: Prober | Callable[[], Prober],
                 out_dir: Path | None = None, progress: Progress | None = None, detector=None,
                 retries: int = PROBE_RETRIES, cross_check: Callable[[], Prober] | None = None) -> None:
        if retries < 0:
            raise ProbeplanError(f"probe retries must be 0 or more, got {retries}")
        self.retries = int(retries)
        self.kb = kb
        self.detector = detector          # None: perception's default (classical segmentation)
        self.namer = namer
        self._prober = prober
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.progress = progress or (lambda description, done, total: None)
        # A second prober (a factory) that decides from the same record; where it disagrees with the
        # first, the run is warned (e.g. a language model's reading of the images against the measurement).
        self._cross_check = cross_check

    @property
    def prober(self) -> Prober:
        if not isinstance(self._prober, Prober):
            self._prober = self._prober()
        return self._prober

    def run(self, lab: Lab) -> Reasoning:
        """Reason about the scene currently laid out in ``lab``."""
        timings: dict[str, float] = {}
        t = time.perf_counter()
        views, background = lab.capture(), lab.capture_background()
        timings["capture"] = time.perf_counter() - t

        self.progress("detecting objects", 0, 1)
        t = time.perf_counter()
        perception = perceive(views, background, detector=self.detector)
        timings["detect"] = time.perf_counter() - t
        if not perception.objects:
            raise ProbeplanError("no object found on the table: nothing to reason about")

        self.progress(f"naming {len(perception.objects)} object(s) ({self.namer.name})", 0, 1)
        t = time.perf_counter()
        named = self.namer.name_objects(perception)
        timings["name"] = time.perf_counter() - t
        names = [n.name for n in named]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ProbeplanError(f"naming gave the same name to several objects: {', '.join(dupes)}")

        timings.update(probe=0.0, decide=0.0, kb=0.0, save=0.0)
        details = self.namer.details()
        reasoning = Reasoning([], perception, background, details, timings, warnings=list(details.get("warnings", [])))
        for i, obj in enumerate(named):
            reasoning.objects.append(self._settle(lab, obj, i, len(named), reasoning))
        self.progress("properties known", len(named), len(named))
        return reasoning

    # ------------------------------------------------------------------ one object

    def _settle(self, lab: Lab, obj: NamedObject, i: int, n: int, reasoning: Reasoning) -> ReasonedObject:
        timings = reasoning.timings
        dim = ObjectName.parse(obj.name).dimension
        allowed = possible_properties(dim)
        t = time.perf_counter()
        entry = self.kb.get(obj.name)
        timings["kb"] += time.perf_counter() - t
        if entry is not None:
            self.progress(f"{obj.name}: known ({', '.join(sorted(p.word for p in entry.properties))})", i + 1, n)
            odd = set(entry.properties) - set(allowed)
            if odd:
                reasoning.warnings.append(
                    f"{obj.name}: the knowledge base says {', '.join(sorted(p.value for p in odd))}, which a "
                    f"{dim.value} object cannot have; used as stored")
            return ReasonedObject(obj.name, obj.detection, entry.properties, SOURCE_KB, entry.provenance.value,
                                  entry.evidence)

        action = ProbeAction.for_dimension(dim)
        # The name decides the action and what the target is called; the place comes from perception.
        target = replace(obj.detection.probe_target(), label=obj.name, dimension=dim)
        record, decision, failed = self._probe_until_decided(lab, target, action, obj.name, i, n, timings)
        if decision.property not in allowed:
            raise ProbeplanError(
                f"prober {self.prober.name!r} decided {decision.property.value} for {obj.name}, which a "
                f"{dim.value} object cannot have (expected one of {', '.join(p.value for p in allowed)})")

        self._compare(record, obj.name, decision, reasoning)
        t = time.perf_counter()
        files = save_probe(record, self.out_dir / "probes" / obj.name) if self.out_dir is not None else None
        timings["save"] += time.perf_counter() - t
        evidence = {"method": decision.method or self.prober.name, "action": action.value,
                    "prober": decision.evidence, "attempts": len(failed) + 1}
        if failed:
            evidence["failed_attempts"] = failed
        if files is not None:
            evidence.update(images=files.to_dict()["images"], sensing=str(files.sensing),
                            sensing_summary=files.sensing_summary)

        t = time.perf_counter()
        stored = self.kb.put(Entry(obj.name, {decision.property}, Provenance.PROBED, evidence))
        timings["kb"] += time.perf_counter() - t
        self.progress(f"{obj.name}: {decision.property.word}", i + 1, n)
        return ReasonedObject(obj.name, obj.detection, stored.properties, SOURCE_PROBED, stored.provenance.value,
                              stored.evidence, files, decision)

    def _compare(self, record: ProbeRecord, name: str, decision: ProbeDecision, reasoning: Reasoning) -> None:
        """Warn when the cross-checking prober decides otherwise from the same record."""
        if self._cross_check is None:
            return
        if not isinstance(self._cross_check, Prober):
            self._cross_check = self._cross_check()
        try:
            other = self._cross_check.decide(record, name)
        except ProbeplanError as e:          # a ProbeFailed too
            reasoning.warnings.append(f"{name}: the {self._cross_check.name} prober could not check the "
                                      f"{self.prober.name} decision ({e})")
            return
        if other.property is not decision.property:
            reasoning.warnings.append(
                f"{name}: {self.prober.name} decided {decision.property.value}, but the {self._cross_check.name} "
                f"prober reads {other.property.value} from the same probe; the run uses {decision.property.value}")

    def _probe_until_decided(self, lab: Lab, target, action: ProbeAction, name: str, i: int, n: int,
                             timings: dict[str, float]) -> tuple[ProbeRecord, ProbeDecision, list[dict]]:
        """Probe and decide, again after a failed attempt (at most ``retries`` more times).

        Returns the record and decision of the attempt that worked and, for each
        one that failed before it, ``{attempt, stage: lab|prober, error}``.
        """
        failed: list[dict] = []
        attempts = self.retries + 1
        for attempt in range(1, attempts + 1):
            again = f", attempt {attempt} of {attempts}" if attempt > 1 else ""
            self.progress(f"probing {name} ({action.value}{again})", i, n)
            stage = "lab"
            try:
                t = time.perf_counter()
                try:
                    record = lab.probe(target, action)
                finally:
                    timings["probe"] += time.perf_counter() - t
                stage = "prober"
                self.progress(f"deciding {name} ({self.prober.name})", i, n)
                t = time.perf_counter()
                try:
                    decision = self.prober.decide(record, name)
                finally:
                    timings["decide"] += time.perf_counter() - t
            except ProbeFailed as e:
                failed.append({"attempt": attempt, "stage": stage, "error": str(e)})
                continue
            return record, decision, failed
        raise ProbeplanError(f"probing {name} failed {attempts} time(s); last: {failed[-1]['error']}")
