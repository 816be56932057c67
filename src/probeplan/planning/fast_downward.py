"""Fast Downward through unified-planning (up-fast-downward), the offline task planner.

Registered as ``fast-downward-opt`` (A* with LM-cut: optimal; the default) and
``fast-downward`` (LAMA-first: fast, not guaranteed optimal). Both plan for one
representative per property class and expand (:mod:`.symmetry`) unless created
with ``reduce_symmetry=False``, which hands the whole problem to Fast Downward.
"""

from __future__ import annotations

import os
import time
from typing import Any

from ..domain import build_problem, compile_domain, up_environment
from ..instance import describe_instance
from ..model import Plan, Primitive, ProbeplanError, Step
from .base import Planner, PlanningProblem, PlanResult
from .script import assemble_script
from .symmetry import expand_plan, representative_task

#: unified-planning engine name → what it guarantees.
ENGINES = {"fast-downward-opt": "optimal", "fast-downward": "satisficing"}


class FastDownwardPlanner(Planner):
    def __init__(self, engine: str = "fast-downward-opt", reduce_symmetry: bool = True) -> None:
        if engine not in ENGINES:
            raise ProbeplanError(f"unknown Fast Downward engine {engine!r} (known: {', '.join(ENGINES)})")
        self.engine = engine
        self.name = engine
        self.reduce_symmetry = reduce_symmetry

    def _solve(self, problem) -> tuple[list[Step] | None, str]:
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

    def plan(self, problem: PlanningProblem, feedback=None) -> PlanResult:
        """Plan with Fast Downward; ``feedback`` is ignored, as the compiled actions need no correction."""
        up_environment()   # imports unified-planning before the clock starts; turns its banner off
        start = time.perf_counter()
        if self.reduce_symmetry:
            rep_task, members = representative_task(problem.task)
            rep_domain = compile_domain(rep_task)
            up_problem = build_problem(rep_domain, describe_instance(rep_task, rep_domain))
        else:
            members = {}
            up_problem = build_problem(problem.domain, problem.instance)
        steps, status = self._solve(up_problem)
        details = {"engine": self.engine, "status": status, "symmetry_reduction": self.reduce_symmetry,
                   "problem_objects": len(up_problem.all_objects)}
        solved = steps is not None
        if not solved:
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


def _translate_beside_the_plan(engine) -> None:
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
