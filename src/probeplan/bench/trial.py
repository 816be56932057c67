"""A trial: the unit of work of every benchmark, and the record it leaves behind.

A trial is (benchmark, method, case, index) plus the run-wide settings that
change its outcome (master seed, language model). Its key names all of them, so
a store can hold several sweeps side by side and a restart skips exactly the
trials it has already finished. Each trial's seed is derived from its key, not
from the order trials run in, so any executor and any number of workers give
the same results.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass
from typing import Any

#: Record fields that describe the trial rather than its outcome (the CSV's first columns).
TRIAL_FIELDS = ("key", "benchmark", "method", "case", "index", "seed", "llm", "status", "error", "wall_s")


def derive_seed(master_seed: int, key: str) -> int:
    """A 31-bit seed from the master seed and a trial key, stable across processes and machines."""
    digest = hashlib.sha256(f"{master_seed}:{key}".encode()).digest()
    return int.from_bytes(digest[:4], "big") & 0x7FFFFFFF


@dataclass(frozen=True)
class Trial:
    benchmark: str
    method: str
    case: str           # instance number, object index or user spec name
    index: int          # 0 … T-1
    master_seed: int
    llm: str = ""       # the --llm spec for methods that ask a language model; "" for offline methods
    variant: str = ""   # run-wide setting that changes the result (e.g. the --objects directory)

    @property
    def key(self) -> str:
        parts = [self.benchmark, self.method, self.case, str(self.index), f"seed={self.master_seed}"]
        if self.llm:
            parts.append(f"llm={self.llm}")
        if self.variant:
            parts.append(f"variant={self.variant}")
        return "|".join(parts)

    @property
    def seed(self) -> int:
        """This trial's own seed (lab layout, planner tie-breaking, …)."""
        return derive_seed(self.master_seed, f"{self.benchmark}|{self.method}|{self.case}|{self.index}")

    @property
    def scene_seed(self) -> int:
        """The seed of the scene this trial looks at: shared by every method and benchmark for the same
        case and trial index, so methods are compared on the same images (as in the paper)."""
        return derive_seed(self.master_seed, f"scene|{self.case}|{self.index}")

    @property
    def slug(self) -> str:
        """A file-name-safe form of the key (e.g. for a per-trial cassette)."""
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in
                       f"{self.benchmark}_{self.method}_{self.case}_{self.index}_s{self.master_seed}")
        return safe

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def record(trial: Trial, *, status: str, result: dict | None, error: str = "", wall_s: float = 0.0,
           llm_usage: dict | None = None) -> dict:
    """The JSON line a finished trial leaves in the store (``llm_usage``: the language-model calls, tokens and
    cost the trial spent, for a trial that asked a model)."""
    out = {
        "key": trial.key,
        "benchmark": trial.benchmark,
        "method": trial.method,
        "case": trial.case,
        "index": trial.index,
        "seed": trial.seed,
        "master_seed": trial.master_seed,
        "llm": trial.llm,
        "status": status,
        "error": error,
        "wall_s": round(wall_s, 4),
        "result": result or {},
    }
    if llm_usage is not None:
        out["llm_usage"] = llm_usage
    return out
