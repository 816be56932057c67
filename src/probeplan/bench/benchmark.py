"""What a benchmark is, the options of a sweep, and the table type reports are made of.

A :class:`Benchmark` turns sweep options into trials, runs one trial (in a
worker process, so it must not rely on anything but its arguments), and turns
the records of finished trials into tables and plots. Benchmarks are reached by
name through :data:`benchmarks`, like every other backend in probeplan.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..dataset import INSTANCE_NUMBERS
from ..model import ProbeplanError
from ..registry import Registry
from .trial import Trial

OFFLINE = "offline"


@dataclass(frozen=True)
class SweepOptions:
    """Everything that decides which trials a sweep has and how each one runs (picklable, sent to workers)."""

    trials: int = 10
    seed: int = 0
    methods: tuple[str, ...] = ()          # empty: the benchmark's defaults for this --llm
    instances: tuple[int, ...] = ()        # empty: all 38 paper instances
    objects: tuple[str, ...] = ()          # probing: paper object indices; empty: 1–14
    objects_dir: str = ""                  # probing: a directory of the user's object specs
    llm: str = OFFLINE                     # the --llm spec for the methods that ask a language model
    cache_dir: str = ""                    # where trials may share deterministic intermediate results

    def __post_init__(self) -> None:
        if self.trials < 1:
            raise ProbeplanError(f"--trials must be at least 1, not {self.trials}")
        if self.seed < 0:
            raise ProbeplanError(f"--seed must be non-negative, not {self.seed}")

    @property
    def uses_llm(self) -> bool:
        return self.llm.strip() != OFFLINE


@dataclass
class Table:
    """One table of a report: our figures, usually with the paper's beside them."""

    title: str
    columns: list[str]
    rows: list[list[Any]]
    note: str = ""

    def to_dict(self) -> dict:
        return {"title": self.title, "columns": self.columns, "rows": self.rows, "note": self.note}


@dataclass
class Summary:
    """A benchmark's aggregated results: tables for the report, metrics for JSON and the README."""

    benchmark: str
    tables: list[Table] = field(default_factory=list)
    metrics: dict[str, Any] = field(default_factory=dict)
    targets: list[dict] = field(default_factory=list)   # {"target": …, "measured": …, "met": bool}

    def to_dict(self) -> dict:
        return {"benchmark": self.benchmark, "metrics": self.metrics, "targets": self.targets,
                "tables": [t.to_dict() for t in self.tables]}

    def target(self, target: str, percent: float | None, at_least: float, measured: str = "") -> None:
        """Record whether a measured percentage reaches its target (no measurement: not met)."""
        self.targets.append({"target": target, "measured": measured or f"{percent} %",
                             "met": percent is not None and percent >= at_least})

    def method_metrics(self) -> dict[str, Any]:
        """The metrics without the headline lines and the language-model usage, for a benchmark whose
        metrics are keyed by method."""
        return {k: v for k, v in self.metrics.items() if k not in ("headline", "llm_usage")}


class Benchmark(abc.ABC):
    name: str = "benchmark"
    title: str = ""
    paper_ref: str = ""                     # where the paper reports it
    offline_methods: tuple[str, ...] = ()
    llm_methods: tuple[str, ...] = ()

    # ---- which trials -------------------------------------------------------------------------
    @property
    def known_methods(self) -> tuple[str, ...]:
        return self.offline_methods + self.llm_methods

    def methods(self, opts: SweepOptions) -> list[str]:
        """The methods this sweep runs: those asked for, or every method the --llm setting allows."""
        known = self.known_methods
        if not opts.methods:
            return list(self.offline_methods + (self.llm_methods if opts.uses_llm else ()))
        chosen = [m for m in opts.methods if m in known]
        unknown = [m for m in opts.methods if m not in known]
        if unknown and not chosen:
            raise ProbeplanError(f"bench {self.name}: unknown method(s) {', '.join(unknown)} "
                                 f"(known: {', '.join(known)})")
        needs_llm = [m for m in chosen if m in self.llm_methods]
        if needs_llm and not opts.uses_llm:
            raise ProbeplanError(f"bench {self.name}: method(s) {', '.join(needs_llm)} ask a language model; "
                                 "give --llm openai:MODEL or --llm replay:DIR")
        return chosen

    def cases(self, opts: SweepOptions) -> list[str]:
        """The cases of the sweep, as strings: by default the paper instances asked for (all 38 when none were)."""
        return [str(n) for n in (opts.instances or INSTANCE_NUMBERS)]

    def variant(self, opts: SweepOptions) -> str:
        """A run-wide setting, other than seed and model, that changes every trial's outcome."""
        return ""

    def trials(self, opts: SweepOptions) -> list[Trial]:
        out = []
        variant = self.variant(opts)
        for method in self.methods(opts):
            llm = opts.llm if method in self.llm_methods else ""
            for case in self.cases(opts):
                for i in range(opts.trials):
                    out.append(Trial(self.name, method, case, i, opts.seed, llm, variant))
        return out

    def unavailable(self, opts: SweepOptions) -> str | None:
        """Why this benchmark cannot run here (a stage it needs is missing), or None when it can."""
        return None

    # ---- one trial (in a worker) ----------------------------------------------------------------
    @abc.abstractmethod
    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        """Run one trial and return its JSON-able result. Raise ProbeplanError for a problem a user can fix."""

    # ---- aggregation ----------------------------------------------------------------------------
    def records_by_method(self, records: list[dict], opts: SweepOptions) -> dict[str, list[dict]]:
        """The records of each method of the sweep that has any, in the sweep's order of methods."""
        by = {m: [r for r in records if r["method"] == m] for m in self.methods(opts)}
        return {m: rs for m, rs in by.items() if rs}

    @abc.abstractmethod
    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        """Tables and metrics from the records of finished trials (successful ones carry ``status == 'ok'``)."""

    def plot(self, summary: Summary, records: list[dict], out_dir: Path) -> list[Path]:
        """PNG figures in the style of the paper's; none by default."""
        return []

    def headline_rows(self, summary: Summary) -> list[list[Any]]:
        """Rows ``[method, metric, ours, paper]`` for the short results table of the README."""
        return []

    def csv_fields(self, records: list[dict]) -> list[str]:
        """Result fields that go into the CSV as columns (scalars); nested values go in as JSON."""
        keys: dict[str, None] = {}
        for r in records:
            for k in r.get("result", {}):
                keys.setdefault(k, None)
        return list(keys)


#: Benchmarks by name: ``benchmarks.create("planning")``. Each module is imported when its name is first
#: created (also in worker processes); a test or script may add one with ``@benchmarks.register``.
benchmarks: Registry[Benchmark] = Registry("benchmark", {
    "planning": "probeplan.bench.planning:PlanningBenchmark",
    "detection": "probeplan.bench.detection:DetectionBenchmark",
    "naming": "probeplan.bench.naming:NamingBenchmark",
    "probing": "probeplan.bench.probing:ProbingBenchmark",
})
#: The order ``bench all`` runs them in: cheapest first, so early failures show quickly.
ALL_ORDER = ("planning", "naming", "detection", "probing")


def get_benchmark(name: str) -> Benchmark:
    return benchmarks.create(name)
