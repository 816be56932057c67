"""Writing camera images to disk, for every stage that keeps them as evidence or output."""

from __future__ import annotations

from pathlib import Path

from .model import ProbeplanError


def save_png(path: Path, image) -> Path:
    """Write an RGB (or RGBA: alpha dropped) uint8 image as PNG, creating its directory.

    Fast compression: these are evidence and reports, not archives. A failed
    write is one :class:`ProbeplanError` naming the file.
    """
    # imported here: commands that never write an image should not pay for OpenCV at start-up
    import cv2
    import numpy as np

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rgb = np.ascontiguousarray(np.asarray(image)[..., :3])
    try:
        ok = cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 1])
    except cv2.error as e:                      # e.g. a file name OpenCV has no writer for
        raise ProbeplanError(f"cannot write image {path}: {str(e).strip().splitlines()[-1]}") from None
    if not ok:
        raise ProbeplanError(f"cannot write image {path}")
    return path
