"""The paper-style planning script, and the checks each generated part must pass.

The script has four parts, in this order::

    from dataclasses import dataclass
    @dataclass class Object … / @dataclass class Box …     (predicate generator)
    class Action: … pick/place/bend/fold/push …             (action generator)
    # Object Initial State
    object0 = Object(…) …                                   (initial state descriptor)
    if __name__ == "__main__": …                            (task planner)

The checks are structural (the part parses, defines what the next part needs,
names every object): whether the plan obeys the rules is for the validator,
which runs the script.
"""

from __future__ import annotations

import ast
import textwrap
from dataclasses import dataclass
from typing import Sequence

from ..domain.python_render import ACTION_CLASS_HEADER
from ..instance.describe import INIT_HEADER
from ..model import Primitive, Property, SceneObject
from .parsing import ParseFailure, main_block, source_of

BASE_FIELDS = ("index", "name", "color", "shape", "object_type", "in_bin")
ACTION_METHODS = tuple(p.value for p in Primitive)
ACTION_HELPERS = ("__init__", "state_handempty", "state_holding")

#: The part of class Action every answer must keep; used when a model answers with the methods only.
ACTION_SKELETON = ACTION_CLASS_HEADER


def _class(tree: ast.Module, name: str) -> ast.ClassDef | None:
    return next((n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == name), None)


def _parse(code: str, what: str) -> ast.Module:
    try:
        return ast.parse(code)
    except SyntaxError as e:
        raise ParseFailure(f"the {what} has a syntax error at line {e.lineno}: {e.msg}") from None


@dataclass(frozen=True)
class ObjectSchema:
    """The fields of the generated Object class; ``required`` are those without a default."""

    fields: tuple[str, ...]
    required: tuple[str, ...]


def object_schema(code: str) -> ObjectSchema:
    tree = _parse(code, "object classes")
    cls = _class(tree, "Object")
    if cls is None:
        raise ParseFailure("there is no class Object")
    fields, required = [], []
    for stmt in cls.body:
        if isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name):
            fields.append(stmt.target.id)
            if stmt.value is None:
                required.append(stmt.target.id)
    return ObjectSchema(tuple(fields), tuple(required))


def check_object_classes(code: str, objects: Sequence[SceneObject]) -> str:
    """The predicate generator's answer: dataclasses Object (base fields and one boolean per property
    present) and Box (with in_bin_objects). Returns the code, with the dataclass import ensured."""
    tree = _parse(code, "object classes")
    for name in ("Object", "Box"):
        cls = _class(tree, name)
        if cls is None:
            raise ParseFailure(f"there is no class {name}")
        if not any((isinstance(d, ast.Name) and d.id == "dataclass") or
                   (isinstance(d, ast.Attribute) and d.attr == "dataclass") or
                   (isinstance(d, ast.Call) and getattr(d.func, "id", getattr(d.func, "attr", "")) == "dataclass")
                   for d in cls.decorator_list):
            raise ParseFailure(f"class {name} must be a @dataclass")
    schema = object_schema(code)
    present = sorted({p.value for o in objects for p in o.properties})
    missing = [f for f in (*BASE_FIELDS, *present) if f not in schema.fields]
    if missing:
        raise ParseFailure(f"class Object lacks the field(s) {', '.join(missing)}")
    box = _class(tree, "Box")
    box_fields = [s.target.id for s in box.body if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)]
    if "in_bin_objects" not in box_fields:
        raise ParseFailure("class Box lacks the field in_bin_objects")
    kept = [source_of(code, n) for n in tree.body if isinstance(n, ast.ClassDef) and n.name in ("Object", "Box")]
    return "from dataclasses import dataclass\n\n\n" + "\n\n\n".join(kept)


def check_action_class(code: str) -> str:
    """The action generator's answer: class Action with the skeleton and the five primitive methods.

    A model that answers with the methods only gets them wrapped into the skeleton.
    """
    tree = _parse(code, "Action class")
    cls = _class(tree, "Action")
    if cls is None:
        methods = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
        if not all(m in methods for m in ACTION_METHODS):
            raise ParseFailure("there is no class Action with the methods " + ", ".join(ACTION_METHODS))
        body = "\n\n".join(textwrap.indent(source_of(code, methods[m]), "    ") for m in ACTION_METHODS)
        code = ACTION_SKELETON + "\n" + body
        tree = _parse(code, "Action class")
        cls = _class(tree, "Action")
    assert cls is not None
    defined = {n.name: n for n in cls.body if isinstance(n, ast.FunctionDef)}
    missing = [m for m in (*ACTION_HELPERS, *ACTION_METHODS) if m not in defined]
    if missing:
        raise ParseFailure(f"class Action lacks the method(s) {', '.join(missing)}")
    for m in ACTION_METHODS:
        args = [a.arg for a in defined[m].args.args]
        if len(args) != 3 or args[0] != "self":
            raise ParseFailure(f"Action.{m} must take (self, obj, box), not ({', '.join(args)})")
    return source_of(code, cls)


def _kwargs(call: ast.Call) -> dict[str, object]:
    out = {}
    for kw in call.keywords:
        if kw.arg is not None:
            out[kw.arg] = kw.value.value if isinstance(kw.value, ast.Constant) else ast.unparse(kw.value)
    return out


def check_instantiations(code: str, objects: Sequence[SceneObject], schema: ObjectSchema) -> str:
    """The initial-state answer: one ``objectN = Object(...)`` per object, every required field given,
    the object's properties True and the others False. Returns only the instantiations."""
    tree = _parse(code, "initial state")
    found: dict[str, tuple[str, dict]] = {}
    kept = []
    for node in tree.body:
        if not (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and getattr(node.value.func, "id", None) == "Object"):
            continue  # classes, imports, a Box or an Action the model added: the script has its own
        if len(node.targets) != 1 or not isinstance(node.targets[0], ast.Name):
            raise ParseFailure("assign each Object to one variable, e.g. object0 = Object(...)")
        if node.value.args:
            raise ParseFailure("give every field of Object as a keyword argument (index=..., name=..., ...)")
        kw = _kwargs(node.value)
        name = str(kw.get("name", ""))
        if name in found:
            raise ParseFailure(f"{name} is instantiated twice")
        found[name] = (node.targets[0].id, kw)
        kept.append(source_of(code, node))
    names = [o.name for o in objects]
    missing = [n for n in names if n not in found]
    extra = [n for n in found if n not in names]
    if missing or extra:
        parts = ([f"no instance for {', '.join(missing)}"] if missing else []) + \
                ([f"unknown object(s) {', '.join(extra)}"] if extra else [])
        raise ParseFailure("; ".join(parts))
    for i, o in enumerate(objects):
        var, kw = found[o.name]
        if var != f"object{i}":
            raise ParseFailure(f"{o.name} must be object{i} (the order of the list), not {var}")
        absent = [f for f in schema.required if f not in kw]
        if absent:
            raise ParseFailure(f"{var} does not give the field(s) {', '.join(absent)}")
        if kw.get("in_bin") is not False:
            raise ParseFailure(f"{var} must start with in_bin=False")
        for p in Property:
            if p.value in kw and kw[p.value] not in (True, False):
                raise ParseFailure(f"{var}: {p.value} must be True or False")
            if (kw.get(p.value) is True) != o.has(p) and (p.value in kw or o.has(p)):
                raise ParseFailure(f"{var} ({o.name}) must have {p.value}={o.has(p)}")
    return "\n".join(kept)


def check_plan_block(code: str) -> str:
    """The task planner's answer: the ``if __name__ == "__main__":`` block (taken out of a whole script
    if the model wrote one), creating an Action and calling at least one of its primitives."""
    block = main_block(_parse(code, "plan"))
    if block is None:
        raise ParseFailure('there is no block if __name__ == "__main__":')
    calls = [n for n in ast.walk(block) if isinstance(n, ast.Call)]
    if not any(getattr(c.func, "id", None) == "Action" for c in calls):
        raise ParseFailure("the plan never creates the robot: action = Action()")
    if not any(isinstance(c.func, ast.Attribute) and c.func.attr in ACTION_METHODS for c in calls):
        raise ParseFailure("the plan calls none of the actions " + ", ".join(ACTION_METHODS))
    return source_of(code, block)


def assemble_script(object_src: str, action_src: str, init_src: str, plan_src: str = "") -> str:
    """The four parts as one executable script."""
    parts = [object_src.strip(), action_src.strip(), INIT_HEADER + "\n" + init_src.strip()]
    if plan_src.strip():
        parts.append(plan_src.strip())
    return "\n\n\n".join(parts) + "\n"


def without_plan(script: str) -> str:
    """The script with its ``if __name__`` block removed."""
    block = main_block(_parse(script, "script"))
    if block is None:
        return script
    lines = script.splitlines()
    return "\n".join(lines[:block.lineno - 1] + lines[block.end_lineno:]).rstrip() + "\n"


def plan_of(script: str) -> str:
    """The script's ``if __name__`` block, or an empty string."""
    block = main_block(_parse(script, "script"))
    return source_of(script, block) if block is not None else ""
