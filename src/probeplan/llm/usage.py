"""Counting language-model calls and tokens, per stage, for the run report."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class StageUsage:
    calls: int = 0
    tokens_in: int = 0
    tokens_out: int = 0
    corrections: int = 0     # answers that could not be parsed and were asked again
    cost_usd: float = 0.0    # of the calls whose model has a price
    unpriced_calls: int = 0  # calls with tokens whose model the price table does not list

    def to_dict(self) -> dict:
        return {"calls": self.calls, "tokens_in": self.tokens_in, "tokens_out": self.tokens_out,
                "corrections": self.corrections, "cost_usd": round(self.cost_usd, 6),
                "unpriced_calls": self.unpriced_calls}


@dataclass
class UsageLedger:
    """Calls, tokens in and out, and corrective retries, in total and by stage."""

    by_stage: dict[str, StageUsage] = field(default_factory=dict)
    unpriced_models: set[str] = field(default_factory=set)

    def _stage(self, stage: str) -> StageUsage:
        return self.by_stage.setdefault(stage, StageUsage())

    def add(self, stage: str, tokens_in: int, tokens_out: int, cost_usd: float | None = 0.0, *,
            model: str = "") -> None:
        """Count one call; ``cost_usd`` None means its model has no price (its tokens are not in the cost)."""
        s = self._stage(stage)
        s.calls += 1
        s.tokens_in += int(tokens_in or 0)
        s.tokens_out += int(tokens_out or 0)
        if cost_usd is None:
            s.unpriced_calls += 1
            self.unpriced_models.add(model or "?")
        else:
            s.cost_usd += cost_usd

    def correction(self, stage: str) -> None:
        self._stage(stage).corrections += 1

    @property
    def calls(self) -> int:
        return sum(s.calls for s in self.by_stage.values())

    @property
    def tokens_in(self) -> int:
        return sum(s.tokens_in for s in self.by_stage.values())

    @property
    def tokens_out(self) -> int:
        return sum(s.tokens_out for s in self.by_stage.values())

    def to_dict(self) -> dict:
        return {
            "calls": self.calls,
            "tokens_in": self.tokens_in,
            "tokens_out": self.tokens_out,
            "corrections": sum(s.corrections for s in self.by_stage.values()),
            "cost_usd": round(sum(s.cost_usd for s in self.by_stage.values()), 6),
            "unpriced_calls": sum(s.unpriced_calls for s in self.by_stage.values()),
            "unpriced_models": sorted(self.unpriced_models),
            "by_stage": {k: v.to_dict() for k, v in self.by_stage.items()},
        }
