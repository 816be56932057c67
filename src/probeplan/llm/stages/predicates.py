"""Predicate generator (stage ``predicates``): the ``Object`` and ``Box`` dataclasses, D = LLM(O)."""

from __future__ import annotations

from typing import Sequence

from ...model import SceneObject
from ..chat import ChatModel
from ..context import object_predicate_lines, present_properties
from ..conversation import DEFAULT_CORRECTIONS, Conversation
from ..parsing import extract_python
from ..script import check_object_classes
from ..templates import render

STAGE = "predicates"


def generate_predicates(model: ChatModel, objects: Sequence[SceneObject], *,
                        corrections: int = DEFAULT_CORRECTIONS) -> str:
    """Python source of the dataclasses Object (a boolean per property present) and Box."""
    fields = ", ".join(p.value for p in present_properties(objects)) or "none"
    prompt = render("predicates", objects=object_predicate_lines(objects), property_fields=fields)
    chat = Conversation(model, STAGE, corrections=corrections)
    return chat.ask(prompt, lambda t: check_object_classes(
        extract_python(t, wants=("class Object", "class Box"), what="object classes"), objects))
