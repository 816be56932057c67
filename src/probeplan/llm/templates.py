"""The prompt templates: versioned files in ``probeplan/llm/prompts``, filled with ``$field`` values.

A template is ``<name>.<version>.md``; an HTML comment at its top says what it
is for and is not sent. ``$`` placeholders (``string.Template``) are used
because the templates hold Python code full of braces.
"""

from __future__ import annotations

import re
import string
from functools import lru_cache
from importlib import resources


from ..model import ProbeplanError
from ..fileio import load_yaml

#: The prompt set in use; cassettes record it so a replay can tell which prompts produced its answers.
PROMPT_VERSION = "v1"


def _prompt_dir():
    return resources.files("probeplan.llm").joinpath("prompts")


@lru_cache
def template_text(name: str, version: str = PROMPT_VERSION) -> str:
    path = _prompt_dir().joinpath(f"{name}.{version}.md")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProbeplanError(f"no prompt template {name}.{version}.md") from None
    return re.sub(r"\A\s*<!--.*?-->\s*", "", text, flags=re.S)


def template_names(version: str = PROMPT_VERSION) -> list[str]:
    suffix = f".{version}.md"
    return sorted(p.name[: -len(suffix)] for p in _prompt_dir().iterdir() if p.name.endswith(suffix))


def template_fields(name: str, version: str = PROMPT_VERSION) -> set[str]:
    """The ``$field`` names a template needs."""
    t = string.Template(template_text(name, version))
    return {m.group("named") or m.group("braced") for m in t.pattern.finditer(t.template)
            if m.group("named") or m.group("braced")}


def render(name: str, version: str = PROMPT_VERSION, /, **fields: object) -> str:
    """The template filled in; a missing field is an error naming it, never a half-filled prompt."""
    try:
        return string.Template(template_text(name, version)).substitute({k: str(v) for k, v in fields.items()}).strip()
    except KeyError as e:
        raise ProbeplanError(f"prompt {name}.{version}: no value for ${e.args[0]}") from None
    except ValueError as e:
        raise ProbeplanError(f"prompt {name}.{version}: {e}") from None


@lru_cache
def definitions(version: str = PROMPT_VERSION) -> dict:
    """The definitions D (dimensions, shapes, irreversibility note, primitives) of the prompt set."""
    path = _prompt_dir().joinpath(f"definitions.{version}.yaml")
    return load_yaml(path.read_text(encoding="utf-8"))
