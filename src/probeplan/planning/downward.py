"""Fast Downward run directly on PDDL text: the planner up-fast-downward ships, called the way it calls it.

unified-planning's planner interface would load its whole engine stack (about
a second of imports) to hand Fast Downward two PDDL files; here the same files
(:func:`probeplan.domain.render_pddl`) go to the same translator and search with
the same search configuration, so the plans are the same, and the statuses are
named as unified-planning names them. The two are started directly, the way
Fast Downward's driver script starts them, which spares a third interpreter.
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

#: Each engine's search options, as up-fast-downward asks its driver for them: A* with LM-cut, and the
#: driver's ``lama-first`` alias written out (its spaces and line breaks dropped, as the driver drops them).
SEARCH = {
    "fast-downward-opt": ["--search", "astar(lmcut())"],
    "fast-downward": ["--search",
                      "let(hlm,eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),"
                      "cost_type=one),let(hff,eval_modify_costs(ff(),cost_type=one),lazy_greedy([hff,hlm],"
                      "preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"],
}
#: What a solved run guarantees, and what a run without a plan proves (unified-planning's status names).
SOLVED = {"fast-downward-opt": "SOLVED_OPTIMALLY", "fast-downward": "SOLVED_SATISFICING"}
NO_PLAN = {"fast-downward-opt": "UNSOLVABLE_PROVEN", "fast-downward": "UNSOLVABLE_INCOMPLETELY"}
#: The code the driver passes on for a translator that crashed without saying why (its own exit code 1).
TRANSLATE_CRITICAL_ERROR = 30
#: Fast Downward's exit codes (https://www.fast-downward.org/ExitCodes) that are not a success.
EXIT_STATUS = {10: "UNSOLVABLE_PROVEN", 11: "UNSOLVABLE_PROVEN", 12: "UNSOLVABLE_INCOMPLETELY",
               13: "UNSOLVABLE_INCOMPLETELY", 34: "UNSUPPORTED_PROBLEM", 21: "TIMEOUT", 23: "TIMEOUT",
               20: "MEMOUT", 22: "MEMOUT", 24: "MEMOUT"}


@dataclass(frozen=True)
class DownwardRun:
    steps: list[tuple[str, str]] | None     # (action, PDDL object name) per step; None when no plan was found
    status: str
    returncode: int


def build() -> Path:
    """The ``bin`` folder of Fast Downward's release build inside up-fast-downward (found without importing it)."""
    spec = find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise ProbeplanError("Fast Downward is not installed (pip install up-fast-downward)")
    bin_dir = Path(list(spec.submodule_search_locations)[0]) / "downward" / "builds" / "release" / "bin"
    for part in ("downward", "fast_downward"):
        if not (bin_dir / part).exists():
            raise ProbeplanError(f"Fast Downward's build is incomplete: {bin_dir / part} is missing")
    return bin_dir


def run_downward(engine: str, domain_text: str, problem_text: str) -> DownwardRun:
    """Plan with Fast Downward's ``engine`` configuration on the two PDDL texts.

    Everything is written in a temporary directory of its own, the translated task too
    (``--sas-file``), so planners started side by side never read each other's files.
    """
    if engine not in SEARCH:
        raise ProbeplanError(f"unknown Fast Downward engine {engine!r} (known: {', '.join(SEARCH)})")
    bin_dir = build()
    with tempfile.TemporaryDirectory(prefix="probeplan-fd-") as tmp:
        d = Path(tmp)
        (d / "domain.pddl").write_text(domain_text)
        (d / "problem.pddl").write_text(problem_text)
        plan_file, sas_file = d / "plan.txt", d / "output.sas"
        code = _translate(bin_dir, d / "domain.pddl", d / "problem.pddl", sas_file, tmp)
        if code == 0:
            with open(sas_file, "rb") as task:
                code = subprocess.run([str(bin_dir / "downward"), *SEARCH[engine], "--internal-plan-file", str(plan_file)],
                                      stdin=task, cwd=tmp, capture_output=True).returncode
        steps: list[tuple[str, str]] | None = None
        if plan_file.is_file():
            steps = []
            for line in plan_file.read_text(encoding="utf-8-sig").splitlines():
                line = line.strip()
                if line.startswith("(") and line.endswith(")"):
                    action, *args = line[1:-1].split()
                    steps.append((action, args[0] if args else ""))
    if code in (0, 1, 2, 3):
        status = SOLVED[engine] if steps is not None else NO_PLAN[engine]
    else:
        status, steps = EXIT_STATUS.get(code, "INTERNAL_ERROR"), None
    return DownwardRun(steps, status, code)


def _translate(bin_dir: Path, domain: Path, problem: Path, sas_file: Path, cwd: str) -> int:
    """Fast Downward's translator, PDDL → ``sas_file``; its exit code as the driver would pass it on."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in (str(bin_dir), os.environ.get("PYTHONPATH", "")) if p))
    code = subprocess.run([sys.executable, "-m", "fast_downward.translate", str(domain), str(problem),
                           "--sas-file", str(sas_file)], cwd=cwd, capture_output=True, env=env).returncode
    return TRANSLATE_CRITICAL_ERROR if code == 1 else code
