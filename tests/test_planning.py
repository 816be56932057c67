"""The offline planner on the paper's instances, the symmetry reduction, and the replanning loop."""

from __future__ import annotations

import pytest

from probeplan import dataset
from probeplan.domain import build_problem
from probeplan.model import Plan, Primitive, ProbeplanError, Property, SceneObject, Step, Task, optimal_plan_length
from probeplan.planning import (
    CASE_CONSTRAINT_VIOLATED, CASE_GOAL_NOT_REACHED, Planner, PlanningProblem, PlanResult, assemble_script,
    PlanningConfig, create_planner, expand_plan, planners, replan_loop, representative_task, solve,
)
from probeplan.planning.benchmark import synthetic_task
from probeplan.validation import validate_pddl_plan

P = Property


@pytest.fixture(scope="module")
def optimal():
    return create_planner("fast-downward-opt")


@pytest.mark.parametrize("number", list(dataset.INSTANCE_NUMBERS))
def test_every_paper_instance_plans_valid_and_optimal_and_its_script_succeeds(number):
    report = solve(dataset.instance_task(number), PlanningConfig(check_pddl=True))
    assert report.pddl_verdict.valid, report.pddl_verdict.reason
    assert report.verdict.success, report.verdict.exe
    assert len(report.result.plan) == optimal_plan_length(report.problem.task.objects)
    assert report.valid and report.optimal and report.loop.replans == 0
    data = report.to_dict()
    assert {"objects", "plan", "valid", "optimal", "planner", "warnings", "time_s", "python_script"} <= set(data)
    assert data["planner"] == "fast-downward-opt"
    assert data["python_script"].startswith("from dataclasses import dataclass")


def test_instance_15_plan_keeps_the_constraints(optimal):
    problem = PlanningProblem.from_task(dataset.instance_task(15))
    steps = optimal.plan(problem).steps
    first_compressible_in = min(steps.index(f"place {n}") for n in
                                ("yellow_3D_cuboid", "white_3D_cylinder", "brown_3D_cylinder"))
    assert steps.index("place blue_2D_rectangle") > first_compressible_in              # rule 1
    for n in ("yellow_3D_cuboid", "white_3D_cylinder", "brown_3D_cylinder"):
        assert steps.index(f"push {n}") > steps.index(f"place {n}")                     # rule 2
    assert steps.index("bend black_1D_line") < steps.index("place black_1D_line")       # rule 3
    assert not any(s.endswith("blue_2D_rectangle") and s.split()[0] in ("bend", "fold", "push") for s in steps)


def test_symmetry_reduction_keeps_one_object_per_property_class():
    task = synthetic_task(30)
    reps, members = representative_task(task)
    assert len(reps.objects) == 5                          # the paper's objects have five distinct properties
    assert sum(len(m) for m in members.values()) == 30
    assert all(m[0] == rep for rep, m in members.items())


def test_expansion_replays_each_block_for_every_member():
    rep_plan = Plan([Step.parse(s) for s in ("pick a_3D_cube", "place a_3D_cube", "push a_3D_cube",
                                              "bend c_1D_line", "pick b_3D_cube", "place b_3D_cube",
                                              "pick c_1D_line", "place c_1D_line")])
    members = {"a_3D_cube": ["a_3D_cube", "a_3D_cube_2"], "c_1D_line": ["c_1D_line", "c_1D_line_2"]}
    assert expand_plan(rep_plan, members).lines() == [
        "pick a_3D_cube", "place a_3D_cube", "push a_3D_cube",
        "pick a_3D_cube_2", "place a_3D_cube_2", "push a_3D_cube_2",
        "bend c_1D_line", "bend c_1D_line_2",
        "pick b_3D_cube", "place b_3D_cube",
        "pick c_1D_line", "place c_1D_line", "pick c_1D_line_2", "place c_1D_line_2"]
    with pytest.raises(ProbeplanError, match="not directly followed"):
        expand_plan(Plan([Step(Primitive.PICK, "a_3D_cube")]), members)


@pytest.mark.parametrize("size", [9, 20])
def test_reduced_and_full_search_find_plans_of_the_same_length(size):
    problem = PlanningProblem.from_task(synthetic_task(size))
    reduced = create_planner("fast-downward-opt").plan(problem)
    full = create_planner("fast-downward-opt", reduce_symmetry=False).plan(problem)
    assert len(reduced.plan) == len(full.plan) == optimal_plan_length(problem.task.objects)
    assert full.details["problem_objects"] == size and reduced.details["problem_objects"] < size
    up_problem = build_problem(problem.domain, problem.instance)
    assert validate_pddl_plan(up_problem, reduced.plan.steps).valid
    assert validate_pddl_plan(up_problem, full.plan.steps).valid


def test_many_objects_plan_valid_and_optimal():
    report = solve(synthetic_task(60), PlanningConfig(check_pddl=True))
    assert report.valid and report.optimal and len(report.result.plan) == 149


def test_the_satisficing_planner_is_available_by_name():
    result = create_planner("fast-downward").plan(PlanningProblem.from_task(dataset.instance_task(8)))
    assert result.solved and result.planner == "fast-downward"
    assert {"fast-downward", "fast-downward-opt"} <= set(planners.names())
    with pytest.raises(ProbeplanError, match="unknown planner 'nope'"):
        create_planner("nope")


def test_offline_planner_passes_the_loop_in_round_zero(optimal):
    loop = replan_loop(optimal, PlanningProblem.from_task(dataset.instance_task(21)))
    assert loop.success and loop.replans == 0 and len(loop.rounds) == 1
    d = loop.to_dict()["rounds"][0]
    assert d["case"] is None and d["constraints_ok"] and d["goal_reached"] and d["plan_length"] == 13


class ScriptedPlanner(Planner):
    """A planner that replays prepared (possibly wrong) plans and records what the loop tells it."""

    name = "scripted"

    def __init__(self, plans: list[list[str]]):
        self.plans = plans
        self.seen: list = []
        self.regenerated: list = []

    def plan(self, problem, feedback=None) -> PlanResult:
        self.seen.append(feedback)
        plan = Plan([Step.parse(s) for s in self.plans[min(len(self.seen) - 1, len(self.plans) - 1)]])
        return PlanResult(plan, self.name, 0.0, assemble_script(problem.domain_python, problem.instance, plan))

    def regenerate_actions(self, problem, feedback):
        self.regenerated.append(feedback.round)
        return problem


def _two_object_problem() -> PlanningProblem:
    return PlanningProblem.from_task(Task([SceneObject("blue_2D_rectangle", frozenset({P.PLASTIC})),
                                           SceneObject("yellow_3D_cuboid", frozenset({P.COMPRESSIBLE}))]))


def test_loop_feeds_the_execution_result_back_and_counts_rounds():
    plastic_first = ["pick blue_2D_rectangle", "place blue_2D_rectangle"]                  # Case I
    forgot_push = ["pick yellow_3D_cuboid", "place yellow_3D_cuboid", "pick blue_2D_rectangle",
                   "place blue_2D_rectangle"]                                             # Case II
    good = forgot_push[:2] + ["push yellow_3D_cuboid"] + forgot_push[2:]
    planner = ScriptedPlanner([plastic_first, forgot_push, good])
    loop = replan_loop(planner, _two_object_problem())
    assert [r.case for r in loop.rounds] == [CASE_CONSTRAINT_VIOLATED, CASE_GOAL_NOT_REACHED, None]
    assert loop.success and loop.replans == 2
    assert planner.seen[0] is None
    assert planner.seen[1].verdict.semantic_errors == ["Cannot place blue_2D_rectangle"]
    assert "Cannot place blue_2D_rectangle" in planner.seen[1].exe
    assert planner.seen[2].case == CASE_GOAL_NOT_REACHED and "yellow_3D_cuboid" in planner.seen[2].exe
    assert planner.regenerated == [0, 1]


def test_loop_gives_up_after_k_replans():
    planner = ScriptedPlanner([["pick blue_2D_rectangle", "place blue_2D_rectangle"]])
    loop = replan_loop(planner, _two_object_problem(), max_replans=2)
    assert not loop.success and loop.replans == 2 and len(loop.rounds) == 3
    assert loop.final.case == CASE_CONSTRAINT_VIOLATED
