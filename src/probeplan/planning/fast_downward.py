"""Fast Downward (the planner up-fast-downward ships), the offline task planner.

Registered as ``fast-downward-opt`` (A* with LM-cut: optimal; the default) and
``fast-downward`` (LAMA-first: fast, not guaranteed optimal). Both plan for one
representative per property class and expand (:mod:`.symmetry`) unless created
with ``reduce_symmetry=False``, which hands the whole problem to Fast Downward.
The PDDL is rendered here and Fast Downward is run directly (:mod:`.downward`);
only a task whose object names PDDL must rename goes through unified-planning's
engine, which renames them and maps them back.
"""

from __future__ import annotations

import os
import time
from typing import Any

from ..domain import Domain, build_problem, compile_domain, render_pddl, up_environment
from ..domain.pddl import pddl_object_names
from ..instance import Instance, describe_instance
from ..model import Plan, Primitive, ProbeplanError, Step
from .base import Planner, PlanningProblem, PlanResult
from .downward import run_downward
from .feedback import Feedback
from .script import assemble_script
from .symmetry import expand_plan, representative_task

#: The action the optimal engine's problem reaches its goal with (not a step of the plan).
GOAL_ACTION = "reach_goal0"

#: unified-planning engine name → what it guarantees.
ENGINES = {"fast-downward-opt": "optimal", "fast-downward": "satisficing"}


class FastDownwardPlanner(Planner):
    def __init__(self, engine: str = "fast-downward-opt", reduce_symmetry: bool = True) -> None:
        if engine not in ENGINES:
            raise ProbeplanError(f"unknown Fast Downward engine {engine!r} (known: {', '.join(ENGINES)})")
        self.engine = engine
        self.name = engine
        self.reduce_symmetry = reduce_symmetry

    def _solve(self, domain: Domain, instance: Instance) -> tuple[list[Step] | None, str]:
        """Fast Downward on the PDDL of ``domain`` and ``instance``: the steps (None: no plan) and the status."""
        names = pddl_object_names(domain, instance)
        texts = render_pddl(domain, instance, goal_action=self.engine == "fast-downward-opt")
        if names is None or texts is None:     # names the PDDL must rename: unified-planning's engine maps them back
            return self._solve_through_unified_planning(build_problem(domain, instance))
        run = run_downward(self.engine, *texts)
        if run.steps is None:
            return None, run.status
        back = {pddl: name for name, pddl in names.items()}
        steps = [Step(Primitive(action), back[obj]) for action, obj in run.steps if action != GOAL_ACTION]
        return steps, run.status

    def _solve_through_unified_planning(self, problem: Any) -> tuple[list[Step] | None, str]:
        up_environment()
        from unified_planning.engines import PlanGenerationResultStatus as S
        from unified_planning.shortcuts import OneshotPlanner

        with OneshotPlanner(name=self.engine) as engine:
            _translate_beside_the_plan(engine)
            result = engine.solve(problem)
        if result.status in (S.SOLVED_OPTIMALLY, S.SOLVED_SATISFICING) and result.plan is not None:
            steps = [Step(Primitive(a.action.name), a.actual_parameters[0].object().name)
                     for a in result.plan.actions]
            return steps, result.status.name
        return None, result.status.name

    def plan(self, problem: PlanningProblem, feedback: Feedback | None = None) -> PlanResult:
        """Plan with Fast Downward; ``feedback`` is ignored, as the compiled actions need no correction."""
        start = time.perf_counter()
        members: dict[str, list[str]] = {}
        if self.reduce_symmetry:
            rep_task, members = representative_task(problem.task)
            domain = compile_domain(rep_task)
            instance = describe_instance(rep_task, domain)
        else:
            domain, instance = problem.domain, problem.instance
        steps, status = self._solve(domain, instance)
        details = {"engine": self.engine, "status": status, "symmetry_reduction": self.reduce_symmetry,
                   "problem_objects": len(instance.objects)}
        solved = steps is not None
        if steps is None:
            plan = Plan([])
        elif self.reduce_symmetry:
            plan = expand_plan(Plan(steps), members)
        else:
            plan = Plan(steps)
        elapsed = time.perf_counter() - start
        script = assemble_script(problem.domain_python, problem.instance, plan)
        return PlanResult(plan, self.name, elapsed, script, solved=solved,
                          message=None if solved else f"Fast Downward found no plan ({status})", details=details)


def optimal(**options: Any) -> FastDownwardPlanner:
    """The ``fast-downward-opt`` planner of :data:`~.base.planners`."""
    return FastDownwardPlanner("fast-downward-opt", **options)


def satisficing(**options: Any) -> FastDownwardPlanner:
    """The ``fast-downward`` planner of :data:`~.base.planners`."""
    return FastDownwardPlanner("fast-downward", **options)


def _translate_beside_the_plan(engine: Any) -> None:
    """Make Fast Downward write its translated task next to the plan file, in the engine's own temporary directory.

    Its driver writes ``output.sas`` into the working directory by default, so two
    planners started in one directory (parallel benchmark workers, two commands)
    would read each other's task.
    """
    get_cmd = getattr(engine, "_get_cmd", None)
    if get_cmd is None:         # another engine version: nothing to adjust
        return

    def cmd(domain_filename: str, problem_filename: str, plan_filename: str) -> list[str]:
        args = list(get_cmd(domain_filename, problem_filename, plan_filename))
        sas = os.path.join(os.path.dirname(plan_filename), "output.sas")
        return args[:2] + ["--sas-file", sas] + args[2:]     # a driver option: right after the driver script

    engine._get_cmd = cmd
