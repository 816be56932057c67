"""The chat-model interface every language-model backend implements.

A conversation is a list of :class:`Message` values; a user message may carry
PNG images between its text parts (a label, then the image it labels). A
backend answers with a :class:`Completion`. Every call names the pipeline
*stage* it serves, so usage can be counted per stage and a cassette can keep
one queue of answers per stage.
"""

from __future__ import annotations

import abc
import base64
import io
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Sequence, Union

import numpy as np

from ..model import ProbeplanError
from .usage import UsageLedger

#: The stable stage names: cassettes, usage reports and the docs use exactly these.
STAGES: tuple[str, ...] = (
    "name_objects",     # two messages: scene description, then the object list
    "probe",            # one message per probe (robot+tree: three or four turns)
    "predicates",       # the Object and Box dataclasses
    "actions",          # two messages: which properties matter, then the Action class
    "initial_state",    # Object instantiations
    "goal_state",       # the goal as a Markdown table
    "task_plan",        # two messages: understanding of the script, then the plan block
    "replan_actions",   # two messages: analysis of the execution result, then a revised Action class
    "replan_plan",      # the revised plan block
)

Role = Literal["system", "user", "assistant"]
_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@dataclass(frozen=True)
class PngImage:
    """An image as PNG bytes, ready to be sent as a base64 data URL."""

    data: bytes

    def data_url(self) -> str:
        return "data:image/png;base64," + base64.b64encode(self.data).decode("ascii")


ImageLike = Union[PngImage, np.ndarray, bytes, Path]


def to_png(image: ImageLike) -> PngImage:
    """Accept an H×W(×3|4) array (uint8, or float in [0, 1]), PNG/JPEG bytes or a file path."""
    from PIL import Image

    if isinstance(image, PngImage):
        return image
    if isinstance(image, Path):
        try:
            image = image.read_bytes()
        except OSError as e:
            raise ProbeplanError(f"cannot read image {image}: {e.strerror}") from None
    if isinstance(image, (bytes, bytearray)):
        data = bytes(image)
        if data.startswith(_PNG_MAGIC):
            return PngImage(data)
        try:
            pil = Image.open(io.BytesIO(data))
            pil.load()
        except Exception:
            raise ProbeplanError("image bytes are neither PNG nor another format Pillow can read") from None
    elif isinstance(image, np.ndarray):
        arr = image
        if arr.dtype != np.uint8:
            # Float images are taken as [0, 1]; clip so rounding noise cannot wrap around.
            arr = (np.clip(arr.astype(float), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
        if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[2] not in (1, 3, 4)):
            raise ProbeplanError(f"an image must be H×W, H×W×3 or H×W×4, not shape {arr.shape}")
        pil = Image.fromarray(arr[:, :, 0] if arr.ndim == 3 and arr.shape[2] == 1 else arr)
    else:
        raise ProbeplanError(f"not an image: {type(image).__name__}")
    buf = io.BytesIO()
    pil.save(buf, format="PNG")
    return PngImage(buf.getvalue())


Part = Union[str, PngImage]


@dataclass(frozen=True)
class Message:
    """One turn of a conversation: text parts and images, in order."""

    role: Role
    parts: tuple[Part, ...]

    @classmethod
    def system(cls, text: str) -> "Message":
        return cls("system", (text,))

    @classmethod
    def assistant(cls, text: str) -> "Message":
        return cls("assistant", (text,))

    @classmethod
    def user(cls, *parts: str | ImageLike) -> "Message":
        """``Message.user("Before the push:", img1, "After recovery:", img2)``."""
        return cls("user", tuple(p if isinstance(p, str) else to_png(p) for p in parts))

    @property
    def text(self) -> str:
        return "\n".join(p for p in self.parts if isinstance(p, str))

    @property
    def images(self) -> list[PngImage]:
        return [p for p in self.parts if isinstance(p, PngImage)]

    def to_openai(self) -> dict:
        """The chat-completions wire form: plain text, or text and ``image_url`` parts."""
        if not self.images:
            return {"role": self.role, "content": self.text}
        content = []
        for p in self.parts:
            if isinstance(p, str):
                content.append({"type": "text", "text": p})
            else:
                content.append({"type": "image_url", "image_url": {"url": p.data_url()}})
        return {"role": self.role, "content": content}

    def summary(self) -> dict:
        """What a cassette keeps of a message: the text and how many images it carried."""
        return {"role": self.role, "text": self.text, "images": len(self.images)}


def has_images(messages: Sequence[Message]) -> bool:
    return any(m.images for m in messages)


@dataclass(frozen=True)
class Completion:
    """One answer of a model."""

    text: str
    tokens_in: int = 0
    tokens_out: int = 0
    model: str = ""
    latency_s: float = 0.0


@dataclass(frozen=True)
class Sampling:
    """Sampling settings. The defaults are the paper's: temperature 0.2; top-p 0.7 for text, 0.1 with images."""

    temperature: float = 0.2
    top_p_text: float = 0.7
    top_p_images: float = 0.1
    max_tokens: int | None = None
    seed: int | None = None

    def top_p(self, images_present: bool) -> float:
        return self.top_p_images if images_present else self.top_p_text


def check_stage(stage: str) -> None:
    if stage not in STAGES:
        raise ProbeplanError(f"unknown language-model stage {stage!r} (known: {', '.join(STAGES)})")


#: The longest answer any backend may return (characters), unless its spec says otherwise
#: (``openai:MODEL?max_answer=N``). A longer one fails its stage and is never re-sent.
MAX_ANSWER_CHARS = 200_000


class ChatModel(abc.ABC):
    """A language model that answers conversations; subclasses implement :meth:`_complete`.

    :meth:`complete` checks the stage name, counts the call, its tokens and its cost (from the price
    table, :mod:`probeplan.llm.pricing`) in :attr:`usage`, and writes it to the attached
    :class:`~probeplan.llm.transcript.Transcript`, if any — a call that fails too.
    """

    #: The spec string that created this model, e.g. ``openai:gpt-4o``; shown in reports.
    spec: str = ""

    def __init__(self) -> None:
        self.usage = UsageLedger()
        self.transcript = None          # a Transcript, attached by the run
        self.warnings: list[str] = []   # answers that contradicted a measurement or K (the run reports them)
        self._prices = None

    @property
    def prices(self):
        """The price table (loaded on first use; ``$PROBEPLAN_PRICES`` overrides the shipped one)."""
        if self._prices is None:
            from .pricing import load_prices

            self._prices = load_prices()
        return self._prices

    def complete(self, stage: str, messages: Sequence[Message], *, images_present: bool | None = None) -> Completion:
        check_stage(stage)
        if images_present is None:
            images_present = has_images(messages)
        start = time.perf_counter()
        try:
            completion = self._complete(stage, list(messages), images_present=images_present)
        except Exception as e:
            if self.transcript is not None:
                self.transcript.record(stage, messages, None, error=str(e) or type(e).__name__)
            raise
        cap = getattr(self, "max_answer_chars", MAX_ANSWER_CHARS)
        if len(completion.text) > cap:
            error = (f"stage {stage}: the answer has {len(completion.text)} characters, more than the "
                     f"cap of {cap}; it was not used")
            if self.transcript is not None:
                self.transcript.record(stage, messages, None, error=error)
            raise ProbeplanError(error)
        if not completion.latency_s:
            completion = Completion(completion.text, completion.tokens_in, completion.tokens_out,
                                    completion.model, time.perf_counter() - start)
        cost = self.prices.cost(completion.model or self.spec, completion.tokens_in, completion.tokens_out)
        self.usage.add(stage, completion.tokens_in, completion.tokens_out, cost,
                       model=completion.model or self.spec)
        if self.transcript is not None:
            self.transcript.record(stage, messages, completion,
                                   cost_usd=round(cost, 8) if cost is not None else None)
        return completion

    def unused_answers(self) -> dict[str, int]:
        """Answers a replayed cassette holds that the run never asked for, per stage (none for a live model)."""
        return {}

    @abc.abstractmethod
    def _complete(self, stage: str, messages: list[Message], *, images_present: bool) -> Completion:
        """Answer the last user message of ``messages``."""

    def close(self) -> None:
        """Release connections or flush files."""

    def usage_report(self) -> dict:
        """The run JSON's ``llm`` field: calls, tokens, corrections and cost, in total and per stage."""
        return {"backend": self.spec, **self.usage.to_dict(), "prices": self.prices.to_dict()}
