"""One entry of the knowledge base K: an object's base name and what is known about it."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields
from datetime import datetime, timezone
from enum import Enum
from pathlib import PurePath
from typing import Any, Mapping

from ..model import ObjectName, ProbeplanError, Property


class Provenance(str, Enum):
    """How an entry's properties became known."""

    PROBED = "probed"      # the property reasoner acted on the object and observed it
    MANUAL = "manual"      # a person stated them
    IMPORTED = "imported"  # read from an export file that did not say where they came from

    @classmethod
    def parse(cls, text: str) -> "Provenance":
        key = str(text).strip().lower()
        for p in cls:
            if p.value == key:
                return p
        raise ProbeplanError(f"unknown provenance {text!r} (expected one of: {', '.join(p.value for p in cls)})")


def utc_now() -> str:
    """The current time as an ISO 8601 UTC timestamp with microseconds."""
    return datetime.now(timezone.utc).isoformat(timespec="microseconds")


def parse_timestamp(text: Any, what: str) -> str:
    """Check an ISO 8601 timestamp that carries an offset and return it in UTC."""
    try:
        stamp = datetime.fromisoformat(str(text))
    except ValueError:
        raise ProbeplanError(f"{what} {text!r} is not an ISO 8601 timestamp") from None
    if stamp.tzinfo is None:
        raise ProbeplanError(f"{what} {text!r} has no UTC offset")
    return stamp.astimezone(timezone.utc).isoformat(timespec="microseconds")


def _jsonable(o: Any) -> Any:
    # What a prober typically hands over besides plain JSON: paths, numpy values, sets.
    if isinstance(o, PurePath):
        return str(o)
    if isinstance(o, (set, frozenset)):
        return sorted(o, key=str)
    if hasattr(o, "tolist"):  # numpy arrays and scalars, without importing numpy here
        return o.tolist()
    if isinstance(o, Enum):
        return o.value
    raise TypeError(f"{type(o).__name__} is not JSON data")


def normalise_evidence(evidence: Any) -> dict[str, Any]:
    """Turn evidence into plain JSON data (a dict), so what is read back equals what was stored."""
    if evidence is None:
        return {}
    if not isinstance(evidence, Mapping):
        raise ProbeplanError(f"evidence must be a JSON object, not {type(evidence).__name__}")
    try:
        text = json.dumps(dict(evidence), default=_jsonable, allow_nan=False, sort_keys=True)
    except (TypeError, ValueError) as e:
        raise ProbeplanError(f"evidence is not JSON data: {e}") from None
    except RecursionError:
        raise ProbeplanError("evidence is nested too deeply") from None
    data: dict[str, Any] = json.loads(text)
    return data


def _parse_properties(values: Any) -> frozenset[Property]:
    if isinstance(values, (str, Property)) or not hasattr(values, "__iter__"):
        values = [values]
    props = frozenset(v if isinstance(v, Property) else Property.parse(str(v)) for v in values)
    # K holds only objects whose property set is known, i.e. non-empty (paper Sec. 3).
    if not props:
        raise ProbeplanError("an entry needs at least one property")
    return props


@dataclass(frozen=True)
class Entry:
    """What K knows about one object, keyed by the object's base name (no ``_2`` suffix).

    The constructor validates and normalises: a duplicate name such as
    ``red_3D_cuboid_2`` becomes ``red_3D_cuboid``, properties may be given as
    strings, evidence becomes plain JSON data. Timestamps are set by the store;
    ``None`` means "not stored yet".
    """

    name: str
    properties: frozenset[Property]
    provenance: Provenance = Provenance.MANUAL
    evidence: dict[str, Any] = field(default_factory=dict)
    created_at: str | None = None
    updated_at: str | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen: normalise once, here
        set_(self, "name", ObjectName.parse(str(self.name)).base)
        set_(self, "properties", _parse_properties(self.properties))
        set_(self, "provenance", Provenance.parse(self.provenance.value if isinstance(self.provenance, Provenance)
                                                  else self.provenance))
        set_(self, "evidence", normalise_evidence(self.evidence))
        for attr in ("created_at", "updated_at"):
            value = getattr(self, attr)
            if value is not None:
                set_(self, attr, parse_timestamp(value, attr))

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "properties": sorted(p.value for p in self.properties),
            "provenance": self.provenance.value,
            "evidence": self.evidence,
            "created_at": self.created_at,
            "updated_at": self.updated_at,
        }

    @classmethod
    def from_dict(cls, data: Any, default_provenance: Provenance = Provenance.MANUAL) -> "Entry":
        """Build an entry from :meth:`to_dict` output; only ``name`` and ``properties`` are required."""
        if not isinstance(data, Mapping):
            raise ProbeplanError(f"an entry must be a JSON object, not {type(data).__name__}")
        unknown = sorted(set(data) - {f.name for f in fields(cls)})
        if unknown:
            raise ProbeplanError(f"unknown field(s) in entry: {', '.join(map(str, unknown))}")
        for key in ("name", "properties"):
            if key not in data:
                raise ProbeplanError(f"entry has no {key!r}")
        if not isinstance(data["name"], str):
            raise ProbeplanError(f"entry name must be a string, not {type(data['name']).__name__}")
        return cls(
            name=data["name"],
            properties=data["properties"],
            provenance=data.get("provenance") or default_provenance,
            evidence=normalise_evidence(data.get("evidence")),
            created_at=data.get("created_at"),
            updated_at=data.get("updated_at"),
        )


#: The name of the export/import file format.
EXPORT_FORMAT = "probeplan-kb/1"
