"""The replanning loop (paper Sec. 4.3): plan, validate, feed the execution result back, repeat.

Round 0 is the first plan. While the validator rejects the script and replanning
rounds remain, the planner is handed the execution result Exe: first to
regenerate its actions (:meth:`Planner.regenerate_actions`), then to replan
(:meth:`Planner.plan`). Each round is classified as in the paper's evaluation:
Case I, a constraint was violated (some ``Cannot …`` line, or a printed step the
task's domain does not allow); Case II, no violation but the goal was not reached.
Every script is judged against the task's own domain and goal (a
:class:`~probeplan.validation.TrustedWorld` built from the task's objects), never
against classes, states or a goal table the model wrote. Scripts that do not get that far are classified
as ``syntax``, ``runtime`` or ``blocked``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from ..instance import GoalTable
from ..validation import DEFAULT_TIMEOUT_S, ScriptVerdict, TrustedWorld, validate_script
from .base import Planner, PlanningProblem, PlanResult
from .feedback import CASE_CONSTRAINT_VIOLATED, CASE_GOAL_NOT_REACHED, Case, Feedback, classify

__all__ = ["CASE_CONSTRAINT_VIOLATED", "CASE_GOAL_NOT_REACHED", "DEFAULT_MAX_REPLANS", "Case", "Feedback", "LoopResult",
           "Round", "Validator", "classify", "replan_loop"]

DEFAULT_MAX_REPLANS = 5


@dataclass
class Round:
    number: int                 # 0: the first plan; n: the n-th replanning
    result: PlanResult
    verdict: ScriptVerdict

    @property
    def case(self) -> Case | None:
        return classify(self.verdict)

    def to_dict(self) -> dict[str, Any]:
        v = self.verdict
        return {"round": self.number, "planner": self.result.planner, "plan": self.result.steps,
                "plan_length": len(self.result.plan), "planner_time_s": round(self.result.time_s, 4),
                "case": None if self.case is None else self.case.value, "success": v.success,
                "constraints_ok": (not v.semantic_errors and not v.violations and not v.syntax_error
                                   and not v.blocked),
                "goal_reached": v.goal_reached, "semantic_errors": v.semantic_errors, "unreached": v.unreached,
                "syntax_error": v.syntax_error, "runtime_error": v.runtime_error, "blocked": v.blocked,
                "violations": v.violations,
                **({"regenerated": self.result.details["regenerated"]} if "regenerated" in self.result.details else {})}


@dataclass
class LoopResult:
    rounds: list[Round] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return bool(self.rounds) and self.rounds[-1].verdict.success

    @property
    def replans(self) -> int:
        """How many replanning rounds were needed (0: the first plan passed)."""
        return max(len(self.rounds) - 1, 0)

    @property
    def final(self) -> Round:
        return self.rounds[-1]

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "replans": self.replans, "rounds": [r.to_dict() for r in self.rounds]}


#: ``validate(source, goal, timeout, world)``: ``goal`` None means the world's own goal.
Validator = Callable[[str, "GoalTable | None", float, TrustedWorld], ScriptVerdict]


def replan_loop(planner: Planner, problem: PlanningProblem, max_replans: int = DEFAULT_MAX_REPLANS,
                timeout: float = DEFAULT_TIMEOUT_S, validate: Validator = validate_script,
                goal: GoalTable | None = None) -> LoopResult:
    """Plan and validate; on failure regenerate the actions and replan, at most ``max_replans`` times.

    Scripts are judged against the domain compiled from ``problem.task`` and ``goal``
    (default: the goal the task's instruction asks for), whatever domain or goal table
    the planner itself wrote.
    """
    if max_replans < 0:
        raise ValueError("max_replans must be at least 0")
    world = TrustedWorld.from_task(problem.task)
    loop = LoopResult()
    feedback: Feedback | None = None
    for number in range(max_replans + 1):
        if feedback is not None:
            problem = planner.regenerate_actions(problem, feedback)
        result = planner.plan(problem, feedback)
        verdict = validate(result.script, goal, timeout, world)
        loop.rounds.append(Round(number, result, verdict))
        if verdict.success:
            break
        feedback = Feedback(number, result.script, verdict)
    return loop
