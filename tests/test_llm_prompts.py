"""The prompt templates: they exist for every stage, are filled from the data model, and their worked
examples are answers our own parsers accept."""

import re

import pytest

from probeplan.llm import templates
from probeplan.llm.context import (
    constraint_lines, object_predicate_lines, object_records, property_definitions, shape_definitions,
)
from probeplan.llm.parsing import extract_python, parse_goal_table, parse_object_list, parse_property
from probeplan.llm.script import (
    check_action_class, check_instantiations, check_object_classes, check_plan_block, object_schema,
)
from probeplan.model import CONSTRAINTS, PROPERTY_MEANINGS, SHAPES, Primitive, ProbeplanError, Property, SceneObject


def test_every_stage_has_its_templates():
    names = set(templates.template_names())
    for needed in ["name_objects.describe", "name_objects.name", "probe.image", "probe.image_name", "probe.robot",
                   "probe.tree.describe", "probe.tree.intro", "probe.tree.deform", "probe.tree.recover",
                   "predicates", "actions.properties", "actions.code", "initial_state", "goal_state",
                   "task_plan.understand", "task_plan.plan", "replan_actions.analyse", "replan_actions.fix",
                   "replan_plan", "system", "corrective"]:
        assert needed in names


def test_definitions_cover_the_data_model_exactly():
    d = templates.definitions()
    assert {dim: tuple(shapes) for dim, shapes in d["shapes"].items()} == {k.value: v for k, v in SHAPES.items()}
    assert set(d["primitives"]) == {p.value for p in Primitive}
    text = shape_definitions()
    assert all(f"- {s}:" in text for shapes in SHAPES.values() for s in shapes)


def test_render_refuses_a_missing_field_and_strips_the_header_comment():
    with pytest.raises(ProbeplanError, match=r"prompt predicates.v1: no value for \$objects"):
        templates.render("predicates", property_fields="is_rigid")
    text = templates.render("corrective", reason="no object list found")
    assert text.startswith("Your last answer could not be used: no object list found.")
    assert "<!--" not in text


def test_no_template_leaves_a_placeholder_unfilled():
    for name in templates.template_names():
        fields = templates.template_fields(name)
        text = templates.render(name, **{f: f"<{f}>" for f in fields})
        assert "$" not in text, name


def test_fields_come_from_the_model():
    objs = [SceneObject("blue_2D_rectangle", {Property.PLASTIC}), SceneObject("black_1D_line", {Property.BENDABLE})]
    lines = object_predicate_lines(objs)
    assert lines.splitlines() == ["0: name='blue_2D_rectangle', predicates=['is_plastic']",
                                  "1: name='black_1D_line', predicates=['is_bendable']"]
    rec = object_records(objs)
    assert "'shape': '2D_rectangle', 'color': 'blue'" in rec and "'init_pose': 'out_box'" in rec
    rules = constraint_lines(objs)
    # plastic without compressible: rule 1 is dropped, 3 and 5 apply, 2 and 4 are about absent properties
    assert "3: " + CONSTRAINTS[2].text in rules and "5: " + CONSTRAINTS[4].text in rules
    assert not re.search(r"^1: ", rules, re.M) and "1 dropped" in rules


def test_probe_prompt_carries_the_property_meanings():
    text = templates.render("probe.robot", name="red_3D_cuboid", action="push", action_ing="pushing",
                            recovery="lifted the gripper", property_definitions=property_definitions(),
                            irreversibility="x", choices="'is_rigid'")
    assert all(f"- {p.value}: {m}" in text for p, m in PROPERTY_MEANINGS.items()) and "red_3D_cuboid" in text


def _example(name: str) -> str:
    """The worked example of a template: the text after its 'Example' line."""
    text = templates.template_text(name)
    return text[text.index("Example"):]


def test_worked_examples_are_answers_the_parsers_accept():
    assert parse_object_list(_example("name_objects.name")) == ["orange_3D_sphere", "gray_1D_line"]
    assert parse_property(_example("probe.robot")) is Property.COMPRESSIBLE
    assert parse_property(_example("probe.image")) is Property.FOLDABLE
    assert parse_property(_example("probe.image_name")) is Property.RIGID
    sphere = [SceneObject("orange_3D_sphere", {Property.COMPRESSIBLE})]
    obj_src = check_object_classes(extract_python(_example("predicates"), wants=("class Object",)), sphere)
    init = check_instantiations(extract_python(_example("initial_state"), wants=("Object(",)), sphere,
                                object_schema(obj_src))
    assert init.startswith("object0 = Object(index=0")
    goal = parse_goal_table(_example("goal_state"), ["orange_3D_sphere", "gray_1D_line"])
    assert goal.header[-1] == "In Bin"
    plan = check_plan_block(extract_python(_example("task_plan.plan"), wants=("__main__",)))
    assert "action.push(object0, box)" in plan
    # the pick example is a single method: it must wrap into the skeleton only when all five are there
    with pytest.raises(Exception, match=r"lacks the method\(s\) place, bend, fold, push"):
        check_action_class(extract_python(_example("actions.code"), wants=("def pick",)))


def test_stage_view_and_phase_names_are_the_labs():
    from probeplan.lab.base import PHASES, VIEWS
    from probeplan.llm.stages import naming, probing

    assert naming.VIEWS == VIEWS and probing.PHASES == PHASES
