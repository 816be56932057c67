"""Laying objects out on the table: no two footprints overlap, and every object stays visible in both views."""

from __future__ import annotations

import math

import numpy as np

from ..model import ProbeplanError
from .base import CameraModel
from .spec import ObjectSpec


def _corners(center, size, yaw) -> np.ndarray:
    """Corners of an oriented rectangle of full ``size`` (x, y)."""
    hx, hy = size[0] / 2, size[1] / 2
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(center)


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test for two convex polygons."""
    for poly in (a, b):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([-e[1], e[0]])
            pa, pb = a @ n, b @ n
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _box_corners3d(center, size, yaw, table_h) -> np.ndarray:
    rect = _corners(center, size[:2], yaw)
    return np.array([[x, y, table_h + z] for x, y in rect for z in (0.0, size[2])])


def _bbox(uv: np.ndarray) -> tuple[float, float, float, float]:
    return float(uv[:, 0].min()), float(uv[:, 1].min()), float(uv[:, 0].max()), float(uv[:, 1].max())


def _inter(a, b) -> float:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(w, 0.0) * max(h, 0.0)


def side_occlusion(boxes: list[np.ndarray], side: CameraModel) -> list[float]:
    """For each object, the fraction of its side-view box covered by the boxes of objects nearer the camera."""
    T = np.asarray(side.world_to_camera)
    depth = [float(np.mean(b @ T[:3, :3].T + T[:3, 3], axis=0)[2]) for b in boxes]
    rects = [_bbox(side.project(b)) for b in boxes]
    out = []
    for i, ri in enumerate(rects):
        area = max((ri[2] - ri[0]) * (ri[3] - ri[1]), 1e-9)
        covered = sum(_inter(ri, rects[j]) for j in range(len(rects)) if j != i and depth[j] < depth[i])
        out.append(min(covered / area, 1.0))
    return out


def lay_out(specs: list[ObjectSpec], cfg: dict, rng: np.random.Generator,
            cameras: dict[str, CameraModel]) -> list[tuple[tuple[float, float], float]]:
    """Positions (x, y) and yaws for ``specs``, in their order."""
    lay, table, binc = cfg["layout"], cfg["table"], cfg["bin"]
    (x0, x1), (y0, y1) = lay["area"]
    margin = lay["margin"]
    half = np.array(table["size"]) / 2 - 0.02
    bin_poly = _corners(binc["center"], np.array(binc["size"][:2]) + 2 * margin, 0.0)
    sizes = [np.array(s.geometry.extents()) for s in specs]
    order = sorted(range(len(specs)), key=lambda i: -sizes[i][0] * sizes[i][1])
    for _restart in range(30):
        polys: dict[int, np.ndarray] = {}
        poses: dict[int, tuple[tuple[float, float], float]] = {}
        ok = True
        for i in order:
            for _ in range(lay["attempts"]):
                c = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
                yaw = float(rng.uniform(-math.pi, math.pi))
                poly = _corners(c, sizes[i][:2], yaw)
                grown = _corners(c, sizes[i][:2] + 2 * margin, yaw)
                if np.any(np.abs(poly) > half) or _overlap(grown, bin_poly):
                    continue
                if any(_overlap(grown, p) for p in polys.values()):
                    continue
                polys[i], poses[i] = poly, (c, yaw)
                break
            else:
                ok = False
                break
        if not ok:
            continue
        boxes = [_box_corners3d(poses[i][0], sizes[i], poses[i][1], table["height"]) for i in range(len(specs))]
        if max(side_occlusion(boxes, cameras["side"]), default=0.0) > lay["max_side_occlusion"]:
            continue
        if not all(_inside_image(b, cam) for b in boxes for cam in cameras.values()):
            continue
        return [poses[i] for i in range(len(specs))]
    raise ProbeplanError(f"cannot lay out {len(specs)} objects on the table without overlap "
                         f"({', '.join(s.name for s in specs)}); try fewer or smaller objects")


def _inside_image(corners: np.ndarray, cam: CameraModel, border: float = 4.0) -> bool:
    uv = cam.project(corners)
    return bool(np.all(uv[:, 0] > border) and np.all(uv[:, 0] < cam.width - border)
                and np.all(uv[:, 1] > border) and np.all(uv[:, 1] < cam.height - border))
