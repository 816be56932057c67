"""Render a :class:`Domain` with an instance as a unified-planning ``Problem``, and write it as PDDL.

unified-planning is imported here, lazily by callers, so that the rest of the
package (and ``probeplan --help``) does not pay for it.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Mapping, Protocol, Sequence

from ..fileio import write_atomically
from ..model import ProbeplanError, SceneObject
from .schema import Condition, Domain, Fact, Requires, SomeInBin

PROBLEM_NAME = "bin_packing"
OBJECT_TYPE = "obj"


class _GoalRow(Protocol):
    @property
    def name(self) -> str: ...
    @property
    def states(self) -> Mapping[str, bool | None]: ...


class _Goal(Protocol):
    @property
    def rows(self) -> Sequence[_GoalRow]: ...


class InstanceLike(Protocol):
    """What :func:`build_problem` reads of an instance (``probeplan.instance.Instance``, a layer above)."""

    @property
    def objects(self) -> Sequence[SceneObject]: ...
    @property
    def initial(self) -> Mapping[str, Mapping[str, bool]]: ...
    @property
    def goal(self) -> _Goal: ...


def up_environment() -> Any:
    """unified-planning's global environment, with its engine credit banner switched off."""
    from unified_planning.shortcuts import get_environment

    env = get_environment()
    env.credits_stream = None
    return env


def build_problem(domain: Domain, instance: InstanceLike) -> Any:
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

    def fact(f: Fact, o: Any) -> Any:
        fl = fluents[f.predicate]
        expr = fl(o) if domain_pred[f.predicate].of_object else fl()
        return expr if f.positive else Not(expr)

    def cond(c: Condition, o: Any) -> Any:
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
        for pred, wanted in row.states.items():
            if wanted is None:
                continue
            g = fluents[pred](objects[row.name])
            problem.add_goal(g if wanted else Not(g))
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


# ------------------------------------------------------------------------------------------------ PDDL text

#: Names the PDDL text uses for itself; an object may not take one of them.
_RESERVED = {"obj", "o", "other", PROBLEM_NAME, f"{PROBLEM_NAME}-domain", f"{PROBLEM_NAME}-problem", "total-cost",
             "define", "domain", "requirements", "types", "constants", "predicates", "problem", "either", "number",
             "action", "parameters", "precondition", "effect", "and", "forall", "or", "not", "imply", "exists",
             "increase", "decrease", "objects", "init", "goal", "when", "metric", "minimize", "maximize",
             "object", "strips", "typing", "equality", "goal0", "reach_goal0"}
_PLAIN_NAME = re.compile(r"[a-z][a-z0-9_]*")


def pddl_object_names(domain: Domain, instance: InstanceLike) -> dict[str, str] | None:
    """Each object's PDDL name (its name in lower case), or None when some name would need renaming.

    unified-planning's writer renames a name that is not a plain lower-case identifier, or that clashes with
    another; :func:`render_pddl` handles only the plain case and leaves the others to that writer.
    """
    taken = _RESERVED | {p.name for p in domain.predicates} | {a.name for a in domain.actions}
    names: dict[str, str] = {}
    for o in instance.objects:
        low = o.name.lower()
        if not _PLAIN_NAME.fullmatch(low) or low in taken or low in names.values():
            return None
        names[o.name] = low
    return names


def render_pddl(domain: Domain, instance: InstanceLike, goal_action: bool = False) -> tuple[str, str] | None:
    """(domain, problem) PDDL text, exactly as unified-planning's writer prints :func:`build_problem`'s problem.

    Written here so that planning and writing the PDDL need not load unified-planning (about a second of
    imports); the tests compare both texts with that writer's over many tasks. None when an object name is not
    plain (see :func:`pddl_object_names`): :func:`pddl_texts` then asks unified-planning.

    ``goal_action`` renders the form up-fast-downward hands its optimal engine: the goal becomes the
    precondition of one more action, ``reach_goal0``, which sets a new atom ``goal0``, the only goal left
    (the objects it names become constants of the domain).
    """
    names = pddl_object_names(domain, instance)
    if names is None:
        return None
    preds = {p.name: p for p in domain.predicates}
    kinds: set[str] = set()

    def fact(f: Fact, o: str) -> str:
        atom = f"({f.predicate} {o})" if preds[f.predicate].of_object else f"({f.predicate})"
        if f.positive:
            return atom
        kinds.add("negative")
        return f"(not {atom})"

    def cond(c: Condition, o: str) -> str:
        if isinstance(c, Fact):
            return fact(c, o)
        if isinstance(c, SomeInBin):
            kinds.update(("existential",))
            return f"(exists (?other - obj)\n (and (in_bin ?other) ({c.prop} ?other)))"
        if isinstance(c, Requires):
            kinds.add("disjunctive")
            return f"(or {fact(c.when.negated(), o)} {cond(c.then, o)})"
        raise TypeError(f"unknown condition {c!r}")

    actions: list[str] = []
    for schema in domain.actions:
        if not schema.enabled:
            continue
        pre: list[str] = []
        for p in schema.preconditions:
            text = cond(p.condition, "?o")
            if text not in pre:                 # the writer's problem keeps one copy of a repeated condition
                pre.append(text)
        effects = " ".join(fact(e, "?o") for e in schema.effects)
        actions.append(f" (:action {schema.name}\n  :parameters ( ?o - obj)\n  :precondition (and {' '.join(pre)})\n"
                       f"  :effect (and {effects} (increase (total-cost) 1)))\n")

    init: list[str] = []
    for so in instance.objects:
        for prop in so.properties:
            init.append(f"({prop.value} {names[so.name]})")
        for pred, value in instance.initial[so.name].items():
            if value:
                init.append(f"({pred} {names[so.name]})")
    init.append("(handempty)")
    goals: list[str] = []
    for row in instance.goal.rows:
        for pred, wanted in row.states.items():
            if wanted is None:
                continue
            atom = f"({pred} {names[row.name]})"
            if not wanted:
                kinds.add("negative")
            text = atom if wanted else f"(not {atom})"
            if text not in goals:
                goals.append(text)

    constants = ""
    objects_line = f"\n   {' '.join(names[o.name] for o in instance.objects)} - obj"
    goal_atoms = goals
    extra_predicate = ""
    if goal_action:
        named = [names[o.name] for o in instance.objects if any(g.rstrip(")").endswith(" " + names[o.name])
                                                                for g in goals)]
        constants = f" (:constants\n   {' '.join(named)} - obj\n )\n" if named else ""
        rest = [names[o.name] for o in instance.objects if names[o.name] not in named]
        objects_line = f"\n   {' '.join(rest)} - obj" if rest else ""
        actions.append(f" (:action reach_goal0\n  :parameters ()\n  :precondition (and {' '.join(goals)})\n"
                       f"  :effect (and (goal0) (increase (total-cost) 1)))\n")
        goal_atoms = ["(goal0)"]
        extra_predicate = "\n             (goal0)"

    requirements = " :strips :typing"
    for kind, word in (("negative", " :negative-preconditions"), ("disjunctive", " :disjunctive-preconditions"),
                       ("existential", " :existential-preconditions")):
        if kind in kinds:
            requirements += word
    requirements += " :action-costs"
    predicates = "\n             ".join(f"({p.name} ?o - obj)" if p.of_object else f"({p.name})"
                                        for p in domain.predicates)
    domain_text = (f"(define (domain {PROBLEM_NAME}-domain)\n (:requirements{requirements})\n (:types obj)\n"
                   f"{constants} (:predicates \n             {predicates}{extra_predicate}\n )\n"
                   f" (:functions \n             (total-cost)\n )\n" + "".join(actions) + ")\n")
    init_text = "".join(f"\n              {i}" for i in init)
    goal_text = "\n           ".join(goal_atoms)
    problem_text = (f"(define (problem {PROBLEM_NAME}-problem)\n (:domain {PROBLEM_NAME}-domain)\n (:objects"
                    f"{objects_line}\n )\n"
                    f" (:init{init_text}\n              (= (total-cost) 0)\n )\n"
                    f" (:goal (and \n           {goal_text}\n        )\n )\n (:metric minimize (total-cost))\n)\n")
    return domain_text, problem_text


def pddl_for(domain: Domain, instance: InstanceLike) -> tuple[str, str]:
    """(domain, problem) PDDL text: :func:`render_pddl`'s, or unified-planning's writer's when names need renaming."""
    texts = render_pddl(domain, instance)
    return texts if texts is not None else pddl_texts(build_problem(domain, instance))
