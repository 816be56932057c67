"""The one data model every stage of the pipeline speaks.

Perception produces :class:`SceneObject` values without properties, the reasoner
fills their properties in, the domain generator and the instance descriptor read
them, and the planner and validator work on a :class:`Task` built from them.
Nothing here knows how a value was produced (offline code, a language model or a
human); that is recorded separately as provenance.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Iterable


class ProbeplanError(Exception):
    """An error a user can act on: the CLI prints its message on one line and exits non-zero."""


class StageFailed(ProbeplanError):
    """A language-model stage could not go on (its backend failed, its replay cassette ran out, or, as
    :class:`NoUsableAnswer`, no answer could be used); ``stage`` is the stable stage name. A run that meets
    one writes its run JSON with ``status: failed`` and exits 4."""

    def __init__(self, stage: str, message: str) -> None:
        super().__init__(message)
        self.stage = stage


class NoUsableAnswer(StageFailed):
    """A language-model stage gave up: none of the model's answers (after its corrections) could be used.

    That is the method failing, not the program: the benchmarks score it as a wrong answer. Callers tell it
    apart by its type, never by its message.
    """


class Property(str, Enum):
    """The five physical properties of the bin-packing domain (paper Sec. 4.1.2).

    The meanings are the ones the domain needs, which is about *reversibility*
    rather than material science: paper that keeps a crease is plastic, not
    foldable, and clay that stays squashed is plastic, not compressible.
    """

    RIGID = "is_rigid"
    BENDABLE = "is_bendable"
    FOLDABLE = "is_foldable"
    COMPRESSIBLE = "is_compressible"
    PLASTIC = "is_plastic"

    @property
    def word(self) -> str:
        """The plain adjective, e.g. ``"foldable"``."""
        return self.value.removeprefix("is_")

    @classmethod
    def parse(cls, text: str) -> "Property":
        """Accept ``is_plastic``, ``plastic``, ``Plastic``, ``'is_plastic'`` and the like."""
        key = text.strip().strip("`'\" ").lower().replace("-", "_").replace(" ", "_")
        key = key if key.startswith("is_") else f"is_{key}"
        for prop in cls:
            if prop.value == key:
                return prop
        raise ProbeplanError(f"unknown property {text!r} (expected one of: {', '.join(p.value for p in cls)})")


#: Our own wording of each property, used in prompts, reports and the README.
PROPERTY_MEANINGS: dict[Property, str] = {
    Property.RIGID: "keeps its shape under the robot's action; it neither bends, folds nor compresses",
    Property.BENDABLE: "a 1D object that flexes under the action and straightens again afterwards",
    Property.FOLDABLE: "a 2D object that folds under the action and lies flat again afterwards",
    Property.COMPRESSIBLE: "a 3D object that squeezes into a smaller volume and springs back afterwards",
    Property.PLASTIC: "deforms under the action and keeps the new shape after the robot lets go",
}


class Dimension(str, Enum):
    """How many extents of an object matter (paper appendix B)."""

    D1 = "1D"
    D2 = "2D"
    D3 = "3D"

    @classmethod
    def parse(cls, text: str) -> "Dimension":
        key = text.strip().upper()
        for dim in cls:
            if dim.value == key:
                return dim
        raise ProbeplanError(f"unknown dimension {text!r} (expected 1D, 2D or 3D)")


#: The shape vocabulary per dimension (paper appendix B).
SHAPES: dict[Dimension, tuple[str, ...]] = {
    Dimension.D1: ("line",),
    Dimension.D2: ("circle", "rectangle", "triangle", "polygon", "loop"),
    Dimension.D3: ("sphere", "cube", "cuboid", "pyramid", "cylinder", "cone", "polyhedron"),
}

#: Which deforming property a non-rigid, non-plastic object of each dimension has.
ELASTIC_PROPERTY: dict[Dimension, Property] = {
    Dimension.D1: Property.BENDABLE,
    Dimension.D2: Property.FOLDABLE,
    Dimension.D3: Property.COMPRESSIBLE,
}


def possible_properties(dim: Dimension) -> tuple[Property, ...]:
    """What an object of this dimension can be: rigid, the dimension's elastic property, or plastic."""
    return (Property.RIGID, ELASTIC_PROPERTY[dim], Property.PLASTIC)


class Primitive(str, Enum):
    """The task-planning action primitives Ψ (paper Sec. 4.2)."""

    PICK = "pick"
    PLACE = "place"
    BEND = "bend"
    FOLD = "fold"
    PUSH = "push"


class Source(str, Enum):
    """Where a run took an object's property from."""

    KB = "kb"                  # the knowledge base (trusted or confirmed by a check)
    PROBED = "probed"          # decided from the robot's probe in this run
    UNKNOWN = "unknown"        # every probe failed: planned with the conservative assumption, not stored

    def __str__(self) -> str:
        return self.value


class KbStatus(str, Enum):
    """What became of an object's knowledge-base lookup (docs/knowledge.md)."""

    TRUSTED = "trusted"            # a name hit used as stored
    CONFIRMED = "confirmed"        # a name hit the robot's check agreed with
    CONTRADICTED = "contradicted"  # a name hit the check disagreed with: a look-alike, decided afresh
    PROBED = "probed"              # no usable hit: probed and learned
    UNKNOWN = "unknown"            # could not be probed: nothing used from K, nothing stored

    def __str__(self) -> str:
        return self.value


class ProbeAction(str, Enum):
    """The deforming probing actions, one per dimension (paper Sec. 4.1.2); each is followed by recover."""

    BEND = "bend"
    FOLD = "fold"
    PUSH = "push"

    @classmethod
    def for_dimension(cls, dim: Dimension) -> "ProbeAction":
        return {Dimension.D1: cls.BEND, Dimension.D2: cls.FOLD, Dimension.D3: cls.PUSH}[dim]


_NAME_RE = re.compile(r"^(?P<color>[a-z]+)_(?P<dim>[123]D)_(?P<shape>[a-z]+)(?:_(?P<dup>\d+))?$")


@dataclass(frozen=True, order=True)
class ObjectName:
    """A name of the form ``color_dimension_shape`` with an optional ``_N`` duplicate suffix."""

    color: str
    dimension: Dimension
    shape: str
    duplicate: int = 1

    @classmethod
    def parse(cls, text: str) -> "ObjectName":
        m = _NAME_RE.match(text.strip())
        if not m:
            raise ProbeplanError(f"malformed object name {text!r} (expected color_dimension_shape, e.g. red_3D_cuboid)")
        dim = Dimension(m["dim"])
        shape = m["shape"]
        if shape not in SHAPES[dim]:
            raise ProbeplanError(
                f"object name {text!r}: shape {shape!r} is not a {dim.value} shape ({', '.join(SHAPES[dim])})"
            )
        return cls(m["color"], dim, shape, int(m["dup"] or 1))

    @property
    def base(self) -> str:
        """The name without its duplicate suffix: what the knowledge base is keyed by."""
        return f"{self.color}_{self.dimension.value}_{self.shape}"

    def __str__(self) -> str:
        return self.base if self.duplicate == 1 else f"{self.base}_{self.duplicate}"


def disambiguate(names: Iterable[str]) -> list[str]:
    """Give repeated names the suffixes ``_2``, ``_3`` … in order of appearance (paper appendix A.1)."""
    seen: dict[str, int] = {}
    out = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name}_{seen[name]}")
    return out


@dataclass
class SceneObject:
    """An object of the scene as every stage sees it.

    ``properties`` is empty until the property reasoner has decided it.
    """

    name: str
    properties: frozenset[Property] = frozenset()

    def __post_init__(self) -> None:
        self._parsed = ObjectName.parse(self.name)
        self.properties = frozenset(self.properties)

    @property
    def color(self) -> str:
        return self._parsed.color

    @property
    def dimension(self) -> Dimension:
        return self._parsed.dimension

    @property
    def shape(self) -> str:
        return self._parsed.shape

    @property
    def base_name(self) -> str:
        return self._parsed.base

    @property
    def shape_field(self) -> str:
        """The paper's ``shape`` field of an object: dimension and shape, e.g. ``3D_cuboid``."""
        return f"{self.dimension.value}_{self.shape}"

    def has(self, prop: Property) -> bool:
        return prop in self.properties

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "properties": sorted(p.value for p in self.properties)}


@dataclass(frozen=True)
class Constraint:
    """One rule of the constraint set C (paper Sec. 4.2), as data.

    ``requires`` names the properties the rule talks about: when no object of
    the instance has any of them, the rule is dropped (as the paper's action
    generator is told to ignore constraints whose predicate is absent).
    """

    number: int
    text: str
    requires: frozenset[Property]


#: The constraint set C, in our own words, numbered as in the paper.
CONSTRAINTS: tuple[Constraint, ...] = (
    Constraint(1, "A plastic object may be placed only once a compressible object is already in the bin; "
                  "other objects may be placed at any time.",
               frozenset({Property.PLASTIC, Property.COMPRESSIBLE})),
    Constraint(2, "Every compressible object is pushed down after it has been placed in the bin.",
               frozenset({Property.COMPRESSIBLE})),
    Constraint(3, "Every bendable object is bent before it is placed in the bin.",
               frozenset({Property.BENDABLE})),
    Constraint(4, "Every foldable object is folded before it is placed in the bin.",
               frozenset({Property.FOLDABLE})),
    Constraint(5, "A plastic object is never bent, folded or pushed.",
               frozenset({Property.PLASTIC})),
)


def active_constraints(objects: Iterable[SceneObject]) -> tuple[list[Constraint], list[str]]:
    """The constraints that apply to these objects, and a warning for each one dropped.

    A rule applies only when every property it names occurs. Rule 1 names two:
    with a plastic object but no compressible one it could never be satisfied,
    and the paper drops it (instances 1, 9, 18, 31, 36).
    """
    present = set().union(*(o.properties for o in objects))
    kept, warnings = [], []
    for c in CONSTRAINTS:
        if c.requires <= present:
            kept.append(c)
        else:
            missing = sorted(p.word for p in c.requires - present)
            # the rule is quoted, so a reader need not look up what "constraint 4" says
            warnings.append(f"constraint {c.number} dropped: no {' or '.join(missing)} object in the instance "
                            f"(the rule: “{c.text}”)")
    return kept, warnings


DEFAULT_INSTRUCTION = "Pack all the objects."


@dataclass
class Task:
    """What the planning half of the pipeline works on: objects with properties and an instruction."""

    objects: list[SceneObject]
    instruction: str = DEFAULT_INSTRUCTION

    def __post_init__(self) -> None:
        counts = Counter(o.name for o in self.objects)
        dupes = sorted(n for n, k in counts.items() if k > 1)
        if dupes:
            raise ProbeplanError(f"duplicate object name(s) in the task: {', '.join(dupes)}")
        if not self.objects:
            raise ProbeplanError("the task has no objects")

    def to_dict(self) -> dict[str, Any]:
        return {"instruction": self.instruction, "objects": [o.to_dict() for o in self.objects]}


@dataclass(frozen=True)
class Step:
    """One grounded action of a plan, e.g. ``bend black_1D_line``."""

    action: Primitive
    obj: str

    def __str__(self) -> str:
        return f"{self.action.value} {self.obj}"

    @classmethod
    def parse(cls, text: str) -> "Step":
        parts = text.split()
        if len(parts) != 2:
            raise ProbeplanError(f"malformed plan step {text!r} (expected '<action> <object>')")
        try:
            action = Primitive(parts[0].lower())
        except ValueError:
            raise ProbeplanError(f"unknown action {parts[0]!r} in plan step {text!r}") from None
        return cls(action, parts[1])


@dataclass
class Plan:
    steps: list[Step] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.steps)

    def lines(self) -> list[str]:
        return [str(s) for s in self.steps]


def optimal_plan_length(objects: Iterable[SceneObject]) -> int:
    """Σ over objects of 2 (pick, place) + 1 if bent or folded + 1 if pushed."""
    total = 0
    for o in objects:
        total += 2
        total += int(o.has(Property.BENDABLE) or o.has(Property.FOLDABLE))
        total += int(o.has(Property.COMPRESSIBLE))
    return total
