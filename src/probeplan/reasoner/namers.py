"""Namers: give every detected object its ``color_dimension_shape`` name.

Perception finds the objects and measures them; a :class:`Namer` decides what
each one is called. ``offline`` keeps perception's own names (measured colour,
dimension and shape); ``llm`` asks a language model with the annotated views,
as in paper Sec. 4.1.1. Both return the objects in the order they should be
probed, each name tied to the detection it belongs to, so the robot knows
where to act.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

from ..model import ObjectName, ProbeplanError, disambiguate
from ..registry import Registry
from .perception import DetectedObject, Perception, parse_variant


@dataclass
class NamedObject:
    """A detected object and the name the namer gave it."""

    name: str
    detection: DetectedObject


class Namer(abc.ABC):
    """Names the objects perception found."""

    name: str = "namer"

    @abc.abstractmethod
    def name_objects(self, perception: Perception) -> list[NamedObject]:
        """One entry per detection, in the order the objects are to be handled."""

    def details(self) -> dict:
        """What the namer wants recorded about its last call (JSON-able), for the run's report."""
        return {}


#: Namers by name: ``namers.create("offline")``, ``namers.create("llm", model=chat_model)``.
namers: Registry[Namer] = Registry("namer")


@namers.register("offline")
class OfflineNamer(Namer):
    """Perception's measured names, left to right in the top view."""

    name = "offline"

    def name_objects(self, perception: Perception) -> list[NamedObject]:
        return [NamedObject(o.name, o) for o in perception.objects]


#: What :func:`probeplan.llm.stages.name_objects` is told is drawn on each annotation variant.
_OVERLAYS = {"none": frozenset(), "bb": frozenset({"boxes"}), "graph": frozenset({"graph"}),
             "bb+graph": frozenset({"boxes", "graph"})}


#: What the language-model namer does with a name that disagrees with the measured one.
PREFER = ("measured", "model")


@namers.register("llm")
class LLMNamer(Namer):
    """A language model names the objects from the annotated and the plain views.

    The model answers with a list of names, not with box numbers, so each name
    is tied to the detection whose measured colour, dimension and shape agree
    with it best (see :func:`match_names`).

    Every disagreement with the measurement is a warning. With ``prefer="measured"``
    (the run's default) a name whose dimension or shape contradicts the
    measurement is replaced by the measured name, since the robot's probing
    action and the knowledge-base key follow from it; a name that differs only in
    colour is kept (colour words are the model's vocabulary). With
    ``prefer="model"`` (the naming benchmark) the model's names are kept as given.
    """

    name = "llm"

    def __init__(self, model=None, variant: str = "bb+graph", prefer: str = "measured") -> None:
        if model is None:
            raise ProbeplanError("--naming llm needs a language model: give --llm openai:MODEL, record:FILE "
                                 "or replay:FILE")
        if prefer not in PREFER:
            raise ProbeplanError(f"unknown naming preference {prefer!r} (known: {', '.join(PREFER)})")
        self.model = model
        self.variant = parse_variant(variant)
        self.prefer = prefer
        self._details: dict = {}

    def name_objects(self, perception: Perception) -> list[NamedObject]:
        from ..llm.stages import name_objects

        detections = perception.objects
        names = name_objects(self.model, perception.annotated(self.variant), perception.views.images,
                             overlays=_OVERLAYS[self.variant], expected_count=len(detections))
        order = match_names(names, detections)
        used, warnings = self._reconcile(names, [detections[j] for j in order])
        self._details = {
            "variant": self.variant,
            "answer": list(names),
            "matched": [{"name": u, "model_name": n, "detection": detections[j].index,
                         "perception_name": detections[j].name}
                        for n, u, j in zip(names, used, order)],
            "warnings": warnings,
        }
        return [NamedObject(u, detections[j]) for u, j in zip(used, order)]

    def _reconcile(self, names: list[str], detections: list[DetectedObject]) -> tuple[list[str], list[str]]:
        """The names to use and a warning per name that disagrees with its detection's measured name."""
        chosen, warnings = [], []
        for name, det in zip(names, detections):
            n, measured = ObjectName.parse(name), ObjectName.parse(det.name)
            pairs = (("dimension", n.dimension.value, measured.dimension.value), ("shape", n.shape, measured.shape),
                     ("colour", n.color, measured.color))
            differs = [(what, a, b) for what, a, b in pairs if a != b]
            if not differs:
                chosen.append(n.base)
                continue
            replace = self.prefer == "measured" and any(w in ("dimension", "shape") for w, _, _ in differs)
            chosen.append(measured.base if replace else n.base)
            what = ", ".join(f"{w} {a} vs {b}" for w, a, b in differs)
            warnings.append(f"naming: the model called detection {det.index} {name}, but the robot measured "
                            f"{measured.base} ({what}); "
                            + (f"the run uses {measured.base}" if replace else f"the run keeps {n.base}"))
        return disambiguate(chosen), warnings

    def details(self) -> dict:
        return dict(self._details)


def _disagreement(name: str, detection: DetectedObject) -> int:
    """How badly a name fits a detection: a wrong dimension counts most, then shape, then colour."""
    n = ObjectName.parse(name)
    return 4 * (n.dimension != detection.dimension) + 2 * (n.shape != detection.shape) + (n.color != detection.color)


def match_names(names: list[str], detections: list[DetectedObject]) -> list[int]:
    """For each name, the index of its detection: the one-to-one matching of least total disagreement.

    Among equally good matchings the one that keeps the names' order along the
    detections' order wins, since a model usually lists objects as it sees them
    from left to right. Exact over all matchings (a dynamic programme over
    subsets), which is quick for the handful of objects on a table.
    """
    n = len(names)
    if n != len(detections):
        raise ProbeplanError(f"naming gave {n} name(s) for {len(detections)} detected object(s)")
    if n == 0:
        return []
    if n > 16:
        raise ProbeplanError(f"too many objects ({n}) to match names to detections (at most 16)")
    # Cost: disagreement first, then (as a tie-break far smaller than one unit) distance from the same position.
    tie = 1.0 / (n * n + 1)
    cost = [[_disagreement(names[i], detections[j]) + tie * abs(i - j) / n for j in range(n)] for i in range(n)]
    full = (1 << n) - 1
    best: dict[int, tuple[float, list[int]]] = {0: (0.0, [])}
    # Names are assigned in order; the state is the set of detections used so far.
    for i in range(n):
        step: dict[int, tuple[float, list[int]]] = {}
        for used, (total, picks) in best.items():
            for j in range(n):
                if used & (1 << j):
                    continue
                key, value = used | (1 << j), total + cost[i][j]
                if key not in step or value < step[key][0]:
                    step[key] = (value, picks + [j])
        best = step
    return best[full][1]
