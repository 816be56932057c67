"""Physical fidelity from the simulator's own state: how much of a deformation an object keeps.

These measures read the positions of the object's simulated bodies (chain
pieces, flex vertices or lattice nodes) at the probe's three captures, not the
images or the robot's sensing, so they test the lab itself: whether a plastic
sheet keeps its fold, an elastic rod springs back, a foam recovers its height,
clay keeps its dent and a rigid body does not deform. The prober never uses them.

- ``turning``: for bend and fold, the angle in degrees between the object's two
  end directions (0 flat or straight, 180 folded flat or bent into a U); the
  bodies are grouped in bins along the object's long axis at rest, and each end
  direction runs from the centroid of the end bin to that of its neighbour;
- ``height``: for push, the top of the object above the table (highest body);
- ``kept``: the fraction of the deformation during the action that remains after
  recover and release (turning after / turning during, or the height lost after /
  height lost during: the permanent set).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import ProbeAction
from .base import ProbeRecord, ProbeTarget
from .spec import ObjectSpec

#: Bins along the long axis for the end directions.
BINS = 6


def turning_angle(points: np.ndarray, rest: np.ndarray) -> float:
    """Degrees between the two end directions of a rod or sheet whose bodies are at ``points`` (rest: ``rest``)."""
    xy = rest[:, :2] - rest[:, :2].mean(axis=0)
    _, _, vt = np.linalg.svd(xy, full_matrices=False)
    s = xy @ vt[0]
    edges = np.linspace(s.min(), s.max() + 1e-12, BINS + 1)
    which = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, BINS - 1)
    centroids = [points[which == b].mean(axis=0) for b in range(BINS) if np.any(which == b)]
    if len(centroids) < 4:
        return 0.0
    a, b = centroids[1] - centroids[0], centroids[-1] - centroids[-2]
    cos = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b) + 1e-12))
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))


@dataclass(frozen=True)
class Fidelity:
    action: str
    before: float
    during: float
    after: float

    @property
    def change_during(self) -> float:
        return abs(self.during - self.before)

    @property
    def kept(self) -> float:
        """Fraction of the change during the action that remains after release (0 when nothing changed)."""
        ch = self.change_during
        return abs(self.after - self.before) / ch if ch > 1e-9 else 0.0


def measure(states: dict[str, np.ndarray], action: ProbeAction, table_height: float) -> Fidelity:
    """Turning angles (bend, fold) or top heights in metres (push) at before, during and after."""
    if action is ProbeAction.PUSH:
        h = {ph: float(states[ph][:, 2].max() - table_height) for ph in ("before", "during", "after")}
    else:
        h = {ph: turning_angle(states[ph], states["before"]) for ph in ("before", "during", "after")}
    return Fidelity(action.value, h["before"], h["during"], h["after"])


def probe_with_state(spec: ObjectSpec, action: ProbeAction | None = None, seed: int = 0,
                     world: dict | None = None) -> tuple[ProbeRecord, Fidelity]:
    """Probe ``spec`` alone at the station (target from its spec, as ``probeplan probe`` does) and measure it."""
    from .probing import Station
    from .world import world_config

    action = action or ProbeAction.for_dimension(spec.dimension)
    ex, ey, ez = spec.geometry.extents()
    target = ProbeTarget((0.0, 0.0), (ex, ey), ez, spec.dimension, spec.name)
    station = Station(spec, target, action, world if world is not None else world_config(), seed, spec.name)
    record = station.run()
    return record, measure(station.object_states, action, station.table_h)


#: What each property class does, in these measures (docs/lab.md, "Physical fidelity"): the least change during
#: the action a deformable shows (degrees for bend and fold, a fraction of the height for push), and the range of
#: the fraction it keeps. A rigid object changes less than the rigid bound.
RIGID_MAX_CHANGE = {"bend": 5.0, "fold": 5.0, "push": 0.03}
MIN_CHANGE = {"bend": 30.0, "fold": 60.0, "push": 0.08}
KEPT = {"bendable": (0.0, 0.15), "foldable": (0.0, 0.2), "compressible": (0.0, 0.1), "plastic": (0.3, 10.0)}


def judge(cls: str, fid: Fidelity) -> str:
    """Why ``fid`` is not what an object of class ``cls`` does ('' when it is)."""
    change = fid.change_during / fid.before if fid.action == "push" and fid.before > 0 else fid.change_during
    unit = " of its height" if fid.action == "push" else " deg"
    if cls == "rigid":
        bound = RIGID_MAX_CHANGE[fid.action]
        return "" if change <= bound else f"a rigid object changed by {change:.3g}{unit} (at most {bound:g})"
    if change < MIN_CHANGE[fid.action]:
        return f"changed only {change:.3g}{unit} during {fid.action} (at least {MIN_CHANGE[fid.action]:g})"
    lo, hi = KEPT[cls]
    if not lo <= fid.kept <= hi:
        return f"kept {fid.kept:.2f} of the change (a {cls} object keeps {lo:g} to {min(hi, 1.0):g})"
    return ""
