"""The offline instance descriptor: initial state and goal state of a task.

Initially every object is out of the bin and untouched, and the hand is empty.
The goal comes from the instruction; offline only the packing instruction is
understood: every object in the bin and, by rule 2, every compressible object
pushed down.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..domain.schema import Domain, PredicateKind
from ..model import ProbeplanError, Property, SceneObject, Task
from .goal_table import GoalRow, GoalTable

#: The comment that opens the initial state in a paper-style script (other stages find the state by it).
INIT_HEADER = "# Object Initial State"

_PACK_ALL = re.compile(r"^(please )?pack (all|every)( of)?( the)? (objects?|items?|things)( in(to)? the (box|bin))?$")


def is_pack_all(instruction: str) -> bool:
    """Whether the instruction asks to pack every object (punctuation and case do not matter)."""
    text = re.sub(r"[^a-z ]+", " ", instruction.lower())
    return bool(_PACK_ALL.match(" ".join(text.split())))


@dataclass
class Instance:
    """S_init and S_goal for one task under one domain."""

    objects: list[SceneObject]
    initial: dict[str, dict[str, bool]]     # name → state predicate → value (properties live on the objects)
    goal: GoalTable
    domain: Domain

    def variable(self, name: str) -> str:
        """The Python variable the initial-state code binds the object to."""
        return f"object{self.index(name)}"

    def __post_init__(self) -> None:
        self._index = {o.name: i for i, o in enumerate(self.objects)}

    def index(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise ProbeplanError(f"unknown object {name!r} in this instance") from None

    def initial_state_python(self) -> str:
        """The objects as paper-style ``Object(...)`` instantiations."""
        props = [p for p in self.domain.predicates if p.kind is PredicateKind.PROPERTY]
        lines = [INIT_HEADER]
        for i, o in enumerate(self.objects):
            fields = [f"index={i}", f'name="{o.name}"', f'color="{o.color}"',
                      f'shape="{o.shape_field}"', 'object_type="obj"']
            # in_bin is always spelled out; the other states only when they differ from their default, False
            fields += [f"{pred}={value}" for pred, value in self.initial[o.name].items()
                       if pred == "in_bin" or value]
            fields += [f"{p.name}={Property(p.name) in o.properties}" for p in props]
            lines.append(f"object{i} = Object({', '.join(fields)})")
        return "\n".join(lines) + "\n"

    def goal_markdown(self) -> str:
        return self.goal.to_markdown()


def describe_instance(task: Task, domain: Domain) -> Instance:
    """Initial state (all out of the bin) and the goal the instruction asks for."""
    if not is_pack_all(task.instruction):
        raise ProbeplanError(
            f"instruction {task.instruction!r} is not understood offline (expected 'Pack all the objects.')")
    state_preds = [p.name for p in domain.state_predicates]
    initial = {o.name: {"in_bin": False} | {p: False for p in state_preds if p != "in_bin"}
               for o in task.objects}
    predicates = ["in_bin"]
    push_goal = 2 in domain.constraints
    if push_goal:
        predicates.append("is_pushed")
    rows = []
    for i, o in enumerate(task.objects):
        states: dict[str, bool | None] = {"in_bin": True}
        if push_goal:
            states["is_pushed"] = True if o.has(Property.COMPRESSIBLE) else None
        rows.append(GoalRow(i, o.name, states))
    return Instance(list(task.objects), initial, GoalTable(predicates, rows), domain)
