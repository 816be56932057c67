"""Probing at the station: the robot's end effectors bend, fold or push an object, then recover.

The robot only knows what perception told it (the :class:`ProbeTarget`: footprint, height, dimension) and
what it senses (its end-effector positions and the forces its arms exert). A probe is played in three parts:

- :mod:`.station` builds the station's model for one object and runs the simulation;
- :mod:`.motion` plans the motion (bend along an arc, fold over the middle, push down on the top; recover;
  let go) from the perceived target alone;
- :mod:`.sensing` records the arm's force and position and locates the object in the top view.

This module is the entry point: :func:`run_probe` (optionally firmer, :func:`firmer`) and :func:`summarize`.
"""

from __future__ import annotations

import math
import time

from ..model import ProbeAction
from .base import ProbeRecord, ProbeRefused, ProbeTarget
from .motion import Plan, Pose, Segment
from .sensing import summarize
from .spec import ObjectSpec
from .station import BUILD_OVERLAP, FRAME_SCALE, FRAME_VIEWS, Station

__all__ = ["BUILD_OVERLAP", "FRAME_SCALE", "FRAME_VIEWS", "MAX_PUSH_DEPTH_FRACTION", "MAX_STRENGTH", "Plan", "Pose",
           "Segment", "Station", "firmer", "folding_a_flap", "run_probe", "summarize"]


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


def folding_a_flap(cfg: dict, action: ProbeAction, target: ProbeTarget, flap: float | None) -> dict:
    """The world configuration of a fold of only the last ``flap`` metres of the sheet (``None``: in half).

    Refused (:class:`ProbeRefused`) for any action but a fold, and for a flap that is not shorter than half
    the perceived sheet or leaves the grippers less than ``actions.fold.flap_inset`` of it to hold.
    """
    import copy

    if flap is None:
        return cfg
    inset = float(cfg["actions"]["fold"]["flap_inset"])
    if action is not ProbeAction.FOLD:
        raise ProbeRefused(f"{target.label or 'object'}: only a fold can fold a flap, not a {action.value}")
    if not (isinstance(flap, (int, float)) and math.isfinite(flap) and 2 * inset < flap < target.long_side / 2):
        raise ProbeRefused(f"{target.label or 'object'}: a flap of {flap!r} m cannot be folded on a sheet of "
                           f"{target.long_side:.3f} m (between {2 * inset:g} m and half the sheet)")
    out = copy.deepcopy(cfg)
    out["actions"]["fold"]["flap"] = float(flap)
    return out


def run_probe(spec: ObjectSpec, target: ProbeTarget, action: ProbeAction, cfg: dict, seed: int, label: str,
              frames: int = 0, strength: float = 1.0, flap: float | None = None) -> ProbeRecord:
    """Probe ``spec`` at the station; ``frames`` > 0 also records that many frames of the probe.

    ``strength`` makes it firmer (:func:`firmer`), ``flap`` folds only a flap (:func:`folding_a_flap`).
    """
    t0 = time.perf_counter()
    world = folding_a_flap(firmer(cfg, strength), action, target, flap)
    station = Station(spec, target, action, world, seed, label, frames=frames)
    record = station.run()
    record.wall_time_s = time.perf_counter() - t0
    record.strength = float(strength)
    record.flap = station.layout_flap
    return record
