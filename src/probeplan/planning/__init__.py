"""Task planners behind one interface, the replanning loop, and the one planning service.

- :func:`solve` / :class:`PlanningConfig` / :class:`PlanningOutcome` — the one door: every command plans through it
- :class:`Planner`, :class:`PlanningProblem`, :class:`PlanResult` — the interface every planner implements
- :data:`planners` / :func:`create_planner` — planners by name (``fast-downward-opt`` is the default)
- :func:`replan_loop` — plan → validate → feed back → regenerate actions → replan (paper Sec. 4.3)
"""

from .base import (
    DEFAULT_PLANNER, DOMAIN_SOURCES, Planner, PlanningProblem, PlanResult, create_planner, domain_writers, planners,
)
from .loop import (
    CASE_CONSTRAINT_VIOLATED, CASE_GOAL_NOT_REACHED, DEFAULT_MAX_REPLANS, Case, Feedback, LoopResult, Round, classify,
    replan_loop,
)
from .script import assemble_script, render_main
from .service import PlanningConfig, PlanningOutcome, make_planner, solve
from .symmetry import expand_plan, property_classes, representative_task

__all__ = [
    "CASE_CONSTRAINT_VIOLATED", "CASE_GOAL_NOT_REACHED", "DEFAULT_MAX_REPLANS", "DEFAULT_PLANNER", "DOMAIN_SOURCES",
    "Case", "Feedback", "LoopResult", "Planner", "PlanningConfig", "PlanningOutcome", "PlanningProblem", "PlanResult",
    "Round", "assemble_script", "classify", "create_planner", "domain_writers", "expand_plan", "make_planner",
    "planners", "property_classes", "render_main", "replan_loop", "representative_task", "solve",
]
