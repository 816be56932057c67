"""The plan validator: paper-style Python scripts in a sandbox, PDDL plans through unified-planning.

- :func:`validate_script` / :func:`validate_script_file` → :class:`ScriptVerdict`
- :func:`validate_pddl_plan` → :class:`PddlVerdict`
- :func:`run_in_sandbox` — the sandbox itself (:class:`Limits`, :class:`SandboxRun`); :func:`prepare_sandbox`
  checks ahead, on a thread, that it can start
- :func:`judge_trace` — the trusted verdict on a printed trace against a :class:`TrustedWorld`
"""

from .pddl import PddlVerdict, to_up_plan, validate_pddl_plan
from .sandbox import Limits, SandboxRun, SandboxStatus, prepare as prepare_sandbox, run_in_sandbox
from .script import (
    DEFAULT_TIMEOUT_S, ScriptVerdict, check_timeout, read_goal_table, read_script, validate_script,
    validate_script_file, verdict_from_run,
)
from .trace import ERROR_TAG, TraceJudgement, TrustedWorld, judge_trace, world_from_script

__all__ = [
    "DEFAULT_TIMEOUT_S", "ERROR_TAG", "Limits", "PddlVerdict", "SandboxRun", "SandboxStatus", "ScriptVerdict", "TraceJudgement",
    "TrustedWorld", "check_timeout", "judge_trace", "prepare_sandbox", "read_goal_table", "read_script", "run_in_sandbox",
    "to_up_plan", "validate_pddl_plan", "validate_script", "validate_script_file", "verdict_from_run",
    "world_from_script",
]
