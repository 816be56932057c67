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
    return _type_placeholder(option.type) + ("..." if option.nargs != 1 else "")


def _type_placeholder(ptype: Any) -> str:
    """The placeholder of a click parameter type (``typer._click.types``)."""
    choices = getattr(ptype, "choices", None)
    if choices is not None:
        return "|".join(str(c) for c in choices)
    if hasattr(ptype, "dir_okay") and hasattr(ptype, "file_okay"):
        return "DIR" if not ptype.file_okay else "FILE" if not ptype.dir_okay else "PATH"
    name = str(getattr(ptype, "name", "")).lower()
    if name.startswith("int"):                  # "integer", "int range"
        return "N"
    if name.startswith("float"):
        return "X"
    return PLACEHOLDERS.get(name, "TEXT" if name in ("text", "string") else "VALUE")


def install() -> None:
    """Make typer's help use :func:`placeholder` for every option (called once, when the CLI is imported).

    typer (kept below 0.29, pyproject.toml) shows an option's ``make_metavar()`` and an argument's type
    metavar; both are routed here. An argument's own column already shows its name (NAME, SCRIPT.py), so no
    type is shown after it.
    """
    from typer import core
    from typer._click import types

    if getattr(core.TyperOption, "_probeplan_placeholder", False):
        return

    def make_metavar(self: Any, ctx: Any, **_: Any) -> str:
        return placeholder(self, ctx) or ""

    core.TyperOption.make_metavar = make_metavar                         # type: ignore[method-assign]
    core.TyperOption.display_type_rich = placeholder                     # type: ignore[attr-defined]
    core.TyperArgument.display_type_rich = lambda self, ctx: None        # type: ignore[attr-defined]

    def quiet_for_arguments(method: Any) -> Any:
        def get_metavar(self: Any, param: Any, ctx: Any = None, **kw: Any) -> Any:
            if isinstance(param, core.TyperArgument):
                return ""
            return method(self, param, ctx=ctx, **kw)
        return get_metavar

    pending = [types.ParamType]
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        if "get_metavar" in cls.__dict__:
            cls.get_metavar = quiet_for_arguments(cls.__dict__["get_metavar"])
    core.TyperOption._probeplan_placeholder = True                       # type: ignore[attr-defined]
