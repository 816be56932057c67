"""Shared test helpers."""

from __future__ import annotations

import os
import sys
import tempfile

import pytest

# The measured prober reads the user's own calibration when there is one (calibrate probing --install);
# the tests always use the thresholds bundled with the package, unless a test writes this file itself.
os.environ["PROBEPLAN_THRESHOLDS"] = os.path.join(tempfile.mkdtemp(prefix="probeplan-tests-"), "thresholds.yaml")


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


@pytest.fixture
def unloadable_weights(tmp_path):
    """Weights directories that must each fail with its own one-line error, for a loader's bad-input tests.

    ``unloadable_weights(config, other_type)`` returns paths: ``absent`` (nothing there), ``file`` (a plain
    file), ``empty`` (a directory without config.json), ``other`` (a config.json of model type
    ``other_type``) and ``config_only`` (a copy of the real model's ``config`` but no weights or processor).
    """
    import json
    from types import SimpleNamespace

    def make(config, other_type: str) -> SimpleNamespace:
        d = SimpleNamespace(absent=tmp_path / "absent", file=tmp_path / "file", empty=tmp_path / "empty",
                            other=tmp_path / "other", config_only=tmp_path / "config-only")
        d.file.write_text("x")
        for directory in (d.empty, d.other, d.config_only):
            directory.mkdir()
        (d.other / "config.json").write_text(json.dumps({"model_type": other_type}))
        (d.config_only / "config.json").write_text(config.read_text())
        return d

    return make
