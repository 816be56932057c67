"""Progress of a run on stderr: a ticked line per finished stage, a spinner or bar while one runs.

stdout is left alone, so ``--json`` output stays clean however the progress is shown. The caller
(the CLI) hands in the console to draw on, so nothing here reaches up into the CLI.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from typing import TYPE_CHECKING, Iterator

if TYPE_CHECKING:  # pragma: no cover
    from rich.console import Console


class Progress:
    """Silent progress: what a library caller or a test gets."""

    @contextmanager
    def stage(self, title: str, bar: bool = False) -> Iterator[None]:
        """Around one stage; with ``bar``, :meth:`objects` calls inside it move a progress bar."""
        yield

    def objects(self, description: str, done: int, total: int) -> None:
        """The property reasoner's callback (:data:`probeplan.reasoner.reasoner.Progress`)."""

    def note(self, text: str) -> None:
        """A one-off remark, e.g. a warning."""


class RichProgress(Progress):
    """Drawn with rich on stderr (only one live display at a time: a spinner, or the bar)."""

    def __init__(self, console: "Console") -> None:
        self.console = console
        self._bar = None
        self._task = None

    @contextmanager
    def stage(self, title: str, bar: bool = False) -> Iterator[None]:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, SpinnerColumn, TextColumn, \
            TimeElapsedColumn

        start = time.perf_counter()
        if bar:
            self._bar = Bar(SpinnerColumn(), TextColumn("{task.description}"), BarColumn(bar_width=24),
                            MofNCompleteColumn(), TimeElapsedColumn(), console=self.console, transient=True)
            self._task = self._bar.add_task(title, total=None)
            with self._bar:
                yield
            self._bar = None
        else:
            with self.console.status(f"{title} …"):
                yield
        self.console.print(f"[green]✓[/green] {title} [dim]({time.perf_counter() - start:.1f} s)[/dim]")

    def objects(self, description: str, done: int, total: int) -> None:
        if self._bar is not None:
            self._bar.update(self._task, description=description, completed=done, total=total)

    def note(self, text: str) -> None:
        self.console.print(text, markup=False, highlight=False)
