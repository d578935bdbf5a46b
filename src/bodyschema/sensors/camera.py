"""A fixed MuJoCo camera that returns RGB frames, as a CCD camera would; it attaches to any body.

A :class:`Camera` renders one named ``<camera>`` of any compiled model: the planar arm's overhead
camera, the humanoid's head camera and the fingertip rig's side camera are all this class
(``body.attach(Camera(...))``), with a scene option for bodies that hide geom groups and a
segmentation image for grading perception.

One :class:`mujoco.Renderer` is created per camera on the first frame and reused for every frame
(creating one per frame costs an OpenGL context each time); call :meth:`Camera.close` (or use the
camera as a context manager) to free it. The renderer belongs to the process that made it: the camera
is registered with :mod:`bodyschema._mujoco`, which releases it before a fork and at exit, and the
camera makes a new one in whichever process asks for the next frame, so a body made in a parent
renders in a forked or unpickled child too (the renderer is never pickled).

Models that are rendered should keep multisampling off (``<quality offsamples="0"/>``): CPU
rendering is otherwise 30-50x slower.  Shadows cost a second pass (the planar arm's lit scene:
about 3.5 ms a 320x240 frame on the 2-core machine, against 1 ms for the flat one).

Exposure (motion blur). :meth:`Camera.exposed_frame` renders a list of simulator states (the
positions the scene passed through while the shutter was open) and returns their mean: a CCD
integrates the light over its exposure, so a marker that moves during it is smeared along its path
and its centroid is where it was in the middle of the exposure.  Which states, and how many, the body
decides (:class:`~bodyschema.embodiments.planar_arm.PlanarArm` takes them from its last physics
steps).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from bodyschema._mujoco import GLForkError, check_can_render, mujoco, track
from bodyschema.errors import ConfigError, SensorError

__all__ = ["Camera"]

# Renderers made by another process (inherited through a fork): kept referenced so their finalisers
# never run GL calls on a context this process does not own.
_FOREIGN: list[Any] = []


def _option_fields(opt: Any) -> dict[str, Any]:
    """The fields of a ``mujoco.MjvOption`` (which does not pickle) as arrays and numbers."""
    out: dict[str, Any] = {}
    for name in dir(opt):
        if name.startswith("_"):
            continue
        value = getattr(opt, name)
        if isinstance(value, np.ndarray):
            out[name] = value.copy()
        elif isinstance(value, int | float) and not isinstance(value, bool):
            out[name] = value
    return out


class Camera:
    """Renders one named fixed camera of a model.

    Args:
        model: The compiled model.
        camera: Name of a ``<camera>`` in the model.
        width: Image width in pixels.
        height: Image height in pixels.
        scene_option: A ``mujoco.MjvOption`` for every frame (e.g. to show a geom group that is
            hidden by default), or ``None`` for MuJoCo's default.

    Raises:
        ConfigError: If the camera does not exist or the size exceeds the model's offscreen buffer.
    """

    def __init__(
        self, model: Any, camera: str, width: int, height: int, *, scene_option: Any = None
    ) -> None:
        cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cam_id < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ConfigError(f"camera {camera!r} is not in the model; cameras: {names}")
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise ConfigError(
                f"camera size {width}x{height} exceeds the model's offscreen buffer "
                f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; raise "
                "<visual><global offwidth offheight> in the MJCF"
            )
        self.model = model
        self.camera = camera
        self.width = int(width)
        self.height = int(height)
        self.scene_option = scene_option
        self._renderer: Any = None
        self._scratch: Any = None
        self._pid = os.getpid()
        self.frames_rendered = 0

    def _ensure(self) -> Any:
        if self._renderer is not None and self._pid != os.getpid():
            # made in another process (a fork the hooks did not see): never touch its GL state
            _FOREIGN.append(self._renderer)
            self._renderer = None
        if self._renderer is None:
            try:
                check_can_render()
            except GLForkError as exc:
                raise SensorError(f"camera {self.camera!r}: {exc}") from None
            try:
                self._renderer = mujoco.Renderer(self.model, self.height, self.width)
            except Exception as exc:  # no OpenGL backend available
                raise SensorError(
                    f"cannot create the renderer for camera {self.camera!r}: {exc}; set MUJOCO_GL "
                    "to egl or osmesa on a machine without a display"
                ) from exc
            self._pid = os.getpid()
            track(self)
        return self._renderer

    def frame(self, data: Any) -> np.ndarray:
        """Render the camera's view of ``data``.

        Args:
            data: The ``MjData`` to render (kinematics must be current, e.g. after ``mj_step``).

        Returns:
            The image, shape (height, width, 3), uint8, top row first (a fresh array).
        """
        renderer = self._ensure()
        self._update(renderer, data)
        img = renderer.render()
        self.frames_rendered += 1
        return np.array(img, dtype=np.uint8, copy=True)

    def exposed_frame(self, data: Any, states: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
        """The mean of the frames of ``states``: an exposure integrated over the scene's motion.

        Args:
            data: The current ``MjData`` (its model's other state, e.g. colours, is used as is).
            states: ``[(qpos (nq,), mocap_pos (nmocap, 3)), ...]`` the scene passed through while the
                shutter was open; one state renders like :meth:`frame` of that state.

        Returns:
            The image, shape (height, width, 3), uint8 (the mean rounded to whole grey levels).
        """
        if not states:
            return self.frame(data)
        renderer = self._ensure()
        if self._scratch is None:
            self._scratch = mujoco.MjData(self.model)
        sub = self._scratch
        acc = np.zeros((self.height, self.width, 3), np.float32)
        for qpos, mocap in states:
            sub.qpos[:] = qpos
            sub.mocap_pos[:] = mocap
            sub.mocap_quat[:] = data.mocap_quat
            mujoco.mj_kinematics(self.model, sub)
            mujoco.mj_camlight(self.model, sub)
            self._update(renderer, sub)
            acc += renderer.render()
        self.frames_rendered += len(states)
        return np.rint(acc / len(states)).astype(np.uint8)

    def segmentation(self, data: Any) -> np.ndarray:
        """MuJoCo's segmentation image of ``data``: object id and object type per pixel.

        For grading perception only (it is simulator ground truth, not a sensor reading).

        Returns:
            Shape (height, width, 2), int32: ``[..., 0]`` the object id (-1 for background),
            ``[..., 1]`` its ``mjtObj`` type.
        """
        renderer = self._ensure()
        renderer.enable_segmentation_rendering()
        try:
            self._update(renderer, data)
            img = np.array(renderer.render(), copy=True)
        finally:
            renderer.disable_segmentation_rendering()
        return img.astype(np.int32)

    def _update(self, renderer: Any, data: Any) -> None:
        if self.scene_option is None:
            renderer.update_scene(data, camera=self.camera)
        else:
            renderer.update_scene(data, camera=self.camera, scene_option=self.scene_option)

    def release(self) -> None:
        """Free the renderer's OpenGL context; the next frame makes a new one (idempotent)."""
        renderer, self._renderer = self._renderer, None
        if renderer is None:
            return
        if self._pid != os.getpid():
            _FOREIGN.append(renderer)  # another process's context: keep it from its finaliser
        else:
            renderer.close()

    def close(self) -> None:
        """Free the renderer's OpenGL context (idempotent); the camera may still render later."""
        self.release()

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_renderer"] = None  # a GL context does not travel between processes
        state["_scratch"] = None  # remade on the next exposed frame
        opt = state.pop("scene_option")
        state["_scene_option"] = None if opt is None else _option_fields(opt)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        saved = state.pop("_scene_option")
        self.__dict__.update(state)
        self.scene_option = None
        if saved is not None:
            opt = mujoco.MjvOption()
            for name, value in saved.items():
                if isinstance(value, np.ndarray):
                    getattr(opt, name)[:] = value
                else:
                    setattr(opt, name, value)
            self.scene_option = opt
        self._pid = os.getpid()

    def __enter__(self) -> Camera:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:  # best effort; close() is the contract
        try:
            self.close()
        except Exception:
            pass
