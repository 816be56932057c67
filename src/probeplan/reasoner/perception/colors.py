"""Colour names from measured pixels, by a named palette kept as data (``data/palette.yaml``)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import cv2
import numpy as np
import yaml

from ...model import ProbeplanError

TRANSPARENT = "transparent"


def to_lab(rgb: np.ndarray) -> np.ndarray:
    """sRGB 0–255 (N × 3) → CIE Lab (N × 3; L 0–100)."""
    a = np.asarray(rgb, np.float32).reshape(-1, 1, 3) / 255.0
    return cv2.cvtColor(a, cv2.COLOR_RGB2LAB).reshape(-1, 3)


@dataclass(frozen=True)
class Palette:
    names: tuple[str, ...]          # one per reference
    references_lab: np.ndarray       # (R, 3)
    lightness_weight: float
    max_table_difference: float      # below this an object counts as transparent

    @classmethod
    def load(cls, path: str | Path | None = None) -> "Palette":
        text = (Path(path).read_text() if path is not None
                else resources.files("probeplan.data").joinpath("palette.yaml").read_text())
        where = str(path or "palette.yaml")
        try:
            data = yaml.safe_load(text)
            names, refs = [], []
            for name, samples in data["colors"].items():
                if not re.fullmatch(r"[a-z]+", str(name)):
                    raise ProbeplanError(f"{where}: colour name {name!r} must be lower-case letters only")
                for s in samples:
                    if len(s) != 3 or not all(0 <= float(c) <= 255 for c in s):
                        raise ProbeplanError(f"{where}: colour {name!r} has a reference that is not 3 values in 0–255: {s!r}")
                    names.append(str(name))
                    refs.append([float(c) for c in s])
            if not refs:
                raise ProbeplanError(f"{where}: no colours")
            return cls(tuple(names), to_lab(np.asarray(refs)), float(data.get("lightness_weight", 0.5)),
                       float(data["transparent"]["max_table_difference"]))
        except ProbeplanError:
            raise
        except (KeyError, TypeError, ValueError, yaml.YAMLError) as e:
            raise ProbeplanError(f"{where}: malformed palette ({type(e).__name__}: {e})") from None

    @property
    def colour_names(self) -> list[str]:
        return sorted(set(self.names)) + [TRANSPARENT]

    def nearest(self, rgb) -> tuple[str, float]:
        """The palette name nearest to one sRGB colour, and its weighted Lab distance."""
        lab = to_lab(np.asarray(rgb, float).reshape(1, 3))[0]
        w = np.array([self.lightness_weight, 1.0, 1.0])
        d = np.linalg.norm((self.references_lab - lab) * w, axis=1)
        i = int(np.argmin(d))
        return self.names[i], float(d[i])

    def classify(self, rgb, table_difference: float) -> str:
        """Name an object's colour: ``transparent`` if it barely differs from the table, else the nearest reference."""
        if table_difference < self.max_table_difference:
            return TRANSPARENT
        return self.nearest(rgb)[0]


@lru_cache
def default_palette() -> Palette:
    return Palette.load()


def representative_colour(pixels: np.ndarray) -> np.ndarray:
    """One sRGB colour for an object's pixels (N × 3 uint8): the median of its better-lit half.

    Side walls and self-shadow darken part of an object; its top faces, lit from
    above, show the colour the object is called by.
    """
    px = np.asarray(pixels, float).reshape(-1, 3)
    if len(px) == 0:
        return np.zeros(3)
    lum = px @ np.array([0.299, 0.587, 0.114])
    keep = lum >= np.percentile(lum, 40)
    return np.median(px[keep], axis=0)
