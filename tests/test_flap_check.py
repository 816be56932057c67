"""The flap check: a sheet decided foldable is folded again, only a short flap, before the robot believes it.

Standing the folded half up and letting go tells a kept crease from one that let go only if the half can
hold itself up; a half of household foil curls over under its own weight and falls either way. The rule is
tested with scripted decisions, the lab's flap fold from the simulator's own state, and the whole path on
16 µm kitchen foil, which the half fold alone decides foldable.
"""

from __future__ import annotations

import copy

import pytest

from probeplan.lab.base import ProbeFailed, ProbeRefused, ProbeTarget
from probeplan.lab.fidelity import probe_with_state
from probeplan.lab.motion import flap_on_a_hinge
from probeplan.lab.probing import folding_a_flap
from probeplan.lab.simulator import probe_spec
from probeplan.lab.spec import library_dir, load_spec_file
from probeplan.lab.world import world_config
from probeplan.model import Dimension, ProbeAction, Property
from probeplan.reasoner.probing import ProbeDecision, Prober
from probeplan.reasoner.probing.measured import MeasuredProber
from probeplan.reasoner.probing.reprobe import FLAP, FLAP_SHEET, REPROBE_MARGIN, decide_with_reprobe

FOIL = library_dir() / "everyday" / "kitchen_foil.yaml"


class _Record:
    def __init__(self, length: float, action: ProbeAction = ProbeAction.FOLD, flap: float | None = None) -> None:
        self.action, self.strength, self.flap = action, 1.0, flap
        self.target = ProbeTarget((0.0, 0.0), (length, 0.8 * length), 0.001, Dimension.D2, "sheet")


class FlapProber(Prober):
    """Decides the half fold and the flap fold as scripted."""

    name = "scripted"

    def __init__(self, half: tuple[Property, float], flap: tuple[Property, float]) -> None:
        self.half, self.flap = half, flap

    def decide(self, record, name):
        prop, margin = self.flap if record.flap is not None else self.half
        return ProbeDecision(prop, {"summary": prop.word}, "scripted", margin)


def lab_of(length: float, asked: list):
    def again(strength: float = 1.0, flap: float | None = None):
        asked.append((strength, flap))
        return _Record(length, flap=flap if flap is None else flap + 0.003)    # the lab folds on a hinge nearby
    return again


def test_a_flap_that_stays_up_decides_plastic_and_the_evidence_keeps_both_folds():
    asked: list = []
    prober = FlapProber((Property.FOLDABLE, 0.9), (Property.PLASTIC, 1.8))
    first = _Record(0.25)
    kept = decide_with_reprobe(prober, first, "gray_2D_rectangle", lab_of(0.25, asked))
    assert asked == [(1.0, FLAP)]
    assert kept.decision.property is Property.PLASTIC and kept.chosen == 1 and kept.records[0] is first
    check = kept.decision.evidence["flap_check"]
    assert [(p["property"], p["margin"]) for p in check["probes"]] == [("is_foldable", 0.9), ("is_plastic", 1.8)]
    assert check["chosen"] == 1 and check["probes"][1]["flap_m"] == pytest.approx(FLAP + 0.003)


@pytest.mark.parametrize("flap_answer", [(Property.FOLDABLE, 0.9), (Property.RIGID, 2.0),
                                         (Property.PLASTIC, REPROBE_MARGIN - 0.01)])
def test_a_flap_that_fell_did_not_fold_or_stood_unclearly_leaves_the_sheet_foldable(flap_answer):
    asked: list = []
    kept = decide_with_reprobe(FlapProber((Property.FOLDABLE, 0.9), flap_answer), _Record(0.25),
                               "gray_2D_rectangle", lab_of(0.25, asked))
    assert asked == [(1.0, FLAP)]
    assert kept.decision.property is Property.FOLDABLE and kept.chosen == 0 and len(kept.records) == 2
    assert kept.decision.evidence["flap_check"]["chosen"] == 0


def test_only_a_long_sheet_decided_foldable_by_a_fold_is_checked():
    for record, half in ((_Record(FLAP_SHEET - 0.01), (Property.FOLDABLE, 0.9)),       # its half is short already
                         (_Record(0.25), (Property.PLASTIC, 0.9)),                      # it kept the fold anyway
                         (_Record(0.25), (Property.RIGID, 0.9)),
                         (_Record(0.25, ProbeAction.BEND), (Property.FOLDABLE, 0.9))):
        asked: list = []
        kept = decide_with_reprobe(FlapProber(half, (Property.PLASTIC, 2.0)), record, "gray_2D_rectangle",
                                   lab_of(0.25, asked))
        assert asked == [] and "flap_check" not in kept.decision.evidence and kept.decision.property is half[0], (
            record.target.long_side, record.action, half)


@pytest.mark.parametrize("error", [ProbeFailed("unstable"), ProbeRefused("this robot folds no flaps"), None])
def test_a_flap_probe_that_fails_or_is_refused_leaves_the_decision_with_the_error(error):
    def again(strength: float = 1.0, flap: float | None = None):
        if error is None:
            return _Record(0.25)            # a lab that ignores the request and folds the sheet in half again
        raise error

    # the scripted prober would call a record without a flap length foldable; one with plastic
    kept = decide_with_reprobe(FlapProber((Property.FOLDABLE, 0.9), (Property.PLASTIC, 2.0)), _Record(0.25),
                               "gray_2D_rectangle", again)
    assert kept.decision.property is Property.FOLDABLE
    message = str(error) if error is not None else "the lab folded no flap (its record has no flap length)"
    assert kept.decision.evidence["flap_check"]["probe"] == {"error": message}


def test_the_lab_folds_a_flap_on_a_hinge_and_refuses_one_it_cannot_fold():
    assert flap_on_a_hinge(0.05, 0.25, 14) == pytest.approx(3 * 0.25 / 14)          # 5.36 cm: the third hinge
    assert flap_on_a_hinge(0.05, 0.35, 14) == pytest.approx(2 * 0.35 / 14)
    assert flap_on_a_hinge(0.01, 0.20, 14) == pytest.approx(2 * 0.20 / 14)          # never under two strips
    cfg = world_config()
    sheet = ProbeTarget((0.0, 0.0), (0.25, 0.2), 0.001, Dimension.D2, "sheet")
    assert folding_a_flap(cfg, ProbeAction.FOLD, sheet, None) is cfg
    assert folding_a_flap(cfg, ProbeAction.FOLD, sheet, 0.05)["actions"]["fold"]["flap"] == 0.05
    assert "flap" not in cfg["actions"]["fold"]                                      # the standard is untouched
    for action, flap in ((ProbeAction.PUSH, 0.05), (ProbeAction.FOLD, 0.2), (ProbeAction.FOLD, 0.01),
                         (ProbeAction.FOLD, float("nan"))):
        with pytest.raises(ProbeRefused, match="flap"):
            folding_a_flap(cfg, action, sheet, flap)


def test_kitchen_foil_keeps_a_flap_up_though_its_half_falls():
    """From the simulator's state: the half fold keeps little of its turning, the flap fold much more."""
    spec = load_spec_file(FOIL)
    _, half = probe_with_state(spec, seed=1)
    flapped = copy.deepcopy(world_config())
    flapped["actions"]["fold"]["flap"] = FLAP
    _, flap = probe_with_state(spec, seed=1, world=flapped)
    assert half.during > 150 and half.kept < 0.15, half
    assert flap.during > 60 and flap.kept > 0.25, flap


def test_kitchen_foil_is_decided_plastic_by_the_flap_check():
    spec = load_spec_file(FOIL)
    first = probe_spec(spec, ProbeAction.FOLD, seed=2, label="gray_2D_rectangle")

    def again(strength: float = 1.0, flap: float | None = None):
        return probe_spec(spec, ProbeAction.FOLD, seed=3, label="gray_2D_rectangle", strength=strength, flap=flap)

    kept = decide_with_reprobe(MeasuredProber(), first, "gray_2D_rectangle", again)
    check = kept.decision.evidence["flap_check"]
    assert check["probes"][0]["property"] == "is_foldable"                          # the half fell
    assert kept.decision.property is Property.PLASTIC and kept.record.flap == pytest.approx(3 * 0.25 / 14, abs=0.004)


def test_a_run_learns_the_foil_plastic_and_keeps_both_folds_and_their_images(tmp_path):
    import os

    from probeplan.knowledge import KnowledgeBase
    from probeplan.lab import labs
    from probeplan.lab.base import LabScene
    from probeplan.reasoner.namers import namers
    from probeplan.reasoner.reasoner import PropertyReasoner
    from probeplan.report.content import _evidence_blocks

    with labs.create("mujoco") as lab:
        lab.setup(LabScene([str(FOIL)], name="foil"), seed=5)
        with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
            result = PropertyReasoner(kb, namers.create("offline"), MeasuredProber(), tmp_path / "out").run(lab)
            (obj,) = result.objects
            stored = kb.get(obj.name)
    assert obj.properties == {Property.PLASTIC} and stored.properties == {Property.PLASTIC}
    check = stored.evidence["prober"]["flap_check"]
    assert [p["property"] for p in check["probes"]] == ["is_foldable", "is_plastic"] and check["chosen"] == 1
    sides = [p["images"]["after"]["side"] for p in check["probes"]]
    assert sides[0] != sides[1] and all(os.path.isfile(s) for s in sides)
    # the kept flap's images are the object's own; the half fold's sit beside them
    assert os.path.basename(os.path.dirname(sides[0])) == "strength_1" and "strength_" not in sides[1]
    text = repr(_evidence_blocks(stored.evidence))
    assert "m flap" in text and "in half" in text and "not kept" in text


def test_the_probe_command_folds_a_flap_and_refuses_one_for_a_push(cli, tmp_path):
    import json

    code, out, _ = cli("probe", "--spec", str(FOIL), "--flap", "0.05", "--frames", "0", "--decide", "--json",
                       "-o", str(tmp_path / "foil"))
    result = json.loads(out)
    assert code == 0 and result["flap_m"] == pytest.approx(3 * 0.25 / 14, abs=0.004)
    assert result["decision"]["property"] == "is_plastic"
    code, out, err = cli("probe", "--object", "paper_05", "--flap", "0.05", "-o", str(tmp_path / "foam"))
    assert code != 0 and "only a fold can fold a flap" in err and len(err.strip().splitlines()) == 1
