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
from .base import ProbeDecision, Prober, probers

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


def _factory(variant: str):
    def create(model=None, views: Sequence[str] = ("side",), vit_weights=None) -> LanguageModelProber:
        return LanguageModelProber(variant, model, views, vit_weights)

    create.__doc__ = f"The {variant!r} language-model prober."
    return create


for _variant in LLM_VARIANTS:
    probers.register(_variant)(_factory(_variant))
