"""The paper's published numbers (``paper_results.yaml``), for placing ours beside them."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

from ..fileio import load_yaml


@lru_cache
def paper_results() -> dict:
    return load_yaml(resources.files(__package__).joinpath("paper_results.yaml").read_text())


def paper(section: str) -> dict:
    return paper_results()[section]
