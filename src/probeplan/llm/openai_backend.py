"""The ``openai:MODEL`` backend: any server that speaks the chat-completions protocol.

The official SDK talks to api.openai.com, or to ``OPENAI_BASE_URL`` (vLLM,
Ollama, llama.cpp …). Retrying is done here rather than by the SDK so the
count, the delays and the final error message are ours: timeouts, dropped
connections, 429 and 5xx are retried with exponential backoff; any other
error (a bad key, an unknown model) fails at once.

Limits, each with a documented default that the ``--llm`` spec can override:

- ``deadline`` (default 300 s): an overall wall-clock deadline per call, over every
  attempt and backoff; a server that drips its answer a byte at a time is cut off at
  the deadline (``timeout``, default 120 s, is only the SDK's per-read limit);
- ``run_deadline`` (default 3600 s): all calls of one model (one run) together;
- ``max_answer`` (default 200 000 characters, :data:`~probeplan.llm.chat.MAX_ANSWER_CHARS`):
  a longer answer fails the stage (it is never re-sent in a corrective retry), and
  the HTTP body is read only up to a matching byte limit.

A reply that is not the protocol's JSON (not JSON at all, no ``choices``, a
``content`` that is not text) fails the stage with a one-line error. The API key,
and anything that looks like a key, is redacted from every message this backend
produces (:func:`~probeplan.llm.redact.redact`) and from the answers it returns.
"""

from __future__ import annotations

import json
import os
import threading
import time
from typing import Callable

from ..model import ProbeplanError
from .chat import MAX_ANSWER_CHARS, ChatModel, Completion, Message, Sampling
from .redact import redact

DEFAULT_MODEL = "gpt-4o"
#: Sent when only OPENAI_BASE_URL is set: local servers ignore the key, the SDK insists on one.
LOCAL_SERVER_KEY = "probeplan-local"
DEFAULT_DEADLINE_S = 300.0
DEFAULT_RUN_DEADLINE_S = 3600.0


class _DeadlinePassed(Exception):
    pass


class _TooLarge(Exception):
    pass


class OpenAIChat(ChatModel):
    def __init__(
        self,
        model: str = DEFAULT_MODEL,
        *,
        api_key: str | None = None,
        base_url: str | None = None,
        sampling: Sampling = Sampling(),
        timeout_s: float = 120.0,
        deadline_s: float = DEFAULT_DEADLINE_S,
        run_deadline_s: float = DEFAULT_RUN_DEADLINE_S,
        max_answer_chars: int = MAX_ANSWER_CHARS,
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
        for label, value in (("timeout", timeout_s), ("deadline", deadline_s), ("run_deadline", run_deadline_s),
                             ("max_answer", max_answer_chars)):
            if not (isinstance(value, (int, float)) and value == value and 0 < value < float("inf")):
                raise ProbeplanError(f"--llm option {label} must be a positive finite number, not {value!r}")
        self.timeout_s = float(timeout_s)
        self.deadline_s = float(deadline_s)
        self.run_deadline_s = float(run_deadline_s)
        self.max_answer_chars = int(max_answer_chars)
        # UTF-8 takes at most 4 bytes a character; JSON escapes of control characters take 6.
        self.max_body_bytes = 6 * self.max_answer_chars + 65536
        self._run_end = time.monotonic() + self.run_deadline_s
        key = api_key or os.environ.get("OPENAI_API_KEY") or None
        base = base_url or os.environ.get("OPENAI_BASE_URL") or None
        if key is None:
            if base is None:
                raise ProbeplanError(
                    "the openai backend needs OPENAI_API_KEY, or OPENAI_BASE_URL for an OpenAI-compatible local server")
            key = LOCAL_SERVER_KEY
        self._secrets = (key, api_key, os.environ.get("OPENAI_API_KEY"))
        url = base or "https://api.openai.com/v1"
        self.base_url = self._redact(url)     # the form that is shown; the client gets the real one
        if not url.startswith(("http://", "https://")):
            raise ProbeplanError(f"OPENAI_BASE_URL {self.base_url!r} must start with http:// or https://")
        self._openai = openai
        try:
            self._client = openai.OpenAI(api_key=key, base_url=url, timeout=timeout_s, max_retries=0)
        except Exception as e:  # the SDK and its HTTP client raise their own types for a malformed URL
            raise ProbeplanError(self._redact(f"cannot use the openai endpoint {self.base_url!r}: "
                                              f"{_describe(e)}")) from None

    def _redact(self, text: str) -> str:
        return redact(text, self._secrets)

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

    def _read(self, request: dict, deadline: float) -> bytes:
        """One HTTP attempt, its body read at most up to the size cap and never past ``deadline``.

        The request runs in a helper thread so that a server that keeps the connection busy (a
        byte every few seconds, within the per-read timeout) cannot hold the call past the deadline.
        """
        result: dict = {}
        opened: dict = {}

        def work() -> None:
            try:
                timeout = max(0.05, min(self.timeout_s, deadline - time.monotonic()))
                with self._client.chat.completions.with_streaming_response.create(**request, timeout=timeout) as r:
                    opened["response"] = r
                    chunks, total = [], 0
                    for chunk in r.iter_bytes():
                        total += len(chunk)
                        if total > self.max_body_bytes:
                            raise _TooLarge(total)
                        if time.monotonic() > deadline:
                            raise _DeadlinePassed()
                        chunks.append(chunk)
                    result["body"] = b"".join(chunks)
            except BaseException as e:  # handed to the caller's thread
                result["error"] = e

        worker = threading.Thread(target=work, name="probeplan-openai", daemon=True)
        worker.start()
        worker.join(max(0.0, deadline - time.monotonic()))
        if worker.is_alive():
            response = opened.get("response")
            if response is not None:
                try:
                    response.close()
                except Exception:
                    pass
            raise _DeadlinePassed()
        if "error" in result:
            raise result["error"]
        return result["body"]

    def _complete(self, stage: str, messages: list[Message], *, images_present: bool) -> Completion:
        request = self._request(messages, images_present)
        start_call = time.monotonic()
        call_end = start_call + self.deadline_s
        deadline = min(call_end, self._run_end)
        which = "per call" if call_end <= self._run_end else "for the whole run"
        limit = self.deadline_s if call_end <= self._run_end else self.run_deadline_s
        where = f"stage {stage}: {self.spec} at {self.base_url}"
        last: Exception | None = None
        for attempt in range(self.retries + 1):
            if time.monotonic() >= deadline:
                break
            start = time.perf_counter()
            try:
                body = self._read(request, deadline)
            except _DeadlinePassed:
                raise ProbeplanError(f"{where} gave no complete answer within the deadline of {limit:g} s "
                                     f"{which}") from None
            except _TooLarge:
                raise ProbeplanError(f"{where}: the answer is larger than {self.max_body_bytes} bytes "
                                     f"(max_answer {self.max_answer_chars} characters); it was not used") from None
            except Exception as exc:
                if not isinstance(exc, self._openai.OpenAIError):
                    raise ProbeplanError(self._redact(f"stage {stage}: the request to {self.base_url} failed: "
                                                      f"{_describe(exc)}")) from None
                if not self._retryable(exc):
                    raise ProbeplanError(self._redact(f"{where} refused the request: {_describe(exc)}")) from None
                last = exc
                if attempt < self.retries:
                    self._sleep(min(self._delay(attempt, exc), max(0.0, deadline - time.monotonic())))
                continue
            return self._completion(where, body, time.perf_counter() - start)
        if last is None:
            raise ProbeplanError(f"{where} gave no complete answer within the deadline of {limit:g} s {which}")
        raise ProbeplanError(self._redact(f"{where} failed after {attempt + 1} attempt(s): {_describe(last)}"))

    def _completion(self, where: str, body: bytes, latency: float) -> Completion:
        """The answer in a chat-completions reply, or a clean error for anything else."""
        def bad(why: str) -> ProbeplanError:
            start = " ".join(body[:120].decode("utf-8", "replace").split())
            return ProbeplanError(self._redact(f"{where}: malformed reply ({why}); it began: {start!r}"))

        try:
            data = json.loads(body)
        except (ValueError, RecursionError):
            raise bad("not JSON") from None
        if not isinstance(data, dict):
            raise bad(f"a JSON {type(data).__name__}, not an object")
        choices = data.get("choices")
        if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
            raise bad("no choices")
        message = choices[0].get("message")
        if not isinstance(message, dict):
            raise bad("the first choice has no message")
        content = message.get("content")
        if isinstance(content, list):      # content parts, as some servers send them
            texts = [p.get("text") for p in content if isinstance(p, dict)]
            if not all(isinstance(t, str) for t in texts):
                raise bad("content parts without text")
            content = "".join(texts)
        if content is not None and not isinstance(content, str):
            raise bad(f"the content is a {type(content).__name__}, not text")
        text = content or ""
        if len(text) > self.max_answer_chars:
            raise ProbeplanError(f"{where}: the answer has {len(text)} characters, more than max_answer "
                                 f"{self.max_answer_chars}; it was not used")
        usage = data.get("usage") if isinstance(data.get("usage"), dict) else {}

        def count(key: str) -> int:
            value = usage.get(key)
            return value if isinstance(value, int) and value >= 0 else 0

        model = data.get("model") if isinstance(data.get("model"), str) else self.model
        for secret in self._secrets:     # a server that echoes the key back must not get it stored
            if secret and secret != LOCAL_SERVER_KEY and len(secret) >= 4:
                text = text.replace(secret, "[redacted]")
        return Completion(text=text,
                          tokens_in=count("prompt_tokens"), tokens_out=count("completion_tokens"),
                          model=model[:200], latency_s=latency)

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
