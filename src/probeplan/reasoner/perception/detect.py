"""Detect objects in the top and side views and measure them in metres.

The top view finds the objects: each connected region that differs from the
empty table is one object, and its outline resampled onto the table plane is
its footprint. The side view measures what the top view cannot, the height and
the side profile: every object is modelled as its footprint extruded upwards,
the model tells which side pixels the object could cover at which height, and
side pixels are shared out between objects by a watershed seeded at each
object's base (objects nearer the side camera are allowed to hide those behind).
For a tall object off the top camera's axis the top view also sees its walls;
once the height is known, the footprint keeps only the table points whose
column is seen from above at both its foot and its top.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from ...lab.base import CameraModel, ProbeTarget, Views
from ...model import Dimension, ProbeplanError
from . import geometry as geo
from .colors import Palette, default_palette, representative_colour
from .naming import Footprint, Measurements, dimension_and_shape, measure_footprint
from .segment import Difference, SegmentParams, components, difference, fill_holes_smaller_than


@dataclass(frozen=True)
class PerceptionParams:
    segment: SegmentParams = SegmentParams()
    min_area: float = 0.5e-4          # m²: smaller regions of the top view are not objects
    min_thickness_px: float = 3.0     # thinner regions are edges of shadows or of the table, not objects
    max_glint_hole: float = 4e-4      # m²: holes up to this size in a top-view region are glints, not holes
    grid_res: float = 0.001           # m per cell of the footprint rasters
    h_max: float = 0.40               # m: the tallest object looked for
    flat_profile: float = 0.70        # share of the side profile at the top height: a flat top
    tapered_profile: float = 0.68     # mean side profile (share of the height) at most this: tapering to a point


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
    table_difference: float           # median |I − B| / 255 against the empty table (transparency)
    top_mask: np.ndarray = field(repr=False, compare=False, default=None)
    side_mask: np.ndarray | None = field(repr=False, compare=False, default=None)

    def probe_target(self) -> ProbeTarget:
        """Where the robot should act on it, for :meth:`probeplan.lab.base.Lab.probe`."""
        return ProbeTarget(position=self.position, extent=self.extent, height=self.height,
                           dimension=self.dimension, label=self.name)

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
            "rgb": [round(v, 1) for v in self.rgb], "table_difference": round(self.table_difference, 4),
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


# -- working state of one object while it is measured ----------------------------------------------

@dataclass
class _Candidate:
    top_mask: np.ndarray
    grid: geo.PlaneGrid
    base: np.ndarray                   # top mask on the table plane (grid raster)
    footprint: np.ndarray              # current footprint estimate (grid raster)
    outline: np.ndarray = None         # world outline of the footprint (M × 2)
    convex: bool = True
    roi: geo.Roi = None                # side-view region its model can reach
    cover: np.ndarray = None           # side: least level index covering each roi pixel
    h_upper: float = 0.0
    owned: np.ndarray = None           # side pixels (roi) that show it
    height: float = 0.0
    profile: str = "flat"
    flat_fraction: float = 1.0
    mean_profile: float = 1.0
    depth: float = 0.0                 # side-camera depth of its centroid

    @property
    def centroid_xy(self) -> np.ndarray:
        ys, xs = np.nonzero(self.footprint)
        if len(xs) == 0:
            ys, xs = np.nonzero(self.base)
        return self.grid.world(np.column_stack([xs.mean(), ys.mean()]))[0]


def _px_per_m2(cam: CameraModel, z: float) -> float:
    """Image pixels per square metre of the plane ``z`` around the image centre."""
    c = np.array([cam.width / 2, cam.height / 2])
    p = geo.plane_points(cam, np.array([c, c + [10, 0], c + [0, 10]]), z)
    a = abs(np.cross(p[1, :2] - p[0, :2], p[2, :2] - p[0, :2]))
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

    cands = [_candidate(m, top_cam, tz, params) for m in _top_regions(top_fg, density, params)]
    cands = [c for c in cands if c is not None]
    if not cands:
        return []

    levels = geo.height_levels(params.h_max)
    for c in cands:
        c.depth = float(geo.camera_depth(side_cam, np.append(c.centroid_xy, tz))[0])
    # Two passes: the first with the footprint as seen (walls included), the second with the footprint
    # corrected for the height and profile the first pass found.
    for _ in range(2):
        for c in cands:
            _set_model(c, side_cam, tz, levels, params)
        _share_side_pixels(cands, views.side, side_fg, levels)
        for c in cands:
            _measure_height(c, side_cam, tz, levels, params)
            _correct_footprint(c, top_cam, tz)

    objects = []
    for c in cands:
        objects.append(_describe(c, views, top_diff, side_cam, palette))
    objects.sort(key=lambda o: (o.top_centre[0], o.top_centre[1]))
    for i, o in enumerate(objects, 1):
        o.index = i
    return objects


def _top_regions(top_fg: np.ndarray, density: float, params: PerceptionParams) -> list[np.ndarray]:
    out = []
    for m in components(top_fg, max(int(params.min_area * density), 4)):
        dist = cv2.distanceTransform(m.astype(np.uint8), cv2.DIST_L2, 3)
        if 2.0 * dist.max() >= params.min_thickness_px:
            out.append(m)
    return out


def _candidate(mask: np.ndarray, cam: CameraModel, tz: float, params: PerceptionParams) -> _Candidate | None:
    cs, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    pts = np.vstack([c[:, 0] for c in cs]).astype(float) + geo.PIXEL_CENTRE
    xy = geo.plane_points(cam, pts, tz)[:, :2]
    grid = geo.PlaneGrid.around(xy, params.grid_res, margin=0.01)
    base = grid.rectify(mask, cam, tz)
    if not base.any():
        return None
    return _Candidate(mask, grid, base, base.copy())


def _set_model(c: _Candidate, cam: CameraModel, tz: float, levels: np.ndarray, params: PerceptionParams) -> None:
    fp = c.footprint if c.footprint.any() else c.base
    area = fp.sum()
    cs, _ = cv2.findContours(fp.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    hull_area = cv2.contourArea(cv2.convexHull(np.vstack([x[:, 0] for x in cs])))
    c.convex = hull_area <= 0 or area / hull_area > 0.9
    c.outline = geo.footprint_outline(fp, c.grid, convex=c.convex)
    c.roi = geo.silhouette_roi(cam, c.outline, tz, params.h_max)
    c.cover = geo.cover_index(cam, c.outline, tz, levels, c.roi, convex=c.convex)


def _upper_height(c: _Candidate, fg_roi: np.ndarray, levels: np.ndarray) -> float:
    """The height where the side view stops showing anything above the model: an upper bound."""
    n = len(levels)
    all_k = np.bincount(c.cover.ravel(), minlength=n + 1)[:n]
    fg_k = np.bincount(c.cover[fg_roi].ravel(), minlength=n + 1)[:n]
    last = 0
    for k in range(n):
        if all_k[k] == 0:
            continue
        if fg_k[k] >= max(1, 0.05 * all_k[k]):
            last = k
        elif levels[k] - levels[last] > 0.006:
            break
    return float(levels[min(last + 2, n - 1)])


def _share_side_pixels(cands: list[_Candidate], side_img: np.ndarray, side_fg: np.ndarray, levels: np.ndarray) -> None:
    """Decide which side pixels show which object (a watershed from each object's visible base)."""
    H, W = side_fg.shape
    full_cover = []
    for c in cands:
        fg_roi = c.roi.crop(side_fg)
        c.h_upper = _upper_height(c, fg_roi, levels)
        k_up = int(np.searchsorted(levels, c.h_upper, side="right"))
        full_cover.append((c.roi.paste((H, W), c.cover == 0), c.roi.paste((H, W), c.cover < k_up)))
    order = np.argsort([c.depth for c in cands])   # nearest the side camera first
    erode = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    seeds = []
    for rank, i in enumerate(order):
        base_i, reach_i = full_cover[i]
        hidden = np.zeros((H, W), bool)
        for j in order[:rank]:
            hidden |= full_cover[j][1]
        s = side_fg & base_i & ~hidden
        if s.sum() < 4:
            s = side_fg & reach_i & ~hidden
        if s.sum() < 4:
            s = side_fg & base_i
        eroded = cv2.erode(s.astype(np.uint8), erode).astype(bool)
        seeds.append((i, eroded if eroded.sum() >= 4 else s))
    markers = np.zeros((H, W), np.int32)
    markers[~cv2.dilate(side_fg.astype(np.uint8), erode).astype(bool)] = 1
    claimed = np.zeros((H, W), np.int32)
    for i, s in seeds:
        claimed += s
    for i, s in seeds:
        markers[s & (claimed == 1)] = 2 + i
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
        c.owned = c.roi.crop(lab == 2 + i) & (c.cover < len(levels))


def _measure_height(c: _Candidate, cam: CameraModel, tz: float, levels: np.ndarray, params: PerceptionParams) -> None:
    idx = c.cover[c.owned]
    if idx.size == 0:
        c.height, c.profile, c.flat_fraction, c.mean_profile = 0.0, "flat", 1.0, 1.0
        return
    h_vals = np.sort(levels[idx])[::-1]
    h = float(h_vals[min(max(2, int(0.003 * len(h_vals))), len(h_vals) - 1)])
    # Side profile: in each image column, the highest model level the object reaches there.
    col_top = np.full(c.owned.shape[1], -1.0)
    hv = np.where(c.owned, levels[np.minimum(c.cover, len(levels) - 1)], -1.0)
    col_top = hv.max(axis=0)
    cols = col_top[col_top >= 0]
    if h < 0.015 or len(cols) < 5:
        c.height, c.profile, c.flat_fraction, c.mean_profile = h, "flat", 1.0, 1.0
        return
    p = cols / h
    tol = max(0.08, 0.004 / h)
    c.flat_fraction = float(np.mean(p >= 1 - tol))
    c.mean_profile = float(np.mean(np.minimum(p, 1.0)))
    if c.flat_fraction >= params.flat_profile:
        c.profile = "flat"
    elif c.mean_profile <= params.tapered_profile:
        c.profile = "tapered"
    else:
        c.profile = "rounded"
    if c.profile == "flat":
        c.height = h
        return
    # A point or a crown: measure where the rays pass the object's vertical axis.
    z = geo.ray_height_at_axis(cam, c.roi, c.centroid_xy, tz)[c.owned]
    z = np.sort(z)[::-1]
    c.height = float(max(h, z[min(max(2, int(0.003 * len(z))), len(z) - 1)]))


def _correct_footprint(c: _Candidate, cam: CameraModel, tz: float) -> None:
    """Remove the walls a tall object shows the top camera: keep table points seen at foot and top."""
    if c.height < 0.004:
        c.footprint = c.base.copy()
        return
    if c.profile == "flat":
        top = c.grid.rectify(c.top_mask, cam, tz + c.height)
        fp = c.base & top
    elif c.profile == "rounded":
        fp = c.grid.rectify(c.top_mask, cam, tz + c.height / 2)
    else:
        fp = c.base.copy()
    c.footprint = fp if fp.sum() >= 0.3 * c.base.sum() else c.base.copy()


def _describe(c: _Candidate, views: Views, top_diff: Difference, side_cam: CameraModel, palette: Palette) -> DetectedObject:
    fp: Footprint = measure_footprint(c.footprint, c.grid.res, (c.grid.x0, c.grid.y0))
    m = Measurements(fp, c.height, c.profile, c.flat_fraction, c.mean_profile)
    dim, shape = dimension_and_shape(m)
    inner = cv2.erode(c.top_mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    if inner.sum() < 10:
        inner = c.top_mask
    rgb = representative_colour(views.top[inner])
    table_diff = float(np.median(top_diff.delta[inner]))
    colour = palette.classify(rgb, table_diff)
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
        rgb=tuple(float(v) for v in rgb), table_difference=table_diff, top_mask=c.top_mask, side_mask=side_mask,
    )
