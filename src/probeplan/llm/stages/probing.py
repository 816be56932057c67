"""Property probing (stage ``probe``) in the paper's four variants (Sec. 4.1.2 and 5.2).

- ``image``: the image taken before any action;
- ``image+name``: the same image plus a label saying what the object looks like;
- ``robot``: the three labelled images of the probe (before, during, after recovery) in one message;
- ``robot+tree``: a multi-turn conversation that follows the decision tree: describe the
  images, then decide rigid vs deformed, then (only if it deformed) recovered vs not.

Answers are limited to what fits the object's dimension (rigid, its elastic
property, plastic); any other answer is sent back for correction.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping, Sequence

from ...model import ELASTIC_PROPERTY, ObjectName, ProbeAction, ProbeplanError, Property, possible_properties
from ..chat import ChatModel, ImageLike
from ..context import irreversibility_note, property_definitions, quoted_list
from ..conversation import DEFAULT_CORRECTIONS, Conversation, free_text
from ..labeler import object_label
from ..parsing import parse_property, section
from ..templates import render

if TYPE_CHECKING:  # pragma: no cover
    from ...lab.base import ProbeRecord

STAGE = "probe"
#: The three captures of a probe, as the lab names them (kept here so probing does not load the lab package).
PHASES = ("before", "during", "after")
VARIANTS = ("image", "image+name", "robot", "robot+tree")

_ING = {ProbeAction.BEND: "bending", ProbeAction.FOLD: "folding", ProbeAction.PUSH: "pushing"}
_RECOVERY = {
    ProbeAction.BEND: "straightened it out again and let go",
    ProbeAction.FOLD: "unfolded it again and let go",
    ProbeAction.PUSH: "lifted the gripper off it and waited",
}
_PHASE_LABEL = {
    "before": "Image 1, before the action",
    "during": "Image 2, during the action",
    "after": "Image 3, after the recovery",
}

PhaseImages = Mapping[str, "ImageLike | Sequence[ImageLike]"]


@dataclass(frozen=True)
class ProbeResult:
    """The property decided, the model's reasoning, and its raw answers (evidence for the knowledge base)."""

    property: Property
    variant: str
    reasoning: str
    answers: tuple[str, ...]
    label: str = ""          # image+name: the label shown to the model


def images_of(record: "ProbeRecord", views: Sequence[str] = ("side",)) -> dict[str, list]:
    """A probe's images by phase, from the given camera views (the paper used one side camera)."""
    missing = [v for v in views if any(v not in record.images.get(ph, {}) for ph in PHASES)]
    if missing:
        raise ProbeplanError(f"the probe record has no {', '.join(missing)} view for every phase")
    return {ph: [record.images[ph][v] for v in views] for ph in PHASES}


def _phase(images: PhaseImages, phase: str, variant: str) -> list:
    if phase not in images or images[phase] is None:
        raise ProbeplanError(f"probing variant {variant!r} needs the {phase!r} image")
    got = images[phase]
    return list(got) if isinstance(got, (list, tuple)) else [got]


def _labelled(images: PhaseImages, phases: Sequence[str], variant: str, labels: Mapping[str, str]) -> list:
    parts: list = []
    for ph in phases:
        imgs = _phase(images, ph, variant)
        for k, img in enumerate(imgs):
            suffix = f" (view {k + 1} of {len(imgs)})" if len(imgs) > 1 else ""
            parts += [f"{labels[ph]}{suffix}:", img]
    return parts


def _reasoning(answer: str) -> str:
    return section(answer, "reasoning", until=("result",)) or answer.strip()


def probe_property(
    model: ChatModel,
    variant: str,
    images: PhaseImages,
    name: str,
    action: ProbeAction | None = None,
    *,
    label: str | None = None,
    label_weights: str | None = None,
    corrections: int = DEFAULT_CORRECTIONS,
) -> ProbeResult:
    """Decide the property of object ``name`` from ``images`` (phase → image or images).

    ``action`` defaults to the probing action of the name's dimension. ``label``
    (``image+name`` only) is what a classifier says the object is; without one,
    :func:`~probeplan.llm.labeler.object_label` asks a local ViT (``label_weights``,
    else ``$PROBEPLAN_VIT``), or the object's name stands in.
    """
    if variant not in VARIANTS:
        raise ProbeplanError(f"unknown probing variant {variant!r} (known: {', '.join(VARIANTS)})")
    dim = ObjectName.parse(name).dimension
    action = action or ProbeAction.for_dimension(dim)
    allowed = possible_properties(dim)
    elastic = ELASTIC_PROPERTY[dim]
    common = {"name": name, "property_definitions": property_definitions(),
              "irreversibility": irreversibility_note()}
    chat = Conversation(model, STAGE, corrections=corrections)

    if variant in ("image", "image+name"):
        template = "probe.image" if variant == "image" else "probe.image_name"
        fields = dict(common, choices=quoted_list(allowed))
        before = _labelled(images, ["before"], variant, {"before": "The object"})
        if variant == "image+name":
            label = label or object_label(before[1], name, weights=label_weights)[0]
            fields["label"] = label
        prop = chat.ask([render(template, **fields), *before], lambda t: parse_property(t, allowed))
        return ProbeResult(prop, variant, _reasoning(chat.answers[-1]), tuple(chat.answers), label or "")

    verb = {"action": action.value, "action_ing": _ING[action], "recovery": _RECOVERY[action]}
    if variant == "robot":
        parts = [render("probe.robot", **common, **verb, choices=quoted_list(allowed)),
                 *_labelled(images, PHASES, variant, _PHASE_LABEL)]
        prop = chat.ask(parts, lambda t: parse_property(t, allowed))
        return ProbeResult(prop, variant, _reasoning(chat.answers[-1]), tuple(chat.answers))

    # robot+tree: the decision tree, one question per branch point.
    chat.ask([render("probe.tree.describe", name=name, action_ing=verb["action_ing"]),
              *_labelled(images, PHASES, variant, _PHASE_LABEL)], free_text)
    chat.ask(render("probe.tree.intro", elastic=elastic.value, property_definitions=common["property_definitions"],
                    irreversibility=common["irreversibility"]), free_text)
    first = {"before": "1st image, before", "during": "2nd image, during"}
    deformed = chat.ask([render("probe.tree.deform", name=name, action=action.value,
                                action_ing=verb["action_ing"], elastic=elastic.value),
                         *_labelled(images, ["before", "during"], variant, first)],
                        lambda t: parse_property(t, [Property.RIGID, elastic]))
    reasons = [_reasoning(chat.answers[-1])]
    if deformed is Property.RIGID:
        return ProbeResult(Property.RIGID, variant, reasons[0], tuple(chat.answers))
    second = {"before": "1st image, before the action", "after": "2nd image, after the recovery"}
    prop = chat.ask([render("probe.tree.recover", name=name, recovery=verb["recovery"], elastic=elastic.value),
                     *_labelled(images, ["before", "after"], variant, second)],
                    lambda t: parse_property(t, [elastic, Property.PLASTIC]))
    reasons.append(_reasoning(chat.answers[-1]))
    return ProbeResult(prop, variant, "\n".join(reasons), tuple(chat.answers))
