"""Offscreen rendering on the CPU (EGL through Mesa) with one GL context for the whole process."""

from __future__ import annotations

import os

# The GL backend (MUJOCO_GL) is chosen for the whole package in probeplan.lab, before this imports MuJoCo.
import mujoco
import numpy as np

from ..model import ProbeplanError

_context = None
_size = (0, 0)


def _gl(width: int, height: int):
    """The process's GL context, created on first use (creating one per model would cost far more)."""
    global _context, _size
    if _context is None or _size[0] < width or _size[1] < height:
        try:
            from mujoco.rendering.classic import gl_context
            _context = gl_context.GLContext(width, height)
        except Exception as e:  # the message of a missing EGL/Mesa library is long and platform-specific
            raise ProbeplanError(f"cannot open an offscreen renderer with MUJOCO_GL={os.environ.get('MUJOCO_GL')}: "
                                 f"{str(e).splitlines()[0] if str(e) else type(e).__name__} (run `make setup`)") from None
        _size = (width, height)
    _context.make_current()
    return _context


class ModelRenderer:
    """Renders one compiled model from its named cameras."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
        _gl(width, height)
        self.model, self.width, self.height = model, width, height
        self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        self._scene = mujoco.MjvScene(model, maxgeom=4000)
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED

    def render(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...] = ()) -> np.ndarray:
        _gl(self.width, self.height)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        opt = mujoco.MjvOption()
        opt.geomgroup[:4] = 1  # MuJoCo shows only groups 0-2 by default; the lab uses 3 for objects, 5 for unseen ones
        opt.geomgroup[4:] = 0
        for g in hidden_groups:
            opt.geomgroup[g] = 0
        # flex objects are drawn by their skin alone, in the same groups as geoms
        opt.flexgroup[:] = opt.geomgroup[:]
        opt.flags[mujoco.mjtVisFlag.mjVIS_FLEXEDGE] = 0
        self._cam.fixedcamid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        mujoco.mjv_updateScene(self.model, data, opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        img = np.empty((self.height, self.width, 3), np.uint8)
        mujoco.mjr_readPixels(img, None, self._rect, self._ctx)
        return np.ascontiguousarray(img[::-1])

    def render_depth(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...] = ()) -> np.ndarray:
        """Distance along the camera's axis to the nearest surface per pixel (metres), as a depth camera measures."""
        self.render(data, camera, hidden_groups)
        depth = np.empty((self.height, self.width), np.float32)
        mujoco.mjr_readPixels(None, depth, self._rect, self._ctx)
        m = self.model
        near, far = m.vis.map.znear * m.stat.extent, m.vis.map.zfar * m.stat.extent
        return np.ascontiguousarray((near / (1.0 - depth.astype(np.float64) * (1.0 - near / far)))[::-1])

    def close(self) -> None:
        if self._ctx is not None:
            _gl(self.width, self.height)
            self._ctx.free()
            self._ctx = None
