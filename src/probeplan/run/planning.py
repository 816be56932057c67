"""The planning half of a run: domain, instance, plan and the replanning loop, for any mix of stages.

``--domain`` says who writes the Python domain, the initial state and the goal
(the offline generator, or the language model); ``--planner`` says who writes
the plan (Fast Downward, or the language model). All four mixes go through the
same replanning loop and the same sandboxed validator.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from ..domain import build_problem, compile_domain, pddl_texts, render_domain
from ..instance import describe_instance
from ..model import Task
from ..planning import LoopResult, Planner, PlanningProblem, PlanResult, create_planner, replan_loop
from ..planning.script import render_main
from ..validation import validate_script


class ClassicalPlanOnModelDomain(Planner):
    """``--domain llm --planner fast-downward``: the model writes the script's domain, a classical planner the plan.

    Fast Downward plans on the domain compiled from the properties; its plan is
    then run against the model's classes, initial state and goal. When the
    validator rejects it, the model revises its actions from the execution
    result (the plan, being optimal for the properties, stays).
    """

    def __init__(self, classical: Planner, chat) -> None:
        from ..llm.planner import LLMPlanner

        self.classical = classical
        self.writer_planner = LLMPlanner(chat, domain="llm")
        self.name = f"{classical.name} on the model's domain"
        self._compiled: PlanningProblem | None = None
        self._plan: PlanResult | None = None

    def prepare(self, problem: PlanningProblem) -> PlanningProblem:
        self._compiled = problem
        return self.writer_planner.prepare(problem)

    def plan(self, problem: PlanningProblem, feedback=None) -> PlanResult:
        from ..llm.script import assemble_script

        if self._compiled is None:
            problem = self.prepare(problem)
        if self._plan is None:        # the compiled domain does not change between rounds
            self._plan = self.classical.plan(self._compiled)
        first = self._plan
        w = self.writer_planner.writer
        script = assemble_script(w.object_src, w.action_src, w.init_src, render_main(self._compiled.instance, first.plan))
        return PlanResult(first.plan, self.classical.name, first.time_s, script, solved=first.solved,
                          message=first.message, details=dict(first.details, goal_table=w.goal_table))

    def regenerate_actions(self, problem: PlanningProblem, feedback) -> PlanningProblem:
        return self.writer_planner.regenerate_actions(problem, feedback)


def make_planner(planner: str, domain: str, chat) -> Planner:
    """The planner for a ``--planner`` / ``--domain`` pair (``chat`` is None when no model is used)."""
    if planner == "llm":
        return create_planner("llm", chat=chat, domain=domain)
    classical = create_planner(planner)
    if domain == "llm":
        return ClassicalPlanOnModelDomain(classical, chat)
    return classical


@dataclass
class PlanningOutcome:
    problem: PlanningProblem             # as planned (the model's domain and goal with --domain llm)
    compiled: PlanningProblem            # the offline domain and instance from the properties
    loop: LoopResult
    planner: str
    timings: dict[str, float] = field(default_factory=dict)
    pddl: dict[str, str] = field(default_factory=dict)   # domain / problem PDDL text, offline domain only

    @property
    def final(self):
        return self.loop.final


def plan_with_replanning(task: Task, *, planner: str, domain: str, chat, max_replans: int, timeout: float,
                         progress=None) -> PlanningOutcome:
    """Domain → instance → plan → validate, replanning up to ``max_replans`` times."""
    timings: dict[str, float] = {}
    t = time.perf_counter()
    compiled_domain = compile_domain(task)
    python = render_domain(compiled_domain)
    timings["domain"] = time.perf_counter() - t
    t = time.perf_counter()
    instance = describe_instance(task, compiled_domain)
    timings["instance"] = time.perf_counter() - t
    compiled = PlanningProblem(task, compiled_domain, instance, python)

    chosen = make_planner(planner, domain, chat)
    problem = compiled
    if hasattr(chosen, "prepare"):
        # The model writes its domain and instance here (with --domain llm); both count as domain time,
        # since the planner writes them in one step.
        t = time.perf_counter()
        problem = chosen.prepare(compiled)
        timings["domain"] += time.perf_counter() - t

    spent = {"validate": 0.0}

    def timed_validate(source, goal, limit):
        start = time.perf_counter()
        try:
            return validate_script(source, goal, limit)
        finally:
            spent["validate"] += time.perf_counter() - start

    t = time.perf_counter()
    loop = replan_loop(chosen, problem, max_replans=max_replans, timeout=timeout, validate=timed_validate)
    timings["plan"] = time.perf_counter() - t - spent["validate"]
    timings["validate"] = spent["validate"]

    pddl: dict[str, str] = {}
    if domain == "offline":
        pddl = _pddl_text(compiled)
    return PlanningOutcome(problem, compiled, loop, chosen.name, timings, pddl)


def _pddl_text(problem: PlanningProblem) -> dict[str, str]:
    domain_text, problem_text = pddl_texts(build_problem(problem.domain, problem.instance))
    return {"domain": domain_text, "problem": problem_text}


def save_plan(outcome: PlanningOutcome, d: Path) -> dict[str, str]:
    """Write the final script, the plan, the goal, the domain, every round's script and the PDDL under ``d``."""
    d.mkdir(parents=True, exist_ok=True)
    final = outcome.final
    files = {"script": d / "plan.py", "plan": d / "plan.txt", "goal": d / "goal.md", "domain_python": d / "domain.py"}
    files["script"].write_text(final.result.script)
    files["plan"].write_text("".join(f"{s}\n" for s in final.result.steps))
    files["goal"].write_text(outcome.problem.instance.goal.to_markdown())
    files["domain_python"].write_text(outcome.problem.domain_python)
    for r in outcome.loop.rounds:       # every round's script, so a replanning can be followed
        files[f"round_{r.number}"] = d / f"round_{r.number}.py"
        files[f"round_{r.number}"].write_text(r.result.script)
    for key, text in outcome.pddl.items():
        files[f"{key}_pddl"] = d / f"{key}.pddl"
        files[f"{key}_pddl"].write_text(text)
    return {k: str(v) for k, v in files.items()}
