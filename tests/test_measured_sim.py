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
