"""The probe's motions: commanded end-effector poses over time, phase by phase.

Everything here is geometry and timing from what the robot knows, the perceived target (footprint,
height, long side) and the world configuration; nothing reads the simulator. The station plays these plans.

- bend: both ends grasped; one end swept along a circular arc toward the other while its wrist turns;
- fold: both edges grasped; one edge carried over the object onto the other, turning about the middle;
  then, if it got there, the holding gripper lets go of its edge, presses the crease with its pad until it
  feels the sheet and takes its edge again (:func:`crease_segments`);
- push: a pad pressed down on the centre of the top, to a depth set as a fraction of the measured height.

Recover reverses the deforming motion (part of the way for bend and fold), release lets go and lifts the
end effectors back to where they were parked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..model import ProbeAction
from .base import ProbeTarget


@dataclass
class Pose:
    """Commanded end-effector pose: position (world) and wrist yaw and pitch (rad)."""

    pos: np.ndarray
    yaw: float = 0.0
    pitch: float = 0.0


def smooth(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3 - 2 * s)


def lerp(a: Pose, b: Pose, s: float) -> Pose:
    s = smooth(s)
    return Pose(a.pos + (b.pos - a.pos) * s, a.yaw + (b.yaw - a.yaw) * s, a.pitch + (b.pitch - a.pitch) * s)


@dataclass
class Segment:
    """One phase of the motion: a duration, a pose function per end effector, and what happens at its start."""

    phase: str
    duration: float
    poses: Callable[[float], dict[str, Pose]]     # progress in [0, 1] → commanded poses
    on_start: Callable[[], None] | None = None
    stop: Stop | None = None                      # the segment's motion ends where this end effector feels a force


@dataclass
class Plan:
    segments: list[Segment]
    acting: str                                   # the end effector whose sensing is reported
    deform_travel: float                          # length of the commanded deforming motion, m


@dataclass
class Stop:
    """A motion that stops where an end effector feels a force: which one, the force (N), and where it stopped.

    The station fills ``at`` while it plays the segment that carries it; the segments after read it.
    """

    ee: str
    limit: float
    at: Pose | None = None


@dataclass
class Hand:
    """What a motion may do with the end effectors while it plays, and what the robot knows of its own arms."""

    let_go: Callable[[str], None]                 # open one gripper
    take_hold: Callable[[str], None]              # close it again on what it held before it let go
    pad_touches: Callable[[str, bool], bool]      # let its pad touch the object (or pass through it): did it
    reached: Callable[[str, Pose], bool]          # is the end effector (about) where it was sent


@dataclass
class GraspLayout:
    """Where the grippers close (or the pad starts) and where the end effectors are parked."""

    grasp_points: dict[str, np.ndarray]
    homes: dict[str, np.ndarray]
    roles: dict[str, str]                         # end effector → "holding" or "moving"
    flap: float | None = None                     # a fold of only a flap: its length from the edge, m


def grasp_layout(action: ProbeAction, target: ProbeTarget, cfg: dict, table_h: float) -> GraspLayout:
    """Grasp points and parking poses from the *perceived* size (the target), never from the object's spec."""
    ee_cfg, act = cfg["end_effector"], cfg["actions"]
    # The robot squares the object's long side with the station's x axis, so it acts along the oriented
    # length: the world-axis extent of an object lying at an angle is not its length.
    length = target.long_side if action is not ProbeAction.PUSH else 0.0
    height = max(target.height, 0.001)
    inset = act["grasp_inset"] * length
    top = table_h + height
    off = np.array(ee_cfg["home_offset"], float)
    spread = ee_cfg["park_spread"]
    grasp_points: dict[str, np.ndarray] = {}
    flap: float | None = None
    # ee_a pushes, or holds one end while ee_b moves the other
    roles = ({"ee_a": "moving", "ee_b": "moving"} if action is ProbeAction.PUSH
             else {"ee_a": "holding", "ee_b": "moving"})
    if action is ProbeAction.PUSH:
        grasp_points["ee_a"] = np.array([0.0, 0.0, top + act["push"]["clearance"]])
        homes = {"ee_a": np.array([0.0, 0.0, top]) + np.array(ee_cfg["push_park"], float),
                 "ee_b": np.array([target.long_side / 2 + spread + 0.04, 0.0, top]) + off}
    else:
        grasp_points["ee_a"] = np.array([-length / 2 + inset, 0.0, top])
        grasp_points["ee_b"] = np.array([length / 2 - inset, 0.0, top])
        if action is ProbeAction.FOLD and act["fold"].get("flap"):
            flap = flap_on_a_hinge(float(act["fold"]["flap"]), length, int(cfg["simulation"]["sheet_strips"]))
            # the moving gripper takes the edge of the flap; the holding one holds as far inside the fold line,
            # so the fold (below) turns the flap over about that line
            i = float(act["fold"]["flap_inset"])
            grasp_points["ee_b"] = np.array([length / 2 - i, 0.0, top])
            grasp_points["ee_a"] = np.array([length / 2 - 2 * flap + i, 0.0, top])
        homes = {ee: p + off + np.array([spread * (-1 if ee == "ee_a" else 1), 0, 0])
                 for ee, p in grasp_points.items()}
    return GraspLayout(grasp_points, homes, roles, flap)


def flap_on_a_hinge(flap: float, length: float, strips: int) -> float:
    """The flap length nearest ``flap`` whose fold line falls on one of the sheet's hinges (at least two strips).

    A chain sheet bends only at the hinges between its ``strips`` strips. Folded between two of them, the
    crease spreads over both, neither turns past its yield, and a plastic sheet keeps little of it: a 16 µm
    foil's 5 cm flap stood up or fell depending only on where the sheet's hinges happened to lie. The half fold
    needs no such care: with an even number of strips a hinge lies in the middle.
    """
    strip = length / strips
    return max(2, round(flap / strip)) * strip


def motion_plan(action: ProbeAction, cfg: dict, parked: dict[str, np.ndarray], grasp_points: dict[str, np.ndarray],
                target: ProbeTarget, close_grippers: Callable[[], None], open_grippers: Callable[[], None],
                hand: Hand | None = None) -> Plan:
    """The probe's motion, phase by phase, for the end effectors parked at ``parked``.

    A push is force-limited: its deform segment carries a :class:`Stop`, and it holds and recovers from where
    that stopped. ``close_grippers`` and ``open_grippers`` are called at the start of deform and of release.
    ``hand`` lets one gripper go, take hold again and touch with its pad, and tells whether an end effector got
    where it was sent: a fold presses its crease with it (without one, or without ``actions.fold.crease``, the
    fold goes straight from hold to recover).
    """
    act = cfg["actions"]
    crease: list[Segment] = []
    deform_stop: Stop | None = None
    homes = {ee: Pose(h.copy()) for ee, h in parked.items()}
    pre = {ee: Pose(p + np.array([0, 0, 0.03])) for ee, p in grasp_points.items()}
    at = {ee: Pose(p.copy()) for ee, p in grasp_points.items()}
    still = lambda poses: (lambda s: dict(poses))  # noqa: E731

    def approach(s: float) -> dict[str, Pose]:
        out = dict(homes)
        for ee in at:
            out[ee] = lerp(homes[ee], pre[ee], s / 0.6) if s < 0.6 else lerp(pre[ee], at[ee], (s - 0.6) / 0.4)
        return out

    if action is ProbeAction.PUSH:
        p = act["push"]
        depth = p["depth_fraction"] * target.height
        start = at["ee_a"]
        low = Pose(start.pos - np.array([0, 0, p["clearance"] + depth]))
        # Force-limited: once the pad feels the limit it goes no deeper (the station records where), holds
        # there, and recovers from there.
        stop = deform_stop = Stop("ee_a", float(p["force_limit"]))
        deform = lambda s: {**homes, "ee_a": stop.at or lerp(start, low, s)}  # noqa: E731
        recover = lambda s: {**homes, "ee_a": lerp(stop.at or low, start, s)}  # noqa: E731
        travel = float(depth)  # what counts is how far below the top the pad is told to go
        acting = "ee_a"
    elif action is ProbeAction.BEND:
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

        deform = lambda s: {"ee_a": at["ee_a"], "ee_b": arc(smooth(s) * phi_max)}  # noqa: E731
        back_to = phi_max * (1 - b["recover_fraction"])
        recover = lambda s: {"ee_a": at["ee_a"], "ee_b": arc(phi_max + (back_to - phi_max) * smooth(s))}  # noqa: E731
        travel = float(np.linalg.norm(arc(phi_max).pos - b_pos))
        acting = "ee_b"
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

        deform = lambda s: {"ee_a": at["ee_a"], "ee_b": over(smooth(s) * th_max)}  # noqa: E731
        recover = lambda s: {"ee_a": at["ee_a"], "ee_b": over(th_max + (th_back - th_max) * smooth(s))}  # noqa: E731
        travel = float(np.linalg.norm(over(th_max).pos - b_pos))
        acting = "ee_b"
        if hand is not None and "crease" in fo:
            crease = crease_segments(fo["crease"], at["ee_a"].pos, xc, r, float(cfg["end_effector"]["pad_radius"]),
                                     deform(1.0), hand)

    # Letting go starts exactly where recover left every end effector: any other pose would make the
    # arm jump there first (for push, back down onto the object it has just left).
    recovered = recover(1.0)
    held = {ee: recovered[ee] for ee in at}
    lifted = {ee: Pose(p.pos + np.array([0, 0, 0.05]), p.yaw, p.pitch) for ee, p in held.items()}

    def release(s: float) -> dict[str, Pose]:
        out = dict(homes)
        for ee in held:
            out[ee] = lerp(held[ee], lifted[ee], s / 0.4) if s < 0.4 else lerp(lifted[ee], homes[ee], (s - 0.4) / 0.6)
        return out

    return Plan([
        Segment("settle", act["settle"], still(homes)),
        Segment("approach", act["approach"], approach),
        Segment("deform", act["deform"], deform, on_start=close_grippers, stop=deform_stop),
        Segment("hold", act["hold"], lambda s: deform(1.0)),   # where deform ended (or stopped)
        *crease,
        Segment("recover", act["recover"], recover),
        Segment("release", act["release"], release, on_start=open_grippers),
        Segment("settle_after", act["final_settle"], still(homes)),
    ], acting=acting, deform_travel=travel)


def crease_segments(c: dict, grasp: np.ndarray, fold_x: float, half: float, pad_radius: float,
                    folded: dict[str, Pose], hand: Hand) -> list[Segment]:
    """The holding gripper presses the fold's crease with its pad, as a person runs a finger along a fold.

    Laid over without pressing, a sheet turns round a loop whose size its stiffness and weight set (a few
    centimetres for foil, tens for paper), and a sheet that yields only where it is bent tight keeps next to
    nothing of it. So the gripper that held the lower edge lets go, rises, comes down on the two layers with its
    pad centred ``offset`` short of the fold line (a little more than the pad's radius) until it feels
    ``force`` newtons, holds, rises again and closes on its edge as before. The moving gripper keeps the folded
    edge where the fold left it all along; the pad touches the sheet only between coming down and rising.

    The press happens only if the moving gripper got where the fold sent it (a sheet too stiff to fold stopped
    it on the way, and there is no crease to press) and if the whole pad fits between the grasp and the fold
    line (``half``: the distance from either grasp to the fold line).
    """
    up = grasp + np.array([0.0, 0.0, c["lift"]])
    above = np.array([fold_x - c["offset"], grasp[1], up[2]])
    # it comes down slowly, so that it stops soon after it first feels the sheet (a stiff one's loop stands
    # centimetres high), and never squeezes the two layers to less than one layer's perceived height
    floor = np.array([above[0], above[1], grasp[2]])
    stop = Stop("ee_a", float(c["force"]))
    state = {"pressing": False, "touching": False}
    t = float(c["move"])

    def start() -> None:
        # a sheet too short for the pad between its edge and the fold line is not pressed: the pad would come
        # down on its loop (5-7 cm cloth strips and discs stood theirs up under it, and it went through them)
        state["pressing"] = half >= c["offset"] + pad_radius and hand.reached("ee_b", folded["ee_b"])
        if state["pressing"]:
            hand.let_go("ee_a")

    def touch() -> None:
        # a pad that cannot touch the sheet here (it came in inside a tall loop) does not come down
        state["touching"] = state["pressing"] and hand.pad_touches("ee_a", True)

    def untouch() -> None:
        if state["touching"]:
            hand.pad_touches("ee_a", False)

    def regrasp() -> None:
        if state["pressing"]:
            hand.take_hold("ee_a")

    def pressed() -> np.ndarray:
        """Where the pad presses: where it felt the sheet, or, if it could not touch it, where it waited."""
        if not state["touching"]:
            return above
        return stop.at.pos if stop.at is not None else floor

    def path(*points: Callable[[], np.ndarray]):
        """The holding gripper along ``points`` (each read when the pose is asked for); still without a press."""
        def poses(s: float) -> dict[str, Pose]:
            if not state["pressing"]:
                return dict(folded)
            legs = len(points) - 1
            k = min(int(s * legs), legs - 1)
            return {**folded, "ee_a": lerp(Pose(points[k]()), Pose(points[k + 1]()), s * legs - k)}
        return poses

    def coming_down(s: float) -> dict[str, Pose]:
        # once it felt the sheet it stays there
        return {**folded, "ee_a": stop.at} if stop.at is not None else path(at(above), pressed)(s)

    at = lambda p: (lambda: p)  # noqa: E731
    return [
        Segment("crease", 2 * t, path(at(grasp), at(up), at(above)), on_start=start),
        Segment("crease", float(above[2] - floor[2]) / c["speed"], coming_down, on_start=touch, stop=stop),
        Segment("crease", float(c["press"]), path(pressed, pressed)),
        Segment("crease", t, path(pressed, at(above))),
        Segment("crease", 2 * t, path(at(above), at(up), at(grasp)), on_start=untouch),
        # the arm settles on the edge before the gripper closes: closed early, it would hold the edge where the
        # arm still was (millimetres up) and press it into the table as the arm came to rest
        Segment("crease", t, path(at(grasp), at(grasp))),
        Segment("crease", 0.05, path(at(grasp), at(grasp)), on_start=regrasp),
    ]
