"""Keeping API keys out of everything the language-model backends print or store."""

from __future__ import annotations

import re
from typing import Iterable

REDACTED = "[redacted]"

#: Strings that look like credentials: OpenAI-style keys, bearer tokens, ``api_key=…`` pairs,
#: passwords in URLs.
_PATTERNS = (
    re.compile(r"\b(?:sk|pk|rk)-[A-Za-z0-9_\-]{8,}"),
    re.compile(r"(?i)(\bbearer\s+)[A-Za-z0-9._~+/=\-]{8,}"),
    re.compile(r"(?i)(\b(?:api[_-]?key|access[_-]?token|auth(?:orization)?|secret|password)[\"']?\s*[:=]\s*[\"']?)"
               r"[^\s\"',;&]{6,}"),
    re.compile(r"(?i)(\bhttps?://[^/\s:@]+:)[^/\s@]+(@)"),
)


def redact(text: str, secrets: Iterable[str | None] = ()) -> str:
    """``text`` with every given secret and anything that looks like a key replaced by ``[redacted]``."""
    for secret in secrets:
        if secret and len(secret) >= 4:
            text = text.replace(secret, REDACTED)
    for pattern in _PATTERNS:
        text = pattern.sub(lambda m: (m.group(1) if m.groups() else "") + REDACTED
                           + (m.group(2) if m.groups() and len(m.groups()) > 1 else ""), text)
    return text
