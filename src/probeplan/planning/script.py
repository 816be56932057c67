"""The complete paper-style script: domain, initial state and the action sequence under ``__main__``."""

from __future__ import annotations

from typing import Mapping

from ..instance import Instance
from ..model import Plan

DONE_MESSAGE = "All task planning is done"


def render_main(instance: Instance, plan: Plan, variables: Mapping[str, str] | None = None) -> str:
    """The ``if __name__ == "__main__":`` block that runs ``plan`` step by step.

    ``variables`` maps an object's name to the variable its instantiation uses, when the initial state
    is not the instance's own (a language model's, which may number the objects in its own order)."""
    lines = [
        'if __name__ == "__main__":',
        "    action = Action()",
        '    box = Box(index=0, name="box", object_type="box", in_bin_objects=[])',
        "",
    ]
    for step in plan.steps:
        var = variables[step.obj] if variables and step.obj in variables else instance.variable(step.obj)
        lines.append(f"    action.{step.action.value}({var}, box)")
    lines += ["", f'    print("{DONE_MESSAGE}")']
    return "\n".join(lines) + "\n"


def assemble_script(domain_python: str, instance: Instance, plan: Plan) -> str:
    """Domain source, then the objects' initial state, then the plan."""
    return "\n\n".join([domain_python.rstrip() + "\n", instance.initial_state_python(), render_main(instance, plan)])
