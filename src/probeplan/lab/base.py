"""The lab interface: what a robot with two cameras can do and sense.

The reasoner sees the world only through this interface, so it may use only
what a real robot would have: camera images (with the cameras' calibration),
an image of the empty table taken once, and the robot's own end-effector
position and contact force while it acts. It never sees an object's material
or label.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..model import Dimension, ProbeAction, ProbeplanError
from ..registry import Registry

class ProbeFailed(ProbeplanError):
    """A probe that did not work this time, though another attempt may: the simulation became unstable,
    or the grippers did not hold the object well enough for the probe to say anything.

    Raised by a lab's :meth:`Lab.probe` or by a prober deciding from a record; the
    property reasoner probes the object again before it gives up.
    """


#: The two views of the paper (Sec. 4.1.1, M = 2).
VIEWS = ("top", "side")
#: The three captures of a probe (Sec. 4.1.2): before the deforming action, during it, after recovery.
PHASES = ("before", "during", "after")


@dataclass(frozen=True)
class CameraModel:
    """A calibrated pinhole camera: intrinsics ``K`` and the world → camera transform.

    Camera frame convention: x right, y down, z forward (OpenCV).
    """

    name: str
    width: int
    height: int
    K: tuple[tuple[float, float, float], ...]
    world_to_camera: tuple[tuple[float, ...], ...]  # 4 × 4

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (N × 3) → pixel coordinates (N × 2)."""
        pts = np.atleast_2d(np.asarray(points, float))
        T = np.asarray(self.world_to_camera)
        cam = pts @ T[:3, :3].T + T[:3, 3]
        uv = cam @ np.asarray(self.K).T
        return uv[:, :2] / uv[:, 2:3]

    def pixel_to_plane(self, u: float, v: float, z: float) -> np.ndarray:
        """The world point at height ``z`` seen at pixel (u, v)."""
        return self.pixels_to_plane([[u, v]], z)[0]

    def pixels_to_plane(self, uv: np.ndarray, z: float) -> np.ndarray:
        """The world points (N × 3) at height ``z`` seen at pixels ``uv`` (N × 2)."""
        uv = np.atleast_2d(np.asarray(uv, float))
        T = np.asarray(self.world_to_camera)
        R, t = T[:3, :3], T[:3, 3]
        rays = np.linalg.solve(np.asarray(self.K), np.column_stack([uv, np.ones(len(uv))]).T).T @ R
        origin = -R.T @ t
        return origin + rays * ((z - origin[2]) / rays[:, 2:3])


@dataclass
class Views:
    """One capture of the scene from every camera."""

    images: dict[str, np.ndarray]           # view name → H × W × 3 uint8
    cameras: dict[str, CameraModel]
    table_height: float                      # world z of the table surface, metres

    @property
    def top(self) -> np.ndarray:
        return self.images["top"]

    @property
    def side(self) -> np.ndarray:
        return self.images["side"]


@dataclass(frozen=True)
class ProbeTarget:
    """Where and what to probe, as perception found it (never the object's identity).

    ``extent`` is the footprint along the world axes; for an object lying at an
    angle it is larger than the object across and smaller than it along, so the
    robot acts on the oriented footprint: ``length`` along the object's own long
    axis, ``width`` across it, the long axis at world angle ``yaw``. When those
    are not given (``None``), the world-axis extent stands in for them.
    """

    position: tuple[float, float]            # world x, y of the object's centre on the table, metres
    extent: tuple[float, float]              # footprint size along world x and y, metres
    height: float                            # measured height above the table, metres
    dimension: Dimension
    label: str = ""                          # the object's name, for logs and file names only
    length: float | None = None              # footprint size along the object's long axis, metres
    width: float | None = None               # ... and across it
    yaw: float | None = None                 # world angle of the long axis, radians

    @property
    def long_side(self) -> float:
        """The footprint's size along the object's long axis: the oriented length, else the larger extent."""
        return float(self.length) if self.length is not None else float(max(self.extent))

    @property
    def short_side(self) -> float:
        """The footprint's size across the object's long axis: the oriented width, else the smaller extent."""
        return float(self.width) if self.width is not None else float(min(self.extent))


@dataclass
class SensingSeries:
    """The robot's own sensing over one probe, sampled in time."""

    time: np.ndarray                         # (N,) seconds since the probe started
    ee_position: np.ndarray                  # (N, 3) acting end effector, world metres
    force: np.ndarray                        # (N,) contact force magnitude on the end effector(s), newtons
    phase: list[str]                         # (N,) "approach", "deform", "hold", "recover", "release", …
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    def save(self, path: Path) -> Path:
        """Write the series as CSV (one row per sample) and return the path."""
        path = Path(path)
        cols = ["time", "ee_x", "ee_y", "ee_z", "force", "phase"] + sorted(self.extra)
        with path.open("w") as f:
            f.write(",".join(cols) + "\n")
            for i in range(len(self.time)):
                row = [f"{self.time[i]:.5f}", *(f"{c:.6f}" for c in self.ee_position[i]), f"{self.force[i]:.5f}", self.phase[i]]
                row += [f"{float(self.extra[k][i]):.6f}" for k in sorted(self.extra)]
                f.write(",".join(row) + "\n")
        return path


@dataclass
class ProbeRecord:
    """What one probe produced: the three captures per view and the robot's sensing."""

    action: ProbeAction
    target: ProbeTarget
    images: dict[str, dict[str, np.ndarray]]  # phase → view → image
    background: dict[str, np.ndarray]         # view → image of the probing station without the object
    cameras: dict[str, CameraModel]
    sensing: SensingSeries
    sim_time_s: float
    wall_time_s: float
    table_height: float


@dataclass
class LabScene:
    """What to lay on the table: object spec names or paths, and the instruction."""

    objects: list[str]
    instruction: str = "Pack all the objects."
    name: str = "scene"


class Lab(abc.ABC):
    """A robot with a top and a side camera over a table, able to probe objects."""

    name: str = "lab"

    @abc.abstractmethod
    def setup(self, scene: LabScene, seed: int = 0) -> None:
        """Lay the scene out (a simulator builds it; a real robot may ask a person, or do nothing)."""

    @abc.abstractmethod
    def capture(self) -> Views:
        """Capture the scene from the top and side cameras."""

    @abc.abstractmethod
    def capture_background(self) -> Views:
        """The same cameras looking at the empty table (taken once, as a real robot would)."""

    @abc.abstractmethod
    def probe(self, target: ProbeTarget, action: ProbeAction) -> ProbeRecord:
        """Carry out ``action`` then recover on the object at ``target``, capturing before, during and after.

        Each call is a new attempt (a simulator draws it afresh); a probe that failed this time raises
        :class:`ProbeFailed`.
        """

    def close(self) -> None:
        """Release resources (renderers, connections)."""

    def __enter__(self) -> "Lab":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: Labs by name: ``labs.create("mujoco", ...)``.
labs: Registry[Lab] = Registry("lab", {"mujoco": "probeplan.lab.simulator:MujocoLab"})
