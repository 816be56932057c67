"""The object label of the ``image+name`` probing variant.

The paper labelled the object with a pretrained Vision Transformer. We do the
same when ViT weights sit in a local directory (written by ``save_pretrained``:
``config.json`` with its ``id2label``, the weights and the image processor),
named by the caller or by ``$PROBEPLAN_VIT`` (``$PROBEPLAN_VIT_MODEL`` is read
too); ``transformers`` and ``torch`` come with the extra ``vision``. Nothing is
downloaded. With no weights configured, the object's own
``color_dimension_shape`` name stands in. Weights that are configured but
missing or not a ViT are an error, never a silent fallback: the user asked for
the classifier.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..local_models import check_model_dir, load_pretrained
from .chat import ImageLike, to_png

ENV_VAR = "PROBEPLAN_VIT"
ENV_VARS = (ENV_VAR, "PROBEPLAN_VIT_MODEL")
MODEL_TYPE = "vit"


def configured_weights(weights: str | os.PathLike | None = None) -> Path | None:
    """The ViT weights directory asked for (``weights``, else the environment), or None; not yet checked."""
    if weights not in (None, ""):
        return Path(weights)
    for var in ENV_VARS:
        if os.environ.get(var):
            return Path(os.environ[var])
    return None


@dataclass(frozen=True)
class ClassLabel:
    label: str
    score: float


class VitLabeller:
    """A local ``ViTForImageClassification`` and its image processor; labels are its class names."""

    def __init__(self, weights: str | os.PathLike) -> None:
        self.path = check_model_dir(Path(weights), MODEL_TYPE, "ViT")
        self.model, self.processor = _load(str(self.path))

    def classify(self, image: ImageLike, top: int = 5) -> list[ClassLabel]:
        """The ``top`` most likely classes of ``image``, most likely first."""
        import torch
        from PIL import Image

        pil = Image.open(io.BytesIO(to_png(image).data)).convert("RGB")
        inputs = self.processor(images=pil, return_tensors="pt")
        with torch.inference_mode():
            logits = self.model(**inputs).logits[0]
        probs = torch.softmax(logits.float(), dim=-1)
        k = max(1, min(top, probs.numel()))
        scores, ids = torch.topk(probs, k)
        names = self.model.config.id2label
        return [ClassLabel(_plain(names.get(int(i), str(int(i)))), float(s)) for s, i in zip(scores, ids)]

    def label(self, image: ImageLike) -> str:
        """The top-1 class name."""
        return self.classify(image, top=1)[0].label


def _plain(label: str) -> str:
    # ImageNet labels list synonyms ("cable, wire"): the first is the plainest.
    return str(label).split(",")[0].strip() or str(label)


@lru_cache(maxsize=2)
def _load(path: str) -> tuple[Any, Any]:
    return load_pretrained(path, "ViTForImageClassification", "AutoImageProcessor", "the ViT labeller", "the ViT")


def load_labeller(weights: str | os.PathLike | None = None) -> VitLabeller | None:
    """The configured labeller (see :func:`configured_weights`), or None when none is configured."""
    path = configured_weights(weights)
    return VitLabeller(path) if path is not None else None


def object_label(image: ImageLike, name: str, weights: str | os.PathLike | None = None) -> tuple[str, str]:
    """(label, source): the ViT's top-1 class and ``"vit"``, or ``name`` and ``"name"`` with no ViT configured."""
    labeller = load_labeller(weights)
    if labeller is None:
        return name, "name"
    return labeller.label(image) or name, "vit"
