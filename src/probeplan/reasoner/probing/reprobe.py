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

**The flap check.** A fold is undone by standing the folded half up and letting
go: a kept crease holds it up, one that lets go lets it fall flat. That tells the
two apart only if the half can hold itself up. A half of household foil cannot:
longer than about twice its sag length (D / q)^(1/3), about 4 cm for 16 µm foil,
it curls over under its own weight and falls whatever its crease did, and the
sheet reads foldable. So a sheet decided foldable whose perceived length is at
least :data:`FLAP_SHEET` is folded once more, only its last :data:`FLAP` from an
edge. A short flap holds itself up, so one that stays up shows a crease the sheet
kept, and the robot decides plastic if that second decision is plastic with a
margin of at least the re-probe bound. A flap that fell or did not fold says no
more than the half did, and the first decision stands. The evidence keeps both
(``flap_check``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ...lab.base import Lab, ProbeFailed, ProbeRecord, ProbeRefused, ProbeTarget
from ...model import ProbeAction, Property
from .base import ProbeDecision, Prober

#: A decision whose margin is below this is probed again before the robot decides.
REPROBE_MARGIN = 0.5
#: How much firmer the second probe is than the standard one.
REPROBE_STRENGTH = 1.5

#: The flap check folds this much of a sheet, from its edge, m.
FLAP = 0.05
#: Only a sheet at least this long (perceived) is checked with a flap: a shorter one's half is already short.
FLAP_SHEET = 3 * FLAP

#: ``probe_again(strength=1.0, flap=None)``: probe the same object again, this much firmer (or folding only a
#: flap this long), and return the record.
ProbeAgain = Callable[..., ProbeRecord]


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


def probing_again(lab: Lab, target: ProbeTarget, action: ProbeAction) -> ProbeAgain:
    """``probe_again`` on an open ``lab``: the same object probed firmer, or only a flap of it folded.

    The firmer probe is asked for without ``flap``, so a lab written before flaps existed still serves it.
    """
    def again(strength: float = 1.0, flap: float | None = None) -> ProbeRecord:
        if flap is not None:
            return lab.probe(target, action, flap=flap)
        return lab.probe(target, action, strength=strength)
    return again


def probe_tag(strength: float, flap: float | None) -> str:
    """A name for one probe of an object among its others (its images' folder): ``strength_1.5``, ``flap_0.054``."""
    return f"flap_{flap:.3f}" if flap is not None else f"strength_{strength:g}"


def needs_reprobe(decision: ProbeDecision, bound: float = REPROBE_MARGIN) -> bool:
    """Whether the rule asks for a second probe: the decision has a margin, and it is below ``bound``."""
    return decision.margin is not None and decision.margin < bound


def decide_with_reprobe(prober: Prober, record: ProbeRecord, name: str, probe_again: ProbeAgain | None, *,
                        bound: float = REPROBE_MARGIN, strength: float = REPROBE_STRENGTH) -> Reprobed:
    """Decide ``name`` from ``record``; when the margin is below ``bound``, probe again ``strength`` times firmer;
    then apply the flap check (:func:`check_with_a_flap`) to what was kept.

    Raises what ``prober.decide`` raises on the *first* record (a :class:`ProbeFailed` there is the caller's
    to retry). The kept decision's evidence gains ``reprobe``: the rule, one summary per probe (strength,
    property, margin, the tree's path, or the error of a failed second probe) and which one was kept.
    """
    kept = _firmer_if_close(prober, record, name, probe_again, bound, strength)
    return check_with_a_flap(prober, kept, name, probe_again, bound)


def _firmer_if_close(prober: Prober, record: ProbeRecord, name: str, probe_again: ProbeAgain | None,
                     bound: float, strength: float) -> Reprobed:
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


def needs_flap_check(decision: ProbeDecision, record: ProbeRecord) -> bool:
    """Whether the flap check applies: a fold of a sheet at least :data:`FLAP_SHEET` long, decided foldable."""
    return (decision.margin is not None and decision.property is Property.FOLDABLE
            and record.action is ProbeAction.FOLD and record.target.long_side >= FLAP_SHEET)


def check_with_a_flap(prober: Prober, kept: Reprobed, name: str, probe_again: ProbeAgain | None,
                      bound: float = REPROBE_MARGIN, flap: float = FLAP) -> Reprobed:
    """The flap check (module docstring) of what the re-probe rule kept; ``kept`` itself when it does not apply.

    A flap probe the lab refuses, that fails, or whose record says no flap was folded leaves the decision
    standing, with the error recorded.
    """
    decision = kept.decision
    if probe_again is None or not needs_flap_check(decision, kept.record):
        return kept
    rule = {"flap_m": flap, "bound": bound,
            "why": f"a fold of a {kept.record.target.long_side:.3f} m sheet read foldable: its half may have "
                   f"been too limp to stand up, so a {flap:g} m flap was folded too"}
    try:
        again = probe_again(flap=flap)
        if again.flap is None:                      # a lab that ignored the request folded the sheet in half
            raise ProbeRefused("the lab folded no flap (its record has no flap length)")
        second = prober.decide(again, name)
    except (ProbeFailed, ProbeRefused) as e:
        decision.evidence["flap_check"] = {**rule, "probe": {"error": str(e)}, "chosen": 0}
        return kept
    assert second.margin is not None
    stood = second.property is Property.PLASTIC and second.margin >= bound
    check = {**rule, "probes": [_summary(kept.record, decision), {**_summary(again, second), "flap_m": again.flap}],
             "chosen": 1 if stood else 0}
    records = [*kept.records, again]
    if not stood:
        decision.evidence["flap_check"] = check
        return Reprobed(kept.record, decision, records, kept.chosen)
    second.evidence["flap_check"] = check
    if "reprobe" in decision.evidence:
        second.evidence["reprobe"] = decision.evidence["reprobe"]
    return Reprobed(again, second, records, len(records) - 1)
