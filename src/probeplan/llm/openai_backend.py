"""The ``openai:MODEL`` backend: any server that speaks the chat-completions protocol.

The official SDK talks to api.openai.com, or to ``OPENAI_BASE_URL`` (vLLM,
Ollama, llama.cpp …). Retrying is done here rather than by the SDK so the
count, the delays and the final error message are ours: timeouts, dropped
connections, 429 and 5xx are retried with exponential backoff; any other
error (a bad key, an unknown model) fails at once.
"""

from __future__ import annotations

import os
import time
from typing import Callable

from ..model import ProbeplanError
from .chat import ChatModel, Completion, Message, Sampling

DEFAULT_MODEL = "gpt-4o"
#: Sent when only OPENAI_BASE_URL is set: local servers ignore the key, the SDK insists on one.
LOCAL_SERVER_KEY = "probeplan-local"


class OpenAIChat(ChatModel):
    def __init__(
        self,
        model: str = DEFAULT_MODEL,
        *,
        api_key: str | None = None,
        base_url: str | None = None,
        sampling: Sampling = Sampling(),
        timeout_s: float = 120.0,
        retries: int = 4,
        backoff_s: float = 1.0,
        max_backoff_s: float = 30.0,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        super().__init__()
        import openai

        self.model = model or DEFAULT_MODEL
        self.spec = f"openai:{self.model}"
        self.sampling = sampling
        self.retries = max(0, int(retries))
        self.backoff_s = backoff_s
        self.max_backoff_s = max_backoff_s
        self._sleep = sleep
        key = api_key or os.environ.get("OPENAI_API_KEY") or None
        base = base_url or os.environ.get("OPENAI_BASE_URL") or None
        if key is None:
            if base is None:
                raise ProbeplanError(
                    "the openai backend needs OPENAI_API_KEY, or OPENAI_BASE_URL for an OpenAI-compatible local server")
            key = LOCAL_SERVER_KEY
        self.base_url = base or "https://api.openai.com/v1"
        if not self.base_url.startswith(("http://", "https://")):
            raise ProbeplanError(f"OPENAI_BASE_URL {self.base_url!r} must start with http:// or https://")
        self._openai = openai
        try:
            self._client = openai.OpenAI(api_key=key, base_url=self.base_url, timeout=timeout_s, max_retries=0)
        except Exception as e:  # the SDK and its HTTP client raise their own types for a malformed URL
            raise ProbeplanError(f"cannot use the openai endpoint {self.base_url!r}: {_describe(e)}") from None

    def _request(self, messages: list[Message], images_present: bool) -> dict:
        s = self.sampling
        req: dict = {
            "model": self.model,
            "messages": [m.to_openai() for m in messages],
            "temperature": s.temperature,
            "top_p": s.top_p(images_present),
        }
        if s.max_tokens is not None:
            req["max_tokens"] = s.max_tokens
        if s.seed is not None:
            req["seed"] = s.seed
        return req

    def _retryable(self, exc: Exception) -> bool:
        o = self._openai
        # The SDK raises InternalServerError for every status >= 500.
        return isinstance(exc, (o.APITimeoutError, o.APIConnectionError, o.RateLimitError, o.InternalServerError))

    def _delay(self, attempt: int, exc: Exception) -> float:
        delay = self.backoff_s * (2 ** attempt)
        # A server that says when to come back is believed, within our ceiling.
        response = getattr(exc, "response", None)
        after = response.headers.get("retry-after") if response is not None else None
        if after is not None:
            try:
                delay = float(after)
            except ValueError:
                pass
        return max(0.0, min(delay, self.max_backoff_s))

    def _complete(self, stage: str, messages: list[Message], *, images_present: bool) -> Completion:
        request = self._request(messages, images_present)
        last: Exception | None = None
        for attempt in range(self.retries + 1):
            start = time.perf_counter()
            try:
                response = self._client.chat.completions.create(**request)
            except Exception as exc:
                if not isinstance(exc, self._openai.OpenAIError):
                    raise ProbeplanError(f"stage {stage}: the request to {self.base_url} failed: "
                                         f"{_describe(exc)}") from None
                if not self._retryable(exc):
                    raise ProbeplanError(f"stage {stage}: {self.spec} at {self.base_url} refused the request: "
                                         f"{_describe(exc)}") from None
                last = exc
                if attempt < self.retries:
                    self._sleep(self._delay(attempt, exc))
                continue
            latency = time.perf_counter() - start
            choice = response.choices[0] if response.choices else None
            text = (choice.message.content if choice and choice.message else None) or ""
            usage = response.usage
            return Completion(
                text=text,
                tokens_in=(usage.prompt_tokens or 0) if usage else 0,
                tokens_out=(usage.completion_tokens or 0) if usage else 0,
                model=response.model or self.model,
                latency_s=latency,
            )
        raise ProbeplanError(f"stage {stage}: {self.spec} at {self.base_url} failed after {self.retries + 1} "
                             f"attempt(s): {_describe(last)}")

    def close(self) -> None:
        self._client.close()


def _describe(exc: Exception | None) -> str:
    """One line about an SDK error: the status code when there is one, and the message."""
    if exc is None:
        return "no attempt was made"
    status = getattr(exc, "status_code", None)
    kind = type(exc).__name__
    msg = " ".join(str(getattr(exc, "message", None) or exc).split())
    if len(msg) > 200:
        msg = msg[:200] + "…"
    return f"{kind} (HTTP {status}): {msg}" if status else f"{kind}: {msg}"
