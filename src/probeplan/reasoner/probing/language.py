"""Probers that ask a language model, in the paper's four variants (Sec. 4.1.2 and 5.2).

``image`` and ``image+name`` judge from the picture taken before the action;
``robot`` and ``robot+tree`` see the before, during and after images of the
robot's action. The conversation itself (prompts, parsing, corrections) is
:func:`probeplan.llm.stages.probe_property`; this module adapts it to the
:class:`~.base.Prober` interface.
"""

from __future__ import annotations

from typing import Sequence

from ...lab.base import ProbeRecord
from ...model import ProbeplanError
from .base import ProbeDecision, Prober

#: The variants, as prober names.
LLM_VARIANTS = ("image", "image+name", "robot", "robot+tree")


class LanguageModelProber(Prober):
    """Asks ``model`` for the property, showing it the probe's images from ``views``.

    The paper showed its model one side camera; ``views`` may add the top view.
    """

    def __init__(self, variant: str, model, views: Sequence[str] = ("side",), vit_weights=None) -> None:
        if variant not in LLM_VARIANTS:
            raise ProbeplanError(f"unknown probing variant {variant!r} (known: {', '.join(LLM_VARIANTS)})")
        if model is None:
            raise ProbeplanError(f"--probing {variant} needs a language model: give --llm openai:MODEL, "
                                 "record:FILE or replay:FILE")
        self.name = variant
        self.needs_action = variant in ("robot", "robot+tree")
        self.model = model
        self.views = tuple(views)
        self.vit_weights = vit_weights    # image+name: a local ViT labels the object (None: $PROBEPLAN_VIT or its name)

    def decide(self, record: ProbeRecord, name: str) -> ProbeDecision:
        from ...llm.stages import images_of, probe_property

        result = probe_property(self.model, self.name, images_of(record, self.views), name, record.action,
                                label_weights=self.vit_weights)
        evidence = {
            "method": self.name,
            "backend": getattr(self.model, "spec", ""),
            "views": list(self.views),
            "reasoning": result.reasoning,
            "answers": list(result.answers),
        }
        if result.label:
            evidence["label"] = result.label
        return ProbeDecision(result.property, evidence, self.name)


def image(model=None, views: Sequence[str] = ("side",), vit_weights=None) -> LanguageModelProber:
    """The ``image`` prober: the model sees the probe's captures only."""
    return LanguageModelProber("image", model, views, vit_weights)


def image_and_name(model=None, views: Sequence[str] = ("side",), vit_weights=None) -> LanguageModelProber:
    """The ``image+name`` prober: the captures and the object's name."""
    return LanguageModelProber("image+name", model, views, vit_weights)


def robot(model=None, views: Sequence[str] = ("side",), vit_weights=None) -> LanguageModelProber:
    """The ``robot`` prober: the captures of the robot's action, before, during and after."""
    return LanguageModelProber("robot", model, views, vit_weights)


def robot_and_tree(model=None, views: Sequence[str] = ("side",), vit_weights=None) -> LanguageModelProber:
    """The ``robot+tree`` prober: the robot's captures, reasoned through the decision tree."""
    return LanguageModelProber("robot+tree", model, views, vit_weights)
