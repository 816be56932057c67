"""Property probing: the :class:`Prober` interface, its registry, and the probers.

``probers.create(name, **options)`` gives a prober by name: ``measured`` (the
offline decision tree over measured deformation, when installed) and the
language-model variants ``image``, ``image+name``, ``robot`` and ``robot+tree``
(``probers.create("robot", model=chat_model)``).
"""

from .base import ProbeDecision, Prober, probers

__all__ = ["ProbeDecision", "Prober", "probers"]
