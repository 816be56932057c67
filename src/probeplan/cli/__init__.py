"""The ``probeplan`` command line.

Each command group lives in its own module and registers itself on :data:`app`.
Heavy libraries (MuJoCo, unified-planning, the openai SDK) are imported inside
the commands, so ``probeplan --help`` stays fast.
"""

from __future__ import annotations

import sys

import typer

from ..model import ProbeplanError

app = typer.Typer(
    name="probeplan",
    help="Learn the physical properties of unseen objects by acting on them, then plan with them.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

@app.command()
def version() -> None:
    """Print the probeplan version."""
    from .. import __version__

    print(__version__)


# Command modules; importing one registers its commands on ``app``.
from . import bench as _bench  # noqa: E402,F401  (first: others add to bench_app)
from . import plan as _plan  # noqa: E402,F401
from . import kb as _kb  # noqa: E402,F401
from . import lab as _lab  # noqa: E402,F401
from . import run as _run  # noqa: E402,F401
from . import vision as _vision  # noqa: E402,F401
from . import calibrate as _calibrate  # noqa: E402,F401


def main() -> None:
    """Entry point: user errors become one line on stderr and exit code 2, never a traceback."""
    try:
        app()
    except ProbeplanError as e:
        print(f"probeplan: error: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("probeplan: interrupted", file=sys.stderr)
        sys.exit(130)
