"""What a sweep produced: one :class:`BenchmarkRun` per benchmark, gathered in a :class:`SweepResult`.

The harness (:mod:`.harness`) fills them in; the outputs (:mod:`.outputs`) and the report
(:mod:`.report`) read them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .benchmark import Benchmark, Summary, SweepOptions
from .trial import Trial


@dataclass
class BenchmarkRun:
    benchmark: Benchmark
    trials: list[Trial]
    records: list[dict] = field(default_factory=list)
    summary: Summary | None = None
    skipped_reason: str = ""           # set when the benchmark could not run at all
    ran: int = 0                       # trials run by this invocation
    reused: int = 0                    # trials found finished in the store
    trial_time_s: float = 0.0          # sum of the wall time of the trials run now

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.records if r.get("status") != "ok"]


@dataclass
class SweepResult:
    out_dir: Path
    options: SweepOptions
    runs: list[BenchmarkRun]
    environment: dict
    command: str
    wall_s: float
    files: list[Path] = field(default_factory=list)
    #: What the outputs left out and why (e.g. the figures, without matplotlib), shown by the CLI and the report.
    notes: list[str] = field(default_factory=list)

    @property
    def failed(self) -> int:
        return sum(len(r.failed) for r in self.runs)

    def to_dict(self) -> dict:
        return {
            "out_dir": str(self.out_dir),
            "command": self.command,
            "wall_s": round(self.wall_s, 2),
            "options": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(self.options).items()},
            "environment": self.environment,
            "benchmarks": {
                r.benchmark.name: {
                    "trials": len(r.trials), "ran": r.ran, "reused": r.reused, "failed": len(r.failed),
                    "trial_time_s": round(r.trial_time_s, 2), "skipped_reason": r.skipped_reason,
                    "errors": sorted({f["error"] for f in r.failed})[:10],
                    **(r.summary.to_dict() if r.summary else {}),
                } for r in self.runs},
            "files": [str(p) for p in self.files],
            "notes": list(self.notes),
        }
