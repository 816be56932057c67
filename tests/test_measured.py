"""The measured prober: its decision tree, threshold fitting, thresholds file, calibrate command and bad records."""

from __future__ import annotations

import copy
import os
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.cli import app
from probeplan.lab.base import ProbeTarget
from probeplan.model import Dimension, ProbeAction, ProbeplanError, Property
from probeplan.reasoner.probing import probers
from probeplan.reasoner.probing import calibration as cal
from probeplan.reasoner.probing.measured import MeasuredProber, Thresholds, classify, decide

T = Thresholds(change=0.1, residual=0.4)


# ------------------------------------------------------------------------------------------- the tree


@pytest.mark.parametrize("dim, elastic", [(Dimension.D1, Property.BENDABLE), (Dimension.D2, Property.FOLDABLE),
                                          (Dimension.D3, Property.COMPRESSIBLE)])
def test_tree_follows_fig_4a(dim, elastic):
    assert classify({"change_during": 0.02, "residual": 0.9}, dim, T)[0] is Property.RIGID
    assert classify({"change_during": 0.30, "residual": 0.05}, dim, T)[0] is elastic
    assert classify({"change_during": 0.30, "residual": 0.80}, dim, T)[0] is Property.PLASTIC


def test_tree_thresholds_are_strict_upper_bounds():
    # at the threshold the answer is "no": equal values belong to the lower class, as in the fit
    assert classify({"change_during": 0.1, "residual": 0.0}, Dimension.D3, T)[0] is Property.RIGID
    assert classify({"change_during": 0.2, "residual": 0.4}, Dimension.D3, T)[0] is Property.COMPRESSIBLE


def test_branch_records_every_node_taken():
    prop, branch = classify({"change_during": 0.3, "residual": 0.7}, Dimension.D2, T)
    assert prop is Property.PLASTIC
    assert [b["measure"] for b in branch] == ["change_during", "residual"]
    assert branch[0]["answer"] == "yes" and branch[1]["answer"] == "yes"
    assert branch[0]["threshold"] == 0.1 and branch[1]["value"] == 0.7
    prop, branch = classify({"change_during": 0.01, "residual": 0.7}, Dimension.D2, T)
    assert prop is Property.RIGID and len(branch) == 1 and branch[0]["answer"] == "no"


def test_unmeasurable_change_is_an_error():
    with pytest.raises(ProbeplanError, match="during the action"):
        classify({"change_during": float("nan"), "residual": 0.0}, Dimension.D1, T)


# ------------------------------------------------------------------------------------------- fitting


def test_best_split_is_the_middle_of_the_widest_gap():
    s = cal.best_split([0.0, 0.01, 0.03], [0.3, 0.5])
    assert s.errors == 0
    assert s.threshold == pytest.approx((0.03 + 0.3) / 2)
    assert s.margin == pytest.approx(0.27)


def test_best_split_with_overlap_minimises_errors():
    s = cal.best_split([0.0, 0.1, 0.2, 0.6], [0.5, 0.7, 0.8, 0.9])
    assert s.errors == 1
    lo_wrong = sum(v > s.threshold for v in [0.0, 0.1, 0.2, 0.6])
    hi_wrong = sum(v <= s.threshold for v in [0.5, 0.7, 0.8, 0.9])
    assert lo_wrong + hi_wrong == 1


def test_best_split_needs_both_classes():
    with pytest.raises(ProbeplanError, match="both classes"):
        cal.best_split([], [0.3])


def _sample(index: str, name: str, truth: Property, change: float, residual: float, seed: int = 1) -> cal.Sample:
    return cal.Sample(index, f"spec_{index}", name, seed, truth,
                      {"change_during": change, "residual": residual, "peak_force_n": 3.0}, 0.1)


SYNTHETIC = [
    _sample("1", "red_3D_cuboid", Property.PLASTIC, 0.30, 0.75),
    _sample("2", "white_3D_cuboid", Property.RIGID, 0.01, 0.0),
    _sample("3", "yellow_3D_cuboid", Property.COMPRESSIBLE, 0.35, 0.01),
    _sample("9", "beige_1D_line", Property.RIGID, 0.04, 0.0),
    _sample("10", "black_1D_line", Property.BENDABLE, 0.30, 0.02),
    _sample("11", "gray_1D_line", Property.PLASTIC, 0.28, 0.60),
    _sample("7", "yellow_2D_rectangle", Property.FOLDABLE, 0.52, 0.00),
]


def test_fit_separates_the_classes_of_each_node():
    thresholds, splits = cal.fit(SYNTHETIC)
    assert thresholds.change == pytest.approx((0.04 + 0.28) / 2)
    assert thresholds.residual == pytest.approx((0.02 + 0.60) / 2)
    assert splits["change_during"].errors == 0 and splits["residual"].errors == 0
    assert splits["change_during"].extra["by_dimension"]["1D"] == {"lower_class_max": 0.04, "upper_class_min": 0.28}
    acc = cal.accuracy(SYNTHETIC, thresholds)
    assert acc["accuracy_pct"] == 100.0 and acc["wrong"] == []


def test_accuracy_names_the_misclassified_probes():
    acc = cal.accuracy(SYNTHETIC, Thresholds(change=0.29, residual=0.5))
    assert acc["accuracy_pct"] < 100
    assert {w["object"] for w in acc["wrong"]} == {"11"}


# ------------------------------------------------------------------------------------------- thresholds file


def test_bundled_thresholds_load_and_come_from_a_calibration():
    t = Thresholds.load()
    assert 0 < t.change < 1 and 0 < t.residual < 1
    from importlib import resources

    text = resources.files("probeplan.reasoner.probing").joinpath("thresholds.yaml").read_text()
    assert "# Written by: probeplan calibrate probing" in text and "# Seeds:" in text and "# Date:" in text


@pytest.mark.parametrize("content, message", [
    ("thresholds: [1, 2]\n", "mapping 'thresholds'"),
    ("thresholds: {change_during: 0.1}\n", "thresholds.residual"),
    ("thresholds: {change_during: -1, residual: 0.3}\n", "thresholds.change_during"),
    ("thresholds: {change_during: 0.1, residual: [\n", "not valid YAML"),
])
def test_bad_thresholds_file_is_one_clear_error(tmp_path, content, message):
    p = tmp_path / "t.yaml"
    p.write_text(content)
    with pytest.raises(ProbeplanError, match=message):
        Thresholds.load(p)
    with pytest.raises(ProbeplanError, match="not found"):
        Thresholds.load(tmp_path / "missing.yaml")


# ------------------------------------------------------------------------------------------- the command


def test_calibrate_command_writes_thresholds_features_and_report(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    seen = {}

    def fake_collect(seeds, workers=1, on_done=None):
        seen["seeds"], seen["workers"] = list(seeds), workers
        for s in SYNTHETIC:
            if on_done:
                on_done(s)
        return list(SYNTHETIC), []

    monkeypatch.setattr(cal, "collect", fake_collect)
    out = tmp_path / "cal"
    r = CliRunner().invoke(app, ["calibrate", "probing", "--seeds", "3-5,9", "--out", str(out), "--json", "-q"])
    assert r.exit_code == 0, r.output
    assert seen == {"seeds": [3, 4, 5, 9], "workers": 1}
    text = (out / "thresholds.yaml").read_text()
    assert "--seeds 3-5,9" in text.splitlines()[1]
    assert "# Seeds: 3, 4, 5, 9" in text
    t = Thresholds.load(out / "thresholds.yaml")
    assert t.change == pytest.approx(0.16) and t.residual == pytest.approx(0.31)
    data = yaml.safe_load(text)
    assert data["fit"]["change_during"]["errors"] == 0
    csv_lines = (out / "features.csv").read_text().splitlines()
    assert len(csv_lines) == 1 + len(SYNTHETIC) and "change_during" in csv_lines[0]
    import json

    report = json.loads((out / "calibration.json").read_text())
    assert report["thresholds"] == {"change_during": 0.16, "residual": 0.31}
    assert report["training_accuracy"]["accuracy_pct"] == 100.0


def test_calibrate_command_bad_seeds_is_one_line_and_exit_2(tmp_path, cli):
    code, _, err = cli("calibrate", "probing", "--seeds", "3-x", "--out", str(tmp_path))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "--seeds" in lines[0] and "Traceback" not in err


# ------------------------------------------------------------------------------------------- real records


@pytest.fixture(scope="module")
def records():
    """One real probe per dimension at the probing station (the object's spec only places it there)."""
    from probeplan.lab.simulator import probe_spec
    from probeplan.lab.spec import resolve_spec

    out = {}
    for spec, name in (("paper_07", "yellow_2D_rectangle"), ("paper_05", "white_3D_cylinder"),
                       ("lookalike_C", "yellow_2D_rectangle_2")):
        s = resolve_spec(spec)
        out[name] = probe_spec(s, ProbeAction.for_dimension(s.dimension), seed=3)
    return out


def test_registered_prober_decides_with_evidence(records):
    prober = probers.create("measured")
    assert isinstance(prober, MeasuredProber)
    d = prober.decide(records["yellow_2D_rectangle"], "yellow_2D_rectangle")
    assert d.property is Property.FOLDABLE and d.method == "measured"
    ev = d.evidence
    assert ev["dimension"] == "2D" and ev["action"] == "fold"
    m = ev["measurements"]
    for key in ("before_area_m2", "during_area_m2", "after_area_m2", "change_during", "change_after", "residual",
                "peak_force_n", "travel_ratio", "stiffness_n_per_m"):
        assert isinstance(m[key], float), key
    # a fold roughly halves the footprint, and the sheet lies flat again; the hands holding its two edges came
    # together, which is the larger change
    assert 0.3 < m["image_change_during"] < 0.7 and abs(m["change_after"]) < 0.1
    assert m["grasp_change"] > 0.8 and m["change_during"] == m["grasp_change"]
    assert 0.02 < m["before_area_m2"] < 0.07
    assert ev["thresholds"]["change_during"] == prober.thresholds.change
    assert [b["measure"] for b in ev["branch"]] == ["change_during", "residual"]
    import json

    json.dumps(d.to_dict())                     # evidence is JSON-able, for the knowledge base and the report


def test_a_sheet_that_keeps_its_crease_stands_up_after_recovery(records):
    # paper_07 (cloth) and lookalike_C (a creasing sheet) look the same; after the fold only C stays raised
    cloth = probers.create("measured").decide(records["yellow_2D_rectangle"], "yellow_2D_rectangle")
    sheet = probers.create("measured").decide(records["yellow_2D_rectangle_2"], "yellow_2D_rectangle_2")
    assert cloth.property is Property.FOLDABLE and sheet.property is Property.PLASTIC
    assert cloth.evidence["measurements"]["lift_after"] < 0.05 < 0.3 < sheet.evidence["measurements"]["lift_after"]


def test_fold_change_after_is_the_larger_of_footprint_loss_and_lift():
    from probeplan.reasoner.probing.features import _changes

    base = {"before_hull_area_m2": 0.045, "during_hull_area_m2": 0.024, "before_length_m": 0.25}
    # a crease that sprang mostly open: little footprint lost, but the raised half stands 8 cm off the table
    sprung = _changes({**base, "after_hull_area_m2": 0.0374, "rise_after_m": 0.084}, Dimension.D2)
    assert sprung["footprint_change_after"] == pytest.approx(0.169, abs=1e-3)
    assert sprung["lift_after"] == pytest.approx(0.672, abs=1e-3)
    assert sprung["change_after"] == sprung["lift_after"] and sprung["residual"] > 1.0
    # flat again (a sheet that sinks a little in the side view lifts nothing): the footprint decides
    flat = _changes({**base, "after_hull_area_m2": 0.0449, "rise_after_m": -0.002}, Dimension.D2)
    assert flat["lift_after"] == 0.0 and flat["change_after"] == pytest.approx(1 - 0.0449 / 0.045)
    assert flat["residual"] < 0.01


def test_push_evidence_has_the_sensed_indentation(records):
    d = decide(records["white_3D_cylinder"], "white_3D_cylinder")
    m = d.evidence["measurements"]
    assert d.property is Property.COMPRESSIBLE
    assert m["indentation_m"] > 0.005 and 0.03 < m["contact_height_m"] < 0.09
    assert m["change_during"] == pytest.approx(m["indentation_m"] / m["contact_height_m"], rel=1e-3)


def test_decision_ignores_the_targets_label_and_size(records):
    rec = copy.copy(records["white_3D_cylinder"])
    rec.target = ProbeTarget((0.3, 0.1), (0.2, 0.2), 0.5, Dimension.D3, label="lookalike_A")
    assert decide(rec, "white_3D_cylinder").property is Property.COMPRESSIBLE


def _with_image(record, phase, view, img):
    rec = copy.copy(record)
    rec.images = {ph: dict(v) for ph, v in record.images.items()}
    rec.images[phase][view] = img
    return rec


def test_blank_capture_is_a_clear_error(records):
    rec = records["yellow_2D_rectangle"]
    blank = np.zeros_like(rec.images["during"]["top"])
    with pytest.raises(ProbeplanError, match="during top image is blank"):
        decide(_with_image(rec, "during", "top", blank), "yellow_2D_rectangle")


def test_wrong_size_or_type_image_is_a_clear_error(records):
    rec = records["yellow_2D_rectangle"]
    small = rec.images["after"]["side"][::2, ::2].copy()
    with pytest.raises(ProbeplanError, match="after side image is"):
        decide(_with_image(rec, "after", "side", small), "yellow_2D_rectangle")
    gray = rec.images["after"]["side"][..., 0].copy()
    with pytest.raises(ProbeplanError, match="H × W × 3 uint8"):
        decide(_with_image(rec, "after", "side", gray), "yellow_2D_rectangle")
    with pytest.raises(ProbeplanError, match="not an image"):
        decide(_with_image(rec, "after", "side", [[0, 0, 0]]), "yellow_2D_rectangle")


def test_capture_without_the_object_is_a_clear_error(records):
    rec = records["yellow_2D_rectangle"]
    empty = rec.background["top"].copy()
    with pytest.raises(ProbeplanError, match="no object visible in the before top image"):
        decide(_with_image(rec, "before", "top", empty), "yellow_2D_rectangle")


def test_missing_capture_and_wrong_action_are_clear_errors(records):
    rec = copy.copy(records["yellow_2D_rectangle"])
    rec.images = {ph: dict(v) for ph, v in rec.images.items()}
    del rec.images["after"]["top"]
    with pytest.raises(ProbeplanError, match="no after image from the top camera"):
        decide(rec, "yellow_2D_rectangle")
    with pytest.raises(ProbeplanError, match="probed by push, but the record shows fold"):
        decide(records["yellow_2D_rectangle"], "yellow_3D_cuboid")
    with pytest.raises(ProbeplanError, match="malformed object name"):
        decide(records["yellow_2D_rectangle"], "yellow rectangle")


def _grippers(record, n: float):
    rec = copy.copy(record)
    sensing = copy.copy(rec.sensing)
    sensing.extra = dict(sensing.extra)
    sensing.extra["grippers_closed"] = np.full(len(sensing.time), n)
    rec.sensing = sensing
    return rec


def test_a_fold_without_a_grasp_is_reported_not_guessed(records):
    rec = records["yellow_2D_rectangle"]
    with pytest.raises(ProbeplanError, match="no gripper closed on the object"):
        decide(_grippers(rec, 0.0), "yellow_2D_rectangle")
    # one gripper of two: the sheet still folded, so the tree may decide, and the evidence says so
    d = decide(_grippers(rec, 1.0), "yellow_2D_rectangle")
    assert d.property is Property.FOLDABLE and d.evidence["measurements"]["grippers_closed"] == 1.0


def test_half_grasp_without_change_is_inconclusive_not_rigid():
    feats = {"change_during": 0.01, "residual": 0.0, "grippers_closed": 1.0, "grippers_needed": 2.0}
    with pytest.raises(ProbeplanError, match="only 1 of the 2 grippers"):
        classify(feats, Dimension.D2, T)
    assert classify({**feats, "grippers_closed": 2.0}, Dimension.D2, T)[0] is Property.RIGID
    # pushing holds nothing
    assert classify({**feats, "grippers_closed": 0.0, "grippers_needed": 0.0}, Dimension.D3, T)[0] is Property.RIGID


def test_install_writes_the_user_file_the_prober_then_reads_and_show_tells_which(tmp_path, monkeypatch, cli):
    import json

    from probeplan.reasoner.probing import measured

    user = tmp_path / "config" / "thresholds.yaml"
    monkeypatch.setenv("PROBEPLAN_THRESHOLDS", str(user))
    bundled = Thresholds.load()
    code, out, _ = cli("calibrate", "probing", "--show", "--json")
    shown = json.loads(out)
    assert code == 0 and shown["file"] == measured.BUNDLED and not shown["user_file_in_use"]
    assert shown["thresholds"] == {"change_during": bundled.change, "residual": bundled.residual}

    monkeypatch.setattr(cal, "collect", lambda seeds, workers=1, on_done=None: (list(SYNTHETIC), []))
    package_file = Path(str(resources.files("probeplan.reasoner.probing").joinpath("thresholds.yaml")))
    before = package_file.read_bytes()
    code, out, _ = cli("calibrate", "probing", "--seeds", "3", "--out", str(tmp_path / "cal"), "--install", "--json", "-q")
    assert code == 0 and json.loads(out)["files"]["installed"] == str(user)
    assert package_file.read_bytes() == before                       # the installed package is never written
    t = Thresholds.load()
    assert t.source == str(user) and (t.change, t.residual) == (pytest.approx(0.16), pytest.approx(0.31))
    code, out, _ = cli("calibrate", "probing", "--show")
    assert code == 0 and "your calibration" in out and str(user) in out and "probeplan calibrate probing" in out
    code, _, err = cli("calibrate", "probing")
    assert code == 2 and "give --out DIR (or --show)" in err


def test_a_bend_felt_by_the_hands_counts_when_the_cameras_see_little_of_it():
    from probeplan.reasoner.probing.features import _changes

    # a short rod bent tight: the grippers hide it, so its centreline spread barely rises (0.0064 → 0.02)
    base = {"before_spread": 0.045, "during_spread": 0.0495, "grasp_change": 0.33}
    bent = _changes({**base, "after_spread": 0.0455}, Dimension.D1)
    assert bent["image_change_during"] < 0.03 and bent["change_during"] == 0.33
    # sprang back: decided bendable; kept its bend (seen whole after release): plastic, because the residual's
    # change during is at least the threshold once the shape changed, whatever the cameras saw of it
    assert classify(bent, Dimension.D1, T)[0] is Property.BENDABLE
    kept = _changes({**base, "after_spread": 0.16}, Dimension.D1)
    prop, branch = classify(kept, Dimension.D1, T)
    assert prop is Property.PLASTIC and branch[1]["value"] == pytest.approx(kept["change_after"] / T.change, rel=1e-3)
    # nothing felt and nothing seen: rigid; a hand that held nothing (NaN) leaves the cameras to decide
    still = _changes({"before_spread": 0.045, "during_spread": 0.046, "after_spread": 0.045, "grasp_change": 0.001},
                     Dimension.D1)
    assert classify(still, Dimension.D1, T)[0] is Property.RIGID
    blind = _changes({**base, "grasp_change": float("nan"), "after_spread": 0.0455}, Dimension.D1)
    assert blind["change_during"] == blind["image_change_during"]
