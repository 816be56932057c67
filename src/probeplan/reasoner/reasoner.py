"""The property reasoner (paper Alg. 1): known objects are looked up, unseen ones are probed and learned.

For every object on the table, in the namer's order:

1. look its base name up in the knowledge base K, with the size and colour
   perception measured (its visual signature): a hit is the variant of that
   name that best matches, with how similar it looks;
2. what a hit is worth depends on the policy (:class:`~probeplan.knowledge.KbPolicy`):
   ``trust`` uses it as stored (paper Alg. 1; status ``trusted``), warning
   when the name has several variants, the signature does not fit, or the
   name is shared in the scene; ``confirm`` first has the robot check it
   (status ``confirmed`` when the check agrees, ``contradicted`` when it finds
   a look-alike, which is then decided afresh and stored as a variant);
   ``probe`` ignores K for deciding;
3. an object with no hit (or under ``probe``) is acted on: the probing action
   follows from its dimension (bend a 1D object, fold a 2D one, push a 3D
   one), the prober decides the property from what the robot saw and felt,
   and the result goes into K with its evidence and signature (status
   ``probed``).

Repeated objects (``red_3D_cuboid_2``) are looked up like any other: under
``trust`` they share the decision their twin stored, under ``confirm`` each is
checked.

The check of a hit is the action of the object's dimension — the only action
of the robot that separates the properties a look-alike of that dimension can
have — and its decision is compared with the stored variant; its cost (probes
and seconds) is recorded. When the check disagrees its probe already holds
everything a fresh decision needs, so a look-alike costs no second probe.

A probe can fail and still be worth another try: the lab reports an unstable
simulation, or the prober refuses a record in which the grippers did not hold
the object well enough (both raise :class:`~probeplan.lab.base.ProbeFailed`).
The reasoner then probes the object again, each time a new attempt, up to
``retries`` more times; the failed attempts go into the evidence.

An object that still could not be probed after every attempt, or that the lab
refuses to probe at all (:class:`~probeplan.lab.base.ProbeRefused`: outside what
it supports; not retried), is ``unknown``
(source ``unknown``): the run goes on with the conservative assumption
:data:`UNKNOWN_ASSUMPTION` (plastic: it is never bent, folded or pushed, and it
goes into the bin only once a compressible object is there), a warning says so,
and nothing about it enters K, so a later run probes it again.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

from ..fileio import BackgroundWrites
from ..images import save_png
from ..knowledge import Entry, KbPolicy, KnowledgeBase, Match, Provenance
from ..knowledge.signature import fingerprint, fingerprint_similarity, visual_signature
from ..lab.base import PHASES, Lab, ProbeFailed, ProbeRecord, ProbeRefused, Views
from ..model import (
    KbStatus, ObjectName, ProbeAction, ProbeplanError, Property, SceneObject, Source, Task, possible_properties,
)
from .namers import Namer, NamedObject
from .perception import DetectedObject, Perception, perceive
from .probing import ProbeDecision, Prober
from .probing.reprobe import decide_with_reprobe, probe_tag, probing_again

#: Where an object's properties came from in this run.
SOURCE_KB = Source.KB
SOURCE_PROBED = Source.PROBED
SOURCE_UNKNOWN = Source.UNKNOWN

#: What the planner assumes about an object that could not be probed: the property whose rules are the
#: strictest (rule 5: never bent, folded or pushed; rule 1: placed only after a compressible object), so a
#: plan made with it does not act on the object in a way that could harm it, whatever it really is.
UNKNOWN_ASSUMPTION = Property.PLASTIC

#: What the knowledge base did for an object: used as stored, checked and agreed, checked and
#: found a look-alike (decided afresh), or nothing (probed because unknown or under ``probe``).
STATUS_TRUSTED = KbStatus.TRUSTED
STATUS_CONFIRMED = KbStatus.CONFIRMED
STATUS_CONTRADICTED = KbStatus.CONTRADICTED
STATUS_PROBED = KbStatus.PROBED
STATUSES = (STATUS_TRUSTED, STATUS_CONFIRMED, STATUS_CONTRADICTED, STATUS_PROBED)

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
    media: dict[str, Path] = field(default_factory=dict)   # animations, sensing plot, push difference view

    def to_dict(self) -> dict:
        return {"action": self.action.value,
                "images": {ph: {v: str(p) for v, p in views.items()} for ph, views in self.images.items()},
                "sensing": str(self.sensing), "sensing_summary": self.sensing_summary,
                "media": {k: str(p) for k, p in self.media.items()},
                "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3)}


@dataclass
class ReasonedObject:
    """One object with the properties the reasoner settled on, and why."""

    name: str
    detection: DetectedObject
    properties: frozenset[Property]
    source: Source
    provenance: str                          # of the K entry: probed, manual or imported ("" when unknown)
    evidence: dict
    probe: ProbeFiles | None = None          # only when probed in this run
    decision: ProbeDecision | None = None
    kb_status: KbStatus = KbStatus.PROBED
    kb: dict = field(default_factory=dict)   # variant used, similarity, variants of the name, the check, warnings

    def scene_object(self) -> SceneObject:
        return SceneObject(self.name, self.properties)

    def to_dict(self) -> dict:
        return {"name": self.name, "properties": sorted(p.value for p in self.properties),
                "source": self.source.value, "kb_status": self.kb_status.value, "kb": self.kb,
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
    kb_policy: str = KbPolicy.CONFIRM.value

    def task(self, instruction: str) -> Task:
        return Task([o.scene_object() for o in self.objects], instruction)

    def kb_counts(self) -> dict[str, int]:
        """How many objects were trusted, confirmed, contradicted (look-alike found) and probed."""
        return {s.value: sum(o.kb_status is s for o in self.objects) for s in STATUSES}

    def check_cost(self) -> dict:
        """What the checks of K hits cost: how many, how many probes, the seconds of probing and deciding here,
        and the seconds the robot spent acting (simulated time: what the checks would take on a real robot)."""
        checks = [o.kb["check"] for o in self.objects if o.kb.get("check")]
        return {"checks": len(checks), "probes": sum(c["probes"] for c in checks),
                "seconds": round(sum(c["seconds"] for c in checks), 3),
                "robot_s": round(sum(c.get("robot_s", 0.0) for c in checks), 3)}


def object_signature(detection: DetectedObject) -> dict:
    """The visual part of an object's signature: its footprint and height in metres, and its colour."""
    fp = detection.measurements.footprint
    return visual_signature(fp.length, fp.width, detection.height, detection.color, detection.rgb)


def probe_files(record: ProbeRecord, directory: Path) -> ProbeFiles:
    """Where :func:`save_probe` writes the probe's files, and what the robot felt; nothing is written."""
    from ..lab.probing import summarize
    from ..media import probe_media

    directory = directory.resolve()
    images = {ph: {v: directory / f"{ph}_{v}.png" for v in record.images[ph]} for ph in PHASES if ph in record.images}
    return ProbeFiles(record.action, images, directory / "sensing.csv", summarize(record), record.sim_time_s,
                      record.wall_time_s, probe_media(record, directory))


def save_probe(record: ProbeRecord, directory: Path, title: str = "") -> ProbeFiles:
    """The probe's images as ``<phase>_<view>.png``, its sensing series as ``sensing.csv`` and its media
    (:func:`probeplan.media.save_probe_media`: animations, sensing plot, push difference view) in ``directory``."""
    from ..media import save_probe_media

    files = probe_files(record, directory)
    directory = files.sensing.parent
    directory.mkdir(parents=True, exist_ok=True)
    for ph, views in files.images.items():
        for v, path in views.items():
            save_png(path, record.images[ph][v])
    record.sensing.save(files.sensing)
    save_probe_media(record, directory, title or directory.name)
    return files


class EvidenceWriter(BackgroundWrites):
    """Writes probes' files (:func:`save_probe`) on a thread of its own, while the robot goes on.

    A probe's PNGs and plots take about a tenth of a second, and the next probe is mostly physics and
    rendering, which release Python's lock too. :meth:`save` answers at once with where the files will be.
    """

    def __init__(self) -> None:
        super().__init__("evidence")

    def save(self, record: ProbeRecord, directory: Path) -> ProbeFiles:
        self.submit(save_probe, record, directory)
        return probe_files(record, directory)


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
                 retries: int = PROBE_RETRIES, cross_check: Callable[[], Prober] | None = None,
                 policy: KbPolicy | str = KbPolicy.CONFIRM) -> None:
        if retries < 0:
            raise ProbeplanError(f"probe retries must be 0 or more, got {retries}")
        self.retries = int(retries)
        self.policy = policy if isinstance(policy, KbPolicy) else KbPolicy.parse(policy)
        self.kb = kb
        self.detector = detector          # None: perception's default (classical segmentation)
        self.namer = namer
        self._prober = prober
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.progress = progress or (lambda description, done, total: None)
        # A second prober (a factory) that decides from the same record; where it disagrees with the
        # first, the run is warned (e.g. a language model's reading of the images against the measurement).
        self._cross_check = cross_check
        self._other_records: list[ProbeRecord] = []     # the re-probe rule's probes not kept, of the last object
        self._writer: EvidenceWriter | None = None       # writes the probes' files during run()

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
        reasoning = Reasoning([], perception, background, details, timings, warnings=list(details.get("warnings", [])),
                              kb_policy=self.policy.value)
        self._shared = {b for b in (ObjectName.parse(x).base for x in names)
                        if sum(ObjectName.parse(y).base == b for y in names) > 1}
        self._writer = EvidenceWriter() if self.out_dir is not None else None
        try:
            for i, obj in enumerate(named):
                reasoning.objects.append(self._settle(lab, obj, i, len(named), reasoning))
        finally:
            if self._writer is not None:
                t = time.perf_counter()
                self._writer.close()             # every probe's files are on disk before the run goes on
                timings["save"] += time.perf_counter() - t
        self.progress("properties known", len(named), len(named))
        return reasoning

    def _save(self, record: ProbeRecord, *where: str) -> ProbeFiles | None:
        """Have the probe's files written under ``out_dir/<where…>`` (when there is an ``out_dir``)."""
        if self._writer is None or self.out_dir is None:
            return None
        return self._writer.save(record, self.out_dir.joinpath(*where))

    # ------------------------------------------------------------------ one object

    def _settle(self, lab: Lab, obj: NamedObject, i: int, n: int, reasoning: Reasoning) -> ReasonedObject:
        timings = reasoning.timings
        dim = ObjectName.parse(obj.name).dimension
        allowed = possible_properties(dim)
        signature = object_signature(obj.detection)
        match = None
        if self.policy is not KbPolicy.PROBE:
            t = time.perf_counter()
            match = self.kb.lookup(obj.name, signature)
            timings["kb"] += time.perf_counter() - t
        if match is None:
            return self._probe_and_learn(lab, obj, i, n, reasoning, signature)
        entry = match.entry
        odd = set(entry.properties) - set(allowed)
        if odd:
            reasoning.warnings.append(
                f"{obj.name}: the knowledge base says {', '.join(sorted(p.value for p in odd))}, which a "
                f"{dim.value} object cannot have; used as stored")
        if self.policy is KbPolicy.TRUST:
            return self._trust(obj, match, i, n, reasoning)
        return self._confirm(lab, obj, match, i, n, reasoning, signature)

    def _kb_facts(self, match: Match) -> dict:
        return {"variant": match.entry.variant, "similarity": match.similarity,
                "variants": [{"variant": e.variant, "properties": sorted(p.value for p in e.properties),
                              "similarity": sim} for e, sim in sorted(match.ranked, key=lambda es: es[0].variant or 0)]}

    def _trust(self, obj: NamedObject, match: Match, i: int, n: int, reasoning: Reasoning) -> ReasonedObject:
        """Paper Alg. 1: the hit is used as stored; what makes it doubtful is said, not checked."""
        entry, base = match.entry, ObjectName.parse(obj.name).base
        words = ", ".join(sorted(p.word for p in entry.properties))
        self.progress(f"{obj.name}: known ({words}), trusted", i + 1, n)
        doubts = []
        if len(match.ranked) > 1:
            kinds = "; ".join(f"#{e.variant} {', '.join(sorted(p.value for p in e.properties))}"
                              for e in match.variants)
            doubts.append(f"the knowledge base holds {len(match.ranked)} variants of {base} ({kinds}), which "
                          f"look alike; trusted {entry.label} without a check")
        if match.mismatch:
            doubts.append(f"its measured size and colour do not match {entry.label} (similarity "
                          f"{match.similarity:.2f}); trusted without a check")
        if base in self._shared:
            doubts.append(f"several objects in this scene are named {base} and share one decision "
                          f"without a check")
        warnings = [f"{obj.name}: possible look-alike: {d}" for d in doubts]
        reasoning.warnings.extend(warnings)
        facts = {**self._kb_facts(match), "warnings": warnings, "lookalike_warning": bool(warnings)}
        return ReasonedObject(obj.name, obj.detection, entry.properties, SOURCE_KB, entry.provenance.value,
                              entry.evidence, kb_status=STATUS_TRUSTED, kb=facts)

    def _confirm(self, lab: Lab, obj: NamedObject, match: Match, i: int, n: int, reasoning: Reasoning,
                 signature: dict) -> ReasonedObject:
        """Check a hit with the robot before using it; a disagreeing check is a look-alike, decided afresh."""
        timings = reasoning.timings
        entry, dim = match.entry, ObjectName.parse(obj.name).dimension
        action = ProbeAction.for_dimension(dim)
        target = replace(obj.detection.probe_target(), label=obj.name, dimension=dim)
        self.progress(f"checking {obj.name} against {entry.label}", i, n)
        probe_before, decide_before = timings["probe"], timings["decide"]
        # A check is judged from its before / during / after captures and the arm's sensing, as a probe is;
        # the film of the motion is left out (about half of a probe's cost here), so checking a known
        # object costs a fraction of learning it. The check's images and sensing plot are kept.
        frames = getattr(lab, "frames_per_probe", 0)
        if frames:
            lab.frames_per_probe = 0
        try:
            record, decision, failed = self._probe_until_decided(lab, target, action, obj.name, i, n, timings)
        finally:
            if frames:
                lab.frames_per_probe = frames
        if record is None or decision is None:
            return self._unknown(obj, action, failed, i, n, reasoning)
        check_s = timings["probe"] - probe_before + timings["decide"] - decide_before
        self._refuse_impossible(decision, obj.name, dim)
        t = time.perf_counter()
        files = self._save(record, "checks", obj.name)
        timings["save"] += time.perf_counter() - t
        measured = fingerprint(decision.property.value, decision.method or self.prober.name, action.value,
                               decision.evidence)
        stored_print = entry.signature.get("fingerprint")
        check = {"action": action.value, "probes": len(failed) + 1, "seconds": round(check_s, 3),
                 "robot_s": round(float(record.sim_time_s), 3),
                 "checked_variant": entry.variant,
                 "stored_properties": sorted(p.value for p in entry.properties),
                 "measured_property": decision.property.value,
                 "fingerprint_similarity": fingerprint_similarity(measured, stored_print),
                 "summary": decision.evidence.get("summary") if isinstance(decision.evidence, dict) else None}
        if files is not None:
            check.update(images=files.to_dict()["images"], sensing=str(files.sensing))
        facts = self._kb_facts(match)
        t = time.perf_counter()
        if decision.property in entry.properties:       # the check measured what the entry says
            stored = self.kb.confirm(obj.name, entry.variant, {**check, "object": obj.name},
                                     signature={**signature, "fingerprint": measured})
            timings["kb"] += time.perf_counter() - t
            self.progress(f"{obj.name}: confirmed {entry.label} ({decision.property.word})", i + 1, n)
            check["agreed"] = True
            return ReasonedObject(obj.name, obj.detection, stored.properties, SOURCE_KB, stored.provenance.value,
                                  stored.evidence, probe=files, decision=decision, kb_status=STATUS_CONFIRMED,
                                  kb={**facts, "check": check, "warnings": [], "lookalike_warning": False})
        evidence = self._evidence(record, decision, action, failed, files)
        stored, new = self.kb.learn(Entry(obj.name, {decision.property}, Provenance.PROBED, evidence,
                                          signature={**signature, "fingerprint": measured}))
        timings["kb"] += time.perf_counter() - t
        check["agreed"] = False
        stored_words = ", ".join(sorted(p.value for p in entry.properties))
        outcome = (f"stored as the new variant {stored.label}" if new
                   else f"it is the known variant {stored.label}")
        warning = (f"{obj.name}: look-alike: it looks like {entry.label} ({stored_words}), but the robot's check "
                   f"({action.value}) found {decision.property.value}; decided afresh and {outcome}")
        reasoning.warnings.append(warning)
        self.progress(f"{obj.name}: look-alike, {decision.property.word}", i + 1, n)
        return ReasonedObject(obj.name, obj.detection, stored.properties, SOURCE_PROBED, stored.provenance.value,
                              stored.evidence, files, decision, kb_status=STATUS_CONTRADICTED,
                              kb={**facts, "check": check, "stored_as": stored.variant, "new_variant": new,
                                  "warnings": [warning], "lookalike_warning": True})

    def _refuse_impossible(self, decision: ProbeDecision, name: str, dim) -> None:
        allowed = possible_properties(dim)
        if decision.property not in allowed:
            raise ProbeplanError(
                f"prober {self.prober.name!r} decided {decision.property.value} for {name}, which a "
                f"{dim.value} object cannot have (expected one of {', '.join(p.value for p in allowed)})")

    def _evidence(self, record: ProbeRecord, decision: ProbeDecision, action: ProbeAction, failed: list[dict],
                  files: ProbeFiles | None, others: list[ProbeFiles] | None = None) -> dict:
        evidence = {"method": decision.method or self.prober.name, "action": action.value,
                    "prober": decision.evidence, "attempts": len(failed) + 1}
        if failed:
            evidence["failed_attempts"] = failed
        if files is not None:
            evidence.update(images=files.to_dict()["images"], sensing=str(files.sensing),
                            sensing_summary=files.sensing_summary, media=files.to_dict()["media"])
        rules = [decision.evidence.get(k) for k in ("reprobe", "flap_check")] if isinstance(decision.evidence, dict) else []
        if files is not None:
            # each probe's images next to its summary: the kept one's (``record``) are the object's own, above
            other = {probe_tag(r.strength, r.flap): f for r, f in zip(self._other_records, others or [])}
            own = probe_tag(record.strength, record.flap)
            for rule in rules:
                for p in (rule or {}).get("probes", []):
                    if "error" in p:
                        continue
                    tag = probe_tag(p.get("strength", 1.0), p.get("flap_m"))
                    if tag == own:
                        p["images"] = files.to_dict()["images"]
                    elif tag in other:
                        p["images"] = other[tag].to_dict()["images"]
        return evidence

    def _probe_and_learn(self, lab: Lab, obj: NamedObject, i: int, n: int, reasoning: Reasoning,
                         signature: dict) -> ReasonedObject:
        timings = reasoning.timings
        dim = ObjectName.parse(obj.name).dimension
        action = ProbeAction.for_dimension(dim)
        # The name decides the action and what the target is called; the place comes from perception.
        target = replace(obj.detection.probe_target(), label=obj.name, dimension=dim)
        record, decision, failed = self._probe_until_decided(lab, target, action, obj.name, i, n, timings)
        if record is None or decision is None:
            return self._unknown(obj, action, failed, i, n, reasoning)
        self._refuse_impossible(decision, obj.name, dim)
        self._compare(record, obj.name, decision, reasoning)

        t = time.perf_counter()
        files = self._save(record, "probes", obj.name)
        others = [f for r in self._other_records
                  if (f := self._save(r, "probes", obj.name, probe_tag(r.strength, r.flap))) is not None]
        timings["save"] += time.perf_counter() - t
        evidence = self._evidence(record, decision, action, failed, files, others)
        measured = fingerprint(decision.property.value, decision.method or self.prober.name, action.value,
                               decision.evidence)
        t = time.perf_counter()
        stored, new = self.kb.learn(Entry(obj.name, {decision.property}, Provenance.PROBED, evidence,
                                          signature={**signature, "fingerprint": measured}))
        timings["kb"] += time.perf_counter() - t
        self.progress(f"{obj.name}: {decision.property.word}", i + 1, n)
        return ReasonedObject(obj.name, obj.detection, stored.properties, SOURCE_PROBED, stored.provenance.value,
                              stored.evidence, files, decision, kb_status=STATUS_PROBED,
                              kb={"variant": stored.variant, "new_variant": new, "warnings": [],
                                  "lookalike_warning": False})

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

    def _unknown(self, obj: NamedObject, action: ProbeAction, failed: list[dict], i: int, n: int,
                 reasoning: Reasoning) -> ReasonedObject:
        """Every attempt failed: the object is ``unknown``, planned as :data:`UNKNOWN_ASSUMPTION`, not put in K."""
        last = failed[-1]["error"]
        reasoning.warnings.append(
            f"{obj.name}: could not be probed ({len(failed)} attempt(s); last: {last}); its property is unknown, "
            f"planned as {UNKNOWN_ASSUMPTION.word} (never bent, folded or pushed; placed after a compressible "
            "object) and not stored in the knowledge base")
        evidence = {"method": self.prober.name if isinstance(self._prober, Prober) else "", "action": action.value,
                    "unknown": True, "assumed": UNKNOWN_ASSUMPTION.value,
                    "attempts": len(failed), "failed_attempts": failed}
        self.progress(f"{obj.name}: unknown (planned as {UNKNOWN_ASSUMPTION.word})", i + 1, n)
        return ReasonedObject(obj.name, obj.detection, frozenset({UNKNOWN_ASSUMPTION}), SOURCE_UNKNOWN, "",
                              evidence, kb_status=KbStatus.UNKNOWN)   # counted in none of the K statuses

    def _probe_until_decided(self, lab: Lab, target, action: ProbeAction, name: str, i: int, n: int,
                             timings: dict[str, float]
                             ) -> tuple[ProbeRecord | None, ProbeDecision | None, list[dict]]:
        """Probe and decide, again after a failed attempt (at most ``retries`` more times).

        Returns the record and decision of the attempt that worked (``None, None``
        when every attempt failed) and, for each one that failed,
        ``{attempt, stage: lab|prober, error}``.
        """
        failed: list[dict] = []
        attempts = self.retries + 1
        again_s = [0.0]
        self._other_records = []

        on_lab = probing_again(lab, target, action)

        def probe_again(strength: float = 1.0, flap: float | None = None) -> ProbeRecord:
            """The re-probe rule's second, firmer probe, or the flap check's fold (its time counts as probing)."""
            self.progress(f"probing {name} again, folding a {flap:g} m flap (a half may fall however it creased)"
                          if flap is not None else
                          f"probing {name} again, {strength}× firmer (the decision was close)", i, n)
            t0 = time.perf_counter()
            try:
                return on_lab(strength, flap)
            finally:
                spent = time.perf_counter() - t0
                timings["probe"] += spent
                again_s[0] += spent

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
                    kept = decide_with_reprobe(self.prober, record, name, probe_again)
                finally:
                    timings["decide"] += time.perf_counter() - t - again_s[0]
                    again_s[0] = 0.0
            except ProbeFailed as e:
                failed.append({"attempt": attempt, "stage": stage, "error": str(e)})
                continue
            except ProbeRefused as e:       # the lab will not probe it at all: another attempt cannot help
                failed.append({"attempt": attempt, "stage": stage, "error": str(e), "refused": True})
                break
            self._other_records = [r for k, r in enumerate(kept.records) if k != kept.chosen]
            return kept.record, kept.decision, failed
        return None, None, failed
