"""The plan validator for paper-style Python scripts.

A script is executed in the sandbox (:mod:`.sandbox`), and its execution result Exe
is read the way the paper reads it: a syntax error stops everything, and every
printed line starting with ``Cannot`` is a semantic error (a violated precondition).
Whether the plan is any good is decided here, outside the sandbox: the steps the
script printed are replayed on the task's own domain from the true initial state
(:mod:`.trace`), so nothing the script does to its own objects, classes or output
can change the verdict.
"""

from __future__ import annotations

import ast
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..instance.goal_table import GoalTable, parse_goal_table
from ..model import ProbeplanError
from .guard import SCRIPT_FILENAME, PolicyViolation, check_tree
from .sandbox import MAX_SOURCE_BYTES, Limits, SandboxRun, run_in_sandbox
from .trace import ERROR_TAG, TraceJudgement, TrustedWorld, judge_trace, world_from_script

DEFAULT_TIMEOUT_S = 10.0
#: The longest wall-clock limit a script may be given (a day); longer values are almost certainly a mistake.
MAX_TIMEOUT_S = 86_400.0


@dataclass
class ScriptVerdict:
    """The validator's judgement of one script (the JSON of ``probeplan validate``)."""

    success: bool
    syntax_error: str | None
    semantic_errors: list[str]
    goal_reached: bool
    unreached: list[str]
    output: list[str]
    timed_out: bool
    blocked: str | None
    runtime_error: str | None = None
    goal_details: list[str] = field(default_factory=list)
    isolation: dict[str, Any] = field(default_factory=dict)
    plan: list[str] = field(default_factory=list)          # the steps rebuilt from the printed trace
    violations: list[str] = field(default_factory=list)    # steps the trusted domain does not allow
    lower_bound: int | None = None                         # no valid plan is shorter
    judged_against: str | None = None                      # "task" or "script's initial state"

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def exe(self) -> str:
        """The execution result as one text, the way it is fed back for replanning."""
        lines = list(self.output)
        for label, value in (("SyntaxError", self.syntax_error), ("Error", self.runtime_error),
                             ("Sandbox", self.blocked)):
            if value:
                lines.append(f"{label}: {value}")
        lines += [f"Not allowed: {v}" for v in self.violations]
        if not self.syntax_error and not self.blocked and not self.goal_reached:
            lines.append("Goal not reached: " + ("; ".join(self.goal_details) or ", ".join(self.unreached)))
        return "\n".join(lines)


def check_timeout(timeout: float) -> float:
    """A usable wall-clock limit, or a :class:`ProbeplanError` saying why not."""
    try:
        value = float(timeout)
    except (TypeError, ValueError):
        raise ProbeplanError(f"timeout must be a number of seconds, not {timeout!r}") from None
    if not math.isfinite(value) or value <= 0 or value > MAX_TIMEOUT_S:
        raise ProbeplanError(f"timeout must be a positive number of seconds up to {MAX_TIMEOUT_S:g}, "
                             f"not {timeout!r}")
    return value


def _not_run(output: list[str] | None = None, **kw: Any) -> ScriptVerdict:
    return ScriptVerdict(False, kw.pop("syntax_error", None), [], False, [], output or [], False,
                         kw.pop("blocked", None), **kw)


def verdict_from_run(run: SandboxRun, judgement: TraceJudgement | None, world_error: str | None = None) -> ScriptVerdict:
    """Combine what the sandbox reports about the process with the trusted judgement of its trace."""
    output = run.output.splitlines()
    syntax = run.message if run.status == "syntax_error" else None
    blocked = run.message if run.status in ("blocked", "stopped") else None
    runtime = run.message if run.status == "runtime_error" else None
    if judgement is None:
        tags = [line.strip() for line in output if line.strip().startswith(ERROR_TAG)]
        return ScriptVerdict(False, syntax, tags, False, [], output, run.timed_out, blocked, runtime,
                             [world_error or "no task to judge the plan against"], dict(run.isolation))
    success = (run.status == "ok" and not judgement.semantic_errors and judgement.plan_valid)
    return ScriptVerdict(success, syntax, judgement.semantic_errors, judgement.goal_reached, judgement.unreached,
                         output, run.timed_out, blocked, runtime, judgement.goal_details, dict(run.isolation),
                         judgement.plan, judgement.violations, judgement.lower_bound, judgement.world)


def validate_script(source: str, goal: GoalTable | None = None, timeout: float = DEFAULT_TIMEOUT_S,
                    world: TrustedWorld | None = None) -> ScriptVerdict:
    """Run ``source`` in the sandbox and judge the plan it prints against ``world``.

    ``world`` is the task's domain, objects and goal (:meth:`TrustedWorld.from_task`);
    without it the objects and properties are read from the script's own initial-state
    literals. ``goal`` replaces the world's goal (default: every object in the bin and,
    by rule 2, every compressible one pushed).
    """
    timeout = check_timeout(timeout)
    if not isinstance(source, str):
        raise ProbeplanError("a plan script must be text")
    if len(source.encode("utf-8", "replace")) > MAX_SOURCE_BYTES:
        return _not_run(blocked=f"refused: the script is larger than {MAX_SOURCE_BYTES} bytes")
    # The syntax and the static check are judged here, where the script cannot interfere.
    try:
        tree = ast.parse(source, SCRIPT_FILENAME)
    except SyntaxError as e:
        return _not_run(syntax_error=f"line {e.lineno}: {e.msg}")
    except (RecursionError, MemoryError, ValueError) as e:
        return _not_run(syntax_error=f"the script cannot be parsed: {type(e).__name__}")
    try:
        check_tree(tree)
    except PolicyViolation as e:
        return _not_run(blocked=f"refused: {e}")
    except RecursionError:
        return _not_run(blocked="refused: the script is nested too deeply")
    world_error = None
    if world is None:
        try:
            world = world_from_script(tree, goal)
        except ProbeplanError as e:
            world_error = str(e)
    run = run_in_sandbox(source, None, Limits(timeout_s=timeout))
    judgement = judge_trace(run.output.splitlines(), world, goal) if world is not None else None
    return verdict_from_run(run, judgement, world_error)


def read_script(path: Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProbeplanError(f"cannot read script {path}: no such file") from None
    except IsADirectoryError:
        raise ProbeplanError(f"cannot read script {path}: it is a directory") from None
    except UnicodeDecodeError:
        raise ProbeplanError(f"cannot read script {path}: not UTF-8 text") from None
    except OSError as e:
        raise ProbeplanError(f"cannot read script {path}: {e.strerror or e}") from None


def read_goal_table(path: Path) -> GoalTable:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ProbeplanError(f"cannot read goal table {path}: {getattr(e, 'strerror', None) or e}") from None
    try:
        return parse_goal_table(text)
    except ProbeplanError as e:
        raise ProbeplanError(f"{path}: {e}") from None


def validate_script_file(path: Path, goal_path: Path | None = None, timeout: float = DEFAULT_TIMEOUT_S,
                         world: TrustedWorld | None = None) -> ScriptVerdict:
    """:func:`validate_script` on a file, with an optional Markdown goal table file."""
    timeout = check_timeout(timeout)
    source = read_script(path)
    goal = read_goal_table(goal_path) if goal_path else None
    return validate_script(source, goal, timeout, world)
