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
from functools import cached_property
from pathlib import Path

import numpy as np

from ..model import Dimension, ProbeAction, ProbeplanError, Step
from ..registry import Registry

class ProbeFailed(ProbeplanError):
    """A probe that did not work this time, though another attempt may: the simulation became unstable,
    or the grippers did not hold the object well enough for the probe to say anything.

    Raised by a lab's :meth:`Lab.probe` or by a prober deciding from a record; the
    property reasoner probes the object again before it gives up.
    """


class ProbeRefused(ProbeplanError):
    """The lab will not probe this object at all: its spec is outside what the lab supports, or its model
    cannot be built. Another attempt would be refused alike, so the property reasoner does not retry; the
    object is reported ``unknown`` and the run goes on.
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

    @cached_property
    def K_array(self) -> np.ndarray:
        """``K`` as a 3 × 3 array (made once: perception projects thousands of times per scene)."""
        a = np.asarray(self.K, float)
        a.flags.writeable = False
        return a

    @cached_property
    def T_array(self) -> np.ndarray:
        """``world_to_camera`` as a 4 × 4 array (made once)."""
        a = np.asarray(self.world_to_camera, float)
        a.flags.writeable = False
        return a

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (N × 3) → pixel coordinates (N × 2)."""
        pts = np.atleast_2d(np.asarray(points, float))
        T = self.T_array
        cam = pts @ T[:3, :3].T + T[:3, 3]
        uv = cam @ self.K_array.T
        return uv[:, :2] / uv[:, 2:3]

    def pixel_to_plane(self, u: float, v: float, z: float) -> np.ndarray:
        """The world point at height ``z`` seen at pixel (u, v)."""
        return self.pixels_to_plane([[u, v]], z)[0]

    def pixels_to_plane(self, uv: np.ndarray, z: float) -> np.ndarray:
        """The world points (N × 3) at height ``z`` seen at pixels ``uv`` (N × 2)."""
        uv = np.atleast_2d(np.asarray(uv, float))
        T = self.T_array
        R, t = T[:3, :3], T[:3, 3]
        rays = np.linalg.solve(self.K_array, np.column_stack([uv, np.ones(len(uv))]).T).T @ R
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
class ProbeFrame:
    """One frame of a probe's recording: when it was taken, in which phase, and what each camera saw.

    Frames are kept at a reduced size (they are for watching the probe, not for deciding from it).
    """

    time: float                              # seconds since the probe started
    phase: str                               # the motion phase, as in :class:`SensingSeries`
    images: dict[str, np.ndarray]            # view → H × W × 3 uint8


@dataclass
class ProbeRecord:
    """What one probe produced: the three captures per view and the robot's sensing.

    ``frames`` is the probe's recording, evenly spaced over the probe, when the lab was asked for one
    (:attr:`Lab.frames_per_probe`); empty otherwise.
    """

    action: ProbeAction
    target: ProbeTarget
    images: dict[str, dict[str, np.ndarray]]  # phase → view → image
    background: dict[str, np.ndarray]         # view → image of the probing station without the object
    cameras: dict[str, CameraModel]
    sensing: SensingSeries
    sim_time_s: float
    wall_time_s: float
    table_height: float
    frames: list[ProbeFrame] = field(default_factory=list)
    strength: float = 1.0                     # how firm the probe was, relative to the standard one (Lab.probe)
    flap: float | None = None                 # a fold of only this much of the sheet from its edge, m (Lab.probe)
    #: phase → view → where the robot itself is in that capture (bool, the image's size): its own model, posed
    #: by its joint readings and projected into the calibrated camera, as robots filter themselves out of what
    #: they see. Optional: without it the prober finds the robot by its paint, so an object of that colour
    #: would be taken for the robot.
    robot_masks: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)


@dataclass
class StepOutcome:
    """What one plan step did in the lab, as the robot saw it after each attempt."""

    index: int                               # 1-based position in the plan
    step: str                                # e.g. "place black_1D_line"
    attempts: int                            # 1, or more when the step was retried
    ok: bool                                 # the robot saw what the plan expects after the last attempt
    grasp_held: bool | None = None           # pick / place: the object stayed in the grippers
    seen: str = ""                           # what the cameras showed: "lifted", "in_bin", "above_rim", "outside_bin", …
    position: tuple[float, float, float] | None = None   # where the object ended up (simulator, for the report)
    note: str = ""                           # what happened, in words
    sim_time_s: float = 0.0

    def to_dict(self) -> dict:
        return {"index": self.index, "step": self.step, "attempts": self.attempts, "ok": self.ok,
                "grasp_held": self.grasp_held, "seen": self.seen,
                "position": [round(v, 4) for v in self.position] if self.position is not None else None,
                "note": self.note, "sim_time_s": round(self.sim_time_s, 3)}


@dataclass
class ObjectOutcome:
    """One object after the whole plan has run and everything has settled (measured in the simulation)."""

    name: str
    in_bin: bool                             # every part inside the bin's inner volume, nothing above the rim
    damaged: bool                            # permanently deformed beyond the tolerance
    permanent_deformation: float             # the largest permanent change of any of its joints (rad or m)
    position: tuple[float, float, float]     # centre after settling
    top_height_m: float                      # its highest point above the bin floor
    reason: str = ""                         # why it is not in the bin, or why it counts as damaged

    def to_dict(self) -> dict:
        return {"name": self.name, "in_bin": self.in_bin, "damaged": self.damaged,
                "permanent_deformation": round(self.permanent_deformation, 5),
                "position": [round(v, 4) for v in self.position], "top_height_m": round(self.top_height_m, 4),
                "reason": self.reason}


@dataclass
class ExecutionRecord:
    """What carrying out a plan in the lab produced: per step, per object and for the whole bin."""

    steps: list[StepOutcome]
    objects: list[ObjectOutcome]
    bin_inner: tuple[float, float, float]    # inner x, y, z size of the bin, metres
    fill_height_m: float                     # highest point of anything in the bin above its floor
    volume_used_m3: float                    # the bin's inner floor area × the fill height
    objects_volume_m3: float                 # the objects' own volume (at rest), for comparison
    images: dict[str, np.ndarray]            # "bin_top", "bin_side": the packed bin after the last step
    frames: list[np.ndarray]                 # the side camera over the whole execution
    frame_interval_s: float                  # simulated seconds between frames
    sim_time_s: float
    wall_time_s: float
    retries: int = 0                         # attempts beyond the first, over all steps
    completed: bool = True                   # False when a step could not be carried out at all

    @property
    def success(self) -> bool:
        """Every object in the bin and none damaged."""
        return self.completed and all(o.in_bin and not o.damaged for o in self.objects)

    def to_dict(self) -> dict:
        inner = self.bin_inner
        return {
            "success": self.success, "completed": self.completed,
            "in_bin": sum(o.in_bin for o in self.objects), "left_out": sum(not o.in_bin for o in self.objects),
            "damaged": sum(o.damaged for o in self.objects), "objects_total": len(self.objects),
            "fill_height_m": round(self.fill_height_m, 4), "volume_used_m3": round(self.volume_used_m3, 7),
            "volume_used_fraction": round(self.volume_used_m3 / (inner[0] * inner[1] * inner[2]), 4),
            "objects_volume_m3": round(self.objects_volume_m3, 7),
            "bin_inner_m": [round(v, 4) for v in inner], "retries": self.retries,
            "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3),
            "steps": [s.to_dict() for s in self.steps], "objects": [o.to_dict() for o in self.objects],
        }


@dataclass
class LabScene:
    """What to lay on the table: object spec names or paths, and the instruction."""

    objects: list[str]
    instruction: str = "Pack all the objects."
    name: str = "scene"


class Lab(abc.ABC):
    """A robot with a top and a side camera over a table, able to probe objects."""

    name: str = "lab"
    #: How many frames of each probe to record into :attr:`ProbeRecord.frames` (0: none). A lab that cannot
    #: record leaves the list empty; recording costs time, so only what shows a probe to a person asks for it.
    frames_per_probe: int = 0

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
    def probe(self, target: ProbeTarget, action: ProbeAction, strength: float = 1.0,
              flap: float | None = None) -> ProbeRecord:
        """Carry out ``action`` then recover on the object at ``target``, capturing before, during and after.

        Each call is a new attempt (a simulator draws it afresh); a probe that failed this time raises
        :class:`ProbeFailed`. ``strength`` above 1 asks for a firmer probe, a larger deformation than the
        standard one (the reasoner's second probe of an object it could not decide clearly): the acting
        arm may exert ``strength`` times its usual force and a push goes ``strength`` times as deep. A lab
        that cannot vary its probe may ignore it; the record says which strength was used.

        ``flap`` (metres, fold only) asks for a fold of just the last ``flap`` of the sheet, measured from
        the edge the moving gripper takes, instead of folding it in half: the reasoner's flap check of a
        sheet too limp to hold a whole half up (:mod:`probeplan.reasoner.probing.reprobe`). The fold line
        may lie a little off the length asked for (the simulator folds on the hinge nearest it); the record
        says what was folded. A lab that cannot fold a flap raises :class:`ProbeRefused` for it.
        """

    @classmethod
    def prepare(cls) -> None:
        """Start one-off set-up of the process (drivers, renderers) in the background, before a lab is made.

        Nothing by default. A caller with other work to do first (importing, reading the knowledge base)
        calls :func:`prepare_lab` as early as it can; it must never change what the lab does later.
        """

    def physics_warnings(self) -> list[str]:
        """What the simulator (or the robot's driver) warned about since the last call, each once; none by
        default. The run reports them in its log, its JSON and its report."""
        return []

    def execute(self, steps: list[Step], targets: dict[str, ProbeTarget], *, frames: bool = True,
                max_retries: int = 2) -> ExecutionRecord:
        """Carry out a plan's steps (pick, bend, fold, place, push) on the scene's objects and pack the bin.

        ``targets`` says where perception found each object the steps name (its name → where to act).
        After every step the robot looks with its cameras and retries a step whose result is not what the
        plan expects, up to ``max_retries`` more times. ``frames`` asks for a side-camera film of it all.
        A lab that cannot execute plans (the default) says so.
        """
        raise ProbeplanError(f"the {self.name} lab cannot execute plans")

    def close(self) -> None:
        """Release resources (renderers, connections)."""

    def __enter__(self) -> "Lab":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: Labs by name: ``labs.create("mujoco", ...)``.
labs: Registry[Lab] = Registry("lab", {"mujoco": "probeplan.lab.simulator:MujocoLab"})


def prepare_lab(name: str) -> None:
    """Let the lab called ``name`` start its one-off set-up in the background (:meth:`Lab.prepare`).

    A name no lab has is left for :meth:`Registry.create` to refuse when the lab is made.
    """
    try:
        factory = labs.factory(name)
    except ProbeplanError:
        return
    prepare = getattr(factory, "prepare", None)
    if callable(prepare):
        prepare()
