"""The run result's objects are typed: their source and knowledge-base status are enums, read back from JSON."""

import pytest

from probeplan.model import KbStatus, Source
from probeplan.result import ObjectOutcome

ENTRY = {"name": "white_3D_cylinder_2", "properties": ["is_compressible"], "source": "kb", "kb_status": "confirmed",
         "kb": {"variant": 1, "check": {"agreed": True}}, "provenance": "probed",
         "evidence": {"action": "push"}, "detection": {"index": 3, "position": [0.1, 0.2, 0.0]}}


def test_an_object_reads_back_typed_and_writes_the_same_json():
    o = ObjectOutcome.from_dict(ENTRY)
    assert o.source is Source.KB and o.kb_status is KbStatus.CONFIRMED
    assert o.kb["check"]["agreed"] and o.detection["index"] == 3
    assert o.to_dict() == ENTRY


def test_an_unknown_object_has_its_own_status_and_a_bad_source_is_refused():
    o = ObjectOutcome.from_dict({**ENTRY, "source": "unknown", "kb_status": "unknown", "kb": {}, "provenance": ""})
    assert o.source is Source.UNKNOWN and o.kb_status is KbStatus.UNKNOWN
    with pytest.raises(ValueError):
        ObjectOutcome.from_dict({**ENTRY, "source": "guessed"})
