"""The robot's own model says where it is in every capture, so an object may be painted like the robot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from probeplan.lab.ranges import check_supported
from probeplan.lab.simulator import probe_spec
from probeplan.lab.spec import parse_spec, resolve_spec
from probeplan.model import ProbeAction, ProbeplanError, Property
from probeplan.reasoner.probing.features import end_effector_mask, grown
from probeplan.reasoner.probing.measured import decide

CYAN = [0.15, 0.72, 0.85, 1.0]          # the robot's own hue band, saturated


def _spec(name: str, geometry: dict, material: dict):
    return parse_spec({"geometry": geometry, "appearance": {"rgba": CYAN}, "material": material},
                      f"{name}.yaml", name)


CASES = [
    ("cyan_3D_cuboid", {"shape": "box", "size": [0.07, 0.06, 0.05]},
     {"young_modulus": 1.0e4, "damping": 0.05, "mass": 0.006}, Property.COMPRESSIBLE),
    ("cyan_1D_line", {"shape": "rod", "length": 0.26, "diameter": 0.006},
     {"young_modulus": 2.0e7, "damping": 0.02, "mass": 0.009}, Property.BENDABLE),
    ("cyan_2D_rectangle", {"shape": "sheet", "length": 0.24, "width": 0.18, "thickness": 0.0008},
     {"young_modulus": 5.0e5, "damping": 0.05, "mass": 0.014}, Property.FOLDABLE),
]


@pytest.mark.parametrize("name,geometry,material,truth", CASES, ids=[c[0] for c in CASES])
def test_an_object_painted_like_the_robot_is_probed_and_decided(name, geometry, material, truth):
    spec = _spec(name, geometry, material)
    check_supported(spec)                                   # no longer refused for its colour
    record = probe_spec(spec, ProbeAction.for_dimension(spec.dimension))
    assert set(record.robot_masks) == {"before", "during", "after"}
    assert decide(record, name).property is truth
    # found by its paint instead, the object itself is taken for the robot: the decision cannot stand
    blind = dataclasses.replace(record, robot_masks={})
    try:
        assert decide(blind, name).property is not truth
    except ProbeplanError as e:                             # … or nothing of it is left to see
        assert "no object visible" in str(e)


def test_the_model_mask_covers_the_painted_robot():
    record = probe_spec(resolve_spec("paper_10"), ProbeAction.BEND)
    for phase, views in record.robot_masks.items():
        for view, mask in views.items():
            painted = end_effector_mask(record.images[phase][view])
            model = grown(mask)
            assert painted.any() and model.shape == painted.shape
            assert (painted & model).sum() / (painted | model).sum() > 0.95, (phase, view)


def test_a_robot_mask_of_the_wrong_size_is_one_clear_error():
    record = probe_spec(resolve_spec("paper_10"), ProbeAction.BEND)
    bad = {ph: {v: np.zeros((4, 4), bool) for v in views} for ph, views in record.robot_masks.items()}
    with pytest.raises(ProbeplanError, match="robot's mask"):
        decide(dataclasses.replace(record, robot_masks=bad), "black_1D_line")
