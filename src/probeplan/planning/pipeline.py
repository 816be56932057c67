"""The offline planning pipeline for one task: domain, instance, plan, and both validators."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..domain import build_problem, write_pddl
from ..model import ProbeplanError, Task, optimal_plan_length
from ..validation import DEFAULT_TIMEOUT_S, PddlVerdict, ScriptVerdict, validate_pddl_plan, validate_script
from .base import DEFAULT_PLANNER, PlanningProblem, PlanResult, create_planner


@dataclass
class PlanReport:
    problem: PlanningProblem
    result: PlanResult
    pddl: PddlVerdict | None
    script: ScriptVerdict
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def optimal_length(self) -> int:
        return optimal_plan_length(self.problem.task.objects)

    @property
    def valid(self) -> bool:
        """Solved, accepted by unified-planning's validator and run as a success in the sandbox."""
        return self.result.solved and self.pddl is not None and self.pddl.valid and self.script.success

    @property
    def optimal(self) -> bool:
        """Valid and as short as any plan can be (every object needs its own steps; see docs/planning.md)."""
        return self.valid and len(self.result.plan) == self.optimal_length

    def to_dict(self) -> dict:
        return {
            "objects": [o.to_dict() for o in self.problem.task.objects],
            "instruction": self.problem.task.instruction,
            "plan": self.result.steps,
            "valid": self.valid,
            "optimal": self.optimal,
            "planner": self.result.planner,
            "warnings": self.problem.warnings + ([self.result.message] if self.result.message else []),
            "time_s": round(self.result.time_s, 4),
            "python_script": str(self.files["python_script"]) if "python_script" in self.files else self.result.script,
            "plan_length": len(self.result.plan),
            "optimal_length": self.optimal_length,
            "constraints": list(self.problem.domain.constraints),
            "pddl_validation": None if self.pddl is None else {"valid": self.pddl.valid, "reason": self.pddl.reason,
                                                               "validator": self.pddl.validator},
            "script_validation": self.script.to_dict(),
            "goal_table": self.problem.instance.goal_markdown(),
            "files": {k: str(v) for k, v in self.files.items()},
        }


def write_outputs(problem: PlanningProblem, result: PlanResult, up_problem, out_dir: Path) -> dict[str, Path]:
    """plan.py (the script), goal.md, plan.txt, domain.pddl and problem.pddl in ``out_dir``."""
    files = {"python_script": out_dir / "plan.py", "goal_table": out_dir / "goal.md", "plan": out_dir / "plan.txt"}
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        files["python_script"].write_text(result.script)
        files["goal_table"].write_text(problem.instance.goal_markdown())
        files["plan"].write_text("".join(f"{line}\n" for line in result.steps))
    except OSError as e:
        raise ProbeplanError(f"cannot write to {out_dir}: {e.strerror or e}") from None
    files["domain_pddl"], files["problem_pddl"] = write_pddl(up_problem, out_dir)
    return files


def plan_task(task: Task, planner: str = DEFAULT_PLANNER, out_dir: Path | None = None,
              timeout: float = DEFAULT_TIMEOUT_S) -> PlanReport:
    """Plan ``task`` offline and check the plan as PDDL and as a paper-style script."""
    problem = PlanningProblem.from_task(task)
    result = create_planner(planner).plan(problem)
    up_problem = build_problem(problem.domain, problem.instance)
    pddl = validate_pddl_plan(up_problem, result.plan.steps) if result.solved else None
    script = validate_script(result.script, problem.instance.goal, timeout)
    files = write_outputs(problem, result, up_problem, out_dir) if out_dir is not None else {}
    return PlanReport(problem, result, pddl, script, files)
