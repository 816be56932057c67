"""GPT-4o's own answers, as printed in the paper's appendix for instance 15, accepted verbatim.

The cassette ``paper_appendix.json`` holds them typed from the paper: naming (both messages), the
predicate generator's classes (plain code, no fence), the action generator's one-method answers
(``def pick`` indented as inside the class, opened with a fence and closed with ``'''``; the other four in
the other formats GPT-4o uses), the initial state the appendix prints (it belongs to another example),
the goal table, the task planner's two answers, and the replanning analysis.
"""

import json
from pathlib import Path

import pytest

from probeplan import dataset
from probeplan.llm import ReplayChat, extract_python, generate_actions, generate_predicates, initial_state
from probeplan.llm.parsing import ParseFailure, code_blocks
from probeplan.llm.script import action_methods, check_instantiations, check_object_classes, object_schema
from probeplan.llm.stages.actions import parse_action_methods
from probeplan.model import Property, SceneObject

CASSETTE = Path(__file__).parent / "fixtures" / "cassettes" / "paper_appendix.json"
ANSWERS = json.loads(CASSETTE.read_text())["responses"]
TASK = dataset.instance_task(15)


class Spy(ReplayChat):
    """A replay that keeps the last message of every call (the prompt or the correction)."""

    def __init__(self, path):
        super().__init__(path)
        self.sent: list[tuple[str, str]] = []

    def _complete(self, stage, messages, *, images_present):
        self.sent.append((stage, messages[-1].text))
        return super()._complete(stage, messages, images_present=images_present)


def test_the_one_method_answers_parse_in_every_fence_style():
    pick, place, bend, fold, push = ANSWERS["actions"][1:]
    assert pick.startswith("```python\n    def pick") and pick.endswith("'''")       # as printed in the paper
    assert place.startswith("'''python") and bend.startswith("```\ndef bend")
    for answer, method in zip((pick, place, bend, fold, push), ("pick", "place", "bend", "fold", "push")):
        methods = parse_action_methods(answer, wanted=method)
        assert list(methods) == [method]
        assert methods[method].startswith(f"def {method}(self, obj, box):")


def test_a_triple_quote_closes_a_backtick_fence_but_an_indented_docstring_does_not():
    text = "```python\ndef f():\n    '''\n    doc\n    '''\n    return 1\n'''\nReason: prose"
    [(lang, code)] = code_blocks(text)
    assert lang == "python" and code.endswith("return 1") and "Reason" not in code
    assert extract_python("'''python\n    x = 1\n'''\n") == "x = 1"
    assert extract_python("Here:\n'''\nobject0 = Object(index=0)\n'''") == "object0 = Object(index=0)"


def test_the_predicate_answer_without_a_fence_is_accepted():
    code = check_object_classes(extract_python(ANSWERS["predicates"][0], wants=("class Object", "class Box")),
                                TASK.objects)
    schema = object_schema(code)
    assert "is_fragile" in schema.fields and "is_rigid" not in schema.required


def test_action_stage_asks_for_each_missing_method_and_merges_the_answers(tmp_path):
    chat = Spy(CASSETTE)
    classes = generate_predicates(chat, TASK.objects)
    src = generate_actions(chat, classes, TASK.objects)
    asked = [text for stage, text in chat.sent if stage == "actions"]
    assert len(asked) == 6
    for method, prompt in zip(("place", "bend", "fold", "push"), asked[2:]):
        assert f"def {method}(self, obj, box):" in prompt
    methods = action_methods(src)
    assert list(methods)[:8] == ["__init__", "state_handempty", "state_holding", "pick", "place", "bend", "fold",
                                 "push"]
    assert "Cannot place {obj.name} because no compressible object is in the box" in methods["place"]
    compile(src, "actions", "exec")


def test_the_appendix_initial_state_is_refused_for_naming_objects_not_in_the_scene_and_corrected():
    chat = Spy(CASSETTE)
    classes = extract_python(ANSWERS["predicates"][0], wants=("class Object",))
    init = initial_state(chat, TASK.objects, classes)
    correction = [text for stage, text in chat.sent if stage == "initial_state"][1]
    assert "names object(s) that are not in the scene: red_3D_cuboid, green_3D_cylinder" in correction
    assert "class Object has no field is_heavy" in correction
    assert init.count("Object(") == 6 and "red_3D_cuboid" not in init


def test_objects_are_known_by_name_whatever_the_variable_or_order():
    objs = [SceneObject("brown_3D_cylinder", {Property.COMPRESSIBLE}), SceneObject("white_3D_cuboid", {Property.RIGID})]
    schema = object_schema(extract_python(ANSWERS["predicates"][0], wants=("class Object",)))
    line = ('{var} = Object(index={i}, name="{name}", color="c", shape="s", object_type="obj", in_bin=False, {prop}=True)')
    code = "\n".join([line.format(var="object5", i=5, name="brown_3D_cylinder", prop="is_compressible"),
                      line.format(var="object0", i=0, name="white_3D_cuboid", prop="is_rigid")])
    assert check_instantiations(code, objs, schema) == code
    twice = code + "\n" + line.format(var="object7", i=7, name="white_3D_cuboid", prop="is_rigid")
    with pytest.raises(ParseFailure, match=r"white_3D_cuboid is instantiated twice \(object0 and object7\)"):
        check_instantiations(twice, objs, schema)
    same_var = code.replace("object0 =", "object5 =")
    with pytest.raises(ParseFailure, match="the variable object5 is used for both"):
        check_instantiations(same_var, objs, schema)
    nameless = code.replace('name="white_3D_cuboid", ', "")
    with pytest.raises(ParseFailure, match="object0 has no name="):
        check_instantiations(nameless, objs, schema)
    heavy = code.replace("is_rigid=True", "is_rigid=True, is_heavy=True")
    with pytest.raises(ParseFailure, match=r"class Object has no field is_heavy \(given for object0\)"):
        check_instantiations(heavy, objs, schema)


def test_goal_columns_must_be_fields_of_the_object_class():
    from probeplan.llm.stages.goal_state import parse_goal

    fields = object_schema(extract_python(ANSWERS["predicates"][0], wants=("class Object",))).fields
    names = [o.name for o in TASK.objects]
    assert "Packed" in parse_goal(ANSWERS["goal_state"][0], names, fields)
    pushed = "| Index | Name | Packed | Pushed |\n" + "\n".join(f"| {i} | {n} | True | True |" for i, n in enumerate(names))
    with pytest.raises(ParseFailure, match=r"column\(s\) Pushed \(is_pushed\) are not fields of class Object"):
        parse_goal(pushed, names, fields)
    reordered = "| Index | Name | Packed |\n" + "\n".join(f"| {i} | {n} | True |" for i, n in enumerate(reversed(names)))
    assert parse_goal(reordered, names, fields)


@pytest.fixture(scope="module")
def appendix_run(tmp_path_factory):
    """`probeplan run` on instance 15 with every model stage answered by the appendix cassette."""
    import subprocess
    import sys

    out = tmp_path_factory.mktemp("appendix")
    cmd = [sys.executable, "-m", "probeplan.cli", "run", "--instance", "15", "--naming", "llm", "--probing", "robot",
           "--domain", "llm", "--planner", "llm", "--llm", f"replay:{CASSETTE}", "--kb", str(out / "kb.sqlite"),
           "--out", str(out / "run"), "--quiet", "--json"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    return done, out / "run"


def test_the_appendix_answers_replayed_through_the_cli_give_a_valid_plan(appendix_run):
    done, out = appendix_run
    assert done.returncode == 0, done.stderr
    d = json.loads(done.stdout)
    assert d["validation"]["success"] is True and d["replans"] == 1
    first = d["rounds"][0]
    assert first["case"] == "I" and first["semantic_errors"] == [
        "Cannot push yellow_3D_cuboid", "Cannot push white_3D_cylinder", "Cannot push brown_3D_cylinder"]
    assert d["llm"]["by_stage"]["initial_state"] == {**d["llm"]["by_stage"]["initial_state"], "calls": 2,
                                                     "corrections": 1}
    assert d["llm"]["by_stage"]["actions"]["calls"] == 6
    # The model's own naming mistake is reported, and the measured name is what K and the plan use.
    names = {o["name"] for o in d["objects"]}
    assert "white_3D_cylinder" in names and "transparent_3D_cuboid" not in names
    assert any("transparent_3D_cuboid" in w and "white_3D_cylinder" in w for w in d["warnings"])


def test_a_classical_plan_on_the_models_initial_state_uses_the_models_variables():
    """With --planner fast-downward on the model's domain, the plan calls the objects by the variables of the
    model's initial state (the appendix numbers brown_3D_cylinder object5, naming listed it first)."""
    from probeplan.llm.script import instance_variables
    from probeplan.model import Plan, Primitive, Step
    from probeplan.planning import PlanningProblem
    from probeplan.planning.script import render_main

    init = extract_python(ANSWERS["initial_state"][1], wants=("Object(",))
    variables = {name: var for var, name in instance_variables(init).items()}
    order = ["brown_3D_cylinder", "white_3D_cuboid"]
    objects = [next(o for o in TASK.objects if o.name == n) for n in order]
    problem = PlanningProblem.from_task(type(TASK)(objects, TASK.instruction))
    plan = Plan([Step(Primitive.PICK, "brown_3D_cylinder"), Step(Primitive.PICK, "white_3D_cuboid")])
    assert "action.pick(object0, box)" in render_main(problem.instance, plan)        # the instance's own order
    main = render_main(problem.instance, plan, variables)
    assert "action.pick(object5, box)" in main and "action.pick(object0, box)" in main
    assert main.index("object5") < main.index("object0")


def test_names_written_in_another_case_are_still_the_scene_objects():
    from probeplan.llm.parsing import parse_goal_table

    names = [o.name for o in TASK.objects]
    table = "| Index | Name | Packed |\n" + "\n".join(f"| {i} | {n.upper().replace('_3D_', '_3d_')} | True |"
                                                  for i, n in enumerate(names))
    assert [r[1] for r in parse_goal_table(table, names).rows] == names
