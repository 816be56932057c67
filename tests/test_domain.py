"""The domain generator: predicates, actions compiled from C, and its two renderings."""

from __future__ import annotations

import contextlib
import io

import pytest

from probeplan import dataset
from probeplan.domain import Fact, Requires, SomeInBin, build_problem, compile_domain, pddl_texts, render_domain
from probeplan.instance import describe_instance
from probeplan.model import ProbeplanError, Property, SceneObject, Task

P = Property


def _task(*objs: tuple[str, set[Property]]) -> Task:
    return Task([SceneObject(n, frozenset(p)) for n, p in objs])


def _conditions(domain, action):
    return {pre.rule: pre.condition for pre in domain.action(action).preconditions}


def test_instance_15_compiles_rules_1_2_3_5_into_the_right_actions():
    d = compile_domain(dataset.instance_task(15))
    assert d.constraints == (1, 2, 3, 5)
    assert d.properties == (P.RIGID, P.BENDABLE, P.COMPRESSIBLE, P.PLASTIC)
    assert [w for w in d.warnings if "constraint 4" in w]
    place = _conditions(d, "place")
    assert place[1] == Requires(Fact("is_plastic"), SomeInBin("is_compressible"))
    assert place[3] == Requires(Fact("is_bendable"), Fact("is_bent"))
    assert 4 not in place
    assert _conditions(d, "push")[2] == Fact("in_bin")
    assert _conditions(d, "bend")[5] == Fact("is_plastic", False)
    assert not d.action("fold").enabled and d.action("bend").enabled and d.action("push").enabled


def test_rule_one_is_dropped_without_a_compressible_object():
    d = compile_domain(dataset.instance_task(1))   # plastic and rigid only
    assert 1 not in d.constraints
    assert 1 not in _conditions(d, "place")
    assert any(w.startswith("constraint 1 dropped") for w in d.warnings)
    assert not d.action("push").enabled


def test_predicates_come_from_the_properties_present_plus_the_domains_own():
    d = compile_domain(_task(("black_1D_line", {P.BENDABLE})))
    names = [p.name for p in d.predicates]
    assert names[0] == "is_bendable" and "is_plastic" not in names
    assert {"in_bin", "handempty", "holding", "is_bent", "is_folded", "is_pushed"} <= set(names)


@pytest.mark.parametrize("props", [{P.PLASTIC, P.BENDABLE}, {P.RIGID, P.COMPRESSIBLE}, {P.BENDABLE, P.FOLDABLE}])
def test_contradictory_properties_are_refused(props):
    with pytest.raises(ProbeplanError, match="contradict"):
        compile_domain(_task(("black_1D_line", props)))


def test_an_object_without_properties_is_a_warning():
    d = compile_domain(_task(("black_1D_line", set()), ("red_3D_cuboid", {P.RIGID})))
    assert any("black_1D_line has no known property" in w for w in d.warnings)


class _Run:
    """Execute a rendered domain in-process and drive its Action methods."""

    def __init__(self, task: Task):
        self.domain = compile_domain(task)
        inst = describe_instance(task, self.domain)
        ns: dict = {}
        exec(render_domain(self.domain) + "\n" + inst.initial_state_python(), ns)
        self.ns = ns
        self.objects = {ns[f"object{i}"].name: ns[f"object{i}"] for i in range(len(task.objects))}
        self.action = ns["Action"]()
        self.box = ns["Box"](index=0, name="box", object_type="box", in_bin_objects=[])

    def __call__(self, *steps: str) -> list[str]:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            for step in steps:
                verb, name = step.split()
                getattr(self.action, verb)(self.objects[name], self.box)
        return buf.getvalue().splitlines()


def test_python_rendering_enforces_rule_one():
    run = _Run(_task(("blue_2D_rectangle", {P.PLASTIC}), ("yellow_3D_cuboid", {P.COMPRESSIBLE})))
    assert run("pick blue_2D_rectangle", "place blue_2D_rectangle") == [
        "pick blue_2D_rectangle", "Cannot place blue_2D_rectangle"]
    run = _Run(_task(("blue_2D_rectangle", {P.PLASTIC}), ("yellow_3D_cuboid", {P.COMPRESSIBLE})))
    out = run("pick yellow_3D_cuboid", "place yellow_3D_cuboid", "push yellow_3D_cuboid",
              "pick blue_2D_rectangle", "place blue_2D_rectangle")
    assert not [line for line in out if line.startswith("Cannot")]
    assert all(o.in_bin for o in run.objects.values())
    assert run.objects["yellow_3D_cuboid"].is_pushed


def test_python_rendering_enforces_bend_before_place_push_after_place_and_the_hand():
    run = _Run(_task(("black_1D_line", {P.BENDABLE}), ("yellow_3D_cuboid", {P.COMPRESSIBLE})))
    assert run("push yellow_3D_cuboid") == ["Cannot push yellow_3D_cuboid"]            # rule 2: not in the bin
    assert run("pick black_1D_line", "place black_1D_line") == ["pick black_1D_line", "Cannot place black_1D_line"]
    assert run("bend black_1D_line") == ["Cannot bend black_1D_line"]                  # the hand is full
    assert run("fold black_1D_line") == ["Cannot fold black_1D_line"]                  # no foldable object at all


def test_python_rendering_keeps_plastic_objects_undeformed():
    run = _Run(_task(("gray_1D_line", {P.PLASTIC}), ("black_1D_line", {P.BENDABLE}),
                     ("yellow_3D_cuboid", {P.COMPRESSIBLE})))
    assert run("bend gray_1D_line") == ["Cannot bend gray_1D_line"]
    assert run("bend black_1D_line") == ["bend black_1D_line"]


def test_pddl_rendering_has_the_same_constraints():
    task = dataset.instance_task(15)
    d = compile_domain(task)
    domain_text, problem_text = pddl_texts(build_problem(d, describe_instance(task, d)))
    assert "(:action fold" not in domain_text          # no foldable object: the action is left out
    assert "(exists (?other - obj)" in domain_text
    assert "(or (not (is_bendable ?o)) (is_bent ?o))" in domain_text
    assert "(is_pushed yellow_3d_cuboid)" in problem_text and "(is_pushed white_3d_cuboid)" not in problem_text
    assert "(:metric minimize (total-cost))" in problem_text
