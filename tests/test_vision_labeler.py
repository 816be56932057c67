"""The image+name label: a local ViT when configured, else the object's name.

The ViT is a tiny randomly initialised ``ViTForImageClassification`` with its
own ``id2label``, saved to a temporary directory and loaded through the same
code a user's real weights go through. Its top-1 class is checked against the
model's own logits, since random weights decide nothing meaningful.
"""

from __future__ import annotations

import json
import os
import sys

os.environ["HF_HUB_OFFLINE"] = "1"          # nothing may come from a hub
os.environ["TRANSFORMERS_OFFLINE"] = "1"

import numpy as np
import pytest

from probeplan.llm import labeler
from probeplan.model import ProbeplanError

IMG = np.zeros((4, 4, 3), np.uint8)
LABELS = {0: "cable, wire", 1: "rope", 2: "sponge", 3: "towel, cloth"}


@pytest.fixture(autouse=True)
def no_configured_vit(monkeypatch):
    for var in labeler.ENV_VARS:
        monkeypatch.delenv(var, raising=False)


def save_tiny_vit(path, seed: int = 0) -> None:
    torch = pytest.importorskip("torch")
    torch.set_num_threads(1)      # a tiny model: threads only add overhead on a shared machine
    from transformers import ViTConfig, ViTForImageClassification, ViTImageProcessor

    config = ViTConfig(image_size=32, patch_size=8, num_channels=3, hidden_size=16, num_hidden_layers=1,
                       num_attention_heads=2, intermediate_size=16, num_labels=len(LABELS),
                       id2label=dict(LABELS), label2id={v: k for k, v in LABELS.items()})
    torch.manual_seed(seed)
    ViTForImageClassification(config).save_pretrained(path)
    ViTImageProcessor(size={"height": 32, "width": 32}).save_pretrained(path)


@pytest.fixture(scope="module")
def vit_dir(tmp_path_factory):
    pytest.importorskip("transformers")
    path = tmp_path_factory.mktemp("vit") / "tiny-vit"
    save_tiny_vit(path)
    return path


def rgb(seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (48, 40, 3), dtype=np.uint8)


def reference_top1(path, image: np.ndarray) -> tuple[str, np.ndarray]:
    """The top-1 class computed here, straight from the model's logits."""
    import torch
    from PIL import Image
    from transformers import ViTForImageClassification, ViTImageProcessor

    model = ViTForImageClassification.from_pretrained(path, local_files_only=True).eval()
    proc = ViTImageProcessor.from_pretrained(path, local_files_only=True)
    with torch.no_grad():
        logits = model(**proc(images=Image.fromarray(image), return_tensors="pt")).logits[0]
    probs = torch.softmax(logits, -1).numpy()
    return LABELS[int(probs.argmax())].split(",")[0], probs


# -- no ViT configured ----------------------------------------------------------------------------

def test_without_weights_the_name_stands_in():
    assert labeler.configured_weights() is None and labeler.load_labeller() is None
    assert labeler.object_label(IMG, "black_1D_line") == ("black_1D_line", "name")


# -- a tiny random ViT through the real loading path ---------------------------------------------

def test_local_vit_labels_with_its_top1_class(vit_dir, monkeypatch):
    monkeypatch.setenv(labeler.ENV_VAR, str(vit_dir))
    seen = set()
    for seed in range(6):
        image = rgb(seed)
        expected, probs = reference_top1(vit_dir, image)
        assert labeler.object_label(image, "black_1D_line") == (expected, "vit")
        classes = labeler.load_labeller().classify(image, top=3)
        assert [c.label for c in classes][0] == expected
        assert [c.score for c in classes] == pytest.approx(sorted(probs, reverse=True)[:3], rel=1e-4)
        seen.add(expected)
    assert seen <= {"cable", "rope", "sponge", "towel"}       # synonyms after the first are dropped


def test_flag_beats_environment_and_old_variable_is_read(vit_dir, tmp_path, monkeypatch):
    monkeypatch.setenv(labeler.ENV_VAR, str(tmp_path / "elsewhere"))
    assert labeler.load_labeller(vit_dir).path == vit_dir.resolve()
    monkeypatch.delenv(labeler.ENV_VAR)
    monkeypatch.setenv("PROBEPLAN_VIT_MODEL", str(vit_dir))
    assert labeler.load_labeller().path == vit_dir.resolve()
    assert labeler.load_labeller().classify(rgb(0), top=99)[-1].score > 0      # top is capped at the classes
    assert len(labeler.load_labeller().classify(rgb(0), top=99)) == len(LABELS)


def test_image_name_probing_sends_the_vit_label(vit_dir, monkeypatch, tmp_path):
    from probeplan.llm import RecordingChat, ReplayChat, probe_property
    from probeplan.model import Property

    monkeypatch.setenv(labeler.ENV_VAR, str(vit_dir))
    image = rgb(3)
    expected, _ = reference_top1(vit_dir, image)
    src = tmp_path / "in.json"
    src.write_text(json.dumps({"format": "probeplan-cassette/1",
                               "responses": {"probe": ["2. Result\n - Property: 'is_bendable'"]}}))
    rec = RecordingChat(tmp_path / "out.json", ReplayChat(src))
    r = probe_property(rec, "image+name", {"before": image}, "black_1D_line")
    assert (r.property, r.label) == (Property.BENDABLE, expected)
    sent = json.loads((tmp_path / "out.json").read_text())["exchanges"][0]["messages"][-1]
    assert f"classifier says the object looks like: {expected}" in sent["text"]


def test_image_name_probing_shows_the_fallback_label(tmp_path):
    from probeplan.llm import RecordingChat, ReplayChat, probe_property
    from probeplan.model import Property

    src = tmp_path / "in.json"
    src.write_text(json.dumps({"format": "probeplan-cassette/1",
                               "responses": {"probe": ["2. Result\n - Property: 'is_bendable'"]}}))
    rec = RecordingChat(tmp_path / "out.json", ReplayChat(src))
    r = probe_property(rec, "image+name", {"before": IMG}, "black_1D_line")
    assert (r.property, r.label) == (Property.BENDABLE, "black_1D_line")
    sent = json.loads((tmp_path / "out.json").read_text())["exchanges"][0]["messages"][-1]
    assert "classifier says the object looks like: black_1D_line" in sent["text"] and sent["images"] == 1


# -- bad weights ----------------------------------------------------------------------------------

def test_configured_but_bad_weights_are_one_clear_error(monkeypatch, vit_dir, unloadable_weights):
    bad = unloadable_weights(vit_dir / "config.json", "grounding-dino")
    monkeypatch.setenv(labeler.ENV_VAR, str(bad.absent))
    with pytest.raises(ProbeplanError, match="ViT weights directory .* does not exist"):
        labeler.object_label(IMG, "black_1D_line")
    with pytest.raises(ProbeplanError, match="ViT weights path .* is not a directory"):
        labeler.load_labeller(bad.file)
    with pytest.raises(ProbeplanError, match=r"holds no ViT model \(no config.json\)"):
        labeler.load_labeller(bad.empty)
    with pytest.raises(ProbeplanError, match="holds a 'grounding-dino' model, not ViT"):
        labeler.load_labeller(bad.other)
    with pytest.raises(ProbeplanError, match="cannot load the ViT from") as e:
        labeler.load_labeller(bad.config_only)
    assert "\n" not in str(e.value)


def test_weights_without_transformers_say_how_to_install(monkeypatch, vit_dir):
    monkeypatch.setitem(sys.modules, "transformers", None)     # the import fails as if not installed
    labeler._load.cache_clear()
    try:
        with pytest.raises(ProbeplanError, match=r"pip install 'probeplan\[vision\]'"):
            labeler.load_labeller(vit_dir)
    finally:
        labeler._load.cache_clear()


# -- the label command ----------------------------------------------------------------------------

def test_label_command(vit_dir, tmp_path, cli):
    from PIL import Image

    path = tmp_path / "obj.png"
    Image.fromarray(rgb(1)).save(path)
    expected, _ = reference_top1(vit_dir, rgb(1))
    code, out, _ = cli("label", str(path), "--vit-weights", str(vit_dir), "--top", "2", "--json")
    d = json.loads(out)
    assert code == 0 and d["label"] == expected and d["source"] == "vit" and len(d["classes"]) == 2
    code, out, _ = cli("label", str(path), "--name", "red_3D_cuboid", "--json")
    assert code == 0 and json.loads(out) == {"label": "red_3D_cuboid", "source": "name", "weights": None, "classes": []}
    code, _, err = cli("label", str(path), "--vit-weights", str(tmp_path / "nope"))
    assert code == 2 and err.strip().splitlines() == [
        f"probeplan: error: ViT weights directory {tmp_path / 'nope'} does not exist"]
    (tmp_path / "bad.png").write_text("not an image")
    code, _, err = cli("label", str(tmp_path / "bad.png"), "--name", "x")
    assert code == 2 and err.strip() == f"probeplan: error: {tmp_path / 'bad.png'} is not an image"
