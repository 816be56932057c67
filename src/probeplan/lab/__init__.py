"""Where the robot acts on objects.

:class:`~probeplan.lab.base.Lab` is the one boundary between the method and the
physical world. The MuJoCo simulator is one implementation; a real robot with
cameras is another. Nothing outside this package imports MuJoCo.
"""

from .base import Lab, LabScene, ProbeRecord, ProbeTarget, SensingSeries, Views, CameraModel, labs

__all__ = ["Lab", "LabScene", "ProbeRecord", "ProbeTarget", "SensingSeries", "Views", "CameraModel", "labs"]
