"""Perception on synthetic views whose geometry is known exactly (no simulator needed)."""

from __future__ import annotations

import numpy as np
import pytest

from probeplan.lab.base import ProbeTarget, Views
from probeplan.model import Dimension, ObjectName, ProbeplanError
from probeplan.reasoner.perception import (
    ANNOTATION_VARIANTS, knn_edges, parse_variant, perceive, score_scene, summarise,
)
from probeplan.reasoner.perception.synthetic import SyntheticScene, default_cameras, make_solid

RED, WHITE, BLUE, BLACK, YELLOW, GREEN = (0.8, 0.1, 0.1), (0.92, 0.92, 0.92), (0.1, 0.2, 0.8), (0.05, 0.05, 0.05), (0.9, 0.8, 0.1), (0.2, 0.7, 0.2)


def scene(*solids) -> tuple[SyntheticScene, Views, Views]:
    sc = SyntheticScene(default_cameras(), list(solids))
    return sc, sc.render(), sc.render(empty=True)


def by_position(perception, x, y):
    return min(perception.objects, key=lambda o: np.hypot(o.position[0] - x, o.position[1] - y))


MIXED = [
    ("box", (0.10, 0.07, 0.05), RED, -0.20, 0.10, 0.3, 1.0, "red_3D_cuboid"),
    ("cylinder", (0.07, 0.10), WHITE, 0.15, 0.12, 0.0, 1.0, "white_3D_cylinder"),
    ("sheet", (0.15, 0.10, 0.002), BLUE, 0.00, -0.12, -0.2, 1.0, "blue_2D_rectangle"),
    ("rod", (0.22, 0.008), BLACK, -0.20, -0.15, 0.5, 1.0, "black_1D_line"),
    ("disc", (0.12, 0.001), (0.95, 0.95, 0.95), 0.22, -0.10, 0.0, 0.3, "transparent_2D_circle"),   # a clear film
    ("cone", (0.08, 0.09), YELLOW, 0.02, 0.20, 0.0, 1.0, "yellow_3D_cone"),
    ("sphere", (0.07,), GREEN, -0.05, 0.03, 0.0, 1.0, "green_3D_sphere"),
]


@pytest.fixture(scope="module")
def mixed():
    solids = [make_solid(k, size, rgb, x=x, y=y, yaw=yaw, alpha=a) for k, size, rgb, x, y, yaw, a, _ in MIXED]
    _, views, background = scene(*solids)
    return perceive(views, background)


def test_every_object_is_found_once_and_named(mixed):
    assert len(mixed.objects) == len(MIXED)
    for kind, _size, _rgb, x, y, _yaw, _a, name in MIXED:
        o = by_position(mixed, x, y)
        assert o.name == name, (kind, o.measurements)
        assert np.hypot(o.position[0] - x, o.position[1] - y) < 0.01


def test_heights_and_footprints_are_metric(mixed):
    box = by_position(mixed, -0.20, 0.10)
    assert box.height == pytest.approx(0.05, abs=0.004)
    assert box.measurements.footprint.length == pytest.approx(0.10, abs=0.006)
    assert box.measurements.footprint.width == pytest.approx(0.07, abs=0.006)
    # the box is turned by 0.3 rad; orientation is that of its long side, modulo π
    assert min(abs(box.orientation - 0.3), abs(box.orientation - 0.3 - np.pi)) < 0.06
    cyl = by_position(mixed, 0.15, 0.12)
    assert cyl.height == pytest.approx(0.10, abs=0.005)
    # the cylinder stands off the top camera's axis, so the top view also sees its wall;
    # the footprint must not include it
    assert max(cyl.extent) == pytest.approx(0.07, abs=0.006)
    cone = by_position(mixed, 0.02, 0.20)
    assert cone.height == pytest.approx(0.09, abs=0.008)
    sheet = by_position(mixed, 0.0, -0.12)
    assert sheet.height < 0.004


def test_boxes_contain_each_object_in_both_views(mixed):
    cams = mixed.views.cameras
    for _kind, _size, _rgb, x, y, _yaw, _a, name in MIXED:
        o = by_position(mixed, x, y)
        h = o.height / 2
        for view, box in (("top", o.top_box), ("side", o.side_box)):
            u, v = cams[view].project(np.array([[x, y, h]]))[0]
            assert box[0] <= u <= box[2] and box[1] <= v <= box[3], (name, view, box, (u, v))


def test_probe_target(mixed):
    o = by_position(mixed, -0.20, -0.15)
    t = o.probe_target()
    assert isinstance(t, ProbeTarget)
    assert t.dimension is Dimension.D1 and t.label == o.name
    assert t.position == o.position and t.height == o.height
    assert max(t.extent) == pytest.approx(0.22 * max(abs(np.cos(0.5)), abs(np.sin(0.5))), abs=0.01)


def test_to_dict_is_plain_data(mixed):
    import json

    d = mixed.to_dict()
    json.dumps(d)
    assert [o["name"] for o in d["objects"]] == mixed.names
    assert set(d["objects"][0]) >= {"top_box", "side_box", "position", "extent", "height", "measurements"}


def test_a_short_object_in_front_of_a_tall_one():
    """In the side view the short box hides the foot of the tall cylinder behind it; both are measured right."""
    _, views, bg = scene(
        make_solid("box", (0.09, 0.06, 0.04), RED, x=0.0, y=-0.05),
        make_solid("cylinder", (0.06, 0.14), GREEN, x=0.0, y=0.05),
    )
    p = perceive(views, bg)
    assert sorted(p.names) == ["green_3D_cylinder", "red_3D_cuboid"]
    assert by_position(p, 0.0, -0.05).height == pytest.approx(0.04, abs=0.004)
    assert by_position(p, 0.0, 0.05).height == pytest.approx(0.14, abs=0.008)


def test_same_coloured_objects_one_behind_the_other():
    _, views, bg = scene(
        make_solid("box", (0.08, 0.06, 0.05), WHITE, x=-0.02, y=-0.06, yaw=0.2),
        make_solid("cylinder", (0.07, 0.07), WHITE, x=0.0, y=0.05),
    )
    p = perceive(views, bg)
    assert sorted(p.names) == ["white_3D_cuboid", "white_3D_cylinder"]


def test_objects_touching_in_the_top_view_are_split_by_colour():
    """Far from the top camera's axis a tall cylinder's walls, seen from above, reach the stick beside it."""
    from probeplan.reasoner.perception.segment import components, difference

    _, views, bg = scene(make_solid("cylinder", (0.05, 0.14), GREEN, x=-0.30, y=0.20),
                         make_solid("rod", (0.20, 0.012), (0.86, 0.74, 0.52), x=-0.32, y=0.25))
    assert len(components(difference(views.top, bg.top).foreground(), 20)) == 1   # one region seen from above …
    p = perceive(views, bg)
    assert sorted(p.names) == ["beige_1D_line", "green_3D_cylinder"]               # … two objects
    assert by_position(p, -0.30, 0.20).height == pytest.approx(0.14, abs=0.008)


def test_duplicates_get_numbered_suffixes():
    _, views, bg = scene(*(make_solid("box", (0.06, 0.06, 0.06), RED, x=x, y=0.0) for x in (-0.2, 0.0, 0.2)))
    p = perceive(views, bg)
    assert p.names == ["red_3D_cube", "red_3D_cube_2", "red_3D_cube_3"]
    assert [ObjectName.parse(n).duplicate for n in p.names] == [1, 2, 3]
    assert [o.index for o in p.objects] == [1, 2, 3]


def test_empty_table_has_no_objects():
    _, _, bg = scene()
    assert perceive(bg, bg).objects == []


def test_shadows_alone_are_not_objects():
    sc, views, bg = scene(make_solid("cylinder", (0.05, 0.12), WHITE, x=0.1, y=0.1))
    p = perceive(views, bg)
    assert p.names == ["white_3D_cylinder"]


def test_bad_views_are_user_errors():
    _, views, bg = scene(make_solid("box", (0.06, 0.06, 0.06), RED))
    with pytest.raises(ProbeplanError, match="side"):
        perceive(Views({"top": views.top}, views.cameras, 0.0), bg)
    small = Views({"top": views.top[:100], "side": views.side}, views.cameras, 0.0)
    with pytest.raises(ProbeplanError, match="differ in size"):
        perceive(small, bg)
    gray = Views({"top": views.top[:, :, 0], "side": views.side}, views.cameras, 0.0)
    with pytest.raises(ProbeplanError, match="H × W × 3"):
        perceive(gray, bg)


# -- generalisation: random scenes of shapes, colours and sizes -----------------------------------

KINDS = {
    "box": lambda r: ((r.uniform(0.05, 0.12), r.uniform(0.05, 0.09), r.uniform(0.03, 0.08)), None),
    "cube": lambda r: ((s := r.uniform(0.04, 0.08), s, s), "cube"),
    "cylinder": lambda r: ((r.uniform(0.04, 0.09), r.uniform(0.04, 0.13)), "cylinder"),
    "cone": lambda r: ((r.uniform(0.06, 0.10), r.uniform(0.06, 0.12)), "cone"),
    "pyramid": lambda r: ((r.uniform(0.06, 0.10), r.uniform(0.06, 0.10)), "pyramid"),
    "sphere": lambda r: ((r.uniform(0.05, 0.09),), "sphere"),
    "prism_n": lambda r: ((r.choice([5, 6]), r.uniform(0.06, 0.10), r.uniform(0.04, 0.08)), "polyhedron"),
    "rod": lambda r: ((r.uniform(0.15, 0.28), r.uniform(0.005, 0.012)), "line"),
    "sheet": lambda r: ((r.uniform(0.10, 0.22), r.uniform(0.07, 0.15), 0.002), "rectangle"),
    "disc": lambda r: ((r.uniform(0.08, 0.16), 0.002), "circle"),
    "triangle": lambda r: ((r.uniform(0.10, 0.16), 0.002), "triangle"),
}
COLOURS = {"red": (0.8, 0.1, 0.1), "green": (0.15, 0.65, 0.2), "blue": (0.1, 0.2, 0.8), "yellow": (0.92, 0.85, 0.1),
           "orange": (0.95, 0.5, 0.05), "purple": (0.45, 0.15, 0.6), "white": (0.93, 0.93, 0.93), "black": (0.06, 0.06, 0.06),
           "brown": (0.45, 0.28, 0.12)}


def random_scene(seed: int, attempt: int = 0):
    r = np.random.default_rng([seed, attempt])
    placed, solids, truth = [], [], []
    for kind in r.choice(list(KINDS), size=5, replace=False):
        size, shape = KINDS[kind](r)
        if kind == "box":
            shape = "cube" if max(size) <= 1.2 * min(size) else "cuboid"
        colour = str(r.choice(list(COLOURS)))
        reach = 0.5 * float(np.hypot(size[0], size[1] if kind in ("box", "cube", "sheet") else size[0])) + 0.02
        for _ in range(1000):
            x, y = r.uniform(-0.3, 0.3), r.uniform(-0.22, 0.22)
            if all(np.hypot(x - px, y - py) > reach + pr for px, py, pr in placed):
                break
        else:
            return random_scene(seed, attempt + 1)   # no room left: lay the table out afresh
        placed.append((x, y, reach))
        solids.append(make_solid("box" if kind == "cube" else str(kind), size, COLOURS[colour], x=x, y=y,
                                 yaw=r.uniform(0, np.pi)))
        truth.append((f"{colour}_{_dim(shape)}_{shape}", (x, y)))
    return solids, truth


def _dim(shape: str) -> str:
    return "1D" if shape == "line" else "2D" if shape in ("rectangle", "circle", "triangle") else "3D"


def test_generalises_to_random_scenes_of_untuned_objects():
    scores = []
    for seed in range(10):
        solids, truth = random_scene(seed)
        _, views, bg = scene(*solids)
        p = perceive(views, bg)
        scores.append(score_scene(p.objects, [t for t, _ in truth], truth_positions=[xy for _, xy in truth],
                                  keys=[t.split("_", 1)[1] for t, _ in truth]))
    s = summarise(scores)
    assert s["detection_rate"] == 1.0, s
    assert s["naming_rate"] >= 0.95, s["by_key"]
    assert s["colour_rate"] >= 0.95, s["by_key"]


# -- annotation ------------------------------------------------------------------------------------

def test_knn_graph_joins_each_vertex_to_its_three_nearest():
    pts = [(0, 0), (1, 0), (0, 1), (5, 5), (6, 5), (10, 0)]
    edges = knn_edges(pts)
    for i in range(len(pts)):
        d = np.hypot(*(np.array(pts) - pts[i]).T)
        nearest = set(np.argsort(d)[1:4])
        assert all((min(i, j), max(i, j)) in edges for j in nearest)
    assert knn_edges([(0, 0), (1, 1)]) == [(0, 1)]
    assert knn_edges([(0, 0)]) == []


def test_annotation_variants(mixed):
    raw = {k: img.copy() for k, img in mixed.views.images.items()}    # as captured, before any drawing
    imgs = {v: mixed.annotated(v) for v in ANNOTATION_VARIANTS}
    assert all(np.array_equal(imgs["none"][k], raw[k]) for k in raw)
    for v in ("bb", "graph", "bb+graph"):
        for k in raw:
            assert imgs[v][k].shape == raw[k].shape and not np.array_equal(imgs[v][k], raw[k])
    # graph lines are white; boxes alone add no white pixels that were not there
    white = lambda im: int(np.all(im == 255, axis=-1).sum())
    assert white(imgs["graph"]["top"]) > white(raw["top"]) + 100
    # the graph joins box centres: the midpoint of an edge is drawn white
    o = mixed.objects
    (a, b) = knn_edges([x.top_centre for x in o])[0]
    mid = np.round((np.array(o[a].top_centre) + np.array(o[b].top_centre)) / 2).astype(int)
    assert np.all(imgs["graph"]["top"][mid[1], mid[0]] == 255)
    # bb+graph contains the box outline colours of bb
    assert np.array_equal(imgs["bb+graph"]["top"][o[0].top_box[1], o[0].top_box[0]], imgs["bb"]["top"][o[0].top_box[1], o[0].top_box[0]])
    # the captured images are never drawn on
    assert all(np.array_equal(raw[k], mixed.views.images[k]) for k in raw)


def test_variant_names():
    assert parse_variant("BB+Graph") == "bb+graph" and parse_variant("graph") == "graph" and parse_variant("None") == "none"
    with pytest.raises(ProbeplanError, match="unknown annotation"):
        parse_variant("boxes")


# -- scoring ---------------------------------------------------------------------------------------

def test_scoring_counts_misses_phantoms_and_wrong_names(mixed):
    truth = [(name, (x, y)) for *_, x, y, _, _, name in MIXED]
    ok = score_scene(mixed.objects, [t for t, _ in truth], truth_positions=[xy for _, xy in truth])
    assert ok.detection_ok and all(o.naming_ok and o.colour_ok for o in ok.objects)
    # drop one true object: the found one becomes a phantom; add a true object nobody found: a miss
    names = [t for t, _ in truth][1:] + ["gray_3D_sphere"]
    pos = [xy for _, xy in truth][1:] + [(0.4, 0.4)]
    s = score_scene(mixed.objects, names, truth_positions=pos)
    assert (s.missed, s.phantoms, s.detection_ok) == (1, 1, False)
    # a wrong shape counts against naming, a wrong colour only against colour
    names = [t for t, _ in truth]
    names[0] = "red_3D_cube"
    names[1] = "black_3D_cylinder"
    s = score_scene(mixed.objects, names, truth_positions=[xy for _, xy in truth])
    assert not s.objects[0].naming_ok and s.objects[0].colour_ok
    assert s.objects[1].naming_ok and not s.objects[1].colour_ok
    # without positions, the best agreement of names is used
    s = score_scene(mixed.objects, list(reversed([t for t, _ in truth])))
    assert s.detection_ok and all(o.naming_ok for o in s.objects)
    summary = summarise([ok, s])
    assert summary["scenes"] == 2 and summary["detection_rate"] == 1.0 and summary["naming_rate"] == 1.0
