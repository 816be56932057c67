"""What one ``probeplan run`` produced, as typed values: :class:`RunResult` and the parts it holds.

The run writes it as ``run.json`` (:meth:`RunResult.to_dict`, field for field
the JSON documented in docs/run.md), the report is built from it, and
:meth:`RunResult.from_dict` reads a finished run back, so a report can be
rebuilt from ``run.json``. Each object is an :class:`ObjectOutcome`; the
per-detection and per-round entries are the JSON their own stages write
(``Detection.to_dict``, ``Round.to_dict``) and stay dictionaries here.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

from .model import KbStatus, Source
from .planning.loop import Case, Round
from .validation import ScriptVerdict

#: The run JSON's format name.
RUN_FORMAT = "probeplan-run/1"

JSON = dict[str, Any]


@dataclass
class SceneInfo:
    """The scene that was laid out, and where it came from."""

    name: str
    source: str                   # "paper instance 15" or the scene file's path
    instruction: str
    seed: int
    objects_laid_out: int


@dataclass
class StageChoices:
    """The backend of each stage, as the user chose them."""

    naming: str
    probing: str
    domain: str
    planner: str
    llm: str
    kb_policy: str = "confirm"    # what a knowledge-base hit was worth: trust, confirm or probe


@dataclass
class ValidationSummary:
    """The validator's verdict on the final script."""

    success: bool
    case: Case | None             # None for a success; Case I / II, or why the script did not run through
    goal_reached: bool
    semantic_errors: list[str]
    unreached: list[str]
    syntax_error: str | None
    runtime_error: str | None
    blocked: str | None
    timed_out: bool
    output: list[str]
    violations: list[str] = field(default_factory=list)     # printed steps the task's domain does not allow
    judged_plan: list[str] = field(default_factory=list)    # the plan rebuilt from the printed trace
    judged_against: str | None = None                       # "task" (or "script's initial state")
    isolation: JSON = field(default_factory=dict)           # the sandbox layers that were active

    @classmethod
    def of(cls, final: Round) -> "ValidationSummary":
        v: ScriptVerdict = final.verdict
        return cls(v.success, final.case, v.goal_reached, list(v.semantic_errors), list(v.unreached), v.syntax_error,
                   v.runtime_error, v.blocked, v.timed_out, list(v.output), list(v.violations), list(v.plan),
                   v.judged_against, dict(v.isolation))

    def to_dict(self) -> JSON:
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["case"] = None if self.case is None else self.case.value
        return d

    @classmethod
    def from_dict(cls, d: JSON) -> "ValidationSummary":
        case = d.get("case")
        return cls(bool(d["success"]), None if case is None else Case(case), bool(d.get("goal_reached", False)),
                   list(d.get("semantic_errors", [])), list(d.get("unreached", [])), d.get("syntax_error"),
                   d.get("runtime_error"), d.get("blocked"), bool(d.get("timed_out", False)), list(d.get("output", [])),
                   list(d.get("violations", [])), list(d.get("judged_plan", [])), d.get("judged_against"),
                   dict(d.get("isolation", {})))


@dataclass
class ObjectOutcome:
    """One object of the run: its property, where it came from, and the evidence for it."""

    name: str
    properties: list[str]                   # property values, e.g. ["is_compressible"]
    source: Source
    kb_status: KbStatus
    kb: JSON                                # variant used, similarity, the check, warnings (docs/knowledge.md)
    provenance: str                         # of the K entry: probed, manual or imported ("" when unknown)
    evidence: JSON                          # the probe's action, images, media, decision (docs/probing.md)
    detection: JSON                         # where perception found it: index, perception_name, position, …

    def to_dict(self) -> JSON:
        return {"name": self.name, "properties": list(self.properties), "source": self.source.value,
                "kb_status": self.kb_status.value, "kb": self.kb, "provenance": self.provenance,
                "evidence": self.evidence, "detection": self.detection}

    @classmethod
    def from_dict(cls, d: JSON) -> "ObjectOutcome":
        return cls(str(d["name"]), [str(p) for p in d.get("properties", [])], Source(d["source"]),
                   KbStatus(d.get("kb_status", "probed")), dict(d.get("kb") or {}), str(d.get("provenance", "")),
                   dict(d.get("evidence") or {}), dict(d.get("detection") or {}))


@dataclass
class RunResult:
    """One run, as ``run.json`` holds it (same field names, same order)."""

    success: bool
    scene: SceneInfo
    stages: StageChoices
    kb: str                                   # the knowledge base's path
    objects: list[ObjectOutcome]
    probed: int
    known: int
    naming: JSON
    detections: list[JSON]
    constraints: list[int]
    planner: str
    plan: list[str]
    plan_length: int
    optimal_length: int
    validation: ValidationSummary
    replans: int
    rounds: list[JSON]
    timings: dict[str, float]
    llm_calls: int
    llm: JSON
    warnings: list[str]
    files: dict[str, str]
    out: str
    status: str = "completed"                 # "failed": a stage failed (exit 4); the plan fields are then empty
    failed_stage: str | None = None           # the stage that failed (a language-model stage name, or a step)
    error: str | None = None                  # its one-line error
    #: names of the objects that could not be probed (source "unknown"; planned as plastic, not stored in K)
    unknown: list[str] = field(default_factory=list)
    execution: JSON | None = None             # with --execute: the plan carried out in the lab (run/execution.py)
    format: str = RUN_FORMAT
    kb_policy: str = "confirm"                # trust, confirm or probe (docs/knowledge.md)
    kb_counts: dict[str, int] = field(default_factory=dict)   # objects trusted, confirmed, contradicted, probed
    kb_checks: JSON = field(default_factory=dict)             # what the checks of K hits cost: checks, probes,
                                                              # seconds, robot_s

    _NESTED = {"scene": SceneInfo, "stages": StageChoices}

    def to_dict(self) -> JSON:
        d: JSON = {"format": self.format}
        for f in fields(self):
            if f.name == "format" or (f.name == "execution" and self.execution is None):
                continue
            value = getattr(self, f.name)
            if isinstance(value, ValidationSummary):
                value = value.to_dict()
            elif f.name == "objects":
                value = [o.to_dict() for o in value]
            elif isinstance(value, (SceneInfo, StageChoices)):
                value = {g.name: getattr(value, g.name) for g in fields(value)}
            d[f.name] = value
        return d

    @classmethod
    def from_dict(cls, d: JSON) -> "RunResult":
        """Read a run JSON back (a finished run's ``run.json``)."""
        kwargs: JSON = {}
        for f in fields(cls):
            if f.name not in d:
                continue
            value = d[f.name]
            if f.name == "validation":
                value = ValidationSummary.from_dict(value)
            elif f.name == "objects":
                value = [ObjectOutcome.from_dict(o) for o in value]
            elif f.name in cls._NESTED:
                value = cls._NESTED[f.name](**value)
            kwargs[f.name] = value
        return cls(**kwargs)
