"""The lab's fixed surroundings (``world.yaml``) and the seed-drawn jitter of cameras and lights."""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from .base import CameraModel
from ..fileio import load_yaml


def world_config() -> dict[str, Any]:
    """A fresh copy of the lab settings (callers may change their copy)."""
    return copy.deepcopy(_cached_world())


@lru_cache
def _cached_world() -> dict[str, Any]:
    return load_yaml(resources.files("probeplan.lab").joinpath("world.yaml").read_text())


def rng_for(seed: int, stream: str) -> np.random.Generator:
    """An independent random stream per purpose, so e.g. adding a light does not move the objects."""
    return np.random.default_rng([int(seed) & 0xFFFFFFFF, sum(ord(c) * 131 ** i for i, c in enumerate(stream)) & 0xFFFFFFFF])


@dataclass(frozen=True)
class CameraPose:
    name: str
    pos: np.ndarray
    lookat: np.ndarray
    up: np.ndarray
    fovy: float  # degrees

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """MuJoCo camera axes in world coordinates: x right, y up, z backwards."""
        f = self.lookat - self.pos
        f = f / np.linalg.norm(f)
        x = np.cross(f, self.up)
        x = x / np.linalg.norm(x)
        y = np.cross(x, f)
        return x, y, -f

    def xyaxes(self) -> str:
        x, y, _ = self.axes()
        return " ".join(f"{v:.6f}" for v in (*x, *y))

    def model(self, width: int, height: int) -> CameraModel:
        """The calibrated pinhole model of this camera (OpenCV convention)."""
        x, y, z = self.axes()
        R = np.vstack([x, -y, -z])
        t = -R @ self.pos
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, t
        f = (height / 2) / math.tan(math.radians(self.fovy) / 2)
        K = ((f, 0.0, width / 2), (0.0, f, height / 2), (0.0, 0.0, 1.0))
        return CameraModel(self.name, width, height, K, tuple(tuple(float(v) for v in row) for row in T))


def camera_poses(cams: dict, jitter: dict, rng: np.random.Generator | None) -> dict[str, CameraPose]:
    out = {}
    for name, c in cams.items():
        pos, look = np.array(c["pos"], float), np.array(c["lookat"], float)
        fovy = float(c["fovy"])
        if rng is not None:
            pos = pos + rng.uniform(-1, 1, 3) * jitter["camera_pos"]
            look = look + rng.uniform(-1, 1, 3) * jitter["camera_lookat"]
            fovy += rng.uniform(-1, 1) * jitter["camera_fovy"]
        out[name] = CameraPose(name, pos, look, np.array(c["up"], float), fovy)
    return out


@dataclass(frozen=True)
class LightPose:
    pos: np.ndarray
    dir: np.ndarray
    diffuse: float
    castshadow: bool


def light_poses(lights: list, jitter: dict, rng: np.random.Generator | None) -> list[LightPose]:
    out = []
    for li in lights:
        pos, look = np.array(li["pos"], float), np.array(li["lookat"], float)
        diffuse = float(li["diffuse"])
        if rng is not None:
            pos = pos + rng.uniform(-1, 1, 3) * jitter["light_pos"]
            diffuse *= 1 + rng.uniform(-1, 1) * jitter["light_diffuse"]
        d = look - pos
        out.append(LightPose(pos, d / np.linalg.norm(d), diffuse, bool(li.get("castshadow", False))))
    return out
