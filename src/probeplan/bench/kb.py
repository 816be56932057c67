"""``probeplan bench kb``: can look-alikes fool the knowledge base? Accuracy and probes spent per policy.

A *sequence* is a list of scenes laid out one after the other on the same
knowledge base K, starting from an empty one. The bundled sequence is the
look-alike one: a scene of ``paper_05`` (a foam cylinder) and ``paper_07`` (a
cloth) fills K; then a scene of ``lookalike_A``, ``lookalike_B`` (white
cylinders that look exactly like the foam one but are rigid and plastic),
``lookalike_C`` (a sheet that looks like the cloth but keeps a crease) and
``paper_05`` again is reasoned about with that K.

Each policy runs the whole sequence once per seed, on its own empty K, with
the offline namer and the measured prober, and every object's property is
scored against the ground truth (read only here, for scoring). Reported per
policy: accuracy (all objects, and the objects whose name K already knew), the
robot's probes and the seconds spent acting and deciding, how many wrong
objects a look-alike warning flagged (and how many right ones it flagged for
nothing), and whether K afterwards holds one variant per distinct true
property of each name. Under ``trust`` the last scene is also run on the K
that ``confirm`` left (arm ``trust, K of confirm``), to show the warnings that
known variants raise.

A sequence file (``--sequence FILE``, YAML) gives ``scenes`` (a list of lists
of spec names or paths, relative to the file), an optional ``name``, and an
optional ``truth`` mapping of spec name to property for specs without a
bundled label (else a ``truth.yaml`` next to the spec is read).
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..model import ObjectName, ProbeplanError, Property

#: The issue's look-alike sequence.
LOOKALIKE_SEQUENCE = (("paper_05", "paper_07"), ("lookalike_A", "lookalike_B", "lookalike_C", "paper_05"))
POLICIES = ("trust", "confirm", "probe")
TRUST_ON_CONFIRMED = "trust, K of confirm"


@dataclass
class Sequence:
    name: str
    scenes: list[list[str]]
    truth: dict[str, Property] = field(default_factory=dict)
    source: str = "bundled"


def lookalike_sequence() -> Sequence:
    return Sequence("lookalike", [list(s) for s in LOOKALIKE_SEQUENCE])


def load_sequence(path: Path | str) -> Sequence:
    """A sequence file: ``scenes`` (lists of spec names or paths), optional ``name`` and ``truth``."""
    from ..lab.spec import is_spec_path, read_yaml

    path = Path(path)
    if not path.is_file():
        raise ProbeplanError(f"--sequence {path}: no such file")
    data = read_yaml(path, "sequence file")
    if not isinstance(data, dict) or not isinstance(data.get("scenes"), list) or not data["scenes"]:
        raise ProbeplanError(f"{path}: a sequence file needs a non-empty list 'scenes' of scenes "
                             "(each a list of spec names or paths)")
    unknown = sorted(set(data) - {"scenes", "name", "truth"})
    if unknown:
        raise ProbeplanError(f"{path}: unknown field {unknown[0]!r} (allowed: name, scenes, truth)")
    scenes = []
    for i, scene in enumerate(data["scenes"], 1):
        if not isinstance(scene, list) or not scene:
            raise ProbeplanError(f"{path}: scene {i} must be a non-empty list of spec names or paths")
        refs = []
        for ref in map(str, scene):
            if is_spec_path(ref) and not Path(ref).is_absolute():
                ref = str(path.parent / ref)
            refs.append(ref)
        scenes.append(refs)
    truth_data = data.get("truth") or {}
    if not isinstance(truth_data, dict):
        raise ProbeplanError(f"{path}: 'truth' must map spec names to properties")
    try:
        truth = {str(k): Property.parse(str(v)) for k, v in truth_data.items()}
    except ProbeplanError as e:
        raise ProbeplanError(f"{path}: truth: {e}") from None
    return Sequence(str(data.get("name") or path.stem), scenes, truth, str(path))


class _CountingLab:
    """A lab that counts the probes it is asked for; everything else goes to the lab it wraps."""

    def __init__(self, lab) -> None:
        self.lab, self.probes = lab, 0

    def capture(self):
        return self.lab.capture()

    def capture_background(self):
        return self.lab.capture_background()

    def probe(self, target, action, **kw):
        self.probes += 1
        return self.lab.probe(target, action, **kw)


def _truth_of(spec, ref: str, sequence: Sequence) -> Property | None:
    from ..bench.probing import user_truth
    from ..dataset import ground_truth

    if spec.name in sequence.truth:
        return sequence.truth[spec.name]
    bundled = ground_truth()
    if spec.name in bundled:
        return bundled[spec.name]
    p = Path(ref)
    if p.suffix in (".yaml", ".yml") and p.parent.is_dir():
        return user_truth(p.parent).get(spec.name)
    return None


def run_sequence(sequence: Sequence, policy: str, seed: int, kb_path: Path,
                 scenes: list[list[str]] | None = None) -> dict:
    """Reason about every scene of ``sequence`` (or just ``scenes``) on the K at ``kb_path``, scoring each object."""
    from ..knowledge import KnowledgeBase
    from ..lab import labs
    from ..lab.base import LabScene
    from ..reasoner.namers import namers
    from ..reasoner.probing import probers
    from ..reasoner.reasoner import PropertyReasoner

    prober = probers.create("measured")
    namer = namers.create("offline")
    objects: list[dict] = []
    probes, seconds = 0, 0.0
    with KnowledgeBase(kb_path) as kb:
        known_before: set[str] = {e.name for e in kb.entries()}
        for k, refs in enumerate(scenes or sequence.scenes):
            lab = labs.create("mujoco")
            try:
                lab.setup(LabScene(refs, name=f"{sequence.name}_{k + 1}"), seed=seed * 100 + k)
                counting = _CountingLab(lab)
                result = PropertyReasoner(kb, namer, prober, policy=policy).run(counting)
                for o in result.objects:
                    index = lab.object_at(o.detection.position)
                    spec = lab.specs[index]
                    truth = _truth_of(spec, refs[index], sequence)
                    base = ObjectName.parse(o.name).base
                    objects.append({
                        "scene": k + 1, "object": o.name, "spec": spec.name,
                        "decided": sorted(p.value for p in o.properties), "truth": truth.value if truth else None,
                        "right": (o.properties == {truth}) if truth else None, "status": o.kb_status,
                        "name_known": base in known_before, "flagged": bool(o.kb.get("lookalike_warning"))})
                    known_before.add(base)
                probes += counting.probes
                seconds += result.timings.get("probe", 0.0) + result.timings.get("decide", 0.0)
            finally:
                lab.close()
        variants = {}
        for e in kb.entries():
            variants.setdefault(e.name, []).append(sorted(p.value for p in e.properties))
    return {"objects": objects, "probes": probes, "seconds": round(seconds, 3), "variants": variants}


def _variants_right(objects: list[dict], variants: dict[str, list[list[str]]]) -> bool:
    """K holds, per name, one variant for each distinct true property seen under that name."""
    seen: dict[str, set[str]] = {}
    for o in objects:
        base = ObjectName.parse(o["object"]).base
        if o["truth"]:
            seen.setdefault(base, set()).add(o["truth"])
    return all(sorted(v[0] for v in variants.get(name, []) if len(v) == 1) == sorted(props)
               for name, props in seen.items())


def _score(runs: list[dict]) -> dict:
    objs = [o for r in runs for o in r["objects"] if o["right"] is not None]
    known = [o for o in objs if o["name_known"]]
    wrong = [o for o in objs if not o["right"]]
    return {
        "objects": len(objs), "right": sum(o["right"] for o in objs),
        "accuracy_pct": round(100.0 * sum(o["right"] for o in objs) / len(objs), 2) if objs else None,
        "known_name_objects": len(known),
        "known_name_accuracy_pct": round(100.0 * sum(o["right"] for o in known) / len(known), 2) if known else None,
        "wrong": len(wrong), "wrong_flagged": sum(o["flagged"] for o in wrong),
        "wrong_silent": sum(not o["flagged"] for o in wrong),
        "warned": sum(o["flagged"] for o in objs),
        "probes_per_sequence": round(statistics.mean(r["probes"] for r in runs), 2),
        "probe_seconds_per_sequence": round(statistics.mean(r["seconds"] for r in runs), 2),
        "variants_right": sum(_variants_right(r["objects"], r["variants"]) for r in runs) if runs[0].get("whole", True)
                          else None,
        "runs": len(runs),
        "statuses": {s: sum(o["status"] == s for o in objs) for s in ("trusted", "confirmed", "contradicted", "probed")},
    }


def bench_kb(out: Path, *, seeds: int = 10, seed: int = 0, policies: tuple[str, ...] = POLICIES,
             sequence: Sequence | None = None, progress: Callable[[str], None] | None = None) -> dict:
    """Run ``sequence`` under each policy for ``seeds`` seeds; write ``bench.json`` and ``report.md`` to ``out``."""
    from ..knowledge import KbPolicy

    for p in policies:
        KbPolicy.parse(p, "--policies")
    sequence = sequence or lookalike_sequence()
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda text: None)
    started = time.perf_counter()
    arms: dict[str, list[dict]] = {}
    for s in range(seed, seed + seeds):
        for policy in policies:
            kb_path = out / f"kb_{policy}_{s}.sqlite"
            for suffix in ("", "-wal", "-shm"):
                Path(f"{kb_path}{suffix}").unlink(missing_ok=True)
            say(f"seed {s}: {policy}")
            run = run_sequence(sequence, policy, s, kb_path)
            arms.setdefault(policy, []).append({"seed": s, **run})
            if policy == "confirm" and "trust" in policies:
                copy = out / f"kb_trust_after_confirm_{s}.sqlite"
                shutil.copyfile(kb_path, copy)
                say(f"seed {s}: {TRUST_ON_CONFIRMED}")
                again = run_sequence(sequence, "trust", s, copy, scenes=[sequence.scenes[-1]])
                again["whole"] = False      # only the last scene: K's variants are confirm's, not scored here
                # scene numbers of this arm: the sequence's last scene
                for o in again["objects"]:
                    o["scene"] = len(sequence.scenes)
                arms.setdefault(TRUST_ON_CONFIRMED, []).append({"seed": s, **again})
    summary = {arm: _score(runs) for arm, runs in arms.items()}
    confirm = summary.get("confirm")
    met = bool(confirm and confirm["accuracy_pct"] == 100.0 and confirm["variants_right"] == confirm["runs"])
    result = {
        "sequence": {"name": sequence.name, "source": sequence.source, "scenes": sequence.scenes},
        "seeds": list(range(seed, seed + seeds)), "policies": list(policies),
        "command": f"probeplan bench kb --seeds {seeds}" + (f" --seed {seed}" if seed else "")
                   + (f" --policies {','.join(policies)}" if tuple(policies) != POLICIES else "")
                   + (f" --sequence {sequence.source}" if sequence.source != "bundled" else "") + f" --out {out}",
        "summary": summary,
        "target": "every property right under confirm, and K holding one variant per distinct property of each name",
        "targets_met": met,
        "runs": arms,
        "wall_s": round(time.perf_counter() - started, 1),
        "machine": {"python": platform.python_version(), "cpus": os.cpu_count(), "platform": platform.platform()},
    }
    (out / "bench.json").write_text(json.dumps(result, indent=2) + "\n")
    (out / "report.md").write_text(report_md(result))
    return result


_COLUMNS = (("accuracy_pct", "accuracy (%)"), ("known_name_accuracy_pct", "accuracy, name already in K (%)"),
            ("probes_per_sequence", "probes / sequence"), ("probe_seconds_per_sequence", "probing s / sequence"),
            ("wrong", "wrong"), ("wrong_flagged", "wrong, with a look-alike warning"),
            ("wrong_silent", "wrong, no warning"), ("warned", "objects with a look-alike warning"),
            ("variants_right", "K variants right (runs)"))


def _rows(d: dict) -> list[list[str]]:
    rows = []
    for arm, s in d["summary"].items():
        rows.append([arm] + [("–" if s[k] is None else f"{s[k]}") for k, _ in _COLUMNS[:-1]]
                    + ["–" if s["variants_right"] is None else f"{s['variants_right']}/{s['runs']}"])
    return rows


def report_md(d: dict) -> str:
    scenes = " → ".join("[" + ", ".join(Path(r).stem for r in sc) + "]" for sc in d["sequence"]["scenes"])
    head = ["policy"] + [label for _, label in _COLUMNS]
    lines = [f"# bench kb: sequence `{d['sequence']['name']}`", "",
             f"Empty K → {scenes}; seeds {d['seeds'][0]}–{d['seeds'][-1]} ({len(d['seeds'])}); "
             f"offline namer, measured prober. Command: `{d['command']}` ({d['wall_s']} s wall).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in _rows(d)]
    lines += ["", f"Target: {d['target']} — {'met' if d['targets_met'] else 'NOT met'}.", ""]
    return "\n".join(lines)


def show(d: dict) -> None:
    print(report_md(d).rstrip())
