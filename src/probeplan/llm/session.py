"""The language-model planning path as one object: domain, instance, plan, and the two replanning hooks.

Each step can also be given from elsewhere (e.g. the offline domain's Python
rendering with a language-model planner): set the attribute instead of calling
the step.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..instance.describe import INIT_HEADER
from ..model import Task
from .chat import ChatModel
from .conversation import DEFAULT_CORRECTIONS
from .script import assemble_script
from .stages import generate_actions, generate_predicates, goal_state, initial_state, replan_actions, replan_plan, task_plan

#: The script's parts, in order, as :meth:`ScriptWriter.blame` names them.
PARTS = ("object_classes", "actions", "initial_state", "plan")
_LINE = re.compile(r"^line (\d+)\b")


@dataclass
class ScriptWriter:
    """Writes the paper-style script for ``task`` with ``model``, and revises it from execution results."""

    model: ChatModel
    task: Task
    corrections: int = DEFAULT_CORRECTIONS
    object_src: str = ""
    action_src: str = ""
    init_src: str = ""
    goal_table: str = ""
    plan_src: str = ""
    analyses: list[str] = field(default_factory=list)

    def write_domain(self) -> None:
        """Predicate generator, then action generator."""
        self.object_src = generate_predicates(self.model, self.task.objects, corrections=self.corrections)
        self.action_src = generate_actions(self.model, self.object_src, self.task.objects,
                                           corrections=self.corrections)

    def write_instance(self) -> None:
        """Initial state (needs the object classes), then goal table."""
        self.init_src = initial_state(self.model, self.task.objects, self.object_src, corrections=self.corrections)
        self.goal_table = goal_state(self.model, self.task.objects, self.task.instruction,
                                     object_src=self.object_src, corrections=self.corrections)

    def write_plan(self) -> str:
        self.plan_src = task_plan(self.model, self.script_without_plan, self.goal_table, self.task.objects,
                                  corrections=self.corrections)
        return self.script

    def write(self) -> str:
        """Every stage in the paper's order; the complete script."""
        self.write_domain()
        self.write_instance()
        return self.write_plan()

    @property
    def script_without_plan(self) -> str:
        return assemble_script(self.object_src, self.action_src, self.init_src)

    @property
    def script(self) -> str:
        return assemble_script(self.object_src, self.action_src, self.init_src, self.plan_src)

    def part_at(self, line: int) -> str | None:
        """Which part of :attr:`script` holds its 1-based ``line``."""
        texts = [self.object_src.strip(), self.action_src.strip(), (INIT_HEADER + "\n" + self.init_src.strip()),
                 self.plan_src.strip()]
        start = 1
        for part, text in zip(PARTS, texts):
            if not text:
                continue
            end = start + len(text.splitlines())
            if start <= line < end:
                return part
            start = end + 2                  # the parts are joined by two blank lines
        return None

    def blame(self, verdict) -> str:
        """The part of the script a failed verdict points to, so that part is written again.

        A syntax or run-time error names a line: the part holding it (a ``TypeError`` at an
        ``Object(...)`` line is the initial state's, an ``AttributeError`` inside a method the actions').
        Broken rules (``Cannot …``) and a goal not reached are the actions', as in the paper.
        """
        for message in (verdict.syntax_error, verdict.runtime_error, verdict.blocked):
            m = _LINE.match(message or "")
            if m:
                part = self.part_at(int(m.group(1)))
                if part is not None:
                    return part
        return "actions"

    def regenerate_initial_state(self, exe: str) -> str:
        """Replanning: the instantiations written again (stage ``initial_state``) after ``exe`` showed them wrong."""
        self.init_src = initial_state(self.model, self.task.objects, self.object_src, corrections=self.corrections,
                                      failure=exe)
        return self.script

    def regenerate_object_classes(self, exe: str) -> str:
        """Replanning: Object and Box written again, then the initial state for them."""
        self.object_src = generate_predicates(self.model, self.task.objects, corrections=self.corrections)
        return self.regenerate_initial_state(exe)

    def repair(self, verdict) -> str:
        """Write again the part ``verdict`` points to (:meth:`blame`); that part's name. The plan itself is
        rewritten by :meth:`replan` afterwards in every case."""
        part = self.blame(verdict)
        if part == "initial_state":
            self.regenerate_initial_state(verdict.exe)
        elif part == "object_classes":
            self.regenerate_object_classes(verdict.exe)
        elif part == "actions":
            self.regenerate_actions(verdict.exe)
        return part

    def regenerate_actions(self, exe: str) -> str:
        """Replanning step 1: analyse ``exe`` and rewrite class Action (the plan is kept). The new script."""
        rev = replan_actions(self.model, self.script, exe, self.task.objects, corrections=self.corrections)
        self.analyses.append(rev.analysis)
        self.action_src = rev.action_src
        return self.script

    def replan(self, exe: str) -> str:
        """Replanning step 2: a new plan for the current actions, given ``exe`` of the old one. The new script."""
        self.plan_src = replan_plan(self.model, self.script, exe, self.goal_table, self.task.objects,
                                    corrections=self.corrections)
        return self.script
