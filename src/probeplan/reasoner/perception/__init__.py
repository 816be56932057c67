"""Perception: find the objects in the top and side views, measure them in metres and name them.

``perceive(views, background)`` is the entry point; it returns a
:class:`Perception` whose objects carry boxes in both views, table position,
footprint, height, the measurements naming used, and a ``probe_target()`` for
the lab. ``Perception.annotated(variant)`` draws the views for the language
model stages (none · bb · graph · bb+graph). ``prepare_perception()`` starts
one-off set-up on a thread, for a caller with other work to do first.
"""

from .annotate import VARIANTS as ANNOTATION_VARIANTS, knn_edges, parse_variant
from .colors import Palette, default_palette, prepare as prepare_perception
from .detect import DetectedObject, PerceptionParams, detect
from .evaluate import ObjectScore, SceneScore, evaluate_in_lab, score_scene, summarise
from .naming import Footprint, Measurements, dimension_and_shape
from .perceive import Perception, perceive, perceive_targets

__all__ = [
    "ANNOTATION_VARIANTS", "DetectedObject", "Footprint", "Measurements", "ObjectScore", "Palette", "Perception",
    "PerceptionParams", "SceneScore", "default_palette", "detect", "dimension_and_shape", "evaluate_in_lab", "knn_edges",
    "parse_variant", "perceive", "perceive_targets", "prepare_perception", "score_scene", "summarise",
]
