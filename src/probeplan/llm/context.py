"""Prompt fields built from the data model: definitions D, object lists, constraints and primitives.

Everything a prompt says about the domain comes from here, so the prompts and
the offline stages cannot drift apart: shapes from ``model.SHAPES``, property
meanings from ``model.PROPERTY_MEANINGS``, rules from ``model.CONSTRAINTS``.
"""

from __future__ import annotations

from typing import Sequence

from ..model import (
    PROPERTY_MEANINGS, SHAPES, Dimension, Primitive, Property, SceneObject, active_constraints,
)
from .templates import definitions


def dimension_definitions() -> str:
    d = definitions()["dimensions"]
    return "\n".join(f"- {dim.value}: {d[dim.value]}" for dim in Dimension)


def shape_definitions() -> str:
    d = definitions()["shapes"]
    out = []
    for dim in Dimension:
        out.append(f"{dim.value} shapes:")
        out.extend(f"- {shape}: {d[dim.value][shape]}" for shape in SHAPES[dim])
    return "\n".join(out)


def property_definitions() -> str:
    return "\n".join(f"- {p.value}: {PROPERTY_MEANINGS[p]}" for p in Property)


def irreversibility_note() -> str:
    d = definitions()
    return d["irreversibility"].strip() + "\n" + "\n".join(f"- {e}" for e in d["irreversibility_examples"])


def primitive_definitions() -> str:
    d = definitions()["primitives"]
    return "\n".join(f"- {p.value}: {d[p.value]}" for p in Primitive)


def quoted_list(props: Sequence[Property]) -> str:
    return ", ".join(f"'{p.value}'" for p in props)


def object_predicate_lines(objects: Sequence[SceneObject]) -> str:
    """``0: name='white_3D_cuboid', predicates=['is_rigid']`` per object."""
    return "\n".join(f"{i}: name='{o.name}', predicates={sorted(p.value for p in o.properties)}"
                     for i, o in enumerate(objects))


def object_records(objects: Sequence[SceneObject]) -> str:
    """One record per object with name, shape, color, predicates and where it starts."""
    lines = []
    for i, o in enumerate(objects):
        preds = sorted(p.value for p in o.properties)
        lines.append(f"{i}: {{'name': '{o.name}', 'shape': '{o.shape_field}', 'color': '{o.color}', "
                     f"'predicates': {preds}, 'init_pose': 'out_box'}}")
    return "\n".join(lines)


def present_properties(objects: Sequence[SceneObject]) -> list[Property]:
    present = set().union(*(o.properties for o in objects)) if objects else set()
    return [p for p in Property if p in present]


def constraint_lines(objects: Sequence[SceneObject]) -> str:
    """The rules that apply to these objects, numbered as in the paper, and which were dropped and why."""
    kept, dropped = active_constraints(objects)
    lines = [f"{c.number}: {c.text}" for c in kept] or ["(no rule applies to these objects)"]
    if dropped:
        lines.append("Rules left out because no object has the property they talk about: "
                     + "; ".join(w.removeprefix("constraint ") for w in dropped) + ".")
    return "\n".join(lines)
