"""Carrying a plan out in the lab, and what it leaves in a run folder.

``run --execute`` and ``probeplan execute`` both end here: the lab lays the same
scene out again (same seed, so the objects lie where perception found them),
executes the plan's steps through :meth:`probeplan.lab.base.Lab.execute`, and
this module writes the film of it (animated WebP from the side camera), the
packed bin from above and from the side, and the run JSON's ``execution``
section. Paper-style plan scripts are never run here: their steps come from the
trace the validator's sandbox printed.
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import Callable

from ..fileio import write_atomically
from ..images import save_png
from ..lab.base import ExecutionRecord, Lab, LabScene, ProbeTarget
from ..model import Dimension, Primitive, ProbeplanError, Step

#: The film's frame rate on playback; the lab records one frame per ``execution.video.interval`` simulated.
PLAYBACK_FPS = 10
_STEP_LINE = re.compile(rf"^({'|'.join(p.value for p in Primitive)})\s+(\S+)\s*$")


def save_animation(frames: list, path: Path, fps: float = PLAYBACK_FPS) -> Path | None:
    """Write ``frames`` (H × W × 3 uint8) as an animated WebP (Pillow's encoder); None when there are none."""
    from PIL import Image

    if not frames:
        return None
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    images = [Image.fromarray(f) for f in frames]
    tmp = path.with_name(f".{path.name}.tmp")
    images[0].save(tmp, format="WEBP", save_all=True, append_images=images[1:], duration=int(round(1000 / fps)),
                   loop=0, quality=55, method=0)
    tmp.replace(path)
    return path


def save_execution(record: ExecutionRecord, out: Path) -> dict:
    """The execution's files under ``out/execution/`` and its JSON section (with the files' paths)."""
    d = Path(out).resolve() / "execution"
    d.mkdir(parents=True, exist_ok=True)
    files = {k: str(save_png(d / f"{k}.png", img)) for k, img in record.images.items()}
    video = save_animation(record.frames, d / "execution.webp")
    if video is not None:
        files["video"] = str(video)
    section = record.to_dict()
    section["files"] = files
    section["video_frames"] = len(record.frames)
    section["frame_interval_s"] = record.frame_interval_s
    write_atomically(d / "execution.json", json.dumps(section, indent=2) + "\n")
    return section


def execute(lab_factory: Callable[[], Lab], scene: LabScene, seed: int, steps: list[Step],
            targets: dict[str, ProbeTarget], out: Path, frames: bool = True) -> dict:
    """Lay ``scene`` out again, carry ``steps`` out, write the files; returns the ``execution`` section."""
    t0 = time.perf_counter()
    lab = lab_factory()
    try:
        lab.setup(scene, seed=seed)
        record = lab.execute(steps, targets, frames=frames)
    finally:
        lab.close()
    section = save_execution(record, out)
    section["wall_time_s"] = round(time.perf_counter() - t0, 3)
    return section


def steps_from_lines(lines: list[str]) -> list[Step]:
    """The plan steps in a trace: lines ``<action> <object>`` (anything else — ``Cannot …`` — is not a step)."""
    steps = []
    for line in lines:
        m = _STEP_LINE.match(line.strip().strip("'\""))
        if m:
            steps.append(Step(Primitive(m.group(1)), m.group(2)))
    return steps


def targets_from_detections(detections: list[dict], names: dict[int, str] | None = None) -> dict[str, ProbeTarget]:
    """Where to act on each object, from a run JSON's ``detections`` (perception's own record)."""
    out = {}
    for det in detections:
        fp = (det.get("measurements") or {}).get("footprint") or {}
        name = (names or {}).get(det["index"], det["name"])
        out[name] = ProbeTarget(tuple(det["position"]), tuple(det["extent"]), float(det["height"]),
                                Dimension(det["dimension"]), name, fp.get("length"), fp.get("width"),
                                det.get("orientation"))
    return out


def read_run(run_dir: Path) -> dict:
    path = Path(run_dir) / "run.json"
    if not path.is_file():
        raise ProbeplanError(f"{run_dir}: no run.json here (give the --out folder of a `probeplan run`)")
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ProbeplanError(f"{path}: not a readable run JSON ({e})") from None
    for key in ("scene", "plan", "detections", "objects"):
        if key not in data:
            raise ProbeplanError(f"{path}: the run JSON has no {key!r}")
    return data


def scene_of_run(data: dict) -> LabScene:
    """The scene an earlier run laid out."""
    from ..lab.simulator import instance_scene, scene_from_file

    src = str(data["scene"].get("source", ""))
    m = re.fullmatch(r"paper instance (\d+)", src)
    if m:
        return instance_scene(int(m.group(1)))
    if not Path(src).is_file():
        raise ProbeplanError(f"the run's scene file {src!r} is not there any more")
    return scene_from_file(src)


def run_targets(data: dict) -> dict[str, ProbeTarget]:
    """Name → where to act, for an earlier run's objects (the name the reasoner gave each detection)."""
    names = {o["detection"]["index"]: o["name"] for o in data["objects"] if "detection" in o}
    return targets_from_detections(data["detections"], names)
