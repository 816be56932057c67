"""A push the pad never feels: something that gives way under less than the onset force is soft, not rigid.

The pad finds the top of what it presses where the force it feels first rises past about 1 N. A 1 cm ball of
clay or a finger-thin foam stick gives way under about that, so the pad went all its way down feeling next to
nothing, and the onset came late or never; the prober then reads how far below the top the robot saw the pad
went (docs/probing.md).
"""

from __future__ import annotations

import dataclasses
import numpy as np
import pytest

from probeplan.lab.simulator import probe_spec
from probeplan.lab.spec import parse_spec
from probeplan.model import Dimension, ProbeAction, Property
from probeplan.reasoner.probing.features import GAVE_WAY_FORCE, measure
from probeplan.reasoner.probing.measured import decide


def _solid(name: str, geometry: dict, material: dict):
    return parse_spec({"geometry": geometry, "appearance": {"rgba": [0.85, 0.3, 0.25, 1.0]}, "material": material},
                      f"{name}.yaml", name)


CASES = [
    # a 1.1 cm ball of play dough: yields under 0.2 N
    ("red_3D_sphere", {"shape": "sphere", "radius": 0.0055},
     {"young_modulus": 6.9e4, "damping": 0.002, "yield_strain": 0.024, "mass": 0.0009}, Property.PLASTIC),
    # a 1.2 x 1.6 x 6.8 cm stick of memory foam: 6 N/m as a whole
    ("red_3D_cuboid", {"shape": "box", "size": [0.016, 0.012, 0.068]},
     {"young_modulus": 1.5e3, "damping": 0.1, "mass": 0.0011}, Property.COMPRESSIBLE),
]


@pytest.mark.parametrize("name, geometry, material, truth", CASES, ids=[c[0] for c in CASES])
def test_what_gives_way_unfelt_is_soft(name, geometry, material, truth):
    record = probe_spec(_solid(name, geometry, material), ProbeAction.PUSH, seed=1)
    pressing = np.isin(record.sensing.phase, ["deform", "hold"])
    assert float(np.max(record.sensing.force[pressing])) < GAVE_WAY_FORCE    # the pad felt next to nothing
    f = measure(record, Dimension.D3)
    assert f["indentation_fraction"] > 0.3                           # it went down past the top it saw
    assert decide(record, name).property is truth
    # the same push told of an object a third as tall: the pad never got below that top, and the late (or no)
    # contact onset alone reads almost no give: the object would pass for rigid
    low = dataclasses.replace(record, target=dataclasses.replace(record.target, height=record.target.height * 0.3))
    assert measure(low, Dimension.D3)["indentation_fraction"] < 0.0957


def test_an_object_knocked_over_is_not_read_as_soft():
    from probeplan.reasoner.probing.features import _barely_felt

    # a 13 cm ABS box the pad tipped over (numbers of a measured trial): it gave no resistance, and from above it
    # now lies over 2.3 times its footprint
    toppled = {"peak_force_n": 0.8, "end_force_n": 0.3, "indentation_m": 0.0, "indentation_fraction": 0.0,
               "travel_m": 0.0, "commanded_travel_m": 0.07, "below_top_m": 0.06,
               "before_top_area_px": 2927.0, "after_top_area_px": 6787.0, "before_length_m": 0.073,
               "after_length_m": 0.144}
    f = dict(toppled)
    _barely_felt(f, 0.133)
    assert f["indentation_fraction"] == 0.0
    # the same push on something that stayed where it stood: it gave way under the pad
    stayed = dict(toppled, after_top_area_px=2900.0, after_length_m=0.074)
    _barely_felt(stayed, 0.133)
    assert stayed["indentation_fraction"] == pytest.approx(0.06 / 0.133) and stayed["travel_ratio"] > 0.8
    # and a push that was felt is left to the contact onset
    felt = dict(toppled, peak_force_n=22.0, after_top_area_px=2900.0, after_length_m=0.074)
    _barely_felt(felt, 0.133)
    assert felt["indentation_fraction"] == 0.0
