"""Object detectors reached by name: ``classical`` (the default) and ``grounding-dino``.

A detector turns a capture and its empty-table capture into
:class:`~probeplan.reasoner.perception.detect.DetectedObject` s. Both share one
measuring path, so whatever finds the objects, their boxes in the top and side
views, their association across the views, their footprints, heights, names and
colours come out the same way:

* ``classical`` — every region of the top view that differs from the empty
  table is an object (:func:`~probeplan.reasoner.perception.detect.detect`).
* ``grounding-dino`` — a learned detector decides *where* objects are: it finds
  boxes in both views, everything outside them is taken to be table (its pixels
  are replaced by the empty table's), and the classical path then measures what
  is left. A region the table difference sees but the model does not box (a
  shadow, a stain, clutter it does not call an object) is no object.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from typing import Protocol, runtime_checkable

import numpy as np

from ...lab.base import VIEWS, Views
from ...model import ProbeplanError
from ...registry import Registry
from .colors import Palette
from .detect import DetectedObject, PerceptionParams, detect
from .grounding_dino import BoxDetection, GroundingDino, GroundingDinoParams


@runtime_checkable
class Detector(Protocol):
    name: str

    def detect(self, views: Views, background: Views, params: PerceptionParams,
               palette: Palette | None = None) -> list[DetectedObject]:
        """Every object on the table, indexed left to right in the top view."""
        ...


detectors: Registry[Detector] = Registry("detector")


@detectors.register("classical")
@dataclass
class ClassicalDetector:
    """Regions that differ from the empty table (segmentation only, no learned model)."""

    name: str = "classical"

    def detect(self, views: Views, background: Views, params: PerceptionParams,
               palette: Palette | None = None) -> list[DetectedObject]:
        return detect(views, background, params, palette)


def keep_boxes(image: np.ndarray, empty: np.ndarray, boxes: list[tuple[int, int, int, int]], pad: int) -> np.ndarray:
    """``image`` inside the (padded) boxes, the empty table everywhere else."""
    if image.shape != empty.shape:
        raise ProbeplanError(f"image {image.shape} and empty-table image {empty.shape} differ in size")
    h, w = image.shape[:2]
    inside = np.zeros((h, w), bool)
    for x0, y0, x1, y1 in boxes:
        inside[max(y0 - pad, 0):min(y1 + pad, h), max(x0 - pad, 0):min(x1 + pad, w)] = True
    return np.where(inside[..., None], image, empty)


def detect_in_boxes(views: Views, background: Views, boxes: dict[str, list[BoxDetection]],
                    params: PerceptionParams, palette: Palette | None = None, *, pad: int = 4,
                    views_to_gate: tuple[str, ...] = VIEWS) -> list[DetectedObject]:
    """Measure the objects inside ``boxes`` (view → boxes) with the classical path.

    Views not in ``views_to_gate`` are left whole. The padding keeps an object whose box is a
    little tight from losing its rim, which would shrink its footprint or its height.
    """
    images = dict(views.images)
    for view in views_to_gate:
        if view in images and view in background.images:
            images[view] = keep_boxes(images[view], background.images[view],
                                      [b.pixel_box for b in boxes.get(view, [])], pad)
    return detect(replace(views, images=images), background, params, palette)


@dataclass
class GroundingDinoDetector:
    """Grounding DINO boxes in both views, measured by the classical path (see the module docstring)."""

    model: GroundingDino
    box_pad_px: int = 4          # boxes are widened by this much before gating
    gate_side: bool = True       # also treat the side view outside the model's boxes as table
    name: str = "grounding-dino"
    last_boxes: dict[str, list[BoxDetection]] = field(default_factory=dict)   # of the latest detect()

    def find(self, views: Views) -> dict[str, list[BoxDetection]]:
        return {v: self.model.find(views.images[v]) for v in VIEWS if v in views.images}

    def detect(self, views: Views, background: Views, params: PerceptionParams,
               palette: Palette | None = None) -> list[DetectedObject]:
        self.last_boxes = self.find(views)
        gated = VIEWS if self.gate_side else ("top",)
        return detect_in_boxes(views, background, self.last_boxes, params, palette,
                               pad=self.box_pad_px, views_to_gate=gated)


@detectors.register("grounding-dino")
def _grounding_dino(weights: str | os.PathLike | None = None, *, box_pad_px: int = 4, gate_side: bool = True,
                    **params) -> GroundingDinoDetector:
    if box_pad_px < 0:
        raise ProbeplanError(f"box padding must be at least 0 pixels, got {box_pad_px}")
    return GroundingDinoDetector(GroundingDino(weights, GroundingDinoParams(**params)), box_pad_px, gate_side)


def resolve_detector(detector: Detector | str | None = None, **options) -> Detector:
    """A detector object as given, by registry name with its options, or the classical one for ``None``."""
    if detector is None:
        detector = "classical"
    if not isinstance(detector, str):
        return detector
    if detector == "classical" and any(v is not None for v in options.values()):
        given = ", ".join(k for k, v in options.items() if v is not None)
        raise ProbeplanError(f"the classical detector takes no options (given: {given})")
    return detectors.create(detector, **{k: v for k, v in options.items() if v is not None})
