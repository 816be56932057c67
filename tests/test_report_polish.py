"""Report details: labels that never overlap, a numbered plan table, files as links, rules quoted."""

from __future__ import annotations

import random
import re

import numpy as np

from probeplan.model import active_constraints, Property, SceneObject
from probeplan.reasoner.perception.annotate import draw, place_labels


def _overlap(a, b):
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def test_labels_never_overlap_and_stay_in_the_image():
    rng = random.Random(3)
    for _ in range(50):
        boxes = []
        for _ in range(rng.randint(2, 9)):               # crowded scenes: boxes on top of each other
            x, y = rng.randint(0, 560), rng.randint(0, 420)
            boxes.append((x, y, x + rng.randint(20, 80), y + rng.randint(20, 60)))
        sizes = [(rng.randint(90, 160), 17) for _ in boxes]
        spots = place_labels(boxes, sizes, 640, 480)
        for i, (x, y, w, h) in enumerate(spots):
            assert (w, h) == sizes[i] and 0 <= x and x + w <= 640 and 0 <= y and y + h <= 480
        for i in range(len(spots)):
            for j in range(i):
                assert not _overlap(spots[i], spots[j]), (boxes, spots)


def test_a_free_label_sits_right_above_its_box():
    assert place_labels([(100, 100, 150, 140)], [(80, 17)], 640, 480) == [(100, 83, 80, 17)]
    # at the top edge it goes below the box instead
    assert place_labels([(100, 0, 150, 40)], [(80, 17)], 640, 480) == [(100, 40, 80, 17)]


def test_drawn_labels_of_overlapping_boxes_are_all_readable():
    img = np.full((480, 640, 3), 120, np.uint8)
    boxes = [(100, 200, 160, 260), (105, 205, 165, 265), (110, 195, 170, 255)]
    out = draw(img, boxes, ["white_3D_cuboid", "yellow_3D_cuboid", "brown_3D_cylinder"], "bb")
    # each label's colour band is drawn somewhere: three distinct filled label rectangles
    colours = [(255, 64, 64), (64, 160, 255), (255, 200, 0)]
    for c in colours:
        assert (np.all(out == np.array(c, np.uint8), axis=2)).sum() > 300


def test_the_report_numbers_the_plan_quotes_rules_and_links_files(tmp_path):
    from test_report import _run

    from probeplan.report import write_reports

    run = _run(tmp_path)
    _, dropped = active_constraints([SceneObject("red_3D_cuboid", {Property.RIGID})])
    run["warnings"] = dropped
    paths = write_reports(run, tmp_path)
    html = paths["report_html"].read_text()
    assert "<th>step</th><th>action</th><th>object</th>" in html
    assert re.search(r"<td>1</td><td><code>pick</code></td><td><code>red_3D_cuboid</code></td>", html)
    assert re.search(r"<td>4</td><td><code>place</code></td><td><code>gray_1D_line</code></td>", html)
    assert "“Every foldable object is folded before it is placed in the bin.”" in html
    for k, path in run["files"].items():
        if k.startswith("round_"):                   # each round's script is in the plan section instead
            continue
        rel = path.removeprefix(str(tmp_path) + "/")
        assert f'<a href="{rel}">{rel}</a>' in html, k
    md = paths["report_md"].read_text()
    assert "| 1 | `pick` | `red_3D_cuboid` |" in md


def test_link_markup_never_makes_a_scripted_or_external_link():
    from probeplan.report.blocks import _inline

    assert _inline("[x](javascript:alert(1))") == "[x](javascript:alert(1))"
    assert "<a " not in _inline("[x](https://example.com)")
    assert _inline('[a"b](plan/plan.py)') == '<a href="plan/plan.py">a&quot;b</a>'


def test_a_probe_recording_is_inlined_as_webp_and_a_disguised_file_is_not(tmp_path, capsys):
    from PIL import Image
    from test_report import _run

    from probeplan.report import write_reports

    run = _run(tmp_path)
    probed = next(o for o in run["objects"] if o["source"] == "probed")
    anim = tmp_path / "probes" / probed["name"] / "animation_side.webp"
    frames = [Image.new("RGB", (32, 24), (40 * k, 0, 0)) for k in range(3)]
    frames[0].save(anim, format="WEBP", save_all=True, append_images=frames[1:], duration=100)
    fake = tmp_path / "probes" / probed["name"] / "sensing.png"
    fake.write_text("<svg onload=alert(1)>")                           # not an image at all
    probed["evidence"]["media"] = {"animation_side": str(anim), "sensing_plot": str(fake)}
    html = write_reports(run, tmp_path)["report_html"].read_text()
    srcs = re.findall(r'src="([^"]*)"', html)
    assert sum(s.startswith("data:image/webp;base64,") for s in srcs) == 1
    assert "onload" not in html.replace("&lt;svg onload", "")
    assert "not a PNG or WebP file" in capsys.readouterr().err
