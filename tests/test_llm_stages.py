"""The language-model stages driven by replay cassettes written in the paper's answer formats."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from probeplan import dataset
from probeplan.llm import (
    ChatModel, ReplayChat, ScriptWriter, generate_actions, generate_predicates, goal_state, initial_state,
    name_objects, probe_property, task_plan,
)
from probeplan.llm.cassette import FORMAT
from probeplan.llm.chat import PngImage
from probeplan.llm.script import ACTION_SKELETON
from probeplan.model import ProbeplanError, Property, SceneObject, Task

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
IMG = np.zeros((6, 6, 3), np.uint8)
VIEWS = {"top": IMG, "side": IMG}
PROBE_IMAGES = {"before": IMG, "during": IMG, "after": IMG}


class Spy(ChatModel):
    """Passes calls to a replay and keeps what each call sent."""

    def __init__(self, inner: ChatModel):
        super().__init__()
        self.inner, self.calls, self.spec = inner, [], "spy"

    def _complete(self, stage, messages, *, images_present):
        self.calls.append((stage, list(messages), images_present))
        return self.inner.complete(stage, messages, images_present=images_present)


def spy(cassette) -> Spy:
    return Spy(ReplayChat(cassette))


def cassette(tmp_path, responses) -> Path:
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"format": FORMAT, "responses": responses}))
    return p


def run_script(script: str) -> tuple[list[str], dict[str, bool]]:
    """Run a generated script; its output lines, and each Object's in_bin at the end."""
    probe = ("\nimport json as _json\n"
             "print('@@' + _json.dumps({v.name: v.in_bin for v in list(globals().values()) "
             "if type(v).__name__ == 'Object'}))\n")
    out = subprocess.run([sys.executable, "-c", script + probe], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    return [ln for ln in lines if not ln.startswith("@@")], json.loads(lines[-1][2:])


def instance15_task() -> Task:
    return dataset.instance_task(15)


# ------------------------------------------------------------------------------------------- the whole path

def test_instance_15_from_naming_to_a_valid_plan():
    m = spy(CASSETTES / "instance15.json")
    names = name_objects(m, VIEWS, VIEWS, expected_count=6)
    assert names == [o.name for o in dataset.instance_objects(15)]
    results = [probe_property(m, "robot", PROBE_IMAGES, n) for n in names]
    task = Task([SceneObject(n, {r.property}) for n, r in zip(names, results)])
    assert task.to_dict() == instance15_task().to_dict()     # the cassette's probes agree with the ground truth
    writer = ScriptWriter(m, task)
    lines, in_bin = run_script(writer.write())
    assert not [ln for ln in lines if ln.startswith("Cannot")]
    assert all(in_bin.values()) and set(in_bin) == set(names)
    assert lines[:3] == ["bend black_1D_line", "pick black_1D_line", "place black_1D_line"]
    assert lines[-1] == "All task planning is done"
    usage = m.usage_report()
    assert usage["calls"] == 15 and usage["corrections"] == 0
    assert {k: v["calls"] for k, v in usage["by_stage"].items()} == {
        "name_objects": 2, "probe": 6, "predicates": 1, "actions": 2, "initial_state": 1, "goal_state": 1,
        "task_plan": 2}
    assert m.inner.unused() == {}


def test_what_the_stages_send():
    m = spy(CASSETTES / "instance15.json")
    name_objects(m, VIEWS, VIEWS, overlays={"boxes"})
    (_, first, img1), (_, second, _) = m.calls
    assert img1 is True and len(first[-1].images) == 2
    assert "bounding box" in first[-1].text and "White lines" not in first[-1].text
    # message 2 sees message 1 and its answer, then the plain views with the definitions D
    assert [msg.role for msg in second] == ["system", "user", "assistant", "user"]
    assert "loop: a flat, closed band" in second[-1].text and len(second[-1].images) == 2
    probe_property(m, "robot", PROBE_IMAGES, "white_3D_cuboid")
    msg = m.calls[-1][1][-1]
    assert [p for p in msg.parts if isinstance(p, str)][1:] == [
        "Image 1, before the action:", "Image 2, during the action:", "Image 3, after the recovery:"]
    assert all(isinstance(msg.parts[i], PngImage) for i in (2, 4, 6))
    assert "tried to push the object" in msg.text and "'is_rigid', 'is_compressible', 'is_plastic'" in msg.text


def test_domain_prompts_carry_objects_rules_and_earlier_parts():
    m = spy(CASSETTES / "instance15.json")
    for _ in range(8):      # skip naming and probing
        m.inner.complete("name_objects" if _ < 2 else "probe", [])
    task = instance15_task()
    obj_src = generate_predicates(m, task.objects)
    assert "0: name='white_3D_cuboid', predicates=['is_rigid']" in m.calls[-1][1][-1].text
    act_src = generate_actions(m, obj_src, task.objects)
    code_prompt = m.calls[-1][1][-1].text
    assert "is_pushed: bool = False" in code_prompt                 # the generated Object class is shown
    assert "4: " not in code_prompt.split("rules the actions must enforce:")[1].split("Write each")[0]  # no foldable
    assert "1: A plastic object may be placed only once a compressible object" in code_prompt
    init = initial_state(m, task.objects, obj_src)
    assert init.count("= Object(") == 6 and "###" not in init
    table = goal_state(m, task.objects)
    assert table.splitlines()[0].split("|")[2].strip() == "Name"
    script = "\n\n".join([obj_src, act_src, init])
    plan = task_plan(m, script, table, task.objects)
    assert plan.startswith('if __name__ == "__main__":')
    understand = m.calls[-2][1][-1].text
    assert "class Action:" in understand and "| white_3D_cuboid" in understand
    assert m.calls[-1][2] is False           # no images in the planning conversation: text sampling


# ------------------------------------------------------------------------------------------------ replanning

def test_a_plan_that_breaks_a_rule_is_repaired_in_one_round():
    m = ReplayChat(CASSETTES / "instance15_replan.json")
    writer = ScriptWriter(m, instance15_task())
    lines, in_bin = run_script(writer.write())
    errors = [ln for ln in lines if ln.startswith("Cannot")]
    assert errors[0] == "Cannot place blue_2D_rectangle" and not all(in_bin.values())
    exe = "\n".join(lines)
    writer.regenerate_actions(exe)
    script = writer.replan(exe)
    lines, in_bin = run_script(script)
    assert not [ln for ln in lines if ln.startswith("Cannot")] and all(in_bin.values())
    assert "class Action is correct" in writer.analyses[0]
    assert m.unused() == {"name_objects": 2, "probe": 6}     # naming and probing are not run here
    assert m.usage.to_dict()["by_stage"]["replan_actions"]["calls"] == 2


def test_the_papers_replanning_example_fault_in_place_is_fixed():
    m = Spy(ReplayChat(CASSETTES / "instance15_fix_actions.json"))
    writer = ScriptWriter(m, instance15_task())
    lines, in_bin = run_script(writer.write())
    assert [ln for ln in lines if ln.startswith("Cannot")] == [
        "Cannot push yellow_3D_cuboid", "Cannot push white_3D_cylinder", "Cannot push brown_3D_cylinder"]
    assert not any(in_bin.values())
    exe = "\n".join(lines)
    writer.regenerate_actions(exe)
    analyse = m.calls[-2][1][-1].text
    assert "Cannot push white_3D_cylinder" in analyse and "obj.in_bin = True" not in analyse.split("def place")[1][:400]
    plan_before = writer.plan_src
    script = writer.replan(exe)
    lines, in_bin = run_script(script)
    assert not [ln for ln in lines if ln.startswith("Cannot")] and all(in_bin.values())
    replan_prompt = m.calls[-1][1][-1].text
    assert "obj.in_bin = True" in replan_prompt and plan_before.splitlines()[0] in replan_prompt


# ---------------------------------------------------------------------------------------- probing variants

def test_probing_variants_and_the_decision_tree_paths():
    m = spy(CASSETTES / "probe_variants.json")
    r = probe_property(m, "image", {"before": IMG}, "white_3D_cuboid")
    assert r.property is Property.COMPRESSIBLE and "looks like foam" in r.reasoning
    assert len(m.calls[-1][1][-1].images) == 1
    r = probe_property(m, "image+name", {"before": IMG}, "black_1D_line", label="cable")
    assert r.property is Property.BENDABLE and "classifier says the object looks like: cable" in m.calls[-1][1][-1].text
    n = len(m.calls)
    r = probe_property(m, "robot+tree", PROBE_IMAGES, "beige_1D_line")
    assert r.property is Property.RIGID and len(m.calls) - n == 3          # rigid: the tree stops early
    n = len(m.calls)
    r = probe_property(m, "robot+tree", PROBE_IMAGES, "yellow_2D_rectangle")
    assert r.property is Property.FOLDABLE and len(m.calls) - n == 4
    deform, recover = m.calls[-2][1][-1], m.calls[-1][1][-1]
    assert "'is_foldable' or 'is_rigid'" in deform.text and len(deform.images) == 2
    assert "'is_foldable' or 'is_plastic'" in recover.text and "unfolded it again" in recover.text
    r = probe_property(m, "robot+tree", PROBE_IMAGES, "red_3D_cuboid")
    assert r.property is Property.PLASTIC and "stayed squashed" in r.reasoning
    assert len(r.answers) == 4 and m.inner.unused() == {}


def test_probing_input_errors():
    m = ReplayChat(CASSETTES / "probe_variants.json")
    with pytest.raises(ProbeplanError, match="unknown probing variant 'touch'"):
        probe_property(m, "touch", PROBE_IMAGES, "red_3D_cuboid")
    with pytest.raises(ProbeplanError, match="needs the 'during' image"):
        probe_property(m, "robot", {"before": IMG}, "red_3D_cuboid")
    with pytest.raises(ProbeplanError, match="malformed object name"):
        probe_property(m, "image", {"before": IMG}, "a red block")


# ------------------------------------------------------------------------------------------ corrective retries

def test_a_malformed_answer_gets_a_correction_then_succeeds(tmp_path):
    m = spy(cassette(tmp_path, {"name_objects": [
        "scene", "object: red_3D_loop, white_3D_cuboid", "Answer\n---\nobject: red_3D_cuboid, white_3D_cuboid\n---"]}))
    assert name_objects(m, VIEWS, VIEWS) == ["red_3D_cuboid", "white_3D_cuboid"]
    correction = m.calls[-1][1][-1]
    assert correction.role == "user" and "'loop' is not a 3D shape" in correction.text
    assert m.usage_report()["by_stage"]["name_objects"] == {"calls": 3, "tokens_in": 0, "tokens_out": 0,
                                                             "corrections": 1, "cost_usd": 0.0, "unpriced_calls": 0}


def test_after_the_corrections_the_stage_fails_naming_itself_and_quoting_the_answer(tmp_path):
    bad = "I think these are a sponge, a block and a cable. " * 10
    m = ReplayChat(cassette(tmp_path, {"name_objects": ["scene", bad, bad, bad, "unused"]}))
    with pytest.raises(ProbeplanError) as e:
        name_objects(m, VIEWS, VIEWS)
    msg = str(e.value)
    assert msg.startswith("stage name_objects: no usable answer after 3 attempt(s) (no object list found")
    assert "'I think these are a sponge, a block and a cable. I think" in msg and "…'" in msg
    assert "\n" not in msg and m.unused() == {"name_objects": 1}


def test_corrections_zero_fails_at_once(tmp_path):
    m = ReplayChat(cassette(tmp_path, {"probe": ["Property: 'is_foldable'", "Property: 'is_rigid'"]}))
    with pytest.raises(ProbeplanError, match="stage probe: no usable answer after 1 attempt"):
        probe_property(m, "image", {"before": IMG}, "red_3D_cuboid", corrections=0)


def test_structural_faults_are_corrected(tmp_path):
    objs = [SceneObject("red_3D_cuboid", {Property.PLASTIC}), SceneObject("yellow_3D_cuboid", {Property.COMPRESSIBLE})]
    classes = ("```python\nfrom dataclasses import dataclass\n@dataclass\nclass Object:\n    index: int\n"
               "    name: str\n    color: str\n    shape: str\n    object_type: str\n    in_bin: bool\n"
               "    is_plastic: bool = False\n{extra}\n@dataclass\nclass Box:\n    index: int\n    name: str\n"
               "    object_type: str\n    in_bin_objects: list\n```")
    methods = "\n".join(f"def {a}(self, obj, box):\n    print(f\"{a} {{obj.name}}\")"
                        for a in ("pick", "place", "bend", "fold", "push"))
    init_wrong = ('object0 = Object(index=0, name="red_3D_cuboid", color="red", shape="3D_cuboid", object_type="obj", '
                  'in_bin=False, is_plastic=False)\nobject1 = Object(index=1, name="yellow_3D_cuboid", color="yellow", '
                  'shape="3D_cuboid", object_type="obj", in_bin=False, is_compressible=True)\n')
    init_good = ('object0 = Object(index=0, name="red_3D_cuboid", color="red", shape="3D_cuboid", object_type="obj", '
                 'in_bin=False, is_plastic=True)\nobject1 = Object(index=1, name="yellow_3D_cuboid", color="yellow", '
                 'shape="3D_cuboid", object_type="obj", in_bin=False, is_compressible=True)\nbox = Box()\n')
    m = spy(cassette(tmp_path, {
        "predicates": [classes.format(extra=""), classes.format(extra="    is_compressible: bool = False")],
        "actions": ["1. in_bin", "```python\nclass Action:\n    def pick(self, obj): pass\n```",
                    "```python\n" + methods + "\n```"],
        "initial_state": ["```python\n" + init_wrong + "```", "```python\n" + init_good + "```"],
        "goal_state": ["| Index | Name | Packed |\n| 0 | red_3D_cuboid | True |",
                       "| Index | Name | Packed |\n| 0 | red_3D_cuboid | True |\n| 1 | yellow_3D_cuboid | True |"],
        "task_plan": ["ok", "```python\nfrom x import y\nobject9 = 1\nif __name__ == '__main__':\n    "
                            "action = Action()\n    action.pick(object0, None)\n```"],
    }))
    obj_src = generate_predicates(m, objs)
    assert "lacks the field(s) is_compressible" in m.calls[-1][1][-1].text
    act_src = generate_actions(m, obj_src, objs)
    assert "Action.pick must take (self, obj, box)" in m.calls[-1][1][-1].text
    assert act_src.startswith(ACTION_SKELETON.splitlines()[0]) and "    def push(self, obj, box):" in act_src
    init = initial_state(m, objs, obj_src)
    assert "must have is_plastic=True" in m.calls[-1][1][-1].text
    assert "box = Box()" not in init and init.count("Object(") == 2
    table = goal_state(m, objs)
    assert "missing yellow_3D_cuboid" in m.calls[-1][1][-1].text and "yellow_3D_cuboid" in table
    plan = task_plan(m, "\n".join([obj_src, act_src, init]), table, objs)
    assert plan.splitlines()[0] == "if __name__ == '__main__':" and "object9" not in plan
    assert m.usage.to_dict()["corrections"] == 4


def test_images_of_a_probe_record():
    from types import SimpleNamespace

    from probeplan.llm import images_of

    top, side = np.zeros((2, 2, 3), np.uint8), np.ones((2, 2, 3), np.uint8)
    record = SimpleNamespace(images={ph: {"top": top, "side": side} for ph in ("before", "during", "after")})
    got = images_of(record)
    assert list(got) == ["before", "during", "after"] and all(v[0] is side for v in got.values())
    assert [len(v) for v in images_of(record, ("top", "side")).values()] == [2, 2, 2]
    with pytest.raises(ProbeplanError, match="no front view"):
        images_of(record, ("front",))
