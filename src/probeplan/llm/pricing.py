"""What a language-model call costs: a price table per model, from a data file the user may override.

The table ships as ``probeplan/data/llm_prices.yaml`` (US dollars per million input and output
tokens); ``$PROBEPLAN_PRICES`` names a YAML file of the same form whose entries replace or extend it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

from ..model import ProbeplanError
from ..fileio import load_yaml

#: The environment variable naming a user's price file.
PRICES_ENV = "PROBEPLAN_PRICES"


@dataclass(frozen=True)
class Price:
    """US dollars per million tokens."""

    input: float
    output: float

    def cost(self, tokens_in: int, tokens_out: int, per: float) -> float:
        return (tokens_in * self.input + tokens_out * self.output) / per


@dataclass(frozen=True)
class PriceTable:
    models: dict[str, Price]
    per_tokens: float = 1e6
    currency: str = "USD"
    source: str = ""                       # the files the table was read from

    def price(self, model: str) -> tuple[str, Price] | None:
        """(the table's name, its price) for ``model``: an exact name, else the longest listed name that
        ``model`` starts with followed by ``-``; a backend prefix (``openai:``) is ignored."""
        name = model.split(":", 1)[1] if model.startswith(("openai:", "record:", "replay:")) else model
        name = name.split("?", 1)[0]
        if name in self.models:
            return name, self.models[name]
        best = max((k for k in self.models if name.startswith(k + "-")), key=len, default=None)
        return (best, self.models[best]) if best else None

    def cost(self, model: str, tokens_in: int, tokens_out: int) -> float | None:
        """The cost of one call; 0 for a call without tokens, ``None`` when the model has no price."""
        if not tokens_in and not tokens_out:
            return 0.0
        found = self.price(model)
        return found[1].cost(tokens_in, tokens_out, self.per_tokens) if found else None

    def to_dict(self) -> dict:
        return {"currency": self.currency, "per_tokens": self.per_tokens, "source": self.source}


def _read(text: str, where: str) -> tuple[dict[str, Price], dict]:
    import yaml

    try:
        data = load_yaml(text)
    except yaml.YAMLError as e:
        raise ProbeplanError(f"price table {where} is not YAML: {str(e).splitlines()[0]}") from None
    if not isinstance(data, dict) or not isinstance(data.get("models"), dict):
        raise ProbeplanError(f"price table {where}: expected a mapping with 'models: {{NAME: {{input: X, output: Y}}}}'")
    models = {}
    for name, p in data["models"].items():
        if not isinstance(p, dict) or set(p) != {"input", "output"}:
            raise ProbeplanError(f"price table {where}: model {name!r} needs exactly 'input' and 'output' "
                                 "(US dollars per million tokens)")
        try:
            price = Price(float(p["input"]), float(p["output"]))
        except (TypeError, ValueError):
            raise ProbeplanError(f"price table {where}: the prices of {name!r} must be numbers") from None
        if price.input < 0 or price.output < 0:
            raise ProbeplanError(f"price table {where}: the prices of {name!r} must not be negative")
        models[str(name)] = price
    return models, data


@lru_cache(maxsize=8)
def _load(override: str, stamp: tuple) -> PriceTable:
    text = resources.files("probeplan").joinpath("data/llm_prices.yaml").read_text(encoding="utf-8")
    models, data = _read(text, "probeplan/data/llm_prices.yaml")
    sources = ["probeplan/data/llm_prices.yaml"]
    if override:
        path = Path(override).expanduser()
        try:
            user_text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise ProbeplanError(f"cannot read the price table {path} (${PRICES_ENV}): {e.strerror or e}") from None
        user, user_data = _read(user_text, str(path))
        models.update(user)
        sources.append(str(path))
        data = {**data, **{k: v for k, v in user_data.items() if k in ("per_tokens", "currency")}}
    try:
        per = float(data.get("per_tokens", 1e6))
    except (TypeError, ValueError):
        raise ProbeplanError("price table: per_tokens must be a number") from None
    return PriceTable(models, per, str(data.get("currency", "USD")), " + ".join(sources))


def load_prices(path: str | Path | None = None) -> PriceTable:
    """The price table: the shipped one, updated from ``path`` (default ``$PROBEPLAN_PRICES``, if set)."""
    override = str(path) if path is not None else os.environ.get(PRICES_ENV, "")
    try:
        st = os.stat(Path(override).expanduser()) if override else None
        stamp: tuple = (st.st_mtime_ns, st.st_size) if st else ()
    except OSError:
        stamp = ("missing",)
    return _load(override, stamp)
