"""Exact symmetry reduction: plan for one representative per property class, then expand.

Objects with the same set of properties are interchangeable in this domain: no
action or goal mentions an object's name, colour or shape, and the only condition
linking two objects, rule 1's "some compressible object is in the bin", is
existential. So a task with many objects is solved by planning for one
representative of each property class and replaying each representative's steps
for every member of its class.

Replaying is done per *block*. A segment is a stretch of the plan that starts
and ends with an empty hand: ``pick r; place r`` (nothing can come between them,
since every other action needs an empty hand) or a single ``bend`` / ``fold`` /
``push``; a block is a maximal run of consecutive segments on the same
representative r. A block of r becomes the same block for each member of r's
class, one member after the other.

Why the result is a valid plan, by induction over the blocks: at each block
boundary every member of a class is in its representative's state. Inside the
block replayed for member m, m goes through exactly r's states, so every
condition on the acted-on object holds as it did for r. The one condition on
other objects, "some compressible object is in the bin", is existential and
monotone (nothing ever leaves the bin): if its witness in the representative
plan was r itself, m is now in the same state; if it was another representative
x, x's state does not change during r's block, so x (and its whole class) is
already in that state. The goal is a conjunction over objects of per-object
states, so it holds at the end. The expanded plan has |class| × (the
representative's steps) steps per class; see docs/planning.md for why that is
optimal.
"""

from __future__ import annotations

from ..model import Plan, Primitive, ProbeplanError, Property, SceneObject, Step, Task


def property_classes(task: Task) -> list[list[SceneObject]]:
    """Objects grouped by their property set, classes and members in task order."""
    groups: dict[frozenset[Property], list[SceneObject]] = {}
    for o in task.objects:
        groups.setdefault(o.properties, []).append(o)
    return list(groups.values())


def representative_task(task: Task) -> tuple[Task, dict[str, list[str]]]:
    """The task with one object per property class, and each representative's class (itself first)."""
    classes = property_classes(task)
    reps = [c[0] for c in classes]
    members = {c[0].name: [o.name for o in c] for c in classes}
    return Task(reps, task.instruction), members


def segments(plan: Plan) -> list[list[Step]]:
    """Split a plan into hand-empty-to-hand-empty segments."""
    out: list[list[Step]] = []
    steps = plan.steps
    i = 0
    while i < len(steps):
        s = steps[i]
        if s.action is Primitive.PICK:
            if i + 1 >= len(steps) or steps[i + 1] != Step(Primitive.PLACE, s.obj):
                raise ProbeplanError(f"cannot expand the plan: '{s}' is not directly followed by 'place {s.obj}'")
            out.append([s, steps[i + 1]])
            i += 2
        else:
            out.append([s])
            i += 1
    return out


def blocks(plan: Plan) -> list[list[Step]]:
    """Maximal runs of consecutive segments acting on the same object."""
    out: list[list[Step]] = []
    for seg in segments(plan):
        if out and out[-1][0].obj == seg[0].obj:
            out[-1].extend(seg)
        else:
            out.append(list(seg))
    return out


def expand_plan(plan: Plan, members: dict[str, list[str]]) -> Plan:
    """Replay each representative's blocks for every member of its class."""
    expanded: list[Step] = []
    for block in blocks(plan):
        rep = block[0].obj
        for name in members.get(rep, [rep]):
            expanded.extend(Step(s.action, name) for s in block)
    return Plan(expanded)
