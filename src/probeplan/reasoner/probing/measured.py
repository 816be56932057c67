"""The offline prober: a decision tree over the deformation the robot measured (paper Fig. 4a).

The robot has acted on the object with the action of its dimension (bend, fold
or push) and recovered. From the record's captures and sensing,
:mod:`.features` measures how much of the object's principal measure the
action changed while it acted (``change_during``) and which part of that change
stayed after the robot let go (``residual``). The tree then reads::

    change_during ≤ τ_change        → rigid        (no shape change under the action)
    residual      > τ_residual      → plastic      (the change remained)
    otherwise                       → bendable / foldable / compressible, by dimension

The two thresholds come from the user's calibration (:func:`user_thresholds_path`,
written by ``probeplan calibrate probing --install``) when there is one, else from
``thresholds.yaml`` next to this module (see :mod:`.calibration`). The dimension
comes from the object's name (perception decided it) and must agree with the
action in the record; nothing else about the object is known here.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ...lab.base import ProbeFailed, ProbeRecord
from ...model import ELASTIC_PROPERTY, Dimension, ObjectName, ProbeplanError, Property
from .base import ProbeDecision, Prober
from .features import measure
from .features import residual as features_residual
from ...fileio import load_yaml

THRESHOLDS_FILE = "thresholds.yaml"
BUNDLED = f"probeplan/reasoner/probing/{THRESHOLDS_FILE}"


def user_thresholds_path() -> Path:
    """The user's calibrated thresholds: ``$PROBEPLAN_THRESHOLDS``, else ``thresholds.yaml`` in the user's
    configuration directory (``~/.config/probeplan`` on Linux). ``calibrate probing --install`` writes it; the
    prober reads it when it exists, so nothing is ever written into the installed package."""
    env = os.environ.get("PROBEPLAN_THRESHOLDS", "").strip()
    if env:
        return Path(env).expanduser()
    import platformdirs

    return platformdirs.user_config_path("probeplan") / THRESHOLDS_FILE


@dataclass(frozen=True)
class Thresholds:
    """The tree's two cut points, and where they came from."""

    change: float                 # above: the object changed shape under the action
    residual: float               # above: the change stayed after recovery
    source: str = ""

    @classmethod
    def load(cls, path: Path | str | None = None) -> "Thresholds":
        """The calibrated thresholds: ``path``, else the user's calibration if there is one, else the bundled file."""
        if path is None and user_thresholds_path().is_file():
            path = user_thresholds_path()
        if path is None:
            text = resources.files("probeplan.reasoner.probing").joinpath(THRESHOLDS_FILE).read_text()
            where = BUNDLED
        else:
            p = Path(path)
            if not p.is_file():
                raise ProbeplanError(f"thresholds file not found: {p}")
            text, where = p.read_text(), str(p)
        data = load_yaml(text, where)
        if not isinstance(data, dict) or not isinstance(data.get("thresholds"), dict):
            raise ProbeplanError(f"{where}: expected a mapping 'thresholds' with change_during and residual")
        t = data["thresholds"]
        vals = {}
        for key in ("change_during", "residual"):
            v = t.get(key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ProbeplanError(f"{where}: thresholds.{key} must be a positive number, got {v!r}")
            vals[key] = float(v)
        return cls(vals["change_during"], vals["residual"], where)

    def to_dict(self) -> dict:
        return {"change_during": self.change, "residual": self.residual, "file": self.source}


def _rounded(v):
    if isinstance(v, float):
        return None if math.isnan(v) else round(v, 5)
    return v


def full_grasp(features: dict) -> bool:
    """Whether every gripper the action needs closed on the object (True when the lab does not report it)."""
    held, needed = features.get("grippers_closed"), features.get("grippers_needed", 0.0)
    return held is None or held >= needed


def check_grasp(features: dict, deformed: bool) -> None:
    """Refuse to decide when the action cannot have acted on the object.

    With no gripper on the object, nothing was bent or folded. With one of two,
    a change still shows the object gave way, but no change says nothing about
    its stiffness: the robot should probe again rather than call it rigid.
    """
    held, needed = features.get("grippers_closed"), features.get("grippers_needed", 0.0)
    if held is None or not needed or held >= needed:
        return
    if held < 1:
        raise ProbeFailed("probe record: no gripper closed on the object, so the action did not act on it; "
                             "probe it again")
    if not deformed:
        raise ProbeFailed(f"probe record: only {int(held)} of the {int(needed)} grippers closed on the object "
                             "and its shape did not change, which says nothing about its stiffness; probe it again")


def node_margin(value: float, threshold: float) -> float:
    """How far a measure lies from its threshold, in units of the threshold: ``|value − threshold| / threshold``.

    Every measure of the tree is dimensionless and every threshold positive, so this reads the same for
    every node and every dimension: 0.5 means the value is half a threshold away from flipping the answer.
    """
    return abs(value - threshold) / threshold


def classify(features: dict, dimension: Dimension, thresholds: Thresholds) -> tuple[Property, list[dict]]:
    """Walk the tree on measured ``features``; return the property and the branch taken, node by node.

    Each node of the branch carries its ``margin`` (:func:`node_margin`); the decision's margin is the
    smallest of them.
    """
    change, residual = features["change_during"], features["residual"]
    if not math.isfinite(change):
        raise ProbeplanError("probe record: the object's shape during the action could not be measured")
    branch = []
    deformed = change > thresholds.change
    check_grasp(features, deformed)
    branch.append({"node": "shape changed during the action?", "measure": "change_during",
                   "value": _rounded(change), "threshold": thresholds.change, "answer": "yes" if deformed else "no",
                   "margin": _rounded(node_margin(change, thresholds.change))})
    if not deformed:
        return Property.RIGID, branch
    if "residual_base" in features:
        # the shape changed, so the change during was at least the threshold, whatever the cameras saw of it
        residual = features["residual"] = features_residual(features, thresholds.change)
    if not math.isfinite(residual):
        raise ProbeplanError("probe record: the object's shape after recovery could not be measured")
    kept = residual > thresholds.residual
    branch.append({"node": "change remained after recovery?", "measure": "residual",
                   "value": _rounded(residual), "threshold": thresholds.residual, "answer": "yes" if kept else "no",
                   "margin": _rounded(node_margin(residual, thresholds.residual))})
    return (Property.PLASTIC if kept else ELASTIC_PROPERTY[dimension]), branch


def decide(record: ProbeRecord, name: str, thresholds: Thresholds | None = None) -> ProbeDecision:
    """The property of the object ``name`` from its probe ``record``, with the measured evidence."""
    dimension = ObjectName.parse(name).dimension
    thresholds = thresholds or Thresholds.load()
    feats = measure(record, dimension)
    prop, branch = classify(feats, dimension, thresholds)
    margin = min(b["margin"] for b in branch)
    evidence = {
        "dimension": dimension.value,
        "action": record.action.value,
        "principal_measure": feats.pop("principal_measure"),
        "measurements": {k: _rounded(v) for k, v in feats.items()},
        "thresholds": thresholds.to_dict(),
        "branch": branch,
        "margin": margin,
        "strength": record.strength,
        **({"flap_m": _rounded(record.flap)} if record.flap is not None else {}),
        "summary": "; ".join(f"{b['node']} {b['answer']} ({b['measure']} {b['value']} vs {b['threshold']})"
                             for b in branch) + f" → {prop.word} (margin {margin:.2f})",
    }
    return ProbeDecision(prop, evidence, method="measured", margin=margin)


class MeasuredProber(Prober):
    """Decides from the measured deformation and recovery, with the calibrated thresholds."""

    name = "measured"
    needs_action = True

    def __init__(self, thresholds: Path | str | Thresholds | None = None) -> None:
        self.thresholds = thresholds if isinstance(thresholds, Thresholds) else Thresholds.load(thresholds)

    def decide(self, record: ProbeRecord, name: str) -> ProbeDecision:
        return decide(record, name, self.thresholds)
