"""The runnable example in examples/ works as shipped: lab → probe → decide → plan → validate."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_quickstart_probes_decides_plans_and_validates(tmp_path):
    out = tmp_path / "quickstart"
    r = subprocess.run([sys.executable, str(EXAMPLES / "quickstart.py"), str(out)], capture_output=True, text=True,
                       env=dict(os.environ, MUJOCO_GL="egl"), timeout=600, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    lines = r.stdout.splitlines()
    decided = [line for line in lines if " -> is_" in line]
    assert len(decided) == 3
    assert {line.split(":")[0].split("_")[1] for line in decided} == {"1D", "2D", "3D"}
    assert lines[-1].startswith("valid: True")
    assert any(line.strip().startswith("1. pick") for line in lines)
    for name in (line.split(":")[0] for line in decided):
        assert (out / "probes" / name / "animation_side.webp").is_file()
        assert (out / "probes" / name / "sensing.png").is_file()
    assert (out / "plan" / "plan.py").is_file()
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
