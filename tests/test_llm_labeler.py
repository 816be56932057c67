"""The image+name label: a local ViT when configured, else the object's name."""

import sys
import types

import numpy as np

from probeplan.llm import labeler

IMG = np.zeros((4, 4, 3), np.uint8)


def test_without_weights_the_name_stands_in(monkeypatch, tmp_path):
    monkeypatch.delenv(labeler.ENV_VAR, raising=False)
    assert labeler.object_label(IMG, "black_1D_line") == ("black_1D_line", "name")
    monkeypatch.setenv(labeler.ENV_VAR, str(tmp_path / "absent"))
    assert labeler.object_label(IMG, "black_1D_line") == ("black_1D_line", "name")


def test_with_local_weights_the_classifier_labels_the_image(monkeypatch, tmp_path):
    seen = {}

    def pipeline(task, model, local_files_only):
        seen.update(task=task, model=model, local=local_files_only)
        return lambda image: [{"label": "cable, wire", "score": 0.9}, {"label": "rope", "score": 0.1}]

    monkeypatch.setitem(sys.modules, "transformers", types.SimpleNamespace(pipeline=pipeline))
    monkeypatch.setenv(labeler.ENV_VAR, str(tmp_path))
    labeler._classifier.cache_clear()
    assert labeler.object_label(IMG, "black_1D_line") == ("cable", "vit")
    assert seen == {"task": "image-classification", "model": str(tmp_path), "local": True}
    labeler._classifier.cache_clear()


def test_without_transformers_the_name_stands_in(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "transformers", None)     # import fails
    monkeypatch.setenv(labeler.ENV_VAR, str(tmp_path))
    labeler._classifier.cache_clear()
    assert labeler.object_label(IMG, "red_3D_cuboid") == ("red_3D_cuboid", "name")
    labeler._classifier.cache_clear()


def test_image_name_probing_shows_the_fallback_label(monkeypatch, tmp_path):
    import json

    from probeplan.llm import RecordingChat, ReplayChat, probe_property
    from probeplan.model import Property

    monkeypatch.delenv(labeler.ENV_VAR, raising=False)
    src = tmp_path / "in.json"
    src.write_text(json.dumps({"format": "probeplan-cassette/1",
                               "responses": {"probe": ["2. Result\n - Property: 'is_bendable'"]}}))
    rec = RecordingChat(tmp_path / "out.json", ReplayChat(src))
    r = probe_property(rec, "image+name", {"before": IMG}, "black_1D_line")
    assert (r.property, r.label) == (Property.BENDABLE, "black_1D_line")
    sent = json.loads((tmp_path / "out.json").read_text())["exchanges"][0]["messages"][-1]
    assert "classifier says the object looks like: black_1D_line" in sent["text"] and sent["images"] == 1
