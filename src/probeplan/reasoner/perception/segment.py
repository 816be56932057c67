"""Perception's segmentation: which pixels of a view are objects, and splitting a region by colour.

The pixel-level foreground test against the empty table lives in :mod:`probeplan.segmentation`, shared
with the lab's probing station; it is re-exported here. Splitting a region that holds two touching
objects of clearly different colours is perception's own.
"""

from __future__ import annotations

import cv2
import numpy as np

from ...segmentation import Difference, SegmentParams, components, difference, fill_holes_smaller_than

__all__ = ["Difference", "SegmentParams", "components", "difference", "fill_holes_smaller_than", "split_by_colour"]


#: Splitting a region by colour: chromaticity (× 100) clusters this far apart are different objects …
SPLIT_CHROMA = 16.0
#: … when each holds at least this share of the region; pixels this dark (R + G + B) have no usable chromaticity.
SPLIT_SHARE = 0.08
SPLIT_DARK = 60.0


def split_by_colour(mask: np.ndarray, image: np.ndarray, min_area_px: int, depth: int = 2) -> list[np.ndarray]:
    """Split a region that holds objects of clearly different colours (touching as seen from the camera).

    Seen from above, a tall object's walls can reach a neighbour. Shading changes
    brightness but hardly chromaticity, so two chromaticity clusters far apart,
    each a sizeable connected part, are two objects. Near-black pixels go to the
    nearest part.
    """
    px = image[mask].astype(np.float32)
    total = px.sum(1)
    bright = total >= SPLIT_DARK
    if bright.sum() < 2 * max(min_area_px, 10) or depth <= 0:
        return [mask]
    chroma = 100.0 * px[bright][:, :2] / (total[bright, None] + 1.0)
    cv2.setRNGSeed(0)
    _, labels, centres = cv2.kmeans(chroma, 2, None, (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.1),
                                    3, cv2.KMEANS_PP_CENTERS)
    if np.linalg.norm(centres[0] - centres[1]) < SPLIT_CHROMA:
        return [mask]
    lab_img = np.zeros(mask.shape, np.uint8)
    ys, xs = np.nonzero(mask)
    lab_img[ys[bright], xs[bright]] = labels.ravel() + 1
    parts = []
    for k in (1, 2):
        part = cv2.morphologyEx((lab_img == k).astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        n, cc, stats, _ = cv2.connectedComponentsWithStats(part, connectivity=8)
        if n < 2:
            return [mask]
        big = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        parts.append(cc == big)
    area = mask.sum()
    if min(p.sum() for p in parts) < max(min_area_px, SPLIT_SHARE * area):
        return [mask]
    # Every pixel of the region goes to the nearer part.
    d = [cv2.distanceTransform((~p).astype(np.uint8), cv2.DIST_L2, 3) for p in parts]
    first = mask & (d[0] <= d[1])
    second = mask & ~first
    out = []
    for m in (first, second):
        out.extend(split_by_colour(m, image, min_area_px, depth - 1))
    return out
