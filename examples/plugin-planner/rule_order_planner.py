"""An example planner that lives outside probeplan and plugs in through an entry point.

It needs no search: packing compressible objects first (pick, place, push),
then every other object (bend or fold it first when it is bendable or foldable,
then pick and place it) keeps all five rules, and is as short as any plan can
be. Installed next to probeplan, it is chosen like a built-in planner::

    probeplan plan --instance 15 --planner rule-order
    probeplan run --instance 15 --planner rule-order --out out/rule-order
"""

from __future__ import annotations

from typing import Any

from probeplan.model import Plan, Primitive, Property, Step
from probeplan.planning import Planner, PlanningProblem, PlanResult, assemble_script


class RuleOrderPlanner(Planner):
    name = "rule-order"

    def plan(self, problem: PlanningProblem, feedback: Any = None) -> PlanResult:
        objects = problem.task.objects
        first = [o for o in objects if o.has(Property.COMPRESSIBLE)]
        rest = [o for o in objects if not o.has(Property.COMPRESSIBLE)]
        steps: list[Step] = []
        for o in first:
            steps += [Step(Primitive.PICK, o.name), Step(Primitive.PLACE, o.name), Step(Primitive.PUSH, o.name)]
        for o in rest:
            if o.has(Property.BENDABLE):
                steps.append(Step(Primitive.BEND, o.name))
            elif o.has(Property.FOLDABLE):
                steps.append(Step(Primitive.FOLD, o.name))
            steps += [Step(Primitive.PICK, o.name), Step(Primitive.PLACE, o.name)]
        plan = Plan(steps)
        return PlanResult(plan, self.name, 0.0, assemble_script(problem.domain_python, problem.instance, plan))


def create(**options: Any) -> RuleOrderPlanner:
    """The factory the entry point names; ``options`` are those given to ``planners.create``."""
    return RuleOrderPlanner()
