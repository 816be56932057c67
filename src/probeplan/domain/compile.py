"""The offline domain generator: a task's objects and the constraint set C → a :class:`Domain`.

Predicates come from the properties occurring in the task plus the domain's own
(in_bin, the hand, bent / folded / pushed). The actions are the primitives Ψ, each
with the preconditions its meaning needs, plus one precondition per active
constraint of C (:func:`probeplan.model.active_constraints`); a dropped constraint
leaves its precondition out and becomes a warning.
"""

from __future__ import annotations

from ..model import Primitive, ProbeplanError, Property, SceneObject, Task, active_constraints
from .schema import (
    DOMAIN_PREDICATES, ActionSchema, Domain, Fact, Precondition, Requires, SomeInBin, property_predicate,
)

P = Property

#: Property pairs no object can have at once. Rigid and plastic objects are never
#: deformed, and an object is bent or folded, not both (the optimal plan length
#: Σ 2 + [bendable or foldable] + [compressible] relies on that).
CONTRADICTIONS: tuple[tuple[Property, Property], ...] = (
    (P.RIGID, P.BENDABLE), (P.RIGID, P.FOLDABLE), (P.RIGID, P.COMPRESSIBLE), (P.RIGID, P.PLASTIC),
    (P.PLASTIC, P.BENDABLE), (P.PLASTIC, P.FOLDABLE), (P.PLASTIC, P.COMPRESSIBLE),
    (P.BENDABLE, P.FOLDABLE),
)


def check_properties(obj: SceneObject) -> None:
    """Refuse an object whose properties contradict each other."""
    for a, b in CONTRADICTIONS:
        if obj.has(a) and obj.has(b):
            raise ProbeplanError(f"object {obj.name}: properties {a.value} and {b.value} contradict each other")


def _f(pred: Property | str, positive: bool = True) -> Fact:
    return Fact(pred.value if isinstance(pred, Property) else pred, positive)


def _deform(primitive: Primitive, prop: Property, done: str, rules: set[int], present: set[Property],
            description: str) -> ActionSchema:
    """bend / fold: a deforming action done on the table, hand empty, before the object is placed."""
    pre = [
        Precondition(_f(prop)),
        Precondition(_f("handempty")),
        Precondition(_f("in_bin", False)),
        Precondition(_f(done, False)),   # once is enough; also keeps the search space finite
    ]
    if 5 in rules:
        pre.append(Precondition(_f(P.PLASTIC, False), rule=5))
    return ActionSchema(primitive, description, tuple(pre), (_f(done),), enabled=prop in present)


def compile_domain(task: Task) -> Domain:
    """The domain for ``task``: its predicates and the five actions, constrained by the active rules of C."""
    for o in task.objects:
        check_properties(o)
    present = set().union(*(o.properties for o in task.objects))
    kept, warnings = active_constraints(task.objects)
    rules = {c.number for c in kept}
    warnings = list(warnings)
    for o in task.objects:
        if not o.properties:
            warnings.append(f"object {o.name} has no known property; it is only picked and placed")

    properties = tuple(p for p in Property if p in present)
    predicates = tuple(property_predicate(p) for p in properties) + DOMAIN_PREDICATES

    pick = ActionSchema(
        Primitive.PICK, "Pick up an object that is not in the bin yet; the hand must be empty.",
        (Precondition(_f("handempty")), Precondition(_f("in_bin", False))),
        (_f("holding"), _f("handempty", False)),
    )

    place_pre = [Precondition(_f("holding"))]
    if 1 in rules:
        place_pre.append(Precondition(Requires(_f(P.PLASTIC), SomeInBin(P.COMPRESSIBLE.value)), rule=1))
    if 3 in rules:
        place_pre.append(Precondition(Requires(_f(P.BENDABLE), _f("is_bent")), rule=3))
    if 4 in rules:
        place_pre.append(Precondition(Requires(_f(P.FOLDABLE), _f("is_folded")), rule=4))
    place = ActionSchema(
        Primitive.PLACE, "Put the held object into the bin; the hand is empty afterwards.",
        tuple(place_pre), (_f("in_bin"), _f("holding", False), _f("handempty")),
    )

    bend = _deform(Primitive.BEND, P.BENDABLE, "is_bent", rules, present,
                   "Bend a bendable (1D) object lying outside the bin; the hand is empty before and after.")
    fold = _deform(Primitive.FOLD, P.FOLDABLE, "is_folded", rules, present,
                   "Fold a foldable (2D) object lying outside the bin; the hand is empty before and after.")

    push_pre = [
        Precondition(_f(P.COMPRESSIBLE)),
        Precondition(_f("handempty")),
        Precondition(_f("is_pushed", False)),
    ]
    if 2 in rules:
        push_pre.insert(1, Precondition(_f("in_bin"), rule=2))
    if 5 in rules:
        push_pre.append(Precondition(_f(P.PLASTIC, False), rule=5))
    push = ActionSchema(
        Primitive.PUSH, "Press a compressible (3D) object down inside the bin; the hand is empty before and after.",
        tuple(push_pre), (_f("is_pushed"),), enabled=P.COMPRESSIBLE in present,
    )

    return Domain(properties, predicates, (pick, place, bend, fold, push), tuple(sorted(rules)), warnings)
