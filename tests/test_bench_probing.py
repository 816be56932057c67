"""bench probing (Table 1c, Fig. 8) on tiny sweeps: trial selection, a user's spec directory, and the
language-model variants through replay cassettes on real probes."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from probeplan.bench.benchmark import SweepOptions, get_benchmark
from probeplan.bench.harness import run_sweep
from probeplan.bench.probing import user_truth
from probeplan.bench.trial import Trial
from probeplan.lab.spec import library_dir
from probeplan.llm.cassette import FORMAT
from probeplan.model import ProbeplanError, Property


def _answer(prop: str) -> str:
    return f"1. Reasoning\n    - What the three images show.\n\n2. Result\n    - Property: '{prop}'\n"


def _cassette(directory: Path, trial: Trial, prop: str) -> None:
    (directory / f"{trial.slug}.json").write_text(json.dumps(
        {"format": FORMAT, "responses": {"probe": [_answer(prop)]}, "meta": {"backend": "hand-written"}}))


def test_default_trials_cover_the_14_objects_and_the_lookalikes_for_the_papers_methods():
    b = get_benchmark("probing")
    trials = b.trials(SweepOptions(trials=2, methods=("image", "robot"), llm="replay:x"))
    cases = {(t.method, t.case) for t in trials}
    assert {c for m, c in cases if m == "image"} == {str(i) for i in range(1, 15)}
    assert {c for m, c in cases if m == "robot"} == {str(i) for i in range(1, 15)} | {"A", "B", "C"}
    assert len(trials) == 2 * (14 + 17)
    # every method sees the same scene for a given object and trial index
    seeds = {(t.case, t.index): set() for t in trials}
    for t in trials:
        seeds[(t.case, t.index)].add(t.scene_seed)
    assert all(len(s) == 1 for s in seeds.values())
    with pytest.raises(ProbeplanError, match="unknown paper object 'Z'"):
        b.trials(SweepOptions(objects=("Z",)))


def test_user_truth_file_formats(tmp_path):
    assert user_truth(tmp_path) == {}
    (tmp_path / "truth.yaml").write_text("cable: is_bendable\nsheet: {property: plastic}\n")
    assert user_truth(tmp_path) == {"cable": Property.BENDABLE, "sheet": Property.PLASTIC}
    (tmp_path / "truth.yaml").write_text("cable: [1, 2]\n")
    with pytest.raises(ProbeplanError, match="cable: expected a property"):
        user_truth(tmp_path)


def test_llm_robot_variant_on_paper_and_user_objects(tmp_path):
    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    # paper object 10 (black cable, bendable): right once, wrong once
    _cassette(cassettes, Trial("probing", "robot", "10", 0, 0, llm=llm), "is_bendable")
    _cassette(cassettes, Trial("probing", "robot", "10", 1, 0, llm=llm), "is_rigid")
    res = run_sweep(["probing"], SweepOptions(trials=2, objects=("10",), methods=("robot",), llm=llm),
                    tmp_path / "paper", workers=2, progress=False)
    run = res.runs[0]
    assert not run.failed, [r["error"] for r in run.failed]
    assert {r["result"]["action"] for r in run.records} == {"bend"}
    assert run.summary.metrics["by_object"]["10"]["robot"] == 50.0
    report = (tmp_path / "paper" / "report.md").read_text()
    assert "| 10 | 1 | B | 50.00 | 0 | 0.00 | 0.00 | 100.00 | 100.00 |" in report

    # a user's directory: two spec files, the truth known for one of them
    objects = tmp_path / "objects"
    objects.mkdir()
    shutil.copy(library_dir() / "paper_10.yaml", objects / "cable.yaml")
    shutil.copy(library_dir() / "lookalike_C.yaml", objects / "sheet.yaml")
    (objects / "truth.yaml").write_text("cable: is_bendable\n")
    variant = f"objects={objects.resolve()}"
    _cassette(cassettes, Trial("probing", "robot", "cable", 0, 0, llm=llm, variant=variant), "is_bendable")
    _cassette(cassettes, Trial("probing", "robot", "sheet", 0, 0, llm=llm, variant=variant), "is_plastic")
    res = run_sweep(["probing"], SweepOptions(trials=1, objects_dir=str(objects.resolve()), methods=("robot",),
                                              llm=llm), tmp_path / "user", workers=2, progress=False)
    run = res.runs[0]
    assert not run.failed, [r["error"] for r in run.failed]
    by = {r["case"]: r["result"] for r in run.records}
    assert by["cable"]["correct"] is True and by["sheet"]["correct"] is None
    assert by["sheet"]["action"] == "fold" and by["sheet"]["decided"] == "is_plastic"
    report = (tmp_path / "user" / "report.md").read_text()
    assert "| cable | is_bendable | 1 | 0 | 100.00 |" in report and "| sheet | (unknown) | 1 | 0 | is_plastic ×1 |" in report


def test_measured_prober_on_a_lookalike_pair(tmp_path):
    res = run_sweep(["probing"], SweepOptions(trials=1, objects=("5", "A")), tmp_path, workers=2, progress=False)
    run = res.runs[0]
    assert not run.failed, [r["error"] for r in run.failed]
    by = {r["case"]: r["result"] for r in run.records}
    assert by["5"]["truth"] == "is_compressible" and by["A"]["truth"] == "is_rigid"
    for r in by.values():
        assert r["action"] == "push" and r["name"] == "white_3D_cylinder"
        assert r["correct"] == (r["decided"] == r["truth"]) and Property(r["decided"])
        assert r["evidence"]                                 # the prober says why
    assert {t["target"] for t in run.summary.targets} == {
        "measured ≥ 98 % overall (objects 1–14)", "measured ≥ 98 % on the look-alike experiment (5, A, B, 7, C)",
        "measured ≥ 98 % on the look-alikes A, B, C", "measured: no failed trial",
        "every object probes in ≤ 5 s wall", "median probe ≤ 1 s wall"}
    assert run.summary.metrics["probe_wall_s"]["trials"] == 2
    assert run.summary.metrics["probe_wall_s"]["max"] == max(r["probe_wall_s"] for r in by.values())
    # A alone is scored apart from its twin 5
    assert run.summary.metrics["lookalikes_only"]["measured"] == (100.0 if by["A"]["correct"] else 0.0)
    report = (tmp_path / "report.md").read_text()
    assert "### Look-alike objects (Fig. 8)" in report and "| 3D (5, A, B) |" in report
    assert "| look-alikes alone (A, B, C) |" in report
    assert (tmp_path / "probing" / "fig8b_lookalikes.png").exists()


FEATHERWEIGHT = """\
geometry: {shape: cylinder, radius: 0.03, height: 0.05}
appearance: {rgba: [1, 1, 1, 1]}
material: {young_modulus: 1.0e+12, mass: 1.0e-7}
"""


def test_a_failed_trial_is_a_miss_that_stays_in_the_tables_with_its_spec_file_and_error(tmp_path):
    objects = tmp_path / "objects"
    objects.mkdir()
    shutil.copy(library_dir() / "paper_02.yaml", objects / "block.yaml")
    (objects / "featherweight.yaml").write_text(FEATHERWEIGHT)        # a spec this lab cannot probe
    (objects / "broken.yaml").write_text("geometry: {shape: cylinder}\n")  # not even a valid spec
    (objects / "truth.yaml").write_text("block: is_rigid\nfeatherweight: is_compressible\nbroken: is_rigid\n")
    opts = SweepOptions(trials=2, objects_dir=str(objects.resolve()), methods=("measured",))
    res = run_sweep(["probing"], opts, tmp_path / "out", workers=2, progress=False)
    run = res.runs[0]
    assert not run.failed                                    # every trial ran; the failed probes are results
    by = {(r["case"], r["index"]): r["result"] for r in run.records}
    for case in ("featherweight", "broken"):
        for i in (0, 1):
            r = by[(case, i)]
            assert r["failed"] is True and r["correct"] is False and r["decided"] is None and r["error"]
            assert r["spec_file"] == str((objects / f"{case}.yaml").resolve())
    assert by[("block", 0)]["failed"] is False and by[("block", 0)]["correct"] is True
    m = run.summary.metrics
    assert m["failed_trials"] == {"measured": 4}
    assert m["overall"]["measured"]["accuracy"] == round(100 * 2 / 6, 2)        # the misses count
    assert m["by_class"]["is_compressible"]["measured"] == {"accuracy": 0.0, "trials": 2, "failed": 2}
    assert m["by_class"]["is_rigid"]["measured"] == {"accuracy": 50.0, "trials": 4, "failed": 2}
    targets = {t["target"]: t for t in run.summary.targets}
    assert targets["measured: no failed trial"] == {"target": "measured: no failed trial",
                                                    "measured": "4 of 6 failed", "met": False}
    assert targets["measured ≥ 98 % in every property class"]["met"] is False
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| featherweight | is_compressible | 2 | 2 | 0.00 |" in report      # still in the table
    assert "### Failed trials (4)" in report
    failed_rows = [line for line in report.splitlines() if str(objects / "featherweight.yaml") in line]
    assert len(failed_rows) == 2                                            # one per trial, not deduplicated
    assert "Run the same command again" not in report
    # the failures are deterministic results: running the command again reruns nothing
    again = run_sweep(["probing"], opts, tmp_path / "out", workers=2, progress=False)
    assert (again.runs[0].ran, again.runs[0].reused) == (0, 6)
