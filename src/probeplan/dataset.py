"""The paper's data set, bundled as data files: its 14 objects, the look-alikes and its 38 instances.

Ground-truth labels are kept in a separate file and read only by :func:`ground_truth`,
which scoring code calls; the reasoner never does.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Iterable

import yaml

from .model import DEFAULT_INSTRUCTION, ProbeplanError, Property, SceneObject, Task, disambiguate


def _load(name: str) -> dict:
    # libyaml's parser where PyYAML has it, as probeplan.fileio.load_yaml does (same values, faster)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(resources.files("probeplan.data.paper").joinpath(name).read_text(), Loader=loader)


@dataclass(frozen=True)
class PaperObject:
    index: str          # "1" … "14", or "A", "B", "C" for the look-alikes
    name: str           # color_dimension_shape, as the paper names it
    spec: str           # the lab's spec file for it
    description: str


@lru_cache
def _objects_file() -> dict[str, tuple[PaperObject, ...]]:
    """objects.yaml, read once: its ``objects`` and ``lookalikes`` lists."""
    data = _load("objects.yaml")
    return {key: tuple(PaperObject(str(o["index"]), o["name"], o["spec"], o["description"]) for o in data[key])
            for key in ("objects", "lookalikes")}


def paper_objects() -> tuple[PaperObject, ...]:
    """The 14 objects of the paper, in index order."""
    return _objects_file()["objects"]


def lookalikes() -> tuple[PaperObject, ...]:
    """Objects A, B (look like object 5) and C (looks like object 7) of paper Fig. 8."""
    return _objects_file()["lookalikes"]


def paper_object(index: int | str) -> PaperObject:
    for o in paper_objects() + lookalikes():
        if o.index == str(index):
            return o
    raise ProbeplanError(f"unknown paper object {index!r} (1–14, A, B or C)")


@lru_cache
def _instances() -> dict[int, tuple[int, ...]]:
    return {int(k): tuple(v) for k, v in _load("instances.yaml")["instances"].items()}


INSTANCE_NUMBERS = range(1, 39)


def instance_objects(number: int) -> tuple[PaperObject, ...]:
    """The objects of paper instance ``number`` (1–38)."""
    try:
        indices = _instances()[number]
    except KeyError:
        raise ProbeplanError(f"unknown instance {number} (the paper has instances 1–38)") from None
    return tuple(paper_object(i) for i in indices)


@lru_cache
def ground_truth() -> dict[str, Property]:
    """Spec name → true property. For scoring only."""
    return {spec: Property.parse(v["property"]) for spec, v in _load("ground_truth.yaml")["labels"].items()}


def truth_task(objects: Iterable[PaperObject]) -> Task:
    """These paper objects as a planning task with their true properties; repeated names get ``_2``, ``_3`` …"""
    objs = list(objects)
    truth = ground_truth()
    names = disambiguate(o.name for o in objs)
    return Task([SceneObject(n, frozenset({truth[o.spec]})) for n, o in zip(names, objs)], DEFAULT_INSTRUCTION)


def instance_task(number: int) -> Task:
    """Paper instance ``number`` as a planning task with ground-truth properties."""
    return truth_task(instance_objects(number))
