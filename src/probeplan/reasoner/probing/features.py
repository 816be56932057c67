"""What the robot observed in one probe, as numbers: silhouettes in the captures and its own sensing.

Everything here is computed from a :class:`~probeplan.lab.base.ProbeRecord` alone:
the before / during / after captures of the top and side cameras, the images of
the probing station without the object, the cameras' calibration and the
robot's sensing. Nothing reads an object's specification, label or identity.

The decision tree needs two numbers, each a measure of the object's shape that
the action of its dimension is designed to change, compared across the captures:

- 1D (bend): the spread of the rod's top-view silhouette across its principal
  axis (the square root of the smaller second moment), in units of its spread
  along the axis before the action. A straight rod keeps its small spread (its
  width) whatever its pose, and even with its ends hidden by the grippers; bent
  into an arc it spreads. The change is the spread of the centreline alone:
  the rod's width (its spread before) is taken out in quadrature, so a thick
  hose and a thin wire bent alike read alike.
- 2D (fold): the area of the convex hull of the sheet's top-view footprint, in
  m² from the calibrated camera: the region the sheet spans. Folding one half
  onto the other halves it; lying flat again the sheet spans all of it wherever
  it slid to, and an arm lying across a sheet hides part of it without
  shrinking the region it spans. Changes are fractions of the area before.
  *After* recovery the sheet must also lie flat again: a crease that stays but
  springs partly open returns much of the footprint while its raised half
  stands up off the table, which the side view measures as a rise (in units of
  half the sheet's length). The change after is the larger of the two.
- 3D (push): the object's height. While the pad presses, it hides the pressed
  top from both cameras, so the change *during* is what the robot felt: how
  far the surface gave way after contact, as a fraction of the contact height.
  *After* recovery the pad is gone and the change is the loss of height in the
  side view, converted to metres at the object's place on the table.

``change_during`` is how much the action changed the measure while it acted
(about 0 for a rigid object), ``change_after`` how much of the change was still
there after the robot let go, and ``residual`` their ratio: the part of the
deformation the object kept (about 0 when it recovered, about 1 when it did not).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ...lab.base import PHASES, VIEWS, ProbeRecord
from ...model import Dimension, ProbeAction, ProbeplanError
from ...segmentation import channel_planes


@dataclass(frozen=True)
class SilhouetteParams:
    """How object pixels are told apart from the table, the end effectors and their shadows."""

    #: Chromaticity distance from the table above which a pixel is not table (table colour is far from
    #: every object's, and a shadow or a brighter patch of table keeps its chromaticity).
    chroma: float = 0.055
    #: Brightness relative to the empty station below which a pixel is darker than any shadow (black objects).
    darker: float = 0.30
    #: Plain colour distance from the empty station (0–1) below which a pixel is unchanged.
    unchanged: float = 0.035
    #: End-effector colour, for a record without the robot's own masks: hue band (degrees), minimum saturation
    #: and value of the robot's cyan paint (an object of that colour is then taken for the robot). Edge pixels,
    #: of either mask, are caught by growing it.
    ee_hue: tuple[float, float] = (168.0, 205.0)
    ee_saturation: float = 0.35
    ee_value: float = 0.10
    ee_grow_px: int = 3
    #: Connected pieces smaller than this are noise (antialiased edges, specks), not object.
    min_piece_px: int = 12
    #: … and so are pieces smaller than this fraction of the largest piece.
    min_piece_fraction: float = 0.05
    #: An object must cover at least this many pixels in the before capture of a view to be measured.
    min_object_px: int = 40


PARAMS = SilhouetteParams()


@dataclass
class Silhouette:
    """The object's pixels in one capture of one view, and simple size measures of them."""

    mask: np.ndarray
    area_px: int
    top_row: int
    bottom_row: int
    centroid: tuple[float, float]          # (u, v)
    principal_extent_px: float             # length along the principal axis
    major_var_px2: float                   # second moments along and across the principal axis
    minor_var_px2: float
    hull_area_px: float                    # area of the convex hull: the region the object spans

    @property
    def height_px(self) -> int:
        return self.bottom_row - self.top_row + 1 if self.area_px else 0


# --------------------------------------------------------------------------- pixels


def _check_image(img: object, what: str, shape: tuple[int, ...] | None = None) -> np.ndarray:
    if not isinstance(img, np.ndarray):
        raise ProbeplanError(f"probe record: {what} is not an image (got {type(img).__name__})")
    if img.dtype != np.uint8 or img.ndim != 3 or img.shape[2] != 3 or img.shape[0] < 16 or img.shape[1] < 16:
        raise ProbeplanError(f"probe record: {what} must be an H × W × 3 uint8 image, got {img.dtype} {img.shape}")
    if shape is not None and img.shape != shape:
        raise ProbeplanError(f"probe record: {what} is {img.shape[1]}×{img.shape[0]} but the empty-station "
                             f"image is {shape[1]}×{shape[0]}")
    if int(img.max()) - int(img.min()) < 8:
        raise ProbeplanError(f"probe record: {what} is blank (a single flat colour); the camera saw nothing")
    return img


def end_effector_mask(img: np.ndarray, p: SilhouetteParams = PARAMS) -> np.ndarray:
    """Pixels showing the robot's own cyan end effectors and arms, grown to cover their blended edges."""
    hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)          # OpenCV hue is in [0, 180)
    h = hsv[..., 0].astype(np.float32) * 2.0
    s = hsv[..., 1].astype(np.float32) / 255.0
    v = hsv[..., 2].astype(np.float32) / 255.0
    return grown((h >= p.ee_hue[0]) & (h <= p.ee_hue[1]) & (s >= p.ee_saturation) & (v >= p.ee_value), p)


def _chromaticity(img: np.ndarray) -> np.ndarray:
    """Colour with brightness divided out, as channel planes (3 × H × W; the three sum to 1)."""
    f = channel_planes(img, 4.0)
    return f / (f[0] + f[1] + f[2])


def _distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per pixel, the Euclidean distance between channel planes ``a`` and ``b`` (3 × H × W, or 3 values)."""
    b = np.asarray(b, np.float32).reshape((3,) + (1,) * (a.ndim - 1)) if np.ndim(b) == 1 else b
    d0, d1, d2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)


def table_chromaticity(background: np.ndarray, p: SilhouetteParams = PARAMS, robot: np.ndarray | None = None) -> np.ndarray:
    """The table's colour, brightness divided out: the median chromaticity of the empty station's saturated pixels
    (``robot``: its parked arms, :func:`end_effector_mask` of it unless given)."""
    chroma = _chromaticity(background)
    hsv = cv2.cvtColor(background, cv2.COLOR_RGB2HSV)
    robot = end_effector_mask(background, p) if robot is None else robot
    table = (hsv[..., 1] > 90) & (hsv[..., 2] > 40) & ~robot
    if table.sum() < 0.05 * table.size:
        raise ProbeplanError("probe record: the empty-station image shows no table (too few table-coloured pixels)")
    # a thinned sample of the table is plenty for a median, and much faster
    return np.array([np.median(c[table][::7]) for c in chroma], np.float32)


def empty_station(background: np.ndarray, p: SilhouetteParams = PARAMS, robot: np.ndarray | None = None) -> np.ndarray:
    """The empty station with its parked end effectors (``robot``, found by paint unless given) painted out, from
    the surrounding table or sky.

    The arms move during a probe; where a parked arm stood, a later capture
    shows whatever is behind it, which must not count as a change.
    """
    ee = end_effector_mask(background, p) if robot is None else robot
    if not ee.any():
        return background
    return cv2.inpaint(background, ee.astype(np.uint8), 5, cv2.INPAINT_TELEA)


def grown(mask: np.ndarray, p: SilhouetteParams = PARAMS) -> np.ndarray:
    """``mask`` grown by ``p.ee_grow_px`` pixels, to cover the robot's blended edges."""
    if p.ee_grow_px <= 0:
        return mask
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * p.ee_grow_px + 1, 2 * p.ee_grow_px + 1))
    return cv2.dilate(mask.astype(np.uint8), k) > 0


def object_mask(img: np.ndarray, background: np.ndarray, table: np.ndarray, region: np.ndarray | None = None,
                p: SilhouetteParams = PARAMS, robot: np.ndarray | None = None) -> np.ndarray:
    """Pixels of the object: changed from the empty station, not table-coloured, not the robot.

    ``background`` is the empty station with its arms painted out
    (:func:`empty_station`). A shadow, or table no longer shaded by a moved
    arm, only changes the table's brightness, so it keeps the table's
    chromaticity and is rejected; a black object is caught by being darker
    than any shadow. ``robot`` is where the robot's own model says it is in
    this capture (the record's ``robot_masks``); without it the robot is
    found by its paint (:func:`end_effector_mask`).
    """
    I, B = channel_planes(img), channel_planes(background)
    diff = _distance(I, B) / 255.0
    changed = diff > p.unchanged
    off_table = _distance(_chromaticity(img), table) > p.chroma
    lum_i = (I[0] + I[1] + I[2]) / 3 + 1.0
    lum_b = (B[0] + B[1] + B[2]) / 3 + 1.0
    # darker than any shadow, where the station itself is lit (the side view's sky is black already)
    very_dark = ((lum_i / lum_b) < p.darker) & (lum_b > 30.0)
    m = changed & (off_table | very_dark) & ~(grown(robot, p) if robot is not None else end_effector_mask(img, p))
    if region is not None:
        m &= region
    m = cv2.morphologyEx(m.astype(np.uint8), cv2.MORPH_OPEN, np.ones((2, 2), np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
    if n <= 1:
        return np.zeros(m.shape, bool)
    areas = stats[1:, cv2.CC_STAT_AREA]
    # pieces of the object split by an arm in front of it are large; specks at blended edges are not
    keep = np.zeros(n, bool)
    keep[1:] = areas >= max(p.min_piece_px, p.min_piece_fraction * areas.max())
    return keep[labels]


def table_region(background: np.ndarray, table: np.ndarray, p: SilhouetteParams = PARAMS) -> np.ndarray:
    """Where the table is in a view looking down on it: the convex hull of its table-coloured pixels.

    Seen from above, the object lies on the table, so nothing beyond the
    table's edge (floor, arms parked over it) can be object.
    """
    near = (_distance(_chromaticity(background), table) <= p.chroma).astype(np.uint8)
    contours, _ = cv2.findContours(near, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    hull = cv2.convexHull(np.concatenate(contours))
    out = np.zeros(background.shape[:2], np.uint8)
    cv2.fillConvexPoly(out, hull, 1)
    return out.astype(bool)


def silhouette(mask: np.ndarray) -> Silhouette:
    vs, us = np.nonzero(mask)
    if len(us) < 3:
        return Silhouette(mask, int(len(us)), 0, -1, (math.nan, math.nan), 0.0, 0.0, 0.0, float(len(us)))
    pts = np.stack([us, vs], 1).astype(np.float64)
    c = pts.mean(0)
    cov = np.cov((pts - c).T)
    evals, evecs = np.linalg.eigh(cov)
    axis = evecs[:, 1]
    proj = (pts - c) @ axis
    extent = float(proj.max() - proj.min() + 1.0)
    hull = cv2.convexHull(np.stack([us, vs], 1).astype(np.int32))
    # pixel centres bound the hull; add the half-pixel rim so a solid blob's hull is not smaller than the blob
    hull_area = float(cv2.contourArea(hull) + 0.5 * cv2.arcLength(hull, True) + 1.0)
    return Silhouette(mask, int(len(us)), int(vs.min()), int(vs.max()), (float(c[0]), float(c[1])), extent,
                      float(max(evals[1], 0.0)), float(max(evals[0], 0.0)), max(hull_area, float(len(us))))


# --------------------------------------------------------------------------- metric scale from the cameras


def _top_scale(record: ProbeRecord, u: float, v: float, z: float) -> tuple[np.ndarray, float]:
    """World point under pixel (u, v) of the top camera at height z, and metres per top-view pixel there."""
    cam = record.cameras["top"]
    p0 = cam.pixel_to_plane(u, v, z)
    p1 = cam.pixel_to_plane(u + 1.0, v, z)
    p2 = cam.pixel_to_plane(u, v + 1.0, z)
    return p0, float(math.sqrt(np.linalg.norm(p1 - p0) * np.linalg.norm(p2 - p0)))


def _side_px_per_m(record: ProbeRecord, xy: np.ndarray) -> float:
    """Side-view pixels per metre of height, for a vertical line standing on the table at world (x, y)."""
    cam = record.cameras["side"]
    z = record.table_height
    uv = cam.project(np.array([[xy[0], xy[1], z], [xy[0], xy[1], z + 0.05]]))
    return float(np.linalg.norm(uv[1] - uv[0]) / 0.05)


# --------------------------------------------------------------------------- the features


#: N: a push that never felt more than this gave way under the pad (about a tenth of the push's 22 N limit, twice
#: the 1 N that marks contact above the arm's own servo effort).
GAVE_WAY_FORCE = 2.0
#: A pushed object whose top-view footprint (area or long side) grew past this factor was knocked over, not
#: pressed: squashed clay balls and foams kept 0.75-1.05 of theirs, toppled objects grew 2.3-8 times.
STAYED_PUT = 1.3


def _ratio(a: float, b: float) -> float:
    return float(a / b) if b > 0 else math.nan


def _sensing(record: ProbeRecord) -> dict[str, float]:
    """From the robot's own sensing: how hard it pushed, how far it got, and the stiffness that implies."""
    s = record.sensing
    if len(s.time) == 0:
        raise ProbeplanError("probe record: the sensing series is empty")
    phase = np.asarray(s.phase)
    active = np.isin(phase, ["deform", "hold"])
    if not np.any(active):
        raise ProbeplanError("probe record: the sensing series has no deforming motion (no 'deform' phase)")
    idx = np.nonzero(active)[0]
    pos = np.asarray(s.ee_position, float)
    force = np.asarray(s.force, float)
    out: dict[str, float] = {
        "peak_force_n": float(force[idx].max()),
        "end_force_n": float(force[idx[-1]]),
    }
    cmd = None
    if all(k in s.extra for k in ("cmd_x", "cmd_y", "cmd_z")):
        cmd = np.stack([s.extra["cmd_x"], s.extra["cmd_y"], s.extra["cmd_z"]], 1)
    if record.action is ProbeAction.PUSH:
        # contact onset: the first sample of the deforming motion where the pad feels the object
        onset = max(1.0, 0.1 * out["peak_force_n"])
        touching = idx[force[idx] >= onset]
        z_low = float(pos[idx, 2].min())
        if len(touching):
            z_contact = float(pos[touching[0], 2])
            out["contact_height_m"] = z_contact - record.table_height
            out["indentation_m"] = z_contact - z_low
            out["indentation_fraction"] = _ratio(out["indentation_m"], out["contact_height_m"])
        else:
            out["contact_height_m"] = math.nan
            out["indentation_m"] = 0.0
            out["indentation_fraction"] = 0.0
        # how far the pad went below the top the robot saw (``target.height``, the height the push was planned
        # from): read as the indentation only when the pad barely felt anything (see _barely_felt)
        out["below_top_m"] = record.target.height - (z_low - record.table_height)
        travel = out["indentation_m"]
        commanded = (float(cmd[idx[0], 2] - cmd[idx, 2].min()) if cmd is not None else math.nan)
    else:
        travel = float(np.linalg.norm(pos[idx[-1]] - pos[idx[0]]))
        commanded = float(np.linalg.norm(cmd[idx[-1]] - cmd[idx[0]])) if cmd is not None else math.nan
    # how many grippers held the object while it was being deformed (reported by the grippers themselves)
    held = s.extra.get("grippers_closed", s.extra.get("grasped"))
    if held is not None and len(held) == len(phase):
        out["grippers_closed"] = float(np.median(np.asarray(held, float)[idx]))
    if record.action is not ProbeAction.PUSH:
        out["grasp_change"] = _grasp_change(s, idx, pos, held)
    if "commanded_travel" in s.extra and len(s.extra["commanded_travel"]):
        commanded = float(s.extra["commanded_travel"][0])
    out["commanded_travel_m"] = commanded
    _set_travel(out, travel)
    return out


def _set_travel(f: dict[str, float], travel: float) -> None:
    """How far the acting end effector got, and what follows from it: the share of the commanded travel (NaN when
    that is unknown) and the stiffness the end force implies."""
    f["travel_m"] = travel
    f["travel_ratio"] = _ratio(travel, f["commanded_travel_m"])
    f["stiffness_n_per_m"] = _ratio(f["end_force_n"], max(travel, 1e-4))


def _grasp_change(s, idx: np.ndarray, pos: np.ndarray, held) -> float:
    """How much the distance between the two hands holding the object changed while it was bent or folded.

    Bend and fold hold the object in both grippers and carry one of them towards the other (a bend to
    about 0.67 of the distance, a fold over onto the other edge). A part that does not give way keeps the
    distance between the points it is held at, whatever the arms do; one that gives way lets the hands come
    together. ``1 − distance at the end of the hold / distance when the motion began``: about 0 for a rigid
    object, about 0.3 for a full bend and 0.9 for a full fold. It is what the robot feels from its own two
    hands, so the grippers hiding a tightly bent rod from the top camera do not hide it. Only meaningful
    while both grippers hold the object (NaN otherwise: a hand holding nothing moves freely).
    """
    if held is None or len(held) != len(pos) or not all(k in s.extra for k in ("other_x", "other_y", "other_z")):
        return math.nan
    if float(np.min(np.asarray(held, float)[idx])) < 2:
        return math.nan
    other = np.stack([s.extra["other_x"], s.extra["other_y"], s.extra["other_z"]], 1)
    if len(other) != len(pos):
        return math.nan
    d0 = float(np.linalg.norm(pos[idx[0]] - other[idx[0]]))
    d1 = float(np.linalg.norm(pos[idx[-1]] - other[idx[-1]]))
    return 1.0 - d1 / d0 if d0 > 1e-6 else math.nan


def measure(record: ProbeRecord, dimension: Dimension, p: SilhouetteParams = PARAMS) -> dict:
    """Every number the decision tree may use, for the object of ``dimension`` probed in ``record``.

    Raises :class:`ProbeplanError` when the record cannot be measured: a missing
    or malformed image, a blank capture, no object in the before capture, or an
    action that does not match the dimension.
    """
    dimension = Dimension(dimension)
    expected = ProbeAction.for_dimension(dimension)        # the record must show the action of the dimension
    if record.action is not expected:
        raise ProbeplanError(f"probe record: a {dimension.value} object is probed by "
                             f"{expected.value}, but the record shows {record.action.value}")
    sil: dict[str, dict[str, Silhouette]] = {}
    for view in VIEWS:
        if view not in record.background or view not in record.cameras:
            raise ProbeplanError(f"probe record: no empty-station image or camera for the {view} view")
        raw_bg = _check_image(record.background[view], f"the empty-station {view} image")
        parked = end_effector_mask(raw_bg, p)             # the empty station's parked arms, if it shows any
        table = table_chromaticity(raw_bg, p, parked)
        bg = empty_station(raw_bg, p, parked)
        # seen from above, only the table can hold the object; from the side it may stand up into the sky
        region = table_region(raw_bg, table, p) if view == "top" else None
        sil[view] = {}
        for phase in PHASES:
            img = record.images.get(phase, {}).get(view)
            if img is None:
                raise ProbeplanError(f"probe record: no {phase} image from the {view} camera")
            img = _check_image(img, f"the {phase} {view} image", bg.shape)
            robot = record.robot_masks.get(phase, {}).get(view)
            if robot is not None and np.shape(robot) != img.shape[:2]:
                raise ProbeplanError(f"probe record: the robot's mask of the {phase} {view} image is "
                                     f"{np.shape(robot)}, not the image's {img.shape[:2]}")
            sil[view][phase] = silhouette(object_mask(img, bg, table, region, p,
                                                      robot=None if robot is None else np.asarray(robot, bool)))
        if sil[view]["before"].area_px < p.min_object_px:
            raise ProbeplanError(f"probe record: no object visible in the before {view} image "
                                 f"({sil[view]['before'].area_px} object pixels)")

    top, side = sil["top"], sil["side"]
    feats: dict[str, float] = {}
    # the spread across the principal axis, in units of the spread along it before the action: a straight rod
    # keeps it (its width) when it slides, turns or has its ends hidden by the grippers; an arc widens it
    along_before = math.sqrt(max(top["before"].major_var_px2, 1e-9))
    # metric sizes, from the calibrated cameras at the object's place on the table
    for phase in PHASES:
        t, s = top[phase], side[phase]
        if t.area_px:
            xy, m_per_px = _top_scale(record, *t.centroid, record.table_height)
            feats[f"{phase}_area_m2"] = t.area_px * m_per_px ** 2
            feats[f"{phase}_hull_area_m2"] = t.hull_area_px * m_per_px ** 2
            feats[f"{phase}_length_m"] = t.principal_extent_px * m_per_px
            feats[f"{phase}_spread"] = math.sqrt(t.minor_var_px2) / along_before
            feats[f"{phase}_height_m"] = s.height_px / _side_px_per_m(record, xy[:2]) if s.area_px else 0.0
        else:
            feats[f"{phase}_area_m2"] = feats[f"{phase}_length_m"] = feats[f"{phase}_height_m"] = 0.0
            feats[f"{phase}_hull_area_m2"] = 0.0
            feats[f"{phase}_spread"] = 0.0
        feats[f"{phase}_side_area_px"] = float(s.area_px)
        feats[f"{phase}_top_area_px"] = float(t.area_px)

    feats["rise_after_m"] = feats["after_height_m"] - feats["before_height_m"]
    feats.update(_sensing(record))
    if record.action is ProbeAction.PUSH:
        _barely_felt(feats, record.target.height)
    # bending and folding hold the object in both grippers; pushing holds nothing
    feats["grippers_needed"] = 0.0 if record.action is ProbeAction.PUSH else 2.0
    feats.update(_changes(feats, dimension))
    return feats


def _barely_felt(f: dict[str, float], seen_height: float) -> None:
    """A push whose pad went its whole way down feeling next to nothing (under :data:`GAVE_WAY_FORCE`).

    What it pressed gave way under about the force that marks contact (a 1 cm ball of clay, a finger-thin foam
    stick), so the onset came late or never and the indentation after it reads about 0. It gave at least as far
    as the pad went below the top the robot saw (``seen_height`` above the table), and that is the indentation
    then, over that height; anything firm stops the pad with more force. An object the pad knocked over gave no
    resistance either, but it is no longer where it stood: seen from above it lies over more of the table (a
    toppled 13 cm box over 2.3 times its footprint).
    Its footprint must stay within :data:`STAYED_PUT` of the one before, or the push is read as felt.
    """
    if f["peak_force_n"] >= GAVE_WAY_FORCE or not f["below_top_m"] > f["indentation_m"]:
        return
    grew = max(_ratio(f["after_top_area_px"], f["before_top_area_px"]), _ratio(f["after_length_m"], f["before_length_m"]))
    if not grew <= STAYED_PUT:
        return
    f["indentation_m"] = f["below_top_m"]
    f["indentation_fraction"] = _ratio(f["below_top_m"], seen_height)
    _set_travel(f, f["below_top_m"])


#: What ``change_during`` and ``change_after`` are measured on, per dimension (for the evidence).
PRINCIPAL_MEASURE = {
    Dimension.D1: "top-view spread of the rod's centreline across its axis (silhouette spread with the rod's own "
                  "width taken out in quadrature), per spread along it before",
    Dimension.D2: "area of the top-view footprint's convex hull (fraction lost since before); after, also the "
                  "side-view rise of the sheet off the table (per half its length), whichever is larger",
    Dimension.D3: "height: sensed indentation fraction during, side-view height lost after",
}


def centreline_spread(spread: float, straight: float) -> float:
    """The spread of a rod's centreline across its axis, from its silhouette's ``spread`` and its spread straight.

    A straight rod's silhouette spreads across its axis by its width alone (``straight``, measured before the
    action); bent, its centreline spreads too, and the two variances add. The square root of the difference
    is the centreline's own spread, signed (negative when the silhouette came out narrower than before,
    which only noise or occlusion can do).
    """
    d = spread * spread - straight * straight
    return math.copysign(math.sqrt(abs(d)), d)


def _changes(f: dict[str, float], dimension: Dimension) -> dict:
    """How much the action changed the object's principal measure, during it and after recovery."""
    out: dict = {"principal_measure": PRINCIPAL_MEASURE[dimension]}
    if dimension is Dimension.D1:
        # bending turns a straight silhouette into an arc, which spreads across its principal axis. The
        # silhouette's spread is the centreline's and the rod's own width's together (variances add), so the
        # width is taken out: what is left is how far the centreline left a straight line, the same for a
        # 3 mm wire and a 2 cm hose
        out["image_change_during"] = centreline_spread(f["during_spread"], f["before_spread"])
        out["change_after"] = centreline_spread(f["after_spread"], f["before_spread"])
    elif dimension is Dimension.D2:
        # folding lays one half on the other: the region the sheet spans halves; flat again, it spans all of
        # it. The hull, not the visible pixels: an arm lying across a sheet that did not fold hides part of it
        # without shrinking the region it spans
        out["image_change_during"] = 1.0 - _ratio(f["during_hull_area_m2"], f["before_hull_area_m2"])
        out["footprint_change_after"] = 1.0 - _ratio(f["after_hull_area_m2"], f["before_hull_area_m2"])
        # a crease that stays but springs partly open gives back much of the footprint, yet its raised half
        # no longer lies on the table: the side view sees the sheet stand up. The rise is counted in units
        # of half the sheet's length, the height its folded half reaches standing upright
        out["lift_after"] = _ratio(max(f["rise_after_m"], 0.0), 0.5 * f["before_length_m"])
        out["change_after"] = max(out["footprint_change_after"], out["lift_after"])
    else:
        # the pad hides the pressed top from both cameras while it pushes, but the robot feels it:
        # how far the surface gave way after contact, as a fraction of the height where contact began
        out["image_change_during"] = 1.0 - _ratio(f["during_height_m"], f["before_height_m"])
        out["change_during"] = f["indentation_fraction"]
        out["change_after"] = 1.0 - _ratio(f["after_height_m"], f["before_height_m"])
    if dimension is not Dimension.D3:
        # the shape changed if the cameras saw it change or the hands felt it: the grippers hide the ends of a
        # bent rod (all of a short one bent tight), but a rod that gave way let the hands come together
        felt = f.get("grasp_change", math.nan)
        out["change_during"] = max(out["image_change_during"], felt) if math.isfinite(felt) else out["image_change_during"]
    # the part of the deformation that stayed once the robot let go (0: all of it recovered), in the measure the
    # change after is measured in
    out["residual_base"] = out["image_change_during"] if dimension is not Dimension.D3 else out["change_during"]
    out["residual"] = residual(out, 1e-3)
    return out


def residual(changes: dict, floor: float) -> float:
    """The part of the change during the action that was still there after recovery: change after / change during,
    both in the measure the change after is seen in (``residual_base``).

    ``floor`` bounds the change during from below. The decision tree asks this only of an object whose shape
    changed, that is whose change during was above the first node's threshold; the cameras can see less than
    that when the grippers hide the bent part (a short rod bent tight under them), never more, so the tree
    passes its threshold as the floor.
    """
    return _ratio(max(changes["change_after"], 0.0), max(changes["residual_base"], floor))
