"""Object specs, scene layout and capture of the simulated lab."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan import dataset
from probeplan.lab import LabScene, labs
from probeplan.lab.spec import library_names, parse_spec, resolve_spec
from probeplan.lab.simulator import instance_scene, scene_from_file
from probeplan.model import Dimension, ProbeplanError

GOOD = {
    "geometry": {"shape": "cylinder", "radius": 0.03, "height": 0.08},
    "appearance": {"rgba": [0.1, 0.2, 0.8, 1.0]},
    "material": {"rigid": True, "mass": 0.1},
}


def _bad(**changes) -> dict:
    d = yaml.safe_load(yaml.safe_dump(GOOD))
    for path, value in changes.items():
        section, _, key = path.partition("__")
        if key:
            if value is None:
                d[section].pop(key)
            else:
                d[section][key] = value
        elif value is None:
            d.pop(section)
        else:
            d[section] = value
    return d


@pytest.mark.parametrize("changes, message", [
    ({"geometry__shape": "torus"}, "unknown shape 'torus'"),
    ({"geometry__radius": -0.02}, "'geometry.radius' must be positive"),
    ({"geometry__colour": 3}, "unknown field geometry.'colour'"),
    ({"material": None}, "missing field 'material'"),
    ({"material__mass": None}, "missing field 'material.mass'"),
    ({"material": {"mass": 0.1}}, "missing field 'material.young_modulus'"),
    ({"appearance__rgba": [1, 1, 1]}, "'appearance.rgba' must be four numbers"),
    ({"weight": 3}, "unknown field 'weight'"),
])
def test_spec_validation_names_the_field(changes, message):
    with pytest.raises(ProbeplanError) as e:
        parse_spec(_bad(**changes), "thing.yaml", "thing")
    text = str(e.value)
    assert message in text and text.startswith("thing.yaml:") and "\n" not in text


def test_every_bundled_spec_loads_and_has_the_paper_geometry_class():
    names = library_names()
    expected = {o.spec for o in dataset.paper_objects() + dataset.lookalikes()}
    assert expected <= set(names)
    for o in dataset.paper_objects() + dataset.lookalikes():
        spec = resolve_spec(o.spec)
        dim = Dimension(o.name.split("_")[1])
        assert spec.dimension is dim, o.spec
        ext = sorted(spec.geometry.extents())
        assert 0.03 <= ext[-1] <= 0.30, o.spec          # table-top sizes
        if dim is Dimension.D1:
            assert ext[1] < 0.1 * ext[2], o.spec        # thin and long
        if dim is Dimension.D2:
            assert ext[0] < 0.02 * ext[1], o.spec       # a thin sheet


def test_lookalikes_look_like_their_twins_but_are_made_differently():
    for twin, look in (("paper_05", "lookalike_A"), ("paper_05", "lookalike_B"), ("paper_07", "lookalike_C")):
        a, b = resolve_spec(twin), resolve_spec(look)
        assert a.geometry == b.geometry and a.appearance == b.appearance
        assert a.material != b.material


def test_names_resolve_when_unambiguous():
    assert resolve_spec("black_1D_line").name == "paper_10"
    with pytest.raises(ProbeplanError, match="ambiguous"):
        resolve_spec("white_3D_cylinder")
    with pytest.raises(ProbeplanError, match="unknown object"):
        resolve_spec("purple_3D_cube")


@pytest.fixture(scope="module")
def lab():
    with labs.create("mujoco") as lab:
        yield lab


def _object_pixels(views, background, thresh=40):
    return {v: np.abs(views.images[v].astype(int) - background.images[v].astype(int)).sum(axis=2) > thresh
            for v in views.images}


def test_same_seed_same_images_and_other_seed_other_layout(lab):
    scene = instance_scene(8)
    lab.setup(scene, seed=5)
    a = lab.capture()
    lay_a = lab.layout()
    lab.setup(scene, seed=5)
    b = lab.capture()
    for v in ("top", "side"):
        assert a.images[v].shape == (480, 640, 3) and a.images[v].dtype == np.uint8
        assert np.array_equal(a.images[v], b.images[v])
    lab.setup(scene, seed=6)
    assert lab.layout() != lay_a
    assert not np.array_equal(lab.capture().images["top"], a.images["top"])


def test_layout_has_no_overlap_and_every_object_shows_in_both_views(lab):
    for n in dataset.INSTANCE_NUMBERS:  # all 38 paper instances
        lab.setup(instance_scene(n), seed=n)
        laid = lab.layout()
        for i, p in enumerate(laid):
            for q in laid[i + 1:]:
                # footprints kept apart: centre distance beats the smaller inscribed sizes
                assert math.dist(p.position, q.position) > (min(p.extents[:2]) + min(q.extents[:2])) / 2
        views, bg = lab.capture(), lab.capture_background()
        changed = _object_pixels(views, bg)
        for o in laid:
            for v, cam in views.cameras.items():
                u, w = cam.project([[o.position[0], o.position[1], views.table_height + o.extents[2] / 2]])[0]
                x0, y0 = int(max(u - 6, 0)), int(max(w - 6, 0))
                window = changed[v][y0:int(w + 7), x0:int(u + 7)]
                assert window.sum() >= 8, (n, o.spec, v)  # a thin wire covers only a few pixels


def test_background_is_the_empty_table(lab):
    lab.setup(instance_scene(1), seed=0)
    bg = lab.capture_background()
    lab.setup(LabScene(["paper_04", "paper_09"]), seed=0)
    # the same seed jitters cameras and lights alike, so the empty tables match pixel for pixel
    assert np.array_equal(lab.capture_background().images["top"], bg.images["top"])


def test_camera_model_maps_table_points_both_ways(lab):
    lab.setup(LabScene(["paper_04"]), seed=2)
    views = lab.capture()
    o = lab.layout()[0]
    top_z = views.table_height + o.extents[2]
    for cam in views.cameras.values():
        u, v = cam.project([[o.position[0], o.position[1], top_z]])[0]
        back = cam.pixel_to_plane(u, v, top_z)
        assert np.allclose(back[:2], o.position, atol=1e-6)
    u, v = views.cameras["top"].project([[o.position[0], o.position[1], top_z]])[0]
    r, g, b = views.top[int(round(v)), int(round(u))].astype(int)
    assert b > r + 40 and b > g + 40  # the blue cylinder's top is where the calibration says


def test_scene_file_with_relative_spec_paths(tmp_path, lab):
    spec = yaml.safe_load((Path(__file__).parents[1] / "src/probeplan/lab/library/paper_14.yaml").read_text())
    spec["name"] = "my_cylinder"
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs/my.yaml").write_text(yaml.safe_dump(spec))
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump({"objects": ["paper_03", "specs/my.yaml"]}))
    scene = scene_from_file(tmp_path / "scene.yaml")
    lab.setup(scene, seed=1)
    assert [o.spec for o in lab.layout()] == ["paper_03", "my_cylinder"]


def test_scene_cli_writes_images_and_reports_bad_input_in_one_line(tmp_path):
    exe = Path(sys.executable).parent / "probeplan"
    run = lambda *a: subprocess.run([str(exe), *a], capture_output=True, text=True, env=dict(os.environ, MUJOCO_GL="egl"))
    r = run("scene", "--instance", "3", "--out", str(tmp_path / "s"), "--seed", "4", "--json")
    assert r.returncode == 0, r.stderr
    out = yaml.safe_load(r.stdout)
    assert Path(out["images"]["top"]).is_file() and Path(out["images"]["side"]).is_file()
    assert len(out["layout"]) == 4 and set(out["cameras"]) == {"top", "side"}
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({**GOOD, "geometry": {"shape": "box", "size": [0.1, -0.1, 0.1]}}))
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump({"objects": [str(bad)]}))
    for args in (("--instance", "40"), ("--scene", str(tmp_path / "scene.yaml")), ()):
        r = run("scene", *args, "--out", str(tmp_path / "x"))
        assert r.returncode != 0
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert "geometry.size[1]" in run("scene", "--scene", str(tmp_path / "scene.yaml"), "--out", str(tmp_path / "x")).stderr
