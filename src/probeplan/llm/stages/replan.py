"""Replanning (paper Sec. 4.3): A' = LLM(D, Exe | Ψ, C), then T' = LLM(D, A', S_init, S_goal, Exe).

Stage ``replan_actions`` (two messages) analyses the execution result and
rewrites class Action; stage ``replan_plan`` writes a new plan for the script
with the revised actions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from ...model import SceneObject
from ..chat import ChatModel
from ..context import constraint_lines, primitive_definitions
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..script import plan_of, without_plan
from ..templates import render
from .actions import ask_action_class
from .task_plan import parse_plan_block


@dataclass(frozen=True)
class ActionRevision:
    """The model's analysis of what went wrong, and the Action class it wrote after it."""

    analysis: str
    action_src: str


def _exe(exe: str) -> str:
    return exe.strip() or "(the script printed nothing)"


def replan_actions(model: ChatModel, script: str, exe: str, objects: Sequence[SceneObject], *,
                   corrections: int = DEFAULT_CORRECTIONS) -> ActionRevision:
    """Analyse ``exe`` (the output of running ``script``) and return a revised (or unchanged) Action class."""
    chat = Conversation(model, "replan_actions", corrections=corrections)
    rules = constraint_lines(objects)
    analysis = chat.ask(render("replan_actions.analyse", script=script.strip(), exe=_exe(exe), constraints=rules),
                        free_text)
    action_src = ask_action_class(chat, render("replan_actions.fix", primitives=primitive_definitions(),
                                               constraints=rules), objects)
    return ActionRevision(analysis, action_src)


def replan_plan(model: ChatModel, script: str, exe: str, goal_table: str, objects: Sequence[SceneObject], *,
                previous_plan: str | None = None, corrections: int = DEFAULT_CORRECTIONS) -> str:
    """A new plan block for ``script`` (already holding the revised actions), given the previous plan's
    output ``exe``. The previous plan defaults to the one in ``script``."""
    previous = previous_plan if previous_plan is not None else plan_of(script)
    chat = Conversation(model, "replan_plan", corrections=corrections)
    return chat.ask(render("replan_plan", script=without_plan(script).strip(),
                           previous_plan=previous.strip() or "(none)", exe=_exe(exe),
                           goal_table=goal_table.strip(), constraints=constraint_lines(objects),
                           primitives=primitive_definitions()), parse_plan_block)
