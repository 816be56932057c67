"""The ``probeplan`` command line.

Each command group lives in its own module and registers itself on :data:`app` (defined in
:mod:`.app`, which the command modules import; none of them imports this package).
Heavy libraries (MuJoCo, unified-planning, the openai SDK) are imported inside
the commands, so ``probeplan --help`` stays fast.
"""

from __future__ import annotations

import sys

import typer

from ..model import ProbeplanError
from .app import app

# Command modules; importing one registers its commands on ``app``.
from . import bench as _bench  # noqa: E402,F401  (first: others add to bench_app)
from . import plan as _plan  # noqa: E402,F401
from . import kb as _kb  # noqa: E402,F401
from . import lab as _lab  # noqa: E402,F401
from . import run as _run  # noqa: E402,F401
from . import vision as _vision  # noqa: E402,F401
from . import calibrate as _calibrate  # noqa: E402,F401
from . import execute as _execute  # noqa: E402,F401


def _click_exception(name: str) -> type[BaseException]:
    """The click exception class ``name`` that typer raises (typer may vendor its own copy of click)."""
    return next(c for c in typer.BadParameter.__mro__ if c.__name__ == name)


def usage_error_line(error: BaseException) -> str:
    """A usage error as one line: the command it concerns, what is wrong, and where the help is."""
    ctx = getattr(error, "ctx", None)
    message = " ".join(str(error.format_message()).split())          # type: ignore[attr-defined]
    if ctx is None:
        return f"probeplan: error: {message}"
    command = ctx.command_path
    where = command.partition(" ")[2]
    return f"probeplan: error: {where + ': ' if where else ''}{message} (see '{command} --help')"


def main() -> None:
    """Entry point: user errors and usage errors become one line on stderr and exit code 2, never a traceback."""
    click_exception = _click_exception("ClickException")
    try:
        code = app(standalone_mode=False)
    except ProbeplanError as e:
        print(f"probeplan: error: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("probeplan: interrupted", file=sys.stderr)
        sys.exit(130)
    except click_exception as e:
        if type(e).__name__ == "NoArgsIsHelpError":                      # a group given no command: its help
            e.show()                                                     # type: ignore[attr-defined]
        else:
            print(usage_error_line(e), file=sys.stderr)
        sys.exit(e.exit_code)                                            # type: ignore[attr-defined]
    except RuntimeError as e:                                            # click's Abort (an unanswered prompt)
        if type(e).__name__ != "Abort":
            raise
        print("probeplan: aborted", file=sys.stderr)
        sys.exit(1)
    sys.exit(code if isinstance(code, int) else 0)


def console() -> None:
    """The ``probeplan`` command: :func:`main`, then a quick exit.

    When a command has finished, everything it made is on disk (outputs are written atomically, the
    knowledge base commits each write). What is left is the interpreter's own teardown, which destroys
    the GL context and every library's objects one by one and takes 0.1–0.2 s of each command here. The
    exit handlers still run (a Ray session, worker pools, temporary folders); the teardown is skipped.
    """
    import atexit
    import os
    import threading

    try:
        main()
        code: object = 0
    except SystemExit as e:
        code = e.code
    if code is not None and not isinstance(code, int):    # sys.exit("message"): the message, exit code 1
        print(code, file=sys.stderr)
        code = 1
    # probeplan's own background threads (opening the GL context, checking the sandbox) finish before the
    # exit handlers take down what they use; a command that failed early may have started one
    for thread in threading.enumerate():
        if thread is not threading.current_thread() and thread.name.startswith("probeplan-"):
            thread.join(timeout=10)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, ValueError):               # a reader that went away, or a closed stream
            pass
    os._exit(code or 0)

