"""The MuJoCo lab: scenes on a table seen by a top and a side camera, and a probing station.

Registered as ``labs.create("mujoco")``. Scene objects are static bodies at rest
(a capture needs no dynamics); when the robot probes one, it carries it to the
probing station, where the object is simulated with its material (see
:mod:`.probing`). Nothing this class returns carries an object's material or label.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..model import ProbeAction, ProbeplanError
from .base import Lab, LabScene, ProbeRecord, ProbeTarget, Views
from .geometry import rigid_model
from .layout import lay_out
from .mjcf import GROUP_OBJECT, Placed, compile_model, scene_xml
from .spec import ObjectSpec, resolve_spec
from .world import camera_poses, light_poses, rng_for, world_config


@dataclass(frozen=True)
class LaidObject:
    """Where the simulator put an object. Ground truth for scoring and tests, never for the reasoner."""

    spec: str
    position: tuple[float, float]
    yaw: float
    extents: tuple[float, float, float]

    def footprint(self) -> tuple[float, float]:
        """Axis-aligned footprint size (x, y) on the table."""
        ex, ey, _ = self.extents
        c, s = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
        return (ex * c + ey * s, ex * s + ey * c)

    def to_dict(self) -> dict:
        return {"spec": self.spec, "position": list(self.position), "yaw": self.yaw,
                "extents": list(self.extents), "footprint": list(self.footprint())}


class MujocoLab(Lab):
    """Simulated table, cameras and a two-armed robot, built from ``world.yaml`` and object spec files."""

    name = "mujoco"

    def __init__(self, world: dict | None = None, frames_per_probe: int = 0) -> None:
        self.cfg = world if world is not None else world_config()
        self.frames_per_probe = int(frames_per_probe)
        self.seed = 0
        self.scene: LabScene | None = None
        self.specs: list[ObjectSpec] = []
        self.laid: list[LaidObject] = []
        self._model = self._data = self._renderer = None
        self._background: Views | None = None
        self._probes = 0

    @classmethod
    def prepare(cls) -> None:
        """Open the GL context and draw a first small frame on a thread (:func:`.render.warm_up`)."""
        from .render import warm_up

        img = world_config()["image"]
        warm_up(int(img["width"]), int(img["height"]))

    # ------------------------------------------------------------------ scene

    def setup(self, scene: LabScene, seed: int = 0) -> None:
        import mujoco

        from .render import ModelRenderer

        self.close()
        self.scene, self.seed, self._probes = scene, int(seed), 0
        if not scene.objects:
            raise ProbeplanError(f"scene {scene.name!r} has no objects")
        self.specs = [resolve_spec(ref) for ref in scene.objects]
        cfg = self.cfg
        img = cfg["image"]
        cams = camera_poses(cfg["cameras"], cfg["jitter"], rng_for(seed, "cameras"))
        self._cameras = {n: c.model(img["width"], img["height"]) for n, c in cams.items()}
        lights = light_poses(cfg["lights"], cfg["jitter"], rng_for(seed, "lights"))
        poses = lay_out(self.specs, cfg, rng_for(seed, "layout"), self._cameras)
        placed = [Placed(s, rigid_model(s), pos, yaw) for s, (pos, yaw) in zip(self.specs, poses)]
        self.laid = [LaidObject(s.name, pos, yaw, s.geometry.extents()) for s, (pos, yaw) in zip(self.specs, poses)]
        self._model = compile_model(scene_xml(cfg, placed, cams, lights), f"scene {scene.name!r}")
        self._data = mujoco.MjData(self._model)
        mujoco.mj_forward(self._model, self._data)
        self._renderer = ModelRenderer(self._model, img["width"], img["height"])
        self._background = None

    def _require_scene(self) -> None:
        if self._model is None:
            raise ProbeplanError("the lab has no scene yet: call setup() first")

    def capture(self) -> Views:
        self._require_scene()
        images = {v: self._renderer.render(self._data, v) for v in self._cameras}
        return Views(images, dict(self._cameras), float(self.cfg["table"]["height"]))

    def capture_background(self) -> Views:
        self._require_scene()
        if self._background is None:
            images = {v: self._renderer.render(self._data, v, hidden_groups=(GROUP_OBJECT,)) for v in self._cameras}
            self._background = Views(images, dict(self._cameras), float(self.cfg["table"]["height"]))
        return self._background

    def layout(self) -> list[LaidObject]:
        """Ground-truth placement of the scene's objects, for scoring and tests only."""
        self._require_scene()
        return list(self.laid)

    # ------------------------------------------------------------------ probing

    def object_at(self, position: tuple[float, float]) -> int:
        """Index of the scene object whose footprint holds ``position`` (or is nearest within 4 cm)."""
        self._require_scene()
        p = np.asarray(position, float)
        dists = []
        for o in self.laid:
            c, s = math.cos(-o.yaw), math.sin(-o.yaw)
            d = p - np.asarray(o.position)
            local = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
            dists.append(float(np.linalg.norm(np.maximum(np.abs(local) - np.asarray(o.extents[:2]) / 2, 0.0))))
        best = int(np.argmin(dists))
        if dists[best] > 0.04:
            raise ProbeplanError(f"no object at ({p[0]:.3f}, {p[1]:.3f}) on the table to probe")
        return best

    def probe(self, target: ProbeTarget, action: ProbeAction, strength: float = 1.0,
              flap: float | None = None) -> ProbeRecord:
        from .probing import run_probe

        index = self.object_at(target.position)
        self._probes += 1
        return run_probe(self.specs[index], target, ProbeAction(action), self.cfg,
                         seed=self.seed * 1000 + self._probes, label=target.label or self.specs[index].name,
                         frames=self.frames_per_probe, strength=strength, flap=flap)

    def physics_warnings(self) -> list[str]:
        from . import physics_log

        return physics_log.take()

    # ------------------------------------------------------------------ executing a plan

    #: Test hook: object name → how many of its next grasps slip (let go while lifting). Set it, or the
    #: environment variable ``PROBEPLAN_LAB_SLIP`` (``name[:count],…``), to see a slipped grasp retried.
    slips: dict[str, int] | None = None

    def execute(self, steps, targets, *, frames: bool = True, max_retries: int | None = None):
        import os

        from .execution import Executor, ObjectState, parse_slips

        self._require_scene()
        states = {}
        taken: dict[int, str] = {}
        for name, t in targets.items():
            index = self.object_at(t.position)
            if index in taken:
                raise ProbeplanError(f"{name} and {taken[index]} were found at the same object on the table")
            taken[index] = name
            states[name] = ObjectState(name, index, t)
        slips = dict(self.slips) if self.slips is not None else parse_slips(os.environ.get("PROBEPLAN_LAB_SLIP", ""))
        retries = int(self.cfg["execution"]["max_retries"] if max_retries is None else max_retries)
        # A disc is modelled as a chain of strips, which folds and bends only across them; a real disc folds
        # along any diameter. The execution lays a disc's strips (turning it about its own centre, which changes
        # nothing a camera sees) along the diameter the robot grasps: the perceived long axis.
        laid = list(self.laid)
        for st in states.values():
            if self.specs[st.index].geometry.shape == "disc" and st.target.yaw is not None:
                laid[st.index] = replace(laid[st.index], yaw=float(st.target.yaw))
        ex = Executor(self.cfg, self.specs, laid, self.seed, slips, frames=frames)
        try:
            return ex.run(list(steps), states, retries)
        finally:
            ex.close()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
        self._model = self._data = self._renderer = None


def probe_spec(spec: ObjectSpec, action: ProbeAction, seed: int = 0, world: dict | None = None, label: str = "",
               frames: int = 0, strength: float = 1.0, flap: float | None = None) -> ProbeRecord:
    """Probe one object on its own at the station, with a target measured from its spec (the ``probe`` command);
    ``frames`` > 0 records that many frames of the probe, ``strength`` asks for a firmer probe and ``flap`` for
    a fold of only a flap (Lab.probe)."""
    from .probing import run_probe

    ex, ey, ez = spec.geometry.extents()
    target = ProbeTarget((0.0, 0.0), (ex, ey), ez, spec.dimension, label or spec.name)
    return run_probe(spec, target, ProbeAction(action), world if world is not None else world_config(),
                     seed=seed, label=label or spec.name, frames=frames, strength=strength, flap=flap)


def scene_from_file(path: Path | str) -> LabScene:
    """A scene file: YAML with ``objects`` (spec names or paths, relative to the file), optional ``name`` and ``instruction``."""
    from .spec import is_spec_path, read_yaml

    path = Path(path)
    data = read_yaml(path, "scene file")
    if isinstance(data, list):
        data = {"objects": data}
    if not isinstance(data, dict) or not isinstance(data.get("objects"), list) or not data["objects"]:
        raise ProbeplanError(f"{path}: a scene file needs a non-empty list 'objects' of spec names or paths")
    unknown = sorted(set(data) - {"objects", "name", "instruction"})
    if unknown:
        raise ProbeplanError(f"{path}: unknown field {unknown[0]!r} (allowed: instruction, name, objects)")
    refs = []
    for ref in data["objects"]:
        ref = str(ref)
        if is_spec_path(ref):
            p = Path(ref)
            ref = str(p if p.is_absolute() else (path.parent / p))
        refs.append(ref)
    kw = {k: str(data[k]) for k in ("name", "instruction") if k in data}
    kw.setdefault("name", path.stem)
    return LabScene(refs, **kw)


def instance_scene(number: int) -> LabScene:
    """The objects of paper instance ``number`` as a scene."""
    from ..dataset import instance_objects

    return LabScene([o.spec for o in instance_objects(number)], name=f"instance_{number}")
