"""Annotated views for the language-model stages and the benchmark (paper Figs. 3 and 6).

Four variants: ``none`` (the raw images), ``bb`` (a labelled box around each
object), ``graph`` (a topological graph: each box centre joined to its three
nearest neighbours, drawn in white) and ``bb+graph`` (both). The same object
has the same label and box colour in both views, which is what lets a reader
match objects across views.
"""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from ...model import ProbeplanError

VARIANTS = ("none", "bb", "graph", "bb+graph")
NEIGHBOURS = 3

# Box colours (RGB), chosen to stand out on a table and from each other.
_BOX_COLOURS = [(255, 64, 64), (64, 160, 255), (255, 200, 0), (200, 80, 255), (0, 220, 120),
                (255, 128, 0), (0, 230, 230), (255, 0, 160), (160, 255, 0), (128, 128, 255)]


def parse_variant(text: str) -> str:
    key = text.strip().lower().replace(" ", "").replace("_", "+").replace("-", "+")
    key = {"bbgraph": "bb+graph", "graph+bb": "bb+graph", "raw": "none"}.get(key, key)
    if key not in VARIANTS:
        raise ProbeplanError(f"unknown annotation {text!r} (expected one of: {', '.join(VARIANTS)})")
    return key


def knn_edges(points: Sequence[tuple[float, float]], k: int = NEIGHBOURS) -> list[tuple[int, int]]:
    """Undirected edges joining each point to its ``k`` nearest others (each edge once, i < j)."""
    pts = np.asarray(points, float).reshape(-1, 2)
    edges: set[tuple[int, int]] = set()
    for i in range(len(pts)):
        d = np.linalg.norm(pts - pts[i], axis=1)
        d[i] = np.inf
        for j in np.argsort(d, kind="stable")[:min(k, len(pts) - 1)]:
            edges.add((min(i, int(j)), max(i, int(j))))
    return sorted(edges)


def draw(image: np.ndarray, boxes: Sequence[tuple[int, int, int, int] | None], labels: Sequence[str],
         variant: str) -> np.ndarray:
    """One annotated copy of ``image`` (RGB uint8); ``boxes[i]`` None means object i is not in this view."""
    variant = parse_variant(variant)
    out = np.ascontiguousarray(image.copy())
    if variant == "none":
        return out
    present = [i for i, b in enumerate(boxes) if b is not None]
    centres = {i: ((boxes[i][0] + boxes[i][2]) / 2, (boxes[i][1] + boxes[i][3]) / 2) for i in present}
    scale = max(out.shape[:2]) / 640
    thick = max(1, int(round(2 * scale)))
    if "graph" in variant and len(present) > 1:
        for a, b in knn_edges([centres[i] for i in present]):
            p, q = centres[present[a]], centres[present[b]]
            cv2.line(out, _pt(p), _pt(q), (255, 255, 255), thick, cv2.LINE_AA)
        for i in present:
            cv2.circle(out, _pt(centres[i]), thick + 2, (255, 255, 255), -1, cv2.LINE_AA)
    if "bb" in variant:
        font, fs = cv2.FONT_HERSHEY_SIMPLEX, 0.5 * scale
        for i in present:
            x0, y0, x1, y1 = boxes[i]
            col = _BOX_COLOURS[i % len(_BOX_COLOURS)]
            cv2.rectangle(out, (x0, y0), (x1 - 1, y1 - 1), col, thick, cv2.LINE_AA)
            text = labels[i]
            (tw, th), base = cv2.getTextSize(text, font, fs, 1)
            ty = y0 - 3 if y0 - th - 4 >= 0 else y1 + th + 3
            cv2.rectangle(out, (x0, ty - th - 2), (x0 + tw + 4, ty + base - 1), col, -1)
            cv2.putText(out, text, (x0 + 2, ty - 1), font, fs, (0, 0, 0), 1, cv2.LINE_AA)
    return out


def _pt(p) -> tuple[int, int]:
    return int(round(p[0])), int(round(p[1]))
