"""Probing at the station: the robot's end effectors bend, fold or push an object, then recover.

The robot only knows what perception told it (the :class:`ProbeTarget`: footprint,
height, dimension) and what it senses (its end-effector positions and the forces
its arms exert). The motions are force-limited position control, so a stiff
object stops the arm (high force, little travel) while a soft one lets it
through; what the object does afterwards follows from its springs and yield.

Motions (object squared with the station's x axis, centred on the origin):

- bend: both ends grasped; one end swept along a circular arc toward the other
  while its wrist turns, as if wrapping the rod around a circle;
- fold: both edges grasped; one edge carried over the object onto the other,
  turning about the middle;
- push: a pad pressed down on the centre of the top, to a depth set as a
  fraction of the measured height.

Recover reverses the deforming motion (part of the way for bend and fold, where
holding on all the way back would straighten any object), lets go, and lifts
the end effectors back to where they were parked.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..model import ProbeAction
from .base import PHASES, ProbeFailed, ProbeFrame, ProbeRecord, ProbeTarget, SensingSeries
from .flex import FlexModel, flex_model, grasp_region
from .geometry import ObjectModel, deformable_model
from .mjcf import EE_JOINTS, GROUP_OBJECT, GROUP_ROBOT, station_xml
from .spec import ObjectSpec
from .world import camera_poses, light_poses, rng_for

EES = ("ee_a", "ee_b")
#: The size of a recorded frame relative to a capture (half the width and height: cheap to render and store).
FRAME_SCALE = 0.5
#: The views a recording keeps, by action: the side view shows every motion; from the top a bend sweeps and a
#: fold flips the sheet, while a push is seen only as the pad's shadow, so it is not recorded from there.
FRAME_VIEWS = {ProbeAction.BEND: ("side", "top"), ProbeAction.FOLD: ("side", "top"), ProbeAction.PUSH: ("side",)}
#: Parts of one object overlapping by more than this at t = 0 make a model that cannot be built.
BUILD_OVERLAP = 0.0005


@dataclass
class Pose:
    """Commanded end-effector pose: position (world) and wrist yaw and pitch (rad)."""

    pos: np.ndarray
    yaw: float = 0.0
    pitch: float = 0.0


def _smooth(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3 - 2 * s)


def _lerp(a: Pose, b: Pose, s: float) -> Pose:
    s = _smooth(s)
    return Pose(a.pos + (b.pos - a.pos) * s, a.yaw + (b.yaw - a.yaw) * s, a.pitch + (b.pitch - a.pitch) * s)


@dataclass
class Segment:
    """One phase of the motion: a duration, a pose function per end effector, and what happens at its start."""

    phase: str
    duration: float
    poses: Callable[[float], dict[str, Pose]]     # progress in [0, 1] → commanded poses
    on_start: Callable[[], None] | None = None


@dataclass
class Plan:
    segments: list[Segment]
    acting: str                                   # the end effector whose sensing is reported
    deform_travel: float                          # length of the commanded deforming motion, m
    force_limit: float | None = None              # N: the deforming motion stops where the acting arm feels this


class Station:
    """One probe: the compiled station model, its data, and the motion plan being played."""

    def __init__(self, spec: ObjectSpec, target: ProbeTarget, action: ProbeAction, cfg: dict, seed: int, label: str,
                 frames: int = 0):
        import mujoco

        from .ranges import check_supported
        from .render import ModelRenderer
        from .mjcf import compile_model

        check_supported(spec)        # a spec outside the supported range is refused before anything is built
        self.spec, self.target, self.action, self.cfg, self.label = spec, target, action, cfg, label
        self.frames = max(0, int(frames))        # frames to record over the probe (0: none)
        self._stopped: Pose | None = None       # where a force-limited motion stopped, once it has
        self.object_states: dict[str, np.ndarray] = {}   # phase -> object body positions (see _keep_state)
        sim = cfg["simulation"]
        # The material model decides how the object is simulated; everything after this runs the same for both.
        self.flex = spec.material.model == "flex" and not spec.material.rigid
        self.objm: FlexModel | ObjectModel = (flex_model(spec) if self.flex else
                                         deformable_model(spec, sim["rod_segments"], sim["sheet_strips"], sim["solid_layers"]))
        st = cfg["station"]
        self.table_h = float(st["table"]["height"])
        cams = camera_poses(st["cameras"], cfg["jitter"], rng_for(seed, "station_cameras"))
        lights = light_poses(st["lights"], cfg["jitter"], rng_for(seed, "station_lights"))
        img = cfg["image"]
        self.cameras = {n: c.model(img["width"], img["height"]) for n, c in cams.items()}
        place = rng_for(seed, "station_place")
        j = cfg["jitter"]
        self.place_offset = place.uniform(-1, 1, 2) * j["station_offset"]
        self.place_yaw = math.radians(place.uniform(-1, 1) * j["station_yaw"])
        self._plan_geometry()
        # Every gripper gets its (inactive) grasp constraint now; which piece it closes on, if any, is settled
        # when it closes, because the robot looks where the object lies before it reaches for it.
        welds = (self.grasp_bodies if self.flex or action is ProbeAction.PUSH
                 else {ee: self.grasp_bodies.get(ee, 0) for ee in self.grasp_points})
        xml, self.body_names = station_xml(cfg, spec, self.objm, cams, lights, self.homes, welds,
                                           pad=action is ProbeAction.PUSH, roles=self.roles,
                                           side_grasp=("ee_b",) if action is ProbeAction.FOLD else (),
                                           place=(self.place_offset, self.place_yaw))
        self.model = compile_model(xml, f"probing station for {label}")
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.renderer = ModelRenderer(self.model, img["width"], img["height"])
        m = self.model
        self._act = {ee: [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{ee}_{j}_act") for j in EE_JOINTS] for ee in EES}
        self._ee_body = {ee: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, ee) for ee in EES}
        self._obj_bodies = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in self.body_names])
        self._is_obj_geom = np.isin(m.geom_bodyid, self._obj_bodies)
        self._check_built()
        if self.flex:
            self._weld = {}
            self._grips = {ee: [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, f"grasp_{ee}_{k}")
                                for k in range(len(self.body_names))] for ee in welds}
        else:
            self._weld = {ee: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, f"grasp_{ee}") for ee in welds}
            self._grips = {ee: [eq] for ee, eq in self._weld.items()}

    # ------------------------------------------------------------------ where to act

    def _plan_geometry(self) -> None:
        """Grasp points and parking poses from the *perceived* size; which body is under the fingers from the world."""
        ee_cfg, act = self.cfg["end_effector"], self.cfg["actions"]
        # The robot squares the object's long side with the station's x axis, so it acts along the oriented
        # length: the world-axis extent of an object lying at an angle is not its length.
        length = self.target.long_side if self.action is not ProbeAction.PUSH else 0.0
        height = max(self.target.height, 0.001)
        inset = act["grasp_inset"] * length
        top = self.table_h + height
        off = np.array(ee_cfg["home_offset"], float)
        spread = ee_cfg["park_spread"]
        self.grasp_points: dict[str, np.ndarray] = {}
        # ee_a pushes, or holds one end while ee_b moves the other
        self.roles = ({"ee_a": "moving", "ee_b": "moving"} if self.action is ProbeAction.PUSH
                      else {"ee_a": "holding", "ee_b": "moving"})
        if self.action is ProbeAction.PUSH:
            self.grasp_points["ee_a"] = np.array([0.0, 0.0, top + act["push"]["clearance"]])
            self.homes = {"ee_a": np.array([0.0, 0.0, top]) + np.array(ee_cfg["push_park"], float),
                          "ee_b": np.array([self.target.long_side / 2 + spread + 0.04, 0.0, top]) + off}
        else:
            self.grasp_points["ee_a"] = np.array([-length / 2 + inset, 0.0, top])
            self.grasp_points["ee_b"] = np.array([length / 2 - inset, 0.0, top])
            self.homes = {ee: p + off + np.array([spread * (-1 if ee == "ee_a" else 1), 0, 0])
                          for ee, p in self.grasp_points.items()}
        self._find_grasp_bodies()

    def _find_grasp_bodies(self) -> None:
        """A gripper closes on the piece of the object nearest its fingertips, if any is within reach."""
        self.grasp_bodies: dict[str, int] = {}
        if self.action is ProbeAction.PUSH:
            return
        if self.flex:
            # which flex bodies the fingers hold is decided when they close, from where the flex then is
            self.grasp_bodies = {ee: -1 for ee in self.grasp_points}
            return
        ex, ey, ez = self.objm.extents
        c, s_ = math.cos(-self.place_yaw), math.sin(-self.place_yaw)
        for ee, p in self.grasp_points.items():
            w = p - np.array([self.place_offset[0], self.place_offset[1], self.table_h])
            local = np.array([c * w[0] - s_ * w[1], s_ * w[0] + c * w[1], w[2]])
            if abs(local[0]) > ex / 2 + 0.01 or abs(local[1]) > ey / 2 + 0.01 or local[2] > ez + 0.02:
                continue
            d = [np.linalg.norm(np.array(b.pos) - local) for b in self.objm.bodies]
            self.grasp_bodies[ee] = int(np.argmin(d))

    def _locate(self, top: np.ndarray, empty: np.ndarray) -> np.ndarray | None:
        """Where the object lies at the station, from the station's top camera: the world x, y of the centre of
        its footprint, or None when the camera does not show it clearly.

        The robot put the object down only roughly centred; it looks before it grasps, as a real robot
        would, so the fingers close on a thin rod even when it lies a centimetre off.
        """
        import cv2

        a, b = top.astype(np.int32), empty.astype(np.int32)
        differs = np.abs(a - b).sum(axis=2) > 30
        # a shadow on the table is darker with the same chromaticity; it is not the object
        ca, cb = a / (a.sum(axis=2, keepdims=True) + 1e-6), b / (b.sum(axis=2, keepdims=True) + 1e-6)
        shadow = (a.sum(axis=2) < b.sum(axis=2)) & (np.abs(ca - cb).sum(axis=2) < 0.045)
        mask = (differs & ~shadow).astype(np.uint8)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if n < 2:
            return None
        k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        if stats[k, cv2.CC_STAT_AREA] < 50:
            return None
        vs, us = np.nonzero(labels == k)
        pts = self.cameras["top"].pixels_to_plane(np.column_stack([us + 0.5, vs + 0.5]), self.table_h + self.target.height / 2)
        centre = (pts[:, :2].min(axis=0) + pts[:, :2].max(axis=0)) / 2
        # an estimate far from where the object was put down is a bad picture, not the object
        return centre if np.linalg.norm(centre) < 0.05 else None

    def _aim_at(self, centre: np.ndarray) -> None:
        """Move every grasp point (and the pad) with the object's located centre."""
        for p in self.grasp_points.values():
            p[:2] += centre
        self._find_grasp_bodies()

    def plan(self) -> Plan:
        act = self.cfg["actions"]
        homes = {ee: Pose(h.copy()) for ee, h in self.homes.items()}
        pre = {ee: Pose(p + np.array([0, 0, 0.03])) for ee, p in self.grasp_points.items()}
        at = {ee: Pose(p.copy()) for ee, p in self.grasp_points.items()}
        still = lambda poses: (lambda s: dict(poses))  # noqa: E731

        def approach(s: float) -> dict[str, Pose]:
            out = dict(homes)
            for ee in at:
                out[ee] = _lerp(homes[ee], pre[ee], s / 0.6) if s < 0.6 else _lerp(pre[ee], at[ee], (s - 0.6) / 0.4)
            return out

        if self.action is ProbeAction.PUSH:
            p = act["push"]
            depth = p["depth_fraction"] * self.target.height
            start = at["ee_a"]
            low = Pose(start.pos - np.array([0, 0, p["clearance"] + depth]))
            # Force-limited: once the pad feels the limit it goes no deeper (run() records where), holds
            # there, and recovers from there.
            deform = lambda s: {**homes, "ee_a": self._stopped or _lerp(start, low, s)}  # noqa: E731
            recover = lambda s: {**homes, "ee_a": _lerp(self._stopped or low, start, s)}  # noqa: E731
            travel = float(depth)  # what counts is how far below the top the pad is told to go
            acting = "ee_a"
            force_limit = float(p["force_limit"])
        elif self.action is ProbeAction.BEND:
            b = act["bend"]
            phi_max = math.radians(b["angle"])
            a_pos, b_pos = at["ee_a"].pos, at["ee_b"].pos
            chord = float(np.linalg.norm(b_pos - a_pos))

            def arc(phi: float) -> Pose:
                # the grasped end moves as the end of a circular arc of fixed length starting at the other grasp
                if phi < 1e-6:
                    return Pose(b_pos.copy())
                r = chord / phi
                return Pose(a_pos + np.array([r * math.sin(phi), r * (1 - math.cos(phi)), 0.0]), yaw=phi)

            deform = lambda s: {"ee_a": at["ee_a"], "ee_b": arc(_smooth(s) * phi_max)}  # noqa: E731
            back_to = phi_max * (1 - b["recover_fraction"])
            recover = lambda s: {"ee_a": at["ee_a"], "ee_b": arc(phi_max + (back_to - phi_max) * _smooth(s))}  # noqa: E731
            travel = float(np.linalg.norm(arc(phi_max).pos - b_pos))
            acting = "ee_b"
            force_limit = None
        else:
            fo = act["fold"]
            th_max, th_back = math.radians(fo["angle"]), math.radians(fo["recover_to"])
            a_pos, b_pos = at["ee_a"].pos, at["ee_b"].pos
            xc = (a_pos[0] + b_pos[0]) / 2
            r = b_pos[0] - xc
            z0 = b_pos[2] + fo["clearance"]

            def over(th: float) -> Pose:
                # the grasped edge turns about the fold line in the middle, lifting and flipping with the wrist
                return Pose(np.array([xc + r * math.cos(th), b_pos[1], z0 + r * math.sin(th) - fo["clearance"] * math.cos(th)]),
                            pitch=th)

            deform = lambda s: {"ee_a": at["ee_a"], "ee_b": over(_smooth(s) * th_max)}  # noqa: E731
            recover = lambda s: {"ee_a": at["ee_a"], "ee_b": over(th_max + (th_back - th_max) * _smooth(s))}  # noqa: E731
            travel = float(np.linalg.norm(over(th_max).pos - b_pos))
            acting = "ee_b"
            force_limit = None

        # Letting go starts exactly where recover left every end effector: any other pose would make the
        # arm jump there first (for push, back down onto the object it has just left).
        recovered = recover(1.0)
        held = {ee: recovered[ee] for ee in at}
        lifted = {ee: Pose(p.pos + np.array([0, 0, 0.05]), p.yaw, p.pitch) for ee, p in held.items()}

        def release(s: float) -> dict[str, Pose]:
            out = dict(homes)
            for ee in held:
                out[ee] = _lerp(held[ee], lifted[ee], s / 0.4) if s < 0.4 else _lerp(lifted[ee], homes[ee], (s - 0.4) / 0.6)
            return out

        return Plan([
            Segment("settle", act["settle"], still(homes)),
            Segment("approach", act["approach"], approach),
            Segment("deform", act["deform"], deform, on_start=self._grasp),
            Segment("hold", act["hold"], lambda s: deform(1.0)),   # where deform ended (or stopped)
            Segment("recover", act["recover"], recover),
            Segment("release", act["release"], release, on_start=self._release),
            Segment("settle_after", act["final_settle"], still(homes)),
        ], acting=acting, deform_travel=travel, force_limit=force_limit)

    # ------------------------------------------------------------------ grasping

    def _grasp(self) -> None:
        import mujoco

        if self.flex:
            self._grasp_flex()
            return
        m, d = self.model, self.data
        for ee, eq in self._weld.items():
            if ee not in self.grasp_bodies:
                continue                             # nothing of the object within this gripper's reach
            m.eq_obj2id[eq] = self._obj_bodies[self.grasp_bodies[ee]]
            b1, b2 = m.eq_obj1id[eq], m.eq_obj2id[eq]
            q1inv = np.zeros(4)
            mujoco.mju_negQuat(q1inv, d.xquat[b1])
            rel = np.zeros(4)
            mujoco.mju_mulQuat(rel, q1inv, d.xquat[b2])
            m.eq_data[eq, 0:3] = 0.0
            m.eq_data[eq, 3:6] = d.xmat[b1].reshape(3, 3).T @ (d.xpos[b2] - d.xpos[b1])
            m.eq_data[eq, 6:10] = rel
            d.eq_active[eq] = 1

    def _grasp_flex(self) -> None:
        """Close each gripper on the flex bodies inside its fingers' reach, holding them where they are in its frame."""
        m, d = self.model, self.data
        for ee, eqs in self._grips.items():
            centre, half = grasp_region("side" if self.action is ProbeAction.FOLD and ee == "ee_b" else "top")
            b1 = self._ee_body[ee]
            R = d.xmat[b1].reshape(3, 3)
            for eq in eqs:
                b2 = m.eq_obj2id[eq]
                local = R.T @ (d.xpos[b2] - d.xpos[b1])
                if np.all(np.abs(local - centre) <= half):
                    m.eq_data[eq, 0:3] = local      # connect anchor in the gripper's frame
                    m.eq_data[eq, 3:6] = 0.0        # ... and in the flex body's frame: the vertex (node) itself
                    d.eq_active[eq] = 1

    def _release(self) -> None:
        for eqs in self._grips.values():
            for eq in eqs:
                self.data.eq_active[eq] = 0

    def _grippers_closed(self) -> float:
        """How many grippers hold something (0–2)."""
        return float(sum(any(self.data.eq_active[eq] for eq in eqs) for eqs in self._grips.values()))

    # ------------------------------------------------------------------ running

    def _command(self, poses: dict[str, Pose]) -> None:
        for ee, pose in poses.items():
            rel = pose.pos - self.homes[ee]
            vals = (rel[0], rel[1], rel[2], pose.yaw, pose.pitch)
            for a, v in zip(self._act[ee], vals):
                self.data.ctrl[a] = v

    def _check_built(self) -> None:
        """Refuse a model whose own parts overlap before anything moves: that is a model that cannot be built,
        not an instability, and simulating it would push the parts apart violently."""
        from .ranges import UnsupportedSpec

        d = self.data
        if self.flex or not d.ncon:
            return
        con = d.contact[: d.ncon]
        own = self._is_obj_geom[con.geom1] & self._is_obj_geom[con.geom2]
        if np.any(own) and -float(np.min(con.dist[own])) > BUILD_OVERLAP:
            depth = -float(np.min(con.dist[own]))
            raise UnsupportedSpec(f"{self.spec.source or self.spec.name}: the {self.spec.geometry.shape} model cannot be built: "
                                  f"its parts overlap by {depth * 1000:.1f} mm at t=0 (geometry "
                                  f"{', '.join(f'{v:g}' for v in self.spec.geometry.extents())} m)")

    def _check(self, t: float) -> None:
        """Stop with the object's name when the simulation stops being physical."""
        d, lim = self.data, self.cfg["simulation"]
        problem = ""
        if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
            problem = "the state became NaN"
        else:
            speed = float(np.max(np.linalg.norm(d.cvel[self._obj_bodies, 3:], axis=1)))
            # a chain is where its first piece is; a flex is where its bodies are on average
            root = d.xpos[self._obj_bodies].mean(axis=0) if self.flex else d.xpos[self._obj_bodies[0]]
            if speed > lim["max_speed"]:
                problem = f"a part moved at {speed:.1f} m/s (limit {lim['max_speed']})"
            elif np.linalg.norm(root[:2]) > lim["max_escape"] or root[2] < self.table_h - 0.05:
                problem = f"the object left the station (at {root[0]:.2f}, {root[1]:.2f}, {root[2]:.2f})"
            elif d.ncon:
                con = d.contact[: d.ncon]
                if self.flex:
                    # a flex has no geoms: its contacts carry geom id -1 on its side and name the flex instead
                    mine = np.any(con.flex >= 0, axis=1)
                else:
                    mine = self._is_obj_geom[con.geom1] | self._is_obj_geom[con.geom2]
                if np.any(mine):
                    depth = float(-np.min(con.dist[mine]))
                    if depth > lim["max_penetration"]:
                        problem = f"a contact penetrated {depth * 1000:.1f} mm (limit {lim['max_penetration'] * 1000:.1f} mm)"
        if problem:
            raise ProbeFailed(f"simulation of {self.label} became unstable during {self.action.value} at "
                                 f"t={t:.2f} s: {problem}")

    def _keep_state(self, phase: str) -> None:
        """The simulator's own state of the object at a capture (its bodies' world positions), for fidelity tests.

        Kept on the station only: a probe record carries what a robot senses, never this.
        """
        self.object_states[phase] = self.data.xpos[self._obj_bodies].copy()

    def _render(self, hidden=()) -> dict[str, np.ndarray]:
        return {v: self.renderer.render(self.data, v, hidden_groups=hidden) for v in self.cameras}

    def run(self) -> ProbeRecord:
        import mujoco

        wall0 = time.perf_counter()
        plan = self.plan()
        m, d = self.model, self.data
        dt = m.opt.timestep
        every = max(1, int(round(0.01 / dt)))           # sensing at 100 Hz
        times, pos, force, phases, extra = [], [], [], [], {k: [] for k in
                                                            ("cmd_x", "cmd_y", "cmd_z", "torque", "other_force",
                                                             "other_x", "other_y", "other_z", "grippers_closed")}
        images: dict[str, dict[str, np.ndarray]] = {}
        background: dict[str, np.ndarray] = {}
        other = "ee_b" if plan.acting == "ee_a" else "ee_a"
        t, step = 0.0, 0
        self._command(plan.segments[0].poses(0.0))
        segments = list(plan.segments)
        # A recording takes a frame at evenly spaced times over the whole probe, the last at its end.
        frames: list[ProbeFrame] = []
        frame_dt = sum(sg.duration for sg in segments) / self.frames if self.frames else math.inf
        next_frame = 0.0
        while segments:
            seg = segments.pop(0)
            if seg.on_start:
                seg.on_start()
            n = max(1, int(round(seg.duration / dt)))
            for i in range(n):
                poses = seg.poses((i + 1) / n)
                self._command(poses)
                mujoco.mj_step(m, d)
                t += dt
                step += 1
                if (plan.force_limit is not None and seg.phase == "deform" and self._stopped is None
                        and np.linalg.norm(d.actuator_force[self._act[plan.acting][:3]]) > plan.force_limit):
                    # the arm feels the limit: it stops where it is commanded now instead of pressing on
                    p = poses[plan.acting]
                    self._stopped = Pose(p.pos.copy(), p.yaw, p.pitch)
                if step % 10 == 0:
                    self._check(t)
                if t >= next_frame - 1e-9 and len(frames) < self.frames:
                    frames.append(ProbeFrame(t, seg.phase, {v: self.renderer.render(d, v, scale=FRAME_SCALE)
                                                            for v in FRAME_VIEWS[self.action] if v in self.cameras}))
                    next_frame += frame_dt
                if step % every == 0:
                    a = self._act[plan.acting]
                    times.append(t)
                    pos.append(d.xpos[self._ee_body[plan.acting]].copy())
                    force.append(float(np.linalg.norm(d.actuator_force[a[:3]])))
                    cmd = poses[plan.acting].pos
                    extra["cmd_x"].append(cmd[0]), extra["cmd_y"].append(cmd[1]), extra["cmd_z"].append(cmd[2])
                    extra["torque"].append(float(np.linalg.norm(d.actuator_force[a[3:]])))
                    extra["other_force"].append(float(np.linalg.norm(d.actuator_force[self._act[other][:3]])))
                    # the other end effector's own position: with both grippers on an object, the robot feels
                    # from its two hands whether the object between them changed shape
                    op = d.xpos[self._ee_body[other]]
                    extra["other_x"].append(op[0]), extra["other_y"].append(op[1]), extra["other_z"].append(op[2])
                    extra["grippers_closed"].append(self._grippers_closed())
                    phases.append(seg.phase)
            self._check(t)
            if seg.phase == "settle":
                self._keep_state("before")
                images["before"] = self._render()
                background = self._render(hidden=(GROUP_OBJECT, GROUP_ROBOT))  # the empty station
                # look where the object lies before reaching for it; the robot knows where its own arms
                # are, so it leaves them out of the picture it locates the object in
                centre = self._locate(self.renderer.render(d, "top", hidden_groups=(GROUP_ROBOT,)), background["top"])
                if centre is not None:
                    self._aim_at(centre)
                    plan = self.plan()
                    segments = list(plan.segments[1:])
            elif seg.phase == "hold":
                self._keep_state("during")
                images["during"] = self._render()
        self._keep_state("after")
        images["after"] = self._render()
        sensing = SensingSeries(np.array(times), np.array(pos), np.array(force), phases,
                                {k: np.array(v) for k, v in extra.items()})
        sensing.extra["commanded_travel"] = np.full(len(times), plan.deform_travel)
        record = ProbeRecord(self.action, self.target, {ph: images[ph] for ph in PHASES}, background,
                             dict(self.cameras), sensing, sim_time_s=t, wall_time_s=time.perf_counter() - wall0,
                             table_height=self.table_h, frames=frames)
        self.renderer.close()
        return record


#: The firmest probe a lab is asked for: the arm's force and a push's depth at most this many times the standard.
MAX_STRENGTH = 2.0
#: A push never goes deeper than this fraction of the object's height, however firm.
MAX_PUSH_DEPTH_FRACTION = 0.8


def firmer(cfg: dict, strength: float) -> dict:
    """The world configuration of a probe ``strength`` times as firm as the standard one.

    The moving arm may exert ``strength`` times its force and torque; a push's force limit and its
    commanded depth grow alike (the depth at most :data:`MAX_PUSH_DEPTH_FRACTION` of the height).
    Bend and fold keep their angles, already close to the largest the motions allow: what changes is
    how hard the arm may pull an object that resists.
    """
    import copy

    if not (isinstance(strength, (int, float)) and math.isfinite(strength) and 0.0 < strength <= MAX_STRENGTH):
        raise ValueError(f"probe strength must be in (0, {MAX_STRENGTH}], got {strength!r}")
    if strength == 1.0:
        return cfg
    out = copy.deepcopy(cfg)
    moving = out["end_effector"]["moving"]
    moving["max_force"] = float(moving["max_force"]) * strength
    moving["max_torque"] = float(moving["max_torque"]) * strength
    push = out["actions"]["push"]
    push["force_limit"] = float(push["force_limit"]) * strength
    push["depth_fraction"] = min(float(push["depth_fraction"]) * strength, MAX_PUSH_DEPTH_FRACTION)
    return out


def run_probe(spec: ObjectSpec, target: ProbeTarget, action: ProbeAction, cfg: dict, seed: int, label: str,
              frames: int = 0, strength: float = 1.0) -> ProbeRecord:
    """Probe ``spec`` at the station; ``frames`` > 0 also records that many frames of the probe."""
    t0 = time.perf_counter()
    station = Station(spec, target, action, firmer(cfg, strength), seed, label, frames=frames)
    record = station.run()
    record.wall_time_s = time.perf_counter() - t0
    record.strength = float(strength)
    return record


def summarize(record: ProbeRecord) -> dict:
    """What the robot felt: peak force and how far the acting end effector got, during the deforming motion."""
    s = record.sensing
    ph = np.array(s.phase)
    active = np.isin(ph, ["deform", "hold"])
    if not np.any(active):
        return {}
    idx = np.nonzero(active)[0]
    start = s.ee_position[idx[0]]
    achieved = float(np.linalg.norm(s.ee_position[idx[-1]] - start))
    commanded = float(s.extra["commanded_travel"][0]) if "commanded_travel" in s.extra else 0.0
    out = {
        "peak_force_n": round(float(s.force[active].max()), 3),
        "mean_force_hold_n": round(float(s.force[ph == "hold"].mean()), 3) if np.any(ph == "hold") else 0.0,
        "commanded_travel_m": round(commanded, 4),
        "achieved_travel_m": round(achieved, 4),
        "travel_ratio": round(achieved / commanded, 3) if commanded > 0 else 0.0,
        "grippers_closed": int(s.extra["grippers_closed"].max()) if "grippers_closed" in s.extra else 0,
    }
    if record.action is ProbeAction.PUSH:
        # the pad first feels the object where the force rises; how far it got below that is the indentation
        touching = idx[s.force[idx] > 1.0]
        if len(touching):
            z_contact = float(s.ee_position[touching[0], 2])
            indentation = z_contact - float(s.ee_position[idx, 2].min())
            out["contact_height_m"] = round(z_contact - record.table_height, 4)
        else:
            indentation = 0.0
            out["contact_height_m"] = None
        out["indentation_m"] = round(indentation, 4)
        out["achieved_travel_m"] = out["indentation_m"]
        out["travel_ratio"] = round(indentation / commanded, 3) if commanded > 0 else 0.0
    return out
