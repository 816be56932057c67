"""A probe a person can watch: its recording as animated WebP, a zoomed difference view, a sensing plot.

Everything here works from a :class:`~probeplan.lab.base.ProbeRecord` alone (images, frames and the
robot's sensing), so a real robot's probes get the same media as the simulator's.

- ``animation_<view>.webp``: the recorded frames, each captioned with the time and the motion phase, for
  every view the lab recorded (the simulator: the side view, and the top view too for bend and fold).
- ``difference.png`` (push): the before / during / after side captures cropped around the object and
  enlarged, and beside them where the during and after captures differ from the before one, so a squash
  of a few millimetres, and whether it stays, shows.
- ``sensing.png``: the force the acting arm felt and how far its end effector travelled over time, the
  phases shaded.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from .model import ProbeAction, ProbeplanError

if TYPE_CHECKING:                                   # only for the annotations: no lab import at run time
    from .lab.base import ProbeFrame, ProbeRecord, SensingSeries

#: Playback rate of the animations (frames per second).
FPS = 8
#: zlib level of the PNGs: the fastest, since a run writes several per probe (files about a tenth larger).
PNG_LEVEL = 1
#: Colours of the shaded motion phases in the sensing plot.
PHASE_COLOURS = {"settle": "#eeeeee", "approach": "#dde8f5", "deform": "#f9d9c4", "hold": "#f6c2a0",
                 "recover": "#d5efd0", "release": "#e6dcf2", "settle_after": "#eeeeee"}


def _replace_with(path: Path, write) -> Path:
    """Call ``write(tmp)`` for a temporary sibling of ``path``, then rename it over ``path`` (atomic)."""
    import os
    import tempfile

    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:                               # Pillow without sized default fonts
        return ImageFont.load_default()


def _caption(image, text: str):
    """``image`` (PIL) with ``text`` on a dark band along its top edge."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(image)
    size = max(10, image.height // 18)
    font = _font(size)
    draw.rectangle([0, 0, image.width, size + 6], fill=(0, 0, 0))
    draw.text((4, 2), text, fill=(255, 255, 255), font=font)
    return image


def save_animation(frames: list[ProbeFrame], view: str, path: Path, title: str = "") -> Path:
    """The frames of ``view`` as a looping animated WebP, each captioned with its time and phase."""
    from PIL import Image

    if not frames:
        raise ProbeplanError(f"cannot write {path}: the probe has no recorded frames")
    images = []
    for f in frames:
        img = Image.fromarray(f.images[view][..., :3])
        images.append(_caption(img, f"{title + '  ' if title else ''}{f.time:4.1f} s  {f.phase.replace('_', ' ')}"))
    duration = int(round(1000 / FPS))

    def write(tmp: Path) -> None:
        images[0].save(tmp, format="WEBP", save_all=True, append_images=images[1:], duration=duration, loop=0,
                       quality=70, method=2)

    return _replace_with(Path(path), write)


def object_box(record: ProbeRecord, view: str, margin: float = 0.25) -> tuple[int, int, int, int]:
    """The pixel box (x0, y0, x1, y1) of ``view`` around the object at the probing station: its perceived
    footprint and height (the probe's target) at the station's centre, widened by ``margin`` of its size and
    by the few centimetres the robot may put it down off centre, projected with the calibrated camera."""
    import numpy as np

    cam = record.cameras[view]
    half = max(record.target.long_side, record.target.short_side) / 2 * (1 + margin) + 0.02
    top = record.table_height + record.target.height * (1 + margin) + 0.01
    corners = np.array([[x, y, z] for x in (-half, half) for y in (-half, half) for z in (record.table_height, top)])
    uv = cam.project(corners)
    x0, y0 = np.floor(uv.min(axis=0)).astype(int)
    x1, y1 = np.ceil(uv.max(axis=0)).astype(int)
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(cam.width, x1), min(cam.height, y1)
    if x1 - x0 < 8 or y1 - y0 < 8:                   # the object is not in this view: show all of it
        return 0, 0, cam.width, cam.height
    return int(x0), int(y0), int(x1), int(y1)


def _difference(a, b):
    """How much ``a`` differs from ``b`` per pixel, as an orange heat image (brighter: more different)."""
    import numpy as np

    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    diff = d[..., 0] + d[..., 1] + d[..., 2]        # whole numbers: the sum over the channels, written out
    heat = np.clip(diff * (255.0 / 120.0), 0, 255).astype(np.uint8)     # a fixed scale, so images compare
    return np.stack([heat, (heat * 0.55).astype(np.uint8), np.zeros_like(heat)], axis=2)


def save_difference_view(record: ProbeRecord, path: Path, view: str = "side", panel_height: int = 240) -> Path:
    """Before, during and after of ``view`` cropped around the object and enlarged to ``panel_height``, then
    where during and after differ from before (a fixed scale: black is no change), side by side with labels."""
    import numpy as np
    from PIL import Image, ImageDraw

    before, during, after = (np.asarray(record.images[ph][view])[..., :3] for ph in ("before", "during", "after"))
    x0, y0, x1, y1 = object_box(record, view)
    panels = [("before", before), ("during", during), ("after", after),
              ("during vs before", _difference(during, before)), ("after vs before", _difference(after, before))]
    scale = panel_height / max(1, y1 - y0)
    width = max(1, int(round((x1 - x0) * scale)))
    label_h, gap = 22, 6
    sheet = Image.new("RGB", (len(panels) * width + (len(panels) - 1) * gap, panel_height + label_h), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    font = _font(14)
    for k, (label, img) in enumerate(panels):
        crop = Image.fromarray(np.ascontiguousarray(img[y0:y1, x0:x1])).resize((width, panel_height), Image.LANCZOS)
        x = k * (width + gap)
        sheet.paste(crop, (x, label_h))
        draw.text((x + 2, 3), label, fill=(0, 0, 0), font=font)
    return _replace_with(Path(path), lambda tmp: sheet.save(tmp, format="PNG", compress_level=PNG_LEVEL))


def travel(sensing: SensingSeries):
    """How far the acting end effector is from where the deforming motion started, over time (metres)."""
    import numpy as np

    phases = np.array(sensing.phase)
    started = np.nonzero(np.isin(phases, ["deform", "hold"]))[0]
    start = sensing.ee_position[started[0]] if len(started) else sensing.ee_position[0]
    return np.linalg.norm(sensing.ee_position - start, axis=1)


def save_sensing_plot(record: ProbeRecord, path: Path, title: str = "") -> Path:
    """Force and travel of the acting end effector over time, the motion phases shaded and named.

    For a push the lower panel is the pad's height above the table, with the object's measured top and the
    lowest point the pad was told to reach; for a bend or fold, how far the moving gripper is from where the
    deforming motion started, with the length of the commanded motion.
    """
    import numpy as np

    from .chart import Level, Line, Panel, draw_chart

    sensing = record.sensing
    t = np.asarray(sensing.time, float)
    if len(t) == 0:
        raise ProbeplanError(f"cannot write {path}: the probe's sensing series is empty")
    phases = list(sensing.phase)
    start = 0
    spans = []
    for i in range(1, len(phases) + 1):
        if i == len(phases) or phases[i] != phases[start]:
            spans.append((phases[start], float(t[start]), float(t[i - 1]), PHASE_COLOURS.get(phases[start], "#f2f2f2")))
            start = i
    force = Panel("force (N)", [Line(np.asarray(sensing.force, float), "#b03a2e")])
    commanded = (float(sensing.extra["commanded_travel"][0]) * 1000
                 if len(sensing.extra.get("commanded_travel", ())) else None)
    if record.action is ProbeAction.PUSH:
        height = (np.asarray(sensing.ee_position)[:, 2] - record.table_height) * 1000
        top = record.target.height * 1000
        levels = [Level(top, "#7d6608", "measured top of the object", dash=2)]
        if commanded is not None:
            levels.append(Level(top - commanded, "#1f618d", "commanded lowest point"))
        lower = Panel("height (mm)", [Line(height, "#1f618d", "pad above the table")], levels,
                      ylim=(0.0, max(top * 1.6, float(np.percentile(height, 60)) * 1.1)), legend=True)
    else:
        levels = [Level(commanded, "#1f618d", "commanded")] if commanded is not None else []
        lower = Panel("travel (mm)", [Line(travel(sensing) * 1000, "#1f618d", "gripper's distance from its start")],
                      levels, legend=True)
    chart = draw_chart(t, [force, lower], spans=spans, title=title,
                       span_labels=("approach", "deform", "hold", "recover", "release"))
    return _replace_with(Path(path), lambda tmp: chart.save(tmp, format="PNG", compress_level=PNG_LEVEL))


def probe_media(record: ProbeRecord, directory: Path) -> dict[str, Path]:
    """The media the record allows, by key (``animation_<view>``, ``difference``, ``sensing_plot``), and the
    file :func:`save_probe_media` writes each to; nothing is written."""
    directory = Path(directory)
    media: dict[str, Path] = {}
    if record.frames:
        for view in record.frames[0].images:           # the views the lab recorded, side first
            media[f"animation_{view}"] = directory / f"animation_{view}.webp"
    if record.action is ProbeAction.PUSH and "side" in record.background and "side" in record.cameras:
        media["difference"] = directory / "difference.png"
    if len(record.sensing.time):
        media["sensing_plot"] = directory / "sensing.png"
    return media


def save_probe_media(record: ProbeRecord, directory: Path, title: str = "") -> dict[str, Path]:
    """Every medium the record allows, in ``directory`` (:func:`probe_media`); returns them by key."""
    media = probe_media(record, directory)
    for key, path in media.items():
        if key.startswith("animation_"):
            save_animation(record.frames, key.removeprefix("animation_"), path, title)
        elif key == "difference":
            save_difference_view(record, path)
        else:
            save_sensing_plot(record, path, f"{title}: {record.action.value} and recover" if title else "")
    return media
