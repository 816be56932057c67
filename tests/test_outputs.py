"""Output folders: a rerun replaces the earlier run's files, a folder of foreign files is refused unless forced."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from probeplan.model import ProbeplanError
from probeplan.outputs import MANIFEST, OutputFolder, read_manifest


def _write(root: Path, *names: str) -> None:
    for n in names:
        (root / n).parent.mkdir(parents=True, exist_ok=True)
        (root / n).write_text(n)


def _tree(root: Path) -> set[str]:
    return {p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file()}


def test_a_rerun_replaces_the_earlier_files_and_prunes_their_folders(tmp_path):
    out = tmp_path / "out"
    with OutputFolder(out, "run"):
        _write(out, "run.json", "probes/red_3D_cube/before_side.png", "plan/round_0.py", "plan/round_7.py")
    assert set(read_manifest(out)) == {"run.json", "probes/red_3D_cube/before_side.png", "plan/round_0.py",
                                       "plan/round_7.py"}
    with OutputFolder(out, "run") as folder:
        assert not (out / "probes").exists() and not (out / "plan" / "round_7.py").exists()
        assert "plan/round_7.py" in folder.removed
        _write(out, "run.json", "probes/blue_2D_circle/before_side.png", "plan/round_0.py")
    assert _tree(out) == {MANIFEST, "run.json", "probes/blue_2D_circle/before_side.png", "plan/round_0.py"}
    assert json.loads((out / MANIFEST).read_text())["command"] == "run"


def test_a_folder_with_foreign_files_is_refused_in_one_line_and_left_alone(tmp_path):
    out = tmp_path / "mine"
    _write(out, "thesis.tex", "figures/a.png")
    with pytest.raises(ProbeplanError) as e:
        OutputFolder(out, "run").prepare()
    message = str(e.value)
    assert "\n" not in message and "did not write" in message and "--force" in message and "thesis.tex" in message
    assert _tree(out) == {"thesis.tex", "figures/a.png"}


def test_force_writes_beside_foreign_files_and_never_removes_them(tmp_path):
    out = tmp_path / "mine"
    _write(out, "notes.txt")
    with OutputFolder(out, "run", force=True):
        _write(out, "run.json", "plan/round_3.py")
    assert set(read_manifest(out)) == {"run.json", "plan/round_3.py"}      # the notes are not ours
    with OutputFolder(out, "run", force=True):
        _write(out, "run.json")
    assert _tree(out) == {MANIFEST, "notes.txt", "run.json"}
    # still foreign without --force
    with pytest.raises(ProbeplanError, match="notes.txt"):
        OutputFolder(out, "run").prepare()


def test_kept_files_inside_the_folder_survive_and_are_not_foreign(tmp_path):
    out = tmp_path / "demo"
    kb = out / "kb.sqlite"
    with OutputFolder(out, "run", keep=[kb]):
        _write(out, "kb.sqlite", "kb.sqlite-wal", "run.json")
    assert read_manifest(out) == ["run.json"]
    with OutputFolder(out, "run", keep=[kb]):
        pass
    assert _tree(out) == {MANIFEST, "kb.sqlite", "kb.sqlite-wal"}


def test_a_failed_command_still_records_what_it_wrote(tmp_path):
    out = tmp_path / "out"
    with pytest.raises(RuntimeError):
        with OutputFolder(out, "run"):
            _write(out, "views/top.png")
            raise RuntimeError("a stage failed")
    assert read_manifest(out) == ["views/top.png"]
    with OutputFolder(out, "run"):                   # so the next run is not refused, and cleans it up
        pass
    assert _tree(out) == {MANIFEST}


def test_a_manifest_cannot_remove_files_outside_its_folder(tmp_path):
    out, victim = tmp_path / "out", tmp_path / "precious.txt"
    victim.write_text("keep me")
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"format": "probeplan-outputs/1", "files": ["../precious.txt"]}))
    OutputFolder(out, "run").prepare()
    assert victim.read_text() == "keep me"


def test_an_out_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ProbeplanError, match="not a directory"):
        OutputFolder(f, "run").prepare()


def test_probe_reruns_replace_and_refuse_through_the_cli(cli, tmp_path):
    out = tmp_path / "probe"
    assert cli("probe", "--object", "paper_11", "--frames", "4", "-o", str(out))[0] == 0
    first = _tree(out)
    assert "animation_top.webp" in first and "probe.json" in first
    # a push writes no top animation: after the rerun none is left from the bend
    assert cli("probe", "--object", "paper_12", "--frames", "4", "-o", str(out))[0] == 0
    second = _tree(out)
    assert "animation_top.webp" not in second and "difference.png" in second
    assert json.loads((out / "probe.json").read_text())["spec"] == "paper_12"
    (out / "mine.txt").write_text("x")
    (out / MANIFEST).unlink()                        # now nothing accounts for any file in it
    code, stdout, err = cli("probe", "--object", "paper_12", "--frames", "0", "-o", str(out))
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--force" in err
    code, stdout, err = cli("probe", "--object", "paper_12", "--frames", "0", "-o", str(out), "--force")
    assert code == 0 and (out / "mine.txt").is_file()


def test_a_run_into_the_folder_of_an_earlier_run_leaves_nothing_stale(cli, tmp_path):
    import yaml

    out = tmp_path / "run"
    kb = out / "kb.sqlite"                               # the knowledge base inside the folder, as `make demo` does
    first, second = tmp_path / "first.yaml", tmp_path / "second.yaml"
    first.write_text(yaml.safe_dump({"objects": ["paper_11", "paper_05"]}))
    second.write_text(yaml.safe_dump({"objects": ["paper_12"]}))
    code, _, err = cli("run", "--scene", str(first), "--kb", str(kb), "-o", str(out), "--quiet")
    assert code == 0, err
    before = _tree(out)
    old_probes = {p.split("/")[1] for p in before if p.startswith("probes/")}
    assert len(old_probes) == 2
    # a warning MuJoCo gives while the run works goes into the run's warnings and report, not MUJOCO_LOG.TXT
    from probeplan.lab import physics_log

    physics_log._collect("Flex stiffness ill-conditioned in flex 0. Time = 0.0140.")
    code, _, err = cli("run", "--scene", str(second), "--kb", str(kb), "-o", str(out), "--quiet", "--frames", "0")
    assert code == 0, err
    after = _tree(out)
    assert any(p.endswith("animation_side.webp") for p in before)
    assert not any(p.endswith(".webp") for p in after)          # no recording asked for, none left over
    new_probes = {p.split("/")[1] for p in after if p.startswith("probes/")}
    assert len(new_probes) == 1 and not new_probes & old_probes
    run = json.loads((out / "run.json").read_text())
    # every file there is this run's (or the knowledge base's): what the manifest lists is exactly what is there
    assert set(read_manifest(out)) == after - {MANIFEST} - {p for p in after if p.startswith("kb.sqlite")}
    assert kb.is_file() and run["kb"] == str(kb.resolve())
    assert "physics: Flex stiffness ill-conditioned in flex 0." in run["warnings"]
    assert "Flex stiffness ill-conditioned in flex 0." in (out / "report.html").read_text()
    for path in run["files"].values():
        assert Path(path).is_file()
    # a folder of someone else's files is refused before anything runs
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    (theirs / "draft.md").write_text("x")
    code, stdout, err = cli("run", "--scene", str(second), "--kb", str(kb), "-o", str(theirs), "--quiet")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "did not write (draft.md)" in err
    assert _tree(theirs) == {"draft.md"}
