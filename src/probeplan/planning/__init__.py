"""Task planners behind one interface, and the replanning loop.

- :class:`Planner`, :class:`PlanningProblem`, :class:`PlanResult` — the interface every planner implements
- :data:`planners` / :func:`create_planner` — planners by name (``fast-downward-opt`` is the default)
- :func:`replan_loop` — plan → validate → feed back → regenerate actions → replan (paper Sec. 4.3)
- :func:`plan_task` — the offline pipeline for one task: plan, check with both validators
"""

from .base import DEFAULT_PLANNER, Planner, PlanningProblem, PlanResult, create_planner, planners
from .loop import (
    CASE_CONSTRAINT_VIOLATED, CASE_GOAL_NOT_REACHED, DEFAULT_MAX_REPLANS, Feedback, LoopResult, Round, classify,
    replan_loop,
)
from .pipeline import PlanReport, plan_task, write_outputs
from .script import assemble_script, render_main
from .symmetry import expand_plan, property_classes, representative_task

__all__ = [
    "CASE_CONSTRAINT_VIOLATED", "CASE_GOAL_NOT_REACHED", "DEFAULT_MAX_REPLANS", "DEFAULT_PLANNER", "Feedback",
    "LoopResult", "PlanReport", "Planner", "PlanningProblem", "PlanResult", "Round", "assemble_script", "classify",
    "create_planner", "expand_plan", "planners", "plan_task", "property_classes", "render_main", "replan_loop",
    "representative_task", "write_outputs",
]
