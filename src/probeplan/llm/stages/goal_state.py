"""Goal state descriptor (stage ``goal_state``): the goal as a Markdown table, S_goal = LLM(O, L)."""

from __future__ import annotations

from typing import Sequence

from ...instance import goal_table
from ...model import DEFAULT_INSTRUCTION, ProbeplanError, SceneObject
from ..chat import ChatModel
from ..context import object_records
from ..conversation import DEFAULT_CORRECTIONS, Conversation
from ..parsing import ParseFailure, parse_goal_table
from ..script import object_schema
from ..templates import render

STAGE = "goal_state"


def parse_goal(text: str, names: Sequence[str], fields: Sequence[str] | None = None) -> str:
    """The goal table of an answer: it lists exactly ``names`` (by name, in any order), the validator can
    read every cell and, with ``fields`` (those of the script's Object class), every state column is one
    of them (``Packed`` is ``in_bin``)."""
    table = parse_goal_table(text, names).to_markdown()
    try:
        parsed = goal_table.parse_goal_table(table)
    except ProbeplanError as e:
        raise ParseFailure(str(e)) from None
    if fields is not None:
        unknown = [goal_table.label_for_predicate(p) + f" ({p})" for p in parsed.predicates if p not in fields]
        if unknown:
            raise ParseFailure(f"the goal table's column(s) {', '.join(unknown)} are not fields of class Object "
                               f"(its fields are {', '.join(fields)}); use only those, e.g. Packed for in_bin")
    return table


def goal_state(model: ChatModel, objects: Sequence[SceneObject], instruction: str = DEFAULT_INSTRUCTION, *,
               object_src: str | None = None, corrections: int = DEFAULT_CORRECTIONS) -> str:
    """The goal table (Markdown, one row per object, cells True / False / -), re-rendered with aligned columns.

    With ``object_src`` (the script's Object and Box classes) its state columns must be fields of Object."""
    names = [o.name for o in objects]
    fields = object_schema(object_src).fields if object_src else None
    prompt = render("goal_state", records=object_records(objects), instruction=instruction.strip())
    chat = Conversation(model, STAGE, corrections=corrections)
    return chat.ask(prompt, lambda t: parse_goal(t, names, fields))
