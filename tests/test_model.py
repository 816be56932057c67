import pytest

from probeplan import dataset
from probeplan.model import (
    ObjectName, Property, ProbeplanError, SceneObject, Task, active_constraints, disambiguate,
    optimal_plan_length,
)


def test_paper_dataset_matches_the_paper():
    objs = dataset.paper_objects()
    assert len(objs) == 14
    assert [o.name for o in objs][:3] == ["red_3D_cuboid", "white_3D_cuboid", "yellow_3D_cuboid"]
    assert sum(len(dataset.instance_objects(n)) for n in dataset.INSTANCE_NUMBERS) == 184
    assert [o.name for o in dataset.instance_objects(15)] == [
        "white_3D_cuboid", "yellow_3D_cuboid", "white_3D_cylinder", "blue_2D_rectangle",
        "black_1D_line", "brown_3D_cylinder"]
    truth = dataset.ground_truth()
    assert truth["paper_06"] is Property.PLASTIC and truth["lookalike_A"] is Property.RIGID


def test_unknown_instance_is_a_user_error():
    with pytest.raises(ProbeplanError, match="instance 39"):
        dataset.instance_objects(39)


def test_names_parse_and_reject_contradictions():
    n = ObjectName.parse("red_3D_cuboid_2")
    assert (n.color, n.dimension.value, n.shape, n.duplicate, n.base) == ("red", "3D", "cuboid", 2, "red_3D_cuboid")
    with pytest.raises(ProbeplanError, match="not a 1D shape"):
        ObjectName.parse("black_1D_loop")
    assert disambiguate(["a_1D_line", "b_1D_line", "a_1D_line"]) == ["a_1D_line", "b_1D_line", "a_1D_line_2"]


def test_property_parsing_accepts_the_paper_quoting():
    for text in ("'is_plastic'", "`is_plastic'", "Plastic", '"is_plastic"'):
        assert Property.parse(text) is Property.PLASTIC
    with pytest.raises(ProbeplanError):
        Property.parse("is_squishy")


def test_rule_one_is_dropped_without_a_compressible_object():
    kept, warnings = active_constraints(dataset.instance_task(1).objects)
    assert 1 not in [c.number for c in kept]
    assert any("constraint 1" in w for w in warnings)
    kept, _ = active_constraints(dataset.instance_task(15).objects)
    assert {c.number for c in kept} == {1, 2, 3, 5}


def test_optimal_length_and_duplicates():
    assert optimal_plan_length(dataset.instance_task(15).objects) == 12 + 1 + 3
    with pytest.raises(ProbeplanError, match="duplicate"):
        Task([SceneObject("red_3D_cuboid"), SceneObject("red_3D_cuboid")])
