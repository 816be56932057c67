"""A tiny flat-shading renderer of solids on a table, seen by calibrated cameras.

Perception must work on any pair of calibrated views, not only on the
simulator's. This renderer draws simple solids (boxes, prisms, cylinders,
cones, pyramids, spheres, rods, sheets) with painter's-algorithm face order,
Lambert shading, hard shadows on the table and alpha blending, so perception
can be exercised on scenes whose geometry is known exactly and that no one
tuned it for.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from ...lab.base import CameraModel, Views


def look_at(name: str, eye, target, *, fov_y_deg: float, width: int = 640, height: int = 480,
            up=(0.0, 0.0, 1.0)) -> CameraModel:
    """A pinhole camera at ``eye`` looking at ``target`` (OpenCV axes: x right, y down, z forward)."""
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    fwd = target - eye
    fwd /= np.linalg.norm(fwd)
    if abs(fwd @ up) > 0.999:  # looking straight along ``up``: pick another reference direction
        up = np.array([0.0, 1.0, 0.0])
    right = np.cross(fwd, up)
    right /= np.linalg.norm(right)
    down = np.cross(fwd, right)
    R = np.stack([right, down, fwd])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = -R @ eye
    f = 0.5 * height / np.tan(np.radians(fov_y_deg) / 2)
    K = ((f, 0.0, width / 2), (0.0, f, height / 2), (0.0, 0.0, 1.0))
    return CameraModel(name, width, height, K, tuple(tuple(r) for r in T))


@dataclass
class Solid:
    """A closed convex mesh with one colour (RGB 0–1) and opacity."""

    vertices: np.ndarray          # (N, 3) world metres
    faces: list[tuple[int, ...]]  # convex planar polygons, counter-clockwise seen from outside
    rgb: tuple[float, float, float]
    alpha: float = 1.0


def _place(local: np.ndarray, x: float, y: float, z0: float, yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return local @ rot.T + np.array([x, y, z0])


def prism(outline: np.ndarray, height: float, *, top_scale: float = 1.0) -> tuple[np.ndarray, list]:
    """Extrude a counter-clockwise outline (M × 2) to ``height``; ``top_scale`` < 1 tapers it (0 → apex)."""
    m = len(outline)
    bottom = np.column_stack([outline, np.zeros(m)])
    if top_scale <= 1e-6:
        verts = np.vstack([bottom, [[0.0, 0.0, height]]])
        faces = [tuple(range(m - 1, -1, -1))] + [(i, (i + 1) % m, m) for i in range(m)]
        return verts, faces
    top = np.column_stack([outline * top_scale, np.full(m, height)])
    verts = np.vstack([bottom, top])
    faces = [tuple(range(m - 1, -1, -1)), tuple(range(m, 2 * m))]
    faces += [(i, (i + 1) % m, m + (i + 1) % m, m + i) for i in range(m)]
    return verts, faces


def regular_polygon(n: int, radius: float, phase: float = 0.0) -> np.ndarray:
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.column_stack([radius * np.cos(a), radius * np.sin(a)])


def rectangle(sx: float, sy: float) -> np.ndarray:
    return np.array([[-sx / 2, -sy / 2], [sx / 2, -sy / 2], [sx / 2, sy / 2], [-sx / 2, sy / 2]])


def sphere_mesh(radius: float, n: int = 24) -> tuple[np.ndarray, list]:
    rings = n // 2
    verts = [[0.0, 0.0, 0.0]]
    for i in range(1, rings):
        th = np.pi * i / rings
        for j in range(n):
            ph = 2 * np.pi * j / n
            verts.append([radius * np.sin(th) * np.cos(ph), radius * np.sin(th) * np.sin(ph), radius * (1 - np.cos(th))])
    verts.append([0.0, 0.0, 2 * radius])
    verts = np.asarray(verts)
    top = len(verts) - 1
    faces = [(0, 1 + (j + 1) % n, 1 + j) for j in range(n)]
    for i in range(rings - 2):
        a, b = 1 + i * n, 1 + (i + 1) * n
        faces += [(a + j, a + (j + 1) % n, b + (j + 1) % n, b + j) for j in range(n)]
    last = 1 + (rings - 2) * n
    faces += [(last + j, last + (j + 1) % n, top) for j in range(n)]
    return verts, faces


def make_solid(kind: str, size: tuple[float, ...], rgb, *, x: float = 0.0, y: float = 0.0, yaw: float = 0.0,
               table_z: float = 0.0, alpha: float = 1.0) -> Solid:
    """Build one solid standing on the table at (x, y).

    kinds and sizes: box (sx, sy, sz) · cylinder (d, h) · cone (d, h) · sphere (d,) · pyramid (side, h) ·
    prism_n (n, d, h) · rod (length, thickness) · sheet (sx, sy, thickness) · disc (d, thickness) ·
    triangle (side, thickness) · ring (outer d, width, thickness: drawn as 4 boxes, square ring).
    """
    if kind == "box":
        v, f = prism(rectangle(size[0], size[1]), size[2])
    elif kind == "cylinder":
        v, f = prism(regular_polygon(48, size[0] / 2), size[1])
    elif kind == "cone":
        v, f = prism(regular_polygon(48, size[0] / 2), size[1], top_scale=0.0)
    elif kind == "pyramid":
        v, f = prism(rectangle(size[0], size[0]), size[1], top_scale=0.0)
    elif kind == "prism_n":
        v, f = prism(regular_polygon(int(size[0]), size[1] / 2), size[2])
    elif kind == "sphere":
        v, f = sphere_mesh(size[0] / 2)
    elif kind == "rod":
        v, f = prism(rectangle(size[0], size[1]), size[1])
    elif kind == "sheet":
        v, f = prism(rectangle(size[0], size[1]), size[2])
    elif kind == "disc":
        v, f = prism(regular_polygon(48, size[0] / 2), size[1])
    elif kind == "triangle":
        v, f = prism(regular_polygon(3, size[0] / np.sqrt(3)), size[1])
    else:
        raise ValueError(f"unknown solid kind {kind!r}")
    return Solid(_place(v, x, y, table_z, yaw), f, tuple(rgb), alpha)


@dataclass
class SyntheticScene:
    """A table with solids and two cameras; :meth:`render` gives :class:`Views`."""

    cameras: dict[str, CameraModel]
    solids: list[Solid] = field(default_factory=list)
    table_rgb: tuple[float, float, float] = (0.30, 0.45, 0.40)
    floor_rgb: tuple[float, float, float] = (0.15, 0.15, 0.15)
    table_half: tuple[float, float] = (0.6, 0.45)
    table_z: float = 0.0
    light_dir: tuple[float, float, float] = (0.3, -0.4, -1.0)   # direction the light travels
    ambient: float = 0.45
    shadows: bool = True

    def render(self, empty: bool = False) -> Views:
        images = {name: self._render_view(cam, [] if empty else self.solids) for name, cam in self.cameras.items()}
        return Views(images, dict(self.cameras), self.table_z)

    # -- internals -------------------------------------------------------------------------------
    def _shade(self, rgb, normal) -> np.ndarray:
        light = -np.asarray(self.light_dir, float)
        light /= np.linalg.norm(light)
        k = self.ambient + (1 - self.ambient) * max(0.0, float(normal @ light))
        return np.clip(np.asarray(rgb) * k, 0, 1)

    def _render_view(self, cam: CameraModel, solids: list[Solid]) -> np.ndarray:
        img = np.empty((cam.height, cam.width, 3), np.float32)
        img[:] = self.floor_rgb
        hx, hy = self.table_half
        corners = np.array([[-hx, -hy, self.table_z], [hx, -hy, self.table_z], [hx, hy, self.table_z], [-hx, hy, self.table_z]])
        table_col = self._shade(self.table_rgb, np.array([0, 0, 1.0]))
        self._fill(img, cam.project(corners), table_col, 1.0)
        if self.shadows:
            for s in solids:
                self._shadow(img, cam, s, table_col)
        T = np.asarray(cam.world_to_camera)
        centre = -T[:3, :3].T @ T[:3, 3]
        polys = []
        for s in solids:
            for face in s.faces:
                pts = s.vertices[list(face)]
                n = np.cross(pts[1] - pts[0], pts[2] - pts[0])
                nn = np.linalg.norm(n)
                if nn < 1e-12:
                    continue
                n /= nn
                if n @ (centre - pts.mean(0)) <= 0:   # back face
                    continue
                depth = float(np.linalg.norm(pts.mean(0) - centre))
                polys.append((depth, cam.project(pts), self._shade(s.rgb, n), s.alpha))
        for _, uv, col, alpha in sorted(polys, key=lambda p: -p[0]):
            self._fill(img, uv, col, alpha)
        return (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8)

    def _shadow(self, img, cam, solid: Solid, table_col) -> None:
        d = np.asarray(self.light_dir, float)
        t = (solid.vertices[:, 2] - self.table_z) / -d[2]
        ground = solid.vertices + t[:, None] * d
        hull = cv2.convexHull(cam.project(ground).astype(np.float32))[:, 0]
        self._fill(img, hull, table_col * self.ambient / 1.0, 1.0 if solid.alpha >= 1 else 0.5)

    @staticmethod
    def _fill(img, uv, col, alpha) -> None:
        uv = np.asarray(uv, float) - 0.5   # pixel i spans [i, i + 1); OpenCV draws at pixel centres
        pts = np.round(uv * 16).astype(np.int32)
        if alpha >= 1.0:
            cv2.fillConvexPoly(img, pts, tuple(float(c) for c in col), lineType=cv2.LINE_8, shift=4)
            return
        x0, y0 = np.floor(uv.min(0)).astype(int) - 1
        x1, y1 = np.ceil(uv.max(0)).astype(int) + 2
        x0, y0 = max(x0, 0), max(y0, 0)
        x1, y1 = min(x1, img.shape[1]), min(y1, img.shape[0])
        if x1 <= x0 or y1 <= y0:
            return
        mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
        cv2.fillConvexPoly(mask, pts - np.array([x0 * 16, y0 * 16]), 1, shift=4)
        roi = img[y0:y1, x0:x1]
        m = mask.astype(bool)
        roi[m] = alpha * np.asarray(col, np.float32) + (1 - alpha) * roi[m]


def default_cameras(width: int = 640, height: int = 480) -> dict[str, CameraModel]:
    """A top camera 1.2 m above the table centre and an elevated oblique side camera."""
    return {
        "top": look_at("top", (0.0, 0.0, 1.2), (0.0, 0.0, 0.0), fov_y_deg=36, width=width, height=height,
                       up=(0.0, 1.0, 0.0)),
        "side": look_at("side", (0.0, -0.95, 0.65), (0.0, 0.02, 0.02), fov_y_deg=38, width=width, height=height),
    }
