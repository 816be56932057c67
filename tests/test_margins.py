"""Margins, the re-probe rule and the firmer probe, and the rod measure that does not depend on the rod's width."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.knowledge import KnowledgeBase
from probeplan.lab import labs
from probeplan.lab.base import LabScene, ProbeFailed
from probeplan.model import Dimension, ProbeAction, Property
from probeplan.reasoner.namers import namers
from probeplan.reasoner.probing import ProbeDecision, Prober
from probeplan.reasoner.probing.features import _changes, centreline_spread
from probeplan.reasoner.probing.measured import Thresholds, classify, node_margin
from probeplan.reasoner.probing.reprobe import REPROBE_MARGIN, REPROBE_STRENGTH, decide_with_reprobe
from probeplan.reasoner.reasoner import PropertyReasoner

T = Thresholds(change=0.1, residual=0.4)


# ---------------------------------------------------------------------------------------------- margins

def test_every_node_carries_its_margin_in_units_of_its_threshold():
    prop, branch = classify({"change_during": 0.3, "residual": 0.5}, Dimension.D1, T)
    assert prop is Property.PLASTIC
    assert branch[0]["margin"] == pytest.approx(2.0) and branch[1]["margin"] == pytest.approx(0.25)
    prop, branch = classify({"change_during": 0.05, "residual": 0.0}, Dimension.D3, T)
    assert prop is Property.RIGID and len(branch) == 1 and branch[0]["margin"] == pytest.approx(0.5)
    # on the threshold the margin is 0, and it grows the same way on either side
    assert node_margin(0.1, 0.1) == 0.0
    assert node_margin(0.08, 0.1) == pytest.approx(node_margin(0.12, 0.1))


# ---------------------------------------------------------------------------------------------- the rod measure

def test_the_rods_own_width_is_taken_out_of_the_bend_measure():
    # a straight rod reads 0 whatever its width, and a thin and a thick rod bent into the same arc read alike
    for width in (0.01, 0.05, 0.1):
        assert centreline_spread(width, width) == 0.0
    arc = 0.2                                      # the centreline's own spread across the axis
    thin, thick = 0.02, 0.09                       # the silhouettes' spreads when straight
    readings = [centreline_spread(math.hypot(arc, w), w) for w in (thin, thick)]
    assert readings == pytest.approx([arc, arc])
    # what it replaced, the plain difference of spreads, reads the thick rod as much straighter
    assert math.hypot(arc, thick) - thick < 0.75 * (math.hypot(arc, thin) - thin)
    # a silhouette narrower than before (noise, occlusion) reads negative, not as a bend
    assert centreline_spread(0.03, 0.04) < 0
    ch = _changes({"before_spread": thick, "during_spread": math.hypot(arc, thick),
                   "after_spread": thick}, Dimension.D1)
    assert ch["change_during"] == pytest.approx(arc) and ch["residual"] == pytest.approx(0.0)


# ---------------------------------------------------------------------------------------------- the rule

class _Record:
    def __init__(self, strength: float) -> None:
        self.strength = strength
        self.action = ProbeAction.BEND          # the flap check (tests/test_flap_check.py) is for folds only


class MarginProber(Prober):
    """Answers with a property and margin chosen per probe strength."""

    name = "margins"

    def __init__(self, answers: dict[float, tuple[Property, float | None]]) -> None:
        self.answers, self.seen = answers, []

    def decide(self, record, name):
        self.seen.append(record.strength)
        prop, margin = self.answers[record.strength]
        return ProbeDecision(prop, {"summary": f"{prop.word} at {record.strength}"}, "margins", margin)


def test_a_clear_decision_is_not_probed_again():
    asked = []
    for margin in (REPROBE_MARGIN, 0.9, None):          # at the bound, above it, or no margin at all
        prober = MarginProber({1.0: (Property.RIGID, margin)})
        kept = decide_with_reprobe(prober, _Record(1.0), "x_1D_line", lambda s: asked.append(s))
        assert kept.decision.property is Property.RIGID and kept.records == [kept.record]
        assert "reprobe" not in kept.decision.evidence
    assert asked == []


def test_a_close_decision_is_probed_again_firmer_and_the_clearer_probe_decides():
    strengths = []

    def again(s):
        strengths.append(s)
        return _Record(s)

    prober = MarginProber({1.0: (Property.RIGID, 0.1), REPROBE_STRENGTH: (Property.BENDABLE, 0.8)})
    first = _Record(1.0)
    kept = decide_with_reprobe(prober, first, "x_1D_line", again)
    assert strengths == [REPROBE_STRENGTH] and prober.seen == [1.0, REPROBE_STRENGTH]
    assert kept.decision.property is Property.BENDABLE and kept.chosen == 1 and kept.records[0] is first
    ev = kept.decision.evidence["reprobe"]
    assert ev["bound"] == REPROBE_MARGIN and ev["strength"] == REPROBE_STRENGTH and ev["agree"] is False
    assert [(p["strength"], p["property"], p["margin"]) for p in ev["probes"]] == [
        (1.0, "is_rigid", 0.1), (REPROBE_STRENGTH, "is_bendable", 0.8)]
    # when the firmer probe is even less clear, the first one decides
    prober = MarginProber({1.0: (Property.RIGID, 0.3), REPROBE_STRENGTH: (Property.BENDABLE, 0.05)})
    kept = decide_with_reprobe(prober, _Record(1.0), "x_1D_line", again)
    assert kept.decision.property is Property.RIGID and kept.chosen == 0
    assert len(kept.decision.evidence["reprobe"]["probes"]) == 2


def test_a_failed_second_probe_leaves_the_first_decision_with_the_failure_recorded():
    def again(s):
        raise ProbeFailed("simulation became unstable")

    prober = MarginProber({1.0: (Property.FOLDABLE, 0.2)})
    kept = decide_with_reprobe(prober, _Record(1.0), "x_2D_rectangle", again)
    assert kept.decision.property is Property.FOLDABLE and kept.chosen == 0
    probes = kept.decision.evidence["reprobe"]["probes"]
    assert probes[1] == {"strength": REPROBE_STRENGTH, "error": "simulation became unstable"}


# ---------------------------------------------------------------------------------------------- the lab

def test_a_firmer_push_goes_deeper_and_the_record_says_how_firm():
    from probeplan.lab.probing import MAX_PUSH_DEPTH_FRACTION, firmer
    from probeplan.lab.simulator import probe_spec, world_config
    from probeplan.lab.spec import resolve_spec

    cfg = world_config()
    f = firmer(cfg, 1.5)
    assert f["end_effector"]["moving"]["max_force"] == pytest.approx(1.5 * cfg["end_effector"]["moving"]["max_force"])
    assert f["actions"]["push"]["force_limit"] == pytest.approx(1.5 * cfg["actions"]["push"]["force_limit"])
    assert firmer(cfg, 2.0)["actions"]["push"]["depth_fraction"] <= MAX_PUSH_DEPTH_FRACTION
    assert firmer(cfg, 1.0) is cfg and cfg["actions"]["push"]["force_limit"] == 22.0     # the standard is untouched
    with pytest.raises(ValueError, match="strength"):
        firmer(cfg, 0.0)
    spec = resolve_spec("paper_05")                                  # a foam cylinder
    std = probe_spec(spec, ProbeAction.PUSH, seed=2)
    firm = probe_spec(spec, ProbeAction.PUSH, seed=2, strength=1.5)
    assert (std.strength, firm.strength) == (1.0, 1.5)
    commanded = [float(r.sensing.extra["commanded_travel"][0]) for r in (std, firm)]
    assert commanded[1] == pytest.approx(1.5 * commanded[0], rel=1e-6)
    depth = [float(np.max(r.sensing.ee_position[:, 2]) - np.min(r.sensing.ee_position[:, 2])) for r in (std, firm)]
    assert depth[1] > depth[0]                                        # the soft foam let the pad go deeper


# ---------------------------------------------------------------------------------------------- in a run

class ScriptedMargins(Prober):
    """Decides every object; the cable's first probe is close to a threshold, its firmer one clear."""

    name = "scripted"

    def decide(self, record, name):
        if name.startswith("black_1D_line"):
            prop, margin = ((Property.RIGID, 0.05) if record.strength == 1.0 else (Property.BENDABLE, 0.9))
        else:
            prop, margin = Property.RIGID, 0.9
        return ProbeDecision(prop, {"summary": f"{prop.word}"}, "scripted", margin)


class StrengthLab:
    def __init__(self, lab) -> None:
        self.lab, self.probes = lab, []

    def capture(self):
        return self.lab.capture()

    def capture_background(self):
        return self.lab.capture_background()

    def probe(self, target, action, strength=1.0):
        self.probes.append((target.label, strength))
        return self.lab.probe(target, action, strength=strength)


def test_the_reasoner_probes_a_close_object_again_and_keeps_both_probes_as_evidence(tmp_path):
    with labs.create("mujoco") as mujoco_lab:
        mujoco_lab.setup(LabScene(["paper_02", "paper_10"], name="close"), seed=3)
        lab = StrengthLab(mujoco_lab)
        with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
            result = PropertyReasoner(kb, namers.create("offline"), ScriptedMargins(), tmp_path / "out").run(lab)
            stored = kb.get("black_1D_line")
    assert ("black_1D_line", 1.0) in lab.probes and ("black_1D_line", REPROBE_STRENGTH) in lab.probes
    assert [s for label, s in lab.probes if label == "white_3D_cuboid"] == [1.0]          # clear: probed once
    cable = {o.name: o for o in result.objects}["black_1D_line"]
    assert cable.properties == {Property.BENDABLE} and stored.properties == {Property.BENDABLE}
    rp = stored.evidence["prober"]["reprobe"]
    assert [p["property"] for p in rp["probes"]] == ["is_rigid", "is_bendable"] and rp["chosen"] == 1
    # both probes' images are on disk, each next to its summary
    for p in rp["probes"]:
        assert all(os.path.isfile(path) for views in p["images"].values() for path in views.values())
    assert rp["probes"][0]["images"]["after"]["side"] != rp["probes"][1]["images"]["after"]["side"]
