"""Cassettes: a run's language-model answers kept in a file, so it can be replayed with no network.

Format (JSON)::

    {"format": "probeplan-cassette/1",
     "responses": {"name_objects": ["<answer 1>", "<answer 2>"], "probe": [...], ...},
     "exchanges": [{"stage": ..., "n": ..., "messages": [...], "answer": ..., "tokens_in": ..., ...}],
     "meta": {...}}

``responses`` is all a replay needs: per stage, the answers in the order they
were asked for. ``exchanges`` (written by ``record:``) keeps the prompts sent
(text and image counts), token counts and latency for inspection; a replay
reports the recorded token counts when they are there.
"""

from __future__ import annotations

import json
from datetime import datetime, timezone
from pathlib import Path

from ..fileio import write_atomically
from ..model import ProbeplanError
from .chat import ChatModel, Completion, Message
from .templates import PROMPT_VERSION

FORMAT = "probeplan-cassette/1"


def load_cassette(path: Path) -> dict:
    """Read and check a cassette file."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ProbeplanError(f"cassette {path} does not exist") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ProbeplanError(f"cannot read cassette {path}: {e}") from None
    except json.JSONDecodeError as e:
        raise ProbeplanError(f"cassette {path} is not JSON (line {e.lineno}: {e.msg})") from None
    except RecursionError:
        raise ProbeplanError(f"cassette {path} is nested too deeply to be a cassette") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise ProbeplanError(f"cassette {path}: format is {found!r}, expected {FORMAT!r}")
    responses = data.get("responses")
    if not isinstance(responses, dict) or not all(
            isinstance(v, list) and all(isinstance(a, str) for a in v) for v in responses.values()):
        raise ProbeplanError(f"cassette {path}: 'responses' must map each stage to a list of answer strings")
    return data


class ReplayChat(ChatModel):
    """Answers from a cassette, in order per stage. Running out is an error naming the stage."""

    def __init__(self, path: Path) -> None:
        super().__init__()
        self.path = Path(path)
        self.spec = f"replay:{self.path}"
        data = load_cassette(self.path)
        self._responses: dict[str, list[str]] = data["responses"]
        self._used: dict[str, int] = {}
        self._recorded = {(e.get("stage"), e.get("n")): e for e in data.get("exchanges", []) if isinstance(e, dict)}
        self._model = str(data.get("meta", {}).get("backend", "replay"))

    def _complete(self, stage: str, messages: list[Message], *, images_present: bool) -> Completion:
        answers = self._responses.get(stage, [])
        n = self._used.get(stage, 0)
        if n >= len(answers):
            raise ProbeplanError(f"replay cassette {self.path}: no answer left for stage {stage!r} "
                                 f"(it holds {len(answers)}, all used)")
        self._used[stage] = n + 1
        rec = self._recorded.get((stage, n), {})
        return Completion(answers[n], int(rec.get("tokens_in", 0)), int(rec.get("tokens_out", 0)),
                          str(rec.get("model") or self._model), latency_s=1e-9)

    def unused(self) -> dict[str, int]:
        """Answers per stage that the run never asked for (a hint that the cassette and the run disagree)."""
        left = {s: len(a) - self._used.get(s, 0) for s, a in self._responses.items()}
        return {s: k for s, k in left.items() if k > 0}

    def unused_answers(self) -> dict[str, int]:
        return self.unused()


class RecordingChat(ChatModel):
    """Passes every call to ``inner`` and writes the exchange to a cassette after each answer."""

    def __init__(self, path: Path, inner: ChatModel) -> None:
        super().__init__()
        self.path = Path(path)
        self.inner = inner
        self.spec = f"record:{self.path}={inner.spec}"
        self._data: dict = {
            "format": FORMAT,
            "responses": {},
            "exchanges": [],
            "meta": {"backend": inner.spec, "prompts": PROMPT_VERSION,
                     "created": datetime.now(timezone.utc).isoformat(timespec="seconds")},
        }

    def _complete(self, stage: str, messages: list[Message], *, images_present: bool) -> Completion:
        c = self.inner.complete(stage, messages, images_present=images_present)
        answers = self._data["responses"].setdefault(stage, [])
        self._data["exchanges"].append({
            "stage": stage, "n": len(answers), "model": c.model,
            "tokens_in": c.tokens_in, "tokens_out": c.tokens_out, "latency_s": round(c.latency_s, 4),
            "messages": [m.summary() for m in messages], "answer": c.text,
        })
        answers.append(c.text)
        write_atomically(self.path, json.dumps(self._data, indent=2, ensure_ascii=False) + "\n")
        return c

    def unused_answers(self) -> dict[str, int]:
        return self.inner.unused_answers()

    def close(self) -> None:
        self.inner.close()
