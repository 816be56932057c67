"""How much a knowledge-base hit is worth: ``--kb-policy trust|confirm|probe`` (or ``$PROBEPLAN_KB_POLICY``).

- ``trust``: the paper's Alg. 1 — a name hit is used as stored, with a warning
  when the name has several variants or the measured size and colour do not
  fit the entry;
- ``confirm`` (the default): the robot checks a name hit before using it; a
  check that agrees uses the entry, one that disagrees decides afresh and
  stores a new variant (a look-alike);
- ``probe``: K is not used for deciding, only filled.
"""

from __future__ import annotations

import os
from enum import Enum

from ..model import ProbeplanError

#: The environment variable that sets the policy when ``--kb-policy`` is not given.
POLICY_ENV_VAR = "PROBEPLAN_KB_POLICY"


class KbPolicy(str, Enum):
    TRUST = "trust"
    CONFIRM = "confirm"
    PROBE = "probe"

    @classmethod
    def parse(cls, text: str, what: str = "--kb-policy") -> "KbPolicy":
        key = str(text).strip().lower()
        for p in cls:
            if p.value == key:
                return p
        raise ProbeplanError(f"{what} {text!r}: expected one of {', '.join(p.value for p in cls)}")


DEFAULT_POLICY = KbPolicy.CONFIRM


def resolve_policy(value: str | KbPolicy | None = None) -> KbPolicy:
    """``value`` if given, else ``$PROBEPLAN_KB_POLICY`` if set and non-empty, else ``confirm``."""
    if isinstance(value, KbPolicy):
        return value
    if value is not None and str(value).strip():
        return KbPolicy.parse(value)
    env = os.environ.get(POLICY_ENV_VAR, "").strip()
    if env:
        return KbPolicy.parse(env, f"${POLICY_ENV_VAR}")
    return DEFAULT_POLICY
