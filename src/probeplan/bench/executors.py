"""Executors: where a sweep's trials run. Reached by name through :data:`executors`.

``local`` is a process pool on this machine (one process when ``workers == 1``,
which keeps tracebacks and debuggers simple); ``ray`` sends trials to a Ray
cluster, or to a Ray instance it starts on this machine when no address is
given. Both yield each trial's record as soon as it finishes, so the harness
can store it before the next one ends.
"""

from __future__ import annotations

import abc
import logging
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing import get_context
from typing import Callable, Iterator, Sequence, TypeVar

from ..model import ProbeplanError
from ..registry import Registry

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


class Executor(abc.ABC):
    name: str = "executor"

    def __init__(self, workers: int | None = None) -> None:
        if workers is not None and workers < 1:
            raise ProbeplanError(f"--workers must be at least 1, not {workers}")
        self.workers = workers

    @abc.abstractmethod
    def map_unordered(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        """Run ``fn`` on every item; yield each result as it finishes. ``fn`` must be importable by name."""

    def describe(self) -> dict:
        return {"executor": self.name, "workers": self.workers}

    def close(self) -> None:
        """Release the pool or the cluster connection."""

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: Executors by name: ``executors.create("local", workers=2)``.
executors: Registry[Executor] = Registry("executor")


@executors.register("local")
class LocalExecutor(Executor):
    name = "local"

    def __init__(self, workers: int | None = None, address: str | None = None) -> None:
        if address:
            raise ProbeplanError("--address is for --executor ray; the local executor runs on this machine")
        super().__init__(workers or default_workers())

    def map_unordered(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        if self.workers == 1 or len(items) <= 1:
            for item in items:
                yield fn(item)
            return
        # spawn, not fork: the parent may hold threads (progress display) and renderer state
        # that a forked child must not inherit.
        pool = ProcessPoolExecutor(max_workers=min(self.workers, len(items)), mp_context=get_context("spawn"))
        finished = False
        try:
            pending = {pool.submit(fn, item) for item in items}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    yield fut.result()
            finished = True
        finally:
            if not finished:
                # Interrupted: drop queued trials and stop running ones at once (their results could
                # no longer be stored; the next run does them again). The pool has no public way to
                # stop its workers, so they are terminated through its process table.
                for proc in list((getattr(pool, "_processes", None) or {}).values()):
                    proc.terminate()
            pool.shutdown(wait=finished, cancel_futures=True)


def _check_reachable(address: str, timeout_s: float = 3.0) -> None:
    """Fail fast on a cluster address nothing listens at (Ray itself keeps retrying for minutes)."""
    import socket

    if address == "auto":
        return
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        raise ProbeplanError(f"--address {address!r}: expected HOST:PORT, ray://HOST:PORT or auto")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as e:
        raise ProbeplanError(f"--address {address}: no Ray cluster answers there ({e.strerror or e})") from None


@executors.register("ray")
class RayExecutor(Executor):
    """Trials as Ray tasks. Every node needs probeplan installed (``pip install 'probeplan[ray]'``)."""

    name = "ray"

    def __init__(self, workers: int | None = None, address: str | None = None) -> None:
        super().__init__(workers)
        self.address = address or None
        try:
            import ray
        except ImportError:
            raise ProbeplanError("--executor ray needs Ray: pip install 'probeplan[ray]'") from None
        self._ray = ray
        self._started = False
        if self.address:
            _check_reachable(self.address)
        if not ray.is_initialized():
            kwargs: dict = {"include_dashboard": False, "logging_level": logging.WARNING, "log_to_driver": False}
            if self.address:
                kwargs["address"] = self.address
            else:
                kwargs["num_cpus"] = self.workers or default_workers()
            try:
                ray.init(**kwargs)
            except (ConnectionError, RuntimeError, ValueError) as e:
                where = self.address or "a local Ray instance"
                raise ProbeplanError(f"cannot start or reach {where}: {str(e).splitlines()[0]}") from None
            self._started = True

    def describe(self) -> dict:
        cpus = int(self._ray.cluster_resources().get("CPU", 0)) if self._ray.is_initialized() else 0
        return {"executor": self.name, "workers": self.workers or cpus, "address": self.address or "local",
                "cluster_cpus": cpus}

    def map_unordered(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=0)(fn)
        # Keep a bounded number of tasks in flight so an interrupted sweep leaves little queued work behind.
        limit = self.workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        queue = list(items)
        pending: list = []
        try:
            while queue or pending:
                while queue and len(pending) < 2 * limit:
                    pending.append(remote.remote(queue.pop(0)))
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    yield ray.get(ref)
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)

    def close(self) -> None:
        if self._started and self._ray.is_initialized():
            self._ray.shutdown()
            self._started = False
