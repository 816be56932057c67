"""Render a :class:`Domain` as the paper's executable Python.

The result has the paper's three parts: a dataclass ``Object`` (one boolean field
per predicate of an object), a dataclass ``Box`` (the bin and what is in it) and a
class ``Action`` whose methods check their preconditions and print either
``<action> <name>`` or ``Cannot <action> <name>``. The instance descriptor adds the
object instantiations and the planner the action sequence.
"""

from __future__ import annotations

from ..model import CONSTRAINTS
from .schema import ActionSchema, Condition, Domain, Fact, PredicateKind, Requires, SomeInBin

_RULE_TEXT = {c.number: c.text for c in CONSTRAINTS}


#: The head of ``class Action``: the robot's own state and the helpers that change it. Every action
#: method follows it; a script written by a model keeps it (``probeplan.llm.script`` adds it when missing).
ACTION_CLASS_HEADER = '''class Action:
    """The robot's actions. Each prints what it did, or "Cannot ..." when a precondition fails."""

    def __init__(self, name: str = "UR5"):
        self.name = name
        self.robot_handempty = True
        self.robot_now_holding = False

    def state_handempty(self):
        self.robot_handempty = True
        self.robot_now_holding = False

    def state_holding(self, obj):
        self.robot_handempty = False
        self.robot_now_holding = obj
'''


def _fact(f: Fact) -> str:
    if f.predicate == "handempty":
        expr = "self.robot_handempty"
    elif f.predicate == "holding":
        return "self.robot_now_holding is obj" if f.positive else "self.robot_now_holding is not obj"
    else:
        expr = f"obj.{f.predicate}"
    return expr if f.positive else f"not {expr}"


def condition_source(c: Condition) -> str:
    """A Python boolean expression over ``self`` (the robot), ``obj`` and ``box``."""
    if isinstance(c, Fact):
        return _fact(c)
    if isinstance(c, SomeInBin):
        return f"any(o.{c.prop} for o in box.in_bin_objects)"
    if isinstance(c, Requires):
        return f"({_fact(c.when.negated())} or {condition_source(c.then)})"
    raise TypeError(f"unknown condition {c!r}")


def _effect_lines(effects: tuple[Fact, ...]) -> list[str]:
    lines = []
    by_pred = {e.predicate: e.positive for e in effects}
    if by_pred.get("holding") is True:
        lines.append("self.state_holding(obj)")
    elif by_pred.get("handempty") is True:
        lines.append("self.state_handempty()")
    for e in effects:
        if e.predicate in ("holding", "handempty"):
            continue
        lines.append(f"obj.{e.predicate} = {e.positive}")
        if e.predicate == "in_bin" and e.positive:
            lines.append("box.in_bin_objects.append(obj)")
    return lines


def _action_source(a: ActionSchema) -> list[str]:
    out = [f"    def {a.name}(self, obj, box):", f'        """{a.description}"""']
    if not a.enabled:
        out += ["        # No object of this instance has the property this action needs.",
                f'        print(f"Cannot {a.name} {{obj.name}}")', ""]
        return out
    out.append("        if (")
    for i, pre in enumerate(a.preconditions):
        if pre.rule is not None:
            out.append(f"            # rule {pre.rule}: {_RULE_TEXT[pre.rule]}")
        joiner = "" if i == 0 else "and "
        out.append(f"            {joiner}{condition_source(pre.condition)}")
    out.append("        ):")
    out.append(f'            print(f"{a.name} {{obj.name}}")')
    out += [f"            {line}" for line in _effect_lines(a.effects)]
    out += ["        else:", f'            print(f"Cannot {a.name} {{obj.name}}")', ""]
    return out


def render_domain(domain: Domain) -> str:
    """The ``Object`` and ``Box`` dataclasses and the ``Action`` class, as Python source."""
    props = [p for p in domain.predicates if p.kind is PredicateKind.PROPERTY]
    states = [p for p in domain.state_predicates if p.name != "in_bin"]
    lines = [
        "from dataclasses import dataclass",
        "",
        "# Constraints compiled into the actions:",
    ]
    lines += [f"#   rule {n}: {_RULE_TEXT[n]}" for n in domain.constraints] or ["#   (none)"]
    lines += [f"# Note: {w}" for w in domain.warnings]
    lines += [
        "",
        "",
        "@dataclass",
        "class Object:",
        "    # Identity",
        "    index: int",
        "    name: str",
        "    color: str",
        "    shape: str",
        "    object_type: str  # box or obj",
        "",
        "    # Where the object is",
        "    in_bin: bool",
        "",
        "    # Physical properties (fixed)",
    ]
    lines += [f"    {p.name}: bool  # {p.meaning}" for p in props] or ["    # (none known)"]
    lines += ["", "    # What the robot has done to the object"]
    lines += [f"    {p.name}: bool = False" for p in states]
    lines += [
        "",
        "",
        "@dataclass",
        "class Box:",
        "    index: int",
        "    name: str",
        "    object_type: str  # box or obj",
        "    in_bin_objects: list",
        "",
        "",
    ]
    lines += ACTION_CLASS_HEADER.splitlines() + [""]
    for a in domain.actions:
        lines += _action_source(a)
    return "\n".join(lines).rstrip() + "\n"
