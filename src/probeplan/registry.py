"""Named backends, found through one lazy table per kind.

Each kind of backend (planners, language models, labs, detectors, probers, …)
owns one :class:`Registry`: a table from a name to where its factory lives,
``"package.module:factory"``. Nothing is imported until a name is created, so
listing or choosing a backend never loads the others, and no module has to be
imported for its side effects.

A registry refuses a name given twice, whether by this package, by a
``@registry.register`` decorator or by another package (the entry points of
other packages are read when the names are listed, or when a name this
package does not define is asked for). Other packages add
backends without touching this one through an entry-point group (the
registry's ``group``, e.g. ``probeplan.planners``)::

    [project.entry-points."probeplan.planners"]
    my-planner = "my_package.planner:create"

The factory is called with the options of :meth:`Registry.create` and returns
the backend; see the README's "Adding a backend" for a complete example.
"""

from __future__ import annotations

import importlib
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Callable, Generic, TypeVar

from .model import ProbeplanError

if TYPE_CHECKING:
    from importlib import metadata

T = TypeVar("T")

#: The entry-point group of each registry kind that other packages may extend.
GROUPS = {
    "planner": "probeplan.planners",
    "lab": "probeplan.labs",
    "language-model backend": "probeplan.chat_backends",
    "detector": "probeplan.detectors",
    "prober": "probeplan.probers",
}


@lru_cache(maxsize=1)
def _entry_points() -> dict[str, list[metadata.EntryPoint]]:
    """Every installed package's entry points in probeplan's groups, read once per process."""
    from importlib import metadata     # here: importing it costs more than most runs spend on their backends

    everything = metadata.entry_points()
    return {group: list(everything.select(group=group)) for group in GROUPS.values()}


class DuplicateName(ProbeplanError):
    """Two backends of one kind claim the same name."""


def _load(target: str) -> Callable[..., Any]:
    module, _, attr = target.partition(":")
    obj: Any = importlib.import_module(module)
    for part in attr.split(".") if attr else ():
        obj = getattr(obj, part)
    if not callable(obj):
        raise ProbeplanError(f"{target} is not a factory")
    return obj  # type: ignore[no-any-return]


class Registry(Generic[T]):
    """Names → factories of one kind of backend, loaded on first use."""

    def __init__(self, kind: str, builtins: dict[str, str] | None = None, group: str | None = None) -> None:
        self.kind = kind
        self.group = group if group is not None else GROUPS.get(kind)
        self._targets: dict[str, str] = {}                    # name → "module:factory", not imported yet
        self._factories: dict[str, Callable[..., T]] = {}     # name → factory, imported
        self._origin: dict[str, str] = {}                     # name → who declared it, for the duplicate error
        self._scanned = self.group is None
        for name, target in (builtins or {}).items():
            self.declare(name, target)

    def declare(self, name: str, target: str, origin: str = "probeplan") -> None:
        """Make ``name`` create ``target`` (``"module:factory"``), imported when first asked for."""
        self._refuse_taken(name, origin, target)
        self._targets[name] = target
        self._origin[name] = f"{origin} ({target})"

    def register(self, name: str) -> Callable[[Callable[..., T]], Callable[..., T]]:
        """Decorator: register ``factory`` as ``name`` right away (tests and scripts; modules use the table)."""
        def deco(factory: Callable[..., T]) -> Callable[..., T]:
            if self._factories.get(name) is factory:
                return factory
            target = f"{factory.__module__}:{factory.__qualname__}"
            if self._targets.get(name) != target:
                self._refuse_taken(name, factory.__module__, target)
            self._targets.pop(name, None)
            self._factories[name] = factory
            self._origin.setdefault(name, f"{factory.__module__} ({target})")
            return factory
        return deco

    def unregister(self, name: str) -> None:
        """Forget ``name`` (a test that registered a backend of its own cleans up with this)."""
        self._targets.pop(name, None)
        self._factories.pop(name, None)
        self._origin.pop(name, None)

    def _refuse_taken(self, name: str, origin: str, target: str) -> None:
        if name in self._targets or name in self._factories:
            raise DuplicateName(f"{self.kind} {name!r} is defined twice: by {self._origin.get(name, '?')} "
                                f"and by {origin} ({target})")

    def _scan(self) -> None:
        """Declare the names other installed packages add through the entry-point group (once)."""
        if self._scanned:
            return
        self._scanned = True
        assert self.group is not None
        for ep in _entry_points().get(self.group, []):
            dist = ep.dist.name if ep.dist is not None else "an installed package"
            self.declare(ep.name, ep.value, origin=f"{dist} (entry point {self.group})")

    def names(self) -> list[str]:
        self._scan()
        return sorted(set(self._targets) | set(self._factories))

    def __contains__(self, name: object) -> bool:
        if not isinstance(name, str):
            return False
        if name in self._factories or name in self._targets:
            return True
        return name in self.names()

    def factory(self, name: str) -> Callable[..., T]:
        """The factory registered as ``name``, imported now if it was not yet.

        The entry points of other packages are read only for a name this package does not define.
        """
        if name not in self._factories and name not in self._targets:
            self._scan()
        if name in self._factories:
            return self._factories[name]
        target = self._targets.get(name)
        if target is None:
            raise ProbeplanError(f"unknown {self.kind} {name!r} (known: {', '.join(self.names()) or 'none'})")
        try:
            factory = _load(target)
        except ImportError as e:
            raise ProbeplanError(f"{self.kind} {name!r} cannot be loaded from {target}: {e}") from None
        except AttributeError:
            raise ProbeplanError(f"{self.kind} {name!r}: {target} does not exist") from None
        self._targets.pop(name, None)
        self._factories[name] = factory
        return factory

    def create(self, name: str, **kwargs: Any) -> T:
        return self.factory(name)(**kwargs)
