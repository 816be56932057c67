"""Which solid explains an object's two views: its height, side profile and footprint.

Four solids are tried, each a cross-section that shrinks with height in its own
way (``geometry.PROFILES``): flat-topped, frustum, tapering to a point, domed.
Each is fitted to the side pixels the object owns; the top view settles what
silhouettes cannot (an evenly lit top is one flat face).
"""

from __future__ import annotations

import cv2
import numpy as np

from ...lab.base import CameraModel
from . import geometry as geo
from .candidate import Candidate
from .params import PerceptionParams


def _walls_removed(c: Candidate, cam: CameraModel, tz: float, h: float) -> np.ndarray:
    """The footprint of a flat-topped object of height ``h``: table points seen from above at foot and top.

    Off the top camera's axis a tall object shows its walls too; those points are seen at the
    table but not at the height of the top face.
    """
    if h < 0.003:
        return c.base
    fp = c.base & c.grid.rectify(c.top_mask, cam, tz + h)
    return fp if np.count_nonzero(fp) >= 0.25 * np.count_nonzero(c.base) else c.base


def _model_footprint(c: Candidate, cam: CameraModel, tz: float, profile: str, h: float) -> np.ndarray:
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


def _solid(c: Candidate, cam: CameraModel, tz: float, profile: str, h: float,
           convex: bool) -> tuple[np.ndarray, np.ndarray]:
    """(footprint, world outline) of the solid of this profile and height, remembered on the candidate.

    Both depend only on the top view (``c.base``, ``c.top_mask``), which the fitting passes never
    change, so each solid tried is worked out once per object, not once per pass; a cone's or
    frustum's footprint does not depend on its height at all.
    """
    key = (profile, h if profile in ("flat", "rounded") else None, convex)
    if key not in c.solids:
        fp = _model_footprint(c, cam, tz, profile, h)
        c.solids[key] = (fp, geo.footprint_outline(fp, c.grid, convex=convex))
    return c.solids[key]


def _fit_model(c: Candidate, top_cam: CameraModel, side_cam: CameraModel, tz: float,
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
        fp, outline = _solid(c, top_cam, tz, profile, h, convex)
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


def top_uniformity(c: Candidate, top_img: np.ndarray, cam: CameraModel, tz: float, footprint: np.ndarray,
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


def fit(c: Candidate, top_img: np.ndarray, top_cam: CameraModel, side_cam: CameraModel, tz: float,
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
