"""Offscreen rendering on the CPU (EGL through Mesa) with one GL context for the whole process."""

from __future__ import annotations

import os
import threading

# The GL backend (MUJOCO_GL) is chosen for the whole package in probeplan.lab, before this imports MuJoCo.
import mujoco
import numpy as np

from ..model import ProbeplanError

_context = None
_size = (0, 0)


_warming: threading.Thread | None = None

#: A model whose one frame makes Mesa build its renderer and compile the shaders every scene needs.
_WARM_UP_MODEL = """<mujoco><visual><global offwidth="64" offheight="48"/><quality shadowsize="256"/></visual>
<asset><texture name="t" type="2d" builtin="checker" width="16" height="16"/><material name="m" texture="t"/></asset>
<worldbody><light pos="0 0 2" castshadow="true"/><camera name="c" pos="0 0 1"/>
<geom type="plane" size="1 1 .1" material="m"/><geom type="box" size=".1 .1 .1" pos="0 0 .1" rgba=".8 .2 .2 1"/>
</worldbody></mujoco>"""


def warm_up(width: int, height: int) -> None:
    """Open the GL context and render one small frame on a thread of its own (EGL only).

    The first frame of a process costs about a tenth of a second inside Mesa (opening the device,
    compiling shaders), without Python's lock; started while the caller imports and lays out the
    scene, it is done by the time the first real frame is drawn. The context is released again, so
    the thread that renders next can make it its own.
    """
    global _warming
    if _warming is not None or _context is not None or os.environ.get("MUJOCO_GL", "").lower() != "egl":
        return
    _warming = threading.Thread(target=_warm, args=(width, height), name="probeplan-gl-warm-up", daemon=True)
    _warming.start()


def _warm(width: int, height: int) -> None:
    global _context, _size
    try:
        import mujoco.egl as mjegl
        from mujoco.egl import egl_ext as EGL

        _gl(width, height)                   # this thread's: _gl waits only for a warm-up of another thread
        model = mujoco.MjModel.from_xml_string(_WARM_UP_MODEL)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        renderer = ModelRenderer(model, 64, 48)
        renderer.render(data, "c")
        renderer.close()
        EGL.eglMakeCurrent(mjegl.EGL_DISPLAY, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
    except Exception:       # the renderer's own first use reports what is wrong, in one line
        _context, _size = None, (0, 0)


def _gl(width: int, height: int):
    """The process's GL context, created on first use (creating one per model would cost far more)."""
    global _context, _size
    if _warming is not None and _warming is not threading.current_thread():
        _warming.join()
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

    def render(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...] = (),
               scale: float = 1.0) -> np.ndarray:
        """The camera's image; ``scale`` < 1 renders a smaller one (e.g. 0.5: half the width and height)."""
        rect = self._draw(data, camera, hidden_groups, scale)
        img = np.empty((rect.height, rect.width, 3), np.uint8)
        mujoco.mjr_readPixels(img, None, rect, self._ctx)
        return np.ascontiguousarray(img[::-1])

    def _draw(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...], scale: float = 1.0):
        """Draw the camera's view into the offscreen buffer; the rectangle drawn."""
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
        rect = self._rect
        if scale != 1.0:
            rect = mujoco.MjrRect(0, 0, max(1, int(self.width * scale)), max(1, int(self.height * scale)))
        mujoco.mjr_render(rect, self._scene, self._ctx)
        return rect

    def render_depth(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...] = ()) -> np.ndarray:
        """Distance along the camera's axis to the nearest surface per pixel (metres), as a depth camera measures."""
        self._draw(data, camera, hidden_groups)
        return self._read_depth()

    def render_rgbd(self, data: mujoco.MjData, camera: str, hidden_groups: tuple[int, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
        """The camera's image and its depth (as :meth:`render_depth`), from one drawing of the scene."""
        return self.render(data, camera, hidden_groups), self._read_depth()

    @property
    def far(self) -> float:
        """The far clipping distance (m): the depth of a pixel where nothing was drawn."""
        return float(self.model.vis.map.zfar * self.model.stat.extent)

    def _read_depth(self) -> np.ndarray:
        """The depth of what was drawn last, in metres along the camera's axis."""
        depth = np.empty((self.height, self.width), np.float32)
        mujoco.mjr_readPixels(None, depth, self._rect, self._ctx)
        near, far = self.model.vis.map.znear * self.model.stat.extent, self.far
        return np.ascontiguousarray((near / (1.0 - depth.astype(np.float64) * (1.0 - near / far)))[::-1])

    def close(self) -> None:
        if self._ctx is not None:
            _gl(self.width, self.height)
            self._ctx.free()
            self._ctx = None
