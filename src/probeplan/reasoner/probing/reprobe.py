"""The re-probe rule: a decision too close to a threshold makes the robot probe again, firmer, before it decides.

A prober with thresholds (the measured one) gives each decision a margin: the
smallest distance of a measure to its node's threshold, in units of that
threshold. Below :data:`REPROBE_MARGIN` the answer could flip with the next
seed, so the robot probes the object a second time with a larger deformation
(:data:`REPROBE_STRENGTH` times the standard probe's force, and depth for a
push; see :meth:`probeplan.lab.base.Lab.probe`) and decides from that probe
too. The decision kept is the one with the larger margin: the probe that says
more clearly what the object is. The evidence keeps both probes (``reprobe``).

A second probe that fails (the lab or the prober raises
:class:`~probeplan.lab.base.ProbeFailed`) leaves the first decision standing,
with the failure recorded. Probers without margins (the language-model
variants) are never re-probed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ...lab.base import ProbeFailed, ProbeRecord
from .base import ProbeDecision, Prober

#: A decision whose margin is below this is probed again before the robot decides.
REPROBE_MARGIN = 0.5
#: How much firmer the second probe is than the standard one.
REPROBE_STRENGTH = 1.5

#: ``probe_again(strength)``: probe the same object again, this much firmer, and return the record.
ProbeAgain = Callable[[float], ProbeRecord]


@dataclass
class Reprobed:
    """The decision kept, the record it came from, and every record made (the first probe's first)."""

    record: ProbeRecord
    decision: ProbeDecision
    records: list[ProbeRecord]
    chosen: int                         # index into ``records``


def _summary(record: ProbeRecord, decision: ProbeDecision | None, error: str = "") -> dict:
    out: dict = {"strength": record.strength if record is not None else None}
    if decision is not None:
        out.update(property=decision.property.value, margin=decision.margin,
                   summary=decision.evidence.get("summary", ""))
    if error:
        out["error"] = error
    return out


def needs_reprobe(decision: ProbeDecision, bound: float = REPROBE_MARGIN) -> bool:
    """Whether the rule asks for a second probe: the decision has a margin, and it is below ``bound``."""
    return decision.margin is not None and decision.margin < bound


def decide_with_reprobe(prober: Prober, record: ProbeRecord, name: str, probe_again: ProbeAgain | None, *,
                        bound: float = REPROBE_MARGIN, strength: float = REPROBE_STRENGTH) -> Reprobed:
    """Decide ``name`` from ``record``; when the margin is below ``bound``, probe again ``strength`` times firmer.

    Raises what ``prober.decide`` raises on the *first* record (a :class:`ProbeFailed` there is the caller's
    to retry). The kept decision's evidence gains ``reprobe``: the rule, one summary per probe (strength,
    property, margin, the tree's path, or the error of a failed second probe) and which one was kept.
    """
    first = prober.decide(record, name)
    if probe_again is None or not needs_reprobe(first, bound):
        return Reprobed(record, first, [record], 0)
    rule = {"bound": bound, "strength": strength,
            "why": f"margin {first.margin:.3f} below {bound}: probed again {strength}× firmer"}
    try:
        again = probe_again(strength)
        second = prober.decide(again, name)
    except ProbeFailed as e:
        first.evidence["reprobe"] = {**rule, "probes": [_summary(record, first),
                                                        {"strength": strength, "error": str(e)}], "chosen": 0}
        return Reprobed(record, first, [record], 0)
    assert first.margin is not None and second.margin is not None
    chosen = 1 if second.margin >= first.margin else 0
    kept = (first, second)[chosen]
    kept.evidence["reprobe"] = {**rule, "probes": [_summary(record, first), _summary(again, second)],
                                "chosen": chosen, "agree": first.property == second.property}
    return Reprobed((record, again)[chosen], kept, [record, again], chosen)
