"""The knowledge base K (paper Sec. 3, Alg. 1): objects whose physical properties are already known.

The property reasoner looks an object up by its base name and its measured
signature; a name may hold several variants (look-alikes). What a hit is worth
depends on the policy (:mod:`.policy`): trusted as in the paper, checked by the
robot first, or ignored. A miss is probed and the result is stored back with
its evidence and signature.
"""

from __future__ import annotations

from .entry import EXPORT_FORMAT, Entry, Provenance
from .location import ENV_VAR, default_kb_path, resolve_kb_path
from .policy import POLICY_ENV_VAR, KbPolicy, resolve_policy
from .schema import SCHEMA_VERSION
from .store import KnowledgeBase, Match, parse_export

__all__ = [
    "EXPORT_FORMAT", "ENV_VAR", "POLICY_ENV_VAR", "SCHEMA_VERSION", "Entry", "KbPolicy", "KnowledgeBase", "Match",
    "Provenance", "default_kb_path", "parse_export", "resolve_kb_path", "resolve_policy",
]
