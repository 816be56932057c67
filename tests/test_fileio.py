"""Atomic file writes and image files: what every stage that writes output relies on."""

from __future__ import annotations

import numpy as np
import pytest

from probeplan.fileio import write_atomically
from probeplan.images import save_png
from probeplan.model import ProbeplanError


def test_write_replaces_the_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "deep" / "out.json"
    write_atomically(path, "first\n")
    write_atomically(path, "second “quoted”\n")
    assert path.read_text(encoding="utf-8") == "second “quoted”\n"
    assert [p.name for p in path.parent.iterdir()] == ["out.json"]


def test_a_failed_write_keeps_the_old_file(tmp_path):
    path = tmp_path / "kb.json"
    path.write_text("old\n")
    with pytest.raises(TypeError):
        write_atomically(path, None)                  # fails while writing, after the temporary was made
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["kb.json"]


def test_png_round_trip_keeps_the_pixels_and_drops_alpha(tmp_path):
    import cv2

    rgba = np.zeros((8, 10, 4), np.uint8)
    rgba[..., 0], rgba[2:5, 3:7, 1], rgba[..., 3] = 200, 90, 17
    path = save_png(tmp_path / "views" / "top.png", rgba)
    back = cv2.cvtColor(cv2.imread(str(path)), cv2.COLOR_BGR2RGB)
    assert back.shape == (8, 10, 3) and np.array_equal(back, rgba[..., :3])


def test_unwritable_image_is_one_clear_error(tmp_path):
    with pytest.raises(ProbeplanError, match="cannot write image"):
        save_png(tmp_path / "top.unknown-extension", np.zeros((4, 4, 3), np.uint8))
