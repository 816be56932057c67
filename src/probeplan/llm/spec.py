"""The ``--llm`` spec strings and the registry of chat-model backends.

=============================  ==========================================================
``offline``                    no language model: the deterministic stages (the default)
``openai:MODEL[?opts]``        the openai SDK; MODEL defaults to ``$PROBEPLAN_MODEL``, else gpt-4o
``record:FILE``                ``openai:$PROBEPLAN_MODEL`` (else gpt-4o), every exchange written to FILE
``record:FILE=SPEC``           SPEC (``openai:…`` or ``replay:…``), every exchange written to FILE
``replay:FILE``                answers from FILE, no network
=============================  ==========================================================

Options of ``openai:`` come after ``?`` as ``key=value`` joined by ``&``:
``temperature``, ``top_p`` (both text and image), ``top_p_text``, ``top_p_images``,
``max_tokens``, ``seed``, ``timeout`` (seconds per read, default 120), ``deadline`` (seconds per
call over all its attempts, default 300), ``run_deadline`` (seconds for all calls of a run, default
3600), ``max_answer`` (characters, default 200000), ``retries``, ``backoff`` (seconds).
Model names may contain ``:`` (``openai:qwen2.5vl:7b``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..model import ProbeplanError
from ..registry import Registry
from .chat import ChatModel, Sampling

OFFLINE = "offline"
SPEC_HELP = "offline, openai:MODEL, record:FILE[=openai:MODEL] or replay:FILE"

#: Chat-model backends by name: ``chat_models.create("openai", target="gpt-4o", options={})``.
chat_models: Registry[ChatModel] = Registry("language-model backend")


@dataclass(frozen=True)
class LLMSpec:
    """A parsed ``--llm`` value. ``backend == "offline"`` means: use the deterministic stages, no model."""

    backend: str
    target: str = ""                      # model name (openai), cassette path (record, replay)
    options: dict[str, str] = field(default_factory=dict)
    inner: "LLMSpec | None" = None        # what record: wraps

    @property
    def is_offline(self) -> bool:
        return self.backend == OFFLINE

    def __str__(self) -> str:
        if self.is_offline:
            return OFFLINE
        opts = "&".join(f"{k}={v}" for k, v in self.options.items())
        s = f"{self.backend}:{self.target}" + (f"?{opts}" if opts else "")
        return s + (f"={self.inner}" if self.inner else "")


def default_model() -> str:
    return os.environ.get("PROBEPLAN_MODEL") or "gpt-4o"


def parse_llm_spec(text: str) -> LLMSpec:
    """Parse an ``--llm`` value; ``offline`` parses to a spec whose :attr:`~LLMSpec.is_offline` is true."""
    s = (text or "").strip()
    if s == OFFLINE:
        return LLMSpec(OFFLINE)
    backend, sep, rest = s.partition(":")
    if backend == "openai":
        model, _, query = rest.partition("?")
        return LLMSpec("openai", model.strip() or default_model(), _parse_options(query, s))
    if backend == "replay" and sep:
        if not rest.strip():
            raise ProbeplanError(f"--llm {s!r}: replay needs a cassette file, e.g. replay:run.json")
        return LLMSpec("replay", rest.strip())
    if backend == "record" and sep:
        path, inner = _split_record(rest)
        if not path:
            raise ProbeplanError(f"--llm {s!r}: record needs a cassette file, e.g. record:run.json")
        inner_spec = parse_llm_spec(inner) if inner else LLMSpec("openai", default_model())
        if inner_spec.is_offline or inner_spec.backend == "record":
            raise ProbeplanError(f"--llm {s!r}: record wraps openai:MODEL or replay:FILE, not {inner_spec.backend}")
        return LLMSpec("record", path, inner=inner_spec)
    raise ProbeplanError(f"unknown --llm value {s!r} (expected {SPEC_HELP})")


def _split_record(rest: str) -> tuple[str, str]:
    """``FILE=openai:MODEL`` → (FILE, openai:MODEL); a ``=`` not followed by a backend stays in the path."""
    for i, ch in enumerate(rest):
        if ch == "=" and rest[i + 1:].split(":", 1)[0] in ("openai", "replay", "record", OFFLINE):
            return rest[:i].strip(), rest[i + 1:].strip()
    return rest.strip(), ""


_FLOAT_OPTIONS = ("temperature", "top_p", "top_p_text", "top_p_images", "timeout", "backoff", "deadline",
                  "run_deadline")
_INT_OPTIONS = ("max_tokens", "seed", "retries", "max_answer")


def _parse_options(query: str, spec: str) -> dict[str, str]:
    opts: dict[str, str] = {}
    for item in filter(None, query.split("&")):
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or key not in _FLOAT_OPTIONS + _INT_OPTIONS:
            raise ProbeplanError(f"--llm {spec!r}: unknown option {item!r} "
                                 f"(known: {', '.join(_FLOAT_OPTIONS + _INT_OPTIONS)})")
        try:
            float(value) if key in _FLOAT_OPTIONS else int(value)
        except ValueError:
            kind = "a number" if key in _FLOAT_OPTIONS else "an integer"
            raise ProbeplanError(f"--llm {spec!r}: option {key} must be {kind}, not {value!r}") from None
        opts[key] = value.strip()
    return opts


def _sampling(options: dict[str, str]) -> Sampling:
    s = Sampling()
    if "temperature" in options:
        s = replace(s, temperature=float(options["temperature"]))
    if "top_p" in options:
        s = replace(s, top_p_text=float(options["top_p"]), top_p_images=float(options["top_p"]))
    if "top_p_text" in options:
        s = replace(s, top_p_text=float(options["top_p_text"]))
    if "top_p_images" in options:
        s = replace(s, top_p_images=float(options["top_p_images"]))
    if "max_tokens" in options:
        s = replace(s, max_tokens=int(options["max_tokens"]))
    if "seed" in options:
        s = replace(s, seed=int(options["seed"]))
    return s


@chat_models.register("openai")
def _openai(spec: LLMSpec, **overrides) -> ChatModel:
    from .openai_backend import OpenAIChat

    o = spec.options
    kwargs: dict = {"sampling": _sampling(o)}
    if "timeout" in o:
        kwargs["timeout_s"] = float(o["timeout"])
    if "retries" in o:
        kwargs["retries"] = int(o["retries"])
    if "backoff" in o:
        kwargs["backoff_s"] = float(o["backoff"])
    for key, arg in (("deadline", "deadline_s"), ("run_deadline", "run_deadline_s")):
        if key in o:
            kwargs[arg] = float(o[key])
    if "max_answer" in o:
        kwargs["max_answer_chars"] = int(o["max_answer"])
    kwargs.update(overrides)
    return OpenAIChat(spec.target, **kwargs)


@chat_models.register("replay")
def _replay(spec: LLMSpec, **overrides) -> ChatModel:
    from .cassette import ReplayChat

    return ReplayChat(Path(spec.target))


@chat_models.register("record")
def _record(spec: LLMSpec, **overrides) -> ChatModel:
    from .cassette import RecordingChat

    assert spec.inner is not None
    return RecordingChat(Path(spec.target), create_chat_model(spec.inner, **overrides))


def create_chat_model(spec: str | LLMSpec, **overrides) -> ChatModel:
    """The chat model a spec names. ``offline`` is refused: it selects the deterministic stages instead.

    ``overrides`` go to the live backend's constructor (e.g. ``timeout_s``, ``backoff_s``, ``sleep``).
    """
    parsed = parse_llm_spec(spec) if isinstance(spec, str) else spec
    if parsed.is_offline:
        raise ProbeplanError("--llm offline selects the deterministic stages; a language-model stage needs "
                             f"--llm {SPEC_HELP.replace('offline, ', '')}")
    model = chat_models.create(parsed.backend, spec=parsed, **overrides)
    return model


def chat_model_or_none(spec: str | LLMSpec, **overrides) -> ChatModel | None:
    """``None`` for ``offline``, else the chat model: what a command does with its ``--llm`` option."""
    parsed = parse_llm_spec(spec) if isinstance(spec, str) else spec
    return None if parsed.is_offline else create_chat_model(parsed, **overrides)
