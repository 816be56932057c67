"""How every command's options are shown in ``--help``: one metavar style, and no type on flags.

The command line follows one convention for what stands after an option: an upper-case placeholder
(``N`` for a count or an integer, ``X`` for a number, ``FILE``, ``DIR``, ``PATH``, ``TEXT``, or a
list of the choices such as ``offline|llm``), and nothing at all after a flag. Options that give their
own ``metavar`` keep it; the others get the placeholder of their type here, so a command added later
follows the convention without doing anything. The ranges of ranged integers are still shown after it
(``N [x>=1]``).
"""

from __future__ import annotations

from typing import Any

#: The placeholder of an option without its own metavar, by the type's name.
PLACEHOLDERS = {"int": "N", "float": "X", "str": "TEXT", "path": "PATH", "file": "FILE", "dir": "DIR"}


def placeholder(option: Any, ctx: Any) -> str | None:
    """What ``--help`` shows after ``option``: its own metavar, the placeholder of its type, or nothing for a flag."""
    if getattr(option, "is_flag", False) or getattr(option, "count", False):
        return None
    if option.metavar is not None:
        return option.metavar
    try:
        text = _type_placeholder(option.type_descriptor)
    except Exception:                            # another typer's internals: fall back on a plain word
        text = "VALUE"
    return text + ("..." if option.nargs != 1 else "")


def _type_placeholder(descriptor: Any) -> str:
    if descriptor.is_choice:
        text = "|".join(str(c) for c in descriptor.choices or ())
    elif descriptor.is_path:
        text = PLACEHOLDERS.get(str(descriptor.path_type).lower(), "PATH")
    elif descriptor.is_ranged:
        text = PLACEHOLDERS.get(str(descriptor.ranged_type_name).lower(), "N")
    else:
        annotation = descriptor.annotation
        text = PLACEHOLDERS.get(getattr(annotation, "__name__", str(annotation)).lower(), "VALUE")
    return text


def install() -> None:
    """Make typer's help use :func:`placeholder` for every option (called once, when the CLI is imported)."""
    from typer import core

    if getattr(core.TyperOption, "_probeplan_placeholder", False):
        return
    core.TyperOption.display_type_rich = placeholder                     # type: ignore[method-assign]
    # An argument's own column already shows its name (NAME, SCRIPT.py): no type after it.
    core.TyperArgument.display_type_rich = lambda self, ctx: None        # type: ignore[method-assign]
    core.TyperOption._probeplan_placeholder = True                       # type: ignore[attr-defined]
