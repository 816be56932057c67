"""Shared test helpers."""

from __future__ import annotations

import sys

import pytest


@pytest.fixture
def cli(monkeypatch, capsys):
    """Run ``probeplan ARGS…`` in-process through its real entry point; returns (exit code, stdout, stderr)."""
    from probeplan.cli import main

    def run(*args: str) -> tuple[int, str, str]:
        monkeypatch.setattr(sys, "argv", ["probeplan", *args])
        with pytest.raises(SystemExit) as exc:
            main()
        captured = capsys.readouterr()
        return exc.value.code or 0, captured.out, captured.err

    return run
