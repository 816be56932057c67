"""A tiny factory of named backends, so every stage reaches its implementations by name.

Each kind of backend (planners, language models, labs, detectors, …) owns one
:class:`Registry`. Implementations register themselves with a decorator and are
created by name, with the same error for every unknown name.
"""

from __future__ import annotations

from typing import Callable, Generic, TypeVar

from .model import ProbeplanError

T = TypeVar("T")


class Registry(Generic[T]):
    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._factories: dict[str, Callable[..., T]] = {}

    def register(self, name: str) -> Callable[[Callable[..., T]], Callable[..., T]]:
        def deco(factory: Callable[..., T]) -> Callable[..., T]:
            self._factories[name] = factory
            return factory
        return deco

    def names(self) -> list[str]:
        return sorted(self._factories)

    def create(self, name: str, **kwargs) -> T:
        try:
            factory = self._factories[name]
        except KeyError:
            raise ProbeplanError(f"unknown {self.kind} {name!r} (known: {', '.join(self.names()) or 'none'})") from None
        return factory(**kwargs)
