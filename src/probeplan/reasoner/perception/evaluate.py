"""Scoring perception against a scene's ground truth (for benchmarks and tests, never for the reasoner).

Detection succeeds when every true object is found and nothing else is (paper
Sec. 5.1: no missed object, no hallucination). Naming is scored as the paper
does, on dimension and shape only; colour is scored separately.

Found objects are matched to true ones by table position when the caller knows
where each true object lies (the lab does), which is exact; otherwise by the
best agreement of names, which can only flatter the result and is meant for
scenes whose layout is unknown.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from itertools import permutations
from typing import Iterable, Sequence

import numpy as np

from ...model import ObjectName
from .detect import DetectedObject


@dataclass(frozen=True)
class ObjectScore:
    key: str                  # the caller's identity of the true object (e.g. its spec name)
    truth: str                # its true name (base form)
    predicted: str | None     # the name perception gave the matched object; None when missed
    naming_ok: bool           # dimension and shape agree
    colour_ok: bool
    distance: float | None    # metres between true and found positions, when positions are known


@dataclass(frozen=True)
class SceneScore:
    objects: tuple[ObjectScore, ...]
    missed: int
    phantoms: int             # found objects matched to no true object

    @property
    def detection_ok(self) -> bool:
        return self.missed == 0 and self.phantoms == 0

    def to_dict(self) -> dict:
        return {"detection_ok": self.detection_ok, "missed": self.missed, "phantoms": self.phantoms,
                "objects": [asdict(o) for o in self.objects]}


def _agreement(truth: str, found: str) -> tuple[bool, bool]:
    t, f = ObjectName.parse(truth), ObjectName.parse(found)
    return (t.dimension == f.dimension and t.shape == f.shape), t.color == f.color


def _match_by_position(truth_xy: np.ndarray, found_xy: np.ndarray, max_distance: float) -> dict[int, int]:
    """Greedy nearest pairs under ``max_distance`` (objects on a table are centimetres apart, so greedy is exact)."""
    pairs = sorted((float(np.linalg.norm(truth_xy[i] - found_xy[j])), i, j)
                   for i in range(len(truth_xy)) for j in range(len(found_xy)))
    used_t, used_f, out = set(), set(), {}
    for d, i, j in pairs:
        if d > max_distance or i in used_t or j in used_f:
            continue
        out[i] = j
        used_t.add(i)
        used_f.add(j)
    return out


def _match_by_names(truth: Sequence[str], found: Sequence[str]) -> dict[int, int]:
    def value(i, j):
        naming, colour = _agreement(truth[i], found[j])
        return 2 * naming + colour

    n, m = len(truth), len(found)
    if min(n, m) == 0:
        return {}
    if max(n, m) <= 8:
        best, best_map = -1, {}
        if n <= m:
            for perm in permutations(range(m), n):
                v = sum(value(i, perm[i]) for i in range(n))
                if v > best:
                    best, best_map = v, {i: perm[i] for i in range(n)}
        else:
            for perm in permutations(range(n), m):
                v = sum(value(perm[j], j) for j in range(m))
                if v > best:
                    best, best_map = v, {perm[j]: j for j in range(m)}
        return best_map
    out, used = {}, set()
    for i in range(n):
        cands = [(value(i, j), -j) for j in range(m) if j not in used]
        if cands:
            j = -max(cands)[1]
            out[i] = j
            used.add(j)
    return out


def score_scene(found: Iterable[DetectedObject], truth_names: Sequence[str], *,
                truth_positions: Sequence[tuple[float, float]] | None = None,
                keys: Sequence[str] | None = None, max_distance: float = 0.05) -> SceneScore:
    """Score one scene: ``truth_names[i]`` (and ``truth_positions[i]``, world x, y) describe true object i."""
    found = list(found)
    truth = [ObjectName.parse(n).base for n in truth_names]
    keys = list(keys) if keys is not None else list(truth)
    if len(keys) != len(truth) or (truth_positions is not None and len(truth_positions) != len(truth)):
        raise ValueError("truth_names, truth_positions and keys must have the same length")
    if truth_positions is not None:
        match = _match_by_position(np.asarray(truth_positions, float).reshape(-1, 2),
                                   np.asarray([o.position for o in found], float).reshape(-1, 2), max_distance)
    else:
        match = _match_by_names(truth, [o.name for o in found])
    scores = []
    for i, t in enumerate(truth):
        if i not in match:
            scores.append(ObjectScore(keys[i], t, None, False, False, None))
            continue
        o = found[match[i]]
        naming, colour = _agreement(t, o.name)
        dist = (float(np.linalg.norm(np.subtract(truth_positions[i], o.position)))
                if truth_positions is not None else None)
        scores.append(ObjectScore(keys[i], t, o.name, naming, colour, dist))
    return SceneScore(tuple(scores), missed=len(truth) - len(match), phantoms=len(found) - len(match))


def summarise(scores: Iterable[SceneScore]) -> dict:
    """Rates over many scenes: detection per scene, naming and colour per true object and per key."""
    scores = list(scores)
    per_key: dict[str, list[ObjectScore]] = {}
    for s in scores:
        for o in s.objects:
            per_key.setdefault(o.key, []).append(o)
    objs = [o for s in scores for o in s.objects]

    def rate(xs: list[bool]) -> float:
        return float(np.mean(xs)) if xs else float("nan")

    return {
        "scenes": len(scores),
        "objects": len(objs),
        "detection_rate": rate([s.detection_ok for s in scores]),
        "missed": sum(s.missed for s in scores),
        "phantoms": sum(s.phantoms for s in scores),
        "naming_rate": rate([o.naming_ok for o in objs]),
        "colour_rate": rate([o.colour_ok for o in objs]),
        "by_key": {k: {"n": len(v), "naming_rate": rate([o.naming_ok for o in v]),
                       "colour_rate": rate([o.colour_ok for o in v]),
                       "names": sorted({o.predicted or "(missed)" for o in v})}
                   for k, v in sorted(per_key.items())},
    }


def evaluate_in_lab(lab, scenes: Iterable[tuple], truth: dict[str, str], *, max_distance: float = 0.05) -> dict:
    """Lay out each (scene, seed) in ``lab``, perceive it, and score it against ``truth``.

    ``lab`` must report where it laid each object (``lab.layout()`` → items with ``spec`` and
    ``position``, as the simulator does); ``truth`` maps a spec name (a path's file stem) to the
    object's true name. Returns :func:`summarise` of all scenes, keyed by spec.
    """
    from pathlib import Path

    from .perceive import perceive

    scores = []
    for scene, seed in scenes:
        lab.setup(scene, seed=seed)
        found = perceive(lab.capture(), lab.capture_background()).objects
        layout = list(lab.layout())
        keys = [Path(o.spec).stem for o in layout]
        scores.append(score_scene(found, [truth[k] for k in keys], truth_positions=[o.position for o in layout],
                                  keys=keys, max_distance=max_distance))
    return summarise(scores)
