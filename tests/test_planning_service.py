"""The one planning service: the same default planner everywhere, prepare() once, one writer, the outcome's JSON."""

from __future__ import annotations

import json

import pytest

from probeplan import dataset
from probeplan.model import NoUsableAnswer, Plan, ProbeplanError, Step
from probeplan.planning import (
    DEFAULT_PLANNER, Case, Planner, PlanningConfig, PlanResult, assemble_script, planners, solve,
)
from probeplan.result import RunResult


class RecordingPlanner(Planner):
    """Plans a fixed (wrong, then right) sequence and records the calls the service makes."""

    name = "recording"

    def __init__(self, plans: list[list[str]]) -> None:
        self.plans = plans
        self.calls: list[str] = []

    def prepare(self, problem):
        self.calls.append("prepare")
        return problem.with_domain_python(problem.domain_python + "\n# prepared\n")

    def plan(self, problem, feedback=None) -> PlanResult:
        self.calls.append("plan")
        assert problem.domain_python.endswith("# prepared\n")      # the loop plans the prepared problem
        steps = self.plans[min(self.calls.count("plan") - 1, len(self.plans) - 1)]
        plan = Plan([Step.parse(s) for s in steps])
        return PlanResult(plan, self.name, 0.0, assemble_script(problem.domain_python, problem.instance, plan))

    def regenerate_actions(self, problem, feedback):
        self.calls.append(f"regenerate {feedback.case}")
        return problem


@pytest.fixture
def recording():
    made: list[RecordingPlanner] = []

    def factory(**options):
        made.append(RecordingPlanner([["pick blue_2D_rectangle", "place blue_2D_rectangle"],
                                      ["pick yellow_3D_cuboid", "place yellow_3D_cuboid", "push yellow_3D_cuboid",
                                       "pick blue_2D_rectangle", "place blue_2D_rectangle"]]))
        return made[-1]

    planners.register("recording-test")(factory)
    yield made
    planners.unregister("recording-test")


def _task():
    from probeplan.model import Property, SceneObject, Task

    return Task([SceneObject("blue_2D_rectangle", frozenset({Property.PLASTIC})),
                 SceneObject("yellow_3D_cuboid", frozenset({Property.COMPRESSIBLE}))])


def test_solve_prepares_once_then_replans_through_the_loop(recording, tmp_path):
    outcome = solve(_task(), PlanningConfig("recording-test", max_replans=3))
    planner = recording[0]
    assert planner.calls == ["prepare", "plan", "regenerate I", "plan"]
    assert [r.case for r in outcome.loop.rounds] == [Case.CONSTRAINT_VIOLATED, None]
    assert outcome.valid and outcome.optimal and outcome.loop.replans == 1 and outcome.planner == "recording"
    assert set(outcome.timings) >= {"domain", "instance", "plan", "validate", "total"}

    files = outcome.write(tmp_path / "plan")
    names = {k: p.rsplit("/", 1)[1] for k, p in files.items()}
    assert names == {"script": "plan.py", "plan": "plan.txt", "goal": "goal.md", "domain_python": "domain.py",
                     "round_0": "round_0.py", "round_1": "round_1.py", "domain_pddl": "domain.pddl",
                     "problem_pddl": "problem.pddl"}
    assert (tmp_path / "plan" / "plan.txt").read_text().splitlines() == outcome.result.steps
    assert "# prepared" in (tmp_path / "plan" / "domain.py").read_text()
    assert not list((tmp_path / "plan").glob(".*.tmp"))            # nothing half-written is left behind

    d = json.loads(json.dumps(outcome.to_dict()))
    assert d["rounds"][0]["case"] == "I" and d["rounds"][1]["case"] is None
    assert d["python_script"] == files["script"] and d["files"] == files and d["replans"] == 1
    assert d["valid"] and d["plan_length"] == 5 == d["optimal_length"] and "llm" not in d


def test_no_replans_leaves_the_first_verdict(recording):
    outcome = solve(_task(), PlanningConfig("recording-test", max_replans=0))
    assert recording[0].calls == ["prepare", "plan"]
    assert not outcome.valid and outcome.final.case is Case.CONSTRAINT_VIOLATED
    assert outcome.to_dict()["rounds"][0]["case"] == "I"


def test_plan_run_and_bench_share_one_default_planner():
    import inspect

    from probeplan.cli.run import run_cmd
    from probeplan.run.options import RunOptions

    assert RunOptions(out=".").planner == DEFAULT_PLANNER == PlanningConfig().planner == "fast-downward-opt"
    assert inspect.signature(run_cmd).parameters["planner"].default == DEFAULT_PLANNER


def test_pddl_is_checked_only_when_asked():
    task = dataset.instance_task(3)
    checked = solve(task, PlanningConfig(check_pddl=True))
    assert checked.pddl_verdict is not None and checked.pddl_verdict.valid and checked.valid
    assert checked.to_dict()["pddl_validation"]["valid"] is True
    plain = solve(task, PlanningConfig(pddl_text=False))
    assert plain.pddl_verdict is None and plain.pddl == {} and plain.valid
    assert plain.result.steps == checked.result.steps


@pytest.mark.parametrize("config, message", [
    (dict(max_replans=-1), "max_replans -1"), (dict(timeout=0), "timeout 0"),
    (dict(domain="nope"), "unknown domain source 'nope'"), (dict(planner="nope"), "unknown planner 'nope'")])
def test_bad_configurations_are_clear_errors(config, message):
    with pytest.raises(ProbeplanError, match=message):
        solve(_task(), PlanningConfig(**config))


def test_the_model_domain_needs_a_model():
    with pytest.raises(ProbeplanError, match="needs a language model"):
        solve(_task(), PlanningConfig(domain="llm"))


def test_a_no_answer_is_told_by_its_type_not_its_wording():
    from probeplan.bench.stages import is_no_answer

    assert is_no_answer(NoUsableAnswer("probe", "the model kept answering in riddles"))
    assert not is_no_answer(ProbeplanError("stage probe: no usable answer after 3 attempt(s)"))


def test_the_run_result_reads_back_its_own_json():
    from probeplan.result import SceneInfo, StageChoices, ValidationSummary

    outcome = solve(_task(), PlanningConfig(max_replans=0))
    result = RunResult(
        success=outcome.valid, scene=SceneInfo("s", "paper instance 0", "pack", 3, 2),
        stages=StageChoices("offline", "measured", "offline", DEFAULT_PLANNER, "offline"), kb="kb.sqlite",
        objects=[], probed=0, known=2, naming={}, detections=[], constraints=[1, 2], planner=outcome.planner,
        plan=outcome.result.steps, plan_length=len(outcome.result.plan), optimal_length=outcome.optimal_length,
        validation=ValidationSummary.of(outcome.final), replans=0, rounds=[r.to_dict() for r in outcome.loop.rounds],
        timings={"total": 1.0}, llm_calls=0, llm={"calls": 0}, warnings=[], files={}, out="/tmp/x")
    d = json.loads(json.dumps(result.to_dict()))
    assert list(d)[:3] == ["format", "success", "scene"] and d["validation"]["case"] is None
    assert d["scene"]["objects_laid_out"] == 2 and d["stages"]["planner"] == DEFAULT_PLANNER
    back = RunResult.from_dict(d)
    assert back == result and back.to_dict() == d
    d["validation"]["case"] = "II"
    assert RunResult.from_dict(d).validation.case is Case.GOAL_NOT_REACHED
