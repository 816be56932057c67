"""Detect objects in the top and side views and measure them in metres: the pipeline.

1. Foreground against the empty table in both views (:mod:`.segment`).
2. The top view finds the objects: one region per object, split where it holds
   two colours; each region resampled onto the table plane is a first footprint.
3. The side view measures what the top view cannot. Each object is modelled as
   its footprint extruded upwards (:mod:`.candidate`); side pixels are shared out
   between objects (:mod:`.side`); the solid that best explains each object's
   pixels gives its height, side profile and corrected footprint (:mod:`.solids`).
   This runs twice: the second pass shares the side view out with the solids the
   first one fitted.
4. Footprint, height and profile are measured and named (:mod:`.naming`), the
   colour taken from the top view (:mod:`.colors`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from ...lab.base import CameraModel, ProbeTarget, Views
from ...model import Dimension, ProbeplanError
from . import geometry as geo
from .candidate import Candidate, set_model
from .colors import Blend, Palette, default_palette, representative_colour, table_blend
from .naming import Footprint, Measurements, dimension_and_shape, measure_footprint
from .params import PerceptionParams
from .segment import components, difference, fill_holes_smaller_than, split_by_colour
from .side import colour_features, share_side_pixels
from .solids import fit


Box = tuple[int, int, int, int]   # x0, y0, x1, y1 in pixels (x1, y1 exclusive)


@dataclass
class DetectedObject:
    """One object as perception found it, in both views and in metres (never its identity)."""

    index: int                        # 1-based, in the order of the top view (left to right)
    name: str
    color: str
    dimension: Dimension
    shape: str
    top_box: Box
    side_box: Box | None              # None when the side view shows nothing of it
    position: tuple[float, float]     # world x, y of the footprint's centroid, metres
    extent: tuple[float, float]       # footprint size along world x and y, metres
    height: float                     # metres above the table
    orientation: float                # world angle of the footprint's long side, radians in [0, π)
    measurements: Measurements
    rgb: tuple[float, float, float]   # representative sRGB 0–255 of its top-view pixels
    blend: Blend                      # how far the table shows through it (transparency)
    top_mask: np.ndarray = field(repr=False, compare=False, default=None)
    side_mask: np.ndarray | None = field(repr=False, compare=False, default=None)

    def probe_target(self) -> ProbeTarget:
        """Where the robot should act on it, for :meth:`probeplan.lab.base.Lab.probe`."""
        fp = self.measurements.footprint
        return ProbeTarget(position=self.position, extent=self.extent, height=self.height,
                           dimension=self.dimension, label=self.name,
                           length=float(fp.length), width=float(fp.width), yaw=float(self.orientation))

    @property
    def top_centre(self) -> tuple[float, float]:
        x0, y0, x1, y1 = self.top_box
        return ((x0 + x1) / 2, (y0 + y1) / 2)

    def box(self, view: str) -> Box | None:
        return self.top_box if view == "top" else self.side_box

    def to_dict(self) -> dict:
        return {
            "index": self.index, "name": self.name, "color": self.color, "dimension": self.dimension.value,
            "shape": self.shape, "top_box": list(self.top_box), "side_box": list(self.side_box) if self.side_box else None,
            "position": [round(v, 4) for v in self.position], "extent": [round(v, 4) for v in self.extent],
            "height": round(self.height, 4), "orientation": round(self.orientation, 4),
            "rgb": [round(v, 1) for v in self.rgb], "blend": self.blend.to_dict(),
            "measurements": _rounded(self.measurements.to_dict()),
        }


def _rounded(d):
    if isinstance(d, dict):
        return {k: _rounded(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)):
        return [_rounded(v) for v in d]
    if isinstance(d, float):
        return round(d, 4)
    return d


def _px_per_m2(cam: CameraModel, z: float) -> float:
    """Image pixels per square metre of the plane ``z`` around the image centre."""
    c = np.array([cam.width / 2, cam.height / 2])
    p = cam.pixels_to_plane(np.array([c, c + [10, 0], c + [0, 10]]), z)
    (ax, ay), (bx, by) = p[1, :2] - p[0, :2], p[2, :2] - p[0, :2]
    a = abs(ax * by - ay * bx)
    return 100.0 / max(a, 1e-12)


def _check_views(views: Views, background: Views) -> None:
    for v in ("top", "side"):
        if v not in views.images or v not in background.images:
            raise ProbeplanError(f"perception needs a {v!r} view in both the scene and the empty-table capture")
        if v not in views.cameras:
            raise ProbeplanError(f"perception needs the calibration of the {v!r} camera")
        img = views.images[v]
        if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
            raise ProbeplanError(f"the {v!r} image must be H × W × 3 uint8, got {img.shape} {img.dtype}")


def detect(views: Views, background: Views, params: PerceptionParams = PerceptionParams(),
           palette: Palette | None = None) -> list[DetectedObject]:
    """Find and measure every object on the table (see the module docstring)."""
    _check_views(views, background)
    palette = palette or default_palette()
    top_cam, side_cam = views.cameras["top"], views.cameras["side"]
    tz = views.table_height

    top_diff = difference(views.top, background.top)
    side_diff = difference(views.side, background.side)
    density = _px_per_m2(top_cam, tz)
    top_fg = fill_holes_smaller_than(top_diff.foreground(params.segment), int(params.max_glint_hole * density))
    side_fg = side_diff.foreground(params.segment)

    cands = [_candidate(m, top_cam, tz, params) for m in _top_regions(top_fg, views.top, density, params)]
    cands = [c for c in cands if c is not None]
    if not cands:
        return []

    for c in cands:
        c.depth = float(geo.camera_depth(side_cam, np.append(c.centroid_xy, tz))[0])
        c.colour_feat = colour_features(np.median(views.top[c.top_mask], axis=0))
    # Two passes: the first shares side pixels out with models built from the footprints as seen
    # from above (walls included), the second with the footprints and heights the first one fitted.
    for fitted in (False, True):
        for c in cands:
            set_model(c, side_cam, tz, side_fg, params)
        share_side_pixels(cands, views.side, side_fg, side_cam, tz, fitted)
        for c in cands:
            fit(c, views.top, top_cam, side_cam, tz, params, profiles=fitted)

    objects = [_describe(c, views, background, palette) for c in cands]
    objects.sort(key=lambda o: (o.top_centre[0], o.top_centre[1]))
    for i, o in enumerate(objects, 1):
        o.index = i
    return objects


def _top_regions(top_fg: np.ndarray, top_img: np.ndarray, density: float, params: PerceptionParams) -> list[np.ndarray]:
    """One region of the top view per object: connected regions, split where they hold two colours."""
    min_px = max(int(params.min_area * density), 4)
    out = []
    for region in components(top_fg, min_px):
        for m in split_by_colour(region, top_img, min_px):
            dist = cv2.distanceTransform(m.astype(np.uint8), cv2.DIST_L2, 3)
            if np.count_nonzero(m) >= min_px and 2.0 * dist.max() >= params.min_thickness_px:
                out.append(m)
    return out


def _candidate(mask: np.ndarray, cam: CameraModel, tz: float, params: PerceptionParams) -> Candidate | None:
    cs, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    pts = np.vstack([c[:, 0] for c in cs]).astype(float) + geo.PIXEL_CENTRE
    xy = cam.pixels_to_plane(pts, tz)[:, :2]
    grid = geo.PlaneGrid.around(xy, params.grid_res, margin=0.01)
    base = grid.rectify(mask, cam, tz)
    if not base.any():
        return None
    return Candidate(mask, grid, base, base.copy())


def _describe(c: Candidate, views: Views, background: Views, palette: Palette) -> DetectedObject:
    fp: Footprint = measure_footprint(c.footprint, c.grid.res, (c.grid.x0, c.grid.y0))
    m = Measurements(fp, c.height, c.profile, {k: round(float(v), 4) for k, v in c.fit.items()}, round(c.uniformity, 4))
    dim, shape = dimension_and_shape(m)
    inner = cv2.erode(c.top_mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    rgb = representative_colour(views.top[c.top_mask], background.top[c.top_mask], inner[c.top_mask])
    core = inner if inner.sum() >= 20 else c.top_mask     # a thin thing has no inside: all its pixels
    blend = table_blend(views.top[core], background.top[core])
    colour = palette.classify(rgb, blend)
    ys, xs = np.nonzero(c.top_mask)
    top_box = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
    side_mask = c.roi.paste(views.side.shape[:2], c.owned) if c.owned is not None and c.owned.any() else None
    side_box = None
    if side_mask is not None:
        sy, sx = np.nonzero(side_mask)
        side_box = (int(sx.min()), int(sy.min()), int(sx.max()) + 1, int(sy.max()) + 1)
    fys, fxs = np.nonzero(c.footprint)
    world = c.grid.world(np.column_stack([fxs, fys]))
    extent = tuple(float(v) for v in (world.max(0) - world.min(0) + c.grid.res))
    name = f"{colour}_{dim.value}_{shape}"
    return DetectedObject(
        index=0, name=name, color=colour, dimension=dim, shape=shape, top_box=top_box, side_box=side_box,
        position=(float(fp.centroid[0]), float(fp.centroid[1])), extent=(extent[0], extent[1]),
        height=float(c.height), orientation=fp.orientation, measurements=m,
        rgb=tuple(float(v) for v in rgb), blend=blend, top_mask=c.top_mask, side_mask=side_mask,
    )
