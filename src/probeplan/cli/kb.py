"""Commands: kb (filled in by its stage)."""

from . import app  # noqa: F401
