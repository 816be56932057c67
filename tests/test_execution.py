"""Carrying plans out in the lab, end to end through the CLI: packing, a rule broken, a slipped grasp retried."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from probeplan.model import Primitive, Step
from probeplan.run.execution import steps_from_lines

FIX = Path(__file__).parent / "fixtures" / "execution"
EXE = Path(sys.executable).parent / "probeplan"


def probeplan(*args: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(EXE), *args], capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, MUJOCO_GL="egl", **env))


@pytest.fixture(scope="module")
def packed_run(tmp_path_factory) -> tuple[subprocess.CompletedProcess, Path]:
    """`run --execute` on a block and a 0.30 m cable: the plan bends the cable, and both end in the bin."""
    out = tmp_path_factory.mktemp("packed")
    r = probeplan("run", "--scene", str(FIX / "block_and_cable.yaml"), "--execute", "--kb", str(out / "kb.sqlite"),
                  "--out", str(out), "--quiet")
    return r, out


def test_valid_plan_packs_the_bin(packed_run):
    r, out = packed_run
    assert r.returncode == 0, r.stderr[-2000:]
    data = json.loads((out / "run.json").read_text())
    ex = data["execution"]
    assert ex["success"] and ex["completed"]
    assert {o["name"]: o["in_bin"] for o in ex["objects"]} == {"white_3D_cuboid": True, "black_1D_line": True}
    assert not any(o["damaged"] for o in ex["objects"])
    steps = {s["step"]: s for s in ex["steps"]}
    assert steps["bend black_1D_line"]["ok"] and steps["place black_1D_line"]["seen"] == "in_bin"
    inner = ex["bin_inner_m"]
    assert 0 < ex["fill_height_m"] <= inner[2]
    assert ex["volume_used_m3"] == pytest.approx(inner[0] * inner[1] * ex["fill_height_m"], rel=1e-3)
    # the cable is longer than the bin: it can only be inside because it was bent
    assert 0.30 > inner[0] > 0.25


def test_execution_is_filmed_and_in_the_report(packed_run):
    r, out = packed_run
    files = json.loads((out / "run.json").read_text())["execution"]["files"]
    video = Path(files["video"])
    head = video.read_bytes()[:16]
    assert head[:4] == b"RIFF" and head[8:12] == b"WEBP"
    from PIL import Image

    with Image.open(video) as im:
        assert im.n_frames > 20
    for k in ("bin_top", "bin_side"):
        assert Path(files[k]).is_file()
    html = (out / "report.html").read_text()
    assert 'id="execution"' in html and "data:image/webp;base64," in html
    assert "place black_1D_line" in html


def test_unbent_rod_is_left_sticking_out(tmp_path):
    """A paper-style script that places the bendable cable unbent: the run says the cable is not in the bin."""
    r = probeplan("execute", "--scene", str(FIX / "block_and_cable.yaml"), "--plan", str(FIX / "unbent_cable.py"),
                  "--out", str(tmp_path), "--no-video", "--json")
    assert r.returncode == 5, r.stderr[-2000:]
    ex = json.loads(r.stdout)
    assert not ex["success"]
    cable = next(o for o in ex["objects"] if o["name"] == "black_1D_line")
    assert not cable["in_bin"]
    assert "rim" in cable["reason"] or "outside" in cable["reason"]
    place = next(s for s in ex["steps"] if s["step"] == "place black_1D_line")
    assert not place["ok"] and place["seen"] in ("above_rim", "outside_bin")
    assert place["attempts"] > 1                   # the closed loop tried again before giving up
    assert next(o for o in ex["objects"] if o["name"] == "white_3D_cuboid")["in_bin"]
    assert json.loads((tmp_path / "execution" / "execution.json").read_text())["success"] is False


def test_springy_fold_is_felt_and_opened_inside_the_bin(tmp_path):
    """Both sheets folded: the wrist feels the elastic film pull back, not the limp cloth; the film is opened inside
    the bin before it is let go, and both end inside it."""
    r = probeplan("execute", "--scene", str(FIX / "cloth_and_film.yaml"), "--plan", str(FIX / "fold_both.py"),
                  "--out", str(tmp_path), "--no-video", "--json")
    assert r.returncode == 0, r.stderr[-2000:]
    ex = json.loads(r.stdout)
    steps = {s["step"]: s for s in ex["steps"]}
    assert "springy" in steps["fold transparent_2D_circle"]["note"]
    assert "springy" not in steps["fold yellow_2D_rectangle"]["note"]
    assert "opened to" in steps["place transparent_2D_circle"]["note"]
    assert "opened to" not in steps["place yellow_2D_rectangle"]["note"]
    assert all(o["in_bin"] and not o["damaged"] for o in ex["objects"]) and ex["success"]


def test_slipped_grasp_is_retried(tmp_path):
    """The simulator's test hook lets the first grasp of the block slip; the cameras see it and the pick is retried."""
    r = probeplan("execute", "--scene", str(FIX / "block.yaml"), "--plan", str(FIX / "pick_place_block.py"),
                  "--out", str(tmp_path), "--no-video", "--json", PROBEPLAN_LAB_SLIP="white_3D_cuboid:1")
    assert r.returncode == 0, r.stderr[-2000:]
    ex = json.loads(r.stdout)
    pick = ex["steps"][0]
    assert pick["step"] == "pick white_3D_cuboid" and pick["attempts"] == 2 and pick["ok"]
    assert "slipped" in pick["note"]
    assert ex["retries"] == 1 and ex["success"]


def test_slip_every_time_gives_up_after_the_limit(tmp_path):
    r = probeplan("execute", "--scene", str(FIX / "block.yaml"), "--plan", str(FIX / "pick_place_block.py"),
                  "--out", str(tmp_path), "--no-video", "--json", PROBEPLAN_LAB_SLIP="white_3D_cuboid:9")
    assert r.returncode == 5
    ex = json.loads(r.stdout)
    assert ex["steps"][0]["attempts"] == 3 and not ex["steps"][0]["ok"]      # 1 + max_retries (2)
    assert not ex["objects"][0]["in_bin"]


def test_execute_run_dir_adds_the_section(packed_run, tmp_path):
    _, out = packed_run
    r = probeplan("execute", str(out), "--out", str(tmp_path), "--no-video", "--json")
    assert r.returncode == 0, r.stderr[-2000:]
    assert json.loads(r.stdout)["success"]
    assert (tmp_path / "execution" / "bin_top.png").is_file()


@pytest.mark.parametrize("args, words", [
    (("execute", "/nonexistent/run"), "no run.json"),
    (("execute", "--scene", str(FIX / "block.yaml"), "--out", "x"), "--plan"),
    (("execute", "--instance", "99", "--plan", str(FIX / "pick_place_block.py"), "--out", "x"), "instances 1–38"),
])
def test_bad_input_is_one_line(args, words):
    r = probeplan(*args)
    assert r.returncode == 2
    assert r.stderr.startswith("probeplan: error:") and words in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_plan_names_an_object_not_on_the_table(tmp_path):
    script = tmp_path / "ghost.py"
    script.write_text((FIX / "pick_place_block.py").read_text().replace("white_3D_cuboid", "green_3D_cylinder"))
    r = probeplan("execute", "--scene", str(FIX / "block.yaml"), "--plan", str(script), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "green_3D_cylinder" in r.stderr


def test_steps_from_a_trace():
    lines = ["pick red_3D_cuboid", "Cannot place blue_2D_rectangle", "place red_3D_cuboid", "All task planning is done",
             "push  yellow_3D_cuboid "]
    assert steps_from_lines(lines) == [Step(Primitive.PICK, "red_3D_cuboid"), Step(Primitive.PLACE, "red_3D_cuboid"),
                                       Step(Primitive.PUSH, "yellow_3D_cuboid")]


@pytest.mark.skipif(not any(Path(p).exists() for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser")),
                    reason="needs a headless Chromium")
def test_report_shows_film_and_bin_in_a_browser(packed_run, tmp_path):
    """Headless Chromium decodes the report's execution images: the film (animated WebP) and both bin views."""
    _, out = packed_run
    html = (out / "report.html").read_text()
    probe = ("<script>window.addEventListener('load', () => { const s = document.getElementById('execution')"
             ".parentElement; const imgs = [...document.querySelectorAll('#execution ~ * img, #execution ~ img')]"
             ".map(i => [i.alt, i.complete, i.naturalWidth]); const d = document.createElement('pre');"
             " d.id = 'probe-result'; d.textContent = JSON.stringify(imgs); document.body.appendChild(d); });</script>")
    page = tmp_path / "report.html"
    page.write_text(html.replace("</body>", probe + "</body>"))
    exe = next(p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser") if Path(p).exists())
    r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=5000", "--dump-dom",
                        page.as_uri()], capture_output=True, text=True, timeout=120)
    import html as html_lib
    import re

    m = re.search(r'<pre id="probe-result">(.*?)</pre>', r.stdout, re.S)
    assert m, r.stderr[-1000:]
    images = {alt: (done, width) for alt, done, width in json.loads(html_lib.unescape(m.group(1)))}
    for alt in ("the whole execution, side camera", "the packed bin from above", "the packed bin from the side"):
        assert images[alt][0] and images[alt][1] > 100, images


def test_a_fold_that_finds_one_edge_looks_again_and_folds(tmp_path):
    """The robot acts on a footprint 10 cm off along the cloth's length (as after a slip had dragged it): one
    gripper closes on nothing, the top camera finds the cloth again, and the second attempt folds it."""
    import math
    from dataclasses import replace

    from probeplan.lab.simulator import MujocoLab, scene_from_file
    from probeplan.reasoner.perception.perceive import perceive_targets

    lab = MujocoLab()
    try:
        lab.setup(scene_from_file(FIX / "cloth_and_film.yaml"), seed=0)
        targets = perceive_targets(lab)
        cloth = targets["yellow_2D_rectangle"]
        yaw = cloth.yaw or 0.0
        off = (cloth.position[0] + 0.10 * math.cos(yaw), cloth.position[1] + 0.10 * math.sin(yaw))
        stale = {"yellow_2D_rectangle": replace(cloth, position=off)}
        steps = [Step(Primitive.FOLD, "yellow_2D_rectangle"), Step(Primitive.PICK, "yellow_2D_rectangle"),
                 Step(Primitive.PLACE, "yellow_2D_rectangle")]
        record = lab.execute(steps, stale, frames=False)
    finally:
        lab.close()
    fold = record.steps[0]
    assert fold.ok and fold.attempts == 2 and "looking again" in fold.note, fold
    assert record.retries >= 1
    assert {o.name: o.in_bin for o in record.objects}["yellow_2D_rectangle"]
