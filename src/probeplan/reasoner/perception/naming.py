"""Offline naming: ``color_dimension_shape`` from metric measurements (definitions of paper appendix B).

Dimension (what the definitions say, made measurable):

* **1D** — long and thin in both other extents: the object's length is at least
  ``ELONGATION`` times both its width and its height, and it encloses no hole.
* **2D** — no height to speak of: the height is at most ``FLATNESS`` of the
  footprint's width (the short side of its outline; or under ``FLAT_ABS``
  metres), and it is not 1D.
* **3D** — everything else.

Shape comes from the footprint seen from above (round, rectangular, triangular,
other polygon, or with a hole) and, for 3D objects, from the side profile, i.e.
which solid explains the views best: ``flat`` (the footprint extruded:
prisms), ``frustum`` (shrinking to a smaller top), ``tapered`` (shrinking to a
point: cones and pyramids) or ``rounded`` (widest half-way up: spheres). A
frustum with a round outline has two parallel circular faces joined by a curved
one, which is the definition of a cylinder; with flat faces it is a polyhedron.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import cv2
import numpy as np

from ...model import SHAPES, Dimension

ELONGATION = 5.0        # 1D: length ≥ this × max(width, height)
FLATNESS = 0.12         # 2D: height ≤ this × width …
FLAT_ABS = 0.004        # … or height ≤ this many metres
HOLE_FRACTION = 0.04    # a hole larger than this share of the outline's area is a real hole (a loop)
ROUND_DEVIATION = 0.033 # round: RMS distance of the outline from its best circle / radius below this …
ROUND_AXES = 0.85       # … and the fitted ellipse's minor/major axis ratio above this …
ROUND_CORNERS = 11      # … and at least this many corners left when the outline is simplified (a hexagon: 6),
ROUND_SURE = 0.025      # unless the RMS distance is below this (a regular hexagon: 0.043, an octagon: 0.024)
RECT_FILL = 0.88        # rectangle: fills at least this share of its minimum-area rectangle
TRIANGLE_FILL = 0.88    # triangle: fills at least this share of its minimum enclosing triangle
CUBE_RATIO = 1.2        # cube: longest / shortest of its three extents at most this
SPHERE_RATIO = (0.7, 1.3)  # sphere: height / diameter in this range


@dataclass(frozen=True)
class Footprint:
    """What the object's outline seen from above measures, in metres (and plain ratios)."""

    length: float            # long side of the minimum-area rectangle
    width: float             # short side
    orientation: float       # world angle of the long side, radians in [0, π)
    area: float
    thickness: float         # diameter of the largest disc that fits inside: the width of a thin thing
    path_length: float       # area / thickness: the length of a thin thing, even when curved
    hole_fraction: float
    radial_deviation: float  # RMS distance of the outline from its least-squares circle, / radius
    axis_ratio: float
    rect_fill: float
    triangle_fill: float
    vertices: int            # corners of the convex outline
    solidity: float
    centroid: tuple[float, float]   # world x, y

    @property
    def outline_class(self) -> str:
        """round · rectangle · triangle · polygon · loop."""
        if self.hole_fraction > HOLE_FRACTION:
            return "loop"
        if self.axis_ratio > ROUND_AXES and (self.radial_deviation < ROUND_SURE or (
                self.radial_deviation < ROUND_DEVIATION and self.vertices >= ROUND_CORNERS)):
            return "round"
        if self.rect_fill >= RECT_FILL:
            return "rectangle"
        if self.triangle_fill >= TRIANGLE_FILL and self.vertices <= 4:
            return "triangle"
        return "polygon"


def measure_footprint(mask: np.ndarray, res: float, origin: tuple[float, float]) -> Footprint:
    """Measure a footprint raster (True inside) whose cell (row i, col j) is world (x0 + j·res, y0 + i·res)."""
    m = mask.astype(np.uint8)
    contours, hierarchy = cv2.findContours(m, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    if not contours:
        raise ValueError("empty footprint")
    outer_i = max((i for i in range(len(contours)) if hierarchy[0][i][3] < 0), key=lambda i: cv2.contourArea(contours[i]))
    outer = contours[outer_i]
    outer_area = max(cv2.contourArea(outer), 1.0)
    holes = sum(cv2.contourArea(contours[i]) for i in range(len(contours)) if hierarchy[0][i][3] == outer_i)
    area_px = float(m.sum())

    (cx, cy), (w, h), ang = cv2.minAreaRect(outer)
    length, width = max(w, h), min(w, h)
    angle = np.radians(ang if w >= h else ang + 90.0) % np.pi

    dist = cv2.distanceTransform(np.pad(m, 1), cv2.DIST_L2, 5)
    thickness_px = 2.0 * float(dist.max())

    pts = outer[:, 0].astype(float)
    mom = cv2.moments(outer)
    c = np.array([mom["m10"] / mom["m00"], mom["m01"] / mom["m00"]]) if mom["m00"] > 0 else pts.mean(0)
    radial_dev = _circle_rms(pts)
    if len(outer) >= 5:
        (_, _), (ea, eb), _ = cv2.fitEllipse(outer)
        axis_ratio = float(min(ea, eb) / max(ea, eb, 1e-9))
    else:
        axis_ratio = 0.0

    hull = cv2.convexHull(outer)
    hull_area = max(cv2.contourArea(hull), 1.0)
    r_equiv = np.sqrt(hull_area / np.pi)
    poly = cv2.approxPolyDP(hull, max(1.0, 0.05 * r_equiv), True)
    rect_fill = outer_area / max(w * h, 1.0)
    try:
        tri_area, _ = cv2.minEnclosingTriangle(hull.astype(np.float32))
        triangle_fill = outer_area / max(float(tri_area), 1.0)
    except cv2.error:
        triangle_fill = 0.0

    x0, y0 = origin
    return Footprint(
        length=length * res, width=width * res, orientation=float(angle), area=area_px * res * res,
        thickness=thickness_px * res, path_length=area_px / max(thickness_px, 1.0) * res,
        hole_fraction=float(holes / outer_area), radial_deviation=radial_dev, axis_ratio=axis_ratio,
        rect_fill=float(rect_fill), triangle_fill=float(triangle_fill), vertices=int(len(poly)),
        solidity=float(outer_area / hull_area), centroid=(x0 + c[0] * res, y0 + c[1] * res),
    )


def _circle_rms(pts: np.ndarray) -> float:
    """RMS distance of points from their least-squares circle, as a share of its radius (a hexagon: 0.043)."""
    A = np.column_stack([2 * pts, np.ones(len(pts))])
    sol, *_ = np.linalg.lstsq(A, (pts ** 2).sum(1), rcond=None)
    centre = sol[:2]
    r = float(np.sqrt(max(sol[2] + centre @ centre, 1e-12)))
    res = np.linalg.norm(pts - centre, axis=1) - r
    return float(np.sqrt(np.mean(res ** 2)) / r)


@dataclass(frozen=True)
class Measurements:
    """Everything naming uses: the footprint, the height and the side profile."""

    footprint: Footprint
    height: float
    profile: str             # flat · frustum · tapered · rounded: the solid that best explains the views
    fit: dict[str, float] = field(default_factory=dict)   # profile → its overlap with the side view (Dice)
    top_uniformity: float = 1.0   # share of its top, seen from above, lit evenly (a flat top: ≈ 1)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["footprint"]["outline_class"] = self.footprint.outline_class
        return d


def dimension_of(m: Measurements) -> Dimension:
    fp = m.footprint
    thin = max(fp.thickness, m.height, 1e-6)
    if fp.path_length >= ELONGATION * thin and fp.hole_fraction <= HOLE_FRACTION:
        return Dimension.D1
    if m.height <= max(FLAT_ABS, FLATNESS * fp.width):
        return Dimension.D2
    return Dimension.D3


def shape_of(m: Measurements, dim: Dimension) -> str:
    outline = m.footprint.outline_class
    if dim is Dimension.D1:
        return "line"
    if dim is Dimension.D2:
        return {"loop": "loop", "round": "circle", "rectangle": "rectangle", "triangle": "triangle"}.get(outline, "polygon")
    if m.profile == "tapered":
        return "cone" if outline == "round" else "pyramid"
    if m.profile == "frustum":
        return "cylinder" if outline == "round" else "polyhedron"
    if m.profile == "rounded":
        if outline != "round":
            return "polyhedron"
        # A sphere is about as tall as it is wide; a round thing with a domed top otherwise is a cylinder.
        return "sphere" if SPHERE_RATIO[0] <= m.height / max(m.footprint.length, 1e-6) <= SPHERE_RATIO[1] else "cylinder"
    if outline == "round":
        return "cylinder"
    if outline == "rectangle":
        extents = sorted([m.footprint.length, m.footprint.width, m.height])
        return "cube" if extents[2] <= CUBE_RATIO * extents[0] else "cuboid"
    return "polyhedron"


def dimension_and_shape(m: Measurements) -> tuple[Dimension, str]:
    dim = dimension_of(m)
    shape = shape_of(m, dim)
    assert shape in SHAPES[dim]
    return dim, shape
