"""The knowledge base K (paper Sec. 3, Alg. 1): objects whose physical properties are already known.

The property reasoner looks an object up by its base name; a hit skips probing,
a miss is probed and the result is stored back with its evidence.
"""

from __future__ import annotations

from .entry import EXPORT_FORMAT, Entry, Provenance
from .location import ENV_VAR, default_kb_path, resolve_kb_path
from .schema import SCHEMA_VERSION
from .store import KnowledgeBase, parse_export

__all__ = [
    "EXPORT_FORMAT", "ENV_VAR", "SCHEMA_VERSION", "Entry", "KnowledgeBase", "Provenance",
    "default_kb_path", "parse_export", "resolve_kb_path",
]
