"""Colour names from measured pixels, by a named palette kept as data (``data/palette.yaml``)."""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import cv2
import numpy as np
import yaml

from ...model import ProbeplanError
from ...fileio import load_yaml

TRANSPARENT = "transparent"


_lab_tables: threading.Thread | None = None


def prepare() -> None:
    """Start OpenCV's one-off set-up of its Lab conversion on a thread of its own.

    The first Lab conversion of a process fills OpenCV's tables (tens of milliseconds, in C, without
    Python's lock); started early, that overlaps the caller's own work instead of the first naming.
    """
    global _lab_tables
    if _lab_tables is None:
        _lab_tables = threading.Thread(target=cv2.cvtColor, args=(np.zeros((1, 1, 3), np.float32), cv2.COLOR_RGB2LAB),
                                       name="probeplan-lab-tables", daemon=True)
        _lab_tables.start()


def to_lab(rgb: np.ndarray) -> np.ndarray:
    """sRGB 0–255 (N × 3) → CIE Lab (N × 3; L 0–100)."""
    if _lab_tables is not None:
        _lab_tables.join()      # the tables are filled once; never convert while they are being filled
    a = np.asarray(rgb, np.float32).reshape(-1, 1, 3) / 255.0
    return cv2.cvtColor(a, cv2.COLOR_RGB2LAB).reshape(-1, 3)


@dataclass(frozen=True)
class Palette:
    names: tuple[str, ...]          # one per reference
    references_lab: np.ndarray       # (R, 3)
    lightness_weight: float
    table_share: tuple[float, float]  # transparent: the table's share a of I = a·B + b within this …
    max_residual: float               # … with a misfit at most this

    @classmethod
    def load(cls, path: str | Path | None = None) -> "Palette":
        text = (Path(path).read_text() if path is not None
                else resources.files("probeplan.data").joinpath("palette.yaml").read_text())
        where = str(path or "palette.yaml")
        try:
            data = load_yaml(text)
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
            t = data["transparent"]
            return cls(tuple(names), to_lab(np.asarray(refs)), float(data.get("lightness_weight", 0.5)),
                       (float(t["min_table_share"]), float(t["max_table_share"])), float(t["max_residual"]))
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

    def is_transparent(self, blend: "Blend") -> bool:
        lo, hi = self.table_share
        return lo <= blend.table_share <= hi and blend.residual <= self.max_residual and blend.tint >= 0

    def classify(self, rgb, blend: "Blend") -> str:
        """Name an object's colour: ``transparent`` if the table shows through it, else the nearest reference."""
        if self.is_transparent(blend):
            return TRANSPARENT
        return self.nearest(rgb)[0]


@lru_cache
def default_palette() -> Palette:
    return Palette.load()


@dataclass(frozen=True)
class Blend:
    """How well an object's pixels I are the table pixels B behind them through a neutral tint: I ≈ a·B + b."""

    table_share: float   # a
    tint: float          # b, 0–255
    residual: float      # RMS misfit (of the best-fitting pixels) / RMS of I − B

    def to_dict(self) -> dict:
        return {"table_share": round(self.table_share, 4), "tint": round(self.tint, 2), "residual": round(self.residual, 4)}


def table_blend(pixels: np.ndarray, table: np.ndarray, keep: float = 0.7) -> Blend:
    """Fit I ≈ a·B + b over an object's pixels, on the ``keep`` share of pixels that fit best.

    The trimming lets a shadow cast across part of a clear film, or a glint, leave the fit
    alone; an opaque colour misfits everywhere, so trimming does not hide it.
    """
    I = np.asarray(pixels, float).reshape(-1, 3)
    B = np.asarray(table, float).reshape(-1, 3)
    if len(I) == 0:
        return Blend(0.0, 0.0, 1.0)
    idx = np.arange(len(I))
    for _ in range(3):
        X = np.column_stack([B[idx].ravel(), np.ones(3 * len(idx))])
        (a, b), *_ = np.linalg.lstsq(X, I[idx].ravel(), rcond=None)
        misfit = np.linalg.norm(I - (a * B + b), axis=1)
        idx = np.argsort(misfit, kind="stable")[:max(1, int(keep * len(I)))]
    change = np.sqrt(np.mean((I - B) ** 2))
    return Blend(float(a), float(b), float(np.sqrt(np.mean(misfit[idx] ** 2) / 3) / max(change, 1e-6)))


def representative_colour(pixels: np.ndarray, table: np.ndarray, interior: np.ndarray) -> np.ndarray:
    """One sRGB colour for an object's pixels (N × 3 uint8; ``table``: the empty table at them).

    Away from its outline, the best-lit quarter: walls, slopes and self-shadow
    darken much of an object, and the faces turned to the light show the colour
    it is called by. A thin thing has no inside; there its pixels least mixed with
    the table at its edges are used.
    """
    px = np.asarray(pixels, float).reshape(-1, 3)
    if len(px) == 0:
        return np.zeros(3)
    interior = np.asarray(interior, bool).ravel()
    if interior.sum() >= 20:
        px = px[interior]
        lum = px @ np.array([0.299, 0.587, 0.114])
        return np.median(px[lum >= np.percentile(lum, 75)], axis=0)
    change = np.linalg.norm(px - np.asarray(table, float).reshape(-1, 3), axis=1)
    return np.median(px[change >= np.percentile(change, 50)], axis=0)
