"""A conversation for one stage: ask, parse, and on an unusable answer ask again with a correction.

Multi-turn stages (naming, robot+tree probing, the action generator, the task
planner, replanning) keep one :class:`Conversation`, so each message sees the
earlier turns, as in the paper's prompts.
"""

from __future__ import annotations

from typing import Callable, TypeVar

from ..model import NoUsableAnswer, ProbeplanError, StageFailed
from .chat import ChatModel, ImageLike, Message
from .parsing import ParseFailure
from .templates import render

T = TypeVar("T")


#: How many corrective retries a malformed answer gets before the stage fails.
DEFAULT_CORRECTIONS = 2
#: How much of a failing answer the error message quotes.
QUOTE_CHARS = 160


class Conversation:
    def __init__(self, model: ChatModel, stage: str, *, corrections: int = DEFAULT_CORRECTIONS,
                 system: str | None = None) -> None:
        self.model = model
        self.stage = stage
        self.corrections = max(0, int(corrections))
        self.messages: list[Message] = [Message.system(system if system is not None else render("system"))]
        self.answers: list[str] = []

    def ask(self, parts: list[str | ImageLike] | str, parse: Callable[[str], T]) -> T:
        """Send one user message and return ``parse`` of the answer.

        ``parse`` raises :class:`ParseFailure` for an unusable answer; the model is
        then told what was wrong, up to :attr:`corrections` times, after which the
        stage fails with a :class:`~probeplan.model.NoUsableAnswer` quoting the start of the last answer.
        """
        self.messages.append(Message.user(*([parts] if isinstance(parts, str) else parts)))
        reason: str | None = None
        for attempt in range(self.corrections + 1):
            try:
                answer = self.model.complete(self.stage, self.messages).text
            except StageFailed:
                raise
            except ProbeplanError as e:
                why = f"; the answer before was rejected: {reason}" if reason else ""
                text = str(e) if str(e).startswith(f"stage {self.stage}") else f"stage {self.stage}: {e}"
                raise StageFailed(self.stage, text + why) from None
            self.answers.append(answer)
            self.messages.append(Message.assistant(answer))
            try:
                return parse(answer)
            except ParseFailure as failure:
                reason = failure.reason
                if failure.disagreement:
                    self.model.warnings.append(failure.disagreement)
            if attempt < self.corrections:
                self.model.usage.correction(self.stage)
                self.messages.append(Message.user(render("corrective", reason=reason)))
        quoted = " ".join(answer.split())
        quoted = quoted[:QUOTE_CHARS] + ("…" if len(quoted) > QUOTE_CHARS else "")
        raise NoUsableAnswer(self.stage, f"stage {self.stage}: no usable answer after {self.corrections + 1} attempt(s) "
                             f"({reason}); the last answer began: {quoted!r}")


def free_text(answer: str) -> str:
    """A parser for answers that are read, not checked: anything non-empty."""
    if not answer.strip():
        raise ParseFailure("the answer was empty")
    return answer.strip()
