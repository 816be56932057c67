"""Render a :class:`Domain` with an instance as a unified-planning ``Problem``, and write it as PDDL.

unified-planning is imported here, lazily by callers, so that the rest of the
package (and ``probeplan --help``) does not pay for it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..fileio import write_atomically
from ..model import ProbeplanError
from .schema import Condition, Domain, Fact, Requires, SomeInBin

if TYPE_CHECKING:  # pragma: no cover
    from ..instance.describe import Instance

PROBLEM_NAME = "bin_packing"
OBJECT_TYPE = "obj"


def up_environment():
    """unified-planning's global environment, with its engine credit banner switched off."""
    from unified_planning.shortcuts import get_environment

    env = get_environment()
    env.credits_stream = None
    return env


def build_problem(domain: Domain, instance: "Instance") -> Any:
    """The unified-planning ``Problem`` for ``instance`` under ``domain``.

    Every predicate becomes a boolean fluent (defaulting to false); actions that no
    object could ever take are left out; the quality metric is plan length, so an
    optimal engine minimises the number of steps.
    """
    up_environment()
    from unified_planning.model.metrics import MinimizeSequentialPlanLength
    from unified_planning.shortcuts import (
        And, BoolType, Exists, Fluent, InstantaneousAction, Not, Object, Or, Problem, UserType, Variable,
    )

    obj_type = UserType(OBJECT_TYPE)
    fluents = {
        p.name: Fluent(p.name, BoolType(), o=obj_type) if p.of_object else Fluent(p.name, BoolType())
        for p in domain.predicates
    }

    def fact(f: Fact, o):
        fl = fluents[f.predicate]
        expr = fl(o) if domain_pred[f.predicate].of_object else fl()
        return expr if f.positive else Not(expr)

    def cond(c: Condition, o):
        if isinstance(c, Fact):
            return fact(c, o)
        if isinstance(c, SomeInBin):
            other = Variable("other", obj_type)
            return Exists(And(fluents["in_bin"](other), fluents[c.prop](other)), other)
        if isinstance(c, Requires):
            return Or(fact(c.when.negated(), o), cond(c.then, o))
        raise TypeError(f"unknown condition {c!r}")

    domain_pred = {p.name: p for p in domain.predicates}
    problem = Problem(PROBLEM_NAME)
    for fl in fluents.values():
        problem.add_fluent(fl, default_initial_value=False)
    for schema in domain.actions:
        if not schema.enabled:
            continue
        act = InstantaneousAction(schema.name, o=obj_type)
        o = act.parameter("o")
        for pre in schema.preconditions:
            act.add_precondition(cond(pre.condition, o))
        for eff in schema.effects:
            fl = fluents[eff.predicate]
            act.add_effect(fl(o) if domain_pred[eff.predicate].of_object else fl(), eff.positive)
        problem.add_action(act)

    objects = {}
    for so in instance.objects:
        objects[so.name] = Object(so.name, obj_type)
        problem.add_object(objects[so.name])
        for prop in so.properties:
            problem.set_initial_value(fluents[prop.value](objects[so.name]), True)
        for pred, value in instance.initial[so.name].items():
            if value:
                problem.set_initial_value(fluents[pred](objects[so.name]), True)
    problem.set_initial_value(fluents["handempty"](), True)
    for row in instance.goal.rows:
        for pred, value in row.states.items():
            if value is None:
                continue
            g = fluents[pred](objects[row.name])
            problem.add_goal(g if value else Not(g))
    problem.add_quality_metric(MinimizeSequentialPlanLength())
    return problem


def pddl_texts(problem: Any) -> tuple[str, str]:
    """(domain, problem) PDDL text of a unified-planning problem."""
    from unified_planning.io import PDDLWriter

    writer = PDDLWriter(problem)
    return writer.get_domain(), writer.get_problem()


def write_pddl(problem: Any, out_dir: Path) -> tuple[Path, Path]:
    """Write ``domain.pddl`` and ``problem.pddl`` into ``out_dir``; return their paths."""
    domain_text, problem_text = pddl_texts(problem)
    d, p = out_dir / "domain.pddl", out_dir / "problem.pddl"
    try:
        write_atomically(d, domain_text)
        write_atomically(p, problem_text)
    except OSError as e:
        raise ProbeplanError(f"cannot write PDDL to {out_dir}: {e.strerror or e}") from None
    return d, p
