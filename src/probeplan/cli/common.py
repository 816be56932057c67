"""Small helpers shared by the command modules."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Callable

import typer

if TYPE_CHECKING:
    from rich.console import Console

_console: "Console | None" = None


def __getattr__(name: str) -> Any:
    # ``console`` (rich, on stderr) is made on first use: a quiet run never pays for importing rich
    global _console
    if name == "console":
        if _console is None:
            from rich.console import Console

            _console = Console(stderr=True)
        return _console
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

#: ``--force``, for every command that writes a folder of results (see :mod:`probeplan.outputs`).
ForceOption = Annotated[bool, typer.Option(
    "--force", help="Write into an --out folder that holds files probeplan did not write (they are left as they "
                    "are); an earlier run's files are replaced either way.")]


def _default(o: Any) -> Any:
    if isinstance(o, Path):
        return str(o)
    # A numpy value can only exist once numpy is imported; looking it up here keeps numpy out of start-up.
    np = sys.modules.get("numpy")
    if np is not None:
        if isinstance(o, np.integer):
            return int(o)
        if isinstance(o, np.floating):
            return float(o)
        if isinstance(o, np.ndarray):
            return o.tolist()
    if isinstance(o, (set, frozenset)):
        return sorted(o)
    if hasattr(o, "value"):
        return o.value
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def dumps(data: Any) -> str:
    return json.dumps(data, indent=2, default=_default)


def emit(data: dict, as_json: bool, human: Callable[[dict], None]) -> None:
    """Print ``data`` as JSON on stdout, or call ``human`` to show it to a person."""
    if as_json:
        sys.stdout.write(dumps(data) + "\n")
    else:
        human(data)
