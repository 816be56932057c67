"""Initial state descriptor (stage ``initial_state``): Object instantiations, S_init = LLM(O, D)."""

from __future__ import annotations

from typing import Sequence

from ...model import SceneObject
from ..chat import ChatModel
from ..context import object_records
from ..conversation import DEFAULT_CORRECTIONS, Conversation
from ..parsing import extract_python
from ..script import check_instantiations, object_schema
from ..templates import render

STAGE = "initial_state"


def initial_state(model: ChatModel, objects: Sequence[SceneObject], object_src: str, *,
                  failure: str | None = None, corrections: int = DEFAULT_CORRECTIONS) -> str:
    """``objectN = Object(...)`` lines, one per object (known by its name), checked against the Object
    class and the objects' properties. ``failure``: the execution result of a script whose initial state
    was wrong, when the replanning loop asks for it again."""
    schema = object_schema(object_src)
    prompt = render("initial_state", records=object_records(objects), object_src=object_src.strip())
    if failure:
        prompt += "\n\n" + render("initial_state.again", exe=failure.strip())
    chat = Conversation(model, STAGE, corrections=corrections)
    return chat.ask(prompt, lambda t: check_instantiations(
        extract_python(t, wants=("Object(",), what="initial state"), objects, schema))
