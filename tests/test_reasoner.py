"""The property reasoner (Alg. 1): K hits and misses, duplicates, evidence, and the namers and probers it uses."""

from __future__ import annotations

import json
import re
import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.knowledge import Entry, KnowledgeBase, Provenance
from probeplan.lab import labs
from probeplan.lab.base import LabScene, ProbeFailed, ProbeRecord, ProbeTarget, SensingSeries
from probeplan.lab.simulator import instance_scene
from probeplan.llm import ReplayChat
from probeplan.model import Dimension, ProbeAction, ProbeplanError, Property
from probeplan.reasoner.namers import LLMNamer, Namer, match_names, namers
from probeplan.reasoner.probing import ProbeDecision, Prober, probers
from probeplan.reasoner.reasoner import PropertyReasoner

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"


class ScriptedProber(Prober):
    """A prober double: answers from a table by base name and remembers what it was shown."""

    name = "scripted"

    def __init__(self, answers: dict[str, Property]) -> None:
        self.answers = answers
        self.calls: list[tuple[str, ProbeAction]] = []

    def decide(self, record: ProbeRecord, name: str) -> ProbeDecision:
        self.calls.append((name, record.action))
        base = "_".join(name.split("_")[:3])
        return ProbeDecision(self.answers[base], {"seen_phases": sorted(record.images), "note": "scripted"}, "scripted")


class CountingLab:
    """The MuJoCo lab, counting the probes it is asked for."""

    def __init__(self, lab) -> None:
        self.lab = lab
        self.probes: list[tuple[str, ProbeAction]] = []

    def capture(self):
        return self.lab.capture()

    def capture_background(self):
        return self.lab.capture_background()

    def probe(self, target, action, strength=1.0):
        self.probes.append((target.label, action))
        return self.lab.probe(target, action, strength=strength)


@pytest.fixture(scope="module")
def duplicate_scene():
    """Two identical hard blocks and a cable: three detections, two base names."""
    lab = labs.create("mujoco")
    lab.setup(LabScene(["paper_02", "paper_10", "paper_02"], name="dupes"), seed=3)
    yield lab
    lab.close()


ANSWERS = {"white_3D_cuboid": Property.RIGID, "black_1D_line": Property.BENDABLE}


def test_unseen_objects_are_probed_once_per_base_name_and_learned(duplicate_scene, tmp_path):
    lab = CountingLab(duplicate_scene)
    prober = ScriptedProber(ANSWERS)
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        result = PropertyReasoner(kb, namers.create("offline"), prober, tmp_path / "out", policy="trust").run(lab)
        names = [o.name for o in result.objects]
        assert sorted(names) == ["black_1D_line", "white_3D_cuboid", "white_3D_cuboid_2"]
        # the duplicate shares the entry its twin just wrote: probed once, then found in K
        assert len(lab.probes) == 2 and len(prober.calls) == 2
        by_name = {o.name: o for o in result.objects}
        assert by_name["white_3D_cuboid_2"].source == "kb"
        assert {by_name["white_3D_cuboid"].source, by_name["black_1D_line"].source} == {"probed"}
        assert by_name["white_3D_cuboid_2"].properties == {Property.RIGID}
        assert by_name["white_3D_cuboid_2"].kb_status == "trusted"
        # sharing one unchecked decision is said, for every object of the shared name
        assert by_name["white_3D_cuboid_2"].kb["lookalike_warning"]
        assert any(w.startswith("white_3D_cuboid_2: possible look-alike") for w in result.warnings)
        assert result.kb_counts() == {"trusted": 1, "confirmed": 0, "contradicted": 0, "probed": 2}
        # the action follows the dimension
        assert dict(prober.calls) == {"white_3D_cuboid": ProbeAction.PUSH, "black_1D_line": ProbeAction.BEND}

        entry = kb.get("black_1D_line")
        assert entry.provenance is Provenance.PROBED and entry.properties == {Property.BENDABLE}
        ev = entry.evidence
        assert ev["method"] == "scripted" and ev["action"] == "bend"
        assert ev["prober"] == {"seen_phases": ["after", "before", "during"], "note": "scripted"}
        for phase in ("before", "during", "after"):
            for view in ("top", "side"):
                png = Path(ev["images"][phase][view])
                assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
                assert png.parent == (tmp_path / "out" / "probes" / "black_1D_line").resolve()
        csv = Path(ev["sensing"]).read_text().splitlines()
        assert csv[0].startswith("time,ee_x,ee_y,ee_z,force,phase") and len(csv) > 10
        assert ev["sensing_summary"]["peak_force_n"] >= 0
        assert len(kb) == 2


def test_a_second_run_probes_nothing(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), tmp_path / "a").run(
            CountingLab(duplicate_scene))
        lab = CountingLab(duplicate_scene)
        made = []

        def factory():
            made.append(1)
            return ScriptedProber(ANSWERS)

        again = PropertyReasoner(kb, namers.create("offline"), factory, tmp_path / "b", policy="trust").run(lab)
        assert [o.source for o in again.objects] == ["kb"] * 3
        assert lab.probes == [] and made == []      # no action, and the prober was never even created
        assert again.timings["probe"] == 0.0 and not (tmp_path / "b" / "probes").exists()
        assert {o.name: o.properties for o in again.objects}["black_1D_line"] == {Property.BENDABLE}


def test_known_objects_keep_what_k_says(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        kb.put(Entry("white_3D_cuboid", {Property.PLASTIC}, Provenance.MANUAL, {"said": "a person"}))
        lab = CountingLab(duplicate_scene)
        prober = ScriptedProber(ANSWERS)
        result = PropertyReasoner(kb, namers.create("offline"), prober, policy="trust").run(lab)
        by_name = {o.name: o for o in result.objects}
        assert by_name["white_3D_cuboid"].properties == {Property.PLASTIC}
        assert by_name["white_3D_cuboid"].provenance == "manual"
        assert by_name["white_3D_cuboid"].evidence == {"said": "a person"}
        assert [label for label, _ in lab.probes] == ["black_1D_line"]
        assert "images" not in kb.get("black_1D_line").evidence     # no out_dir: nothing saved, nothing claimed


def test_inconsistent_knowledge_is_used_with_a_warning(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        kb.put(Entry("black_1D_line", {Property.COMPRESSIBLE}))
        kb.put(Entry("white_3D_cuboid", {Property.RIGID}))
        result = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS),
                                  policy="trust").run(CountingLab(duplicate_scene))
        assert any("black_1D_line" in w and "is_compressible" in w for w in result.warnings)


def test_confirm_checks_every_hit_and_twin_and_catches_a_look_alike(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        # what a person once said about the block is wrong: the check finds it rigid
        kb.put(Entry("white_3D_cuboid", {Property.PLASTIC}, Provenance.MANUAL, {"said": "a person"}))
        lab, prober = CountingLab(duplicate_scene), ScriptedProber(ANSWERS)
        result = PropertyReasoner(kb, namers.create("offline"), prober, tmp_path / "out").run(lab)
        by_name = {o.name: o for o in result.objects}
        first, twin = by_name["white_3D_cuboid"], by_name["white_3D_cuboid_2"]
        assert first.kb_status == "contradicted" and first.properties == {Property.RIGID}
        assert first.kb["check"]["agreed"] is False and first.kb["check"]["stored_properties"] == ["is_plastic"]
        assert first.kb["new_variant"] and first.kb["stored_as"] == 2
        assert any(w.startswith("white_3D_cuboid: look-alike") and "is_rigid" in w for w in result.warnings)
        # the twin is checked too, against the variant that now looks most like it (the one its twin just
        # stored, with a measured size and colour; the manual entry has none), and the check agrees
        assert twin.kb_status == "confirmed" and twin.properties == {Property.RIGID} and twin.kb["variant"] == 2
        assert twin.kb["similarity"] > 0.9 and twin.kb["check"]["agreed"] is True
        assert by_name["black_1D_line"].kb_status == "probed"
        assert len(lab.probes) == 3 and result.check_cost()["checks"] == 2 and result.check_cost()["probes"] == 2
        variants = kb.variants("white_3D_cuboid")
        assert [(v.variant, v.properties) for v in variants] == [(1, {Property.PLASTIC}), (2, {Property.RIGID})]
        assert variants[1].signature["size"]["height_m"] > 0 and variants[1].signature["colour"]["name"] == "white"
        assert variants[1].signature["fingerprint"]["property"] == "is_rigid"
        check_png = Path(first.kb["check"]["images"]["after"]["top"])
        assert check_png.is_file() and check_png.parent.name == "white_3D_cuboid" and check_png.parent.parent.name == "checks"

        # next run, same K: the checks now agree with the variant they find and say so
        lab2 = CountingLab(duplicate_scene)
        again = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), tmp_path / "b").run(lab2)
        assert [o.kb_status for o in again.objects] == ["confirmed"] * 3
        assert again.kb_counts() == {"trusted": 0, "confirmed": 3, "contradicted": 0, "probed": 0}
        assert all(o.properties == {ANSWERS["_".join(o.name.split("_")[:3])]} for o in again.objects)
        assert len(kb.variants("white_3D_cuboid")) == 2 and len(lab2.probes) == 3
        assert kb.variants("black_1D_line")[0].checks[-1]["measured_property"] == "is_bendable"


class FilmingLab(CountingLab):
    """The MuJoCo lab recording frames of its probes, noting how many each probe was asked to record."""

    def __init__(self, lab, frames: int) -> None:
        super().__init__(lab)
        self.frames_per_probe = frames
        self.asked: list[int] = []

    def probe(self, target, action, strength=1.0):
        self.asked.append(self.frames_per_probe)
        self.lab.frames_per_probe = self.frames_per_probe
        try:
            return super().probe(target, action, strength)
        finally:
            self.lab.frames_per_probe = 0


def test_a_check_keeps_its_captures_and_plot_but_records_no_film(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        first = FilmingLab(duplicate_scene, 4)
        PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), tmp_path / "a").run(first)
        assert sorted(first.asked) == [0, 4, 4]     # learning films its probe; the twin (_2) is only checked
        assert list((tmp_path / "a" / "probes" / "black_1D_line").glob("animation_*.webp"))
        again = FilmingLab(duplicate_scene, 4)
        result = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), tmp_path / "b").run(again)
        assert [o.kb_status for o in result.objects] == ["confirmed"] * 3
        assert again.asked == [0, 0, 0] and again.frames_per_probe == 4    # checks film nothing; setting restored
        check = tmp_path / "b" / "checks" / "black_1D_line"
        assert (check / "after_top.png").is_file() and (check / "sensing.png").is_file()
        assert not list(check.glob("*.webp"))


def test_probe_policy_ignores_k_for_deciding_and_fills_it(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        kb.put(Entry("white_3D_cuboid", {Property.PLASTIC}, Provenance.MANUAL))
        lab = CountingLab(duplicate_scene)
        result = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), policy="probe").run(lab)
        assert [o.kb_status for o in result.objects] == ["probed"] * 3 and len(lab.probes) == 3
        assert {o.name: o.properties for o in result.objects}["white_3D_cuboid"] == {Property.RIGID}
        assert [v.properties for v in kb.variants("white_3D_cuboid")] == [{Property.PLASTIC}, {Property.RIGID}]


def test_a_prober_answer_the_dimension_forbids_is_refused(duplicate_scene, tmp_path):
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        bad = ScriptedProber({"white_3D_cuboid": Property.FOLDABLE, "black_1D_line": Property.BENDABLE})
        with pytest.raises(ProbeplanError, match="is_foldable for white_3D_cuboid"):
            PropertyReasoner(kb, namers.create("offline"), bad).run(CountingLab(duplicate_scene))
        assert kb.get("white_3D_cuboid") is None


def test_an_empty_table_is_a_clear_error(duplicate_scene, tmp_path):
    class Nothing(Namer):
        name = "nothing"

        def name_objects(self, perception):
            return []

    class EmptyTable(CountingLab):
        def capture(self):
            return self.lab.capture_background()

    with KnowledgeBase(tmp_path / "kb.sqlite") as kb, pytest.raises(ProbeplanError, match="no object found"):
        PropertyReasoner(kb, Nothing(), ScriptedProber({})).run(EmptyTable(duplicate_scene))


class FlakyLab(CountingLab):
    """The lab, failing the first probes of one object: ``failures`` exceptions raised in turn."""

    def __init__(self, lab, label: str, failures: list[Exception]) -> None:
        super().__init__(lab)
        self.label, self.failures = label, list(failures)

    def probe(self, target, action, strength=1.0):
        self.probes.append((target.label, action))
        if target.label == self.label and self.failures:
            raise self.failures.pop(0)
        return self.lab.probe(target, action, strength=strength)


class RefusingProber(ScriptedProber):
    """Refuses the first ``refusals`` records of one object, as the measured prober does when a grasp missed."""

    def __init__(self, answers, name: str, refusals: int) -> None:
        super().__init__(answers)
        self.refuse, self.refusals = name, refusals

    def decide(self, record, name):
        if name == self.refuse and self.refusals > 0:
            self.refusals -= 1
            self.calls.append((name, record.action))
            raise ProbeFailed("probe record: only 1 of the 2 grippers closed on the object; probe it again")
        return super().decide(record, name)


UNSTABLE = "simulation of black_1D_line became unstable during bend at t=2.00 s: a contact penetrated 7.0 mm"


def test_a_failed_probe_is_tried_again_and_the_attempts_are_evidence(duplicate_scene, tmp_path):
    lab = FlakyLab(duplicate_scene, "black_1D_line", [ProbeFailed(UNSTABLE)])
    prober = RefusingProber(ANSWERS, "black_1D_line", 1)
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        result = PropertyReasoner(kb, namers.create("offline"), prober, tmp_path / "out").run(lab)
        # attempt 1: the lab failed; attempt 2: the prober refused the record; attempt 3 decided
        assert [label for label, _ in lab.probes].count("black_1D_line") == 3
        assert [name for name, _ in prober.calls].count("black_1D_line") == 2
        ev = kb.get("black_1D_line").evidence
        assert ev["attempts"] == 3
        assert [(f["attempt"], f["stage"]) for f in ev["failed_attempts"]] == [(1, "lab"), (2, "prober")]
        assert ev["failed_attempts"][0]["error"] == UNSTABLE
        assert "probe it again" in ev["failed_attempts"][1]["error"]
        assert {o.name: o.properties for o in result.objects}["black_1D_line"] == {Property.BENDABLE}
        # an object that probed fine the first time says so, with no failures listed
        first = kb.get("white_3D_cuboid").evidence
        assert first["attempts"] == 1 and "failed_attempts" not in first


def test_after_two_retries_the_object_is_unknown_planned_as_plastic_and_not_learned(duplicate_scene, tmp_path):
    lab = FlakyLab(duplicate_scene, "black_1D_line", [ProbeFailed(UNSTABLE)] * 2)
    prober = RefusingProber(ANSWERS, "black_1D_line", 5)
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        result = PropertyReasoner(kb, namers.create("offline"), prober).run(lab)
        assert [label for label, _ in lab.probes].count("black_1D_line") == 3      # the first try and two more
        assert kb.get("black_1D_line") is None                                     # nothing learned
        assert kb.get("white_3D_cuboid") is not None                               # the others were
    cable = {o.name: o for o in result.objects}["black_1D_line"]
    assert cable.source == "unknown" and cable.properties == {Property.PLASTIC}
    assert cable.evidence["attempts"] == 3 and cable.evidence["assumed"] == "is_plastic"
    assert [f["stage"] for f in cable.evidence["failed_attempts"]] == ["lab", "lab", "prober"]
    assert "probe it again" in cable.evidence["failed_attempts"][-1]["error"]
    assert any("black_1D_line" in w and "unknown" in w for w in result.warnings)
    # with no retries allowed, the first failure is the end
    lab = FlakyLab(duplicate_scene, "black_1D_line", [ProbeFailed(UNSTABLE)])
    with KnowledgeBase(tmp_path / "kb2.sqlite") as kb:
        result = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), retries=0).run(lab)
        assert kb.get("black_1D_line") is None
    cable = {o.name: o for o in result.objects}["black_1D_line"]
    assert cable.source == "unknown" and cable.evidence["failed_attempts"] == [
        {"attempt": 1, "stage": "lab", "error": UNSTABLE}]
    assert [label for label, _ in lab.probes].count("black_1D_line") == 1


def test_an_error_another_attempt_cannot_fix_is_not_retried(duplicate_scene, tmp_path):
    lab = FlakyLab(duplicate_scene, "black_1D_line", [ProbeplanError("no object at (0.900, 0.900) on the table to probe")])
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb, pytest.raises(ProbeplanError, match="no object at"):
        PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS)).run(lab)
    assert [label for label, _ in lab.probes].count("black_1D_line") == 1


def test_the_lab_and_the_measured_prober_report_failures_worth_retrying(monkeypatch):
    from probeplan.lab import ranges
    from probeplan.reasoner.probing.measured import check_grasp

    assert issubclass(ProbeFailed, ProbeplanError)       # still one line and exit 2 on the command line
    with pytest.raises(ProbeFailed, match="probe it again"):
        check_grasp({"grippers_closed": 1.0, "grippers_needed": 2.0}, deformed=False)
    with pytest.raises(ProbeFailed, match="no gripper closed"):
        check_grasp({"grippers_closed": 0.0, "grippers_needed": 2.0}, deformed=True)
    check_grasp({"grippers_closed": 1.0, "grippers_needed": 2.0}, deformed=True)   # it gave way: decidable
    spec = {"geometry": {"shape": "cylinder", "radius": 0.03, "height": 0.05}, "appearance": {"rgba": [1, 1, 1, 1]},
            "material": {"young_modulus": 1e12, "mass": 1e-7}}
    from probeplan.lab.simulator import probe_spec
    from probeplan.lab.spec import parse_spec

    # the featherweight is outside the lab's supported range; simulated anyway, its instability is worth retrying
    monkeypatch.setattr(ranges, "check_supported", lambda spec: None)
    with pytest.raises(ProbeFailed, match="became unstable"):
        probe_spec(parse_spec(spec, "featherweight.yaml", "featherweight"), ProbeAction.PUSH)


# ---------------------------------------------------------------------------------------------- namers

class _Det:
    def __init__(self, index, color, dim, shape):
        self.index, self.color, self.dimension, self.shape = index, color, Dimension(dim), shape
        self.name = f"{color}_{dim}_{shape}"


def test_names_are_matched_to_detections_by_what_they_say():
    dets = [_Det(1, "white", "3D", "cuboid"), _Det(2, "black", "1D", "line"), _Det(3, "yellow", "3D", "cuboid"),
            _Det(4, "blue", "2D", "rectangle")]
    names = ["blue_2D_rectangle", "yellow_3D_cuboid", "white_3D_cuboid", "black_1D_line"]
    assert match_names(names, dets) == [3, 2, 0, 1]
    # a wrong colour still matches on dimension and shape; the dimension matters most
    assert match_names(["red_1D_line", "gray_3D_cube", "blue_2D_circle", "green_3D_cuboid"], dets) == [1, 0, 3, 2]
    # when names cannot be told apart, the model's order is kept
    same = [_Det(1, "red", "3D", "cuboid"), _Det(2, "red", "3D", "cuboid")]
    assert match_names(["red_3D_cuboid", "red_3D_cuboid_2"], same) == [0, 1]
    with pytest.raises(ProbeplanError, match="2 name"):
        match_names(["red_3D_cuboid", "red_3D_cuboid_2"], dets)


def test_llm_namer_ties_the_models_names_to_the_right_detections(tmp_path):
    lab = labs.create("mujoco")
    try:
        lab.setup(instance_scene(15), seed=0)
        from probeplan.reasoner.perception import perceive

        perception = perceive(lab.capture(), lab.capture_background())
    finally:
        lab.close()
    model = ReplayChat(CASSETTES / "instance15.json")
    named = LLMNamer(model).name_objects(perception)
    answer = ["white_3D_cuboid", "yellow_3D_cuboid", "white_3D_cylinder", "blue_2D_rectangle", "black_1D_line",
              "brown_3D_cylinder"]
    assert [n.name for n in named] == answer                     # the model's order is the handling order
    for n in named:                                              # each name sits on the detection that looks like it
        assert (n.detection.dimension.value, n.detection.shape) == tuple(n.name.split("_")[1:3])
    assert len({id(n.detection) for n in named}) == 6
    assert model.usage.by_stage["name_objects"].calls == 2
    with pytest.raises(ProbeplanError, match="--naming llm needs a language model"):
        namers.create("llm", model=None)


def test_llm_namer_warns_on_every_disagreement_and_keeps_the_measured_geometry():
    dets = [_Det(6, "white", "3D", "cylinder"), _Det(1, "white", "3D", "cuboid"), _Det(2, "beige", "1D", "line"),
            _Det(3, "white", "3D", "cylinder")]
    names = ["transparent_3D_cuboid", "white_3D_cuboid", "brown_1D_line", "white_2D_circle"]
    used, warnings = LLMNamer(object())._reconcile(names, dets)
    # shape (and colour) wrong: measured name; colour only: the model's word; dimension wrong: measured, renumbered
    assert used == ["white_3D_cylinder", "white_3D_cuboid", "brown_1D_line", "white_3D_cylinder_2"]
    assert len(warnings) == 3
    assert "detection 6 transparent_3D_cuboid" in warnings[0] and "shape cuboid vs cylinder" in warnings[0] \
        and "colour transparent vs white" in warnings[0] and warnings[0].endswith("the run uses white_3D_cylinder")
    assert "colour brown vs beige" in warnings[1] and warnings[1].endswith("the run keeps brown_1D_line")
    assert "dimension 2D vs 3D" in warnings[2]
    kept, kept_warnings = LLMNamer(object(), prefer="model")._reconcile(names, dets)
    assert kept == names and len(kept_warnings) == 3
    with pytest.raises(ProbeplanError, match="unknown naming preference"):
        LLMNamer(object(), prefer="both")


# ---------------------------------------------------------------------------------------------- probers

def _record(action: ProbeAction, dimension: Dimension) -> ProbeRecord:
    img = np.zeros((48, 64, 3), np.uint8)
    n = 5
    sensing = SensingSeries(np.linspace(0, 1, n), np.zeros((n, 3)), np.zeros(n), ["deform"] * n)
    return ProbeRecord(action, ProbeTarget((0.0, 0.0), (0.1, 0.1), 0.05, dimension, "x"),
                       {ph: {"top": img, "side": img} for ph in ("before", "during", "after")},
                       {"top": img, "side": img}, {}, sensing, 1.0, 0.1, 0.75)


def test_language_model_probers_adapt_probe_property(tmp_path):
    cassette = json.loads((CASSETTES / "probe_variants.json").read_text())
    model = ReplayChat(CASSETTES / "probe_variants.json")
    image = probers.create("image", model=model)
    assert image.needs_action is False and probers.create("robot", model=model).needs_action is True
    d = image.decide(_record(ProbeAction.PUSH, Dimension.D3), "white_3D_cuboid")
    assert d.method == "image" and isinstance(d.property, Property)
    assert d.evidence["answers"] == cassette["responses"]["probe"][:1]
    assert d.evidence["reasoning"] and d.evidence["views"] == ["side"]
    assert d.evidence["backend"].startswith("replay:")
    # the decision's evidence is what K stores
    assert Entry("white_3D_cuboid", {d.property}, Provenance.PROBED, d.evidence).evidence == d.evidence


def test_language_model_probers_need_a_model():
    assert {"measured", "image", "image+name", "robot", "robot+tree"} <= set(probers.names())
    for variant in ("image", "image+name", "robot", "robot+tree"):
        with pytest.raises(ProbeplanError, match=re.escape(f"--probing {variant} needs a language model")):
            probers.create(variant)
    with pytest.raises(ProbeplanError, match="unknown prober 'nope'"):
        probers.create("nope")


class RecordingDetector:
    """The classical detector, remembering that it was asked."""

    name = "recording"

    def __init__(self) -> None:
        from probeplan.reasoner.perception.detectors import detectors

        self.inner = detectors.create("classical")
        self.calls = 0

    def detect(self, views, background, params, palette=None):
        self.calls += 1
        return self.inner.detect(views, background, params, palette)


def test_the_reasoner_perceives_with_the_detector_it_is_given(duplicate_scene, tmp_path):
    detector = RecordingDetector()
    with KnowledgeBase(tmp_path / "kb.sqlite") as kb:
        reasoning = PropertyReasoner(kb, namers.create("offline"), ScriptedProber(ANSWERS), tmp_path,
                                     detector=detector).run(duplicate_scene)
    assert detector.calls == 1
    assert sorted(o.name for o in reasoning.objects) == ["black_1D_line", "white_3D_cuboid", "white_3D_cuboid_2"]
