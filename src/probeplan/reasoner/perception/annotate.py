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
            cv2.rectangle(out, (x0, y0), (x1 - 1, y1 - 1), _BOX_COLOURS[i % len(_BOX_COLOURS)], thick, cv2.LINE_AA)
        sizes = {i: cv2.getTextSize(labels[i], font, fs, 1) for i in present}
        spots = place_labels([boxes[i] for i in present], [(tw + 4, th + base + 3) for (tw, th), base in
                                                            (sizes[i] for i in present)], out.shape[1], out.shape[0])
        for i, (lx, ly, lw, lh) in zip(present, spots):
            col = _BOX_COLOURS[i % len(_BOX_COLOURS)]
            x0, y0, x1, y1 = boxes[i]
            if not (ly + lh == y0 or ly == y1) or not x0 - lw < lx < x1:   # moved away: a leader to its box
                corner = (min(max(lx + lw // 2, x0), x1 - 1), y0 if ly + lh <= y0 else y1 - 1)
                cv2.line(out, corner, (lx + lw // 2, ly + lh if ly + lh <= y0 else ly), col, 1, cv2.LINE_AA)
            (tw, th), base = sizes[i]
            cv2.rectangle(out, (lx, ly), (lx + lw - 1, ly + lh - 1), col, -1)
            cv2.putText(out, labels[i], (lx + 2, ly + th + 1), font, fs, (0, 0, 0), 1, cv2.LINE_AA)
    return out


def _overlap(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def place_labels(boxes: Sequence[tuple[int, int, int, int]], sizes: Sequence[tuple[int, int]], width: int,
                 height: int) -> list[tuple[int, int, int, int]]:
    """Where each box's label goes, as (x, y, w, h): no two labels overlap, and each stays in the image.

    A label sits just above its box, left-aligned, when that is free; else just below it, then right-aligned
    above or below; else it is moved up (then down) in steps of its own height until it finds a free place.
    Labels are placed from the top of the image down, so one above a box is not pushed by those below it.
    """
    placed: dict[int, tuple[int, int, int, int]] = {}
    taken: list[tuple[int, int, int, int]] = []
    for i in sorted(range(len(boxes)), key=lambda k: (boxes[k][1], boxes[k][0])):
        x0, y0, x1, y1 = boxes[i]
        w, h = sizes[i]

        def fit(x: int, y: int, w: int = w, h: int = h) -> tuple[int, int, int, int]:
            return (min(max(0, x), max(0, width - w)), min(max(0, y), max(0, height - h)), w, h)

        wanted = [(x0, y0 - h), (x0, y1), (x1 - w, y0 - h), (x1 - w, y1)]
        for step in range(1, max(2, height // max(1, h))):
            wanted += [(x0, y0 - h - step * h), (x0, y1 + step * h)]
        # places inside the image as wanted first; then those pushed in from an edge
        inside = [fit(x, y) for x, y in wanted if 0 <= y <= height - h]
        candidates = inside + [fit(x, y) for x, y in wanted]
        spot = next((c for c in candidates if not any(_overlap(c, t) for t in taken)), candidates[0])
        placed[i] = spot
        taken.append(spot)
    return [placed[i] for i in range(len(boxes))]


def _pt(p) -> tuple[int, int]:
    return int(round(p[0])), int(round(p[1]))
