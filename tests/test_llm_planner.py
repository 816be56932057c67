"""The llm planner inside the shared replanning loop, judged by the sandboxed validator."""

import json
from pathlib import Path

import pytest

from probeplan import dataset
from probeplan.llm import LLMPlanner, ReplayChat, create_chat_model, plan_steps, split_domain
from probeplan.llm.cassette import FORMAT
from probeplan.model import ProbeplanError
from probeplan.planning import PlanningProblem, create_planner, replan_loop

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"


def skip_perception(chat):
    """Use up the naming and probing answers a planning-only test does not need."""
    for stage, n in (("name_objects", 2), ("probe", 6)):
        for _ in range(n):
            chat.complete(stage, [])
    return chat


def problem15() -> PlanningProblem:
    return PlanningProblem.from_task(dataset.instance_task(15))


def test_first_plan_valid_no_replans():
    chat = skip_perception(ReplayChat(CASSETTES / "instance15.json"))
    planner = create_planner("llm", chat=chat)
    loop = replan_loop(planner, planner.prepare(problem15()))
    assert loop.success and loop.replans == 0
    result = loop.final.result
    assert result.steps[:3] == ["bend black_1D_line", "pick black_1D_line", "place black_1D_line"]
    assert len(result.steps) == 16 and result.planner == "llm"
    assert result.details["llm"]["by_stage"]["task_plan"]["calls"] == 2
    assert chat.unused() == {}


def test_a_rule_broken_in_the_first_plan_is_repaired_by_one_replan():
    chat = skip_perception(ReplayChat(CASSETTES / "instance15_replan.json"))
    planner = LLMPlanner(chat)
    loop = replan_loop(planner, planner.prepare(problem15()))
    assert loop.success and loop.replans == 1
    first = loop.rounds[0]
    assert first.case == "I" and first.verdict.semantic_errors[0] == "Cannot place blue_2D_rectangle"
    assert chat.unused() == {}
    assert loop.final.result.details["llm"]["by_stage"]["replan_plan"]["calls"] == 1


def test_the_papers_action_fault_is_repaired_by_regenerating_actions():
    chat = skip_perception(ReplayChat(CASSETTES / "instance15_fix_actions.json"))
    planner = LLMPlanner(chat)
    problem = planner.prepare(problem15())
    loop = replan_loop(planner, problem)
    assert [r.case for r in loop.rounds] == ["I", None]
    assert loop.rounds[0].verdict.semantic_errors == [
        "Cannot push yellow_3D_cuboid", "Cannot push white_3D_cylinder", "Cannot push brown_3D_cylinder"]
    assert "obj.in_bin = True" in planner.writer.action_src


def test_prepare_puts_the_models_goal_and_classes_into_the_problem():
    chat = skip_perception(ReplayChat(CASSETTES / "instance15.json"))
    problem = LLMPlanner(chat).prepare(problem15())
    assert problem.instance.goal.predicates == ["in_bin"]                  # the model's table: Packed only
    assert "is_pushed: bool = False" in problem.domain_python and "class Action:" in problem.domain_python


def test_offline_domain_with_the_model_planning(tmp_path):
    plan = json.loads((CASSETTES / "instance15.json").read_text())["responses"]["task_plan"]
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"format": FORMAT, "responses": {"task_plan": plan}}))
    planner = create_planner("llm", llm=f"replay:{path}", domain="offline")
    problem = problem15()
    loop = replan_loop(planner, planner.prepare(problem))
    # the offline domain tracks bending itself and the offline goal also wants the compressible ones pushed
    assert loop.success and loop.replans == 0
    assert "is_bent" in planner.writer.object_src and planner.writer.goal_table == problem.instance.goal_markdown()


def test_plan_steps_and_split_domain():
    obj, act = split_domain(problem15().domain_python)
    assert obj.rstrip().endswith("in_bin_objects: list") and act.startswith("class Action")
    script = ('object0 = Object(name="a_1D_line")\nif __name__ == "__main__":\n    action = Action()\n'
              '    action.bend(object0, box)\n    action.pick(object7, box)\n    print("done")\n')
    plan, skipped = plan_steps(script)
    assert plan.lines() == ["bend a_1D_line"] and skipped == ["action.pick(object7, box)"]
    with pytest.raises(ProbeplanError, match="no class Action"):
        split_domain("x = 1")


def test_the_planner_needs_a_model():
    with pytest.raises(ProbeplanError, match="needs a language model"):
        create_planner("llm")
    with pytest.raises(ProbeplanError, match="unknown domain source 'pddl'"):
        LLMPlanner(create_chat_model(f"replay:{CASSETTES / 'instance15.json'}"), domain="pddl")
