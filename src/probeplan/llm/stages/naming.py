"""Object detection and naming (stage ``name_objects``): two messages, as in paper Sec. 4.1.1.

Message 1 shows the annotated views (detector boxes, the neighbour graph) and
asks for a description of the scene; message 2 shows the plain views and asks
for one ``color_dimension_shape`` name per object.
"""

from __future__ import annotations

from typing import Mapping, Sequence

from ...model import ProbeplanError
from ..chat import ChatModel, ImageLike
from ..context import dimension_definitions, shape_definitions
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..parsing import parse_object_list
from ..templates import render

STAGE = "name_objects"
#: The lab's camera views, in the order they are shown (kept here so naming does not load the lab package).
VIEWS = ("top", "side")
OVERLAYS = frozenset({"boxes", "graph"})


def _overlay_note(overlays: frozenset[str]) -> str:
    notes = []
    if "boxes" in overlays:
        notes.append("Each detected object has a numbered bounding box drawn around it, with the detector's score.")
    if "graph" in overlays:
        notes.append("White lines join the centre of each box to its three nearest neighbours, like a graph; "
                     "use it to tell which object is which in the other view.")
    return " ".join(notes) or "The images are shown as the cameras took them."


def _ordered(views: Mapping[str, ImageLike] | Sequence[ImageLike]) -> list[tuple[str, ImageLike]]:
    if isinstance(views, Mapping):
        order = [v for v in VIEWS if v in views] + [v for v in views if v not in VIEWS]
        return [(v, views[v]) for v in order]
    return [(f"view {i + 1}", img) for i, img in enumerate(views)]


def name_objects(
    model: ChatModel,
    annotated: Mapping[str, ImageLike] | Sequence[ImageLike],
    views: Mapping[str, ImageLike] | Sequence[ImageLike],
    *,
    overlays: frozenset[str] | set[str] = OVERLAYS,
    expected_count: int | None = None,
    corrections: int = DEFAULT_CORRECTIONS,
) -> list[str]:
    """Names of the objects in the scene, validated, repeats suffixed ``_2``, ``_3`` …, in the order of
    the top view's detection indices (the prompt asks for that order, so name *i* is detection *i*).

    ``annotated`` and ``views`` map view names (``top``, ``side``) to images;
    ``overlays`` says what is drawn on the annotated ones (``boxes``, ``graph``,
    both or neither). With ``expected_count`` (the number of detections), a list
    of another length is sent back for correction.
    """
    unknown = set(overlays) - OVERLAYS
    if unknown:
        raise ProbeplanError(f"unknown overlay(s) {', '.join(sorted(unknown))} (known: boxes, graph)")
    ann, plain = _ordered(annotated), _ordered(views)
    if not ann or not plain:
        raise ProbeplanError("naming needs at least one view")
    labels = [v for v, _ in ann]
    if all(v in VIEWS for v in labels):
        view_note = "the " + " and ".join(labels) + (" views" if len(labels) > 1 else " view")
    else:
        view_note = " and ".join(labels)
    chat = Conversation(model, STAGE, corrections=corrections)
    describe: list = [render("name_objects.describe", view_note=view_note, overlay_note=_overlay_note(frozenset(overlays)))]
    for v, img in ann:
        describe += [f"{v} (annotated):", img]
    chat.ask(describe, free_text)
    count_note = f" There are {expected_count} objects." if expected_count is not None else ""
    name: list = [render("name_objects.name", count_note=count_note, dimension_definitions=dimension_definitions(),
                         shape_definitions=shape_definitions())]
    for v, img in plain:
        name += [f"{v}:", img]
    return chat.ask(name, lambda text: parse_object_list(text, expected_count=expected_count))
