"""The planning domain as data: predicates and lifted action schemas.

A :class:`Domain` is what the domain generator produces and what both renderings
(the paper-style Python and PDDL through unified-planning) read. Conditions are a
deliberately small vocabulary, just wide enough for the constraint set C:

- :class:`Fact`: a predicate of the action's object (``in_bin(o)``) or of the robot
  (``handempty``), possibly negated;
- :class:`SomeInBin`: some object with a given property is already in the bin
  (rule 1 needs "a compressible object is in the bin");
- :class:`Requires`: "if this fact holds of the object, then that condition must hold"
  (rules 1, 3 and 4 are all of this form).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Union

from ..model import PROPERTY_MEANINGS, Primitive, Property


class PredicateKind(str, Enum):
    PROPERTY = "property"   # a static physical property of an object (is_bendable, …)
    STATE = "state"         # a changing state of an object (in_bin, is_bent, …)
    ROBOT = "robot"         # the robot's hand (handempty, holding)


@dataclass(frozen=True)
class Predicate:
    name: str
    kind: PredicateKind
    of_object: bool          # False: a nullary predicate of the robot
    meaning: str


# The domain's own predicates, besides one predicate per physical property.
IN_BIN = Predicate("in_bin", PredicateKind.STATE, True, "the object is inside the bin")
IS_BENT = Predicate("is_bent", PredicateKind.STATE, True, "the object has been bent")
IS_FOLDED = Predicate("is_folded", PredicateKind.STATE, True, "the object has been folded")
IS_PUSHED = Predicate("is_pushed", PredicateKind.STATE, True, "the object has been pushed down in the bin")
HANDEMPTY = Predicate("handempty", PredicateKind.ROBOT, False, "the robot holds nothing")
HOLDING = Predicate("holding", PredicateKind.ROBOT, True, "the robot holds this object")

DOMAIN_PREDICATES: tuple[Predicate, ...] = (IN_BIN, IS_BENT, IS_FOLDED, IS_PUSHED, HANDEMPTY, HOLDING)


def property_predicate(prop: Property) -> Predicate:
    return Predicate(prop.value, PredicateKind.PROPERTY, True, PROPERTY_MEANINGS[prop])


@dataclass(frozen=True)
class Fact:
    """``predicate(o)`` (or ``predicate`` for the robot), true or, with ``positive=False``, false."""

    predicate: str
    positive: bool = True

    def negated(self) -> "Fact":
        return Fact(self.predicate, not self.positive)

    def __str__(self) -> str:
        return self.predicate if self.positive else f"not {self.predicate}"


@dataclass(frozen=True)
class SomeInBin:
    """Some object having ``prop`` is already in the bin."""

    prop: str

    def __str__(self) -> str:
        return f"some {self.prop} object in the bin"


@dataclass(frozen=True)
class Requires:
    """If ``when`` holds of the object, ``then`` must hold too (``not when or then``)."""

    when: Fact
    then: Union[Fact, SomeInBin]

    def __str__(self) -> str:
        return f"if {self.when} then {self.then}"


Condition = Union[Fact, SomeInBin, Requires]


@dataclass(frozen=True)
class Precondition:
    """One precondition, with the constraint it comes from (``None``: the action's own meaning)."""

    condition: Condition
    rule: int | None = None


@dataclass(frozen=True)
class ActionSchema:
    """A lifted action with one parameter, the object acted on.

    ``enabled`` is False when no object of the instance can ever take the action
    (bend with no bendable object): the Python rendering then reports every call
    as impossible, and the PDDL rendering leaves the action out.
    """

    primitive: Primitive
    description: str
    preconditions: tuple[Precondition, ...]
    effects: tuple[Fact, ...]
    enabled: bool = True

    @property
    def name(self) -> str:
        return self.primitive.value


@dataclass
class Domain:
    """Predicates and actions for one task, plus the constraints kept and dropped."""

    properties: tuple[Property, ...]            # the physical properties occurring, in canonical order
    predicates: tuple[Predicate, ...]
    actions: tuple[ActionSchema, ...]
    constraints: tuple[int, ...]                # numbers of the constraints compiled in
    warnings: list[str] = field(default_factory=list)

    def action(self, primitive: Primitive | str) -> ActionSchema:
        key = primitive.value if isinstance(primitive, Primitive) else primitive
        for a in self.actions:
            if a.name == key:
                return a
        raise KeyError(key)

    @property
    def state_predicates(self) -> tuple[Predicate, ...]:
        return tuple(p for p in self.predicates if p.kind is PredicateKind.STATE)
