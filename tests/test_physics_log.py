"""MuJoCo's warnings are collected (once each, with a count) instead of going to MUJOCO_LOG.TXT."""

from __future__ import annotations

import numpy as np

from probeplan.lab import physics_log
from probeplan.lab.simulator import MujocoLab, compile_model


def test_warnings_are_collected_once_with_their_count_and_no_log_file(tmp_path, monkeypatch):
    import mujoco

    monkeypatch.chdir(tmp_path)
    physics_log.take()
    model = compile_model('<mujoco><worldbody><body><freejoint/><geom size=".1"/></body></worldbody></mujoco>',
                          "a test model")
    for k in range(3):                       # MuJoCo warns once per data: three simulations, three warnings
        data = mujoco.MjData(model)
        data.time = 0.01 * k                  # each warning carries another time stamp
        data.qvel[:] = np.nan
        mujoco.mj_step(model, data)
    warnings = MujocoLab().physics_warnings()
    assert len(warnings) == 1 and warnings[0].startswith("Nan, Inf or huge value in QVEL") and "(×3)" in warnings[0]
    assert "Time =" not in warnings[0]
    assert physics_log.take() == []           # taken: the next report starts afresh
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
