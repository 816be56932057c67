"""Goal state descriptor (stage ``goal_state``): the goal as a Markdown table, S_goal = LLM(O, L)."""

from __future__ import annotations

from typing import Sequence

from ...model import DEFAULT_INSTRUCTION, SceneObject
from ..chat import ChatModel
from ..context import object_records
from ..conversation import DEFAULT_CORRECTIONS, Conversation
from ..parsing import parse_goal_table
from ..templates import render

STAGE = "goal_state"


def goal_state(model: ChatModel, objects: Sequence[SceneObject], instruction: str = DEFAULT_INSTRUCTION, *,
               corrections: int = DEFAULT_CORRECTIONS) -> str:
    """The goal table (Markdown, one row per object), re-rendered with aligned columns."""
    names = [o.name for o in objects]
    prompt = render("goal_state", records=object_records(objects), instruction=instruction.strip())
    chat = Conversation(model, STAGE, corrections=corrections)
    return chat.ask(prompt, lambda t: parse_goal_table(t, names).to_markdown())
