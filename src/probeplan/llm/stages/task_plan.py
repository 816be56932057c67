"""Task planner (stage ``task_plan``): the plan as the script's ``if __name__ == "__main__":`` block.

Two messages: the model first explains the script and the goal in its own
words, then writes the plan obeying the rules (T = LLM(D, A, S_init, S_goal)).
"""

from __future__ import annotations

from typing import Sequence

from ...model import SceneObject
from ..chat import ChatModel
from ..context import constraint_lines, primitive_definitions
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..parsing import extract_python
from ..script import check_plan_block, without_plan
from ..templates import render

STAGE = "task_plan"


def parse_plan_block(text: str) -> str:
    return check_plan_block(extract_python(text, wants=("__main__",), what="plan"))


def task_plan(model: ChatModel, script: str, goal_table: str, objects: Sequence[SceneObject], *,
              corrections: int = DEFAULT_CORRECTIONS) -> str:
    """The plan block for ``script`` (Object, Box, Action and the instantiations; a plan in it is ignored)."""
    chat = Conversation(model, STAGE, corrections=corrections)
    chat.ask(render("task_plan.understand", script=without_plan(script).strip(), goal_table=goal_table.strip()),
             free_text)
    return chat.ask(render("task_plan.plan", constraints=constraint_lines(objects),
                           primitives=primitive_definitions()), parse_plan_block)
