"""The plan validator for PDDL plans: unified-planning's sequential plan validator on the domain's problem."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

from ..domain.pddl import up_environment
from ..model import ProbeplanError, Step


@dataclass
class PddlVerdict:
    valid: bool
    reason: str | None      # why not, as the validator says it
    validator: str


def to_up_plan(problem: Any, steps: Iterable[Step]) -> Any:
    """A unified-planning ``SequentialPlan`` for ``steps`` on ``problem``."""
    up_environment()
    from unified_planning.plans import ActionInstance, SequentialPlan

    instances = []
    for s in steps:
        if not problem.has_action(s.action.value):
            raise ProbeplanError(f"plan step '{s}': the domain has no usable action {s.action.value!r}")
        if not problem.has_object(s.obj):
            raise ProbeplanError(f"plan step '{s}': no object {s.obj!r} in the problem")
        instances.append(ActionInstance(problem.action(s.action.value), (problem.object(s.obj),)))
    return SequentialPlan(instances)


def validate_pddl_plan(problem: Any, steps: Iterable[Step]) -> PddlVerdict:
    """Check ``steps`` against ``problem`` (preconditions in order, then the goal)."""
    up_environment()
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.shortcuts import PlanValidator

    plan = to_up_plan(problem, steps)
    with PlanValidator(problem_kind=problem.kind, plan_kind=plan.kind) as validator:
        result = validator.validate(problem, plan)
    reason = None
    if result.status is not ValidationResultStatus.VALID:
        reason = str(result.reason.name if result.reason is not None else result.status.name)
        if result.inapplicable_action is not None:
            reason += f": {result.inapplicable_action}"
    return PddlVerdict(result.status is ValidationResultStatus.VALID, reason, validator.name)
