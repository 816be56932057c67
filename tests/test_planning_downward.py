"""The PDDL rendered without unified-planning, and Fast Downward run on it directly, against unified-planning's own
writer and engine: the same text, the same plans."""

from __future__ import annotations

import random
import subprocess
import sys
from dataclasses import replace

import pytest

from probeplan import dataset
from probeplan.domain import build_problem, compile_domain, pddl_texts, render_pddl
from probeplan.instance import describe_instance
from probeplan.model import Task
from probeplan.planning import PlanningProblem, create_planner, representative_task
from probeplan.planning.benchmark import synthetic_task
from probeplan.planning.fast_downward import FastDownwardPlanner


def _tasks() -> list[Task]:
    objs = dataset.paper_objects()
    rng = random.Random(15)
    tasks = [dataset.instance_task(n) for n in dataset.INSTANCE_NUMBERS]
    tasks += [dataset.truth_task([o]) for o in objs]
    tasks += [dataset.truth_task(rng.sample(objs, k)) for k in (2, 3, 5, 8) for _ in range(3)]
    tasks += [synthetic_task(n) for n in (14, 29)]
    return tasks + [representative_task(t)[0] for t in tasks]


def _pair(task: Task):
    domain = compile_domain(task)
    return domain, describe_instance(task, domain)


def test_the_pddl_text_is_unified_planning_writers_text():
    for task in _tasks():
        domain, instance = _pair(task)
        assert render_pddl(domain, instance) == pddl_texts(build_problem(domain, instance)), task.to_dict()


def test_a_goal_with_a_false_state_needs_negative_preconditions_in_both():
    domain, instance = _pair(dataset.truth_task([dataset.paper_objects()[0]]))   # no negated precondition at all
    row = instance.goal.rows[0]
    negated = replace(instance, goal=replace(instance.goal, rows=[replace(row, states={**row.states, "is_bent": False})]))
    ours = render_pddl(domain, negated)
    assert ours == pddl_texts(build_problem(domain, negated))
    assert "(not (is_bent" in ours[1]


def test_the_goal_action_form_is_what_the_optimal_engine_is_given():
    from up_fast_downward.utils import introduce_artificial_goal_action
    from unified_planning.io import PDDLWriter

    for task in _tasks()[::6]:
        domain, instance = _pair(task)
        modified, _, _ = introduce_artificial_goal_action(build_problem(domain, instance))
        writer = PDDLWriter(modified)
        theirs_domain, theirs_problem = writer.get_domain(), writer.get_problem()
        ours_domain, ours_problem = render_pddl(domain, instance, goal_action=True)
        assert ours_problem == theirs_problem
        # the constants are printed from a set: the same names, in an order that depends on hashing
        strip = lambda text: [l if " - obj" not in l or "?" in l else " ".join(sorted(l.split())) for l in text.splitlines()]
        assert strip(ours_domain) == strip(theirs_domain)


def test_names_pddl_would_rename_go_through_unified_planning(monkeypatch):
    from probeplan.domain import pddl as pddl_module
    from probeplan.planning import fast_downward

    domain, instance = _pair(dataset.instance_task(3))
    assert pddl_module.pddl_object_names(domain, instance) == {o.name: o.name.lower() for o in instance.objects}
    direct = create_planner("fast-downward-opt").plan(PlanningProblem.from_task(dataset.instance_task(3)))
    monkeypatch.setattr(fast_downward, "pddl_object_names", lambda *a: None)
    monkeypatch.setattr(pddl_module, "render_pddl", lambda *a, **k: None)
    through = create_planner("fast-downward-opt").plan(PlanningProblem.from_task(dataset.instance_task(3)))
    assert through.steps == direct.steps and through.details["status"] == "SOLVED_OPTIMALLY"
    assert pddl_module.pddl_for(domain, instance) == pddl_texts(build_problem(domain, instance))


@pytest.mark.parametrize("engine", ["fast-downward-opt", "fast-downward"])
def test_fast_downward_run_directly_plans_what_unified_planning_planned(engine):
    planner = FastDownwardPlanner(engine)
    objs = dataset.paper_objects()
    tasks = [dataset.instance_task(n) for n in (1, 15, 38)] + [dataset.truth_task(objs[::2]), synthetic_task(29)]
    for task in tasks:
        rep, _ = representative_task(task)
        domain, instance = _pair(rep)
        direct, status = planner._solve(domain, instance)
        through, up_status = planner._solve_through_unified_planning(build_problem(domain, instance))
        assert direct == through and status == up_status, task.to_dict()


def test_no_plan_is_reported_as_unified_planning_names_it():
    from probeplan.planning.downward import run_downward

    domain, instance = _pair(dataset.truth_task([dataset.paper_objects()[0]]))
    d, p = render_pddl(domain, instance)
    impossible = p.replace("(:goal (and ", "(:goal (and (holding " + instance.objects[0].name.lower() + ") (handempty)")
    run = run_downward("fast-downward-opt", d, impossible)
    assert run.steps is None and run.status in ("UNSOLVABLE_PROVEN", "UNSOLVABLE_INCOMPLETELY")


def test_planning_a_run_loads_no_unified_planning():
    code = ("import sys; from probeplan import dataset; from probeplan.planning import PlanningConfig, solve; "
            "o = solve(dataset.instance_task(15), PlanningConfig()); "
            "print(o.valid, bool(o.pddl), [m for m in ('unified_planning', 'networkx', 'scipy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True True []"


def test_the_search_options_are_the_drivers_own():
    """The engines' options are what Fast Downward's driver would pass for them (its lama-first alias, as it expands it)."""
    import importlib

    from probeplan.planning.downward import SEARCH, build

    downward = build().parents[2]
    sys.path.insert(0, str(downward))
    try:
        aliases = importlib.import_module("driver.aliases")
    finally:
        sys.path.remove(str(downward))
        for name in [m for m in sys.modules if m == "driver" or m.startswith("driver.")]:
            del sys.modules[name]
    lama_first = [x.replace(" ", "").replace("\n", "") for x in aliases.ALIASES["lama-first"]]
    assert SEARCH["fast-downward"] == lama_first
    assert SEARCH["fast-downward-opt"] == ["--search", "astar(lmcut())"]
