"""Action generator (stage ``actions``): the ``Action`` class, A = LLM(D | Ψ, C).

Two messages: which fields of Object matter for the actions, then the class
itself, told the primitives Ψ and the rules C that apply to these objects.
"""

from __future__ import annotations

from typing import Sequence

from ...model import SceneObject
from ..chat import ChatModel
from ..context import constraint_lines, primitive_definitions
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..parsing import extract_python
from ..script import check_action_class
from ..templates import render

STAGE = "actions"


def parse_action_class(text: str) -> str:
    """The Action class of an answer (a class, or the five methods alone)."""
    return check_action_class(extract_python(text, wants=("def pick",), what="Action class"))


def generate_actions(model: ChatModel, object_src: str, objects: Sequence[SceneObject], *,
                     corrections: int = DEFAULT_CORRECTIONS) -> str:
    """Python source of class Action whose methods print ``<action> <name>`` or ``Cannot <action> <name>``."""
    chat = Conversation(model, STAGE, corrections=corrections)
    chat.ask(render("actions.properties", object_src=object_src.strip()), free_text)
    return chat.ask(render("actions.code", object_src=object_src.strip(), primitives=primitive_definitions(),
                           constraints=constraint_lines(objects)), parse_action_class)
