"""Planner benchmark: plan time for synthetic scenes of growing size.

A scene of N objects cycles through the paper's 14 objects (with their true
properties), so every property class occurs once N ≥ 14; repeated objects get the
``_2``, ``_3`` … suffixes.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Any

from .. import dataset
from ..model import Task, optimal_plan_length
from .base import DEFAULT_PLANNER, PlanningProblem, create_planner

TARGET_SIZE = 1000
TARGET_SECONDS = 5.0


def synthetic_task(size: int) -> Task:
    """``size`` objects drawn in turn from the paper's 14, with ground-truth properties."""
    objs = dataset.paper_objects()
    return dataset.truth_task(objs[i % len(objs)] for i in range(size))


def bench_planner(sizes: list[int], repeat: int = 3, planner: str = DEFAULT_PLANNER,
                  validate: bool = False, reduce_symmetry: bool = True) -> dict[str, Any]:
    """Median, min and max plan time per size (unified-planning is loaded before timing starts).

    ``reduce_symmetry=False`` times Fast Downward on the whole problem instead, for comparison.
    """
    from ..domain import build_problem, up_environment
    from ..validation import TrustedWorld, validate_pddl_plan, validate_script

    up_environment()
    engine = create_planner(planner, reduce_symmetry=reduce_symmetry)
    rows = []
    for size in sizes:
        problem = PlanningProblem.from_task(synthetic_task(size))
        results = [engine.plan(problem) for _ in range(max(repeat, 1))]
        times = [r.time_s for r in results]
        result = results[-1]
        row: dict[str, Any] = {
            "size": size,
            "plan_length": len(result.plan),
            "optimal_length": optimal_plan_length(problem.task.objects),
            "median_s": round(statistics.median(times), 4),
            "min_s": round(min(times), 4),
            "max_s": round(max(times), 4),
            "repeat": repeat,
        }
        row["optimal_length_reached"] = row["plan_length"] == row["optimal_length"]
        if validate:
            t0 = time.perf_counter()
            pddl = validate_pddl_plan(build_problem(problem.domain, problem.instance), result.plan.steps)
            row["pddl_valid"], row["pddl_validate_s"] = pddl.valid, round(time.perf_counter() - t0, 4)
            t0 = time.perf_counter()
            verdict = validate_script(result.script, None, timeout=60, world=TrustedWorld.from_task(problem.task))
            row["script_success"], row["script_validate_s"] = verdict.success, round(time.perf_counter() - t0, 4)
        rows.append(row)
    target = next((r for r in rows if r["size"] == TARGET_SIZE), None)
    return {
        "planner": engine.name,
        "symmetry_reduction": reduce_symmetry,
        "sizes": rows,
        "target": f"{TARGET_SIZE} objects in <= {TARGET_SECONDS:g} s",
        "target_met": None if target is None else target["median_s"] <= TARGET_SECONDS,
    }


#: ``bench validate``: one script validated, sandbox included, in at most this long (median).
VALIDATE_TARGET_S = 1.0


def bench_validate(repeat: int = 10, script: Path | None = None, instance: int = 15) -> dict[str, Any]:
    """``probeplan bench validate``: median, min and max wall-clock time of validating one script, ``repeat`` times.

    The script is ``script`` (judged against the objects it declares) or, by default, the offline
    pipeline's script for paper instance ``instance`` (judged against that instance). The first run
    also finds out whether bubblewrap can run; it is timed like the others.
    """
    from ..validation import TrustedWorld, read_script, validate_script

    if script is not None:
        source, world, label = read_script(script), None, str(script)
    else:
        task = dataset.instance_task(instance)
        source = create_planner().plan(PlanningProblem.from_task(task)).script
        world, label = TrustedWorld.from_task(task), f"paper instance {instance} (offline plan)"
    times, verdict = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        verdict = validate_script(source, None, 10.0, world)
        times.append(time.perf_counter() - t0)
    median = statistics.median(times)
    assert verdict is not None
    return {"script": label, "repeat": repeat, "median_s": round(median, 4), "min_s": round(min(times), 4),
            "max_s": round(max(times), 4), "success": verdict.success, "plan_length": len(verdict.plan),
            "isolation": verdict.isolation, "target": f"median <= {VALIDATE_TARGET_S:g} s", "target_met": median <= VALIDATE_TARGET_S}
