"""Foreground against the empty table: which pixels of a view belong to objects (perception and the lab's
probing station share this).

Each pixel ``I`` is compared with the same pixel ``B`` of the empty-table image
as ``I ≈ k·B + r``: ``k`` is the best brightness gain (least squares) and ``r``
the part a gain cannot explain. A shadow only darkens the table, so it has a
small residual and ``0 < k < 1``; an object changes the colour (large residual),
or darkens far more than a shadow does (black objects), or brightens the table
(white and transparent objects). Transparent objects change the table only a
little, which is why the thresholds are low and the mask is cleaned by
morphology and a minimum metric area rather than by a high threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .model import ProbeplanError


@dataclass(frozen=True)
class SegmentParams:
    # Measured on the lab's renders: shadows are pure darkenings (residual ≤ 0.004, k ≥ 0.55).
    # A real camera's noise needs these raised; `probeplan` documents how they were set.
    residual: float = 0.035      # |I − kB| / |B| above this: the colour changed, not just the light
    darker: float = 0.35         # k below this: darker than any shadow
    brighter: float = 1.06       # k above this: brighter than the table
    close_px: int = 3            # closing kernel (joins the rim of faint objects)


@dataclass
class Difference:
    """Per-pixel comparison of a view with its empty-table image."""

    gain: np.ndarray       # k, H × W
    residual: np.ndarray   # |I − kB| / |B|, H × W
    delta: np.ndarray      # |I − B| / 255, H × W (plain colour distance)

    def foreground(self, p: SegmentParams = SegmentParams()) -> np.ndarray:
        changed = self.residual > p.residual      # a shadow only scales the table: it never gets here
        darker = self.gain < p.darker
        brighter = self.gain > p.brighter
        fg = changed | darker | brighter
        fg &= self.delta > 0.03          # never call an unchanged pixel an object
        fg = fg.astype(np.uint8)
        if p.close_px > 1:
            k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (p.close_px, p.close_px))
            fg = cv2.morphologyEx(fg, cv2.MORPH_CLOSE, k)
        return fg.astype(bool)


def channel_planes(image: np.ndarray, offset: float = 0.0) -> np.ndarray:
    """An H × W × 3 image as contiguous float32 channel planes (3 × H × W), plus ``offset``.

    Per-pixel arithmetic over the three channels is done on these planes, the sums written out in the
    order a reduction adds them: the same numbers, several times faster than reducing a last axis of 3.
    """
    return image.transpose(2, 0, 1).astype(np.float32, order="C") + np.float32(offset)


def difference(image: np.ndarray, background: np.ndarray) -> Difference:
    """Compare ``image`` with ``background`` (both H × W × 3 uint8, same camera)."""
    if image.shape != background.shape:
        raise ProbeplanError(f"image {image.shape} and empty-table image {background.shape} differ in size")
    I, B = channel_planes(image, 1.0), channel_planes(background, 1.0)
    bb = B[0] * B[0] + B[1] * B[1] + B[2] * B[2]
    k = (I[0] * B[0] + I[1] * B[1] + I[2] * B[2]) / bb
    # A global exposure change between the two captures would look like one big shadow or glare:
    # divide it out using the bulk of the image, which is table.
    g = float(np.median(k))
    if 0.5 < g < 2.0:
        k = k / g
        I = I / g
    e0, e1, e2 = I[0] - k * B[0], I[1] - k * B[1], I[2] - k * B[2]
    r = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2) / np.sqrt(bb)
    d0, d1, d2 = I[0] - B[0], I[1] - B[1], I[2] - B[2]
    delta = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2) / 255.0
    return Difference(k, r, delta)


def components(mask: np.ndarray, min_area_px: int) -> list[np.ndarray]:
    """Connected components of ``mask`` with at least ``min_area_px`` pixels, largest first."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    out = [labels == i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= min_area_px]
    return sorted(out, key=lambda m: -int(m.sum()))


def fill_holes_smaller_than(mask: np.ndarray, max_hole_px: int) -> np.ndarray:
    """Fill holes up to ``max_hole_px`` pixels (specular glints, texture), keep bigger ones (rings)."""
    m = mask.astype(np.uint8)
    inv = 1 - m
    n, labels, stats, _ = cv2.connectedComponentsWithStats(inv, connectivity=4)
    out = m.copy()
    h, w = m.shape
    for i in range(1, n):
        x, y, bw, bh, area = stats[i]
        touches_border = x == 0 or y == 0 or x + bw == w or y + bh == h
        if not touches_border and area <= max_hole_px:
            out[labels == i] = 1
    return out.astype(bool)
