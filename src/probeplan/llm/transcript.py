"""A run's conversation with the language model, call by call, as JSON Lines in the run folder.

Each line is one call::

    {"call": 3, "stage": "probe", "n": 0, "model": "gpt-4o-2024-08-06",
     "messages": [{"role": "system", "parts": [{"text": "..."}]},
                  {"role": "user", "parts": [{"text": "Image 1, before the action:"}, {"image": "llm/images/3f….png"}]}],
     "answer": "...", "tokens_in": 2210, "tokens_out": 96, "latency_s": 3.1, "cost_usd": 0.006485,
     "error": null}

``messages`` is everything that call sent (a multi-turn stage repeats the earlier turns); images are
PNG files under ``llm/images/`` named by their content hash, so an image sent in many calls is stored
once; paths are relative to the run folder. A call that failed (a network error, an exhausted
cassette) has ``answer: null`` and its ``error``. The file is rewritten atomically after every call,
so a run that stops half-way leaves a complete transcript of what was asked.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Sequence

from ..fileio import write_atomically
from .chat import Completion, Message, PngImage

#: The transcript's file name and its images' folder, in the run folder.
TRANSCRIPT_FILE = "llm/transcript.jsonl"
IMAGES_DIR = "llm/images"


class Transcript:
    """Writes every call of a chat model to ``<root>/llm/transcript.jsonl``."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self.path = self.root / TRANSCRIPT_FILE
        self.entries: list[dict] = []
        self._lines: list[str] = []
        self._per_stage: dict[str, int] = {}
        self._saved: set[str] = set()

    def _image(self, image: PngImage) -> str:
        digest = hashlib.sha256(image.data).hexdigest()[:20]
        rel = f"{IMAGES_DIR}/{digest}.png"
        if digest not in self._saved:
            target = self.root / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            tmp = target.with_name(f".{target.name}.tmp")
            tmp.write_bytes(image.data)
            tmp.replace(target)
            self._saved.add(digest)
        return rel

    def _message(self, m: Message) -> dict:
        parts = [{"text": p} if isinstance(p, str) else {"image": self._image(p)} for p in m.parts]
        return {"role": m.role, "parts": parts}

    def record(self, stage: str, messages: Sequence[Message], completion: Completion | None, *,
               cost_usd: float | None = None, error: str | None = None) -> dict:
        n = self._per_stage.get(stage, 0)
        self._per_stage[stage] = n + 1
        entry = {
            "call": len(self.entries), "stage": stage, "n": n,
            "model": completion.model if completion else None,
            "messages": [self._message(m) for m in messages],
            "answer": completion.text if completion else None,
            "tokens_in": completion.tokens_in if completion else 0,
            "tokens_out": completion.tokens_out if completion else 0,
            "latency_s": round(completion.latency_s, 4) if completion else None,
            "cost_usd": cost_usd,
            "error": error,
        }
        self.entries.append(entry)
        self._lines.append(json.dumps(entry, ensure_ascii=False))
        write_atomically(self.path, "\n".join(self._lines) + "\n")
        return entry


def read_transcript(path: Path) -> list[dict]:
    """The entries of a transcript file (one JSON object per line)."""
    return [json.loads(line) for line in Path(path).read_text(encoding="utf-8").splitlines() if line.strip()]
