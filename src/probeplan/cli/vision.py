"""Commands: ``probeplan detect`` (perception with a chosen detector) and ``probeplan label`` (the ViT label).

The option types here (``DetectorOpt``, ``DetectorWeightsOpt``, ``VitWeightsOpt``, …)
are meant to be reused by every command that runs perception or the
``image+name`` probing variant, so the flags read the same everywhere.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..fileio import write_atomically
from ..model import ProbeplanError
from .app import app
from .common import emit

DetectorOpt = Annotated[str, typer.Option(
    "--detector", metavar="classical|grounding-dino", help="What finds the objects (default: classical segmentation).")]
DetectorWeightsOpt = Annotated[Optional[Path], typer.Option(
    "--detector-weights", metavar="DIR",
    help="Local Grounding DINO directory (model + processor); default $PROBEPLAN_GDINO.")]
BoxThresholdOpt = Annotated[Optional[float], typer.Option(
    "--box-threshold", metavar="P", help="grounding-dino: keep boxes scoring above this (default 0.30).")]
TextThresholdOpt = Annotated[Optional[float], typer.Option(
    "--text-threshold", metavar="P", help="grounding-dino: phrase tokens above this name a box (default 0.25).")]
PromptWordsOpt = Annotated[Optional[str], typer.Option(
    "--prompt-words", metavar="LIST", help="grounding-dino: comma-separated prompt phrases (default: object).")]
VitWeightsOpt = Annotated[Optional[Path], typer.Option(
    "--vit-weights", metavar="DIR", help="Local ViT image-classifier directory; default $PROBEPLAN_VIT.")]


def detector_from_options(detector: str, weights: Optional[Path], box_threshold: Optional[float] = None,
                          text_threshold: Optional[float] = None, prompt_words: Optional[str] = None):
    """The detector the flags ask for (see :mod:`probeplan.reasoner.perception.detectors`)."""
    from ..reasoner.perception.detectors import resolve_detector

    words = None
    if prompt_words is not None:
        words = tuple(w.strip() for w in prompt_words.split(","))
    return resolve_detector(detector, weights=weights, box_threshold=box_threshold,
                            text_threshold=text_threshold, words=words)


def _read_image(path: Path):
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    if not path.is_file():
        raise ProbeplanError(f"image {path} does not exist")
    try:
        return np.asarray(Image.open(path).convert("RGB"))
    except (UnidentifiedImageError, OSError):
        raise ProbeplanError(f"{path} is not an image") from None


def read_capture(directory: Path):
    """(views, background) from a directory written by ``probeplan scene``."""
    from ..lab.base import CameraModel, Views

    meta_path = directory / "scene.json"
    if not meta_path.is_file():
        raise ProbeplanError(f"{directory} holds no scene.json (write one with: probeplan scene --out DIR)")
    try:
        meta = json.loads(meta_path.read_text())
        cams = {v: CameraModel(v, int(c["width"]), int(c["height"]), tuple(tuple(r) for r in c["K"]),
                               tuple(tuple(r) for r in c["world_to_camera"]))
                for v, c in meta["cameras"].items()}
        table = float(meta["table_height"])
    except (ValueError, KeyError, TypeError) as e:
        raise ProbeplanError(f"{meta_path} is not a scene capture ({type(e).__name__}: {e})") from None
    views = Views({v: _read_image(directory / f"{v}.png") for v in ("top", "side")}, cams, table)
    background = Views({v: _read_image(directory / f"background_{v}.png") for v in ("top", "side")}, cams, table)
    return views, background


def _capture(views_dir: Optional[Path], instance: Optional[int], scene: Optional[Path], seed: int):
    if views_dir is not None:
        if instance is not None or scene is not None:
            raise ProbeplanError("give one of --views DIR, --instance N or --scene FILE")
        return read_capture(views_dir)
    from ..lab import labs
    from .lab import _scene_arg

    lab_scene = _scene_arg(instance, scene)
    with labs.create("mujoco") as lab:
        lab.setup(lab_scene, seed=seed)
        return lab.capture(), lab.capture_background()


@app.command("detect")
def detect_cmd(
    views_dir: Optional[Path] = typer.Option(None, "--views", metavar="DIR", help="A capture written by probeplan scene."),
    instance: Optional[int] = typer.Option(None, "--instance", metavar="N", help="Paper instance 1-38 (captured in the lab)."),
    scene: Optional[Path] = typer.Option(None, "--scene", metavar="FILE", help="Scene YAML (captured in the lab)."),
    seed: int = typer.Option(0, "--seed", metavar="S", help="Lab seed for --instance / --scene."),
    detector: DetectorOpt = "classical",
    detector_weights: DetectorWeightsOpt = None,
    box_threshold: BoxThresholdOpt = None,
    text_threshold: TextThresholdOpt = None,
    prompt_words: PromptWordsOpt = None,
    out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR", help="Write the annotated views and detection.json here."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Find, measure and name the objects of one capture with the chosen detector."""
    from ..reasoner.perception import perceive
    from .common import dumps

    det = detector_from_options(detector, detector_weights, box_threshold, text_threshold, prompt_words)
    views, background = _capture(views_dir, instance, scene, seed)
    t0 = time.perf_counter()
    found = perceive(views, background, detector=det)
    wall = time.perf_counter() - t0
    boxes = getattr(det, "last_boxes", None)
    result = {
        "detector": det.name,
        "weights": str(det.model.path) if hasattr(det, "model") else None,
        "objects": [o.to_dict() for o in found.objects],
        "boxes": {v: [b.to_dict() for b in bs] for v, bs in boxes.items()} if boxes is not None else None,
        "images": {},
        "wall_time_s": round(wall, 3),
    }
    if out is not None:
        from ..images import save_png

        out.mkdir(parents=True, exist_ok=True)
        for view, img in found.annotated("bb+graph", labels="name").items():
            result["images"][view] = str(save_png(out / f"annotated_{view}.png", img))
        write_atomically(out / "detection.json", dumps(result) + "\n")

    def human(r: dict) -> None:
        from .common import console

        console.print(f"{r['detector']}: {len(r['objects'])} objects in {r['wall_time_s']:.2f} s", soft_wrap=True)
        for o in r["objects"]:
            console.print(f"  {o['index']:2d}  {o['name']:28s} top {o['top_box']}  side {o['side_box']}", soft_wrap=True)

    emit(result, as_json, human)


@app.command("label")
def label_cmd(
    image: Path = typer.Argument(..., metavar="IMAGE", help="Image of one object (PNG, JPEG, …)."),
    vit_weights: VitWeightsOpt = None,
    name: Optional[str] = typer.Option(None, "--name", metavar="NAME", help="The object's name: the label when no ViT is configured."),
    top: int = typer.Option(5, "--top", metavar="N", min=1, help="How many classes to list."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Label an object image as the image+name probing variant does: a local ViT, else the given name."""
    from ..llm.labeler import load_labeller

    img = _read_image(image)
    labeller = load_labeller(vit_weights)
    if labeller is None:
        if not name:
            raise ProbeplanError("no ViT configured: give --vit-weights DIR, set PROBEPLAN_VIT, or pass --name")
        result = {"label": name, "source": "name", "weights": None, "classes": []}
    else:
        classes = labeller.classify(img, top=top)
        result = {"label": classes[0].label, "source": "vit", "weights": str(labeller.path),
                  "classes": [{"label": c.label, "score": round(c.score, 4)} for c in classes]}

    def human(r: dict) -> None:
        from .common import console

        console.print(f"{r['label']}  ({r['source']})", soft_wrap=True)
        for c in r["classes"]:
            console.print(f"  {c['score']:.3f}  {c['label']}", soft_wrap=True)

    emit(result, as_json, human)
