"""Property probing: the :class:`Prober` interface and its registry."""

from .base import ProbeDecision, Prober, probers

__all__ = ["ProbeDecision", "Prober", "probers"]
