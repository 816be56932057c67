"""Models from ``transformers`` loaded from local directories only.

The vision models (Grounding DINO for detection, a ViT for the ``image+name``
probing label) are optional: they need the extra ``vision`` and weights the
user downloaded once and keeps on disk. These helpers check such a directory
before anything is loaded, so a wrong path is one clear line, and keep the
library's progress bars and notices off the user's terminal.
"""

from __future__ import annotations

from typing import Any

import json
from pathlib import Path

from .model import ProbeplanError

INSTALL_HINT = "install the vision extra: pip install 'probeplan[vision]'"


def check_model_dir(path: Path, model_type: str, what: str) -> Path:
    """``path`` resolved, if it is a directory holding a ``transformers`` model of ``model_type``; else a clear error."""
    path = Path(path).expanduser()
    if not path.exists():
        raise ProbeplanError(f"{what} weights directory {path} does not exist")
    if not path.is_dir():
        raise ProbeplanError(f"{what} weights path {path} is not a directory")
    config = path / "config.json"
    if not config.is_file():
        raise ProbeplanError(f"{path} holds no {what} model (no config.json)")
    try:
        found = json.loads(config.read_text()).get("model_type")
    except (OSError, ValueError, AttributeError):
        raise ProbeplanError(f"{config} is not a readable model configuration") from None
    if found != model_type:
        raise ProbeplanError(f"{path} holds a {found!r} model, not {what} ({model_type!r})")
    return path.resolve()


def first_line(e: BaseException) -> str:
    """The first line of an exception's message: library errors can run to pages."""
    lines = str(e).strip().splitlines()
    return lines[0] if lines else type(e).__name__


#: What ``from_pretrained`` raises for a directory that is not a loadable model.
LOAD_ERRORS = (OSError, ValueError, KeyError, TypeError, RuntimeError)


def quiet_transformers() -> None:
    """No progress bars or backend notices from ``transformers`` on the user's terminal."""
    from transformers.utils import logging as hf_logging

    hf_logging.set_verbosity_error()
    hf_logging.disable_progress_bar()


def load_pretrained(path: str, model_class: str, processor_class: str, user: str, what: str) -> tuple[Any, Any]:
    """A transformers model (in eval mode) and its processor, from the local directory ``path`` only.

    ``user`` names what needs them (for the install hint) and ``what`` the model (for load errors).
    """
    try:
        import torch  # noqa: F401
        import transformers
    except ImportError:
        raise ProbeplanError(f"{user} needs transformers and torch: {INSTALL_HINT}") from None
    quiet_transformers()
    try:
        processor = getattr(transformers, processor_class).from_pretrained(path, local_files_only=True)
        model = getattr(transformers, model_class).from_pretrained(path, local_files_only=True)
    except LOAD_ERRORS as e:
        raise ProbeplanError(f"cannot load {what} from {path}: {first_line(e)}") from None
    return model.eval(), processor
