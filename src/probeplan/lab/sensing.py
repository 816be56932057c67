"""What the robot senses during a probe: its acting arm's force and position at 100 Hz, and where the object lies.

A real robot has the same two sources: its joint encoders and force sensing (here the actuators' forces
and the end effector's position) and its cameras. :class:`SensingRecorder` samples the first into a
:class:`~probeplan.lab.base.SensingSeries`; :func:`locate_on_table` finds the object in the station's top
view, so the grippers close where the object is rather than where it was meant to be; :func:`summarize`
condenses a record into what the robot felt.
"""

from __future__ import annotations

import numpy as np

from ..model import ProbeAction
from ..segmentation import components, difference
from .base import CameraModel, ProbeRecord, SensingSeries

#: The fewest pixels of the top view that count as the object when locating it at the station.
LOCATE_MIN_PX = 50
#: The extra channels of a probe's sensing series, besides time, the acting end effector's position and force.
#: ``other_x``, ``other_y``, ``other_z``: the other end effector's position. With both grippers on an object, the
#: robot feels from its two hands whether the object between them changed shape.
EXTRA_CHANNELS = ("cmd_x", "cmd_y", "cmd_z", "torque", "other_force", "other_x", "other_y", "other_z",
                  "grippers_closed")


class SensingRecorder:
    """Samples the acting arm (and how hard the other one pulls) into a sensing series."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.pos: list[np.ndarray] = []
        self.force: list[float] = []
        self.phases: list[str] = []
        self.extra: dict[str, list[float]] = {k: [] for k in EXTRA_CHANNELS}

    def sample(self, t: float, phase: str, position: np.ndarray, force: np.ndarray, torque: np.ndarray,
               other_force: np.ndarray, commanded: np.ndarray, grippers_closed: float,
               other_position: np.ndarray | None = None) -> None:
        """One sample: the acting end effector's ``position``, the force and torque its actuators exert, the
        other arm's force, the commanded position, how many grippers hold something and where the other end
        effector is (NaN when not given)."""
        self.times.append(t)
        self.pos.append(position.copy())
        self.force.append(float(np.linalg.norm(force)))
        e = self.extra
        e["cmd_x"].append(commanded[0]), e["cmd_y"].append(commanded[1]), e["cmd_z"].append(commanded[2])
        e["torque"].append(float(np.linalg.norm(torque)))
        e["other_force"].append(float(np.linalg.norm(other_force)))
        op = other_position if other_position is not None else np.full(3, np.nan)
        e["other_x"].append(float(op[0])), e["other_y"].append(float(op[1])), e["other_z"].append(float(op[2]))
        e["grippers_closed"].append(grippers_closed)
        self.phases.append(phase)

    def series(self, commanded_travel: float) -> SensingSeries:
        sensing = SensingSeries(np.array(self.times), np.array(self.pos), np.array(self.force), self.phases,
                                {k: np.array(v) for k, v in self.extra.items()})
        sensing.extra["commanded_travel"] = np.full(len(self.times), commanded_travel)
        return sensing


def locate_on_table(top: np.ndarray, empty: np.ndarray, camera: CameraModel, plane_z: float) -> np.ndarray | None:
    """Where the object lies at the station, from the station's top camera (``top`` against the empty station
    ``empty``): the world x, y of the centre of its footprint, seen at height ``plane_z``, or None when the
    camera does not show it clearly.

    The robot put the object down only roughly centred; it looks before it grasps, as a real robot
    would, so the fingers close on a thin rod even when it lies a centimetre off.
    """
    # the same foreground test perception uses on the scene's views: a shadow only scales the table
    parts = components(difference(top, empty).foreground(), LOCATE_MIN_PX)
    if not parts:
        return None
    vs, us = np.nonzero(parts[0])
    pts = camera.pixels_to_plane(np.column_stack([us + 0.5, vs + 0.5]), plane_z)
    centre = (pts[:, :2].min(axis=0) + pts[:, :2].max(axis=0)) / 2
    # an estimate far from where the object was put down is a bad picture, not the object
    return centre if np.linalg.norm(centre) < 0.05 else None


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
