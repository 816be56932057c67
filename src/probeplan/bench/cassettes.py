"""Language models in a sweep: one cassette per trial.

A replay cassette answers in the order questions are asked. Trials run in any
order, in several processes, and a restart skips some of them, so one cassette
shared by a whole sweep would hand answers to the wrong trials. A sweep
therefore takes a cassette *directory*: ``--llm record:DIR[=openai:MODEL]``
writes ``DIR/<trial>.json`` for each trial, and ``--llm replay:DIR`` reads
them back. ``openai:MODEL`` needs no cassette and is passed through.
"""

from __future__ import annotations

from pathlib import Path

from ..model import ProbeplanError
from .trial import Trial


def check_sweep_llm(spec: str) -> str:
    """Check an --llm value for a sweep; return it normalised, with an absolute cassette directory
    (workers run in directories of their own)."""
    from dataclasses import replace

    from ..llm.spec import parse_llm_spec

    parsed = parse_llm_spec(spec)
    if parsed.backend in ("replay", "record"):
        parsed = replace(parsed, target=str(Path(parsed.target).resolve()))
    if parsed.backend == "replay":
        path = Path(parsed.target)
        if not path.is_dir():
            what = "is a file" if path.exists() else "does not exist"
            raise ProbeplanError(f"--llm replay:{path}: a benchmark replays a cassette directory "
                                 f"(one cassette per trial, as record:DIR writes them), and {path} {what}")
    if parsed.backend == "record":
        path = Path(parsed.target)
        if path.exists() and not path.is_dir():
            raise ProbeplanError(f"--llm record:{path}: a benchmark records into a directory "
                                 f"(one cassette per trial), and {path} is a file")
    return str(parsed)


def cassette_path(directory: str | Path, trial: Trial) -> Path:
    return Path(directory) / f"{trial.slug}.json"


def trial_llm(spec: str, trial: Trial) -> str:
    """The --llm value one trial uses: its own cassette for record/replay, else ``spec`` unchanged."""
    from ..llm.spec import parse_llm_spec

    parsed = parse_llm_spec(spec)
    if parsed.backend == "replay":
        path = cassette_path(parsed.target, trial)
        if not path.exists():
            raise ProbeplanError(f"replay directory {parsed.target} has no cassette for trial {trial.key} "
                                 f"(expected {path.name})")
        return f"replay:{path}"
    if parsed.backend == "record":
        Path(parsed.target).mkdir(parents=True, exist_ok=True)
        return f"record:{cassette_path(parsed.target, trial)}={parsed.inner}"
    return str(parsed)
