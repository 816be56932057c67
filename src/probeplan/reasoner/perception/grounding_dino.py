"""Grounding DINO: open-vocabulary boxes from a text prompt, loaded from weights the user keeps locally.

The model is optional (extra ``vision``: ``transformers`` and ``torch``) and is
never downloaded: :func:`load` reads a directory written by ``save_pretrained``
(a model and its processor), named by the caller or by ``$PROBEPLAN_GDINO``.
The prompt is made of generic object words (``"object ."``) because perception
must find objects no one named in advance; what each one is comes later, from
measurements.

:func:`decode` turns the model's raw output into boxes in pixel coordinates: the
processor's own post-processing (sigmoid scores, centre → corner boxes scaled to
the image), then clipping to the image, dropping degenerate boxes, sorting by
score and a greedy non-maximum suppression, because the model often proposes
the same object from several queries.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ...local_models import check_model_dir, load_pretrained
from ...model import ProbeplanError

ENV_VAR = "PROBEPLAN_GDINO"
MODEL_TYPE = "grounding-dino"

Box = tuple[int, int, int, int]   # x0, y0, x1, y1 in pixels (x1, y1 exclusive), as perception uses


@dataclass(frozen=True)
class GroundingDinoParams:
    """What to ask the model for and which of its answers to keep."""

    words: tuple[str, ...] = ("object",)   # the prompt's phrases: generic, so that nothing is assumed
    box_threshold: float = 0.30            # keep a box whose best phrase score is above this
    text_threshold: float = 0.25           # a phrase token counts towards a box's label above this
    nms_iou: float = 0.50                  # of two boxes overlapping more than this, the weaker goes
    max_boxes: int = 50
    min_box_px: float = 2.0                # narrower or lower boxes (after clipping) are not objects

    def __post_init__(self) -> None:
        if not self.words or any(not w.strip() or "." in w for w in self.words):
            raise ProbeplanError(f"prompt words must be non-empty and contain no '.', got {list(self.words)}")
        for name in ("box_threshold", "text_threshold"):
            value = getattr(self, name)
            if not 0.0 <= value < 1.0:
                raise ProbeplanError(f"{name.replace('_', ' ')} must be in [0, 1), got {value}")
        if not 0.0 < self.nms_iou <= 1.0:
            raise ProbeplanError(f"NMS IoU must be in (0, 1], got {self.nms_iou}")
        if self.max_boxes < 1:
            raise ProbeplanError(f"max boxes must be at least 1, got {self.max_boxes}")

    @property
    def prompt(self) -> str:
        """The text Grounding DINO expects: lower-case phrases, each ended by a full stop."""
        return " ".join(f"{w.strip().lower()} ." for w in self.words)


@dataclass(frozen=True)
class BoxDetection:
    """One box the model found: continuous pixel corners (the image spans [0, W] × [0, H])."""

    x0: float
    y0: float
    x1: float
    y1: float
    score: float
    label: str

    @property
    def pixel_box(self) -> Box:
        """The smallest whole-pixel box covering it, in perception's (exclusive) convention.

        Corners within a thousandth of a pixel of a pixel edge are on it: the model's boxes are
        float32 fractions of the image size, and 0.3 × 100 must stay 30, not become 31.
        """
        eps = 1e-3
        return (math.floor(self.x0 + eps), math.floor(self.y0 + eps), math.ceil(self.x1 - eps), math.ceil(self.y1 - eps))

    @property
    def area(self) -> float:
        return max(0.0, self.x1 - self.x0) * max(0.0, self.y1 - self.y0)

    def iou(self, other: "BoxDetection") -> float:
        w = min(self.x1, other.x1) - max(self.x0, other.x0)
        h = min(self.y1, other.y1) - max(self.y0, other.y0)
        inter = max(0.0, w) * max(0.0, h)
        union = self.area + other.area - inter
        return inter / union if union > 0 else 0.0

    def to_dict(self) -> dict:
        return {"box": [round(v, 2) for v in (self.x0, self.y0, self.x1, self.y1)],
                "pixel_box": list(self.pixel_box), "score": round(self.score, 4), "label": self.label}


def weights_dir(weights: str | os.PathLike | None) -> Path:
    """The weights directory: ``weights`` if given, else ``$PROBEPLAN_GDINO``; checked to hold a Grounding DINO."""
    value = weights if weights not in (None, "") else os.environ.get(ENV_VAR)
    if not value:
        raise ProbeplanError(f"the grounding-dino detector needs local weights: give --detector-weights DIR "
                             f"or set {ENV_VAR}")
    return check_model_dir(Path(value), MODEL_TYPE, "Grounding DINO")


@lru_cache(maxsize=2)
def _load(path: str) -> tuple[Any, Any]:
    return load_pretrained(path, "GroundingDinoForObjectDetection", "GroundingDinoProcessor",
                           "the grounding-dino detector", "Grounding DINO")


def load(weights: str | os.PathLike | None = None) -> tuple[Any, Any]:
    """(model, processor) from the local directory (see :func:`weights_dir`); loaded once per directory."""
    return _load(str(weights_dir(weights)))


def _clean_label(text: str, special: list[str]) -> str:
    for token in special:
        text = text.replace(token, " ")
    return " ".join(text.replace(" .", ".").strip(" .").split())


def decode(processor: Any, outputs: Any, input_ids: Any, image_size: tuple[int, int],
           params: GroundingDinoParams = GroundingDinoParams()) -> list[BoxDetection]:
    """Boxes in pixels of an ``image_size`` = (height, width) image, best first (see the module docstring)."""
    h, w = image_size
    result = processor.post_process_grounded_object_detection(
        outputs, input_ids, threshold=params.box_threshold, text_threshold=params.text_threshold,
        target_sizes=[(h, w)])[0]
    boxes = result["boxes"].detach().cpu().numpy().astype(float).reshape(-1, 4)
    scores = result["scores"].detach().cpu().numpy().astype(float).reshape(-1)
    labels = list(result["text_labels"])
    special = list(getattr(processor.tokenizer, "all_special_tokens", []))
    found = []
    for (x0, y0, x1, y1), score, label in zip(boxes, scores, labels):
        x0, x1 = float(np.clip(x0, 0, w)), float(np.clip(x1, 0, w))
        y0, y1 = float(np.clip(y0, 0, h)), float(np.clip(y1, 0, h))
        if x1 - x0 < params.min_box_px or y1 - y0 < params.min_box_px:
            continue
        found.append(BoxDetection(x0, y0, x1, y1, float(score), _clean_label(str(label), special)))
    found.sort(key=lambda b: -b.score)
    kept: list[BoxDetection] = []
    for b in found:
        if all(b.iou(k) <= params.nms_iou for k in kept):
            kept.append(b)
        if len(kept) == params.max_boxes:
            break
    return kept


class GroundingDino:
    """A loaded Grounding DINO that finds object boxes in one image at a time."""

    def __init__(self, weights: str | os.PathLike | None = None,
                 params: GroundingDinoParams = GroundingDinoParams()) -> None:
        self.path = weights_dir(weights)
        self.params = params
        self.model, self.processor = _load(str(self.path))

    def find(self, image: np.ndarray) -> list[BoxDetection]:
        """The boxes in ``image`` (H × W × 3 uint8), best first."""
        import torch
        from PIL import Image

        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ProbeplanError(f"Grounding DINO needs an H × W × 3 uint8 image, got {image.shape} {image.dtype}")
        inputs = self.processor(images=Image.fromarray(image), text=self.params.prompt, return_tensors="pt")
        with torch.inference_mode():
            outputs = self.model(**inputs)
        return decode(self.processor, outputs, inputs["input_ids"], image.shape[:2], self.params)
