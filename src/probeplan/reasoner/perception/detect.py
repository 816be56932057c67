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
from .colors import Blend, Palette, default_palette, representative_colour, table_blend
from .naming import Footprint, Measurements, dimension_and_shape, measure_footprint
from .segment import SegmentParams, components, difference, fill_holes_smaller_than, split_by_colour


@dataclass(frozen=True)
class PerceptionParams:
    segment: SegmentParams = SegmentParams()
    min_area: float = 0.5e-4          # m²: smaller regions of the top view are not objects
    min_thickness_px: float = 1.5     # thinner regions are edges of shadows or of the table, not objects
    max_glint_hole: float = 4e-4      # m²: holes up to this size in a top-view region are glints, not holes
    grid_res: float = 0.001           # m per cell of the footprint rasters
    h_max: float = 0.40               # m: the tallest object looked for
    min_profile_height: float = 0.004  # m: objects whose flat fit is lower are taken as flat (sheets, rods)
    flat_top_uniformity: float = 0.85  # a top this evenly lit seen from above is flat …
    flat_top_margin: float = 0.03     # … and another solid must match the side view this much better to win
    profile_margin: float = 0.01      # otherwise a flat solid must match this much better to win
    max_profile_aspect: float = 2.5   # footprints longer than this × their width are not cones, pyramids or spheres


# Colour evidence in the side view compares chromaticity (shading-invariant: the side view sees walls
# the top view does not, in darker shades of the same colour) and a little lightness; how close a match
# must be, and by how much it must beat the next object's colour. Near-black pixels have no reliable
# chromaticity and give no colour evidence.
_COLOUR_MATCH = 10.0
_COLOUR_MARGIN = 8.0
_DARK = 60.0      # R + G + B below this: too dark for chromaticity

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
    colour_feat: np.ndarray = None     # its colour in the top view (see colour_features)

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
            _set_model(c, side_cam, tz, side_fg, params)
        _share_side_pixels(cands, views.side, side_fg, side_cam, tz, fitted)
        for c in cands:
            _fit(c, views.top, top_cam, side_cam, tz, params, profiles=fitted)

    objects = []
    for c in cands:
        objects.append(_describe(c, views, background, palette))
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


def _candidate(mask: np.ndarray, cam: CameraModel, tz: float, params: PerceptionParams) -> _Candidate | None:
    cs, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    pts = np.vstack([c[:, 0] for c in cs]).astype(float) + geo.PIXEL_CENTRE
    xy = geo.plane_points(cam, pts, tz)[:, :2]
    grid = geo.PlaneGrid.around(xy, params.grid_res, margin=0.01)
    base = grid.rectify(mask, cam, tz)
    if not base.any():
        return None
    return _Candidate(mask, grid, base, base.copy())


def _set_model(c: _Candidate, cam: CameraModel, tz: float, side_fg: np.ndarray, params: PerceptionParams) -> None:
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


def _upper_height(c: _Candidate, cam: CameraModel, tz: float, side_fg: np.ndarray, h_max: float) -> float:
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
    return min(h_max, last + 0.012)


def colour_features(rgb: np.ndarray) -> np.ndarray:
    """Per pixel (… × 3 sRGB): chromaticity r, g (× 100), lightness (× 0.15, 0–255 scale) and R + G + B."""
    x = np.asarray(rgb, np.float32)
    total = x.sum(-1)
    out = np.empty(x.shape[:-1] + (4,), np.float32)
    out[..., 0] = 100.0 * x[..., 0] / (total + 1.0)
    out[..., 1] = 100.0 * x[..., 1] / (total + 1.0)
    out[..., 2] = 0.15 * total / 3.0
    out[..., 3] = total
    return out


def _seeds(cands: list[_Candidate], side_fg: np.ndarray, side_feat: np.ndarray) -> np.ndarray:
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

    def in_box(c: _Candidate, mask: np.ndarray) -> np.ndarray:
        out = np.zeros(shape, bool)
        out[c.roi.y0 - box.y0:c.roi.y1 - box.y0, c.roi.x0 - box.x0:c.roi.x1 - box.x0] = mask
        return out

    base = [in_box(c, c.cover == 0) for c in cands]
    reach = [in_box(c, c.cover < len(c.levels)) & fg for c in cands]
    dist = np.full((len(cands),) + shape, np.inf, np.float32)
    bright = feat[..., 3] >= _DARK
    for i, c in enumerate(cands):
        if c.colour_feat[3] < _DARK:
            continue
        ok = reach[i] & bright
        dist[i][ok] = np.linalg.norm(feat[ok][:, :3] - c.colour_feat[:3], axis=-1)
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


def _painted(cands: list[_Candidate], side_fg: np.ndarray, cam: CameraModel, tz: float) -> np.ndarray:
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


def _share_side_pixels(cands: list[_Candidate], side_img: np.ndarray, side_fg: np.ndarray,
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


def _walls_removed(c: _Candidate, cam: CameraModel, tz: float, h: float) -> np.ndarray:
    """The footprint of a flat-topped object of height ``h``: table points seen from above at foot and top.

    Off the top camera's axis a tall object shows its walls too; those points are seen at the
    table but not at the height of the top face.
    """
    if h < 0.003:
        return c.base
    fp = c.base & c.grid.rectify(c.top_mask, cam, tz + h)
    return fp if np.count_nonzero(fp) >= 0.25 * np.count_nonzero(c.base) else c.base


def _model_footprint(c: _Candidate, cam: CameraModel, tz: float, profile: str, h: float) -> np.ndarray:
    """The footprint the top view implies for a solid of this profile and height."""
    if profile == "flat":
        return _walls_removed(c, cam, tz, h)
    if profile == "rounded" and h >= 0.003:
        # The top camera sees a sphere's outline at its widest, half-way up, but stretched by 1 / cos θ
        # away from the camera's axis (θ: the angle of its line of sight from the vertical): undo that.
        mid = c.grid.rectify(c.top_mask, cam, tz + h / 2)
        if np.count_nonzero(mid) < 0.25 * np.count_nonzero(c.base):
            return c.base
        ys, xs = np.nonzero(mid)
        centre = np.array([xs.mean(), ys.mean()])
        eye = geo.camera_centre(cam)
        world = c.grid.world(centre[None, :])[0]
        away = world - eye[:2]
        dist = float(np.linalg.norm(away))
        if dist < 1e-6:
            return mid
        u = away / dist
        cos_t = (eye[2] - tz - h / 2) / float(np.hypot(dist, eye[2] - tz - h / 2))
        A = np.eye(2) - (1.0 - cos_t) * np.outer(u, u)
        M = np.hstack([A, (centre - A @ centre)[:, None]])
        out = cv2.warpAffine(mid.view(np.uint8), M, (mid.shape[1], mid.shape[0]), flags=cv2.INTER_NEAREST)
        return out.view(bool)
    return _without_apex(c.base)   # a cone, pyramid or frustum is seen from above as its base


def _without_apex(base: np.ndarray) -> np.ndarray:
    """A cone's or pyramid's base from its outline seen from above.

    Off the top camera's axis a tall apex is seen beyond the base, drawing the outline out into
    a tip. Most bases are symmetric about their centre (discs, squares, rectangles, regular
    polygons), and the tip is not: keeping what the outline and its reflection through the centre
    of its largest inscribed circle share removes the tip and keeps the base.
    """
    dist = cv2.distanceTransform(np.pad(base.view(np.uint8), 1), cv2.DIST_L2, 5)[1:-1, 1:-1]
    cy, cx = np.unravel_index(int(np.argmax(dist)), dist.shape)
    M = np.array([[-1.0, 0.0, 2.0 * cx], [0.0, -1.0, 2.0 * cy]])
    mirrored = cv2.warpAffine(base.view(np.uint8), M, (base.shape[1], base.shape[0]), flags=cv2.INTER_NEAREST).view(bool)
    kept = base & mirrored
    return kept if np.count_nonzero(kept) >= 0.5 * np.count_nonzero(base) else base


def _fit_model(c: _Candidate, top_cam: CameraModel, side_cam: CameraModel, tz: float,
               profile: str) -> tuple[float, float, np.ndarray]:
    """(height, overlap, footprint) of the solid of this profile that best matches the object's side pixels.

    Pixels other objects own are left out of the comparison: they may hide part of this one.
    """
    own = c.owned
    free = ~c.others
    near = np.ones((3, 3), np.uint8)
    own_near = cv2.dilate(own.view(np.uint8), near).view(bool)
    n_own = np.count_nonzero(own)
    convex = c.convex or profile != "flat"

    def score(h: float) -> tuple[float, float, np.ndarray]:
        """(Dice overlap forgiving one pixel, exact Dice overlap, footprint) of the solid of height ``h``."""
        fp = _model_footprint(c, top_cam, tz, profile, h)
        outline = geo.footprint_outline(fp, c.grid, convex=convex)
        if len(outline) < 3:
            return -1.0, -1.0, fp
        sil = geo.solid_silhouette(side_cam, outline, tz, h, c.roi, profile, convex=convex) & free
        sil_near = cv2.dilate(sil.view(np.uint8), near).view(bool)
        total = np.count_nonzero(sil) + n_own
        if not total:
            return 0.0, 0.0, fp
        return ((np.count_nonzero(sil & own_near) + np.count_nonzero(own & sil_near)) / total,
                2.0 * np.count_nonzero(sil & own) / total, fp)

    # Coarse choice with the forgiving overlap: a thin thing is only a pixel or two wide, and a pixel of
    # misregistration between the views must not read as height. Where heights explain the view about
    # equally well (a thin thing lying along the line of sight), the lowest is taken.
    top = max(c.h_upper, 0.004)
    coarse = {round(float(h), 4): score(float(h)) for h in np.arange(0.0, top + 0.005, 0.004)}
    best = max(v[0] for v in coarse.values())
    h0 = min(h for h, v in coarse.items() if v[0] >= best - 0.01 * max(best, 1e-6))
    # Then the exact overlap, within a step either side.
    fine = {h: v for h, v in coarse.items() if abs(h - h0) <= 0.004 + 1e-9}
    for h in np.arange(max(0.0, h0 - 0.004), h0 + 0.0045, 0.001):
        key = round(float(h), 4)
        if key not in fine:
            fine[key] = score(key)
    h = max(sorted(fine), key=lambda k: fine[k][1])
    return h, fine[h][1], fine[h][2]


def top_uniformity(c: _Candidate, top_img: np.ndarray, cam: CameraModel, tz: float, footprint: np.ndarray,
                   h: float, scale: float = 1.0) -> float:
    """Share of a flat top, seen from above, lit within a few percent of its median brightness.

    The top is ``footprint`` scaled by ``scale`` about its centre, at height ``h``. A flat top is
    one plane and is lit evenly (≈ 1); the faces of a pyramid, the slope of a cone and the curve
    of a sphere are not.
    """
    outline = geo.footprint_outline(footprint, c.grid, convex=True)
    if len(outline) < 3:
        return 1.0
    centre = outline.mean(0)
    outline = centre + scale * (outline - centre)
    uv = cam.project(np.column_stack([outline, np.full(len(outline), tz + h)])) - geo.PIXEL_CENTRE
    face = np.zeros(c.top_mask.shape, np.uint8)
    cv2.fillConvexPoly(face, np.round(uv * 16).astype(np.int32), 1, shift=4)
    face = cv2.erode(face, np.ones((5, 5), np.uint8)).view(bool) & c.top_mask
    if np.count_nonzero(face) < 20:
        return 1.0
    lum = top_img[face].astype(np.float32) @ np.array([0.299, 0.587, 0.114], np.float32)
    med = float(np.median(lum))
    return float(np.mean(np.abs(lum - med) <= 0.08 * med + 2.0))


def _fit(c: _Candidate, top_img: np.ndarray, top_cam: CameraModel, side_cam: CameraModel, tz: float,
         params: PerceptionParams, profiles: bool = True) -> None:
    """Height, side profile and footprint of one object: the solid that best explains both views.

    Tried: flat-topped (the footprint extruded), frustum, tapering to a point and domed. Only flat
    tops are tried for objects too low for a profile to mean anything, for footprints that are not
    convex and for long thin ones. Where silhouettes alone hardly tell the solids apart (a low
    pyramid seen from above at a slant looks like a low box), the top view decides: an evenly lit
    top is one flat face. With ``profiles`` false only the flat solid is fitted (the first pass,
    whose fits only serve to share the side view out).
    """
    c.fit = {}
    if not c.owned.any():
        c.height, c.profile, c.footprint, c.uniformity = 0.0, "flat", c.base, 1.0
        return
    h, score, fp = _fit_model(c, top_cam, side_cam, tz, "flat")
    c.height, c.profile, c.footprint, c.fit["flat"] = h, "flat", fp, score
    c.uniformity = top_uniformity(c, top_img, top_cam, tz, fp, h)
    (_, _), (w, l), _ = cv2.minAreaRect(np.column_stack(np.nonzero(fp)).astype(np.float32))
    if (not profiles or h < params.min_profile_height or not c.convex
            or max(w, l) > params.max_profile_aspect * max(min(w, l), 1.0)):
        return
    others = {}
    for profile in ("frustum", "tapered", "rounded"):
        others[profile] = _fit_model(c, top_cam, side_cam, tz, profile)
        c.fit[profile] = others[profile][1]
    if c.uniformity >= params.flat_top_uniformity:
        # One evenly lit top: flat, unless another solid explains the side view clearly better.
        best = max(others, key=lambda k: others[k][1])
        if others[best][1] <= c.fit["flat"] + params.flat_top_margin:
            return
    else:
        # Not one flat top. A frustum still has a smaller flat top in the middle, which must be seen.
        h_f, _, fp_f = others["frustum"]
        if top_uniformity(c, top_img, top_cam, tz, fp_f, h_f, scale=0.5) < params.flat_top_uniformity:
            others.pop("frustum")
        best = max(others, key=lambda k: others[k][1])
        if others[best][1] < c.fit["flat"] - params.profile_margin:
            return
    c.height, c.footprint = others[best][0], others[best][2]
    c.profile = best


def _describe(c: _Candidate, views: Views, background: Views, palette: Palette) -> DetectedObject:
    fp: Footprint = measure_footprint(c.footprint, c.grid.res, (c.grid.x0, c.grid.y0))
    m = Measurements(fp, c.height, c.profile, {k: round(float(v), 4) for k, v in c.fit.items()}, round(c.uniformity, 4))
    dim, shape = dimension_and_shape(m)
    inner = cv2.erode(c.top_mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    rgb = representative_colour(views.top[c.top_mask], background.top[c.top_mask], inner[c.top_mask])
    blend = table_blend(views.top[inner if inner.sum() >= 20 else c.top_mask],
                        background.top[inner if inner.sum() >= 20 else c.top_mask])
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
