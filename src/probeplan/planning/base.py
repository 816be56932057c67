"""What every task planner implements, and the registry planners are created from.

A planner receives a :class:`PlanningProblem` (the task, its domain and instance,
and the domain's Python source, which a language-model planner may rewrite) and
returns a :class:`PlanResult` carrying the plan and the complete paper-style script
that the validator executes. The replanning loop (:mod:`.loop`) drives planners
through two hooks: :meth:`Planner.regenerate_actions` and :meth:`Planner.plan`,
both given the execution result of the previous round.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from ..domain import Domain, compile_domain, render_domain
from ..instance import Instance, describe_instance
from ..model import Plan, Task
from ..registry import Registry

if TYPE_CHECKING:  # pragma: no cover
    from .loop import Feedback


@dataclass(frozen=True)
class PlanningProblem:
    """Everything a planner plans with.

    ``domain_python`` is the executable Python of the domain (``Object``, ``Box``,
    ``Action``). Offline it is :func:`render_domain` of ``domain``; a planner that
    regenerates actions returns a problem with new source here.
    """

    task: Task
    domain: Domain
    instance: Instance
    domain_python: str

    @classmethod
    def from_task(cls, task: Task) -> "PlanningProblem":
        domain = compile_domain(task)
        return cls(task, domain, describe_instance(task, domain), render_domain(domain))

    def with_domain_python(self, source: str) -> "PlanningProblem":
        return replace(self, domain_python=source)

    @property
    def warnings(self) -> list[str]:
        return list(self.domain.warnings)


@dataclass
class PlanResult:
    """One planning attempt."""

    plan: Plan
    planner: str
    time_s: float
    script: str                     # the complete script: domain, initial state and the action sequence
    solved: bool = True
    message: str | None = None      # why nothing was found, or what the planner wants to say
    details: dict = field(default_factory=dict)

    @property
    def steps(self) -> list[str]:
        return self.plan.lines()


class Planner(ABC):
    """A task planner. Subclasses set :attr:`name` and implement :meth:`plan`."""

    name: str = "planner"

    @abstractmethod
    def plan(self, problem: PlanningProblem, feedback: "Feedback | None" = None) -> PlanResult:
        """Plan for ``problem``; ``feedback`` is the previous round's execution result, if any."""

    def regenerate_actions(self, problem: PlanningProblem, feedback: "Feedback") -> PlanningProblem:
        """Given the execution result, return the problem with corrected actions.

        A planner whose actions are compiled from the constraints (the offline one)
        has nothing to correct and returns ``problem`` unchanged.
        """
        return problem


#: Planners by name: ``planners.create("fast-downward-opt")``.
planners: Registry[Planner] = Registry("planner")

DEFAULT_PLANNER = "fast-downward-opt"


def create_planner(name: str = DEFAULT_PLANNER, **options) -> Planner:
    """The planner registered as ``name``.

    The Fast Downward planners register themselves when their module is imported;
    planners of the ``probeplan.llm`` package register when that package is imported.
    """
    from . import fast_downward  # noqa: F401

    if name not in planners.names():
        try:
            importlib.import_module("probeplan.llm")
        except ImportError:
            pass
    return planners.create(name, **options)
