"""The flex material model: an object as one MuJoCo flex with continuum elasticity and yield.

Selected per spec with ``material: {model: flex, ...}``; the default ``chain``
model (:mod:`.geometry`) is untouched by it. A flex is generated with
``<flexcomp>`` from the spec's numbers alone:

- a sheet (rectangle) is a 2D shell on a ``grid`` of vertices, a disc a 2D
  shell on a polar mesh of rings (``direct``); both bend and stretch
  (``elastic2d="both"``) with the spec's Young's modulus, Poisson ratio,
  thickness and Rayleigh damping, and yield (bending and stretching) past the
  spec's yield strain;
- a box is a 3D ``grid`` of tetrahedra; a cylinder, cone or sphere a closed
  surface of rings (``mesh``) filled with tetrahedra from its centre. Solids
  move on a trilinear lattice of nodes over their bounding box, so the cost
  does not grow with the mesh; they yield (von Mises) past the yield strain.

Every vertex (shells) or lattice node (solids) is a small body of its own;
:func:`body_names` gives their names, which the grasp constraints refer to.
Resolution and numerical settings are data, in ``flex.yaml``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from .spec import FLEX_SHAPES, ObjectSpec
from ..fileio import load_yaml

#: The flex shapes that are 2D shells; the rest of ``FLEX_SHAPES`` are solids.
FLEX_SHELLS = ("sheet", "disc")


@lru_cache
def _settings() -> dict[str, Any]:
    return load_yaml(resources.files("probeplan.lab").joinpath("flex.yaml").read_text())


@dataclass
class FlexModel:
    """One flexcomp: where its points are, how it is meshed, and its material numbers.

    ``points`` are the rest vertices in the object frame (x along the long side,
    z up, bottom on the table at z = 0, footprint centred on the origin).
    """

    dim: int                                   # 2: shell, 3: solid
    kind: str                                  # flexcomp type: grid | direct | mesh
    points: np.ndarray                         # (N, 3) rest vertices, object frame
    elements: np.ndarray | None                # direct: triangles; mesh: the surface faces
    origin: tuple[float, float, float]         # flexcomp pos (grid centre; mesh filling centre), object frame
    count: tuple[int, int, int] = (1, 1, 1)    # grid points per axis
    spacing: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.001
    margin: float = 0.0                        # contacts act this far out; the flex rests this high
    mass: float = 0.0
    young: float = 0.0
    poisson: float = 0.3
    damping: float = 0.0
    thickness: float = 0.0                     # shells only
    yield_strain: float = 0.0
    dof: str = "full"                          # full (shells) | trilinear | quadratic (solids)
    cellcount: tuple[int, int, int] = (1, 1, 1)
    selfcollide: str = "none"
    condim: int = 3
    flatskin: bool = False
    extents: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def body_names(self, prefix: str) -> list[str]:
        """Names of the bodies flexcomp creates (one per vertex, or one per lattice node), in index order."""
        if self.dof == "full":
            return [f"{prefix}_{i}" for i in range(len(self.points))]
        order = 1 if self.dof == "trilinear" else 2
        n = [order * c + 1 for c in self.cellcount]
        return [f"{prefix}_{i}_{j}_{k}" for i in range(n[0]) for j in range(n[1]) for k in range(n[2])]


# --------------------------------------------------------------------------- meshes


def grid_points(count, spacing, origin) -> np.ndarray:
    """Grid vertices in flexcomp's order (x slowest, z fastest), centred on ``origin``."""
    axes = [(np.arange(n) - (n - 1) / 2) * s for n, s in zip(count, spacing)]
    gx, gy, gz = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()]) + np.asarray(origin, float)


def _odd_count(length: float, spacing: float, lo: int, hi: int) -> int:
    n = int(round(length / spacing)) + 1
    n = min(max(n, lo), hi)
    return n if n % 2 else (n + 1 if n < hi else n - 1)


def _ring_triangles(inner: list[int], outer: list[int]) -> list[tuple[int, int, int]]:
    """Triangles between two closed rings whose points start at angle 0 and are evenly spaced.

    The walk always keeps one edge between the two rings; where both rings have a point at the
    same angle that edge is radial, so a polar mesh keeps straight spokes (a fold line) at them.
    """
    na, nb = len(inner), len(outer)
    tris = []
    i = j = 0
    while i < na or j < nb:
        # compare the angles of the next points, as fractions of a turn, exactly: (i+1)/na vs (j+1)/nb
        advance_outer = j < nb and (i >= na or (j + 1) * na < (i + 1) * nb)
        if advance_outer:
            tris.append((inner[i % na], outer[j % nb], outer[(j + 1) % nb]))
            j += 1
        else:
            tris.append((inner[i % na], outer[j % nb], inner[(i + 1) % na]))
            i += 1
    return tris


def disc_mesh(radius: float, rings: int, first: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """A flat polar mesh: a centre vertex and ``rings`` rings of ``first·k`` vertices (counter-clockwise triangles)."""
    pts = [np.zeros(3)]
    ring_ids = []
    for k in range(1, rings + 1):
        n = first * k
        a = 2 * math.pi * np.arange(n) / n
        ring_ids.append(list(range(len(pts), len(pts) + n)))
        pts.extend(np.column_stack([radius * k / rings * np.cos(a), radius * k / rings * np.sin(a), np.zeros(n)]))
    pts = np.array(pts)
    tris = [(0, r[i], r[(i + 1) % len(r)]) for r in ring_ids[:1] for i in range(len(r))]
    for a, b in zip(ring_ids, ring_ids[1:]):
        tris.extend(_ring_triangles(a, b))
    tris = np.array(tris)
    # counter-clockwise seen from above (+z), as a 2D flex expects
    e1, e2 = pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]]
    flip = (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return pts, tris


def revolved_surface(profile: list[tuple[float, float]], n: int) -> tuple[np.ndarray, np.ndarray]:
    """Closed triangulated surface of revolution about z from a (z, r) profile, bottom to top.

    A zero radius is a single vertex (a pole or apex); the bottom and top rings of
    non-zero radius are closed with a centre vertex. Faces point outwards.
    """
    prof = [(z, r if r > 1e-9 else 0.0) for z, r in profile]
    if prof[0][1] > 0:
        prof.insert(0, (prof[0][0], 0.0))
    if prof[-1][1] > 0:
        prof.append((prof[-1][0], 0.0))
    pts: list[np.ndarray] = []
    levels: list[list[int]] = []
    a = 2 * math.pi * np.arange(n) / n
    for z, r in prof:
        if r <= 0:
            levels.append([len(pts)])
            pts.append(np.array([0.0, 0.0, z]))
        else:
            levels.append(list(range(len(pts), len(pts) + n)))
            pts.extend(np.column_stack([r * np.cos(a), r * np.sin(a), np.full(n, z)]))
    faces = []
    for lo, hi in zip(levels, levels[1:]):
        if len(lo) == 1 and len(hi) == 1:
            continue
        if len(lo) == 1:
            faces.extend((lo[0], hi[(i + 1) % n], hi[i]) for i in range(n))
        elif len(hi) == 1:
            faces.extend((lo[i], lo[(i + 1) % n], hi[0]) for i in range(n))
        else:
            for i in range(n):
                k = (i + 1) % n
                faces.extend([(lo[i], lo[k], hi[k]), (lo[i], hi[k], hi[i])])
    P, F = np.array(pts), np.array(faces)
    centre = P.mean(axis=0)
    normal = np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]])
    inward = np.einsum("ij,ij->i", normal, P[F].mean(axis=1) - centre) < 0
    F[inward] = F[inward][:, [0, 2, 1]]
    return P, F


def _profile(spec: ObjectSpec, levels: int) -> list[tuple[float, float]]:
    g = spec.geometry
    if g.shape == "cylinder":
        return [(g.height * i / (levels - 1), g.radius) for i in range(levels)]
    if g.shape == "cone":
        return [(g.height * i / (levels - 1), g.radius * (1 - i / (levels - 1))) for i in range(levels)]
    # sphere: latitude rings between the poles
    th = np.linspace(0, math.pi, levels + 2)
    return [(g.radius * (1 - math.cos(t)), g.radius * math.sin(t)) for t in th]


# --------------------------------------------------------------------------- the model


def flex_model(spec: ObjectSpec, settings: dict[str, Any] | None = None) -> FlexModel:
    """The flex that stands for ``spec`` at the probing station."""
    cfg = settings if settings is not None else _settings()
    g, mat = spec.geometry, spec.material
    if g.shape not in FLEX_SHAPES:
        raise ValueError(f"the flex model cannot build a {g.shape}")
    margin = float(cfg["contact"]["margin"])
    common = dict(mass=mat.mass, young=mat.young_modulus, poisson=mat.poisson, damping=mat.damping,
                  yield_strain=mat.yield_strain, condim=int(cfg["contact"]["condim"]), margin=margin,
                  extents=g.extents())
    if g.shape in FLEX_SHELLS:
        sh = cfg["sheet"]
        t = g.thickness
        radius = max(t / 2, float(sh["min_radius"]))
        shell = dict(dim=2, radius=radius, thickness=t, dof="full", selfcollide=str(sh["selfcollide"]), **common)
        if g.shape == "sheet":
            nx = _odd_count(g.length, sh["spacing"], sh["min_points"], sh["max_points"])
            ny = _odd_count(g.width, sh["spacing"], sh["min_points"], sh["max_points"])
            count, spacing, origin = (nx, ny, 1), (g.length / (nx - 1), g.width / (ny - 1), 1.0), (0.0, 0.0, radius + margin)
            return FlexModel(kind="grid", points=grid_points(count, spacing, origin), elements=None, origin=origin,
                             count=count, spacing=spacing, **shell)
        rings = min(max(int(round(g.diameter / 2 / sh["spacing"])), 1), 3)
        pts, tris = disc_mesh(g.diameter / 2, rings)
        return FlexModel(kind="direct", points=pts + [0, 0, radius + margin], elements=tris, origin=(0.0, 0.0, 0.0), **shell)
    so = cfg["solid"]
    solid = dict(dim=3, radius=float(so["radius"]), dof=str(so["dof"]), cellcount=tuple(int(c) for c in so["cellcount"]),
                 selfcollide="none", **common)
    lift = solid["radius"] + margin            # the rest shape's bottom vertices sit this high, at contact
    if g.shape == "box":
        count = tuple(min(max(int(round(s / so["spacing"])) + 1, so["min_points"]), so["max_points"]) for s in g.size)
        spacing = tuple(s / (n - 1) for s, n in zip(g.size, count))
        origin = (0.0, 0.0, g.size[2] / 2 + lift)
        return FlexModel(kind="grid", points=grid_points(count, spacing, origin), elements=None, origin=origin,
                         count=count, spacing=spacing, flatskin=True, **solid)  # type: ignore[arg-type]
    height = g.extents()[2]
    levels = min(max(int(round(height / so["spacing"])) + 1, so["min_points"]), so["max_points"])
    pts, faces = revolved_surface(_profile(spec, levels), int(so["ring_points"]))
    pts = pts + [0, 0, lift]
    return FlexModel(kind="mesh", points=pts, elements=faces, origin=(0.0, 0.0, height / 2 + lift), **solid)  # type: ignore[arg-type]


def grasp_region(style: str, settings: dict[str, Any] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Centre and half sizes, in the gripper's frame, of the box its fingers close on (``top`` or ``side``)."""
    cfg = (settings if settings is not None else _settings())["grasp"][style]
    return np.asarray(cfg["center"], float), np.asarray(cfg["half"], float)
