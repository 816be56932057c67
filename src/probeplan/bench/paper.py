"""The paper's published numbers (``paper_results.yaml``), for placing ours beside them."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import yaml


@lru_cache
def paper_results() -> dict:
    return yaml.safe_load(resources.files(__package__).joinpath("paper_results.yaml").read_text())


def paper(section: str) -> dict:
    return paper_results()[section]
