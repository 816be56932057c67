"""The ``probeplan`` Typer application, which every command module adds its commands to.

It lives apart from the package's ``__init__`` so that a command module imports
only this (never the package that imports the command modules): the CLI has no
import cycle.
"""

from __future__ import annotations

from typing import Annotated

import typer

from . import conventions

conventions.install()

app = typer.Typer(
    name="probeplan",
    help="Learn the physical properties of unseen objects by acting on them, then plan with them.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
)


def _print_version(value: bool) -> None:
    if value:
        from .. import __version__

        print(f"probeplan {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: Annotated[bool, typer.Option(
        "--version", callback=_print_version, is_eager=True, help="Print the version and exit.")] = False) -> None:
    """Learn the physical properties of unseen objects by acting on them, then plan with them."""


@app.command()
def version() -> None:
    """Print the probeplan version."""
    from .. import __version__

    print(__version__)
