"""Commands: ``probeplan scene``, ``probeplan probe`` and ``probeplan bench lab`` (the simulated lab)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer

from ..model import ProbeplanError
from . import app
from .bench import bench_app
from .common import console, emit


def _save_png(img, path: Path) -> Path:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(img).save(path, optimize=False, compress_level=1)
    return path


def camera_dict(cam) -> dict:
    return {"width": cam.width, "height": cam.height, "K": [list(r) for r in cam.K],
            "world_to_camera": [list(r) for r in cam.world_to_camera]}


def _scene_arg(instance: Optional[int], scene: Optional[Path]):
    from ..lab.simulator import instance_scene, scene_from_file

    if (instance is None) == (scene is None):
        raise ProbeplanError("give exactly one of --instance N or --scene FILE")
    return instance_scene(instance) if instance is not None else scene_from_file(scene)


@app.command("scene")
def scene_cmd(
    instance: Optional[int] = typer.Option(None, "--instance", help="Paper instance 1-38."),
    scene: Optional[Path] = typer.Option(None, "--scene", help="Scene YAML listing spec names or spec paths."),
    out: Path = typer.Option(..., "--out", help="Directory for top.png, side.png, the empty-table images and scene.json."),
    seed: int = typer.Option(0, "--seed", help="Seed of layout, lighting and camera jitter."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Lay a scene out on the table and capture it from the top and side cameras."""
    from ..lab import labs
    from .common import dumps

    lab_scene = _scene_arg(instance, scene)
    t0 = time.perf_counter()
    with labs.create("mujoco") as lab:
        lab.setup(lab_scene, seed=seed)
        views = lab.capture()
        background = lab.capture_background()
        wall = time.perf_counter() - t0
        out.mkdir(parents=True, exist_ok=True)
        images = {v: str(_save_png(views.images[v], out / f"{v}.png")) for v in views.images}
        bg = {v: str(_save_png(background.images[v], out / f"background_{v}.png")) for v in background.images}
        result = {
            "scene": lab_scene.name,
            "seed": seed,
            "objects": list(lab_scene.objects),
            "instruction": lab_scene.instruction,
            "images": images,
            "background": bg,
            "cameras": {v: camera_dict(c) for v, c in views.cameras.items()},
            "table_height": views.table_height,
            # Where the simulator put each object: ground truth for scoring detection, not for the reasoner.
            "layout": [o.to_dict() for o in lab.layout()],
            "wall_time_s": round(wall, 3),
        }
    (out / "scene.json").write_text(dumps(result) + "\n")

    def human(r: dict) -> None:
        console.print(f"scene {r['scene']} (seed {r['seed']}): {len(r['objects'])} objects -> {out}/top.png, "
                      f"{out}/side.png in {r['wall_time_s']:.2f} s", soft_wrap=True)

    emit(result, as_json, human)
