"""Sharing the side view out: which side pixels show which object.

Objects may touch or hide each other from the side. Side pixels are shared out by
a watershed over the side image, seeded where an object surely shows: its base
where no nearer object may hide it, and pixels whose colour clearly matches its
colour seen from above. Once objects have been fitted, the fitted solids are
drawn far to near instead, so that a nearer object keeps what it covers.
"""

from __future__ import annotations

import cv2
import numpy as np

from ...lab.base import CameraModel
from . import geometry as geo
from .candidate import Candidate

# Colour evidence in the side view compares chromaticity only: the side view sees walls the top view
# does not, in other shades of the same colour, so lightness says nothing (a white object's shaded wall
# is as light as a gray one's top). How close a match must be, and by how much it must beat the next
# object's colour. Near-black pixels have no reliable chromaticity and give no colour evidence; objects
# of one chromaticity (white, gray, black) give none between each other.
_COLOUR_MATCH = 10.0
_COLOUR_MARGIN = 8.0
_DARK = 60.0      # R + G + B below this: too dark for chromaticity


def colour_features(rgb: np.ndarray) -> np.ndarray:
    """Per pixel (… × 3 sRGB): chromaticity r, g (× 100) and R + G + B."""
    x = np.asarray(rgb, np.float32)
    total = x[..., 0] + x[..., 1] + x[..., 2]       # exact (whole numbers), and far faster than sum(-1)
    out = np.empty(x.shape[:-1] + (3,), np.float32)
    out[..., 0] = 100.0 * x[..., 0] / (total + 1.0)
    out[..., 1] = 100.0 * x[..., 1] / (total + 1.0)
    out[..., 2] = total
    return out


def _seeds(cands: list[Candidate], side_fg: np.ndarray, side_feat: np.ndarray) -> np.ndarray:
    """Watershed markers: side pixels that surely show one object.

    Two kinds of evidence: where its base stands (as seen from the side, where no nearer object
    may hide it), and its colour as the top view saw it (a pixel inside the reach of several
    objects whose colour clearly matches one of them). Each vetoes the other when they disagree;
    for objects of one colour, only the first speaks.
    """
    H, W = side_fg.shape
    # Work inside the box that holds every object's region: the rest of the image has no seeds.
    box = geo.Roi(min(c.roi.x0 for c in cands), min(c.roi.y0 for c in cands),
                  max(c.roi.x1 for c in cands), max(c.roi.y1 for c in cands))
    fg = box.crop(side_fg)
    feat = box.crop(side_feat)
    shape = box.shape

    def in_box(c: Candidate, mask: np.ndarray) -> np.ndarray:
        out = np.zeros(shape, bool)
        out[c.roi.y0 - box.y0:c.roi.y1 - box.y0, c.roi.x0 - box.x0:c.roi.x1 - box.x0] = mask
        return out

    base = [in_box(c, c.cover == 0) for c in cands]
    reach = [in_box(c, c.cover < len(c.levels)) & fg for c in cands]
    dist = np.full((len(cands),) + shape, np.inf, np.float32)
    bright = feat[..., 2] >= _DARK
    for i, c in enumerate(cands):
        if c.colour_feat[2] < _DARK:
            continue
        ok = reach[i] & bright
        dist[i][ok] = np.linalg.norm(feat[ok][:, :2] - c.colour_feat[:2], axis=-1)
    if len(cands) > 1:
        two = np.partition(dist, 1, axis=0)
        best, second = two[0], two[1]
    else:
        best, second = dist[0], np.full(shape, np.inf, np.float32)
    owner = np.argmin(dist, axis=0)
    with np.errstate(invalid="ignore"):
        clear = (best < _COLOUR_MATCH) & ((second - best > _COLOUR_MARGIN) | np.isinf(second))

    order = np.argsort([c.depth for c in cands])   # nearest the side camera first
    erode = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    claimed = np.zeros(shape, np.int32)
    hidden = np.zeros(shape, bool)
    seeds = []
    for i in order:
        s = fg & base[i] & ~hidden
        if np.count_nonzero(s) < 4:
            s = reach[i] & ~hidden
        if np.count_nonzero(s) < 4:
            # Everything of it could be hidden by nearer objects, yet something of it shows: a thin
            # thing in front hides only a strip of what stands behind it.
            s = fg & base[i]
        s &= ~(clear & (owner != i))                      # colour says it is another object
        s |= clear & (owner == i)                         # colour says it is this one
        eroded = cv2.erode(s.astype(np.uint8), erode).astype(bool)
        s = eroded if np.count_nonzero(eroded) >= 4 else s
        seeds.append((i, s))
        claimed += s
        hidden |= reach[i]                                # what this one may hide from those behind it
    markers = np.zeros((H, W), np.int32)
    inner = box.crop(markers)
    for i, s in seeds:
        inner[s & (claimed == 1)] = 2 + i
    return markers


def _painted(cands: list[Candidate], side_fg: np.ndarray, cam: CameraModel, tz: float) -> np.ndarray:
    """Markers from the fitted objects drawn far to near, so that nearer objects hide those behind them."""
    H, W = side_fg.shape
    markers = np.zeros((H, W), np.int32)
    for i in np.argsort([-c.depth for c in cands]):
        c = cands[i]
        outline = geo.footprint_outline(c.footprint, c.grid, convex=c.convex or c.profile != "flat")
        if len(outline) < 3:
            continue
        sil = geo.solid_silhouette(cam, outline, tz, c.height, c.roi, c.profile, convex=c.convex or c.profile != "flat")
        region = c.roi.crop(markers)
        region[sil & c.roi.crop(side_fg)] = 2 + int(i)
    return markers


def share_side_pixels(cands: list[Candidate], side_img: np.ndarray, side_fg: np.ndarray,
                       cam: CameraModel, tz: float, fitted: bool) -> None:
    """Decide which side pixels show which object.

    First from each object's visible base, by a watershed over the image; once the objects are
    fitted, by drawing the fitted objects in depth order (the watershed then only fills in what no
    fitted object covers).
    """
    H, W = side_fg.shape
    erode = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    markers = _seeds(cands, side_fg, colour_features(side_img))
    if fitted:
        painted = _painted(cands, side_fg, cam, tz)
        markers = np.where(painted > 0, painted, markers)
    markers[~cv2.dilate(side_fg.astype(np.uint8), erode).astype(bool)] = 1
    cv2.watershed(np.ascontiguousarray(side_img[:, :, ::-1]), markers)
    # Watershed lines (-1) and background-won pixels inside the mask go to the neighbouring object.
    lab = np.where(side_fg & (markers >= 2), markers, 0).astype(np.int32)
    for _ in range(3):
        missing = side_fg & (lab == 0)
        if not missing.any():
            break
        grown = cv2.dilate(lab.astype(np.float32), erode).astype(np.int32)
        lab[missing] = grown[missing]
    for i, c in enumerate(cands):
        region = c.roi.crop(lab)
        c.owned = (region == 2 + i) & (c.cover < len(c.levels))
        c.others = (region >= 2) & (region != 2 + i)
