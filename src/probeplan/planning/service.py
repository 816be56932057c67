"""The one door to planning: :func:`solve` a task with a :class:`PlanningConfig`, get a :class:`PlanningOutcome`.

``probeplan plan``, ``probeplan run`` and the planning benchmark all plan
through here, so they plan the same way: the domain compiled from the
properties, the instance described, the planner named by the configuration
(:data:`~.base.DEFAULT_PLANNER` unless told otherwise) prepared once, then the
replanning loop (plan → sandboxed validation → feedback), and optionally the
plan checked again as PDDL. ``config.domain`` says who writes the script's
domain, initial state and goal (``offline``: compiled; ``llm``: the language
model, through :data:`~.base.domain_writers`).

The outcome writes its own files (:meth:`PlanningOutcome.write`, every one
through the atomic writer) and its own JSON (:meth:`PlanningOutcome.to_dict`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..domain import build_problem, compile_domain, pddl_for, render_domain
from ..fileio import write_atomically
from ..instance import describe_instance
from ..model import ProbeplanError, Task, optimal_plan_length
from ..model import Step
from ..validation import (
    DEFAULT_TIMEOUT_S, PddlVerdict, ScriptVerdict, TrustedWorld, prepare_sandbox, validate_pddl_plan, validate_script,
)
from .base import DEFAULT_PLANNER, Planner, PlanningProblem, PlanResult, create_planner, domain_writers
from .loop import DEFAULT_MAX_REPLANS, LoopResult, Round, replan_loop

OFFLINE = "offline"


@dataclass(frozen=True)
class PlanningConfig:
    """How to plan: who writes the plan and the domain, how often to replan, and what to check."""

    planner: str = DEFAULT_PLANNER
    domain: str = OFFLINE                 # "offline" or a name in domain_writers ("llm")
    chat: Any = None                      # the language model of the model stages (llm.ChatModel), if any
    max_replans: int = DEFAULT_MAX_REPLANS
    timeout: float = DEFAULT_TIMEOUT_S    # sandbox wall-clock limit per script
    check_pddl: bool = False              # also validate the plan (rebuilt from the script's trace) with unified-planning
    pddl_text: bool = True                # keep the domain and problem as PDDL text (offline domain only)

    def __post_init__(self) -> None:
        if self.max_replans < 0:
            raise ProbeplanError(f"max_replans {self.max_replans}: must be 0 or more")
        if self.timeout <= 0:
            raise ProbeplanError(f"timeout {self.timeout:g}: must be more than 0 seconds")
        if self.domain != OFFLINE and self.domain not in domain_writers:
            raise ProbeplanError(f"unknown domain source {self.domain!r} "
                                 f"(known: {', '.join([OFFLINE, *domain_writers.names()])})")


def make_planner(config: PlanningConfig) -> Planner:
    """The planner the loop drives for ``config``: the named one, behind the domain writer if the domain is not offline."""
    model_options = {"chat": config.chat} if config.chat is not None else {}
    if config.planner == "llm":
        return create_planner("llm", domain=config.domain, **model_options)
    chosen = create_planner(config.planner)
    if config.domain != OFFLINE:
        return domain_writers.create(config.domain, planner=chosen, **model_options)
    return chosen


@dataclass
class PlanningOutcome:
    """What planning a task gave: the problem as planned, every round, the verdicts and the time spent."""

    problem: PlanningProblem             # as planned (the model's domain and goal with a model domain)
    compiled: PlanningProblem            # the offline domain and instance, compiled from the properties
    loop: LoopResult
    planner: str
    domain: str = OFFLINE
    timings: dict[str, float] = field(default_factory=dict)
    pddl: dict[str, str] = field(default_factory=dict)     # "domain" / "problem" PDDL text (offline domain)
    pddl_verdict: PddlVerdict | None = None                # with check_pddl
    pddl_checked: bool = False
    files: dict[str, str] = field(default_factory=dict)    # what write() wrote, by key

    @property
    def final(self) -> Round:
        return self.loop.final

    @property
    def result(self) -> PlanResult:
        return self.final.result

    @property
    def verdict(self) -> ScriptVerdict:
        return self.final.verdict

    @property
    def optimal_length(self) -> int:
        return optimal_plan_length(self.compiled.task.objects)

    @property
    def valid(self) -> bool:
        """Solved, run as a success in the sandbox, and (when checked) accepted by unified-planning's validator."""
        ok = self.result.solved and self.loop.success
        if self.pddl_checked:
            ok = ok and self.pddl_verdict is not None and self.pddl_verdict.valid
        return ok

    @property
    def optimal(self) -> bool:
        """Valid and as short as any plan can be (every object needs its own steps; see docs/planning.md)."""
        return self.valid and len(self.result.plan) == self.optimal_length

    @property
    def warnings(self) -> list[str]:
        return self.compiled.warnings + ([self.result.message] if self.result.message else [])

    def write(self, out_dir: Path) -> dict[str, str]:
        """Write every plan file into ``out_dir`` (atomically); the paths by key, also kept in :attr:`files`.

        ``script`` plan.py (the complete script that was validated), ``plan`` plan.txt (a step a line),
        ``goal`` goal.md, ``domain_python`` domain.py, ``round_N`` each round's script, and with the
        offline domain ``domain_pddl`` / ``problem_pddl``.
        """
        out_dir = Path(out_dir)
        texts: dict[str, tuple[str, str]] = {
            "script": ("plan.py", self.result.script),
            "plan": ("plan.txt", "".join(f"{s}\n" for s in self.result.steps)),
            "goal": ("goal.md", self.problem.instance.goal.to_markdown()),
            "domain_python": ("domain.py", self.problem.domain_python),
        }
        for r in self.loop.rounds:          # every round's script, so a replanning can be followed
            texts[f"round_{r.number}"] = (f"round_{r.number}.py", r.result.script)
        for key, text in self.pddl.items():
            texts[f"{key}_pddl"] = (f"{key}.pddl", text)
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
            for key, (name, text) in texts.items():
                write_atomically(out_dir / name, text)
                self.files[key] = str(out_dir / name)
        except OSError as e:
            raise ProbeplanError(f"cannot write to {out_dir}: {e.strerror or e}") from None
        return dict(self.files)

    def to_dict(self, usage: dict[str, Any] | None = None) -> dict[str, Any]:
        """The JSON of ``probeplan plan``; ``usage`` is the language model's usage report, if one was used."""
        task = self.compiled.task
        v = self.pddl_verdict
        data: dict[str, Any] = {
            "objects": [o.to_dict() for o in task.objects],
            "instruction": task.instruction,
            "plan": self.result.steps,
            "valid": self.valid,
            "optimal": self.optimal,
            "planner": self.planner,
            "domain": self.domain,
            "warnings": self.warnings,
            "time_s": round(self.result.time_s, 4),
            "python_script": self.files.get("script", self.result.script),
            "plan_length": len(self.result.plan),
            "optimal_length": self.optimal_length,
            "constraints": list(self.compiled.domain.constraints),
            "pddl_validation": None if v is None else {"valid": v.valid, "reason": v.reason, "validator": v.validator},
            "script_validation": self.verdict.to_dict(),
            "goal_table": self.problem.instance.goal_markdown(),
            "replans": self.loop.replans,
            "rounds": [r.to_dict() for r in self.loop.rounds],
            "files": dict(self.files),
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
        }
        if usage is not None:
            data["llm"] = usage
        return data


def solve(task: Task, config: PlanningConfig | None = None) -> PlanningOutcome:
    """Plan ``task``: domain → instance → prepare → plan and validate, replanning up to ``config.max_replans`` times."""
    config = config or PlanningConfig()
    started = time.perf_counter()
    prepare_sandbox()            # every plan is validated in the sandbox: check it runs while the plan is made
    timings: dict[str, float] = {}
    t = time.perf_counter()
    compiled_domain = compile_domain(task)
    python = render_domain(compiled_domain)
    timings["domain"] = time.perf_counter() - t
    t = time.perf_counter()
    instance = describe_instance(task, compiled_domain)
    timings["instance"] = time.perf_counter() - t
    compiled = PlanningProblem(task, compiled_domain, instance, python)

    planner = make_planner(config)
    # A model writes its domain and instance here; both count as domain time, since it writes them in one step.
    t = time.perf_counter()
    problem = planner.prepare(compiled)
    timings["domain"] += time.perf_counter() - t

    spent = {"validate": 0.0}

    def timed_validate(source: str, goal: Any, limit: float, world: TrustedWorld) -> ScriptVerdict:
        start = time.perf_counter()
        try:
            return validate_script(source, goal, limit, world)
        finally:
            spent["validate"] += time.perf_counter() - start

    t = time.perf_counter()
    loop = replan_loop(planner, problem, max_replans=config.max_replans, timeout=config.timeout,
                       validate=timed_validate)
    timings["plan"] = time.perf_counter() - t - spent["validate"]
    timings["validate"] = spent["validate"]

    outcome = PlanningOutcome(problem, compiled, loop, planner.name, config.domain, timings)
    offline = config.domain == OFFLINE
    if offline and config.pddl_text:
        domain_text, problem_text = pddl_for(compiled.domain, compiled.instance)
        outcome.pddl = {"domain": domain_text, "problem": problem_text}
    if config.check_pddl:
        t = time.perf_counter()
        outcome.pddl_checked = True
        if outcome.result.solved:
            # The compiled problem is the task's own, whoever wrote the script's domain.
            up_problem = build_problem(compiled.domain, compiled.instance)
            outcome.pddl_verdict = _check_pddl(up_problem, outcome.verdict.plan or outcome.result.steps)
        timings["validate"] += time.perf_counter() - t
    timings["total"] = time.perf_counter() - started
    return outcome


def _check_pddl(up_problem: Any, steps: list[str]) -> PddlVerdict:
    """unified-planning's verdict on ``steps`` (the plan as the script's trace gives it)."""
    try:
        return validate_pddl_plan(up_problem, [Step.parse(s) for s in steps])
    except ProbeplanError as e:          # a step naming no object, or an action the task cannot take
        return PddlVerdict(False, str(e), "sequential_plan_validator")
