"""The plan validator for paper-style Python scripts.

A script is executed in the sandbox (:mod:`.sandbox`); its execution result Exe
is read the way the paper reads it: a syntax error stops everything, every printed
line starting with ``Cannot`` is a semantic error (a violated precondition), and the
goal is reached when every ``Object`` instance is in the bin, or when the states a
goal table asks for hold.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..instance.goal_table import GoalTable, parse_goal_table
from ..model import ProbeplanError
from .sandbox import Limits, SandboxRun, run_in_sandbox

ERROR_TAG = "Cannot"
DEFAULT_TIMEOUT_S = 10.0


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
    isolation: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return asdict(self)

    @property
    def exe(self) -> str:
        """The execution result as one text, the way it is fed back for replanning."""
        lines = list(self.output)
        for label, value in (("SyntaxError", self.syntax_error), ("Error", self.runtime_error),
                             ("Sandbox", self.blocked)):
            if value:
                lines.append(f"{label}: {value}")
        if not self.syntax_error and not self.blocked and not self.goal_reached:
            lines.append("Goal not reached: " + ("; ".join(self.goal_details) or ", ".join(self.unreached)))
        return "\n".join(lines)


def verdict_from_run(run: SandboxRun) -> ScriptVerdict:
    output = run.output.splitlines()
    semantic = [line.strip() for line in output if line.strip().startswith(ERROR_TAG)]
    syntax = run.message if run.status == "syntax_error" else None
    blocked = run.message if run.status in ("blocked", "stopped") else None
    runtime = run.message if run.status == "runtime_error" else None
    goal = run.goal_reached and run.status in ("ok", "runtime_error")
    success = run.status == "ok" and not semantic and goal
    return ScriptVerdict(success, syntax, semantic, goal, list(run.unreached), output, run.timed_out, blocked,
                         runtime, list(run.goal_details), dict(run.isolation))


def validate_script(source: str, goal: GoalTable | None = None, timeout: float = DEFAULT_TIMEOUT_S) -> ScriptVerdict:
    """Run ``source`` in the sandbox and judge it against ``goal`` (default: every ``Object`` in the bin)."""
    if timeout <= 0:
        raise ProbeplanError(f"timeout must be positive, not {timeout:g}")
    run = run_in_sandbox(source, goal.to_dict() if goal else None, Limits(timeout_s=timeout))
    return verdict_from_run(run)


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


def validate_script_file(path: Path, goal_path: Path | None = None,
                         timeout: float = DEFAULT_TIMEOUT_S) -> ScriptVerdict:
    """:func:`validate_script` on a file, with an optional Markdown goal table file."""
    source = read_script(path)
    goal = read_goal_table(goal_path) if goal_path else None
    return validate_script(source, goal, timeout)
