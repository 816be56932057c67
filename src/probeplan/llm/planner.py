"""The language-model task planner, registered as ``llm`` with the project's planners.

It implements the planning interface and its two replanning hooks, so the
shared replanning loop drives it like any other planner:

- round 0: :meth:`LLMPlanner.plan` writes the script (with ``domain="llm"`` also
  the Object/Box classes, the Action class, the initial state and the goal table);
- later rounds: :meth:`LLMPlanner.regenerate_actions` rewrites class Action from
  the execution result, then :meth:`LLMPlanner.plan` writes a new plan from it.

With ``domain="offline"`` the classes, initial state and goal come from the
offline domain generator and instance descriptor, and only the plan (and, on
replanning, the actions) is the model's.
"""

from __future__ import annotations

import ast
import time
from dataclasses import replace
from typing import TYPE_CHECKING

from ..instance import goal_table
from ..model import Plan, Primitive, ProbeplanError, Step
from ..planning.base import Planner, PlanningProblem, PlanResult
from ..planning.script import render_main
from .chat import ChatModel
from .conversation import DEFAULT_CORRECTIONS
from .parsing import main_block
from .script import INIT_HEADER, assemble_script, instance_variables, plan_of
from .session import ScriptWriter
from .spec import create_chat_model

if TYPE_CHECKING:  # pragma: no cover
    from ..planning.feedback import Feedback

DOMAIN_SOURCES = ("llm", "offline")


def split_domain(domain_python: str) -> tuple[str, str]:
    """A domain script → (everything but class Action, class Action)."""
    tree = ast.parse(domain_python)
    cls = next((n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Action"), None)
    if cls is None:
        raise ProbeplanError("the domain's Python has no class Action")
    lines = domain_python.splitlines()
    start = (cls.decorator_list[0].lineno if cls.decorator_list else cls.lineno) - 1
    rest = "\n".join(lines[:start] + lines[cls.end_lineno:]).strip()
    return rest, "\n".join(lines[start:cls.end_lineno])


def plan_steps(script: str) -> tuple[Plan, list[str]]:
    """The ``action.<primitive>(objectN, box)`` calls of the script's plan, as steps, and what was skipped."""
    tree = ast.parse(script)
    names: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) and len(node.targets) == 1 \
                and isinstance(node.targets[0], ast.Name):
            for kw in node.value.keywords:
                if kw.arg == "name" and isinstance(kw.value, ast.Constant):
                    names[node.targets[0].id] = str(kw.value.value)
    block = main_block(tree)
    steps, skipped = [], []
    calls = sorted((n for n in ast.walk(block) if isinstance(n, ast.Call)) if block else [],
                   key=lambda c: (c.lineno, c.col_offset))
    for c in calls:
        if not (isinstance(c.func, ast.Attribute) and c.func.attr in {p.value for p in Primitive}):
            continue
        arg = c.args[0] if c.args else None
        if isinstance(arg, ast.Name) and arg.id in names:
            steps.append(Step(Primitive(c.func.attr), names[arg.id]))
        else:
            skipped.append(ast.unparse(c))
    return Plan(steps), skipped


class LLMPlanner(Planner):
    name = "llm"

    def __init__(self, chat: ChatModel, *, domain: str = "llm", corrections: int = DEFAULT_CORRECTIONS) -> None:
        if domain not in DOMAIN_SOURCES:
            raise ProbeplanError(f"unknown domain source {domain!r} for the llm planner (known: llm, offline)")
        self.chat = chat
        self.domain = domain
        self.corrections = corrections
        self.writer: ScriptWriter | None = None
        self._regenerated: str | None = None       # the part the last replanning round wrote again
        self._task_key: dict | None = None

    def prepare(self, problem: PlanningProblem) -> PlanningProblem:
        """Write (or take) the domain and the instance for ``problem``; the problem to plan and judge with.

        With ``domain="llm"`` the returned problem carries the model's classes as
        ``domain_python`` and the model's goal table as its instance's goal, so a
        validator judges the script against what the model was asked to reach.
        """
        writer = ScriptWriter(self.chat, problem.task, corrections=self.corrections)
        if self.domain == "llm":
            writer.write_domain()
            writer.write_instance()
            instance = replace(problem.instance, goal=goal_table.parse_goal_table(writer.goal_table))
            problem = replace(problem, instance=instance,
                              domain_python=writer.object_src + "\n\n\n" + writer.action_src + "\n")
        else:
            writer.object_src, writer.action_src = split_domain(problem.domain_python)
            writer.init_src = problem.instance.initial_state_python().replace(INIT_HEADER, "", 1).strip()
            writer.goal_table = problem.instance.goal_markdown()
        self.writer, self._task_key = writer, problem.task.to_dict()
        return problem

    @property
    def goal_table(self) -> str:
        """The goal table the script is judged against (the model's with ``domain="llm"``), once prepared."""
        return self.writer.goal_table if self.writer is not None else ""

    def script_with_plan(self, problem: PlanningProblem, plan: Plan) -> str:
        """The script as written so far (classes, actions, initial state) with ``plan`` as its ``__main__`` block;
        each object is called by the variable of the model's initial state, which may number the objects in
        its own order."""
        w = self._writer_for(problem)
        variables = {name: var for var, name in instance_variables(w.init_src).items()}
        return assemble_script(w.object_src, w.action_src, w.init_src, render_main(problem.instance, plan, variables))

    def _writer_for(self, problem: PlanningProblem) -> ScriptWriter:
        if self.writer is None or self._task_key != problem.task.to_dict():
            self.prepare(problem)
        assert self.writer is not None
        return self.writer

    def plan(self, problem: PlanningProblem, feedback: "Feedback | None" = None) -> PlanResult:
        start = time.perf_counter()
        writer = self._writer_for(problem)
        script = writer.replan(feedback.exe) if feedback is not None and writer.plan_src else writer.write_plan()
        plan, skipped = plan_steps(script)
        message = f"plan calls not read as steps: {'; '.join(skipped)}" if skipped else None
        details = {"llm": self.chat.usage_report(), "goal_table": writer.goal_table, "plan_block": plan_of(script)}
        if feedback is not None:
            # what this round wrote again: the part the failure pointed to, then the plan
            details["regenerated"] = [p for p in (self._regenerated,) if p and p != "plan"] + ["plan"]
        return PlanResult(plan, self.name, time.perf_counter() - start, script, solved=bool(plan.steps),
                          message=message, details=details)

    def regenerate_actions(self, problem: PlanningProblem, feedback: "Feedback") -> PlanningProblem:
        """Replanning step 1: write again the part of the script the failure points to — the actions (broken
        rules, goal not reached, an error inside a method), the initial state (an error at an ``Object(...)``
        line, e.g. a field the class lacks), the object classes, or nothing but the plan (an error in it)."""
        writer = self._writer_for(problem)
        self._regenerated = writer.repair(feedback.verdict)
        return problem.with_domain_python(writer.object_src + "\n\n\n" + writer.action_src + "\n")


class ModelDomainPlanner(Planner):
    """``--domain llm`` with a classical planner: the model writes the script's domain, the classical planner the plan.

    The classical planner plans on the domain compiled from the properties; its
    plan is then run against the model's classes, initial state and goal. When
    the validator rejects it, the model revises its actions from the execution
    result (the plan, being optimal for the properties, stays).
    """

    def __init__(self, classical: Planner, chat: ChatModel, corrections: int = DEFAULT_CORRECTIONS) -> None:
        self.classical = classical
        self.writer = LLMPlanner(chat, domain="llm", corrections=corrections)
        self.name = f"{classical.name} on the model's domain"
        self._compiled: PlanningProblem | None = None
        self._plan: PlanResult | None = None

    def prepare(self, problem: PlanningProblem) -> PlanningProblem:
        self._compiled, self._plan = problem, None
        return self.writer.prepare(problem)

    def plan(self, problem: PlanningProblem, feedback: "Feedback | None" = None) -> PlanResult:
        if self._compiled is None:
            problem = self.prepare(problem)
        assert self._compiled is not None
        if self._plan is None:        # the compiled domain does not change between rounds
            self._plan = self.classical.plan(self._compiled)
        first = self._plan
        script = self.writer.script_with_plan(self._compiled, first.plan)
        return PlanResult(first.plan, self.classical.name, first.time_s, script, solved=first.solved,
                          message=first.message, details=dict(first.details, goal_table=self.writer.goal_table))

    def regenerate_actions(self, problem: PlanningProblem, feedback: "Feedback") -> PlanningProblem:
        return self.writer.regenerate_actions(problem, feedback)


def _chat(chat: ChatModel | None, llm: str | None) -> ChatModel:
    if chat is not None:
        return chat
    if llm is None:
        raise ProbeplanError("the llm planner needs a language model: --llm openai:MODEL, record:FILE or replay:FILE")
    return create_chat_model(llm)


def create_llm_planner(chat: ChatModel | None = None, llm: str | None = None, domain: str = "llm",
                       corrections: int = DEFAULT_CORRECTIONS) -> LLMPlanner:
    """The ``llm`` planner: ``create_planner("llm", chat=model)`` or ``create_planner("llm", llm="replay:run.json")``."""
    return LLMPlanner(_chat(chat, llm), domain=domain, corrections=corrections)


def create_model_domain_planner(planner: Planner, chat: ChatModel | None = None, llm: str | None = None,
                                corrections: int = DEFAULT_CORRECTIONS) -> ModelDomainPlanner:
    """The ``llm`` domain writer of :data:`probeplan.planning.domain_writers` around a classical ``planner``."""
    return ModelDomainPlanner(planner, _chat(chat, llm), corrections=corrections)
