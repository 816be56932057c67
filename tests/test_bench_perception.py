"""bench detection (Table 1b) and bench naming (Table 1a) on tiny sweeps, offline and through replay cassettes."""

from __future__ import annotations

import json
from pathlib import Path

from probeplan.bench import stages
from probeplan.bench.benchmark import SweepOptions
from probeplan.bench.detection import detection_rates
from probeplan.bench.harness import run_sweep
from probeplan.bench.naming import naming_rates
from probeplan.bench.scoring import name_parts_ok
from probeplan.bench.trial import Trial
from probeplan.dataset import instance_objects
from probeplan.llm.cassette import FORMAT

DESCRIBE = "### Objects in each view\n# top view\n| top index | description |\n| 1 | a block |\n"


def _cassette(directory: Path, trial: Trial, names: list[str]) -> None:
    answer = "Answer\n---\nobject: " + ", ".join(names) + "\n---\n"
    (directory / f"{trial.slug}.json").write_text(json.dumps(
        {"format": FORMAT, "responses": {"name_objects": [DESCRIBE, answer]}, "meta": {"backend": "hand-written"}}))


def test_name_parts_and_rates():
    assert name_parts_ok("white_3D_cylinder", "white_3D_cuboid") == (True, False, True)
    assert name_parts_ok("blue_2D_rectangle", "blue_3D_cuboid") == (False, False, True)
    assert name_parts_ok("beige_1D_line", None) == (False, False, False)
    recs = [{"result": {"objects": [{"object": "5", "dim_ok": True, "shape_ok": False, "color_ok": True,
                                     "predicted": "white_3D_cuboid"},
                                    {"object": "5", "dim_ok": True, "shape_ok": True, "color_ok": False,
                                     "predicted": "grey_3D_cylinder"}]}}]
    r = naming_rates(recs)["5"]
    assert (r["n"], r["dim"], r["shape"], r["total"], r["color"]) == (2, 100.0, 50.0, 50.0, 50.0)
    d = detection_rates([{"result": {"success": False, "missed": 1, "hallucinated": 0, "objects": 3}},
                         {"result": {"success": True, "missed": 0, "hallucinated": 0, "objects": 3}}])
    assert (d["success"], d["missing"], d["hallucinations"], d["missed_objects"]) == (50.0, 50.0, 0.0, 1)


def test_offline_detection_and_naming_share_scenes(tmp_path):
    opts = SweepOptions(trials=2, instances=(1,))
    res = run_sweep(["detection", "naming"], opts, tmp_path, workers=1, progress=False)
    det, nam = res.runs
    assert not det.failed and not nam.failed
    # one cached perception per scene, used by both benchmarks
    assert len(list((tmp_path / "cache" / "scenes").glob("*.json"))) == 2
    truth = sorted(o.name for o in instance_objects(1))
    for r in det.records:
        assert r["result"]["objects"] == 3
        assert r["result"]["success"] == (r["result"]["missed"] == 0 and r["result"]["hallucinated"] == 0)
    for r in nam.records:
        assert sorted(o["truth"] for o in r["result"]["objects"]) == truth
        assert {o["object"] for o in r["result"]["objects"]} == {"1", "2", "14"}
    assert det.records[0]["result"]["scene_seed"] != det.records[1]["result"]["scene_seed"]
    assert {r["result"]["scene_seed"] for r in det.records} == {r["result"]["scene_seed"] for r in nam.records}
    report = (tmp_path / "report.md").read_text()
    assert "Detection per input variant (Table 1b)" in report and "Naming per object (Table 1a)" in report
    assert "| 5 | 0 | – | – | – | – | 100.00 | 71.88 | 71.88 |" in report      # object 5 not in instance 1
    # colour is scored apart from the total, over every name, and checked against its target
    colour_ok = [o["color_ok"] for r in nam.records for o in r["result"]["objects"]]
    assert nam.summary.metrics["offline"]["color"] == round(100.0 * sum(colour_ok) / len(colour_ok), 2)
    assert any(t["target"] == "offline colour ≥ 95 %" for t in nam.summary.targets)
    assert (tmp_path / "detection" / "table1b_detection.png").exists()
    assert (tmp_path / "naming" / "table1a_naming_offline.png").exists()


def test_llm_detection_and_naming_through_replay_cassettes(tmp_path):
    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    # detection, raw views: one trial finds all three, the other misses one and the next invents one
    _cassette(cassettes, Trial("detection", "none", "1", 0, 0, llm=llm),
              ["red_3D_cuboid", "white_3D_cuboid", "green_3D_cylinder"])
    _cassette(cassettes, Trial("detection", "none", "1", 1, 0, llm=llm), ["red_3D_cuboid", "white_3D_cuboid"])
    _cassette(cassettes, Trial("detection", "bb+graph", "1", 0, 0, llm=llm),
              ["red_3D_cuboid", "white_3D_cuboid", "green_3D_cylinder", "gray_1D_line"])
    _cassette(cassettes, Trial("detection", "bb+graph", "1", 1, 0, llm=llm),
              ["red_3D_cuboid", "white_3D_cuboid", "green_3D_cylinder"])
    # naming, in the order of the detections: the green cylinder called a cuboid in trial 0
    for i in range(2):
        t = Trial("naming", "llm", "1", i, 0, llm=llm)
        cap = stages.capture_instance(1, t.scene_seed)
        score = stages.score_found(cap)
        truth_at = {o.predicted: o.truth for o in score.objects}        # detection name → true name
        names = [truth_at[o.name] for o in cap.perception.objects]
        if i == 0:
            names = [n.replace("green_3D_cylinder", "green_3D_cuboid") for n in names]
        _cassette(cassettes, t, names)
    opts = SweepOptions(trials=2, instances=(1,), methods=("none", "bb+graph", "llm"), llm=llm)
    res = run_sweep(["detection", "naming"], opts, tmp_path / "out", workers=2, progress=False)
    det, nam = res.runs
    assert not det.failed and not nam.failed, [r["error"] for r in det.failed + nam.failed]
    none = det.summary.metrics["none"]
    assert (none["success"], none["missing"], none["hallucinations"]) == (50.0, 50.0, 0.0)
    bbg = det.summary.metrics["bb+graph"]
    assert (bbg["success"], bbg["missing"], bbg["hallucinations"]) == (50.0, 0.0, 50.0)
    by_obj = nam.summary.metrics["llm"]["by_object"]
    assert by_obj["14"]["shape"] == 50.0 and by_obj["14"]["dim"] == 100.0
    assert by_obj["1"]["total"] == 100.0 and by_obj["2"]["total"] == 100.0
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| None | 2 | 50.00 | 50.00 | 0.00 | 97.63 | 1.84 | 0.53 |" in report


def test_an_unusable_model_answer_scores_as_a_wrong_one_not_a_failed_trial(tmp_path):
    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    bad = json.dumps({"format": FORMAT, "responses": {"name_objects": [DESCRIBE, "no list", "still none", "nope"]}})
    (cassettes / f"{Trial('naming', 'llm', '1', 0, 0, llm=llm).slug}.json").write_text(bad)
    (cassettes / f"{Trial('detection', 'graph', '1', 0, 0, llm=llm).slug}.json").write_text(bad)
    opts = SweepOptions(trials=1, instances=(1,), methods=("graph", "llm"), llm=llm)
    det, nam = run_sweep(["detection", "naming"], opts, tmp_path / "out", workers=1, progress=False).runs
    assert not det.failed and not nam.failed
    d = det.records[0]["result"]
    assert (d["success"], d["missed"], d["found"]) == (False, 3, 0) and "no usable answer" in d["no_answer"]
    n = nam.records[0]["result"]
    assert not any(o["dim_ok"] or o["shape_ok"] for o in n["objects"]) and "no usable answer" in n["no_answer"]
