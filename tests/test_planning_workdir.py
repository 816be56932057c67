"""Fast Downward keeps its intermediate files to itself, so planners can run side by side in one directory."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

from probeplan import dataset
from probeplan.model import optimal_plan_length
from probeplan.planning import PlanningProblem, create_planner


def _plan_length(instance: int) -> tuple[int, int]:
    task = dataset.instance_task(instance)
    result = create_planner("fast-downward-opt").plan(PlanningProblem.from_task(task))
    return len(result.plan), optimal_plan_length(task.objects)


def test_planning_leaves_nothing_in_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    got, best = _plan_length(15)
    assert got == best
    assert list(tmp_path.iterdir()) == []


def test_planners_in_one_directory_do_not_read_each_others_task(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    instances = [8, 1, 24, 36, 8, 1]
    with ThreadPoolExecutor(max_workers=3) as pool:
        results = list(pool.map(_plan_length, instances))
    assert all(got == best for got, best in results), results
