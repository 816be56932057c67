"""Look-alikes and the knowledge base, end to end through the CLI: migration, the three policies,
the look-alike sequence, twins in one scene, warnings, ``kb show`` and ``bench kb``."""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.knowledge import Entry, KnowledgeBase, Provenance
from probeplan.knowledge import schema as kb_schema
from probeplan.model import ProbeplanError, Property

FIXTURE_V1 = Path(__file__).parent / "fixtures" / "kb" / "kb_schema1.sqlite"
#: What the look-alike scene's objects really are (ground truth, for checking only).
TRUE = {"lookalike_A": "is_rigid", "lookalike_B": "is_plastic", "lookalike_C": "is_plastic",
        "paper_05": "is_compressible", "paper_07": "is_foldable"}


def copy_kb(src: Path, dst: Path) -> Path:
    shutil.copyfile(src, dst)
    return dst


def run(cli, *args: str) -> dict:
    code, out, err = cli("run", *args, "--json", "--quiet")
    assert code == 0, err
    return json.loads(out)


def truth_by_object(data: dict) -> dict[str, str]:
    """Which spec each named object is, from the lab's layout (positions), for scoring only."""
    from probeplan.lab import labs
    from probeplan.lab.simulator import scene_from_file

    lab = labs.create("mujoco")
    try:
        lab.setup(scene_from_file(data["scene"]["source"]), seed=data["scene"]["seed"])
        return {o["name"]: lab.specs[lab.object_at(tuple(o["detection"]["position"]))].name for o in data["objects"]}
    finally:
        lab.close()


@pytest.fixture(scope="module")
def seq(tmp_path_factory):
    """The look-alike sequence's first step: empty K, then a scene of paper_05 and paper_07 (default policy)."""
    import subprocess
    import sys

    d = tmp_path_factory.mktemp("lookalikes")
    (d / "first.yaml").write_text("name: first\nobjects: [paper_05, paper_07]\n")
    (d / "second.yaml").write_text("name: second\nobjects: [lookalike_A, lookalike_B, lookalike_C, paper_05]\n")
    exe = Path(sys.executable).parent / "probeplan"
    r = subprocess.run([str(exe), "run", "--scene", str(d / "first.yaml"), "--seed", "1", "--kb", str(d / "k1.sqlite"),
                        "--out", str(d / "first"), "--json", "--quiet"], capture_output=True, text=True,
                       env=dict(os.environ, MUJOCO_GL="egl"), timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    first = json.loads(r.stdout)
    return d, first


# ---- migration --------------------------------------------------------------------------------


def test_a_schema_1_file_is_migrated_in_place(tmp_path, cli):
    db = copy_kb(FIXTURE_V1, tmp_path / "old.sqlite")
    raw = sqlite3.connect(db)
    old_rows = raw.execute("SELECT name, properties, provenance, evidence, created_at, updated_at FROM entries "
                           "ORDER BY name").fetchall()
    raw.close()
    assert len(old_rows) == 7

    code, out, err = cli("kb", "list", "--kb", str(db), "--json")
    assert code == 0, err
    entries = json.loads(out)["entries"]
    # every row became variant 1 of its name, with everything it had kept as it was
    assert [(e["name"], e["variant"]) for e in entries] == [(r[0], 1) for r in old_rows]
    for e, r in zip(entries, old_rows):
        assert e["properties"] == json.loads(r[1]) and e["provenance"] == r[2]
        assert e["evidence"] == json.loads(r[3]) and (e["created_at"], e["updated_at"]) == (r[4], r[5])
    # a probed entry's fingerprint was recovered from its probe evidence; the manual one has none
    by_name = {e["name"]: e for e in entries}
    fp = by_name["white_3D_cylinder"]["signature"]["fingerprint"]
    assert fp["property"] == "is_compressible" and fp["action"] == "push" and fp["method"] == "measured"
    assert set(fp["decisive"]) == {"change_during", "residual"} and "stiffness_n_per_m" in fp["measures"]
    assert by_name["red_2D_circle"]["signature"] == {}

    raw = sqlite3.connect(db)
    assert raw.execute("SELECT version FROM schema_version").fetchone()[0] == kb_schema.SCHEMA_VERSION == 2
    assert raw.execute("SELECT name FROM sqlite_master WHERE name = 'entries'").fetchone() is None
    assert raw.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    raw.close()
    code, out, _ = cli("kb", "show", "white_3D_cylinder", "--kb", str(db))
    assert code == 0 and "fingerprint: is_compressible by measured (push)" in out and "1 variant" in out


def test_a_failing_migration_leaves_the_old_file_untouched(tmp_path, monkeypatch):
    db = copy_kb(FIXTURE_V1, tmp_path / "old.sqlite")
    real = kb_schema.MIGRATIONS[1]

    def half_then_fail(conn):
        real(conn)                       # the new table is made and filled, the old one dropped ...
        raise sqlite3.OperationalError("disk I/O error")   # ... and then the disk fails

    monkeypatch.setattr(kb_schema, "MIGRATIONS", (kb_schema.MIGRATIONS[0], half_then_fail))
    with pytest.raises(ProbeplanError, match="disk I/O error"):
        KnowledgeBase(db)
    raw = sqlite3.connect(db)
    assert raw.execute("SELECT version FROM schema_version").fetchone()[0] == 1
    assert raw.execute("SELECT COUNT(*) FROM entries").fetchone()[0] == 7
    assert raw.execute("SELECT name FROM sqlite_master WHERE name = 'variants'").fetchone() is None
    raw.close()
    monkeypatch.undo()
    with KnowledgeBase(db) as kb:                       # the next open migrates it properly
        assert len(kb) == 7 and kb.get("black_1D_line").properties == {Property.BENDABLE}


def test_a_version_1_export_imports_as_variants(tmp_path):
    data = {"format": "probeplan-kb/1", "entries": [{"name": "red_3D_cuboid", "properties": ["is_rigid"]}]}
    with KnowledgeBase(tmp_path / "k.sqlite") as kb:
        assert kb.import_(data)["added"] == 1
        assert kb.get("red_3D_cuboid").variant == 1
        kb.add_variant(Entry("red_3D_cuboid", {Property.PLASTIC}, Provenance.MANUAL))
        exported = kb.export()
    assert exported["format"] == "probeplan-kb/2"
    assert [(e["name"], e["variant"], e["properties"]) for e in exported["entries"]] == [
        ("red_3D_cuboid", 1, ["is_rigid"]), ("red_3D_cuboid", 2, ["is_plastic"])]
    with KnowledgeBase(tmp_path / "other.sqlite") as other:
        assert other.import_(json.loads(json.dumps(exported)))["added"] == 2
        assert [e.to_dict() for e in other.entries()] == exported["entries"]
        with pytest.raises(ProbeplanError, match="has 2 variants"):
            other.put(Entry("red_3D_cuboid", {Property.RIGID}))


# ---- the look-alike sequence under each policy -------------------------------------------------


def test_the_sequence_under_confirm_gets_every_property_right_and_keeps_the_variants(seq, cli):
    d, first = seq
    assert [o["kb_status"] for o in first["objects"]] == ["probed", "probed"]
    kb = copy_kb(d / "k1.sqlite", d / "confirm.sqlite")
    data = run(cli, "--scene", str(d / "second.yaml"), "--seed", "1", "--kb", str(kb), "--out", str(d / "confirm"))
    assert data["kb_policy"] == "confirm"
    specs = truth_by_object(data)
    for o in data["objects"]:
        assert o["properties"] == [TRUE[specs[o["name"]]]], (o["name"], specs[o["name"]])
    statuses = {specs[o["name"]]: o["kb_status"] for o in data["objects"]}
    assert statuses == {"paper_05": "confirmed", "lookalike_A": "contradicted", "lookalike_B": "contradicted",
                        "lookalike_C": "contradicted"}
    assert data["kb_counts"] == {"trusted": 0, "confirmed": 1, "contradicted": 3, "probed": 0}
    assert data["kb_checks"]["checks"] == 4 and data["kb_checks"]["probes"] >= 4 and data["kb_checks"]["seconds"] > 0
    assert data["kb_checks"]["robot_s"] > 4 * 1.0              # each check is seconds of robot motion
    lookalike_warnings = [w for w in data["warnings"] if ": look-alike:" in w]
    assert len(lookalike_warnings) == 3
    # each check is in the report, with its images
    html = (d / "confirm" / "report.html").read_text()
    assert "Checks against the knowledge base" in html and "disagreed: look-alike" in html and "agreed" in html
    assert "3 contradicted" in html
    for o in data["objects"]:
        check = o["kb"]["check"]
        assert Path(check["images"]["during"]["side"]).is_file()

    # K holds the variants afterwards, and kb show lists them with their signatures
    code, out, err = cli("kb", "show", "white_3D_cylinder", "--kb", str(kb), "--json")
    assert code == 0, err
    variants = json.loads(out)["variants"]
    assert variants[0]["properties"] == ["is_compressible"]           # the first variant is the foam, stored first
    assert sorted(v["properties"][0] for v in variants) == ["is_compressible", "is_plastic", "is_rigid"]
    for v in variants:
        sig = v["signature"]
        assert sig["colour"]["name"] == "white" and 0.05 < sig["size"]["height_m"] < 0.09
        assert sig["fingerprint"]["property"] == v["properties"][0]
    assert len(variants[0]["checks"]) == 1 and variants[0]["checks"][0]["measured_property"] == "is_compressible"
    code, out, _ = cli("kb", "show", "yellow_2D_rectangle", "--kb", str(kb))
    assert code == 0 and "2 variants (look-alikes" in out and "is_foldable" in out and "is_plastic" in out
    assert "fingerprint: is_plastic by measured (fold)" in out

    # the same K again under trust: every white cylinder and the sheet is flagged, K holding several variants
    again = run(cli, "--scene", str(d / "second.yaml"), "--seed", "2", "--kb", str(kb), "--kb-policy", "trust",
                "--out", str(d / "trust_after"))
    assert all(o["kb_status"] == "trusted" and o["kb"]["lookalike_warning"] for o in again["objects"])
    assert any("holds 3 variants of white_3D_cylinder" in w for w in again["warnings"])


def test_the_sequence_under_trust_flags_the_wrong_twins(seq, cli, monkeypatch):
    d, _ = seq
    kb = copy_kb(d / "k1.sqlite", d / "trust.sqlite")
    monkeypatch.setenv("PROBEPLAN_KB_POLICY", "trust")          # the environment sets the policy
    data = run(cli, "--scene", str(d / "second.yaml"), "--seed", "1", "--kb", str(kb), "--out", str(d / "trust"))
    assert data["kb_policy"] == "trust" and data["stages"]["kb_policy"] == "trust"
    assert data["kb_counts"] == {"trusted": 4, "confirmed": 0, "contradicted": 0, "probed": 0}
    assert data["kb_checks"] == {"checks": 0, "probes": 0, "seconds": 0.0, "robot_s": 0.0}
    assert data["timings"]["probe"] == 0
    specs = truth_by_object(data)
    by_spec = {specs[o["name"]]: o for o in data["objects"]}
    # the paper's Alg. 1: the name decides, so the look-alikes get the foam's and the cloth's property
    assert by_spec["lookalike_A"]["properties"] == ["is_compressible"]
    assert by_spec["lookalike_C"]["properties"] == ["is_foldable"]
    # the three white cylinders share one unchecked decision: each is flagged, the wrong ones among them
    for spec in ("lookalike_A", "lookalike_B", "paper_05"):
        assert by_spec[spec]["kb"]["lookalike_warning"], spec
        assert any(w.startswith(f"{by_spec[spec]['name']}: possible look-alike") for w in data["warnings"])
    # the warnings reach the report
    html = (d / "trust" / "report.html").read_text()
    assert "possible look-alike" in html and "4 trusted" in html
    # a trusted run adds nothing to K
    with KnowledgeBase(kb) as base:
        assert len(base.variants("white_3D_cylinder")) == 1


def test_the_sequence_under_probe_ignores_k_and_fills_it(seq, cli):
    d, _ = seq
    kb = copy_kb(d / "k1.sqlite", d / "probe.sqlite")
    data = run(cli, "--scene", str(d / "second.yaml"), "--seed", "1", "--kb", str(kb), "--kb-policy", "probe",
               "--out", str(d / "probe"))
    assert data["kb_counts"] == {"trusted": 0, "confirmed": 0, "contradicted": 0, "probed": 4}
    specs = truth_by_object(data)
    assert all(o["properties"] == [TRUE[specs[o["name"]]]] for o in data["objects"])
    with KnowledgeBase(kb) as base:
        assert sorted(next(iter(v.properties)).value for v in base.variants("white_3D_cylinder")) == [
            "is_compressible", "is_plastic", "is_rigid"]
        assert len(base.variants("yellow_2D_rectangle")) == 2


def test_a_signature_that_does_not_fit_is_warned_about_under_trust(tmp_path, cli):
    (tmp_path / "scene.yaml").write_text("objects: [paper_05]\n")
    with KnowledgeBase(tmp_path / "k.sqlite") as kb:
        # K says a white cylinder is 30 cm tall and grey-blue: this one is not that object
        kb.put(Entry("white_3D_cylinder", {Property.RIGID}, Provenance.MANUAL,
                     signature={"size": {"length_m": 0.3, "width_m": 0.3, "height_m": 0.3},
                                "colour": {"name": "white", "rgb": [120, 140, 200]}}))
    data = run(cli, "--scene", str(tmp_path / "scene.yaml"), "--kb", str(tmp_path / "k.sqlite"),
               "--kb-policy", "trust", "--out", str(tmp_path / "out"))
    o = data["objects"][0]
    assert o["kb_status"] == "trusted" and o["kb"]["similarity"] < 0.5 and o["kb"]["lookalike_warning"]
    assert any("do not match white_3D_cylinder#1" in w for w in data["warnings"])


# ---- twins in one scene -----------------------------------------------------------------------


def test_twins_in_one_scene_are_checked_under_confirm_and_share_under_trust(tmp_path, cli):
    (tmp_path / "twins.yaml").write_text("name: twins\nobjects: [paper_05, lookalike_A]\n")
    data = run(cli, "--scene", str(tmp_path / "twins.yaml"), "--seed", "1", "--kb", str(tmp_path / "c.sqlite"),
               "--out", str(tmp_path / "c"))
    assert [o["name"] for o in data["objects"]] == ["white_3D_cylinder", "white_3D_cylinder_2"]
    specs = truth_by_object(data)
    assert all(o["properties"] == [TRUE[specs[o["name"]]]] for o in data["objects"])
    assert [o["kb_status"] for o in data["objects"]] == ["probed", "contradicted"]
    assert data["objects"][1]["kb"]["new_variant"] and any(": look-alike:" in w for w in data["warnings"])

    data = run(cli, "--scene", str(tmp_path / "twins.yaml"), "--seed", "1", "--kb", str(tmp_path / "t.sqlite"),
               "--kb-policy", "trust", "--out", str(tmp_path / "t"))
    assert [o["kb_status"] for o in data["objects"]] == ["probed", "trusted"]
    assert data["objects"][0]["properties"] == data["objects"][1]["properties"]       # one decision, shared
    assert data["objects"][1]["kb"]["lookalike_warning"]
    assert any("share one decision" in w for w in data["warnings"])


# ---- options, bad input, bench kb -------------------------------------------------------------


@pytest.mark.parametrize("args, env, message", [
    (["--kb-policy", "maybe"], None, "--kb-policy 'maybe': expected one of trust, confirm, probe"),
    ([], "sometimes", "$PROBEPLAN_KB_POLICY 'sometimes': expected one of"),
])
def test_a_bad_policy_is_one_line_and_exit_2(tmp_path, cli, monkeypatch, args, env, message):
    if env:
        monkeypatch.setenv("PROBEPLAN_KB_POLICY", env)
    code, out, err = cli("run", "--instance", "15", *args, "--out", str(tmp_path / "o"), "--kb", str(tmp_path / "k"))
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("probeplan: error: ") and message in lines[0], err
    code, out, err = cli("bench", "kb", "--policies", "confirm,maybe", "--out", str(tmp_path / "b"))
    assert code == 2 and "--policies 'maybe'" in err


def test_bench_kb_scores_a_sequence_file_per_policy(tmp_path, cli):
    (tmp_path / "seq.yaml").write_text("name: tiny\nscenes:\n  - [paper_05]\n  - [lookalike_B]\n")
    code, out, err = cli("bench", "kb", "--sequence", str(tmp_path / "seq.yaml"), "--seeds", "1",
                         "--policies", "trust,confirm", "--out", str(tmp_path / "b"), "--json", "--quiet")
    assert code == 0, err
    d = json.loads(out)
    s = d["summary"]
    assert s["confirm"]["accuracy_pct"] == 100.0 and s["confirm"]["variants_right"] == 1
    assert s["confirm"]["probes_per_sequence"] == 2 and s["confirm"]["statuses"]["contradicted"] == 1
    assert s["trust"]["accuracy_pct"] == 50.0 and s["trust"]["wrong"] == 1 and s["trust"]["probes_per_sequence"] == 1
    assert s["trust"]["wrong_silent"] == 1           # alone under its name, nothing can flag it by sight
    assert s["trust, K of confirm"]["wrong_silent"] == 0      # once K knows the variants, trust warns
    assert d["targets_met"] and (tmp_path / "b" / "report.md").read_text().startswith("# bench kb: sequence `tiny`")


def test_bench_run_times_the_known_k_run_under_each_policy(tmp_path, cli):
    code, out, err = cli("bench", "run", "--instance", "15", "--repeats", "1", "--kb-policy", "confirm,trust",
                         "--out", str(tmp_path / "b"), "--json")
    assert code in (0, 1), err                       # 1: a target missed on a loaded machine; the figures are there
    d = json.loads(out)
    assert list(d["runs"]) == ["empty", "known", "known (trust)"] and d["kb_policies"] == ["confirm", "trust"]
    assert d["runs"]["empty"]["sources"] == ["probed"]
    assert d["runs"]["known"]["sources"] == ["confirmed"] and d["runs"]["known"]["kb_policy"] == "confirm"
    assert d["runs"]["known (trust)"]["sources"] == ["trusted"]
    assert d["runs"]["known"]["stages_median_s"]["probe"] > 0 == d["runs"]["known (trust)"]["stages_median_s"]["probe"]
    assert "--kb-policy confirm,trust" in d["command"]
