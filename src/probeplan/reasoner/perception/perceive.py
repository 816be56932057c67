"""``perceive(views, background)``: detection, naming and annotation in one call."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ...lab.base import Lab, ProbeTarget, Views
from ...model import SceneObject, disambiguate
from . import annotate
from .colors import Palette
from .detect import DetectedObject, PerceptionParams, detect

if TYPE_CHECKING:
    from .detectors import Detector


@dataclass
class Perception:
    """The objects found in one capture, with the images they were found in."""

    objects: list[DetectedObject]
    views: Views
    wall_time_s: float = 0.0
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def names(self) -> list[str]:
        return [o.name for o in self.objects]

    def scene_objects(self) -> list[SceneObject]:
        """The objects as the rest of the pipeline sees them (names only; properties come later)."""
        return [SceneObject(o.name) for o in self.objects]

    def by_name(self, name: str) -> DetectedObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    def annotated(self, variant: str = "bb+graph", labels: str = "index") -> dict[str, np.ndarray]:
        """The views drawn as ``variant`` (none · bb · graph · bb+graph); labels ``index`` (1, 2, …) or ``name``."""
        variant = annotate.parse_variant(variant)
        key = (variant, labels)
        if key not in self._cache:
            text = [str(o.index) if labels == "index" else o.name for o in self.objects]
            self._cache[key] = {
                view: annotate.draw(self.views.images[view], [o.box(view) for o in self.objects], text, variant)
                for view in ("top", "side")
            }
        return self._cache[key]

    def to_dict(self) -> dict:
        return {"objects": [o.to_dict() for o in self.objects], "wall_time_s": round(self.wall_time_s, 4)}


def perceive(views: Views, background: Views, params: PerceptionParams | None = None,
             palette: Palette | None = None, detector: "Detector | str | None" = None) -> Perception:
    """Detect, measure and name every object in ``views`` against the empty-table ``background``.

    Repeated names get ``_2``, ``_3`` … in the order of the objects (left to right in the top view).
    ``detector`` is a :mod:`~probeplan.reasoner.perception.detectors` name or object; the default
    is the classical segmentation.
    """
    t0 = time.perf_counter()
    params = params or PerceptionParams()
    if detector is None:
        objects = detect(views, background, params, palette)
    else:
        from .detectors import resolve_detector

        objects = resolve_detector(detector).detect(views, background, params, palette)
    for o, name in zip(objects, disambiguate(o.name for o in objects)):
        o.name = name
    return Perception(objects, views, time.perf_counter() - t0)


def perceive_targets(lab: Lab) -> dict[str, ProbeTarget]:
    """Find and name the objects on the laid-out table (offline perception): name → where to act."""
    p = perceive(lab.capture(), lab.capture_background())
    return {o.name: o.probe_target() for o in p.objects}
