"""The plan / validate / export-pddl / bench planner commands and their JSON contract."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest


SCRIPTS = Path(__file__).parent / "fixtures" / "scripts"




def test_plan_instance_json_contract(cli):
    code, out, _ = cli("plan", "--instance", "15", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["objects"][4] == {"name": "black_1D_line", "properties": ["is_bendable"]}
    assert len(d["plan"]) == 16 and "bend black_1D_line" in d["plan"]
    assert d["valid"] is True and d["optimal"] is True and d["planner"] == "fast-downward-opt"
    assert d["warnings"] == ["constraint 4 dropped: no foldable object in the instance"]
    assert isinstance(d["time_s"], float) and "class Action:" in d["python_script"]


def test_plan_scene_writes_script_and_pddl(cli, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text("instruction: Pack all the objects.\nobjects:\n"
                     "  - {name: black_1D_line, properties: [is_bendable]}\n"
                     "  - {name: red_3D_cuboid, properties: [is_plastic]}\n"
                     "  - {name: yellow_2D_rectangle, properties: [is_foldable]}\n")
    out_dir = tmp_path / "out"
    code, out, _ = cli("plan", "--task", str(scene), "--json", "--out", str(out_dir),
                       "--planner", "fast-downward")
    d = json.loads(out)
    assert code == 0 and d["valid"] and d["planner"] == "fast-downward"
    assert d["python_script"] == str(out_dir / "plan.py")
    assert any(w.startswith("constraint 1 dropped") for w in d["warnings"])
    for name in ("plan.py", "goal.md", "plan.txt", "domain.pddl", "problem.pddl"):
        assert (out_dir / name).is_file()
    assert (out_dir / "plan.txt").read_text().splitlines() == d["plan"]
    code, out, _ = cli("validate", str(out_dir / "plan.py"), "--goal", str(out_dir / "goal.md"),
                       "--json")
    assert code == 0 and json.loads(out)["success"] is True


def test_validate_the_papers_scripts(cli):
    code, out, _ = cli("validate", str(SCRIPTS / "paper_c1_instance15.py"), "--json")
    d = json.loads(out)
    assert code == 0 and d["success"] and d["goal_reached"] and d["semantic_errors"] == []
    assert d["syntax_error"] is None and d["blocked"] is None and d["timed_out"] is False
    code, out, _ = cli("validate", str(SCRIPTS / "paper_a8_replanning.py"), "--json")
    d = json.loads(out)
    assert code == 1 and not d["success"] and not d["goal_reached"]
    assert d["semantic_errors"] == ["Cannot push yellow_3D_cuboid", "Cannot push white_3D_cylinder",
                                    "Cannot push brown_3D_cylinder"]
    assert len(d["unreached"]) == 3 and d["output"][-1] == "All task planning is done"


def test_validate_reports_a_stopped_script(cli, tmp_path):
    loop = tmp_path / "loop.py"
    loop.write_text("while True:\n    pass\n")
    code, out, _ = cli("validate", str(loop), "--timeout", "1", "--json")
    d = json.loads(out)
    assert code == 1 and d["timed_out"] and d["blocked"].startswith("stopped")


def test_export_pddl(cli, tmp_path):
    code, out, _ = cli("export-pddl", "--instance", "9", "--out", str(tmp_path), "--json")
    d = json.loads(out)
    assert code == 0 and Path(d["domain"]).read_text().startswith("(define (domain bin_packing-domain)")
    assert "(is_foldable transparent_2d_circle)" in Path(d["problem"]).read_text()


def test_bench_planner(cli):
    code, out, _ = cli("bench", "planner", "--sizes", "5,28", "--repeat", "1", "--json")
    d = json.loads(out)
    assert code == 0 and [r["size"] for r in d["sizes"]] == [5, 28]
    assert all(r["optimal_length_reached"] for r in d["sizes"]) and d["target_met"] is None


@pytest.mark.parametrize("args, message", [
    (["plan", "--instance", "39"], "unknown instance 39"),
    (["plan"], "exactly one of --instance N or --task FILE"),
    (["plan", "--instance", "1", "--task", "x.yaml"], "exactly one of"),
    (["plan", "--task", "/nonexistent/task.yaml"], "cannot read task file"),
    (["plan", "--task", "a.yaml", "--scene", "b.yaml"], "not both"),
    (["plan", "--instance", "1", "--planner", "nope"], "unknown planner 'nope'"),
    (["validate", "/nonexistent/plan.py"], "cannot read script /nonexistent/plan.py: no such file"),
    (["validate", str(SCRIPTS / "paper_c1_instance15.py"), "--goal", "/nonexistent/goal.md"], "cannot read goal"),
    (["export-pddl", "--out", "/tmp/x"], "exactly one of"),
    (["export-pddl", "--instance", "1", "--out", str(SCRIPTS / "paper_c1_instance15.py")], "exists and is not a directory"),
    (["plan", "--instance", "1", "--out", str(SCRIPTS / "paper_c1_instance15.py")], "exists and is not a directory"),
    (["bench", "planner", "--sizes", "ten"], "--sizes must be comma-separated"),
])
def test_bad_input_is_one_line_and_exit_2(cli, args, message):
    code, out, err = cli(*args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("probeplan: error: ") and message in err


@pytest.mark.parametrize("scene, message", [
    ({"objects": [{"name": "black_1D_line", "properties": ["is_squishy"]}]}, "unknown property 'is_squishy'"),
    ({"objects": [{"name": "black_1D_line", "properties": []}, {"name": "black_1D_line", "properties": []}]},
     "duplicate object name(s) in the task: black_1D_line"),
    ({"objects": [{"name": "black_line"}]}, "malformed object name"),
    ({"objects": [{"name": "black_1D_line", "properties": ["is_plastic", "is_bendable"]}]}, "contradict"),
])
def test_bad_scene_files_are_one_line_and_exit_2(cli, tmp_path, scene, message):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    code, _, err = cli("plan", "--task", str(path))
    assert code == 2 and err.count("\n") == 1 and message in err


def test_the_installed_command_prints_no_traceback(tmp_path):
    exe = Path(sys.executable).with_name("probeplan")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [ {name: x\n")
    proc = subprocess.run([str(exe), "plan", "--task", str(bad)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("probeplan: error: task file") and proc.stderr.count("\n") == 1


def test_the_old_scene_option_of_plan_still_reads_a_task_file(cli, tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("objects: [{name: black_1D_line, properties: [is_bendable]}]\n")
    code, out, err = cli("plan", "--scene", str(path), "--json")
    assert code == 0 and json.loads(out)["plan"] == ["bend black_1D_line", "pick black_1D_line", "place black_1D_line"]
    assert err.count("\n") == 1 and "--scene is deprecated" in err and "--task FILE" in err
    code, out, _ = cli("plan", "--help")
    assert code == 0 and "--task" in out and "--scene" not in out
