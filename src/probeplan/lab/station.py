"""The probing station: one probe's MuJoCo model, built from a spec, and the loop that plays a motion on it.

:class:`Station` builds the station (table, cameras, lights, the two end effectors and the object, through
:mod:`.mjcf` and the object models of :mod:`.geometry` / :mod:`.flex`), refuses a model whose parts overlap
before anything moves, closes and opens the grippers, and steps the simulation through the motion plan of
:mod:`.motion` while :mod:`.sensing` records what the robot feels and the cameras capture before, during and
after. The motions are force-limited position control, so a stiff object stops the arm (high force, little
travel) while a soft one lets it through; what the object does afterwards follows from its springs and yield.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..model import ProbeAction
from .base import PHASES, ProbeFailed, ProbeFrame, ProbeRecord, ProbeTarget
from .flex import FlexModel, flex_model, grasp_region
from .geometry import ObjectModel, deformable_model
from .mjcf import EE_JOINTS, GROUP_ENV, GROUP_HIDDEN, GROUP_OBJECT, GROUP_ROBOT, PAD_CONTYPE, station_xml
from .motion import Hand, Plan, Pose, grasp_layout, motion_plan
from .sensing import SensingRecorder, locate_on_table
from .spec import ObjectSpec
from .world import camera_poses, light_poses, rng_for

EES = ("ee_a", "ee_b")
#: The size of a recorded frame relative to a capture (half the width and height: cheap to render and store).
FRAME_SCALE = 0.5
#: m: an end effector this close to where it was sent got there (a fold's moving gripper that a stiff sheet
#: stopped is a tenth of the way, 10-20 cm short; one that folded a sheet is within millimetres)
REACHED = 0.03
#: m: how far :func:`mujoco.mj_geomDistance` looks when checking that the pad is clear of the object
PAD_CLEARANCE = 0.01
#: The views a recording keeps, by action: the side view shows every motion; from the top a bend sweeps and a
#: fold flips the sheet, while a push is seen only as the pad's shadow, so it is not recorded from there.
FRAME_VIEWS = {ProbeAction.BEND: ("side", "top"), ProbeAction.FOLD: ("side", "top"), ProbeAction.PUSH: ("side",)}
#: Parts of one object overlapping by more than this at t = 0 make a model that cannot be built.
BUILD_OVERLAP = 0.0005
#: The robot's own surface counts as seen where it is at most this much farther than the nearest surface (m):
#: where a gripper holds or a pad presses the object, both are at the same depth within a few millimetres.
ROBOT_DEPTH_TOLERANCE = 0.002


class Station:
    """One probe: the compiled station model, its data, and the motion plan being played."""

    def __init__(self, spec: ObjectSpec, target: ProbeTarget, action: ProbeAction, cfg: dict, seed: int, label: str,
                 frames: int = 0):
        import mujoco

        from .ranges import check_supported, simulated_model, timestep_for
        from .render import ModelRenderer
        from .mjcf import compile_model

        check_supported(spec)        # a spec outside the supported range is refused before anything is built
        dt = timestep_for(spec, cfg)
        if dt != cfg["simulation"]["timestep"]:
            cfg = {**cfg, "simulation": {**cfg["simulation"], "timestep": dt}}
        self.spec, self.target, self.action, self.cfg, self.label = spec, target, action, cfg, label
        self.frames = max(0, int(frames))        # frames to record over the probe (0: none)
        self._held: dict[str, list[int]] = {}            # gripper -> the grasp constraints it had when it let go
        self.object_states: dict[str, np.ndarray] = {}   # phase -> object body positions (see _keep_state)
        sim = cfg["simulation"]
        # The material model decides how the object is simulated; everything after this runs the same for both.
        self.flex = simulated_model(spec) == "flex"
        self.objm: FlexModel | ObjectModel = (flex_model(spec) if self.flex else
                                         deformable_model(spec, sim["rod_segments"], sim["sheet_strips"], sim["solid_layers"],
                                                          press_radius=float(cfg["end_effector"]["pad_radius"])))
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
        layout = grasp_layout(self.action, self.target, self.cfg, self.table_h)
        self.grasp_points, self.homes, self.roles = layout.grasp_points, layout.homes, layout.roles
        self.layout_flap = layout.flap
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

    def _aim_at(self, centre: np.ndarray) -> None:
        """Move every grasp point (and the pad) with the object's located centre."""
        for p in self.grasp_points.values():
            p[:2] += centre
        self._find_grasp_bodies()

    def plan(self) -> Plan:
        return motion_plan(self.action, self.cfg, self.homes, self.grasp_points, self.target,
                           close_grippers=self._grasp, open_grippers=self._release,
                           # a flex sheet's contact with the pad is too soft to press a crease into at its
                           # resolution (the pad sinks through a paper's loop at under 1 N): it is folded unpressed
                           hand=None if self.flex else Hand(self._release, self._take_hold, self._pad_touches,
                                                            self._reached))

    # ------------------------------------------------------------------ grasping

    def _grasp(self) -> None:
        if self.flex:
            self._grasp_flex()
            return
        for ee, eq in self._weld.items():
            if ee not in self.grasp_bodies:
                continue                             # nothing of the object within this gripper's reach
            self.model.eq_obj2id[eq] = self._obj_bodies[self.grasp_bodies[ee]]
            self._hold_where_it_is(eq)

    def _grasp_flex(self) -> None:
        """Close each gripper on the flex bodies inside its fingers' reach, holding them where they are in its frame."""
        m, d = self.model, self.data
        for ee, eqs in self._grips.items():
            centre, half = grasp_region("side" if self.action is ProbeAction.FOLD and ee == "ee_b" else "top")
            b1 = self._ee_body[ee]
            R = d.xmat[b1].reshape(3, 3)
            for eq in eqs:
                if np.all(np.abs(R.T @ (d.xpos[m.eq_obj2id[eq]] - d.xpos[b1]) - centre) <= half):
                    self._hold_where_it_is(eq)

    def _hold_where_it_is(self, eq: int) -> None:
        """Switch on grasp constraint ``eq``, holding its piece of the object where it is now in the gripper's frame:
        a chain piece by a weld at its present relative pose, a flex body (vertex, node) by a connect anchored
        where it is."""
        import mujoco

        m, d = self.model, self.data
        b1, b2 = m.eq_obj1id[eq], m.eq_obj2id[eq]
        local = d.xmat[b1].reshape(3, 3).T @ (d.xpos[b2] - d.xpos[b1])
        if self.flex:
            m.eq_data[eq, 0:3] = local               # connect anchor in the gripper's frame
            m.eq_data[eq, 3:6] = 0.0                 # ... and in the flex body's frame: the body itself
        else:
            q1inv, rel = np.zeros(4), np.zeros(4)
            mujoco.mju_negQuat(q1inv, d.xquat[b1])
            mujoco.mju_mulQuat(rel, q1inv, d.xquat[b2])
            m.eq_data[eq, 0:3] = 0.0
            m.eq_data[eq, 3:6] = local
            m.eq_data[eq, 6:10] = rel
        d.eq_active[eq] = 1

    def _release(self, only: str | None = None) -> None:
        """Open the grippers (or just ``only``), remembering what each held."""
        for ee, eqs in self._grips.items():
            if only is None or ee == only:
                self._held[ee] = [eq for eq in eqs if self.data.eq_active[eq]]
                for eq in eqs:
                    self.data.eq_active[eq] = 0

    def _take_hold(self, ee: str) -> None:
        """Close ``ee`` again on what it held before it let go, where that is now in its frame.

        Not on whatever is in reach: a fold lays the upper layer right over the lower edge, and a gripper
        closing on both would hold the sheet folded.
        """
        for eq in self._held.get(ee, []):
            self._hold_where_it_is(eq)

    def _reached(self, ee: str, pose: Pose) -> bool:
        """Whether ``ee`` is within ``REACHED`` m of where it was sent (its own joint readings tell the robot)."""
        return bool(np.linalg.norm(self.data.xpos[self._ee_body[ee]] - pose.pos) <= REACHED)

    def _pad_touches(self, ee: str, touches: bool) -> bool:
        """Let ``ee``'s pad touch the object (a fold's crease press) or pass through it again; whether it does.

        A real pad is solid all the time; here it passes through the object while the grippers hold and fold
        it, and becomes solid again only where it is clear of the object. Made solid inside it (a stiff sheet's
        loop standing taller than the pad came in: a 4 mm neoprene sheet of 40 cm) it would throw the sheet off
        the table, so it then stays as it is and the press does not happen.
        """
        import mujoco

        m, d = self.model, self.data
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{ee}_pad")
        if touches and any(mujoco.mj_geomDistance(m, d, g, int(o), PAD_CLEARANCE, None) < 0
                           for o in np.nonzero(self._is_obj_geom)[0]):
            return False
        m.geom_contype[g] = PAD_CONTYPE if touches else 0
        # the collision broadphase filters on each body's union of its geoms' bits, compiled once
        body = m.geom_bodyid[g]
        m.body_contype[body] = np.bitwise_or.reduce(m.geom_contype[m.geom_bodyid == body])
        return touches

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

    def _capture(self) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """Per view, the image, and the pixels where the robot itself is seen in it: its own geometry, nearer
        than anything else there.

        The second is what a real robot gets by drawing its kinematic model, posed by its joint readings, into
        its calibrated cameras (keeping only what is not hidden behind the scene): it never looks at the object
        for it.
        """
        images, robot_masks = {}, {}
        nothing = self.renderer.far - 1e-3                 # nearer than this, something of the robot was drawn
        for v in self.cameras:
            images[v], scene = self.renderer.render_rgbd(self.data, v)
            robot = self.renderer.render_depth(self.data, v, hidden_groups=(GROUP_ENV, GROUP_OBJECT, GROUP_HIDDEN))
            robot_masks[v] = (robot < nothing) & (robot <= scene + ROBOT_DEPTH_TOLERANCE)
        return images, robot_masks

    def run(self) -> ProbeRecord:
        import mujoco

        wall0 = time.perf_counter()
        plan = self.plan()
        m, d = self.model, self.data
        dt = m.opt.timestep
        every = max(1, int(round(0.01 / dt)))           # sensing at 100 Hz
        recorder = SensingRecorder()
        images: dict[str, dict[str, np.ndarray]] = {}
        robot_masks: dict[str, dict[str, np.ndarray]] = {}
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
                if (seg.stop is not None and seg.stop.at is None
                        and np.linalg.norm(d.actuator_force[self._act[seg.stop.ee][:3]]) > seg.stop.limit):
                    # the arm feels the limit: it stops where it is commanded now instead of pressing on
                    p = poses[seg.stop.ee]
                    seg.stop.at = Pose(p.pos.copy(), p.yaw, p.pitch)
                if step % 10 == 0:
                    self._check(t)
                if t >= next_frame - 1e-9 and len(frames) < self.frames:
                    frames.append(ProbeFrame(t, seg.phase, {v: self.renderer.render(d, v, scale=FRAME_SCALE)
                                                            for v in FRAME_VIEWS[self.action] if v in self.cameras}))
                    next_frame += frame_dt
                if step % every == 0:
                    a = self._act[plan.acting]
                    recorder.sample(t, seg.phase, d.xpos[self._ee_body[plan.acting]], d.actuator_force[a[:3]],
                                    d.actuator_force[a[3:]], d.actuator_force[self._act[other][:3]],
                                    poses[plan.acting].pos, self._grippers_closed(), d.xpos[self._ee_body[other]])
            self._check(t)
            if seg.phase == "settle":
                self._keep_state("before")
                images["before"], robot_masks["before"] = self._capture()
                background = self._render(hidden=(GROUP_OBJECT, GROUP_ROBOT))  # the empty station
                # look where the object lies before reaching for it; the robot knows where its own arms
                # are, so it leaves them out of the picture it locates the object in
                centre = locate_on_table(self.renderer.render(d, "top", hidden_groups=(GROUP_ROBOT,)), background["top"],
                                         self.cameras["top"], self.table_h + self.target.height / 2)
                if centre is not None:
                    self._aim_at(centre)
                    plan = self.plan()
                    segments = list(plan.segments[1:])
            elif seg.phase == "hold":
                self._keep_state("during")
                images["during"], robot_masks["during"] = self._capture()
        self._keep_state("after")
        images["after"], robot_masks["after"] = self._capture()
        sensing = recorder.series(plan.deform_travel)
        record = ProbeRecord(self.action, self.target, {ph: images[ph] for ph in PHASES}, background,
                             dict(self.cameras), sensing, sim_time_s=t, wall_time_s=time.perf_counter() - wall0,
                             table_height=self.table_h, frames=frames,
                             robot_masks={ph: robot_masks[ph] for ph in PHASES})
        self.renderer.close()
        return record
