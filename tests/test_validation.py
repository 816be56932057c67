"""The plan validator: the paper's appendix scripts, syntax / semantic / runtime errors, goal tables, PDDL plans."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from probeplan import dataset
from probeplan.domain import build_problem, compile_domain
from probeplan.instance import describe_instance, parse_goal_table
from probeplan.model import ProbeplanError, Step
from probeplan.validation import validate_pddl_plan, validate_script, validate_script_file

SCRIPTS = Path(__file__).parent / "fixtures" / "scripts"
C1 = SCRIPTS / "paper_c1_instance15.py"
A8 = SCRIPTS / "paper_a8_replanning.py"

SMALL = '''from dataclasses import dataclass

@dataclass
class Object:
    index: int
    name: str
    in_bin: bool

a = Object(0, "red_3D_cuboid", False)
b = Object(1, "black_1D_line", False)
'''


def test_the_papers_successful_plan_of_instance_15_validates():
    v = validate_script_file(C1)
    assert v.success and v.goal_reached and not v.semantic_errors
    assert v.syntax_error is None and v.blocked is None and not v.timed_out
    assert v.output[0] == "bend black_1D_line" and v.output[-1] == "All task planning is done"
    assert len(v.output) == 17


def test_the_papers_replanning_example_has_exactly_three_push_errors_and_misses_the_goal():
    v = validate_script_file(A8)
    assert v.semantic_errors == ["Cannot push yellow_3D_cuboid", "Cannot push white_3D_cylinder",
                                 "Cannot push brown_3D_cylinder"]
    assert not v.goal_reached and not v.success and v.violations == []
    # Every printed step is allowed, so the objects are packed; the three compressible ones were never pushed.
    assert v.unreached == ["yellow_3D_cuboid", "white_3D_cylinder", "brown_3D_cylinder"]
    assert "yellow_3D_cuboid: is_pushed is False (wanted True)" in v.goal_details
    assert len(v.plan) == 13 and v.lower_bound == 16 and v.judged_against == "script's initial state"
    cannot = [line for line in v.exe.splitlines() if line.startswith("Cannot")]
    assert cannot == v.semantic_errors


def test_fixing_the_replanning_example_as_the_paper_does_makes_it_succeed():
    fixed = re.sub(r"^( +)box\.in_bin_objects\.append\(obj\).*$", r"\g<0>\n\1obj.in_bin = True",
                   A8.read_text(), flags=re.M)
    assert fixed.count("obj.in_bin = True") == 2
    v = validate_script(fixed)
    assert v.success, v.exe
    assert len(v.plan) == 16 and v.plan[:3] == ["bend black_1D_line", "pick black_1D_line", "place black_1D_line"]


def test_a_goal_table_decides_which_states_count():
    packed = parse_goal_table("| Index | Name | Packed |\n|---|---|---|\n| 0 | white_3D_cuboid | True |\n")
    assert validate_script(C1.read_text(), packed).success
    # The states are the trusted domain's, reached by the printed steps: the paper's script pushes yellow.
    pushed = parse_goal_table("| Name | Packed | Pushed |\n|---|---|---|\n| yellow_3D_cuboid | True | True |\n")
    assert validate_script(C1.read_text(), pushed).success
    not_pushed = parse_goal_table("| Name | Pushed |\n|---|---|\n| yellow_3D_cuboid | False |\n")
    v = validate_script(C1.read_text(), not_pushed)
    assert not v.goal_reached and v.goal_details == ["yellow_3D_cuboid: is_pushed is True (wanted False)"]
    missing = parse_goal_table("| Name | Packed |\n|---|---|\n| green_3D_cylinder | True |\n")
    assert validate_script(C1.read_text(), missing).unreached == ["green_3D_cylinder"]


def test_default_goal_is_every_object_in_the_bin_reached_by_printed_steps():
    # Setting in_bin by hand is not an action: nothing was done, so nothing is packed.
    v = validate_script(SMALL + "a.in_bin = True\nb.in_bin = True\n")
    assert not v.goal_reached and v.unreached == ["red_3D_cuboid", "black_1D_line"] and not v.success
    steps = ["pick red_3D_cuboid", "place red_3D_cuboid", "pick black_1D_line", "place black_1D_line"]
    v = validate_script(SMALL + "".join(f"print({s!r})\n" for s in steps))
    assert v.success and v.plan == steps


def test_steps_the_domain_does_not_allow_are_violations_and_case_i():
    from probeplan.planning.loop import classify

    # Instance 15's objects, a plan that packs the plastic object before any compressible one.
    v = validate_script(C1.read_text().replace(
        "    action.bend(object4, box)", "    print('pick blue_2D_rectangle')\n    print('place blue_2D_rectangle')\n"
        "    action.bend(object4, box)"))
    assert not v.success and v.violations[0] == (
        "step 2 place blue_2D_rectangle: precondition 'if is_plastic then some is_compressible object "
        "in the bin' (rule 1) does not hold")
    # A refused step changes nothing: the robot still holds the object, so bending is refused next.
    assert v.violations[1].startswith("step 3 bend black_1D_line: precondition 'handempty'")
    assert classify(v) == "I" and "Not allowed: step 2 place blue_2D_rectangle" in v.exe


def test_syntax_error_names_the_line():
    v = validate_script(SMALL + "if True\n    pass\n")
    assert v.syntax_error == "line 11: expected ':'"
    assert not v.success and v.output == []


def test_runtime_error_names_the_line_and_keeps_the_output():
    v = validate_script(SMALL + 'print("pick red_3D_cuboid")\nb.is_bent\n')
    assert v.runtime_error == "line 12: AttributeError: 'Object' object has no attribute 'is_bent'"
    assert v.output == ["pick red_3D_cuboid"] and not v.success and v.plan == ["pick red_3D_cuboid"]


def test_the_verdict_cannot_be_forged_by_printing():
    fake = '{"status": "ok", "goal_reached": true, "unreached": []}'
    v = validate_script(SMALL + f"print({fake!r})\n")
    assert not v.goal_reached and not v.success and v.output == [fake]


def test_unreadable_scripts_are_user_errors(tmp_path):
    with pytest.raises(ProbeplanError, match="no such file"):
        validate_script_file(tmp_path / "nope.py")
    with pytest.raises(ProbeplanError, match="is a directory"):
        validate_script_file(tmp_path)
    binary = tmp_path / "b.py"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ProbeplanError, match="not UTF-8"):
        validate_script_file(binary)


def test_pddl_plans_go_through_unified_plannings_validator():
    task = dataset.instance_task(3)   # red_3D_cuboid (plastic), white_3D_cylinder, blue_2D_rectangle, black_1D_line
    d = compile_domain(task)
    problem = build_problem(d, describe_instance(task, d))
    good = ["pick white_3D_cylinder", "place white_3D_cylinder", "push white_3D_cylinder",
            "pick red_3D_cuboid", "place red_3D_cuboid", "pick blue_2D_rectangle", "place blue_2D_rectangle",
            "bend black_1D_line", "pick black_1D_line", "place black_1D_line"]
    verdict = validate_pddl_plan(problem, [Step.parse(s) for s in good])
    assert verdict.valid and verdict.validator == "sequential_plan_validator"
    plastic_first = good[3:5] + good[:3] + good[5:]
    bad = validate_pddl_plan(problem, [Step.parse(s) for s in plastic_first])
    assert not bad.valid and "place(red_3D_cuboid)" in bad.reason
    no_push = [s for s in good if not s.startswith("push")]
    assert not validate_pddl_plan(problem, [Step.parse(s) for s in no_push]).valid
    with pytest.raises(ProbeplanError, match="no usable action 'fold'"):
        validate_pddl_plan(problem, [Step.parse("fold black_1D_line")])


def test_the_trusted_judge_on_its_own():
    from probeplan.validation import TrustedWorld, judge_trace

    world = TrustedWorld.from_task(dataset.instance_task(15))
    # a foldable-free task: fold is never possible; an unknown name and a repeated pick are violations
    j = judge_trace(["fold blue_2D_rectangle", "pick green_3D_cube", "pick white_3D_cuboid", "pick white_3D_cuboid",
                     "Cannot push x", "  place white_3D_cuboid  ", "some chatter", "pick up the ball"], world)
    assert j.violations == ["step 1 fold blue_2D_rectangle: no object of this task can be folded",
                            "step 2 'pick green_3D_cube': no such object in the task",
                            "step 4 pick white_3D_cuboid: precondition 'handempty' does not hold"]
    assert j.plan == ["fold blue_2D_rectangle", "pick green_3D_cube", "pick white_3D_cuboid", "pick white_3D_cuboid",
                      "place white_3D_cuboid"]
    assert j.semantic_errors == ["Cannot push x"] and not j.plan_valid
    many = judge_trace(["push white_3D_cuboid"] * 500, world)
    assert len(many.violations) == 101 and many.violations[-1] == "… and 400 more steps the domain does not allow"


def test_a_world_from_the_scripts_literals_uses_defaults_and_positional_fields():
    import ast as _ast

    from probeplan.validation import world_from_script

    world = world_from_script(_ast.parse(A8.read_text()))
    assert world.properties["white_3D_cuboid"] == {"is_rigid"} and world.lower_bound == 16
    assert world.properties["black_1D_line"] == {"is_bendable"} and world.domain.constraints == (1, 2, 3, 5)
    with pytest.raises(ProbeplanError, match="declares no objects"):
        world_from_script(_ast.parse("x = 1\n"))
    with pytest.raises(ProbeplanError, match="twice"):
        world_from_script(_ast.parse(SMALL + 'c = Object(2, "red_3D_cuboid", False)\n'))
    v = validate_script("print('pick a')\n")
    assert not v.success and v.goal_details == ["the script declares no objects (literal Object(...) calls) "
                                                "to judge its plan against"]


def test_objects_declared_in_a_list_are_the_scripts_world():
    import ast as _ast

    from probeplan.validation import world_from_script

    source = SMALL.replace('a = Object(0, "red_3D_cuboid", False)\nb = Object(1, "black_1D_line", False)\n',
                           'objs = [Object(0, "red_3D_cuboid", False), Object(1, "black_1D_line", False)]\n')
    assert set(world_from_script(_ast.parse(source)).properties) == {"red_3D_cuboid", "black_1D_line"}
