"""One object while it is being measured, and its model in the side view.

The model is the object's footprint extruded upwards: ``cover`` holds, for each
pixel of the side view it could reach, the least of the heights tried (``levels``)
at which it would cover that pixel.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from ...lab.base import CameraModel
from . import geometry as geo
from .params import PerceptionParams


@dataclass
class Candidate:
    """One object's working state while it is measured: its rasters, its side-view model, its fit."""

    top_mask: np.ndarray
    grid: geo.PlaneGrid
    base: np.ndarray                   # top mask on the table plane (grid raster)
    footprint: np.ndarray              # current footprint estimate (grid raster)
    outline: np.ndarray = None         # world outline of the footprint (M × 2)
    convex: bool = True
    roi: geo.Roi = None                # side-view region its model can reach
    levels: np.ndarray = None          # model heights tried, metres above the table
    cover: np.ndarray = None           # side: least level index covering each roi pixel
    h_upper: float = 0.0
    owned: np.ndarray = None           # side pixels (roi) that show it
    others: np.ndarray = None          # side pixels (roi) that show other objects
    height: float = 0.0
    profile: str = "flat"
    fit: dict = field(default_factory=dict)   # profile → how well that solid matches the side view (Dice)
    uniformity: float = 1.0            # how evenly its top is lit, seen from above
    depth: float = 0.0                 # side-camera depth of its centroid
    solids: dict = field(default_factory=dict, repr=False)   # (profile, height, convex) → (footprint, outline)
    colour_feat: np.ndarray = None     # its colour in the top view (see colour_features)

    @property
    def centroid_xy(self) -> np.ndarray:
        ys, xs = np.nonzero(self.footprint)
        if len(xs) == 0:
            ys, xs = np.nonzero(self.base)
        return self.grid.world(np.column_stack([xs.mean(), ys.mean()]))[0]


def set_model(c: Candidate, cam: CameraModel, tz: float, side_fg: np.ndarray, params: PerceptionParams) -> None:
    """Model the object as its current footprint extruded upwards, up to the height the side view allows."""
    fp = c.footprint if c.footprint.any() else c.base
    area = fp.sum()
    cs, _ = cv2.findContours(fp.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    hull_area = cv2.contourArea(cv2.convexHull(np.vstack([x[:, 0] for x in cs])))
    c.convex = hull_area <= 0 or area / hull_area > 0.9
    c.outline = geo.footprint_outline(fp, c.grid, convex=c.convex)
    c.h_upper = _upper_height(c, cam, tz, side_fg, params.h_max)
    c.levels = geo.height_levels(c.h_upper)
    c.roi = geo.silhouette_roi(cam, c.outline, tz, c.h_upper)
    c.cover = geo.cover_index(cam, c.outline, tz, c.levels, c.roi, convex=c.convex)


def _upper_height(c: Candidate, cam: CameraModel, tz: float, side_fg: np.ndarray, h_max: float) -> float:
    """An upper bound of the height: where raising the model stops finding anything in the side view.

    The model is raised in centimetre steps; each step adds a band of pixels above it, and once
    two bands in a row are (nearly) empty, nothing of the object can be that high. Objects
    behind it can keep the bands full, so this bounds the height from above, no more.
    """
    roi = geo.silhouette_roi(cam, c.outline, tz, h_max)
    fg = roi.crop(side_fg)
    prev = geo.prism_silhouette(cam, c.outline, tz, 0.0, roi, convex=c.convex)
    last, empty = 0.0, 0
    for h in np.arange(0.004, h_max + 1e-9, 0.01):
        sil = geo.prism_silhouette(cam, c.outline, tz, float(h), roi, convex=c.convex)
        band = sil & ~prev
        n = np.count_nonzero(band)
        # Near a cone's apex or a sphere's crown only a sliver of the band is filled: any sliver counts.
        if n and np.count_nonzero(band & fg) >= max(3, 0.01 * n):
            last, empty = float(h), 0
        elif n:
            empty += 1
            if empty >= 2:
                break
        prev = sil
    # The bands are the back edge of a prism's top; an apex over the footprint's middle stands up to about
    # half the footprint higher (times the slant of the side camera, less than 1) than the band it fills.
    half = 0.5 * float(np.ptp(c.outline, axis=0).max()) if len(c.outline) else 0.0
    return min(h_max, last + 0.012 + min(half, 0.1))
