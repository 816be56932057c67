"""Perception on the simulated lab's renders: the paper's objects, the look-alikes and objects no one tuned for."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from probeplan import dataset
from probeplan.lab import labs
from probeplan.lab.base import LabScene
from probeplan.lab.simulator import instance_scene
from probeplan.model import ObjectName, ProbeAction
from probeplan.reasoner.perception import perceive, score_scene

pytestmark = pytest.mark.slow

LIBRARY = Path(__file__).resolve().parents[1] / "src" / "probeplan" / "lab" / "library"

#: The lab's unseen objects, named from their descriptions (copper is as fairly brown as orange).
UNSEEN = {
    "orange_ball": ("orange_3D_sphere",), "green_cone": ("green_3D_cone",), "white_towel": ("white_2D_rectangle",),
    "copper_wire": ("brown_1D_line", "orange_1D_line"), "pink_pyramid": ("pink_3D_pyramid",),
    "purple_sheet": ("purple_2D_rectangle",), "gray_lid": ("gray_2D_circle",), "blue_tube": ("blue_1D_line",),
    "yellow_clay_ball": ("yellow_3D_sphere",),
}


@pytest.fixture(scope="module")
def lab():
    with labs.create("mujoco") as lab:
        yield lab


def capture(lab, scene: LabScene, seed: int):
    lab.setup(scene, seed=seed)
    return perceive(lab.capture(), lab.capture_background()), lab.layout()


def paper_truth(spec: str) -> str:
    return next(o.name for o in dataset.paper_objects() + dataset.lookalikes() if o.spec == spec)


@pytest.mark.parametrize("instance, seed", [(8, 3), (19, 1), (38, 2), (32, 5), (36, 4)])
def test_paper_instances_are_found_and_named(lab, instance, seed):
    p, layout = capture(lab, instance_scene(instance), seed)
    s = score_scene(p.objects, [paper_truth(o.spec) for o in layout],
                    truth_positions=[o.position for o in layout], keys=[o.spec for o in layout], max_distance=0.02)
    assert s.detection_ok, (s.missed, s.phantoms, p.names)
    assert [o.predicted for o in s.objects] == [o.truth for o in s.objects]
    for found, _laid in zip(sorted(p.objects, key=lambda o: o.position), sorted(layout, key=lambda o: o.position)):
        ObjectName.parse(found.name)
        assert found.top_box is not None and found.side_box is not None


def test_heights_and_sizes_are_metric(lab):
    p, layout = capture(lab, instance_scene(8), 0)   # cuboids, cylinders, sheets and a wire
    for laid in layout:
        o = min(p.objects, key=lambda o: np.hypot(*np.subtract(o.position, laid.position)))
        assert np.hypot(*np.subtract(o.position, laid.position)) < 0.01
        true_h = laid.extents[2]
        assert o.height == pytest.approx(true_h, abs=max(0.006, 0.1 * true_h)), laid.spec
        if o.dimension.value == "3D":
            assert max(o.measurements.footprint.length, o.measurements.footprint.width) == pytest.approx(
                max(laid.extents[:2]), abs=0.01), laid.spec


def test_lookalikes_look_like_their_twins(lab):
    p, layout = capture(lab, LabScene(["paper_05", "lookalike_A", "lookalike_B", "paper_07", "lookalike_C"]), 1)
    assert sorted(p.names) == ["white_3D_cylinder", "white_3D_cylinder_2", "white_3D_cylinder_3",
                               "yellow_2D_rectangle", "yellow_2D_rectangle_2"]


def test_objects_no_one_tuned_for(lab):
    specs = sorted(UNSEEN)
    scores = []
    for seed, group in enumerate((specs[:5], specs[5:])):
        p, layout = capture(lab, LabScene([str(LIBRARY / "unseen" / f"{s}.yaml") for s in group]), seed)
        names = {Path(o.spec).stem: min(p.objects, key=lambda f: np.hypot(*np.subtract(f.position, o.position))).name
                 for o in layout}
        assert len(p.objects) == len(group)
        scores += [names[s] in UNSEEN[s] for s in group]
    assert np.mean(scores) >= 8 / 9, names


def test_new_shapes_and_colours_from_spec_files(lab, tmp_path):
    specs = {
        "orange_3D_cube": "geometry: {shape: box, size: [0.065, 0.065, 0.065]}\nappearance: {rgba: [0.95, 0.50, 0.08, 1.0]}",
        "cyan_3D_cone": "geometry: {shape: cone, radius: 0.04, height: 0.09}\nappearance: {rgba: [0.15, 0.75, 0.80, 1.0]}",
        "black_3D_polyhedron": "geometry:\n  shape: polyhedron\n  vertices: " + str(
            [[round(float(0.045 * np.cos(a)), 4), round(float(0.045 * np.sin(a)), 4), z]
             for z in (0.0, 0.05) for a in np.arange(6) * np.pi / 3]) + "\nappearance: {rgba: [0.07, 0.07, 0.08, 1.0]}",
        "purple_3D_sphere": "geometry: {shape: sphere, radius: 0.038}\nappearance: {rgba: [0.40, 0.15, 0.60, 1.0]}",
        "gray_3D_cuboid": "geometry: {shape: box, size: [0.045, 0.045, 0.13]}\nappearance: {rgba: [0.50, 0.50, 0.52, 1.0]}",
        "red_1D_line": "geometry: {shape: rod, length: 0.20, diameter: 0.011}\nappearance: {rgba: [0.80, 0.10, 0.10, 1.0]}",
    }
    for name, text in specs.items():
        (tmp_path / f"{name}.yaml").write_text(text + "\nmaterial: {rigid: true, mass: 0.1}\n")
    p, layout = capture(lab, LabScene([str(tmp_path / f"{n}.yaml") for n in specs]), 2)
    found = {Path(o.spec).stem: min(p.objects, key=lambda f: np.hypot(*np.subtract(f.position, o.position))).name
             for o in layout}
    assert len(p.objects) == len(specs)
    assert found == {n: n for n in specs}


def test_an_empty_table_has_no_objects(lab):
    lab.setup(instance_scene(1), seed=0)
    bg = lab.capture_background()
    assert perceive(bg, bg).objects == []


def test_probe_target_reaches_the_object(lab):
    p, layout = capture(lab, instance_scene(1), 0)
    o = p.by_name("white_3D_cuboid")
    record = lab.probe(o.probe_target(), ProbeAction.for_dimension(o.dimension))
    assert record.action is ProbeAction.PUSH and record.target.label == "white_3D_cuboid"
    assert set(record.images) == {"before", "during", "after"}


def test_evaluate_in_lab_scores_scenes_by_layout(lab):
    from probeplan.reasoner.perception import evaluate_in_lab

    truth = {"paper_02": "white_3D_cuboid", "paper_09": "beige_1D_line", "paper_06": "blue_2D_rectangle"}
    s = evaluate_in_lab(lab, [(LabScene(sorted(truth)), seed) for seed in (0, 1)], truth)
    assert (s["scenes"], s["objects"], s["detection_rate"], s["naming_rate"]) == (2, 6, 1.0, 1.0)
    assert set(s["by_key"]) == set(truth) and all(v["n"] == 2 for v in s["by_key"].values())
    # a wrong truth is scored as wrong
    s = evaluate_in_lab(lab, [(LabScene(sorted(truth)), 0)], {**truth, "paper_09": "beige_3D_cylinder"})
    assert s["by_key"]["paper_09"]["naming_rate"] == 0.0 and s["by_key"]["paper_02"]["naming_rate"] == 1.0
