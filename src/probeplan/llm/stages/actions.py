"""Action generator (stage ``actions``): the ``Action`` class, A = LLM(D | Ψ, C).

Two messages: which fields of Object matter for the actions, then the class
itself, told the primitives Ψ and the rules C that apply to these objects.
"""

from __future__ import annotations

from typing import Sequence

from ...model import ProbeplanError, SceneObject
from ..chat import ChatModel
from ..context import constraint_lines, primitive_definitions
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..parsing import ParseFailure, extract_python
from ..script import ACTION_METHODS, action_methods, check_action_class, merge_action_class, missing_action_methods
from ..templates import definitions, render

STAGE = "actions"


def parse_action_class(text: str) -> str:
    """The Action class of an answer that holds all of it (a class, or the five methods alone)."""
    return check_action_class(extract_python(text, wants=("def ",), what="Action class"))


def parse_action_methods(text: str, *, wanted: str | None = None) -> dict[str, str]:
    """The Action methods an answer defines (a whole class, several methods, or one), name → source.
    With ``wanted``, the answer must define that method."""
    methods = action_methods(extract_python(text, wants=(f"def {wanted}" if wanted else "def ",),
                                            what=f"method {wanted}" if wanted else "Action class"))
    if wanted is not None and wanted not in methods:
        raise ParseFailure(f"the answer has no def {wanted}(self, obj, box)")
    return methods


def ask_action_class(chat: Conversation, prompt: str, objects: Sequence[SceneObject]) -> str:
    """Ask for class Action with ``prompt``; when the answer holds only some of the primitive methods (as
    GPT-4o answers, one method at a time), ask for each missing one and merge the answers into the class."""
    def read(text: str) -> tuple[str, dict[str, str]]:
        code = extract_python(text, wants=("def ",), what="Action class")
        return code, action_methods(code)

    first, methods = chat.ask(prompt, read)
    if not missing_action_methods(methods):
        return check_action_class(first)      # the whole class in one answer: kept as the model wrote it
    descriptions = definitions()["primitives"]
    for method in missing_action_methods(methods):
        written = ", ".join(m for m in methods if m in ACTION_METHODS) or "no primitive method yet"
        methods.update(chat.ask(render("actions.method", method=method, description=descriptions[method],
                                       constraints=constraint_lines(objects), written=written),
                                lambda t, m=method: parse_action_methods(t, wanted=m)))
    try:
        return check_action_class(merge_action_class(methods))
    except ParseFailure as e:
        raise ProbeplanError(f"stage {chat.stage}: the merged class Action is not usable ({e.reason})") from None


def generate_actions(model: ChatModel, object_src: str, objects: Sequence[SceneObject], *,
                     corrections: int = DEFAULT_CORRECTIONS) -> str:
    """Python source of class Action whose methods print ``<action> <name>`` or ``Cannot <action> <name>``.

    The model may answer with the whole class or with some methods only; missing methods are asked for
    one by one and merged into the class."""
    chat = Conversation(model, STAGE, corrections=corrections)
    chat.ask(render("actions.properties", object_src=object_src.strip()), free_text)
    return ask_action_class(chat, render("actions.code", object_src=object_src.strip(),
                                         primitives=primitive_definitions(),
                                         constraints=constraint_lines(objects)), objects)
