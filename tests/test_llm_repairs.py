"""A broken initial state (a field the Object class lacks, ``is_heavy=True``) is repaired where it is
wrong: at its own stage before anything runs, and, should one reach the script, by the replanning loop
writing the initial state again (not the actions), within two rounds."""

import json
from pathlib import Path

from probeplan import dataset
from probeplan.llm import LLMPlanner, ReplayChat
from probeplan.llm.transcript import read_transcript
from probeplan.planning import PlanningProblem, replan_loop

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
STAGES = ["--naming", "llm", "--probing", "robot", "--domain", "llm", "--planner", "llm", "--quiet", "--json"]


def _heavy(answer: str) -> str:
    """The same initial state with the paper's extra field, which this Object class does not have."""
    return answer.replace("is_pushed=False)", "is_pushed=False, is_heavy=True)")


def _with_broken_init(tmp_path) -> tuple[Path, dict]:
    data = json.loads((CASSETTES / "instance15.json").read_text())
    good = data["responses"]["initial_state"][0]
    assert "is_heavy" not in data["responses"]["predicates"][0]
    data["responses"]["initial_state"] = [_heavy(good), good]
    path = tmp_path / "heavy.json"
    path.write_text(json.dumps(data))
    return path, data


def test_a_broken_initial_state_is_corrected_at_its_own_stage_through_the_cli(cli, tmp_path):
    cassette, _ = _with_broken_init(tmp_path)
    code, out, err = cli("run", "--instance", "15", *STAGES, "--llm", f"replay:{cassette}",
                         "--kb", str(tmp_path / "kb.sqlite"), "--out", str(tmp_path / "run"))
    assert code == 0, err
    d = json.loads(out)
    assert d["validation"]["success"] and d["replans"] == 0
    assert d["llm"]["by_stage"]["initial_state"]["corrections"] == 1
    entries = [e for e in read_transcript(Path(d["files"]["llm_transcript"])) if e["stage"] == "initial_state"]
    correction = entries[1]["messages"][-1]["parts"][0]["text"]
    assert "class Object has no field is_heavy (given for object0, object1" in correction


def test_a_broken_initial_state_in_the_script_is_rewritten_by_the_replanning_loop(tmp_path):
    _, data = _with_broken_init(tmp_path)
    good = data["responses"]["initial_state"][1]
    data["responses"]["initial_state"] = [good, good]      # the second answer is the loop's rewrite
    data["responses"]["replan_plan"] = [data["responses"]["task_plan"][1]]
    path = tmp_path / "loop.json"
    path.write_text(json.dumps(data))
    chat = ReplayChat(path)
    for stage, n in (("name_objects", 2), ("probe", 6)):
        for _ in range(n):
            chat.complete(stage, [])
    planner = LLMPlanner(chat)
    problem = planner.prepare(PlanningProblem.from_task(dataset.instance_task(15)))
    # as if a model had slipped the field past the checks: the script fails where the objects are made
    planner.writer.init_src = _heavy(planner.writer.init_src)
    assert planner.writer.init_src.count("is_heavy=True") == 6
    loop = replan_loop(planner, problem, max_replans=5)
    assert loop.success and len(loop.rounds) <= 2
    first = loop.rounds[0]
    assert first.case == "runtime" and "is_heavy" in first.verdict.runtime_error
    assert loop.rounds[1].result.details["regenerated"] == ["initial_state", "plan"]
    assert chat.usage.by_stage.get("replan_actions") is None       # the actions were left alone
    assert chat.unused() == {}
    assert "is_heavy" not in planner.writer.init_src


def test_blame_maps_an_error_line_to_its_part():
    from probeplan.llm.session import ScriptWriter
    from probeplan.validation.script import ScriptVerdict

    w = ScriptWriter(None, dataset.instance_task(15), object_src="class Object:\n    x: int",
                     action_src="class Action:\n    def pick(self, obj, box):\n        obj.y",
                     init_src="object0 = Object(x=1)", plan_src='if __name__ == "__main__":\n    pass')
    lines = w.script.splitlines()

    def verdict(**kw):
        return ScriptVerdict(False, kw.get("syntax"), kw.get("semantic", []), False, [], [], False, None,
                             kw.get("runtime"))

    at = {part: lines.index(text) + 1 for part, text in (("object_classes", "    x: int"), ("actions", "        obj.y"),
                                                          ("initial_state", "object0 = Object(x=1)"),
                                                          ("plan", "    pass"))}
    for part, line in at.items():
        assert w.blame(verdict(runtime=f"line {line}: TypeError: boom")) == part
    assert w.blame(verdict(semantic=["Cannot push x"])) == "actions"
    assert w.blame(verdict(syntax=f"line {at['plan']}: invalid syntax")) == "plan"
