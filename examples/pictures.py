"""Make the README's pictures from a real run: the report as a browser shows it, and one probe.

    python examples/pictures.py [IMAGES_DIR]        # default: docs/images (what `make pictures` runs)

Runs the whole method on paper instance 15 with a fresh knowledge base (into out/pictures), then writes

- ``report.png``: the top of ``report.html`` in headless Chromium;
- ``probe_fold.png``: six frames of the robot folding the blue sheet (top camera), over the probe's force
  and travel plot;
- ``probe_push.png``: the zoomed before / during / after view of a push, with where it changed.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from PIL import Image

from probeplan.report.browser import screenshot
from probeplan.run import RunOptions, run

ROOT = Path(__file__).resolve().parent.parent


def frames_sheet(animation: Path, plot: Path, out: Path, count: int = 6, columns: int = 3) -> Path:
    """``count`` evenly spaced frames of ``animation`` in a grid, with ``plot`` underneath, as one PNG."""
    with Image.open(animation) as anim:
        picks = [round(k * (anim.n_frames - 1) / (count - 1)) for k in range(count)]
        frames = []
        for k in picks:
            anim.seek(k)
            frames.append(anim.convert("RGB").copy())
    w, h = frames[0].size
    rows = -(-count // columns)
    with Image.open(plot) as p:
        chart = p.convert("RGB")
        chart = chart.resize((columns * w, round(chart.height * columns * w / chart.width)))
    sheet = Image.new("RGB", (columns * w, rows * h + chart.height), "white")
    for i, f in enumerate(frames):
        sheet.paste(f, ((i % columns) * w, (i // columns) * h))
    sheet.paste(chart, (0, rows * h))
    sheet.save(out)
    return out


def main(images: Path) -> int:
    work = ROOT / "out" / "pictures"
    shutil.rmtree(work, ignore_errors=True)
    data = run(RunOptions(out=work, instance=15, kb=work / "kb.sqlite")).to_dict()
    images.mkdir(parents=True, exist_ok=True)
    screenshot(work / "report.html", images / "report.png", width=1280, height=1500)
    by_action = {o["evidence"]["action"]: o for o in data["objects"] if o["source"] == "probed"}
    fold = by_action["fold"]["evidence"]["media"]
    frames_sheet(Path(fold["animation_top"]), Path(fold["sensing_plot"]), images / "probe_fold.png")
    shutil.copyfile(by_action["push"]["evidence"]["media"]["difference"], images / "probe_push.png")
    for name in ("report.png", "probe_fold.png", "probe_push.png"):
        print(images / name)
    return 0 if data["success"] else 1


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "images"))
