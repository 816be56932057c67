"""The per-pixel arithmetic on channel planes gives the very numbers of the plain per-pixel formulas (it is only
faster): the empty-table comparison shared by perception and the station, and the prober's colour measures."""

from __future__ import annotations

import numpy as np
import pytest

from probeplan.lab.simulator import MujocoLab, instance_scene
from probeplan.reasoner.probing import features
from probeplan.segmentation import channel_planes, difference


@pytest.fixture(scope="module")
def views():
    lab = MujocoLab()
    try:
        lab.setup(instance_scene(9), seed=2)          # a clear film, shadows, black and white objects
        return lab.capture(), lab.capture_background()
    finally:
        lab.close()


def _reference_difference(image, background):
    I = image.astype(np.float32) + 1.0
    B = background.astype(np.float32) + 1.0
    bb = (B * B).sum(-1)
    k = (I * B).sum(-1) / bb
    g = float(np.median(k))
    if 0.5 < g < 2.0:
        k = k / g
        I = I / g
    return k, np.linalg.norm(I - k[..., None] * B, axis=-1) / np.sqrt(bb), np.linalg.norm(I - B, axis=-1) / 255.0


@pytest.mark.parametrize("view", ["top", "side"])
def test_the_empty_table_comparison_is_the_plain_formula_bit_for_bit(views, view):
    scene, empty = views
    d = difference(scene.images[view], empty.images[view])
    k, r, delta = _reference_difference(scene.images[view], empty.images[view])
    assert np.array_equal(d.gain, k) and np.array_equal(d.residual, r) and np.array_equal(d.delta, delta)
    # and not trivially: the scene differs from the empty table somewhere
    assert d.residual.max() > 0.1


@pytest.mark.parametrize("view", ["top", "side"])
def test_the_probers_colour_measures_are_the_plain_formulas_bit_for_bit(views, view):
    image, empty = views[0].images[view], views[1].images[view]
    f = image.astype(np.float32) + 4.0
    chroma = f / f.sum(-1, keepdims=True)
    assert np.array_equal(features._chromaticity(image).transpose(1, 2, 0), chroma)
    table = np.median(chroma[::7, ::7].reshape(-1, 3), axis=0).astype(np.float32)
    d = chroma - table
    assert np.array_equal(features._distance(features._chromaticity(image), table),
                          np.sqrt(np.einsum("...c,...c->...", d, d)))
    a, b = image.astype(np.float32), empty.astype(np.float32)
    e = a - b
    assert np.array_equal(features._distance(channel_planes(image), channel_planes(empty)),
                          np.sqrt(np.einsum("...c,...c->...", e, e)))
