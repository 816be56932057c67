"""The prober interface: from one probe's record to a property decision.

A prober looks at what the robot saw and sensed while it acted on one object
(:class:`~probeplan.lab.base.ProbeRecord`) and decides which of the five
properties the object has. Offline decision trees and language-model
variants implement the same interface and are reached by name through
:data:`probers`, so the property reasoner never depends on a particular one.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field

from ...lab.base import ProbeRecord
from ...model import Property
from ...registry import Registry


@dataclass
class ProbeDecision:
    """A prober's answer for one object.

    ``evidence`` is JSON-able and says why: measurements and the thresholds
    they were compared with, or a model's reasoning text; it is stored in the
    knowledge base with the decision and shown in the run's report.
    """

    property: Property
    evidence: dict = field(default_factory=dict)
    method: str = ""
    #: How clearly the measurements decided: the smallest distance of a measure to its node's threshold, in
    #: units of that threshold (0: on the threshold). ``None`` for probers without thresholds (language models).
    margin: float | None = None

    def to_dict(self) -> dict:
        return {"property": self.property.value, "method": self.method, "margin": self.margin,
                "evidence": self.evidence}


class Prober(abc.ABC):
    """Decides an object's property from one probe."""

    name: str = "prober"
    #: False for probers that judge from the 'before' capture alone; the
    #: reasoner still hands them a full record so every prober sees one type.
    needs_action: bool = True

    @abc.abstractmethod
    def decide(self, record: ProbeRecord, name: str) -> ProbeDecision:
        """The property of the object ``name`` probed in ``record``."""


#: Probers by name: ``probers.create("measured")``, ``probers.create("robot", model=chat_model)``.
probers: Registry[Prober] = Registry("prober", {
    "measured": "probeplan.reasoner.probing.measured:MeasuredProber",
    "image": "probeplan.reasoner.probing.language:image",
    "image+name": "probeplan.reasoner.probing.language:image_and_name",
    "robot": "probeplan.reasoner.probing.language:robot",
    "robot+tree": "probeplan.reasoner.probing.language:robot_and_tree",
})
