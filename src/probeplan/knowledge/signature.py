"""Measured signatures: what K keeps of an object besides its name, so look-alikes can be told apart.

A signature is a JSON object with up to three parts, each measured by the robot:

- ``size``: the footprint's length and width and the height above the table,
  in metres, from the calibrated top and side views;
- ``colour``: the colour word of the name and the representative sRGB of the
  object's pixels in the top view;
- ``fingerprint``: once the object was probed, what the decision rested on —
  the property, the prober and action, every number the prober measured
  (``measures``, stored as given, whatever their names) and the measures the
  decision compared with a threshold (``decisive``: value and threshold).

Two similarities in [0, 1] compare signatures. :func:`visual_similarity` looks
at size and colour only, which is all a lookup has before the robot touches
the object: look-alikes score high on it by definition, so it can show that an
entry does *not* fit, never that it does. :func:`fingerprint_similarity`
compares the mechanical fingerprints of two probes: 0 when they lead to
different properties, else ``1 / (1 + d)`` with ``d`` the largest difference
of a shared decisive measure in units of its threshold.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

#: Sizes closer than this fraction (of the larger one, at least :data:`SIZE_FLOOR_M`) count as equal-ish;
#: the size similarity falls linearly to 0 at this relative difference.
SIZE_TOLERANCE = 0.25
#: Thin objects measure a few millimetres high; differences are taken relative to at least this much.
SIZE_FLOOR_M = 0.02
#: The colour similarity falls linearly to 0 at this sRGB distance (0–255 units).
COLOUR_TOLERANCE = 60.0
#: Below this visual similarity the measured object does not match an entry's signature.
VISUAL_MATCH = 0.5

SIZE_KEYS = ("length_m", "width_m", "height_m")


def _num(v: Any) -> float | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def visual_signature(length: float, width: float, height: float, colour: str, rgb: Any) -> dict[str, Any]:
    """The size and colour part of a signature, from perception's measurements."""
    return {"size": {"length_m": round(float(length), 4), "width_m": round(float(width), 4),
                     "height_m": round(float(height), 4)},
            "colour": {"name": str(colour), "rgb": [round(float(c), 1) for c in rgb]}}


def fingerprint(property_value: str, method: str, action: str, prober_evidence: Mapping[str, Any] | None) -> dict[str, Any]:
    """The mechanical fingerprint of one decision.

    ``prober_evidence`` is the decision's evidence as the prober gave it: its
    numeric ``measurements`` are kept as they are (new measure names need no
    change here) and each node of its ``branch`` with a measure, a value and a
    threshold becomes a decisive measure. A prober that gives neither (a
    language model) leaves a fingerprint of the property alone.
    """
    ev = prober_evidence if isinstance(prober_evidence, Mapping) else {}
    measurements = ev.get("measurements")
    measures = ({k: _num(v) for k, v in measurements.items() if _num(v) is not None}
                if isinstance(measurements, Mapping) else {})
    decisive: dict[str, dict[str, Any]] = {}
    branch = ev.get("branch")
    for node in branch if isinstance(branch, list) else []:
        if not isinstance(node, Mapping):
            continue
        value, threshold = _num(node.get("value")), _num(node.get("threshold"))
        if isinstance(node.get("measure"), str) and value is not None and threshold is not None and threshold > 0:
            decisive[node["measure"]] = {"value": value, "threshold": threshold}
    return {"property": property_value, "method": method, "action": action, "measures": measures,
            "decisive": decisive}


def visual_similarity(observed: Mapping[str, Any] | None, stored: Mapping[str, Any] | None) -> float | None:
    """How alike two signatures' size and colour are, in [0, 1]; None when there is nothing to compare."""
    parts: list[float] = []
    a, b = (observed or {}).get("size") or {}, (stored or {}).get("size") or {}
    sizes = []
    for key in SIZE_KEYS:
        x, y = _num(a.get(key)), _num(b.get(key))
        if x is not None and y is not None:
            rel = abs(x - y) / max(abs(x), abs(y), SIZE_FLOOR_M)
            sizes.append(max(0.0, 1.0 - rel / SIZE_TOLERANCE))
    if sizes:
        parts.append(sum(sizes) / len(sizes))
    ca, cb = ((observed or {}).get("colour") or {}).get("rgb"), ((stored or {}).get("colour") or {}).get("rgb")
    if isinstance(ca, list) and isinstance(cb, list) and len(ca) == len(cb) == 3:
        xs, ys = [_num(v) for v in ca], [_num(v) for v in cb]
        if None not in xs and None not in ys:
            d = math.dist(xs, ys)  # type: ignore[arg-type]
            parts.append(max(0.0, 1.0 - d / COLOUR_TOLERANCE))
    if not parts:
        return None
    return round(min(parts), 3)   # one part that does not fit is enough for the whole not to fit


def fingerprint_similarity(a: Mapping[str, Any] | None, b: Mapping[str, Any] | None) -> float | None:
    """How alike two mechanical fingerprints are, in [0, 1]; None when either is missing."""
    if not a or not b or "property" not in a or "property" not in b:
        return None
    if a["property"] != b["property"]:
        return 0.0
    da, db = a.get("decisive") or {}, b.get("decisive") or {}
    worst = 0.0
    for measure in set(da) & set(db):
        va, vb = _num(da[measure].get("value")), _num(db[measure].get("value"))
        t = _num(da[measure].get("threshold")) or _num(db[measure].get("threshold"))
        if va is not None and vb is not None and t:
            worst = max(worst, abs(va - vb) / t)
    return round(1.0 / (1.0 + worst), 3)
