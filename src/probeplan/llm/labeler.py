"""The object label of the ``image+name`` probing variant.

The paper labelled the object with a pretrained Vision Transformer. We do the
same when ``transformers`` is installed (extra ``vision``) and ViT weights sit
in a local directory named by ``PROBEPLAN_VIT_MODEL``; nothing is downloaded.
Otherwise the object's own ``color_dimension_shape`` name stands in.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from .chat import ImageLike, to_png

ENV_VAR = "PROBEPLAN_VIT_MODEL"


@lru_cache(maxsize=2)
def _classifier(model_dir: str):
    from transformers import pipeline

    return pipeline("image-classification", model=model_dir, local_files_only=True)


def vit_model_dir() -> Path | None:
    """The local ViT weights directory, when one is configured and present."""
    value = os.environ.get(ENV_VAR)
    if not value or not Path(value).is_dir():
        return None
    return Path(value)


def object_label(image: ImageLike, name: str) -> tuple[str, str]:
    """(label, source): the classifier's top label and ``"vit"``, or ``name`` and ``"name"``."""
    model_dir = vit_model_dir()
    if model_dir is None:
        return name, "name"
    try:
        classify = _classifier(str(model_dir))
    except ImportError:
        return name, "name"
    import io

    from PIL import Image

    pil = Image.open(io.BytesIO(to_png(image).data)).convert("RGB")
    results = classify(pil)
    if not results:
        return name, "name"
    # ImageNet labels list synonyms ("cable, wire"): the first is the plainest.
    return str(results[0]["label"]).split(",")[0].strip() or name, "vit"
