"""The measured prober on the simulated lab: every paper object and the look-alikes A, B, C, on seeds not fitted on.

Each object is laid alone on the table, found by perception and probed with its
dimension's action, as in the pipeline; the ground truth only scores the answer.
"""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.dataset import ground_truth, lookalikes, paper_objects
from probeplan.reasoner.probing import probers
from probeplan.reasoner.probing.calibration import probe_paper_object

#: Seeds outside the calibration run's (see the header of thresholds.yaml), two per object.
SEEDS = (41, 57)
CASES = [(o.index, o.spec, o.name, seed) for o in paper_objects() + lookalikes() for seed in SEEDS]


@pytest.fixture(scope="module")
def prober():
    return probers.create("measured")


@pytest.mark.parametrize("index, spec, name, seed", CASES, ids=[f"{c[0]}-seed{c[3]}" for c in CASES])
def test_property_is_decided_right(prober, index, spec, name, seed):
    record = probe_paper_object(spec, name, seed)
    decision = prober.decide(record, name)
    truth = ground_truth()[spec]
    assert decision.property is truth, (
        f"object {index} ({name}) seed {seed}: decided {decision.property.word}, truth {truth.word}; "
        f"{decision.evidence['summary']}")
    # the branch the tree took is in the evidence, with the numbers it compared
    assert decision.evidence["branch"][0]["measure"] == "change_during"
    assert decision.evidence["measurements"]["change_during"] == decision.evidence["branch"][0]["value"]


def _rod(young_modulus: float, yield_strain: float, density: float, rgba=(0.1, 0.6, 0.3, 1.0)):
    """A short rod (12 cm, 5.6 mm): bent, most of it lies under the grippers, out of the top camera's sight."""
    import math

    from probeplan.lab.spec import parse_spec

    length, d = 0.1254, 0.005639
    doc = {"geometry": {"shape": "rod", "length": length, "diameter": d}, "appearance": {"rgba": list(rgba)},
           "material": {"young_modulus": young_modulus, "damping": 0.03, "yield_strain": yield_strain,
                        "mass": density * math.pi * d * d / 4 * length, "friction": 0.6}}
    return parse_spec(doc, "short_rod.yaml", "short_rod")


@pytest.mark.parametrize("young_modulus, yield_strain, density, truth", [
    (4.4e6, 0.0, 1150, "is_bendable"),          # a polyurethane cord
    (2.0e5, 0.01, 1800, "is_plastic"),          # modelling clay
    (2.0e11, 0.002, 7850, "is_rigid"),          # a steel pin
])
def test_a_short_rod_bent_out_of_sight_is_decided_by_what_the_hands_felt(prober, young_modulus, yield_strain, density,
                                                                      truth):
    from probeplan.lab.simulator import probe_spec
    from probeplan.model import ProbeAction

    record = probe_spec(_rod(young_modulus, yield_strain, density), ProbeAction.BEND, seed=1)
    decision = prober.decide(record, "green_1D_line")
    m = decision.evidence["measurements"]
    assert decision.property.value == truth, decision.evidence["summary"]
    if truth == "is_rigid":
        # a part that does not give way keeps the distance between the hands holding it
        assert abs(m["grasp_change"]) < 0.01 and m["change_during"] < prober.thresholds.change
    else:
        # bent round so tight that the top camera sees little of it, yet the hands came together
        assert m["grasp_change"] > 0.25 and m["change_during"] == m["grasp_change"]
        assert m["image_change_during"] < m["grasp_change"]


def test_a_small_wooden_ball_pressed_by_the_pad_does_not_give_way(prober):
    # a 30 g oak sphere is a chain of four light slabs; with MuJoCo's default contact impedance the pad and
    # the table sank into them by 3 mm under the 22 N push, which the robot felt as an 8 % indentation
    from probeplan.lab.simulator import probe_spec
    from probeplan.lab.spec import parse_spec
    from probeplan.model import ProbeAction

    doc = {"geometry": {"shape": "sphere", "radius": 0.02176}, "appearance": {"rgba": [0.6, 0.4, 0.22, 1.0]},
           "material": {"young_modulus": 1.18e10, "damping": 0.002, "yield_strain": 0.00356, "poisson": 0.35,
                        "mass": 0.0304, "friction": 0.53}}
    record = probe_spec(parse_spec(doc, "oak_ball.yaml", "oak_ball"), ProbeAction.PUSH, seed=1)
    decision = prober.decide(record, "brown_3D_sphere")
    m = decision.evidence["measurements"]
    assert decision.property.value == "is_rigid", decision.evidence["summary"]
    assert m["peak_force_n"] > 20 and m["indentation_m"] < 0.001 and m["change_during"] < 0.02
