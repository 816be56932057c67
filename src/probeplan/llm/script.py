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
from .parsing import ParseFailure, known_name, main_block, source_of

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


def action_methods(code: str) -> dict[str, str]:
    """The methods an action-generator answer defines, name → source (dedented, as at module level).

    The answer may be a whole ``class Action`` or methods alone, as GPT-4o writes them when asked for one
    method at a time (``def pick`` indented as inside the class). Every primitive method it defines must
    take ``(self, obj, box)``.
    """
    tree = _parse(code, "Action class")
    cls = _class(tree, "Action")
    body = cls.body if cls is not None else tree.body
    methods = {n.name: textwrap.dedent(source_of(code, n)) for n in body if isinstance(n, ast.FunctionDef)}
    if not methods:
        raise ParseFailure("there is no class Action and no method of it (def pick(self, obj, box): ...)")
    for n in body:
        if isinstance(n, ast.FunctionDef) and n.name in ACTION_METHODS:
            args = [a.arg for a in n.args.args]
            if len(args) != 3 or args[0] != "self":
                raise ParseFailure(f"Action.{n.name} must take (self, obj, box), not ({', '.join(args)})")
    return methods


def missing_action_methods(methods: dict[str, str]) -> list[str]:
    """The primitive methods still to be written, in the order of the primitives."""
    return [m for m in ACTION_METHODS if m not in methods]


def merge_action_class(methods: dict[str, str]) -> str:
    """Class Action from its methods: the skeleton's helpers where the answers gave none, then the answers'
    own helpers and the primitives in their order, then anything else the model defined."""
    skeleton = action_methods(ACTION_SKELETON)
    helpers = {h: methods.get(h, skeleton[h]) for h in ACTION_HELPERS}
    rest = [m for m in methods if m not in ACTION_HELPERS and m not in ACTION_METHODS]
    ordered = [*helpers.values(), *(methods[m] for m in ACTION_METHODS if m in methods), *(methods[m] for m in rest)]
    doc = ast.get_docstring(_class(_parse(ACTION_SKELETON, "skeleton"), "Action")) or ""
    head = "class Action:\n" + (f'    """{doc}"""\n\n' if doc else "")
    return head + "\n\n".join(textwrap.indent(m, "    ") for m in ordered) + "\n"


def check_action_class(code: str) -> str:
    """The action generator's answer: class Action with the skeleton and the five primitive methods.

    A model that answers with the methods only gets them wrapped into the skeleton.
    """
    methods = action_methods(code)
    missing = missing_action_methods(methods)
    if missing:
        raise ParseFailure(f"class Action lacks the method(s) {', '.join(missing)}")
    cls = _class(_parse(code, "Action class"), "Action")
    if cls is not None and all(h in methods for h in ACTION_HELPERS):
        return source_of(code, cls)
    return merge_action_class(methods).rstrip("\n")


def _kwargs(call: ast.Call) -> dict[str, object]:
    out = {}
    for kw in call.keywords:
        if kw.arg is not None:
            out[kw.arg] = kw.value.value if isinstance(kw.value, ast.Constant) else ast.unparse(kw.value)
    return out


def check_instantiations(code: str, objects: Sequence[SceneObject], schema: ObjectSchema) -> str:
    """The initial-state answer: one ``Object(...)`` per scene object, identified by its ``name=``
    whatever the variable or the order; only fields the Object class has; every required field given;
    out of the bin; the object's properties True and the others False. Returns only the instantiations.
    """
    tree = _parse(code, "initial state")
    found: dict[str, tuple[str, dict]] = {}
    variables: dict[str, str] = {}
    kept = []
    names = [o.name for o in objects]
    unknown_fields: dict[str, list[str]] = {}
    for node in tree.body:
        if not (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and getattr(node.value.func, "id", None) == "Object"):
            continue  # classes, imports, a Box or an Action the model added: the script has its own
        if len(node.targets) != 1 or not isinstance(node.targets[0], ast.Name):
            raise ParseFailure("assign each Object to one variable, e.g. object0 = Object(...)")
        var = node.targets[0].id
        if node.value.args:
            raise ParseFailure("give every field of Object as a keyword argument (index=..., name=..., ...)")
        kw = _kwargs(node.value)
        if not isinstance(kw.get("name"), str) or not kw["name"]:
            raise ParseFailure(f"{var} has no name=...; every Object needs the object's name, so it can be told apart")
        name = known_name(str(kw["name"]), names)
        if name in found:
            raise ParseFailure(f"{name} is instantiated twice ({found[name][0]} and {var}); "
                               "write exactly one Object per object")
        if var in variables:
            raise ParseFailure(f"the variable {var} is used for both {variables[var]} and {name}; "
                               "give every object its own variable")
        for f in kw:
            if f not in schema.fields:
                unknown_fields.setdefault(f, []).append(var)
        found[name], variables[var] = (var, kw), name
        kept.append(source_of(code, node))
    missing = [n for n in names if n not in found]
    extra = [n for n in found if n not in names]
    problems = []
    if extra:
        problems.append(f"it names object(s) that are not in the scene: {', '.join(extra)} "
                        f"(the scene holds {', '.join(names)})")
    if missing:
        problems.append(f"no instance for {', '.join(missing)}")
    if unknown_fields:
        problems.append("class Object has no field " + ", ".join(
            f"{f} (given for {', '.join(v)})" for f, v in unknown_fields.items())
            + f"; its fields are {', '.join(schema.fields)}")
    if problems:
        raise ParseFailure("; ".join(problems))
    for o in objects:
        var, kw = found[o.name]
        absent = [f for f in schema.required if f not in kw]
        if absent:
            raise ParseFailure(f"{var} does not give the field(s) {', '.join(absent)}")
        if kw.get("in_bin") is not False:
            raise ParseFailure(f"{var} must start with in_bin=False")
        for p in Property:
            if p.value in kw and kw[p.value] not in (True, False):
                raise ParseFailure(f"{var}: {p.value} must be True or False")
            if (kw.get(p.value) is True) != o.has(p) and (p.value in kw or o.has(p)):
                settled = ", ".join(sorted(q.value for q in o.properties)) or "no property"
                raise ParseFailure(f"{var} ({o.name}) must have {p.value}={o.has(p)}",
                                   f"initial_state: the model gave {o.name} {p.value}={not o.has(p)}, but its "
                                   f"properties, as probed or known from the knowledge base, are {settled}; "
                                   "the answer was sent back")
    return "\n".join(kept)


def instance_variables(init_src: str) -> dict[str, str]:
    """Variable → object name of the ``objectN = Object(name=...)`` lines."""
    out = {}
    for node in _parse(init_src, "initial state").body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) and len(node.targets) == 1 \
                and isinstance(node.targets[0], ast.Name):
            name = _kwargs(node.value).get("name")
            if isinstance(name, str):
                out[node.targets[0].id] = name
    return out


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
