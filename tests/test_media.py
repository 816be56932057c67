"""Probe media: the recording the lab keeps when asked, the animations, the push difference view and the
sensing plot decode with the expected frame counts and sizes; `probe --decide` prints the decision."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from probeplan.lab.simulator import MujocoLab, probe_spec
from probeplan.lab.spec import resolve_spec
from probeplan.media import object_box, save_probe_media
from probeplan.model import ProbeAction


@pytest.fixture(scope="module")
def push_record():
    """A push on a compressible sponge (paper_12), 12 frames recorded."""
    return probe_spec(resolve_spec("paper_12"), ProbeAction.PUSH, seed=0, frames=12)


def test_a_recording_has_the_frames_asked_for_at_half_size_and_in_time_order(push_record):
    frames = push_record.frames
    assert len(frames) == 12
    h, w = push_record.images["before"]["side"].shape[:2]
    for f in frames:
        assert list(f.images) == ["side"]              # a push is recorded from the side only
        assert f.images["side"].shape == (h // 2, w // 2, 3) and f.images["side"].dtype == np.uint8
    times = [f.time for f in frames]
    assert times == sorted(times) and times[-1] > 0.8 * push_record.sim_time_s
    assert {"approach", "deform", "recover"} <= {f.phase for f in frames}
    # the pad comes down during the probe: frames differ from one another
    assert np.abs(frames[0].images["side"].astype(int) - frames[len(frames) // 2].images["side"]).sum() > 0


def test_no_recording_unless_asked():
    assert MujocoLab().frames_per_probe == 0


def test_a_probe_without_a_recording_gets_no_animation(tmp_path):
    record = probe_spec(resolve_spec("paper_11"), ProbeAction.BEND, seed=0)
    assert record.frames == []
    media = save_probe_media(record, tmp_path)
    assert not any(k.startswith("animation") for k in media) and "sensing_plot" in media
    assert not list(tmp_path.glob("*.webp"))


def test_push_media_decode_with_expected_frames_and_sizes(push_record, tmp_path):
    media = save_probe_media(push_record, tmp_path, "pink_3D_cone")
    assert set(media) == {"animation_side", "difference", "sensing_plot"}
    with Image.open(media["animation_side"]) as anim:
        assert anim.format == "WEBP" and anim.n_frames == 12 and anim.size == (320, 240)
        anim.seek(11)
        assert np.asarray(anim.convert("RGB")).std() > 5          # a real picture, not a blank frame
    with Image.open(media["difference"]) as diff:
        assert diff.format == "PNG"
        x0, y0, x1, y1 = object_box(push_record, "side")
        # five panels of the zoomed box, each 240 pixels high under a label band
        assert diff.size[1] == 240 + 22 and diff.size[0] > 5 * 240 * (x1 - x0) / (y1 - y0) * 0.9
    with Image.open(media["sensing_plot"]) as plot:
        assert plot.format == "PNG" and plot.size == (700, 420)


def test_the_difference_box_is_the_object_not_the_whole_view(push_record):
    x0, y0, x1, y1 = object_box(push_record, "side")
    h, w = push_record.images["before"]["side"].shape[:2]
    assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h
    assert (x1 - x0) * (y1 - y0) < 0.6 * w * h                # zoomed in
    # it holds the object: the middle of its measured height at the station's centre, and its top corners
    cam, r = push_record.cameras["side"], push_record
    half = r.target.long_side / 2
    points = [[0, 0, r.table_height + r.target.height / 2], [-half, 0, r.table_height + r.target.height],
              [half, 0, r.table_height + r.target.height]]
    for u, v in cam.project(np.array(points, float)):
        assert x0 <= u <= x1 and y0 <= v <= y1
    # ... and the object is what differs there from the empty station
    before, empty = push_record.images["before"]["side"].astype(int), push_record.background["side"].astype(int)
    assert (np.abs(before - empty).sum(axis=2)[y0:y1, x0:x1] > 60).mean() > 0.1


def test_probe_decide_prints_the_decision_with_its_evidence_line(cli, tmp_path):
    code, out, err = cli("probe", "--object", "paper_06", "--decide", "--frames", "8", "-o", str(tmp_path))
    assert code == 0, err
    line = [l for l in out.splitlines() if l.startswith("decision:")]
    assert len(line) == 1
    assert "is_plastic" in line[0] and "by measured" in line[0] and "→ plastic" in line[0]
    data = json.loads((tmp_path / "probe.json").read_text())
    assert data["decision"]["property"] == "is_plastic" and data["decision"]["evidence_line"] in line[0]
    assert data["frames"] == 8
    for key in ("animation_side", "animation_top", "sensing_plot"):
        assert Path(data["media"][key]).is_file()
    with Image.open(data["media"]["animation_top"]) as anim:
        assert anim.n_frames == 8


def test_probe_decide_refuses_an_action_the_tree_cannot_decide_from(cli, tmp_path):
    code, out, err = cli("probe", "--object", "paper_06", "--decide", "--action", "push", "-o", str(tmp_path))
    assert code == 2 and "--decide" in err and len(err.strip().splitlines()) == 1


def test_the_evidence_writer_writes_exactly_the_files_it_promised(push_record, tmp_path):
    """The run's background writer answers with paths at once; after wait() those files, and only those, exist."""
    from probeplan.reasoner.reasoner import EvidenceWriter

    writer = EvidenceWriter()
    files = writer.save(push_record, tmp_path / "checks" / "pink_3D_cone")
    writer.close()
    promised = {p for views in files.images.values() for p in views.values()} | {files.sensing} | set(files.media.values())
    written = {p for p in (tmp_path / "checks" / "pink_3D_cone").iterdir()}
    assert promised == written and len(promised) == 6 + 1 + 3
    assert all(p.stat().st_size > 0 for p in written)


def test_the_evidence_writer_reports_a_failed_write(push_record, tmp_path):
    from probeplan.model import ProbeplanError
    from probeplan.reasoner.reasoner import EvidenceWriter

    blocker = tmp_path / "not_a_folder"
    blocker.write_text("a file where the probe's folder should go")
    writer = EvidenceWriter()
    writer.save(push_record, blocker / "pink_3D_cone")
    with pytest.raises((ProbeplanError, OSError)):
        writer.wait()
    writer.close()                              # the error is reported once; nothing is left pending
