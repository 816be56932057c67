"""The instance descriptor, goal tables and task files."""

from __future__ import annotations

import json

import pytest

from probeplan import dataset
from probeplan.domain import compile_domain
from probeplan.instance import describe_instance, is_pack_all, load_task, parse_goal_table, parse_task
from probeplan.model import ProbeplanError, Property, Task

PAPER_GOAL_TABLE = """### 1. Goal Table
| Index | Name              | Packed |
|-------|-------------------|--------|
|   0   | white_3D_cuboid   |  True  |
|   1   | yellow_3D_cuboid  |  True  |
|   2   | white_3D_cylinder |  True  |

### 2. Notes:
- every object packed
"""


def _instance(n: int):
    task = dataset.instance_task(n)
    return describe_instance(task, compile_domain(task))


def test_initial_state_is_paper_style_python_with_everything_out_of_the_bin():
    inst = _instance(15)
    code = inst.initial_state_python()
    assert code.startswith("# Object Initial State\n")
    assert ('object4 = Object(index=4, name="black_1D_line", color="black", shape="1D_line", object_type="obj", '
            'in_bin=False, is_rigid=False, is_bendable=True, is_compressible=False, is_plastic=False)') in code
    assert all(not s["in_bin"] for s in inst.initial.values())
    assert inst.variable("brown_3D_cylinder") == "object5"


def test_goal_is_all_in_bin_and_compressible_objects_pushed():
    goal = _instance(15).goal
    assert goal.predicates == ["in_bin", "is_pushed"]
    by_name = {r.name: r.states for r in goal.rows}
    assert by_name["yellow_3D_cuboid"] == {"in_bin": True, "is_pushed": True}
    assert by_name["white_3D_cuboid"] == {"in_bin": True, "is_pushed": None}
    assert _instance(1).goal.predicates == ["in_bin"]   # nothing compressible, nothing to push


def test_goal_table_round_trips_through_markdown():
    goal = _instance(15).goal
    text = goal.to_markdown()
    assert text.splitlines()[0].split("|")[1:-1] == [" Index ", " Name              ", " Packed ", " Pushed "]
    again = parse_goal_table(text)
    assert again.to_dict() == goal.to_dict()


def test_the_papers_goal_table_parses():
    goal = parse_goal_table(PAPER_GOAL_TABLE)
    assert goal.predicates == ["in_bin"]
    assert [(r.index, r.name, r.states) for r in goal.rows][1] == (1, "yellow_3D_cuboid", {"in_bin": True})


@pytest.mark.parametrize("text, message", [
    ("no table here", "no Markdown table"),
    ("| Index | Packed |\n|---|---|\n| 0 | True |", "no 'Name' column"),
    ("| Name | Packed |\n|---|---|\n| a_1D_line | maybe |", "not True, False or -"),
    ("| Name | Packed |\n|---|---|\n| a_1D_line | True | x |", "3 cells"),
    ("| Name | Packed |\n|---|---|\n| a_1D_line | True |\n| a_1D_line | True |", "appears twice"),
])
def test_bad_goal_tables_are_refused(text, message):
    with pytest.raises(ProbeplanError, match=message):
        parse_goal_table(text)


def test_only_the_packing_instruction_is_understood_offline():
    assert is_pack_all("Pack all the objects.") and is_pack_all("pack all objects into the box")
    task = Task(dataset.instance_task(1).objects, "Stack the blocks.")
    with pytest.raises(ProbeplanError, match="not understood offline"):
        describe_instance(task, compile_domain(task))


def test_scene_files_in_yaml_and_json(tmp_path):
    y = tmp_path / "s.yaml"
    y.write_text("instruction: Pack all the objects.\nobjects:\n"
                 "  - {name: black_1D_line, properties: [is_bendable]}\n"
                 "  - {name: red_3D_cuboid, properties: [plastic]}\n")
    task = load_task(y)
    assert [o.name for o in task.objects] == ["black_1D_line", "red_3D_cuboid"]
    assert task.objects[1].properties == {Property.PLASTIC}
    j = tmp_path / "s.json"
    j.write_text(json.dumps({"objects": [{"name": "yellow_2D_rectangle", "properties": ["is_foldable"]}]}))
    assert load_task(j).instruction == "Pack all the objects."


@pytest.mark.parametrize("data, message", [
    ([], "expected a mapping"),
    ({"objects": []}, "non-empty list"),
    ({"objects": [{"name": "black_1D_line", "properties": ["is_squishy"]}]}, "object 1: unknown property"),
    ({"objects": [{"name": "black_1D_loop", "properties": []}]}, "not a 1D shape"),
    ({"objects": [{"name": "Black line", "properties": []}]}, "malformed object name"),
    ({"objects": [{"name": "black_1D_line"}]}, "'properties' must be a list"),
    ({"objects": ["black_1D_line"]}, "object 1: expected a mapping"),
    ({"objects": [{"name": "black_1D_line", "properties": [], "colour": "x"}]}, "unknown key"),
    ({"objects": [{"name": "black_1D_line", "properties": []}] * 2}, "duplicate object name"),
    ({"objects": [{"name": "black_1D_line", "properties": []}], "goal": 1}, "unknown key"),
])
def test_bad_scenes_are_refused_with_the_reason(data, message):
    with pytest.raises(ProbeplanError, match=message):
        parse_task(data)


def test_unreadable_or_malformed_scene_files(tmp_path):
    with pytest.raises(ProbeplanError, match="cannot read task file"):
        load_task(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [ {name: x\n")
    with pytest.raises(ProbeplanError, match="not valid YAML"):
        load_task(bad)
    badj = tmp_path / "bad.json"
    badj.write_text("{")
    with pytest.raises(ProbeplanError, match="not valid JSON"):
        load_task(badj)
