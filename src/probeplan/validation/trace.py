"""The trusted half of script validation: rebuild the plan from the script's trace and judge it.

A plan script runs in the sandbox, but nothing it computes there is believed. What
comes back is only its trace, the lines it printed: each line ``<action> <object>``
(``pick white_3D_cuboid``) is a step the script claims to have taken, each line starting
with ``Cannot`` is one of the paper's error tags, every other line is ignored. This
module replays the claimed steps, in order, on the task's own domain (the constraint
set compiled by :func:`probeplan.domain.compile_domain`) from the true initial state
(every object out of the bin, hand empty), and decides from the resulting state
whether the goal is reached. The script's own classes, objects and fields play no part:
rebinding ``Action.place``, setting ``in_bin`` by hand or creating decoy objects with
the goal's names changes nothing, and printing a forged plan only gets that plan
judged honestly.

:class:`TrustedWorld` is the domain, the objects' properties, the goal and the proven
lower bound on the plan length. In a run or ``probeplan plan`` it comes from the task
(:meth:`TrustedWorld.from_task`); ``probeplan validate`` without a task reads the
objects and their properties from the script's initial-state literals
(:func:`world_from_script`), statically, before the script runs.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Any

from ..domain import compile_domain
from ..domain.schema import Condition, Domain, Fact, Requires, SomeInBin
from ..instance.goal_table import GoalRow, GoalTable
from ..model import Primitive, ProbeplanError, Property, SceneObject, Step, Task, optimal_plan_length

ERROR_TAG = "Cannot"
VERBS = frozenset(p.value for p in Primitive)
_STATES = ("in_bin", "is_bent", "is_folded", "is_pushed", "holding")
_PARTICIPLE = {"pick": "picked", "place": "placed", "bend": "bent", "fold": "folded", "push": "pushed"}
#: Violations listed one by one; beyond this many only their number is given.
MAX_VIOLATIONS = 100


@dataclass(frozen=True)
class TrustedWorld:
    """What a plan is judged against: never anything the script defined at run time."""

    domain: Domain
    properties: dict[str, frozenset[str]]     # object name → its property predicates (is_bendable, …)
    goal: GoalTable
    lower_bound: int                          # no valid plan is shorter (docs/planning.md)
    origin: str                               # "task" or "script's initial state"

    @classmethod
    def from_task(cls, task: Task, goal: GoalTable | None = None) -> "TrustedWorld":
        from ..instance import describe_instance

        domain = compile_domain(task)
        instance = describe_instance(task, domain)
        return cls(domain, {o.name: frozenset(p.value for p in o.properties) for o in task.objects},
                   goal or instance.goal, optimal_plan_length(task.objects), "task")

    @classmethod
    def from_properties(cls, objects: dict[str, frozenset[Property]], goal: GoalTable | None = None,
                        origin: str = "task") -> "TrustedWorld":
        """A world for objects whose names need not follow the ``color_dimension_shape`` scheme.

        The domain depends on the property sets only, so it is compiled for stand-in names.
        """
        if not objects:
            raise ProbeplanError("there are no objects to judge the plan against")
        stand_ins = [SceneObject(f"gray_3D_cuboid_{i + 1}", props) for i, props in enumerate(objects.values())]
        domain = compile_domain(Task(stand_ins))
        if goal is None:
            push = 2 in domain.constraints
            rows = [GoalRow(i, name, dict[str, "bool | None"]({"in_bin": True})
                            | ({"is_pushed": True if Property.COMPRESSIBLE in props else None} if push else {}))
                    for i, (name, props) in enumerate(objects.items())]
            goal = GoalTable(["in_bin"] + (["is_pushed"] if push else []), rows)
        return cls(domain, {n: frozenset(p.value for p in props) for n, props in objects.items()}, goal,
                   optimal_plan_length(stand_ins), origin)


@dataclass
class TraceJudgement:
    """The trusted side's verdict on one trace."""

    plan: list[str]                       # the steps rebuilt from the trace, in order
    semantic_errors: list[str]            # the script's own ``Cannot`` lines
    violations: list[str]                 # steps the trusted domain does not allow, with the reason
    goal_reached: bool
    unreached: list[str]
    goal_details: list[str]
    lower_bound: int
    world: str

    @property
    def plan_valid(self) -> bool:
        """Every step applicable in order, the goal reached, and not shorter than the lower bound."""
        return not self.violations and self.goal_reached and len(self.plan) >= self.lower_bound


@dataclass
class _State:
    robot_handempty: bool = True
    objects: dict[str, dict[str, bool]] = field(default_factory=dict)


def _holds(cond: Condition, obj: str, state: _State, world: TrustedWorld) -> bool:
    if isinstance(cond, Fact):
        if cond.predicate == "handempty":
            value = state.robot_handempty
        elif cond.predicate in _STATES:
            value = state.objects[obj][cond.predicate]
        else:
            value = cond.predicate in world.properties[obj]
        return value == cond.positive
    if isinstance(cond, SomeInBin):
        return any(s["in_bin"] and cond.prop in world.properties[n] for n, s in state.objects.items())
    if isinstance(cond, Requires):
        return not _holds(cond.when, obj, state, world) or _holds(cond.then, obj, state, world)
    raise TypeError(f"unknown condition {cond!r}")


def _apply(step: Step, state: _State, world: TrustedWorld) -> str | None:
    """Apply ``step`` if the domain allows it; else leave the state alone and say why not."""
    schema = world.domain.action(step.action)
    if not schema.enabled:
        return f"{step}: no object of this task can be {_PARTICIPLE[step.action.value]}"
    for pre in schema.preconditions:
        if not _holds(pre.condition, step.obj, state, world):
            rule = f" (rule {pre.rule})" if pre.rule else ""
            return f"{step}: precondition '{pre.condition}'{rule} does not hold"
    for eff in schema.effects:
        if eff.predicate == "handempty":
            state.robot_handempty = eff.positive
        else:
            state.objects[step.obj][eff.predicate] = eff.positive
    return None


def parse_trace(lines: list[str], names: set[str]) -> tuple[list[Step | str], list[str]]:
    """The claimed steps (a :class:`Step`, or the raw text of a step naming no known object) and the tags."""
    steps: list[Step | str] = []
    tags: list[str] = []
    for line in lines:
        text = line.strip()
        if text.startswith(ERROR_TAG):
            tags.append(text)
            continue
        words = text.split()
        if len(words) < 2 or words[0] not in VERBS:
            continue
        name = words[1].rstrip(".,;:!")
        if name in names:
            steps.append(Step(Primitive(words[0]), name))
        elif len(words) == 2:
            steps.append(text)
    return steps, tags


def judge_trace(lines: list[str], world: TrustedWorld, goal: GoalTable | None = None) -> TraceJudgement:
    """Replay the printed steps on the trusted domain and check the goal (``goal`` overrides the world's)."""
    goal = goal or world.goal
    steps, tags = parse_trace(lines, set(world.properties))
    state = _State(objects={n: {s: False for s in _STATES} for n in world.properties})
    plan: list[str] = []
    violations: list[str] = []
    more = 0
    for number, step in enumerate(steps, 1):
        plan.append(str(step))
        why = f"'{step}': no such object in the task" if isinstance(step, str) else _apply(step, state, world)
        if why:
            if len(violations) < MAX_VIOLATIONS:
                violations.append(f"step {number} {why}")
            else:
                more += 1
    if more:
        violations.append(f"… and {more} more steps the domain does not allow")
    unreached, details = [], []
    for row in goal.rows:
        if row.name not in state.objects:
            unreached.append(row.name)
            details.append(f"{row.name}: no such object in the task")
            continue
        for pred, wanted in row.states.items():
            if wanted is None:
                continue
            if pred in _STATES:
                actual = state.objects[row.name][pred]
            elif pred in {p.value for p in Property}:
                actual = pred in world.properties[row.name]
            else:
                details.append(f"{row.name}: the domain has no state {pred} (wanted {wanted})")
                unreached.append(row.name) if row.name not in unreached else None
                continue
            if actual != wanted:
                details.append(f"{row.name}: {pred} is {actual} (wanted {wanted})")
                if row.name not in unreached:
                    unreached.append(row.name)
    if not unreached and len(plan) < world.lower_bound:
        # Cannot happen with a correct domain; kept as an independent check of the proof in docs/planning.md.
        details.append(f"the plan has {len(plan)} steps, fewer than the {world.lower_bound} any plan needs")
    return TraceJudgement(plan, tags, violations, not unreached, unreached, details, world.lower_bound,
                          world.origin)


# --------------------------------------------------------------------------------------------
# The world of a script validated on its own
# --------------------------------------------------------------------------------------------

def _constant(node: ast.AST) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    raise ValueError


def world_from_script(tree: ast.Module, goal: GoalTable | None = None) -> TrustedWorld:
    """The objects and properties a script declares, read from its syntax tree without running it.

    Only literal ``Object(...)`` calls in top-level statements count (alone, or in a list or tuple) (positional arguments are
    matched to the fields of the script's ``class Object``; a field's literal default
    applies when an argument is left out). The initial state itself is the task's:
    every object starts out of the bin, untouched, with the hand empty.
    """
    fields: list[str] = []
    defaults: dict[str, object] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == "Object":
            for item in node.body:
                if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    fields.append(item.target.id)
                    if item.value is not None:
                        try:
                            defaults[item.target.id] = _constant(item.value)
                        except ValueError:
                            pass
    objects: dict[str, frozenset[Property]] = {}
    props = {p.value: p for p in Property}
    calls: list[ast.expr] = []
    for statement in tree.body:
        value = statement.value if isinstance(statement, (ast.Assign, ast.AnnAssign, ast.Expr)) else None
        # objectN = Object(...), or a list / tuple of such calls (objects = [Object(...), ...])
        calls += [value] if isinstance(value, ast.Call) else list(value.elts) if isinstance(value, (ast.List, ast.Tuple)) else []
    for call in calls:
        if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "Object"):
            continue
        values = dict(defaults)
        try:
            for field_name, arg in zip(fields, call.args):
                values[field_name] = _constant(arg)
            for kw in call.keywords:
                if kw.arg is not None:
                    values[kw.arg] = _constant(kw.value)
        except ValueError:
            continue
        name = values.get("name")
        if not isinstance(name, str) or not name:
            continue
        if name in objects:
            raise ProbeplanError(f"the script declares the object {name!r} twice")
        objects[name] = frozenset(p for key, p in props.items() if values.get(key) is True)
    if not objects:
        raise ProbeplanError("the script declares no objects (literal Object(...) calls) to judge its plan against")
    return TrustedWorld.from_properties(objects, goal, origin="script's initial state")
