"""`probeplan run` end to end: offline, through replay cassettes, hybrids, a second run on K, bad input."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from probeplan.model import ELASTIC_PROPERTY, ObjectName, Property

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
EXE = Path(sys.executable).parent / "probeplan"
#: The names the instance-15 cassettes give, in their order.
CASSETTE_NAMES = ["white_3D_cuboid", "yellow_3D_cuboid", "white_3D_cylinder", "blue_2D_rectangle", "black_1D_line",
                  "brown_3D_cylinder"]
LLM_STAGES = ["--naming", "llm", "--probing", "robot", "--domain", "llm", "--planner", "llm"]


def probeplan(*args: str, quiet: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run([str(EXE), *args, *(["--quiet"] if quiet and args[:1] == ("run",) else [])],
                          capture_output=True, text=True, env=dict(os.environ, MUJOCO_GL="egl"), timeout=300)


def run_json(*args: str, quiet: bool = True) -> dict:
    r = probeplan("run", "--instance", "15", *args, "--json", quiet=quiet)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("runs")


@pytest.fixture(scope="module")
def offline(work) -> dict:
    """Every stage offline, on an empty K."""
    return run_json("--kb", str(work / "offline.sqlite"), "--out", str(work / "offline"))


@pytest.fixture(scope="module")
def replayed(work) -> tuple[dict, subprocess.CompletedProcess]:
    """Every stage a language model's, answered by the instance-15 cassette, on an empty K, with progress shown."""
    r = probeplan("run", "--instance", "15", *LLM_STAGES, "--llm", f"replay:{CASSETTES / 'instance15.json'}",
                  "--kb", str(work / "llm.sqlite"), "--out", str(work / "llm"), "--json", quiet=False)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout), r


def _allowed(name: str) -> set[Property]:
    dim = ObjectName.parse(name).dimension
    return {Property.RIGID, ELASTIC_PROPERTY[dim], Property.PLASTIC}


def test_offline_run_probes_every_unseen_object_and_validates(offline, work):
    assert offline["success"] and offline["validation"]["success"] and offline["replans"] == 0
    assert len(offline["objects"]) == 6 and offline["probed"] == 6 and offline["known"] == 0
    for o in offline["objects"]:
        assert set(o) >= {"name", "properties", "source", "evidence"}
        assert o["source"] == "probed" and len(o["properties"]) == 1
        assert Property(o["properties"][0]) in _allowed(o["name"])
        assert o["evidence"]["method"] == "measured"
        assert Path(o["evidence"]["images"]["during"]["side"]).is_file()
        media = o["evidence"]["media"]
        assert Path(media["animation_side"]).is_file() and Path(media["sensing_plot"]).is_file()
        assert ("difference" in media) == (o["evidence"]["action"] == "push")
    assert offline["plan"] and offline["plan_length"] == len(offline["plan"])
    assert offline["llm_calls"] == 0 and offline["llm"]["calls"] == 0
    for stage in ("setup", "capture", "detect", "name", "probe", "decide", "domain", "instance", "plan", "validate",
                  "report", "total"):
        assert offline["timings"][stage] >= 0
    assert offline["timings"]["probe"] > 0
    written = json.loads((work / "offline" / "run.json").read_text())
    assert written["objects"] == offline["objects"] and written["plan"] == offline["plan"]


def test_a_second_run_on_the_same_kb_finds_every_object_and_probes_nothing(offline, work):
    # the paper's Alg. 1: a name found in K is used as stored (the default policy would check it first)
    again = run_json("--kb", str(work / "offline.sqlite"), "--kb-policy", "trust", "--out", str(work / "again"))
    assert [o["source"] for o in again["objects"]] == ["kb"] * 6 and again["probed"] == 0
    assert {o["name"]: o["properties"] for o in again["objects"]} == \
        {o["name"]: o["properties"] for o in offline["objects"]}
    assert again["timings"]["probe"] == 0 and not (work / "again" / "probes").exists()
    # the evidence is what the first run stored, pointing at its images
    first = {o["name"]: o["evidence"] for o in offline["objects"]}
    assert all(o["evidence"] == first[o["name"]] for o in again["objects"])
    assert again["success"]


def test_replayed_language_model_run_completes_and_validates(replayed):
    data, proc = replayed
    assert data["success"] and data["validation"]["success"] and data["replans"] == 0
    assert [o["name"] for o in data["objects"]] == CASSETTE_NAMES
    assert all(o["source"] == "probed" and o["evidence"]["method"] == "robot" for o in data["objects"])
    props = {o["name"]: o["properties"] for o in data["objects"]}
    assert props["blue_2D_rectangle"] == ["is_plastic"] and props["black_1D_line"] == ["is_bendable"]
    llm = data["llm"]
    assert data["llm_calls"] == llm["calls"] == 15
    assert {"calls", "tokens_in", "tokens_out", "by_stage"} <= set(llm)
    assert llm["by_stage"]["name_objects"]["calls"] == 2 and llm["by_stage"]["probe"]["calls"] == 6
    assert llm["by_stage"]["task_plan"]["calls"] == 2
    assert data["naming"]["answer"] == CASSETTE_NAMES
    # progress went to stderr; stdout was the JSON alone
    assert "✓" in proc.stderr and proc.stdout.lstrip().startswith("{")


def test_a_cassette_whose_first_plan_breaks_a_rule_is_repaired_with_one_replan(replayed, work):
    data = run_json(*LLM_STAGES, "--llm", f"replay:{CASSETTES / 'instance15_replan.json'}",
                    "--kb", str(work / "llm.sqlite"), "--kb-policy", "trust", "--out", str(work / "replan"))
    assert data["success"] and data["replans"] == 1
    first, last = data["rounds"]
    assert first["case"] == "I" and not first["success"] and first["semantic_errors"]
    assert last["success"] and last["case"] is None
    assert data["llm"]["by_stage"]["replan_actions"]["calls"] == 2
    assert data["llm"]["by_stage"]["replan_plan"]["calls"] == 1
    assert (work / "replan" / "plan" / "round_0.py").is_file() and (work / "replan" / "plan" / "round_1.py").is_file()
    html = (work / "replan" / "report.html").read_text()
    assert "Replanning" in html and "round 1 script" in html


@pytest.mark.parametrize("stages, planner, calls", [
    (["--naming", "llm", "--probing", "robot"], "fast-downward-opt", 2),  # the model names, Fast Downward plans
    (["--naming", "llm", "--domain", "llm"], "fast-downward-opt on the model's domain", 7),
    (["--naming", "llm", "--planner", "llm"], "llm", 4),                  # offline domain, the model's plan
])
def test_hybrids(replayed, work, cli, stages, planner, calls):
    code, out, err = cli("run", "--instance", "15", *stages, "--llm",
                         f"replay:{CASSETTES / 'instance15.json'}", "--kb", str(work / "llm.sqlite"),
                         "--kb-policy", "trust", "--out", str(work / "hybrid"), "--json", "--quiet")
    assert code == 0, err
    data = json.loads(out)
    assert data["success"] and data["planner"] == planner and data["llm_calls"] == calls
    assert data["known"] == 6


def test_the_html_report_is_self_contained_and_shows_every_stage(offline, work):
    html = (work / "offline" / "report.html").read_text()
    sources = re.findall(r'src="([^"]*)"', html)
    assert sources and all(s.startswith(("data:image/png;base64,", "data:image/webp;base64,")) for s in sources)
    # every probe's recording (side, and top for a bend or fold), its plot, and a push's difference view
    assert sum(s.startswith("data:image/webp;base64,") for s in sources) >= 6
    assert html.count('alt="what the robot felt: force and travel of the acting end effector') == 6
    assert "http://" not in html and "https://" not in html and "<link" not in html
    # two annotated views and, per probed object, its three side images
    assert len(sources) >= 2 + 3 * 6
    for section in ("The scene", "Physical properties", "Probes", "Domain and instance", "Plan", "Validation",
                    "Time and language-model use"):
        assert section in html
    for o in offline["objects"]:
        assert o["name"] in html
    assert "class Action" in html and "(:action" in html           # the Python domain and the PDDL
    md = (work / "offline" / "report.md").read_text()
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert links and all((work / "offline" / link).is_file() for link in links)


def test_the_report_opens_in_a_browser_with_every_image_loaded_and_nothing_overflowing(offline, work):
    from probeplan.report.browser import check_page

    for width in (1280, 800):
        page = check_page(work / "offline" / "report.html", width=width)
        images = page["images"]
        # two annotated views, per probed object its three side images and its recording, plot and top views
        assert len(images) >= 2 + 6 * 5 and all(i["loaded"] and i["width"] > 0 for i in images), \
            [i for i in images if not i["loaded"]]
        assert sum(i["kind"].startswith("data:image/webp") for i in images) >= 6
        assert page["overflowing"] == [], page["overflowing"][:5]
        assert page["document"] <= page["page"]


@pytest.mark.parametrize("args, message", [
    (["--instance", "15", "--naming", "llm"], "--naming llm needs a language model"),
    (["--instance", "15", "--probing", "robot", "--planner", "llm"], "--probing robot and --planner llm need"),
    (["--instance", "15", "--scene", "x.yaml"], "exactly one of --instance N or --scene FILE"),
    ([], "exactly one of --instance N or --scene FILE"),
    (["--instance", "99"], "instances 1–38"),
    (["--scene", "/nonexistent/scene.yaml"], "no such file"),
    (["--instance", "15", "--probing", "guess"], "--probing 'guess'"),
    (["--instance", "15", "--planner", "magic"], "--planner 'magic'"),
    (["--instance", "15", "--llm", "gpt-4o"], "unknown --llm value"),
    (["--instance", "15", "--naming", "llm", "--llm", "replay:/nonexistent.json"], "nonexistent.json"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, cli, args, message):
    code, out, err = cli("run", *args, "--out", str(tmp_path / "out"), "--kb", str(tmp_path / "kb.sqlite"))
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith("probeplan: error: ") and message in lines[0], lines[0]
    assert out == ""


def test_bad_input_from_the_installed_command_has_no_traceback(tmp_path):
    r = probeplan("run", "--instance", "15", "--domain", "llm", "--out", str(tmp_path / "out"))
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert "--domain llm needs a language model, but --llm is offline" in lines[0]


def test_a_replay_cassette_that_runs_out_names_the_stage(tmp_path, cli):
    """A stage that fails is not bad input: exit 4, one line naming the stage, run.json and the report written."""
    short = {"format": "probeplan-cassette/1", "responses": {"name_objects": ["a scene"]}}
    (tmp_path / "short.json").write_text(json.dumps(short))
    code, out, err = cli("run", "--instance", "15", "--naming", "llm", "--llm",
                         f"replay:{tmp_path / 'short.json'}", "--out", str(tmp_path / "out"),
                         "--kb", str(tmp_path / "kb.sqlite"), "--quiet")
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 4 and len(lines) == 1 and "name_objects" in lines[0], err
    assert lines[0].startswith("probeplan: error: stage name_objects:") and out == ""
    d = json.loads((tmp_path / "out" / "run.json").read_text())
    assert (d["status"], d["failed_stage"], d["llm_calls"]) == ("failed", "name_objects", 1)
    assert (tmp_path / "out" / "report.html").is_file() and (tmp_path / "out" / "report.md").is_file()


def test_a_scene_file_with_a_repeated_object(tmp_path, cli):
    (tmp_path / "scene.yaml").write_text("name: two_blocks\nobjects: [paper_02, paper_02]\n")
    code, out, err = cli("run", "--scene", str(tmp_path / "scene.yaml"), "--seed", "1",
                         "--kb", str(tmp_path / "kb.sqlite"), "--out", str(tmp_path / "out"), "--json", "--quiet")
    assert code == 0, err
    data = json.loads(out)
    assert [o["name"] for o in data["objects"]] == ["white_3D_cuboid", "white_3D_cuboid_2"]
    assert [o["source"] for o in data["objects"]] == ["probed", "kb"]       # one decision for the shared base entry
    assert [o["kb_status"] for o in data["objects"]] == ["probed", "confirmed"]   # the twin is checked (confirm)
    assert data["objects"][0]["properties"] == data["objects"][1]["properties"]
    assert data["scene"]["name"] == "two_blocks" and data["success"]
    assert len(data["plan"]) == data["optimal_length"]


def test_a_run_that_fails_at_once_still_exits_cleanly_with_its_one_line(tmp_path):
    """The lab's GL warm-up starts before the options are checked; a run refused right away must still end
    with its one error line and exit code, the warm-up thread finished, not a crash at exit."""
    import subprocess
    import sys

    bad_kb = tmp_path / "not_a_folder"
    bad_kb.write_text("x")
    for _ in range(3):
        proc = subprocess.run([sys.executable, "-c", "from probeplan.cli import console; console()", "run",
                               "--instance", "15", "--kb", str(bad_kb / "kb.sqlite"), "--out", str(tmp_path / "o"),
                               "--quiet"], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("probeplan: error:"), proc.stderr
