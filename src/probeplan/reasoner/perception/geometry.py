"""Metric geometry from calibrated views: table-plane rasters, prism silhouettes, height maps.

Two facts carry most of perception:

* A horizontal plane ``z = const`` maps to an image by a homography, so a view's
  mask can be resampled onto a metric grid of that plane (:meth:`PlaneGrid.rectify`).
* An object standing on the table is modelled as its footprint extruded to a
  height ``h``; the side camera then sees the union of the footprint drawn at
  the table and at ``table + h`` and the walls between. Rendering this for
  increasing ``h`` tells, for every side pixel, the least height at which the
  object would cover it (:func:`cover_index`).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from ...lab.base import CameraModel


#: Projections are continuous with pixel i spanning [i, i + 1); OpenCV draws and samples at integer
#: coordinates = pixel centres. This shifts the former to the latter.
_TO_INDEX = np.array([[1.0, 0.0, -0.5], [0.0, 1.0, -0.5], [0.0, 0.0, 1.0]])
PIXEL_CENTRE = 0.5


def camera_centre(cam: CameraModel) -> np.ndarray:
    T = cam.T_array
    return -T[:3, :3].T @ T[:3, 3]


def camera_depth(cam: CameraModel, points: np.ndarray) -> np.ndarray:
    """Distance along the optical axis of world points (N × 3)."""
    T = cam.T_array
    return np.atleast_2d(points) @ T[2, :3] + T[2, 3]


@dataclass(frozen=True)
class PlaneGrid:
    """A metric raster of part of a horizontal plane: cell (row i, col j) ↔ world (x0 + j·res, y0 + i·res)."""

    x0: float
    y0: float
    res: float
    width: int
    height: int

    @classmethod
    def around(cls, xy: np.ndarray, res: float, margin: float) -> "PlaneGrid":
        lo = np.asarray(xy).min(0) - margin
        hi = np.asarray(xy).max(0) + margin
        w, h = np.ceil((hi - lo) / res).astype(int) + 1
        return cls(float(lo[0]), float(lo[1]), res, int(w), int(h))

    def world(self, ij_or_cols: np.ndarray) -> np.ndarray:
        """Grid points given as (col, row) pairs (OpenCV order) → world x, y."""
        p = np.atleast_2d(np.asarray(ij_or_cols, float))
        return np.column_stack([self.x0 + p[:, 0] * self.res, self.y0 + p[:, 1] * self.res])

    def homography(self, cam: CameraModel, z: float) -> np.ndarray:
        """3 × 3 map from grid (col, row, 1) to image pixels for the plane at height ``z``."""
        M = np.array([[self.res, 0, self.x0], [0, self.res, self.y0], [0, 0, z], [0, 0, 1]])
        return _TO_INDEX @ cam.K_array @ cam.T_array[:3, :] @ M

    def rectify(self, image: np.ndarray, cam: CameraModel, z: float, *, nearest: bool = True) -> np.ndarray:
        """Resample a view (mask or image) onto this grid of the plane at height ``z``."""
        H = self.homography(cam, z)
        src = image.view(np.uint8) if image.dtype == bool else image      # a mask's bytes are 0 and 1 already
        out = cv2.warpPerspective(src, H, (self.width, self.height),
                                  flags=(cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR) | cv2.WARP_INVERSE_MAP,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        return out.astype(bool) if image.dtype == bool else out


def footprint_outline(mask: np.ndarray, grid: PlaneGrid, *, convex: bool) -> np.ndarray:
    """World outline (M × 2) of a footprint raster: its convex hull, or its largest outer contour."""
    cs, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not cs:
        return np.zeros((0, 2))
    pts = np.vstack([c[:, 0] for c in cs]) if convex else max(cs, key=cv2.contourArea)[:, 0]
    if convex:
        pts = cv2.convexHull(pts.astype(np.int32))[:, 0]
    else:
        # A few millimetres of tolerance: enough for the side camera, and far fewer walls to draw.
        pts = cv2.approxPolyDP(pts.astype(np.int32), max(1.0, 0.003 / grid.res), True)[:, 0]
    return grid.world(pts)


@dataclass(frozen=True)
class Roi:
    """A rectangle of an image: ``image[y0:y1, x0:x1]``."""

    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def shape(self) -> tuple[int, int]:
        return (self.y1 - self.y0, self.x1 - self.x0)

    def crop(self, image: np.ndarray) -> np.ndarray:
        return image[self.y0:self.y1, self.x0:self.x1]

    def paste(self, full_shape: tuple[int, int], part: np.ndarray, fill=0) -> np.ndarray:
        out = np.full(full_shape, fill, dtype=part.dtype)
        out[self.y0:self.y1, self.x0:self.x1] = part
        return out


def silhouette_roi(cam: CameraModel, outline: np.ndarray, table_z: float, h_max: float, pad: int = 3) -> Roi:
    pts = np.vstack([np.column_stack([outline, np.full(len(outline), table_z + z)]) for z in (0.0, h_max)])
    uv = cam.project(pts)
    x0, y0 = np.floor(uv.min(0)).astype(int) - pad
    x1, y1 = np.ceil(uv.max(0)).astype(int) + pad + 1
    return Roi(max(int(x0), 0), max(int(y0), 0), min(int(x1), cam.width), min(int(y1), cam.height))


def _project_levels(cam: CameraModel, outline: np.ndarray, table_z: float, heights: np.ndarray,
                    offset: np.ndarray) -> np.ndarray:
    """The outline drawn at each height (L × M × 2, OpenCV pixel coordinates relative to ``offset``)."""
    L, M = len(heights), len(outline)
    pts = np.empty((L, M, 3))
    pts[:, :, :2] = outline[None, :, :]
    pts[:, :, 2] = table_z + np.asarray(heights, float)[:, None]
    return cam.project(pts.reshape(-1, 3)).reshape(L, M, 2) - offset - PIXEL_CENTRE


def _fill(canvas: np.ndarray, lo: np.ndarray, hi: np.ndarray, value, convex: bool) -> None:
    """Fill the solid swept between the outline drawn at the table (``lo``) and at a height (``hi``)."""
    s = 16.0  # fixed-point subpixel precision for OpenCV drawing
    if convex:
        pts = cv2.convexHull(np.round(np.vstack([lo, hi]) * s).astype(np.int32))
        cv2.fillConvexPoly(canvas, pts, value, shift=4)
        return
    a = np.round(lo * s).astype(np.int32)
    b = np.round(hi * s).astype(np.int32)
    cv2.fillPoly(canvas, [a, b], value, shift=4)
    quads = np.stack([a, np.roll(a, -1, 0), np.roll(b, -1, 0), b], axis=1)
    for q in quads:
        cv2.fillConvexPoly(canvas, q, value, shift=4)


def prism_silhouette(cam: CameraModel, outline: np.ndarray, table_z: float, h: float, roi: Roi,
                     convex: bool = True) -> np.ndarray:
    """Mask (in ``roi``) of the footprint ``outline`` extruded from the table to height ``h``."""
    canvas = np.zeros(roi.shape, np.uint8)
    proj = _project_levels(cam, outline, table_z, np.array([0.0, h]), np.array([roi.x0, roi.y0], float))
    _fill(canvas, proj[0], proj[1], 1, convex)
    return canvas.view(bool)          # filled with 0 and 1 only: a view, no copy


def height_levels(h_max: float, coarse: float = 0.002) -> np.ndarray:
    """Heights tried by :func:`cover_index`: millimetre steps for thin things, ``coarse`` steps above."""
    fine = np.arange(0.0, 0.012, 0.001)
    return np.concatenate([fine, np.arange(0.012, h_max + 1e-9, coarse)])


def cover_index(cam: CameraModel, outline: np.ndarray, table_z: float, levels: np.ndarray, roi: Roi,
                convex: bool = True) -> np.ndarray:
    """For each pixel of ``roi``: the index of the least level at which the extruded footprint covers it.

    Pixels no level covers get ``len(levels)``; ``levels[i]`` are heights above the table.
    """
    idx = np.full(roi.shape, len(levels), np.int32)
    proj = _project_levels(cam, outline, table_z, np.concatenate([[0.0], levels]), np.array([roi.x0, roi.y0], float))
    for i in range(len(levels) - 1, -1, -1):   # lower levels overwrite higher ones: the least covering level stays
        _fill(idx, proj[0], proj[i + 1], int(i), convex)
    return idx


#: Side profiles a solid can have: how its cross-section shrinks with height t = z / h (0 at the table, 1 at the top).
PROFILES = ("flat", "frustum", "tapered", "rounded")
_SLICES = np.linspace(0.0, 1.0, 9)


def _taper(profile: str, t: np.ndarray) -> np.ndarray:
    if profile == "tapered":      # to a point: cones and pyramids
        return 1.0 - t
    if profile == "frustum":      # to a smaller top: truncated cones and pyramids
        return 1.0 - 0.5 * t
    if profile == "rounded":      # widest half-way up, closing at top and bottom: spheres
        return np.sqrt(np.clip(1.0 - (2.0 * t - 1.0) ** 2, 0.0, 1.0))
    return np.ones_like(t)        # flat: prisms


def solid_silhouette(cam: CameraModel, outline: np.ndarray, table_z: float, h: float, roi: Roi, profile: str,
                     convex: bool = True) -> np.ndarray:
    """Mask (in ``roi``) of a solid of height ``h`` whose cross-sections are ``outline`` scaled by its profile.

    ``flat`` is the footprint extruded (any outline); ``frustum``, ``tapered`` and ``rounded``
    shrink the (convex) outline about its centre towards the top: to half its size, to a point
    (cones, pyramids), or as a sphere does.
    """
    if profile == "flat" or h <= 0:
        return prism_silhouette(cam, outline, table_z, h, roi, convex=convex)
    centre = outline.mean(0)
    k = _taper(profile, _SLICES)
    pts = np.empty((len(_SLICES), len(outline), 3))
    pts[:, :, :2] = centre + k[:, None, None] * (outline - centre)[None, :, :]
    pts[:, :, 2] = table_z + h * _SLICES[:, None]
    uv = cam.project(pts.reshape(-1, 3)) - np.array([roi.x0, roi.y0]) - PIXEL_CENTRE
    canvas = np.zeros(roi.shape, np.uint8)
    hull = cv2.convexHull(np.round(uv * 16).astype(np.int32))
    cv2.fillConvexPoly(canvas, hull, 1, shift=4)
    return canvas.view(bool)
