"""Fast Downward run directly on PDDL text: the planner up-fast-downward ships, called the way it calls it.

unified-planning's planner interface would load its whole engine stack (about
a second of imports) to hand Fast Downward two PDDL files; here the same files
(:func:`probeplan.domain.render_pddl`) go to the same driver with the same search
configuration, so the plans are the same, and the statuses are named as
unified-planning names them.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from importlib.util import find_spec
from pathlib import Path

from ..model import ProbeplanError

#: Each engine's driver options, as up-fast-downward sets them.
SEARCH = {
    "fast-downward-opt": ["--search-options", "--search", "astar(lmcut())"],
    "fast-downward": ["--alias", "lama-first"],
}
#: What a solved run guarantees, and what a run without a plan proves (unified-planning's status names).
SOLVED = {"fast-downward-opt": "SOLVED_OPTIMALLY", "fast-downward": "SOLVED_SATISFICING"}
NO_PLAN = {"fast-downward-opt": "UNSOLVABLE_PROVEN", "fast-downward": "UNSOLVABLE_INCOMPLETELY"}
#: Fast Downward's exit codes (https://www.fast-downward.org/ExitCodes) that are not a success.
EXIT_STATUS = {10: "UNSOLVABLE_PROVEN", 11: "UNSOLVABLE_PROVEN", 12: "UNSOLVABLE_INCOMPLETELY",
               13: "UNSOLVABLE_INCOMPLETELY", 34: "UNSUPPORTED_PROBLEM", 21: "TIMEOUT", 23: "TIMEOUT",
               20: "MEMOUT", 22: "MEMOUT", 24: "MEMOUT"}


@dataclass(frozen=True)
class DownwardRun:
    steps: list[tuple[str, str]] | None     # (action, PDDL object name) per step; None when no plan was found
    status: str
    returncode: int


def driver() -> Path:
    """Fast Downward's driver script inside the installed up-fast-downward (found without importing it)."""
    spec = find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise ProbeplanError("Fast Downward is not installed (pip install up-fast-downward)")
    script = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not script.is_file():
        raise ProbeplanError(f"Fast Downward's driver is missing: {script}")
    return script


def run_downward(engine: str, domain_text: str, problem_text: str) -> DownwardRun:
    """Plan with Fast Downward's ``engine`` configuration on the two PDDL texts.

    Everything is written in a temporary directory of its own, the translated task too
    (``--sas-file``), so planners started side by side never read each other's files.
    """
    if engine not in SEARCH:
        raise ProbeplanError(f"unknown Fast Downward engine {engine!r} (known: {', '.join(SEARCH)})")
    with tempfile.TemporaryDirectory(prefix="probeplan-fd-") as tmp:
        d = Path(tmp)
        (d / "domain.pddl").write_text(domain_text)
        (d / "problem.pddl").write_text(problem_text)
        plan_file = d / "plan.txt"
        cmd = [sys.executable, str(driver()), "--sas-file", str(d / "output.sas"), "--plan-file", str(plan_file),
               "--log-level", "info"]
        search = SEARCH[engine]
        if search[0] == "--alias":
            cmd += search + [str(d / "domain.pddl"), str(d / "problem.pddl")]
        else:
            cmd += [str(d / "domain.pddl"), str(d / "problem.pddl")] + search
        proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, env=dict(os.environ))
        steps: list[tuple[str, str]] | None = None
        if plan_file.is_file():
            steps = []
            for line in plan_file.read_text(encoding="utf-8-sig").splitlines():
                line = line.strip()
                if line.startswith("(") and line.endswith(")"):
                    action, *args = line[1:-1].split()
                    steps.append((action, args[0] if args else ""))
    code = proc.returncode
    if code in (0, 1, 2, 3):
        status = SOLVED[engine] if steps is not None else NO_PLAN[engine]
    else:
        status, steps = EXIT_STATUS.get(code, "INTERNAL_ERROR"), None
    return DownwardRun(steps, status, code)
