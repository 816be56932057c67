"""What every task planner implements, and the registry planners are created from.

A planner receives a :class:`PlanningProblem` (the task, its domain and instance,
and the domain's Python source, which a language-model planner may rewrite) and
returns a :class:`PlanResult` carrying the plan and the complete paper-style script
that the validator executes. The planning service (:mod:`.service`) calls
:meth:`Planner.prepare` once, then the replanning loop (:mod:`.loop`) drives the
planner through two hooks: :meth:`Planner.regenerate_actions` and
:meth:`Planner.plan`, both given the execution result of the previous round.

Planners are created by name from :data:`planners`, a lazy table: the Fast
Downward planners live in :mod:`.fast_downward`, the language-model planner in
:mod:`probeplan.llm.planner`, and other packages add theirs through the
``probeplan.planners`` entry-point group.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from ..domain import Domain, compile_domain, render_domain
from ..instance import Instance, describe_instance
from ..model import Plan, Task
from ..registry import Registry

if TYPE_CHECKING:  # pragma: no cover
    from .feedback import Feedback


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
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def steps(self) -> list[str]:
        return self.plan.lines()


class Planner(ABC):
    """A task planner. Subclasses set :attr:`name` and implement :meth:`plan`."""

    name: str = "planner"

    def prepare(self, problem: PlanningProblem) -> PlanningProblem:
        """Called once before the first round: the problem to plan and judge with.

        A planner that writes its own domain, initial state or goal (a language
        model) returns the problem carrying them; the default plans ``problem`` as
        it is.
        """
        return problem

    @abstractmethod
    def plan(self, problem: PlanningProblem, feedback: "Feedback | None" = None) -> PlanResult:
        """Plan for ``problem``; ``feedback`` is the previous round's execution result, if any."""

    def regenerate_actions(self, problem: PlanningProblem, feedback: "Feedback") -> PlanningProblem:
        """Given the execution result, return the problem with corrected actions.

        A planner whose actions are compiled from the constraints (the offline one)
        has nothing to correct and returns ``problem`` unchanged.
        """
        return problem


#: The planner used when none is named, by ``plan``, ``run`` and the benchmarks alike.
DEFAULT_PLANNER = "fast-downward-opt"

#: Planners by name: ``planners.create("fast-downward-opt")``.
planners: Registry[Planner] = Registry("planner", {
    "fast-downward-opt": "probeplan.planning.fast_downward:optimal",
    "fast-downward": "probeplan.planning.fast_downward:satisficing",
    "llm": "probeplan.llm.planner:create_llm_planner",
})

#: Who writes the script's domain, initial state and goal instead of the offline generator, by ``--domain``
#: name. A factory takes the planner that writes the plan (``planner=``) and the options of the run, and
#: returns the planner the loop drives. ``offline`` (the compiled domain) needs no entry.
domain_writers: Registry[Planner] = Registry("domain source", {
    "llm": "probeplan.llm.planner:create_model_domain_planner",
})

DOMAIN_SOURCES = ("offline", *domain_writers.names())


def create_planner(name: str = DEFAULT_PLANNER, **options: Any) -> Planner:
    """The planner registered as ``name``, created with ``options``."""
    return planners.create(name, **options)
