"""``probeplan bench validate``: how long validating one plan script takes, sandbox included."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

TARGET_S = 1.0


def bench_validate(repeat: int = 10, script: Path | None = None, instance: int = 15) -> dict:
    """Median, min and max wall-clock time of :func:`validate_script` on one script, ``repeat`` times.

    The script is ``script`` (judged against the objects it declares) or, by default, the offline
    pipeline's script for paper instance ``instance`` (judged against that instance). The first run
    also finds out whether bubblewrap can run; it is timed like the others.
    """
    from .. import dataset
    from ..planning import PlanningProblem, create_planner
    from .script import read_script, validate_script
    from .trace import TrustedWorld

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
            "isolation": verdict.isolation, "target": f"median <= {TARGET_S:g} s", "target_met": median <= TARGET_S}
