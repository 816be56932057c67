"""Calibrating the measured prober: probe the paper's objects, record the features, choose the thresholds.

Each object is laid alone on the table with a seed, found by perception and
probed with its dimension's action, exactly as the pipeline does. Its features
are measured by :func:`.features.measure`; the ground-truth labels are used
here, to fit, and nowhere in the prober itself.

Each node of the tree gets the threshold that separates its two classes best:
the fewest samples on the wrong side, and among equally good cuts the middle of
the widest gap between the classes (the largest margin). Only the paper's 14
objects are used; the look-alikes and any other object are kept for testing.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable, Iterable

import yaml

from ...model import ObjectName, ProbeAction, ProbeplanError, Property
from .features import measure
from .features import residual as residual_of
from .measured import Thresholds, classify, full_grasp

#: The properties on the upper side of each node of the tree.
NODES = {
    "change_during": ("rigid", "deformed (bendable, foldable, compressible or plastic)"),
    "residual": ("recovered (bendable, foldable or compressible)", "plastic"),
}


@dataclass
class Sample:
    """One calibration probe: which object, which seed, its true property and the measured features."""

    index: str
    spec: str
    name: str
    seed: int
    truth: Property
    features: dict
    wall_s: float

    @property
    def dimension(self):
        return ObjectName.parse(self.name).dimension

    def row(self) -> dict:
        out = {"object": self.index, "spec": self.spec, "name": self.name, "seed": self.seed,
               "truth": self.truth.value, "dimension": self.dimension.value, "wall_s": round(self.wall_s, 3)}
        out.update({k: v for k, v in self.features.items() if isinstance(v, (int, float))})
        return out


@dataclass
class Split:
    """The best cut between a lower and an upper class of one measure."""

    threshold: float
    errors: int
    lower_max: float
    upper_min: float
    samples: int
    lower: str = ""
    upper: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def margin(self) -> float:
        return self.upper_min - self.lower_max

    def to_dict(self) -> dict:
        return {"threshold": round(self.threshold, 4), "below": self.lower, "above": self.upper,
                "lower_class_max": round(self.lower_max, 4), "upper_class_min": round(self.upper_min, 4),
                "margin": round(self.margin, 4), "errors": self.errors, "samples": self.samples, **self.extra}


def best_split(lower: Iterable[float], upper: Iterable[float]) -> Split:
    """The threshold with the fewest misplaced values, at the middle of the widest gap among the best.

    Values equal to the threshold count as lower (the tree asks "above?").
    """
    lo = sorted(float(v) for v in lower if math.isfinite(v))
    hi = sorted(float(v) for v in upper if math.isfinite(v))
    if not lo or not hi:
        raise ProbeplanError("calibration needs samples of both classes at every node of the tree")
    values = sorted(set(lo + hi))
    best: tuple[int, float, float] | None = None          # (errors, -gap, threshold)
    for a, b in zip(values, values[1:]):
        t = (a + b) / 2
        errors = sum(v > t for v in lo) + sum(v <= t for v in hi)
        key = (errors, -(b - a), t)
        if best is None or key < best:
            best = key
    if best is None:                                       # every value identical: nothing separates them
        t = values[0]
        best = (min(len(lo), len(hi)), 0.0, t)
    return Split(best[2], best[0], lo[-1], hi[0], len(lo) + len(hi))


def fit(samples: list[Sample]) -> tuple[Thresholds, dict[str, Split]]:
    """Thresholds for both nodes from calibration samples with known properties."""
    if not samples:
        raise ProbeplanError("no calibration samples")
    rigid = [s for s in samples if s.truth is Property.RIGID]
    deformed = [s for s in samples if s.truth is not Property.RIGID]
    change = best_split([s.features["change_during"] for s in rigid], [s.features["change_during"] for s in deformed])
    change.lower, change.upper = NODES["change_during"]
    plastic = [s for s in deformed if s.truth is Property.PLASTIC]
    elastic = [s for s in deformed if s.truth is not Property.PLASTIC]
    # the residual as the tree reads it: its change during bounded below by the first node's threshold
    for s in deformed:
        if "residual_base" in s.features:
            s.features["residual"] = residual_of(s.features, change.threshold)
    residual = best_split([s.features["residual"] for s in elastic], [s.features["residual"] for s in plastic])
    residual.lower, residual.upper = NODES["residual"]
    splits = {"change_during": change, "residual": residual}
    # how each dimension sits against the shared thresholds (the thresholds are common to all dimensions)
    for key, split, lo_set, hi_set in (("change_during", change, rigid, deformed),
                                       ("residual", residual, elastic, plastic)):
        per_dim = {}
        for dim in sorted({s.dimension for s in samples}, key=lambda d: d.value):
            lo = [s.features[key] for s in lo_set if s.dimension is dim]
            hi = [s.features[key] for s in hi_set if s.dimension is dim]
            per_dim[dim.value] = {"lower_class_max": round(max(lo), 4) if lo else None,
                                  "upper_class_min": round(min(hi), 4) if hi else None}
        split.extra["by_dimension"] = per_dim
    return Thresholds(change.threshold, residual.threshold, "calibration"), splits


def accuracy(samples: list[Sample], thresholds: Thresholds) -> dict:
    """Share of samples the tree classifies right with ``thresholds``, overall and per object."""
    per: dict[str, list[bool]] = {}
    wrong = []
    for s in samples:
        prop, _ = classify(s.features, s.dimension, thresholds)
        per.setdefault(s.index, []).append(prop is s.truth)
        if prop is not s.truth:
            wrong.append({"object": s.index, "seed": s.seed, "truth": s.truth.value, "decided": prop.value})
    total = sum(sum(v) for v in per.values())
    n = sum(len(v) for v in per.values())
    return {"accuracy_pct": round(100.0 * total / n, 2), "samples": n,
            "by_object": {k: round(100.0 * sum(v) / len(v), 1) for k, v in per.items()}, "wrong": wrong}


# ------------------------------------------------------------------------------------------------ probing


def probe_alone(lab, spec: str, seed: int, *, name: str | None = None, scene: str = "probe"):
    """Lay ``spec`` alone on the table of ``lab``, find it with perception and probe it, as the pipeline does.

    The action is that of the dimension in ``name`` (a paper object's name),
    or else in the name perception gave it. Returns ``(name, target, record)``.
    """
    from ...lab import LabScene
    from ..perception import perceive

    lab.setup(LabScene([spec], name=scene), seed=seed)
    found = perceive(lab.capture(), lab.capture_background()).objects
    if not found:
        raise ProbeplanError(f"{scene}: perception found no object on the table for {spec} (seed {seed})")
    obj = max(found, key=lambda o: o.extent[0] * o.extent[1])   # the object, not a stray fragment
    name = name or obj.name
    target = obj.probe_target()
    return name, target, lab.probe(target, ProbeAction.for_dimension(ObjectName.parse(name).dimension))


def probe_paper_object(spec: str, name: str, seed: int):
    """Lay the object alone on the table, find it with perception, probe it with its dimension's action."""
    from ...lab import labs

    with labs.create("mujoco") as lab:
        return probe_alone(lab, spec, seed, name=name, scene="calibration")[2]


@dataclass
class Failure:
    """A calibration probe the lab could not carry out (e.g. an unstable simulation): reported, not fitted."""

    index: str
    spec: str
    seed: int
    error: str

    def to_dict(self) -> dict:
        return {"object": self.index, "spec": self.spec, "seed": self.seed, "error": self.error}


def _one(job: tuple[str, str, str, str, int]) -> Sample | Failure:
    index, spec, name, truth, seed = job
    t0 = time.perf_counter()
    try:
        record = probe_paper_object(spec, name, seed)
        feats = measure(record, ObjectName.parse(name).dimension)
    except ProbeplanError as e:
        return Failure(index, spec, seed, str(e))
    if not full_grasp(feats):
        # fit only on actions carried out as planned
        return Failure(index, spec, seed, f"only {int(feats['grippers_closed'])} of the "
                                          f"{int(feats['grippers_needed'])} grippers closed on the object")
    return Sample(index, spec, name, seed, Property(truth), feats, time.perf_counter() - t0)


def collect(seeds: list[int], workers: int = 1,
            on_done: Callable[[Sample | Failure], None] | None = None) -> tuple[list[Sample], list[Failure]]:
    """Probe each of the paper's 14 objects once per seed and measure the features.

    A probe the lab cannot carry out is returned as a :class:`Failure` and left
    out of the fit; the command reports every one.
    """
    from ...dataset import ground_truth, paper_objects

    truth = ground_truth()
    jobs = [(o.index, o.spec, o.name, truth[o.spec].value, s) for s in seeds for o in paper_objects()]
    results: list[Sample | Failure] = []
    if workers <= 1:
        for job in jobs:
            results.append(_one(job))
            if on_done:
                on_done(results[-1])
    else:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        # a fresh interpreter per worker: renderer contexts do not survive a fork
        with ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")) as pool:
            for result in pool.map(_one, jobs):
                results.append(result)
                if on_done:
                    on_done(result)
    samples = [r for r in results if isinstance(r, Sample)]
    failures = [r for r in results if isinstance(r, Failure)]
    return samples, failures


# ------------------------------------------------------------------------------------------------ writing


def fitted_values(thresholds: Thresholds) -> dict[str, float]:
    """The two thresholds as written to ``thresholds.yaml`` and reported: rounded to four decimals."""
    return {"change_during": round(thresholds.change, 4), "residual": round(thresholds.residual, 4)}


def thresholds_text(thresholds: Thresholds, splits: dict[str, Split], command: str, seeds: list[int],
                    failures: list[Failure] = ()) -> str:
    """``thresholds.yaml``: the two thresholds, how they were fitted, and a header saying by what command."""
    date = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    header = (
        "# Thresholds of the measured prober's decision tree (probeplan.reasoner.probing.measured).\n"
        f"# Written by: {command}\n"
        f"# Seeds: {', '.join(map(str, seeds))}\n"
        f"# Date: {date}\n"
        "# Fitted on the paper's 14 objects only (ground truth used to fit, never by the prober);\n"
        "# each threshold is the middle of the widest gap between the two classes of its node.\n"
    )
    for f in failures:
        header += f"# Not fitted (the lab failed): object {f.index} seed {f.seed}: {f.error}\n"
    body = {
        "thresholds": fitted_values(thresholds),
        "fit": {k: v.to_dict() for k, v in splits.items()},
    }
    return header + yaml.safe_dump(body, sort_keys=False, allow_unicode=True)


def write_features_csv(samples: list[Sample], path: Path) -> Path:
    import csv

    rows = [s.row() for s in samples]
    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    with Path(path).open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: (round(v, 6) if isinstance(v, float) else v) for k, v in r.items()})
    return Path(path)
