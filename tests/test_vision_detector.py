"""Grounding DINO: local loading, box decoding, and the detector path into perception.

The model is a tiny randomly initialised Grounding DINO (a few thousand weights)
with a tokenizer built from a hand-written vocabulary, saved to a temporary
directory and loaded through the same code a user's real weights go through.
Random weights make the boxes' content meaningless, so the tests check the
contract (well-formed pixel boxes, thresholds, order) and the decoding math on
outputs whose values are known.
"""

from __future__ import annotations

import json
import os

os.environ["HF_HUB_OFFLINE"] = "1"          # nothing may come from a hub
os.environ["TRANSFORMERS_OFFLINE"] = "1"

import numpy as np
import pytest

torch = pytest.importorskip("torch")
transformers = pytest.importorskip("transformers")
torch.set_num_threads(1)      # tiny models: threads only add overhead on a shared machine

from probeplan.model import ProbeplanError
from probeplan.reasoner.perception import PerceptionParams, detect, perceive
from probeplan.reasoner.perception import grounding_dino as gd
from probeplan.reasoner.perception.detectors import (
    ClassicalDetector, GroundingDinoDetector, detect_in_boxes, detectors, keep_boxes, resolve_detector)
from probeplan.reasoner.perception.synthetic import SyntheticScene, default_cameras, make_solid

VOCAB = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", ".", "object", "toy", "a"]
NUM_QUERIES = 12
MAX_TEXT = 32


def save_tiny_grounding_dino(path) -> None:
    """A tiny random Grounding DINO with its processor, as ``save_pretrained`` lays real weights out."""
    from transformers import (BertConfig, BertTokenizer, GroundingDinoConfig, GroundingDinoForObjectDetection,
                              GroundingDinoImageProcessor, GroundingDinoProcessor, SwinConfig)

    from probeplan.local_models import quiet_transformers

    quiet_transformers()      # as loading does: no backend notices or progress bars in the test output

    path.mkdir(parents=True, exist_ok=True)
    vocab = path / "vocab.txt"
    vocab.write_text("\n".join(VOCAB) + "\n")
    tokenizer = BertTokenizer(str(vocab))
    images = GroundingDinoImageProcessor(size={"shortest_edge": 64, "longest_edge": 96})
    backbone = SwinConfig(image_size=64, patch_size=4, embed_dim=8, depths=[1, 1, 1], num_heads=[1, 1, 1],
                          window_size=4, out_features=["stage2", "stage3"])
    text = BertConfig(vocab_size=len(VOCAB), hidden_size=16, num_hidden_layers=1, num_attention_heads=1,
                      intermediate_size=16, max_position_embeddings=64)
    # d_model: a multiple of 32 (group norms); two attention heads and two decoder layers are the least
    # the architecture builds with.
    config = GroundingDinoConfig(
        backbone_config=backbone, text_config=text, num_queries=NUM_QUERIES, encoder_layers=1, decoder_layers=2,
        d_model=32, encoder_ffn_dim=32, decoder_ffn_dim=32, encoder_attention_heads=2, decoder_attention_heads=2,
        num_feature_levels=2, encoder_n_points=1, decoder_n_points=1, max_text_len=MAX_TEXT)
    torch.manual_seed(0)
    GroundingDinoForObjectDetection(config).save_pretrained(path)
    GroundingDinoProcessor(image_processor=images, tokenizer=tokenizer).save_pretrained(path)
    vocab.unlink()     # the saved tokenizer files must be enough on their own


@pytest.fixture(scope="module")
def tiny_dir(tmp_path_factory):
    path = tmp_path_factory.mktemp("gdino") / "tiny-grounding-dino"
    save_tiny_grounding_dino(path)
    return path


@pytest.fixture(scope="module")
def scene():
    s = SyntheticScene(default_cameras(320, 240), [
        make_solid("box", (0.08, 0.06, 0.05), (0.8, 0.1, 0.1), x=-0.2, y=0.0),
        make_solid("cylinder", (0.06, 0.08), (0.1, 0.2, 0.8), x=0.0, y=0.05),
        make_solid("sheet", (0.1, 0.08, 0.004), (0.9, 0.8, 0.1), x=0.2, y=-0.05),
    ])
    return s.render(), s.render(empty=True)


# -- the prompt and the parameters ----------------------------------------------------------------

def test_prompt_is_generic_object_words():
    assert gd.GroundingDinoParams().prompt == "object ."
    assert gd.GroundingDinoParams(words=("Object", " toy ")).prompt == "object . toy ."
    for bad in [dict(words=()), dict(words=("a.b",)), dict(words=(" ",)), dict(box_threshold=1.0),
                dict(text_threshold=-0.1), dict(nms_iou=0.0), dict(max_boxes=0)]:
        with pytest.raises(ProbeplanError):
            gd.GroundingDinoParams(**bad)


# -- decoding known outputs -----------------------------------------------------------------------

def _outputs(queries: list[tuple[tuple[float, float, float, float], float]]):
    """Model outputs whose boxes (cx, cy, w, h; relative) and 'object' token logits are given."""
    from transformers.models.grounding_dino.modeling_grounding_dino import GroundingDinoObjectDetectionOutput

    input_ids = torch.tensor([[2, 6, 5, 3]])           # [CLS] object . [SEP]
    logits = torch.full((1, len(queries), MAX_TEXT), float("-inf"))
    logits[0, :, :4] = -10.0                           # the special tokens and the full stop score ~0
    for q, (_, logit) in enumerate(queries):
        logits[0, q, 1] = logit
    boxes = torch.tensor([[b for b, _ in queries]], dtype=torch.float32)
    return GroundingDinoObjectDetectionOutput(logits=logits, pred_boxes=boxes, input_ids=input_ids), input_ids


QUERIES = [
    ((0.50, 0.50, 0.50, 0.50), 2.0),     # (50, 25, 150, 75) on a 200 × 100 image
    ((0.52, 0.51, 0.50, 0.50), 1.0),     # nearly the same box, weaker: suppressed
    ((0.95, 0.10, 0.20, 0.40), 3.0),     # crosses the right and top edges: clipped to (170, 0, 200, 30)
    ((0.30, 0.30, 0.10, 0.10), -3.0),    # score 0.047: under the threshold
    ((0.70, 0.70, 0.001, 0.20), 4.0),    # 0.2 px wide (139.9 to 140.1): degenerate
    ((0.20, 0.80, 0.10, 0.10), 0.5),     # (30, 75, 50, 85)
]


def sigmoid(x: float) -> float:
    return 1.0 / (1.0 + np.exp(-x))


def test_decode_gives_exact_pixel_boxes_best_first(tiny_dir):
    _, processor = gd.load(tiny_dir)
    outputs, ids = _outputs(QUERIES)
    found = gd.decode(processor, outputs, ids, (100, 200), gd.GroundingDinoParams(box_threshold=0.3))
    assert [(b.x0, b.y0, b.x1, b.y1) for b in found] == [
        pytest.approx((170.0, 0.0, 200.0, 30.0)), pytest.approx((50.0, 25.0, 150.0, 75.0)),
        pytest.approx((30.0, 75.0, 50.0, 85.0), abs=1e-4)]
    assert [b.score for b in found] == pytest.approx([sigmoid(3.0), sigmoid(2.0), sigmoid(0.5)], rel=1e-5)
    assert [b.label for b in found] == ["object"] * 3
    assert [b.pixel_box for b in found] == [(170, 0, 200, 30), (50, 25, 150, 75), (30, 75, 50, 85)]


def test_decode_thresholds_limits_and_suppression(tiny_dir):
    _, processor = gd.load(tiny_dir)
    outputs, ids = _outputs(QUERIES)
    decode = lambda **kw: gd.decode(processor, outputs, ids, (100, 200), gd.GroundingDinoParams(**kw))
    assert [b.pixel_box for b in decode(box_threshold=0.9)] == [(170, 0, 200, 30)]
    assert len(decode(box_threshold=0.3, max_boxes=2)) == 2
    # With suppression off (IoU 1.0) the near-duplicate comes back, between its stronger twin and the rest.
    kept = decode(box_threshold=0.3, nms_iou=1.0)
    assert [round(b.score, 3) for b in kept] == [round(sigmoid(x), 3) for x in (3.0, 2.0, 1.0, 0.5)]
    # A text threshold above every phrase token's score leaves the boxes but no words to name them.
    assert [b.label for b in decode(box_threshold=0.3, text_threshold=0.99)] == ["", "", ""]
    # min_box_px lets the sliver through when lowered below its width.
    assert (139, 60, 141, 80) in [b.pixel_box for b in decode(box_threshold=0.3, min_box_px=0.1)]


def test_pixel_box_covers_the_continuous_box():
    b = gd.BoxDetection(10.2, 5.7, 20.1, 9.0, 0.5, "object")
    assert b.pixel_box == (10, 5, 21, 9)
    assert b.iou(b) == 1.0 and b.iou(gd.BoxDetection(30, 30, 40, 40, 0.5, "")) == 0.0
    assert b.to_dict()["pixel_box"] == [10, 5, 21, 9]


# -- the tiny model end to end --------------------------------------------------------------------

def test_tiny_model_loads_from_disk_and_finds_wellformed_boxes(tiny_dir, scene):
    views, _ = scene
    model = gd.GroundingDino(tiny_dir, gd.GroundingDinoParams(box_threshold=0.0, nms_iou=1.0))
    assert model.model.config.num_queries == NUM_QUERIES and model.path == tiny_dir.resolve()
    img = views.top
    h, w = img.shape[:2]
    boxes = model.find(img)
    assert 1 <= len(boxes) <= NUM_QUERIES
    for b in boxes:
        assert 0 <= b.x0 < b.x1 <= w and 0 <= b.y0 < b.y1 <= h
        x0, y0, x1, y1 = b.pixel_box
        assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h
        assert 0.0 < b.score <= 1.0
    scores = [b.score for b in boxes]
    assert scores == sorted(scores, reverse=True)
    # A higher threshold keeps exactly the boxes scoring above it, in the same order.
    cut = scores[len(scores) // 2]
    higher = gd.GroundingDino(tiny_dir, gd.GroundingDinoParams(box_threshold=cut, nms_iou=1.0)).find(img)
    assert [b.score for b in higher] == pytest.approx([s for s in scores if s > cut])
    # Suppression leaves no two boxes overlapping more than the IoU limit.
    nms = gd.GroundingDino(tiny_dir, gd.GroundingDinoParams(box_threshold=0.0, nms_iou=0.3)).find(img)
    assert all(a.iou(b) <= 0.3 for i, a in enumerate(nms) for b in nms[i + 1:])


def test_weights_come_from_the_environment(tiny_dir, monkeypatch):
    monkeypatch.setenv(gd.ENV_VAR, str(tiny_dir))
    assert gd.GroundingDino().path == tiny_dir.resolve()
    det = resolve_detector("grounding-dino", box_threshold=0.2)
    assert isinstance(det, GroundingDinoDetector) and det.model.params.box_threshold == 0.2


def test_perceive_with_grounding_dino_gives_objects_in_both_views(tiny_dir, scene):
    views, background = scene
    det = resolve_detector("grounding-dino", weights=tiny_dir, box_threshold=0.0)
    found = perceive(views, background, detector=det)
    assert set(det.last_boxes) == {"top", "side"}
    # Random weights, but seeded: some of their boxes fall on objects (so the checks below bite).
    assert found.objects
    assert all(b.score > 0.0 for bs in det.last_boxes.values() for b in bs)
    for o in found.objects:
        x0, y0, x1, y1 = o.top_box
        assert 0 <= x0 < x1 <= views.top.shape[1] and 0 <= y0 < y1 <= views.top.shape[0]
        # Every object lies inside some (padded) box of the top view: nothing outside them is an object.
        assert any(x0 >= b.pixel_box[0] - 4 and y0 >= b.pixel_box[1] - 4 and x1 <= b.pixel_box[2] + 4
                   and y1 <= b.pixel_box[3] + 4 for b in det.last_boxes["top"])
    assert [o.index for o in found.objects] == list(range(1, len(found.objects) + 1))


# -- boxes into the measuring path ----------------------------------------------------------------

def test_boxes_decide_which_objects_exist_and_the_classical_path_measures_them(scene):
    views, background = scene
    params = PerceptionParams()
    classical = detect(views, background, params)
    assert len(classical) == 3
    box = lambda o, view: gd.BoxDetection(*o.box(view), 0.9, "object")
    kept = [classical[0], classical[2]]
    gated = detect_in_boxes(views, background, {"top": [box(o, "top") for o in kept],
                                                "side": [box(o, "side") for o in classical]}, params)
    assert [o.name for o in gated] == [o.name for o in kept]
    for g, c in zip(gated, kept):
        assert g.top_box == c.top_box and g.side_box == c.side_box
        assert g.position == pytest.approx(c.position) and g.height == pytest.approx(c.height)
    # No side box: the side view is all table, so nothing has a height; gating only the top keeps them.
    flat = detect_in_boxes(views, background, {"top": [box(o, "top") for o in kept], "side": []}, params)
    assert [o.side_box for o in flat] == [None, None] and all(o.height == 0.0 for o in flat)
    top_only = detect_in_boxes(views, background, {"top": [box(o, "top") for o in kept]}, params,
                               views_to_gate=("top",))
    assert [o.height for o in top_only] == pytest.approx([c.height for c in kept])
    # No box at all: no object.
    assert detect_in_boxes(views, background, {"top": [], "side": []}, params) == []


def test_keep_boxes_pads_and_clips():
    img = np.full((10, 12, 3), 200, np.uint8)
    empty = np.zeros_like(img)
    out = keep_boxes(img, empty, [(0, 0, 2, 2), (10, 8, 12, 10)], pad=1)
    kept = out[..., 0] == 200
    assert kept[:3, :3].all() and not kept[3, 3] and kept[7:, 9:].all() and kept.sum() == 9 + 9
    with pytest.raises(ProbeplanError, match="differ in size"):
        keep_boxes(img, empty[:5], [], pad=0)


def test_detector_registry():
    assert detectors.names() == ["classical", "grounding-dino"]
    assert isinstance(resolve_detector(None), ClassicalDetector)
    assert isinstance(resolve_detector("classical", weights=None), ClassicalDetector)
    with pytest.raises(ProbeplanError, match="takes no options"):
        resolve_detector("classical", weights="/somewhere")
    with pytest.raises(ProbeplanError, match="unknown detector 'yolo'"):
        resolve_detector("yolo")


# -- bad weights ----------------------------------------------------------------------------------

def test_bad_weights_are_one_clear_error(monkeypatch, tiny_dir, unloadable_weights):
    monkeypatch.delenv(gd.ENV_VAR, raising=False)
    with pytest.raises(ProbeplanError, match=r"--detector-weights DIR or set PROBEPLAN_GDINO"):
        gd.weights_dir(None)
    bad = unloadable_weights(tiny_dir / "config.json", "vit")
    with pytest.raises(ProbeplanError, match="does not exist"):
        gd.weights_dir(bad.absent)
    with pytest.raises(ProbeplanError, match="is not a directory"):
        gd.weights_dir(bad.file)
    with pytest.raises(ProbeplanError, match=r"holds no Grounding DINO model \(no config.json\)"):
        gd.weights_dir(bad.empty)
    with pytest.raises(ProbeplanError, match="holds a 'vit' model, not Grounding DINO"):
        gd.weights_dir(bad.other)
    with pytest.raises(ProbeplanError, match="cannot load Grounding DINO from") as e:
        gd.GroundingDino(bad.config_only)
    assert "\n" not in str(e.value)


def test_cli_bad_weights_exit_nonzero_with_one_line(tmp_path, cli):
    code, _, err = cli("detect", "--views", str(tmp_path), "--detector", "grounding-dino",
                       "--detector-weights", str(tmp_path / "nope"))
    assert code == 2
    assert err.strip().splitlines() == [f"probeplan: error: Grounding DINO weights directory {tmp_path / 'nope'} "
                                        "does not exist"]


# -- the detect command ---------------------------------------------------------------------------

def write_capture(directory, views, background) -> None:
    """A capture laid out as ``probeplan scene`` writes one."""
    from PIL import Image

    directory.mkdir(parents=True, exist_ok=True)
    for v in ("top", "side"):
        Image.fromarray(views.images[v]).save(directory / f"{v}.png")
        Image.fromarray(background.images[v]).save(directory / f"background_{v}.png")
    cams = {v: {"width": c.width, "height": c.height, "K": [list(r) for r in c.K],
                "world_to_camera": [list(r) for r in c.world_to_camera]} for v, c in views.cameras.items()}
    (directory / "scene.json").write_text(json.dumps({"cameras": cams, "table_height": views.table_height}))


def test_detect_command_json_contract(tmp_path, scene, tiny_dir, cli):
    views, background = scene
    write_capture(tmp_path / "cap", views, background)
    code, out, _ = cli("detect", "--views", str(tmp_path / "cap"), "--out", str(tmp_path / "out"), "--json")
    d = json.loads(out)
    expected = [o.name for o in perceive(views, background).objects]
    assert code == 0 and d["detector"] == "classical" and d["weights"] is None and d["boxes"] is None
    assert [o["name"] for o in d["objects"]] == expected
    assert set(d["images"]) == {"top", "side"} and (tmp_path / "out" / "annotated_top.png").is_file()
    assert json.loads((tmp_path / "out" / "detection.json").read_text())["objects"] == d["objects"]

    code, out, _ = cli("detect", "--views", str(tmp_path / "cap"), "--detector", "grounding-dino",
                       "--detector-weights", str(tiny_dir), "--box-threshold", "0.5", "--prompt-words", "object,toy",
                       "--json")
    d = json.loads(out)
    assert code == 0 and d["detector"] == "grounding-dino" and d["weights"] == str(tiny_dir.resolve())
    assert set(d["boxes"]) == {"top", "side"}
    assert all(b["score"] > 0.5 for bs in d["boxes"].values() for b in bs)


def test_detect_command_bad_input(tmp_path, tiny_dir, cli):
    code, _, err = cli("detect", "--views", str(tmp_path))
    assert code == 2 and err.strip() == f"probeplan: error: {tmp_path} holds no scene.json (write one with: " \
                                        "probeplan scene --out DIR)"
    code, _, err = cli("detect", "--views", str(tmp_path), "--detector", "grounding-dino",
                       "--detector-weights", str(tiny_dir), "--box-threshold", "1.5")
    assert code == 2 and err.strip() == "probeplan: error: box threshold must be in [0, 1), got 1.5"
    code, _, err = cli("detect", "--views", str(tmp_path), "--detector-weights", str(tiny_dir))
    assert code == 2 and err.strip() == "probeplan: error: the classical detector takes no options (given: weights)"
