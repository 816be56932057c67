"""From an object spec to bodies and geoms: the whole rest shape, or a deformable discretisation.

Object frame: x along the object's long side, z up, origin at the centre of the
footprint on the table surface (the object's bottom is at z = 0).

A deformable object becomes a chain of rigid pieces joined by springs whose
stiffness, damping and yield follow from the material numbers (Euler–Bernoulli
bending for rods and sheets, uniaxial compression for solids):

- a rod: segments along x joined by hinges about z; k = E·I / ℓ with
  I = π d⁴ / 64, and a joint yields past θ_y = 2 ε_y ℓ / d (outer-fibre strain);
- a sheet or disc: strips along x joined by hinges about y; k = E·(w t³ / 12) / ℓ,
  θ_y = 2 ε_y ℓ / t, with w the strip width at the joint;
- a solid: horizontal layers joined by vertical slides; k = E·A / h, yielding
  past ε_y·h, with A the cross-section at the joint or, for a solid wider than
  what presses it, the part of it that carries the load (:func:`loaded_area`).

Yield uses MuJoCo's native ideal elasto-plastic joint springs (``springyield``):
past the threshold the spring's rest position moves, so the change stays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .spec import Geometry, Material, ObjectSpec


@dataclass
class GeomPart:
    """One MuJoCo geom, positioned relative to its body."""

    type: str                                 # box | cylinder | capsule | sphere | mesh
    size: tuple[float, ...] = ()
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    fromto: tuple[float, ...] | None = None
    vertices: np.ndarray | None = None        # mesh vertices relative to the body (MuJoCo takes their hull)
    volume: float = 0.0
    role: str = "both"                        # "both", "visual" (seen, not touched) or "collision" (touched, not seen)


@dataclass
class JointPart:
    type: str                                 # hinge | slide
    axis: tuple[float, float, float]
    pos: tuple[float, float, float]           # relative to the child body
    stiffness: float
    damping: float
    springyield: float                        # 0: purely elastic
    range: tuple[float, float] | None = None


@dataclass
class BodyPart:
    pos: tuple[float, float, float]           # in the object frame, at rest
    geoms: list[GeomPart]
    mass: float = 0.0
    joint: JointPart | None = None            # joint to the previous body of the chain


@dataclass
class ObjectModel:
    """A chain of bodies: ``bodies[i + 1]`` hangs off ``bodies[i]``; ``bodies[0]`` is free on the table."""

    bodies: list[BodyPart]
    self_collide: bool
    extents: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: With self-collision, bodies up to this many places apart do not collide (neighbours never do): a thick
    #: rod's capsules reach past their neighbours at rest, and a rod cannot bend tighter than its thickness.
    exclude_within: int = 1


# --------------------------------------------------------------------------- convex helpers


def hull2d(points: np.ndarray) -> np.ndarray:
    """Convex hull of 2D points (monotone chain), counter-clockwise, without repeats."""
    pts = np.unique(np.round(np.asarray(points, float), 12), axis=0)
    if len(pts) < 3:
        return pts
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def polygon_area(poly: np.ndarray) -> float:
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return float(abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) / 2)


def section(points: np.ndarray, axis: int, value: float) -> np.ndarray:
    """Points where the convex hull of ``points`` meets the plane ``coord[axis] = value`` (a superset of its corners)."""
    c = points[:, axis] - value
    on = points[np.abs(c) < 1e-12]
    i, j = np.nonzero((c[:, None] < 0) & (c[None, :] > 0))
    t = c[i] / (c[i] - c[j])
    cut = points[i] + (points[j] - points[i]) * t[:, None]
    out = np.vstack([on, cut]) if len(on) else cut
    if len(out) > 8:
        # every pair of points on either side gives a point of the plane; only the corners of the convex
        # section they span matter (a fine sphere's 366 points gave 33 000 here, most of them inside it)
        rest = [k for k in range(3) if k != axis]
        hull = _hull_indices(out[:, rest])
        out = out[hull]
    return out


def _hull_indices(pts2: np.ndarray) -> np.ndarray:
    """Indices of the corners of the convex hull of 2D points (OpenCV's hull, in float64 via a metric scale)."""
    import cv2

    c = pts2.mean(axis=0)
    scale = float(np.abs(pts2 - c).max()) or 1.0
    q = ((pts2 - c) / scale).astype(np.float32)
    idx = cv2.convexHull(q, returnPoints=False)
    return np.asarray(idx, int).ravel() if idx is not None else np.arange(len(pts2))


def slab(points: np.ndarray, axis: int, lo: float, hi: float) -> np.ndarray:
    """Points whose hull is the part of the hull of ``points`` with lo ≤ coord[axis] ≤ hi."""
    inside = points[(points[:, axis] >= lo) & (points[:, axis] <= hi)]
    return np.vstack([inside, section(points, axis, lo), section(points, axis, hi)])


def section_area(points: np.ndarray, z: float) -> float:
    s = section(points, 2, z)
    return polygon_area(hull2d(s[:, :2])) if len(s) >= 3 else 0.0


def circle(radius: float, n: int = 40, z: float = 0.0) -> np.ndarray:
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full(n, z)])


def solid_points(g: Geometry) -> np.ndarray:
    """Boundary points of a convex solid whose hull is the shape (object frame)."""
    if g.shape == "box":
        sx, sy, sz = g.size
        return np.array([[x, y, z] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (0, sz)])
    if g.shape == "cylinder":
        return np.vstack([circle(g.radius, 40, 0.0), circle(g.radius, 40, g.height)])
    if g.shape == "cone":
        return np.vstack([circle(g.radius, 40, 0.0), [[0.0, 0.0, g.height]]])
    if g.shape == "sphere":
        rings = [circle(g.radius * math.sin(th), 28, g.radius - g.radius * math.cos(th))
                 for th in np.linspace(0, math.pi, 15)[1:-1]]
        return np.vstack([[[0, 0, 0]], *rings, [[0, 0, 2 * g.radius]]])
    if g.shape == "polyhedron":
        return np.array(g.centred_vertices(), float)
    raise ValueError(g.shape)


def outline2d(g: Geometry) -> np.ndarray:
    """The outline of a flat object, as 2D points (object frame)."""
    if g.shape == "sheet":
        hx, hy = g.length / 2, g.width / 2
        return np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return circle(g.diameter / 2, 48)[:, :2]


def _strip_points(outline: np.ndarray, lo: float, hi: float, thickness: float) -> np.ndarray:
    pts2 = slab(np.column_stack([outline, np.zeros(len(outline))]), 0, lo, hi)[:, :2]
    poly = hull2d(pts2)
    return np.vstack([np.column_stack([poly, np.full(len(poly), z)]) for z in (-thickness / 2, thickness / 2)])


def _width_at(outline: np.ndarray, x: float) -> float:
    s = section(np.column_stack([outline, np.zeros(len(outline))]), 0, x)
    return float(s[:, 1].max() - s[:, 1].min()) if len(s) else 0.0


# --------------------------------------------------------------------------- whole shapes


def whole_geom(g: Geometry) -> tuple[GeomPart, tuple[float, float, float]]:
    """One geom for the rest shape, and the body position it goes with (object frame)."""
    if g.shape == "rod":
        r = g.diameter / 2
        h = max(g.length / 2 - r, 1e-4)
        return GeomPart("capsule", (r,), fromto=(-h, 0, 0, h, 0, 0), volume=math.pi * r * r * g.length), (0, 0, r)
    if g.shape == "sheet":
        return GeomPart("box", (g.length / 2, g.width / 2, g.thickness / 2),
                        volume=g.length * g.width * g.thickness), (0, 0, g.thickness / 2)
    if g.shape == "disc":
        r = g.diameter / 2
        return GeomPart("cylinder", (r, g.thickness / 2), volume=math.pi * r * r * g.thickness), (0, 0, g.thickness / 2)
    if g.shape == "box":
        sx, sy, sz = g.size
        return GeomPart("box", (sx / 2, sy / 2, sz / 2), volume=sx * sy * sz), (0, 0, sz / 2)
    if g.shape == "cylinder":
        return GeomPart("cylinder", (g.radius, g.height / 2), volume=math.pi * g.radius ** 2 * g.height), (0, 0, g.height / 2)
    if g.shape == "sphere":
        return GeomPart("sphere", (g.radius,), volume=4 / 3 * math.pi * g.radius ** 3), (0, 0, g.radius)
    pts = solid_points(g)
    zc = g.extents()[2] / 2
    return GeomPart("mesh", vertices=pts - [0, 0, zc], volume=_slab_volume(pts, 0, 2 * zc)), (0, 0, zc)


def _slab_volume(points: np.ndarray, z0: float, z1: float) -> float:
    eps = 1e-9 * max(1.0, z1 - z0)
    a0, am, a1 = (section_area(points, z) for z in (z0 + eps, (z0 + z1) / 2, z1 - eps))
    return (z1 - z0) / 6 * (a0 + 4 * am + a1)


def rigid_model(spec: ObjectSpec) -> ObjectModel:
    geom, pos = whole_geom(spec.geometry)
    return ObjectModel([BodyPart(pos, [geom], spec.material.mass)], self_collide=False, extents=spec.geometry.extents())


# --------------------------------------------------------------------------- deformable discretisations


def _spring(mat: Material, k: float, yield_disp: float, jtype: str, axis, pos, rng=None) -> JointPart:
    return JointPart(jtype, axis, pos, stiffness=k, damping=mat.damping * k,
                     springyield=yield_disp if mat.yield_strain > 0 else 0.0, range=rng)


def _rod(spec: ObjectSpec, n: int) -> ObjectModel:
    g, mat = spec.geometry, spec.material
    L, d = g.length, g.diameter
    # segments no shorter than the rod is thick: the end capsules keep a shaft (a stubby hose of 6 diameters in
    # 12 segments would have none) and neighbours overlap no more than a radius at a joint
    n = max(3, min(n, int(L / d)))
    r, seg = d / 2, L / n
    k = mat.young_modulus * math.pi * d ** 4 / 64 / seg
    theta_y = 2 * mat.yield_strain * seg / d
    bodies = []
    for i in range(n):
        a, b = -L / 2 + i * seg, -L / 2 + (i + 1) * seg
        xc = (a + b) / 2
        lo = a + (r if i == 0 else 0.0) - xc
        hi = b - (r if i == n - 1 else 0.0) - xc
        geom = GeomPart("capsule", (r,), fromto=(lo, 0, 0, hi, 0, 0), volume=math.pi * r * r * seg)
        joint = None if i == 0 else _spring(mat, k, theta_y, "hinge", (0, 0, 1), (a - xc, 0, 0))
        bodies.append(BodyPart((xc, 0, r), [geom], mat.mass / n, joint))
    # Capsules i and j (j > i + 1) are (j - i - 1) segments apart along the rod, less their two end caps: those
    # closer than a diameter plus a millimetre touch at rest, so they are excluded from colliding.
    within = 1 + math.floor((d + 0.001) / seg)
    return ObjectModel(bodies, self_collide=True, extents=g.extents(), exclude_within=within)


def _sheet(spec: ObjectSpec, n: int) -> ObjectModel:
    g, mat = spec.geometry, spec.material
    outline = outline2d(g)
    x0, x1 = float(outline[:, 0].min()), float(outline[:, 0].max())
    t, seg = g.thickness, (x1 - x0) / n
    theta_y = 2 * mat.yield_strain * seg / t
    total_area = polygon_area(hull2d(outline))
    bodies = []
    for i in range(n):
        a, b = x0 + i * seg, x0 + (i + 1) * seg
        xc = (a + b) / 2
        extra = None
        if g.shape == "sheet":
            geom = GeomPart("box", (seg / 2, g.width / 2, t / 2), volume=seg * g.width * t)
        else:
            pts = _strip_points(outline, a, b, t)
            geom = GeomPart("mesh", vertices=pts - [xc, 0, 0], volume=polygon_area(hull2d(pts[:, :2])) * t, role="visual")
            # Thin mesh strips collide slowly; a box of the strip's narrower width stands in for them in contacts.
            w = min(_width_at(outline, a + 1e-9), _width_at(outline, b - 1e-9))
            extra = GeomPart("box", (seg / 2, max(w, 2 * t) / 2, t / 2), role="collision")
        joint = None
        if i > 0:
            k = mat.young_modulus * _width_at(outline, a) * t ** 3 / 12 / seg
            joint = _spring(mat, k, theta_y, "hinge", (0, 1, 0), (a - xc, 0, 0))
        bodies.append(BodyPart((xc, 0, t / 2), [geom] + ([extra] if extra else []),
                               mat.mass * geom.volume / (total_area * t), joint))
    return ObjectModel(bodies, self_collide=True, extents=g.extents())


def loaded_area(section: float, press_radius: float | None, depth: float) -> float:
    """The cross-section that carries a load pressed on the top by a round pad, ``depth`` below the top.

    A pad much smaller than the top dents the solid locally: under it the load spreads into a cone
    (about 45° from the vertical), so the material at a depth ``z`` that carries it is a disc of radius
    ``r + z``, never more than the whole cross-section. A column of such discs in series has the stiffness
    π E r (r + H) / H: a thin layer's E π r² / H, and for a deep block π E r, within 30 % of a flat punch on a
    half-space (Boussinesq, 2 E r / (1 − ν²)). Without a pad (``press_radius`` None) the whole section.
    """
    if press_radius is None:
        return section
    return min(section, math.pi * (press_radius + depth) ** 2)


def spring_depths(height: float, layers: int) -> list[float]:
    """How deep below the top each spring of a solid of ``layers`` layers lies, from the bottom one up.

    The spring at the joint j (1 … layers − 1, the height j h) stands for the layer above the joint, whose middle
    lies h / 2 above it: its depth is the depth that layer carries the load at (:func:`loaded_area`).
    """
    h = height / layers
    return [height - j * h - h / 2 for j in range(1, layers)]


def _solid(spec: ObjectSpec, n: int, press_radius: float | None = None) -> ObjectModel:
    g, mat = spec.geometry, spec.material
    H = g.extents()[2]
    h = H / n
    pts = solid_points(g)
    vols, geoms = [], []
    for j in range(n):
        z0, z1 = j * h, (j + 1) * h
        # Each layer is a hair narrower than the one below, so layers pressed into each other do not z-fight.
        sh = 1.0 - 0.0005 * j
        if g.shape == "box":
            sx, sy, _ = g.size
            geom = GeomPart("box", (sh * sx / 2, sh * sy / 2, h / 2), volume=sx * sy * h)
        elif g.shape == "cylinder":
            geom = GeomPart("cylinder", (sh * g.radius, h / 2), volume=math.pi * g.radius ** 2 * h)
        else:
            verts = (slab(pts, 2, z0, z1) - [0, 0, (z0 + z1) / 2]) * [sh, sh, 1.0]
            geom = GeomPart("mesh", vertices=verts, volume=_slab_volume(pts, z0, z1))
        geoms.append(geom)
        vols.append(geom.volume)
    total = sum(vols)
    depths = spring_depths(H, n)
    bodies = []
    for j, geom in enumerate(geoms):
        joint = None
        if j > 0:
            area = loaded_area(section_area(pts, j * h), press_radius, depths[j - 1])
            k = mat.young_modulus * area / h
            # A layer may sink into the one below by most of its height, never through it.
            joint = _spring(mat, k, mat.yield_strain * h, "slide", (0, 0, 1), (0, 0, 0), rng=(-0.9 * h, 0.5 * h))
        bodies.append(BodyPart((0, 0, (j + 0.5) * h), [geom], mat.mass * geom.volume / total, joint))
    return ObjectModel(bodies, self_collide=False, extents=g.extents())


def deformable_model(spec: ObjectSpec, rod_segments: int, sheet_strips: int, solid_layers: int,
                     press_radius: float | None = None) -> ObjectModel:
    """The physical model used when the robot acts on the object (a solid as pressed by a pad of ``press_radius``)."""
    if spec.material.rigid:
        return rigid_model(spec)
    shape = spec.geometry.shape
    if shape == "rod":
        return _rod(spec, rod_segments)
    if shape in ("sheet", "disc"):
        return _sheet(spec, sheet_strips)
    return _solid(spec, solid_layers, press_radius)
