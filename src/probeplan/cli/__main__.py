"""``python -m probeplan.cli``: the same as the ``probeplan`` command."""

from . import console

console()
