"""How a round of planning went, as the replanning loop tells the planner: :class:`Feedback` and its :class:`Case`."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from ..validation import ScriptVerdict


class Case(StrEnum):
    """How a round failed. The values are what the run JSON and the benchmarks record."""

    CONSTRAINT_VIOLATED = "I"       # the paper's Case I: some ``Cannot …`` line
    GOAL_NOT_REACHED = "II"         # the paper's Case II: no rule broken, but the goal was missed
    SYNTAX = "syntax"               # the script does not parse
    BLOCKED = "blocked"             # the sandbox refused or stopped the script
    RUNTIME = "runtime"             # the script raised before it finished

    @property
    def ran_through(self) -> bool:
        """True for the paper's two cases: the script ran to its end."""
        return self in (Case.CONSTRAINT_VIOLATED, Case.GOAL_NOT_REACHED)


CASE_CONSTRAINT_VIOLATED = Case.CONSTRAINT_VIOLATED
CASE_GOAL_NOT_REACHED = Case.GOAL_NOT_REACHED


def classify(verdict: ScriptVerdict) -> Case | None:
    """``None`` for a success, else the kind of failure."""
    if verdict.success:
        return None
    if verdict.syntax_error:
        return Case.SYNTAX
    if verdict.blocked:
        return Case.BLOCKED
    if verdict.semantic_errors or verdict.violations:
        return Case.CONSTRAINT_VIOLATED
    if verdict.runtime_error:
        return Case.RUNTIME
    return Case.GOAL_NOT_REACHED


@dataclass
class Feedback:
    """What a planner is told about its previous round."""

    round: int
    script: str
    verdict: ScriptVerdict

    @property
    def case(self) -> Case | None:
        return classify(self.verdict)

    @property
    def exe(self) -> str:
        """The execution result, as the paper passes it to the replanning prompt."""
        return self.verdict.exe
