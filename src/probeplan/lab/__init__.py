"""Where the robot acts on objects.

:class:`~probeplan.lab.base.Lab` is the one boundary between the method and the
physical world. The MuJoCo simulator (``labs.create("mujoco")``) is one
implementation; a real robot with cameras is another. Nothing outside this
package imports MuJoCo, and MuJoCo itself is imported only when a lab is used.
"""

import os

# MuJoCo chooses its GL backend when it is first imported, and every import of it
# passes through this package: default to headless EGL (Mesa on the CPU) here.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

from .base import (  # noqa: E402
    CameraModel, Lab, LabScene, ProbeFailed, ProbeRecord, ProbeRefused, ProbeTarget, SensingSeries, Views, labs,
    prepare_lab,
)

__all__ = ["Lab", "LabScene", "ProbeFailed", "ProbeRefused", "ProbeRecord", "ProbeTarget", "SensingSeries", "Views", "CameraModel", "labs",
           "prepare_lab"]
