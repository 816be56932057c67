"""Carrying a plan out in the MuJoCo lab: the robot packs the scene's objects into the bin.

The scene's objects are simulated with their true materials (the same chains of
springy, possibly yielding pieces the probing station uses), free on the table,
beside a bin with walls. Two grippers and a pad act on them:

- a grasp is a weld between a gripper and the piece of the object under its
  fingers, switched on when the gripper closes and off when it opens (the
  simplified grasp); grippers and pad move kinematically (mocap bodies);
- ``pick``: a 1D or 2D object is held at both ends by the two grippers, a 3D one
  at the centre of its top by one; it is lifted, and the top camera checks that
  nothing was left on the table (a slip);
- ``bend``: both ends held, one swept round a circular arc towards the other
  while its wrist turns; ``fold``: both edges held, one carried over the object
  onto the other. The grippers keep holding the shape until the object is placed
  (a bend or fold the plan makes before handling another object is carried out
  just before this object's pick);
- ``place``: the RGB-D camera above the bin gives a height map; the footprint the
  robot knows (perceived, or as it bent or folded it) goes where it rests lowest,
  squared with the bin; it is lowered until it nearly rests (or the held object
  feels the surface), released, and the cameras check it is inside, below the rim;
- ``push``: the pad presses down on the object where it was placed until it feels
  the force limit, holds, and lifts.

Contact, deformation, yield, settling and stacking are all simulated. A step the
cameras find wrong is retried up to a limit. At the end the simulation itself is
measured: which objects lie inside the bin's inner volume, which were deformed
for good, how high the bin is filled.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from ..model import Dimension, Primitive, ProbeplanError, Step
from .base import CameraModel, ExecutionRecord, ObjectOutcome, ProbeTarget, StepOutcome
from .geometry import deformable_model, whole_geom
from .mjcf import (CONTACT_SOLREF, GRASP_SOLREF, GROUP_OBJECT, GROUP_ROBOT, PAD_CONTYPE, Xml, _assemble,
                   FLEX_SOLIMP, _bin, _environment, add_object, f)
from .ranges import timestep_for
from .spec import ObjectSpec
from .world import CameraPose, camera_poses, light_poses, rng_for

GRIPS = ("grip_a", "grip_b")
#: What a step says when its grippers closed on too little; such a step looks again (Executor.relocate) before a retry.
MISSED_ENDS = "the grippers did not close on both ends"
MISSED_OBJECT = "the grippers found nothing to close on"


def bin_geometry(cfg: dict) -> dict:
    """The bin's inner box in world coordinates: centre, inner size, floor and rim heights."""
    b, table_h = cfg["bin"], float(cfg["table"]["height"])
    sx, sy, sz = b["size"]
    w = b["wall"]
    return {"center": np.array(b["center"], float), "inner": (sx - 2 * w, sy - 2 * w, sz - w),
            "outer": (sx, sy, sz), "floor": table_h + w, "rim": table_h + sz, "table": table_h}


def _quat(yaw: float, pitch: float = 0.0) -> np.ndarray:
    qy = np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    qp = np.array([math.cos(pitch / 2), 0, -math.sin(pitch / 2), 0])   # about the gripper's -y
    w1, x1, y1, z1 = qy
    w2, x2, y2, z2 = qp
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def _smooth(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3 - 2 * s)


@dataclass
class Pose:
    pos: np.ndarray
    yaw: float = 0.0
    pitch: float = 0.0


@dataclass
class Held:
    """An object in the grippers, and what the robot knows of its shape: footprint points in the grippers' frame."""

    index: int
    grips: list[str]
    footprint: np.ndarray          # (N, 2) in the frame of the grips' centre and grip_a's yaw
    height: float                  # how far it hangs below the grip points
    shape: str = "as found"        # "as found", "bent", "folded"
    lifted: bool = False
    springy: bool = False          # the moved gripper felt it pull back towards its rest shape
    fold_radius: float = 0.0       # a fold: how far the fold line lies from grip_a (the grips' half chord)
    flap: float = 0.0              # a fold: the flap's length from the fold line to its edge


@dataclass
class ObjectState:
    name: str
    index: int
    target: ProbeTarget
    placed_at: np.ndarray | None = None     # where the robot released it (x, y), for push and retries
    released: dict | None = None            # the grippers' poses when they let it go
    held_shape: tuple | None = None         # (footprint, height, shape) it was held with
    pending_shape: str | None = None        # a bend / fold the plan made while the grippers were needed elsewhere


class SimulationUnstable(ProbeplanError):
    """The simulation stopped being physical (MuJoCo would reset its state): the execution ends there."""


class Executor:
    """One execution: the compiled table-with-bin model, its data, and the robot's motions."""

    def __init__(self, cfg: dict, specs: list[ObjectSpec], laid: list, seed: int, slips: dict[str, int] | None = None,
                 frames: bool = True):
        import mujoco

        from .render import ModelRenderer
        from .mjcf import compile_model

        self.cfg, self.specs, self.seed = cfg, specs, seed
        self.ex = cfg["execution"]
        self.slips = dict(slips or {})
        self.geo = bin_geometry(cfg)
        sim = cfg["simulation"]
        table_h = self.geo["table"]
        cams = camera_poses(cfg["cameras"], cfg["jitter"], rng_for(seed, "cameras"))
        lights = light_poses(cfg["lights"], cfg["jitter"], rng_for(seed, "lights"))
        c = self.geo["center"]
        bc = self.ex["bin_camera"]
        bin_cam = CameraPose("bin", np.array([c[0], c[1], table_h + bc["height"]]), np.array([c[0], c[1], table_h]),
                             np.array([0.0, 1.0, 0.0]), float(bc["fovy"]))
        off = np.array(self.ex["bin_side_camera"]["offset"], float)
        mid = np.array([c[0], c[1], table_h + self.geo["outer"][2] / 2])
        bin_side = CameraPose("bin_side", mid + off, mid, np.array([0.0, 0.0, 1.0]), 45.0)
        all_cams = {**cams, "bin": bin_cam, "bin_side": bin_side}
        img = cfg["image"]
        self.cameras: dict[str, CameraModel] = {n: p.model(img["width"], img["height"]) for n, p in all_cams.items()}
        bw, bh = bc["image"]
        self.cameras["bin"] = bin_cam.model(bw, bh)

        x = Xml()
        t = cfg["table"]
        _environment(x, t, all_cams, lights, t["rgba"], t["friction"])
        _bin(x, cfg["bin"], table_h)
        # Solids carry their load over their whole section here: in the bin what is laid on a solid presses far
        # more of it than the pad does (the probing station's load cone, geometry.loaded_area, would make a sponge
        # under a sheet give way too far; with it a packed cloth stood 72 mm out and one run became unstable).
        self.models = [deformable_model(s, sim["rod_segments"], sim["sheet_strips"], sim["solid_layers"]) for s in specs]
        self.body_names: list[list[str]] = []
        for i, (spec, om, lo) in enumerate(zip(specs, self.models, laid)):
            # sheets get near-rigid contacts (as every object at the probing station does): pressed by their own
            # spring against the bin, a film would otherwise sink millimetres into its floor and walls
            self.body_names.append(add_object(x, spec, om, f"obj{i}", (lo.position[0], lo.position[1], table_h), lo.yaw,
                                              free=True, solimp=FLEX_SOLIMP if spec.dimension is Dimension.D2 else ""))
        ee = cfg["end_effector"]
        rgba, wrist = f(ee["rgba"]), f(ee["wrist_rgba"])
        nocol = f'contype="0" conaffinity="0" group="{GROUP_ROBOT}"'
        self.park = {"grip_a": np.array([-0.05, -0.30, table_h + 0.35]), "grip_b": np.array([0.05, -0.30, table_h + 0.35]),
                     "pad": np.array([0.33, -0.05, table_h + 0.40])}
        for g in GRIPS:
            x.bodies.append(
                f'<body name="{g}" mocap="true" pos="{f(self.park[g])}">'
                f'<geom type="box" pos="0 0.011 0.012" size="0.006 0.003 0.012" rgba="{rgba}" {nocol}/>'
                f'<geom type="box" pos="0 -0.011 0.012" size="0.006 0.003 0.012" rgba="{rgba}" {nocol}/>'
                f'<geom type="box" pos="0 0 0.030" size="0.014 0.02 0.006" rgba="{rgba}" {nocol}/>'
                f'<geom type="cylinder" pos="0 0 0.10" size="0.012 0.065" rgba="{wrist}" {nocol}/></body>')
        r = ee["pad_radius"]
        # the pad hangs from a kinematic carriage on a force-limited vertical servo: it presses no harder than
        # the limit, however stiff the object below
        limit = float(self.ex["push"]["force_limit"])
        x.bodies.append(
            f'<body name="pad_carriage" mocap="true" pos="{f(self.park["pad"])}">'
            f'<geom type="cylinder" pos="0 0 0.17" size="0.012 0.04" rgba="{wrist}" {nocol}/>'
            f'<body name="pad" gravcomp="1"><joint name="pad_z" type="slide" axis="0 0 1" range="-0.2 0.01" damping="4" '
            f'armature="0.01"/>'
            f'<geom name="pad_geom" type="cylinder" pos="0 0 0.004" size="{f(r * 1.6, 0.004)}" rgba="{rgba}" mass="0.1" '
            f'contype="{PAD_CONTYPE}" conaffinity="0" group="{GROUP_ROBOT}" solref="{CONTACT_SOLREF}"/>'
            f'<geom type="cylinder" pos="0 0 0.07" size="0.01 0.065" rgba="{wrist}" {nocol} mass="0.05"/></body></body>')
        x.actuators.append(f'<position name="pad_act" joint="pad_z" kp="2000" dampratio="1" forcerange="{f(-limit, limit)}"/>')
        for g in GRIPS:
            x.equality.append(f'<weld name="hold_{g}" body1="{g}" body2="obj0_b0" active="false" '
                              f'solref="{GRASP_SOLREF}" solimp="0.99 0.9999 0.001"/>')
        # the shortest step any of the objects needs (a rod that snaps back fast when let go: ranges.timestep_for)
        dt = min((timestep_for(s, cfg) for s in specs), default=float(sim["timestep"]))
        xml = _assemble("execution", x, img["width"], img["height"], dt, cfg["ambient"])
        # objects at rest sleep (MuJoCo skips them) until something touches them
        xml = xml.replace('cone="elliptic"/>', f'cone="elliptic" sleep_tolerance="{float(self.ex["sleep_tolerance"]):g}">'
                                               '<flag sleep="enable"/></option>', 1)
        self.model = compile_model(xml, "execution scene")
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._id = lambda kind, name: mujoco.mj_name2id(m, kind, name)
        B = mujoco.mjtObj.mjOBJ_BODY
        self.grip_body = {g: self._id(B, g) for g in GRIPS}
        self.mocap = {g: int(m.body_mocapid[self._id(B, g)]) for g in GRIPS}
        self.mocap["pad"] = int(m.body_mocapid[self._id(B, "pad_carriage")])
        self.pad_act = self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, "pad_act")
        self.weld = {g: self._id(mujoco.mjtObj.mjOBJ_EQUALITY, f"hold_{g}") for g in GRIPS}
        self.pad_geom = self._id(mujoco.mjtObj.mjOBJ_GEOM, "pad_geom")
        self.obj_bodies = [np.array([self._id(B, n) for n in names]) for names in self.body_names]
        self.body_owner = np.full(m.nbody, -1)
        for i, bodies in enumerate(self.obj_bodies):
            self.body_owner[bodies] = i
        self.geom_owner = self.body_owner[m.geom_bodyid]
        self.pose = {g: Pose(self.park[g].copy()) for g in (*GRIPS, "pad")}
        self.held: Held | None = None
        mujoco.mj_forward(m, self.data)
        self.renderer = ModelRenderer(m, img["width"], img["height"])
        self.bin_renderer = ModelRenderer(m, bw, bh)
        vid = self.ex["video"]
        self.want_frames = frames
        self.video_renderer = ModelRenderer(m, vid["width"], vid["height"]) if frames else None
        self.frames: list[np.ndarray] = []
        self.t = 0.0
        self._next_frame = 0.0
        self._slip_at: float | None = None

    # ------------------------------------------------------------------ stepping

    def close(self) -> None:
        for r in (self.renderer, self.bin_renderer, self.video_renderer):
            if r is not None:
                r.close()

    def _set_mocap(self) -> None:
        for g, p in self.pose.items():
            k = self.mocap[g]
            self.data.mocap_pos[k] = p.pos
            self.data.mocap_quat[k] = _quat(p.yaw, p.pitch)

    def _step(self, n: int, each=None) -> None:
        import mujoco

        m, d = self.model, self.data
        dt = m.opt.timestep
        for i in range(n):
            if each is not None and each(i) is False:
                break
            self._set_mocap()
            mujoco.mj_step(m, d)
            self.t += dt
            if self.want_frames and self.t >= self._next_frame:
                self.frames.append(self.video_renderer.render(d, "side"))
                self._next_frame += float(self.ex["video"]["interval"])
            if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number or not np.all(np.isfinite(d.qvel[:6])):
                raise SimulationUnstable(f"the simulation became unstable at t={self.t:.2f} s")

    def wait(self, seconds: float) -> None:
        self._step(max(1, int(round(seconds / self.model.opt.timestep))))

    def move(self, goals: dict[str, Pose], duration: float | None = None, stop=None) -> bool:
        """Move grippers / pad to ``goals`` along smooth straight lines; ``stop()`` True ends the motion early."""
        start = {g: Pose(self.pose[g].pos.copy(), self.pose[g].yaw, self.pose[g].pitch) for g in goals}
        if duration is None:
            dist = max(float(np.linalg.norm(goals[g].pos - start[g].pos)) for g in goals)
            turn = max(abs(goals[g].yaw - start[g].yaw) + abs(goals[g].pitch - start[g].pitch) for g in goals)
            duration = max(float(self.ex["min_move"]), dist / float(self.ex["speed"]), turn / 3.0)
        n = max(1, int(round(duration / self.model.opt.timestep)))
        stopped = [False]

        def each(i: int):
            if stop is not None and stop():
                stopped[0] = True
                return False
            s = _smooth((i + 1) / n)
            for g, goal in goals.items():
                a = start[g]
                self.pose[g] = Pose(a.pos + (goal.pos - a.pos) * s, a.yaw + (goal.yaw - a.yaw) * s,
                                    a.pitch + (goal.pitch - a.pitch) * s)
            if self._slip_at is not None and s >= self._slip_at:
                self.release()
                self._slip_at = None
            return None

        self._step(n, each)
        return stopped[0]

    # ------------------------------------------------------------------ grasping

    def grasp(self, g: str, index: int, depth: float = 0.0, lowest: bool = False) -> bool:
        """Close gripper ``g``: weld it to the piece of object ``index`` nearest its fingers, if one is within reach.

        ``depth``: how far down the object's side the fingers reach; ``lowest``: close on its lowest piece
        instead (the second gripper of a 3D object's grasp holds it from below).
        """
        d = self.data
        p = self.pose[g].pos
        bodies = self.obj_bodies[index]
        # fingers reach down the object's side: what counts is the distance across, and below the top's height
        rel = d.xpos[bodies] - p
        dist = np.linalg.norm(rel[:, :2], axis=1) + np.maximum(np.abs(rel[:, 2]) - depth, 0.0)
        k = int(np.argmin(dist)) if lowest is False else int(np.argmin(d.xpos[bodies][:, 2]))
        if dist[k] > float(self.ex["grasp_reach"]):
            return False
        self.model.eq_obj2id[self.weld[g]] = bodies[k]
        self.anchor(g)
        self.data.eq_active[self.weld[g]] = 1
        return True

    def anchor(self, g: str) -> None:
        """Hold gripper ``g``'s piece where it is now relative to the gripper (at a grasp, and after a bend or fold).

        After a bend or fold the wrists give way to the object, so that a shape the grippers forced a little past
        what the object's joints allow (a turn about an axis a few degrees off the object's own, from the
        perceived orientation) is not held as a fight between the two grasps: what remains is the object's own
        springiness and weight.
        """
        import mujoco

        m, d = self.model, self.data
        eq = self.weld[g]
        b1, b2 = self.grip_body[g], int(m.eq_obj2id[eq])
        q1inv, rel = np.zeros(4), np.zeros(4)
        mujoco.mju_negQuat(q1inv, d.xquat[b1])
        mujoco.mju_mulQuat(rel, q1inv, d.xquat[b2])
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = d.xmat[b1].reshape(3, 3).T @ (d.xpos[b2] - d.xpos[b1])
        m.eq_data[eq, 6:10] = rel

    def release(self) -> None:
        for g in GRIPS:
            self.data.eq_active[self.weld[g]] = 0

    def holding(self) -> list[str]:
        return [g for g in GRIPS if self.data.eq_active[self.weld[g]]]

    def _contact_load(self, index: int) -> float:
        """Total normal force on object ``index`` from anything but itself (what a wrist force sensor feels)."""
        import mujoco

        d = self.data
        total = 0.0
        force = np.zeros(6)
        for c in range(d.ncon):
            con = d.contact[c]
            o1, o2 = self.geom_owner[con.geom1], self.geom_owner[con.geom2]
            if (o1 == index) != (o2 == index):
                mujoco.mj_contactForce(self.model, d, c, force)
                total += abs(force[0])
        return total

    def grip_load(self, g: str) -> tuple[float, float]:
        """What gripper ``g``'s wrist feels from what it holds: (force N, torque N m), from its grasp constraint."""
        import mujoco

        d = self.data
        rows = np.nonzero((d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
                          & (d.efc_id[:d.nefc] == self.weld[g]))[0]
        if len(rows) < 6 or not d.eq_active[self.weld[g]]:
            return 0.0, 0.0
        fr = d.efc_force[rows]
        return float(np.linalg.norm(fr[:3])), float(np.linalg.norm(fr[3:6]))

    def comply(self, g: str, rounds: int = 10, dt: float = 0.02) -> None:
        """Let gripper ``g`` give way to what it holds: move it to where its grasp would pull no more.

        The wrist yields in position only (a compliant arm), a few times over: a shape the grippers forced a
        little too far (a fold whose layers cannot lie as close as commanded) relaxes to what the object takes.
        """
        d = self.data
        eq = self.weld[g]
        if not d.eq_active[eq]:
            return
        b2 = int(self.model.eq_obj2id[eq])
        rel = self.model.eq_data[eq, 3:6].copy()
        for _ in range(rounds):
            R1 = d.xmat[self.grip_body[g]].reshape(3, 3)
            want = d.xpos[b2] - R1 @ rel
            self.pose[g] = Pose(want.copy(), self.pose[g].yaw, self.pose[g].pitch)
            self.wait(dt)

    def _pad_force(self) -> float:
        import mujoco

        d = self.data
        total, force = 0.0, np.zeros(6)
        for c in range(d.ncon):
            con = d.contact[c]
            if con.geom1 == self.pad_geom or con.geom2 == self.pad_geom:
                mujoco.mj_contactForce(self.model, d, c, force)
                total += abs(force[0])
        return total

    # ------------------------------------------------------------------ seeing

    def depth_points(self, camera: str, renderer) -> np.ndarray:
        """World points (H·W × 3) the camera's depth image sees, the robot's own arms left out."""
        depth = renderer.render_depth(self.data, camera, hidden_groups=(GROUP_ROBOT,))
        cam = self.cameras[camera]
        h, w = depth.shape
        us, vs = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        rays = np.linalg.solve(np.asarray(cam.K), np.stack([us.ravel(), vs.ravel(), np.ones(h * w)]))
        pc = rays * depth.ravel()
        T = np.asarray(cam.world_to_camera)
        R, t = T[:3, :3], T[:3, 3]
        return (R.T @ (pc - t[:, None])).T

    def bin_heightmap(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Height map over the bin's outer footprint from the camera above it: (x edges, y edges, max z per cell)."""
        pts = self.depth_points("bin", self.bin_renderer)
        c, (ox, oy, _) = self.geo["center"], self.geo["outer"]
        cell = float(self.ex["heightmap_cell"])
        nx, ny = int(math.ceil(ox / cell)), int(math.ceil(oy / cell))
        x0, y0 = c[0] - nx * cell / 2, c[1] - ny * cell / 2
        i = np.floor((pts[:, 0] - x0) / cell).astype(int)
        j = np.floor((pts[:, 1] - y0) / cell).astype(int)
        ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        hm = np.full((nx, ny), -np.inf)
        np.maximum.at(hm, (i[ok], j[ok]), pts[ok, 2])
        # cells no pixel fell in (hidden behind a wall or a tall object) take their highest neighbour
        for _ in range(4):
            unseen = ~np.isfinite(hm)
            if not unseen.any():
                break
            pad = np.pad(hm, 1, constant_values=-np.inf)
            neigh = np.max([pad[1 + a:nx + 1 + a, 1 + b:ny + 1 + b] for a in (-1, 0, 1) for b in (-1, 0, 1)], axis=0)
            hm[unseen] = neigh[unseen]
        hm[~np.isfinite(hm)] = self.geo["floor"]
        return x0 + np.arange(nx + 1) * cell, y0 + np.arange(ny + 1) * cell, hm

    def table_heights(self) -> tuple[np.ndarray, tuple]:
        """Height map of the whole table from the top camera (5 mm cells), the robot left out."""
        pts = self.depth_points("top", self.renderer)
        tx, ty = self.cfg["table"]["size"]
        cell = 0.005
        nx, ny = int(tx / cell), int(ty / cell)
        i = np.floor((pts[:, 0] + tx / 2) / cell).astype(int)
        j = np.floor((pts[:, 1] + ty / 2) / cell).astype(int)
        ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        hm = np.full((nx, ny), self.geo["table"])
        np.maximum.at(hm, (i[ok], j[ok]), pts[ok, 2])
        return hm, (-tx / 2, -ty / 2, cell)

    @staticmethod
    def _cells(grid: tuple, x: float, y: float, half: tuple[float, float], yaw: float, shape) -> np.ndarray:
        """Mask of the cells of a table height map inside the rectangle centred at (x, y)."""
        x0, y0, cell = grid
        nx, ny = shape
        cx = x0 + (np.arange(nx) + 0.5) * cell
        cy = y0 + (np.arange(ny) + 0.5) * cell
        X, Y = np.meshgrid(cx, cy, indexing="ij")
        c, s = math.cos(-yaw), math.sin(-yaw)
        lx, ly = c * (X - x) - s * (Y - y), s * (X - x) + c * (Y - y)
        return (np.abs(lx) <= half[0]) & (np.abs(ly) <= half[1])

    def look_after_place(self, before_table: np.ndarray, grid, origin: ObjectState) -> str:
        """What the cameras show after a place: in_bin, above_rim or outside_bin."""
        _, _, hm = self.bin_heightmap()
        if hm.max() > self.geo["rim"] + float(self.ex["rim_tolerance"]):
            return "above_rim"
        after, _ = self.table_heights()
        new = after - before_table > 0.004
        # an object that misses the bin lands beside it: look at the table around the bin's walls
        c, (ox, oy, _) = self.geo["center"], self.geo["outer"]
        ring = self._cells(grid, c[0], c[1], (ox / 2 + 0.15, oy / 2 + 0.15), 0.0, after.shape)
        new &= ring & ~self._cells(grid, c[0], c[1], (ox / 2 + 0.005, oy / 2 + 0.005), 0.0, after.shape)
        if new.sum() >= 6:
            return "outside_bin"
        return "in_bin"

    def still_on_table(self, table: np.ndarray, grid, target: ProbeTarget) -> bool:
        """Does the top camera still see the object where it lay (a slipped grasp)?"""
        yaw = target.yaw if target.yaw is not None else 0.0
        mask = self._cells(grid, target.position[0], target.position[1],
                           (target.long_side / 2 * 0.8, max(target.short_side / 2 * 0.8, 0.003)), yaw, table.shape)
        if not mask.any():
            return False
        rise = table[mask] - self.geo["table"]
        return float(np.mean(rise > min(0.6 * target.height, 0.003) - 1e-4)) > 0.3 and float(rise.max()) < target.height + 0.02

    def relocate(self, o: ObjectState) -> bool:
        """Look for the object again where it lay, with the top camera's depth, and act on where it is now.

        A failed grasp can drag a sheet or cloth aside. The table's height map is compared with the
        empty table; of the raised regions, the one that overlaps most with the object's last known
        footprint (grown by a few centimetres) is taken, and its minimum-area rectangle becomes the
        object's new footprint. False (and the target unchanged) when nothing raised is there.
        """
        import cv2

        table, grid = self.table_heights()
        t = o.target
        x0, y0, cell = grid
        raised = (table - self.geo["table"] > max(min(0.5 * t.height, 0.003), 0.0008)).astype(np.uint8)
        yaw = t.yaw if t.yaw is not None else 0.0
        near = self._cells(grid, t.position[0], t.position[1], (t.long_side / 2 + 0.05, t.short_side / 2 + 0.05),
                           yaw, table.shape)
        n, labels = cv2.connectedComponents(raised, connectivity=8)
        overlap = np.bincount(labels[near], minlength=n)       # cells of each raised region inside ``near``
        overlap[0] = 0                                         # (region 0 is the bare table)
        best = int(np.argmax(overlap))
        if overlap[best] < 4:
            return False
        ii, jj = np.nonzero(labels == best)
        pts = np.column_stack([x0 + (ii + 0.5) * cell, y0 + (jj + 0.5) * cell]).astype(np.float32)
        (cx, cy), (w, h), angle = cv2.minAreaRect(pts)
        length, width = (w, h) if w >= h else (h, w)
        theta = math.radians(angle) if w >= h else math.radians(angle + 90.0)
        length, width = length + cell, width + cell
        extent = (abs(length * math.cos(theta)) + abs(width * math.sin(theta)),
                  abs(length * math.sin(theta)) + abs(width * math.cos(theta)))
        o.target = replace(t, position=(float(cx), float(cy)), extent=extent, length=float(length),
                           width=float(width), yaw=float(theta % math.pi))
        return True

    # ------------------------------------------------------------------ where to act

    def grasp_points(self, t: ProbeTarget) -> dict[str, np.ndarray]:
        top = self.geo["table"] + t.height
        yaw = t.yaw if t.yaw is not None else 0.0
        if t.dimension is Dimension.D3:
            p = np.array([t.position[0], t.position[1], top])
            return {"grip_a": p, "grip_b": p.copy()}
        u = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        half = t.long_side / 2 * (1 - 2 * float(self.ex["grasp_inset"]))
        c = np.array([t.position[0], t.position[1], top])
        return {"grip_a": c - u * half, "grip_b": c + u * half}

    def _grip_frame(self, grips: list[str]) -> tuple[np.ndarray, float]:
        centre = np.mean([self.pose[g].pos for g in grips], axis=0)
        return centre, self.pose[grips[0]].yaw

    def _footprint_from_world(self, pts_world: np.ndarray, grips: list[str]) -> np.ndarray:
        centre, yaw = self._grip_frame(grips)
        c, s = math.cos(-yaw), math.sin(-yaw)
        d = pts_world - centre[:2]
        return np.column_stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]])

    def _rect(self, t: ProbeTarget) -> np.ndarray:
        """The perceived footprint's corners (world x, y)."""
        yaw = t.yaw if t.yaw is not None else 0.0
        hl, hw = t.long_side / 2, t.short_side / 2
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([[t.position[0] + c * a - s * b, t.position[1] + s * a + c * b]
                         for a in (-hl, hl) for b in (-hw, hw)])

    # ------------------------------------------------------------------ the primitives

    def approach_and_grasp(self, o: ObjectState) -> list[str]:
        pts = self.grasp_points(o.target)
        yaw = o.target.yaw if o.target.yaw is not None else 0.0
        above = {g: Pose(p + [0, 0, float(self.ex["approach_height"])], yaw) for g, p in pts.items()}
        self.move(above)
        self.move({g: Pose(p.copy(), yaw) for g, p in pts.items()})
        if o.target.dimension is Dimension.D3:
            # a 3D object is held around its whole height: one gripper's weld on its top piece, the other's on
            # its bottom piece (the same for a one-piece object), so nothing of it hangs from the grasp
            if not self.grasp("grip_a", o.index, depth=o.target.height):
                return []
            if len(self.obj_bodies[o.index]) > 1 and self.grasp("grip_b", o.index, depth=o.target.height, lowest=True):
                return ["grip_a", "grip_b"]
            return ["grip_a"]
        closed = [g for g in pts if self.grasp(g, o.index, depth=0.01)]
        return closed

    def shape(self, o: ObjectState, kind: str) -> tuple[bool, str]:
        """Bend or fold the object where it lies, and keep holding it so."""
        if self.held is not None:
            self.put_down_held()
        t = o.target
        if t.dimension is Dimension.D3:
            return False, f"cannot {kind} a 3D object"
        closed = self.approach_and_grasp(o)
        if len(closed) < 2:
            self.release()
            self.park_all()
            return False, MISSED_ENDS
        a, b = self.pose["grip_a"].pos.copy(), self.pose["grip_b"].pos.copy()
        yaw = self.pose["grip_a"].yaw
        u = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        v = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        chord = float(np.linalg.norm(b - a))
        ends = t.long_side * float(self.ex["grasp_inset"])
        if kind == "bend":
            phi_max = math.radians(float(self.ex["bend_angle"]))

            def arc(phi: float) -> Pose:
                if phi < 1e-6:
                    return Pose(b.copy(), yaw)
                r = chord / phi
                return Pose(a + u * (r * math.sin(phi)) + v * (r * (1 - math.cos(phi))), yaw + phi)

            n = 40
            for k in range(1, n + 1):
                self.move({"grip_b": arc(phi_max * k / n)}, duration=1.4 / n)
            r = chord / phi_max
            phis = np.linspace(0, phi_max, 60)
            pts = [a + u * (r * np.sin(p)) + v * (r * (1 - np.cos(p))) for p in phis]
            pts.append(a - u * ends)
            end_b = arc(phi_max)
            pts.append(end_b.pos + ends * np.array([math.cos(end_b.yaw), math.sin(end_b.yaw), 0]))
            pts = np.array(pts)[:, :2]
            pad = t.short_side / 2
            pts = np.vstack([pts + [dx, dy] for dx in (-pad, pad) for dy in (-pad, pad)])
            height = t.height
        else:
            fo = self.ex["fold"]
            th_max = math.radians(float(fo["angle"]))
            xc = (a + b) / 2
            rr = chord / 2
            z0 = b[2] + float(fo["clearance"])

            def over(th: float) -> Pose:
                return Pose(xc + u * (rr * math.cos(th)) + np.array([0, 0, z0 - b[2] + rr * math.sin(th)
                                                                      - float(fo["clearance"]) * math.cos(th)]),
                            yaw, th)

            n = 40
            for k in range(1, n + 1):
                self.move({"grip_b": over(th_max * k / n)}, duration=1.6 / n)
                # the wrists are compliant while folding: each grasp gives way to what the sheet takes, so a
                # turn about an axis a little off the sheet's own does not become a fight between the grasps
                for g in GRIPS:
                    self.anchor(g)
            hw = t.short_side / 2
            edge = a - u * ends
            pts = np.array([edge[:2] + v[:2] * hw, edge[:2] - v[:2] * hw, xc[:2] + v[:2] * hw, xc[:2] - v[:2] * hw])
            height = 2 * t.height + float(fo["clearance"])
        for g in GRIPS:
            self.anchor(g)
        self.wait(0.1)
        # what the wrist of the moved gripper feels: a springy object pulls back towards its rest shape
        _, torque = self.grip_load("grip_b")
        springy = torque > float(self.ex["springy_torque"])
        self.held = Held(o.index, ["grip_a", "grip_b"], self._footprint_from_world(pts, ["grip_a", "grip_b"]),
                         height, "bent" if kind == "bend" else "folded", springy=springy,
                         fold_radius=chord / 2 if kind == "fold" else 0.0, flap=chord / 2 + ends)
        feel = f"; it pulls back with {torque:.2f} N m: springy" if springy else ""
        return True, f"{'bent' if kind == 'bend' else 'folded'} on the table; held so until placed{feel}"

    def shape_with_retries(self, o: ObjectState, kind: str, max_retries: int) -> tuple[bool, str, int]:
        """:meth:`shape`, tried again (up to ``max_retries`` more times) after looking where the object lies now,
        when the grippers did not close on both ends. Returns (ok, note, attempts)."""
        attempt, ok, note = 0, False, ""
        while attempt <= max_retries:
            attempt += 1
            ok, note = self.shape(o, kind)
            if ok or note != MISSED_ENDS or not self.relocate(o):
                break
        if attempt > 1:
            note += f" (attempt {attempt}, after looking again where it lies)"
        return ok, note, attempt

    def put_down_held(self) -> None:
        """Let go of a held object where it is (it keeps only what its material keeps)."""
        self.release()
        self.held = None
        self.park_all()

    def park_all(self) -> None:
        up = {g: Pose(self.pose[g].pos + [0, 0, 0.06], self.pose[g].yaw, self.pose[g].pitch) for g in GRIPS}
        self.move(up)
        self.move({g: Pose(self.park[g].copy()) for g in GRIPS})

    def pick(self, o: ObjectState, slip: bool) -> tuple[bool, str, bool]:
        """Grasp (unless a bend or fold already holds it) and lift. Returns (ok, note, grasp held)."""
        before, grid = self.table_heights()
        if self.held is None or self.held.index != o.index:
            if self.held is not None:
                self.put_down_held()
            closed = self.approach_and_grasp(o)
            need = 1 if o.target.dimension is Dimension.D3 else 2
            if len(closed) < need:
                self.release()
                self.park_all()
                return False, MISSED_OBJECT, False
            t = o.target
            self.held = Held(o.index, closed, self._footprint_from_world(self._rect(t), closed), t.height)
        grips = self.held.grips
        if slip:
            self._slip_at = 0.4
        lift = float(self.ex["lift"])
        self.move({g: Pose(self.pose[g].pos + [0, 0, lift], self.pose[g].yaw, self.pose[g].pitch) for g in grips})
        self._slip_at = None
        self.wait(0.15)
        table, _ = self.table_heights()
        if not self.holding() or (self.held.shape == "as found" and self.still_on_table(table, grid, o.target)):
            self.release()
            self.held = None
            self.park_all()
            self.wait(0.2)
            return False, "the grasp slipped: the object is still on the table", False
        carry = self.geo["rim"] + float(self.ex["carry_clearance"]) + self.held.height
        self.move({g: Pose(np.array([self.pose[g].pos[0], self.pose[g].pos[1], max(carry, self.pose[g].pos[2])]),
                           self.pose[g].yaw, self.pose[g].pitch) for g in grips})
        self.held.lifted = True
        self._table_before = before
        return True, "lifted", True

    def choose_placement(self, held: Held) -> tuple[np.ndarray, float, float, bool]:
        """Where in the bin the held footprint rests lowest: (centre x, y), yaw of the grip frame, rest z, fits."""
        xe, ye, hm = self.bin_heightmap()
        c, (ix, iy, _) = self.geo["center"], self.geo["inner"]
        margin, step = float(self.ex["placement_margin"]), float(self.ex["placement_step"])
        cx = (xe[:-1] + xe[1:]) / 2
        cy = (ye[:-1] + ye[1:]) / 2
        fp = held.footprint
        # the footprint's own long axis, squared with the bin's x or y axis
        cov = np.cov(fp.T) if len(fp) > 2 else np.eye(2)
        w, vecs = np.linalg.eigh(cov)
        axis = math.atan2(vecs[1, -1], vecs[0, -1])
        grip_yaw = self._grip_frame(held.grips)[1]
        thin = held.height < 0.012
        best = None
        for turn in (0.0, math.pi / 2, math.pi, 3 * math.pi / 2):
            world = turn - axis                       # the footprint's frame → world, once turned
            rot = (world - grip_yaw + math.pi) % (2 * math.pi) - math.pi     # how far the grippers turn
            cr, sr = math.cos(world), math.sin(world)
            pts = np.column_stack([cr * fp[:, 0] - sr * fp[:, 1], sr * fp[:, 0] + cr * fp[:, 1]])
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            size = hi - lo
            slack = np.array([ix, iy]) - size
            fits = bool(np.all(slack >= 0.001))
            if fits:
                # keep up to the margin off the walls, less where the footprint leaves less room
                mx_, my_ = (min(margin, v / 2) for v in slack)
                xs = np.arange(c[0] - ix / 2 + mx_ + size[0] / 2, c[0] + ix / 2 - mx_ - size[0] / 2 + 1e-9, step)
                ys = np.arange(c[1] - iy / 2 + my_ + size[1] / 2, c[1] + iy / 2 - my_ - size[1] / 2 + 1e-9, step)
                xs = xs if len(xs) else np.array([c[0]])
                ys = ys if len(ys) else np.array([c[1]])
            else:
                xs, ys = np.array([c[0]]), np.array([c[1]])
            for x in xs:
                mx = np.abs(cx - x) <= size[0] / 2
                for y in ys:
                    my = np.abs(cy - y) <= size[1] / 2
                    sub = hm[np.ix_(mx, my)]
                    rest = float(sub.max()) if sub.size else self.geo["floor"]
                    # a sheet must lie on a nearly flat bed (draped over steps it would crease); anything else
                    # on enough of its footprint to stand steady
                    if thin:
                        steady = sub.size > 0 and rest - float(sub.min()) <= float(self.ex["flat_bed"])
                    else:
                        steady = sub.size > 0 and float(np.mean(sub >= rest - 0.006)) >= float(self.ex["support"])
                    spread = round(rest - float(sub.min()), 3) if thin and sub.size else 0.0
                    # ties: towards an end of the bin (a solid: whichever end is nearer, so tall solids stand at
                    # the ends and leave the middle for what lies across them), then towards a long wall
                    end = x - (c[0] - ix / 2) if thin else min(x - (c[0] - ix / 2), c[0] + ix / 2 - x)
                    key = (not fits, not steady, spread, round(rest, 3), round(end, 3), round(y, 3), round(abs(rot), 3))
                    if best is None or key < best[0]:
                        # grip-frame centre: the footprint box centre is at (lo + hi) / 2 in the turned frame
                        off = (lo + hi) / 2
                        best = (key, np.array([x - off[0], y - off[1]]), rot, rest, fits)
        _, centre, rot, rest, fits = best
        return centre, rot, rest, fits and rest + held.height <= self.geo["rim"] + float(self.ex["in_bin_tolerance"])

    def choose_springy_fold_placement(self, held: Held) -> tuple[np.ndarray, float, float, bool, str] | None:
        """Where a springy fold goes, and how it is let go: (grip-frame centre, turn, bed, fits, mode).

        The fold line is the footprint's edge at the grips' +x (towards where the flap was). ``wall``: the fold
        line along a long wall; the flap is opened to stand against it (it stands its own length above the bed),
        so the wall holds what the film springs open to. ``flat``: the fold line along the bin's middle, the flap
        opened down across the other half, the film lying across the bin between its walls (it rises a little
        where it is wider than the bin). Whichever leaves the film's top lowest, then the corner. None when it
        fits neither way.
        """
        xe, ye, hm = self.bin_heightmap()
        c, (ix, iy, _) = self.geo["center"], self.geo["inner"]
        cx, cy = (xe[:-1] + xe[1:]) / 2, (ye[:-1] + ye[1:]) / 2
        gap = float(self.ex["fold"]["wall_gap"])
        margin, step = float(self.ex["placement_margin"]), float(self.ex["placement_step"])
        fp = held.footprint
        fold_x = float(fp[:, 0].max())
        grip_yaw = self._grip_frame(held.grips)[1]
        rim = self.geo["rim"]
        best = None
        for mode in ("wall", "flat"):
            for side in (1.0, -1.0):
                world = side * math.pi / 2                  # the grips' +x points at that wall
                rot = (world - grip_yaw + math.pi) % (2 * math.pi) - math.pi
                cr, sr = math.cos(world), math.sin(world)
                pts = np.column_stack([cr * fp[:, 0] - sr * fp[:, 1], sr * fp[:, 0] + cr * fp[:, 1]])
                lo, hi = pts.min(axis=0), pts.max(axis=0)
                wall_y = c[1] + side * iy / 2
                # flat: the fold line off the middle by what the film is wider than the bin, so the half it lies on
                # stays inside and the flap opens against the far wall
                shift = max(0.0, fold_x - float(fp[:, 0].min()) - iy / 2 + 0.002)
                fold_y = wall_y - side * gap if mode == "wall" else c[1] + side * shift
                y = fold_y - side * fold_x                  # grip-frame centre
                if not (c[1] - iy / 2 <= y + lo[1] and y + hi[1] <= c[1] + iy / 2):
                    continue
                room = ix - (hi[0] - lo[0])
                if room < 0.001:
                    continue
                mx = min(margin, room / 2)
                xs = np.arange(c[0] - ix / 2 + mx - lo[0], c[0] + ix / 2 - mx - hi[0] + 1e-9, step)
                inward = side * (wall_y - cy)               # cells' distance in from that wall
                if mode == "wall":                          # the bed, and the strip along the wall for the flap
                    my = ((cy >= y + lo[1]) & (cy <= y + hi[1]) | (inward <= gap + 0.004)) & (inward >= 0.004)
                    top = held.flap
                else:                                       # the whole width
                    my = (inward >= 0.004) & (inward <= iy - 0.004)
                    top = float(self.ex["fold"]["flat_rise"])
                for x in xs:
                    mxs = (cx >= x + lo[0]) & (cx <= x + hi[0])
                    sub = hm[np.ix_(mxs, my)]
                    rest = float(sub.max()) if sub.size else self.geo["floor"]
                    low = rest + top <= rim
                    key = (not low, round(rest + top, 3), round(abs(x - (c[0] - ix / 2)), 3), round(abs(rot), 3))
                    if best is None or key < best[0]:
                        best = (key, np.array([x, y]), rot, rest, low, mode)
        if best is None:
            return None
        return best[1], best[2], best[3], best[4], best[5]

    def open_fold(self, held: Held, angle_deg: float) -> None:
        """Turn a fold's flap back about its fold line to ``angle_deg`` (180 = folded, 0 = flat)."""
        a = self.pose["grip_a"]
        yaw = a.yaw
        u = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        rr, clear = held.fold_radius, float(self.ex["fold"]["clearance"])
        xc = a.pos + u * rr

        def at(th: float) -> np.ndarray:
            return xc + u * (rr * math.cos(th)) + np.array([0, 0, clear + rr * math.sin(th) - clear * math.cos(th)])

        b = self.pose["grip_b"]
        th0, th1 = b.pitch, math.radians(angle_deg)
        off = b.pos - at(th0)
        n = 20
        for k in range(1, n + 1):
            th = th0 + (th1 - th0) * k / n
            self.move({"grip_b": Pose(at(th) + off, yaw, th)}, duration=0.8 / n)
            self.anchor("grip_b")

    def place(self, o: ObjectState) -> tuple[bool, str, bool, str]:
        """Returns (ok, note, the grasp held on the way, what the cameras saw)."""
        held = self.held
        if held is None or held.index != o.index or not held.lifted:
            return False, "not in the grippers", False, "not_held"
        springy = self.choose_springy_fold_placement(held) if held.springy and held.shape == "folded" else None
        if springy is not None:
            centre, rot, rest, fits, mode = springy
        else:
            centre, rot, rest, fits = self.choose_placement(held)
        grips = held.grips
        gc, _ = self._grip_frame(grips)
        # the grips turn by rot about the grip-frame centre, which goes to ``centre``
        carry = self.geo["rim"] + float(self.ex["carry_clearance"]) + held.height
        start = {g: Pose(self.pose[g].pos.copy(), self.pose[g].yaw, self.pose[g].pitch) for g in grips}
        target_c = np.array([centre[0], centre[1], max(carry, gc[2])])

        def rigid(s: float) -> dict[str, Pose]:
            # the grippers move as one rigid body: their centre along a straight line, turning about it
            a = rot * s
            ca, sa = math.cos(a), math.sin(a)
            c_now = gc + (target_c - gc) * s
            out = {}
            for g in grips:
                d = start[g].pos - gc
                out[g] = Pose(c_now + np.array([ca * d[0] - sa * d[1], sa * d[0] + ca * d[1], d[2]]),
                              start[g].yaw + a, start[g].pitch)
            return out

        dist = float(np.linalg.norm(target_c - gc))
        total = max(float(self.ex["min_move"]), dist / float(self.ex["speed"]), abs(rot) / 2.0)
        n = 30
        for k in range(1, n + 1):
            self.move(rigid(_smooth(k / n)), duration=total / n)
        goal = rigid(1.0)
        drop = (gc[2] - held.height) - (rest + float(self.ex["release_clearance"]))
        down = {g: Pose(p.pos - [0, 0, max(drop, 0.0)], p.yaw, p.pitch) for g, p in goal.items()}
        limit = float(self.ex["contact_stop"])
        felt = self.move(down, stop=lambda: self._contact_load(o.index) > limit)
        opened = ""
        if springy is not None:
            fo = self.ex["fold"]
            angle = float(fo["release_angle"] if mode == "wall" else fo["flat_release_angle"])
            self.open_fold(held, angle)
            opened = (", fold line along the wall, " if mode == "wall" else ", fold line along the middle, ") + \
                f"opened to {angle:.0f}° before letting go (springy)"
        o.released = {g: Pose(self.pose[g].pos.copy(), self.pose[g].yaw, self.pose[g].pitch) for g in grips}
        o.held_shape = (held.footprint, held.height, held.shape)
        self.release()
        o.placed_at = np.array(centre)
        self.held = None
        self.wait(0.15)
        self.park_all()
        self.wait(float(self.ex["settle"]))
        seen = self.look_after_place(self._table_before, self._grid(), o)
        note = ("placed" + (", stopped on contact" if felt else "") +
                opened +
                ("" if fits else "; the footprint does not fit the bin"))
        return seen == "in_bin", note, True, seen

    def _grid(self):
        tx, ty = self.cfg["table"]["size"]
        return (-tx / 2, -ty / 2, 0.005)

    def push(self, o: ObjectState) -> tuple[bool, str, str]:
        if o.placed_at is None:
            return False, "not in the bin", ""
        xe, ye, hm = self.bin_heightmap()
        x, y = o.placed_at
        cx, cy = (xe[:-1] + xe[1:]) / 2, (ye[:-1] + ye[1:]) / 2
        near = hm[np.ix_(np.abs(cx - x) < 0.015, np.abs(cy - y) < 0.015)]
        top = float(near.max()) if near.size else self.geo["floor"] + o.target.height
        p = self.ex["push"]
        self.move({"pad": Pose(np.array([x, y, top + 0.03]))})
        # the servo is told to go 60 % of the object's height below its top; it stops where it feels the limit
        depth = float(p["depth_fraction"]) * o.target.height + 0.03
        limit = float(p["force_limit"])
        d = self.data
        n = max(1, int(round(depth / float(p["speed"]) / self.model.opt.timestep)))
        felt = [False]

        def down(i: int):
            d.ctrl[self.pad_act] = -depth * (i + 1) / n
            if abs(float(d.actuator_force[self.pad_act])) >= 0.98 * limit:
                felt[0] = True
        self._step(n, down)
        self.wait(float(p["hold"]))
        pressed = self._pad_force()
        n_up = max(1, int(round(0.3 / self.model.opt.timestep)))
        start = float(d.ctrl[self.pad_act])
        self._step(n_up, lambda i: d.ctrl.__setitem__(self.pad_act, start * (1 - (i + 1) / n_up)))
        self.move({"pad": Pose(np.array([x, y, top + 0.05]))})
        self.move({"pad": Pose(self.park["pad"].copy())})
        self.wait(float(self.ex["settle"]))
        _, _, hm = self.bin_heightmap()
        seen = "above_rim" if hm.max() > self.geo["rim"] + float(self.ex["rim_tolerance"]) else "in_bin"
        note = (f"pressed until the pad felt the {limit:.0f} N limit" if felt[0] else "pressed to full depth") + \
            f" ({pressed:.0f} N at the end of the hold)"
        return seen == "in_bin", note, seen

    def regrasp_placed(self, o: ObjectState) -> bool:
        """Take a placed object again where the grippers let it go (for a retry), and lift it clear of the bin."""
        if not o.released:
            return False
        self.move({g: Pose(p.pos + [0, 0, float(self.ex["approach_height"])], p.yaw, p.pitch) for g, p in o.released.items()})
        self.move({g: Pose(p.pos.copy(), p.yaw, p.pitch) for g, p in o.released.items()})
        depth = o.target.height if o.target.dimension is Dimension.D3 else 0.01
        closed = [g for g in o.released if self.grasp(g, o.index, depth=depth, lowest=(g == "grip_b" and
                                                                                     o.target.dimension is Dimension.D3))]
        if len(closed) < len(o.released):
            self.release()
            self.park_all()
            return False
        footprint, height, shape = o.held_shape
        self.held = Held(o.index, closed, footprint, height, shape, lifted=True)
        carry = self.geo["rim"] + float(self.ex["carry_clearance"]) + height
        self.move({g: Pose(np.array([self.pose[g].pos[0], self.pose[g].pos[1], carry + (self.pose[g].pos[2] - min(
            p.pos[2] for p in o.released.values()))]), self.pose[g].yaw, self.pose[g].pitch) for g in closed})
        return True

    # ------------------------------------------------------------------ outcome

    def _geom_points(self, g: int) -> np.ndarray:
        import mujoco

        m, d = self.model, self.data
        R = d.geom_xmat[g].reshape(3, 3)
        p = d.geom_xpos[g]
        size = m.geom_size[g]
        gt = m.geom_type[g]
        T = mujoco.mjtGeom
        if gt == T.mjGEOM_BOX:
            local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
        elif gt in (T.mjGEOM_CYLINDER, T.mjGEOM_CAPSULE):
            a = np.linspace(0, 2 * math.pi, 12, endpoint=False)
            ring = np.column_stack([np.cos(a), np.sin(a), np.zeros(12)]) * size[0]
            h = size[1] + (size[0] if gt == T.mjGEOM_CAPSULE else 0.0)
            if gt == T.mjGEOM_CAPSULE:
                local = np.vstack([ring + [0, 0, size[1]], ring - [0, 0, size[1]], [[0, 0, h], [0, 0, -h]]])
            else:
                local = np.vstack([ring + [0, 0, h], ring - [0, 0, h]])
        elif gt == T.mjGEOM_SPHERE:
            local = np.vstack([np.eye(3), -np.eye(3)]) * size[0]
        elif gt == T.mjGEOM_MESH:
            mid = m.geom_dataid[g]
            adr, n = m.mesh_vertadr[mid], m.mesh_vertnum[mid]
            local = m.mesh_vert[adr:adr + n]
        else:
            local = np.zeros((1, 3))
        return p + local @ R.T

    def outcome(self, names: list[str]) -> tuple[list[ObjectOutcome], float]:
        m, d = self.model, self.data
        c, (ix, iy, _) = self.geo["center"], self.geo["inner"]
        tol = float(self.ex["in_bin_tolerance"])
        floor, rim = self.geo["floor"], self.geo["rim"]
        dmg = self.ex["damage"]
        out, fill = [], 0.0
        for i, name in enumerate(names):
            geoms = [g for g in np.nonzero(self.geom_owner == i)[0] if m.geom_group[g] == GROUP_OBJECT]
            pts = np.vstack([self._geom_points(g) for g in geoms])
            inside_x = np.abs(pts[:, 0] - c[0]) <= ix / 2 + tol
            inside_y = np.abs(pts[:, 1] - c[1]) <= iy / 2 + tol
            below = pts[:, 2] <= rim + tol
            above_floor = pts[:, 2] >= floor - tol
            in_bin = bool(np.all(inside_x & inside_y & below & above_floor))
            reason = ""
            if not in_bin:
                if not np.any(inside_x & inside_y):
                    reason = "outside the bin"
                elif not np.all(below):
                    reason = f"sticks out {1000 * (pts[:, 2].max() - rim):.0f} mm above the rim"
                else:
                    reason = "partly outside the bin's walls"
            worst, damaged = 0.0, False
            for j in range(m.njnt):
                if self.body_owner[m.jnt_bodyid[j]] != i or m.jnt_plasticadr[j] < 0:
                    continue
                shift = abs(float(d.plastic[m.jnt_plasticadr[j]] - m.qpos_spring[m.jnt_qposadr[j]]))
                lim = float(dmg["hinge"] if m.jnt_type[j] == 3 else dmg["slide"])
                worst = max(worst, shift)
                damaged |= shift > lim
            if damaged:
                reason = (reason + "; " if reason else "") + "permanently deformed"
            centre = pts.mean(axis=0)
            top = float(pts[:, 2].max()) - floor
            if in_bin:
                fill = max(fill, top)
            out.append(ObjectOutcome(name, in_bin, damaged, worst, tuple(float(v) for v in centre), top, reason))
        return out, fill

    def render_result(self) -> dict[str, np.ndarray]:
        return {"bin_top": self.bin_renderer.render(self.data, "bin", hidden_groups=(GROUP_ROBOT,)),
                "bin_side": self.renderer.render(self.data, "bin_side", hidden_groups=(GROUP_ROBOT,))}

    def object_position(self, index: int) -> tuple[float, float, float]:
        return tuple(float(v) for v in self.data.xpos[self.obj_bodies[index]].mean(axis=0))

    # ------------------------------------------------------------------ the plan

    def run(self, steps: list[Step], states: dict[str, ObjectState], max_retries: int) -> ExecutionRecord:
        wall0 = time.perf_counter()
        self.wait(float(self.ex["initial_settle"]))
        outcomes: list[StepOutcome] = []
        completed, retries = True, 0
        deferred: dict[str, int] = {}            # object → the outcome index of its deferred bend / fold
        for k, step in enumerate(steps):
            o = states.get(step.obj)
            label = str(step)
            t_step = self.t
            if o is None:
                outcomes.append(StepOutcome(k + 1, label, 0, False, note="no such object on the table"))
                completed = False
                continue
            if step.action in (Primitive.BEND, Primitive.FOLD):
                nxt = steps[k + 1] if k + 1 < len(steps) else None
                if nxt is not None and nxt.action is Primitive.PICK and nxt.obj == step.obj:
                    ok, note, tries = self.shape_with_retries(o, step.action.value, max_retries)
                    retries += tries - 1
                    outcomes.append(StepOutcome(k + 1, label, tries, ok, seen="held " + ("bent" if step.action is Primitive.BEND else "folded") if ok else "",
                                                position=self.object_position(o.index), note=note,
                                                sim_time_s=self.t - t_step))
                    completed &= ok
                else:
                    o.pending_shape = step.action.value
                    deferred[o.name] = len(outcomes)
                    outcomes.append(StepOutcome(k + 1, label, 0, True, seen="deferred",
                                                note="carried out just before the object's pick (the grippers are needed first)"))
                continue
            if step.action is Primitive.PICK:
                if o.pending_shape:
                    ok, note, tries = self.shape_with_retries(o, o.pending_shape, max_retries)
                    retries += tries - 1
                    so = outcomes[deferred.pop(o.name)]
                    so.attempts, so.ok, so.note = tries, ok, note + " (deferred to here)"
                    so.position = self.object_position(o.index)
                    so.seen = ("held bent" if o.pending_shape == "bend" else "held folded") if ok else "failed"
                    o.pending_shape = None
                    completed &= ok
                attempt, ok, note, held = 0, False, "", False
                while attempt <= max_retries:
                    attempt += 1
                    slip = self.slips.get(o.name, 0) > 0
                    if slip:
                        self.slips[o.name] -= 1
                    ok, note, held = self.pick(o, slip)
                    if ok:
                        break
                    if note == MISSED_OBJECT:
                        self.relocate(o)        # it may have been moved: look where it lies now
                retries += attempt - 1
                if attempt > 1:
                    note += f" (after {attempt - 1} retr{'y' if attempt == 2 else 'ies'}: the first grasp slipped)" if ok else ""
                outcomes.append(StepOutcome(k + 1, label, attempt, ok, grasp_held=held, seen="lifted" if ok else "on_table",
                                            position=self.object_position(o.index), note=note, sim_time_s=self.t - t_step))
                completed &= ok
            elif step.action is Primitive.PLACE:
                attempt = 0
                notes = []
                while True:
                    attempt += 1
                    ok, note, held, seen = self.place(o)
                    notes.append(f"{note}: {seen.replace('_', ' ')}" if seen != "not_held" else note)
                    if ok or seen == "not_held" or attempt > max_retries:
                        break
                    if not self.regrasp_placed(o):
                        notes.append("could not grasp it again")
                        break
                retries += attempt - 1
                outcomes.append(StepOutcome(k + 1, label, attempt, ok, grasp_held=held, seen=seen,
                                            position=self.object_position(o.index), note="; ".join(notes),
                                            sim_time_s=self.t - t_step))
                completed &= held
            elif step.action is Primitive.PUSH:
                ok, note, seen = self.push(o)
                outcomes.append(StepOutcome(k + 1, label, 1, ok, seen=seen, position=self.object_position(o.index),
                                            note=note, sim_time_s=self.t - t_step))
                completed &= bool(seen)
        if self.held is not None:
            self.put_down_held()
        self.park_all()
        self.wait(float(self.ex["final_settle"]))
        names = sorted(states, key=lambda n: states[n].index)
        objects, fill = self.outcome(names)
        inner = self.geo["inner"]
        vol = sum(whole_geom(self.specs[states[n].index].geometry)[0].volume for n in names)
        return ExecutionRecord(outcomes, objects, tuple(float(v) for v in inner), fill, inner[0] * inner[1] * fill, vol,
                               self.render_result(), self.frames, float(self.ex["video"]["interval"]), self.t,
                               time.perf_counter() - wall0, retries, completed)


def parse_slips(text: str) -> dict[str, int]:
    """``name[:count],…`` → name → how many grasps of it slip (the simulator's test hook)."""
    out: dict[str, int] = {}
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        name, _, count = part.partition(":")
        try:
            out[name.strip()] = int(count) if count else 1
        except ValueError:
            raise ProbeplanError(f"PROBEPLAN_LAB_SLIP: bad count in {part!r} (expected name[:count])") from None
    return out
