"""The one module that imports MuJoCo, and the keeper of every OpenGL renderer the package makes.

MuJoCo picks its OpenGL backend when it is first imported, from the ``MUJOCO_GL`` environment
variable.  On a machine without a display we default to ``egl`` (which runs on the CPU through
Mesa); a value the user has set is always respected.  Every other module gets ``mujoco`` from here::

    from bodyschema._mujoco import mujoco

**Renderers and processes.** A GL context belongs to the process that made it. A child forked from a
process with an initialised EGL display inherits Mesa's state without its worker threads, and its
first frame blocks for ever (this is why ``gym.make_vec(..., vectorization_mode="async")`` with
Linux's default ``fork`` hung). So every renderer owner registers here (:func:`track`), and:

- before a fork, every tracked renderer is released (its owner makes a new one when next asked for a
  frame) and MuJoCo's EGL display is terminated, so parent and child each start a fresh display;
- a child that was forked while an EGL display could not be terminated refuses to render, with one
  line that says to use the ``spawn`` start method, instead of hanging (:func:`check_can_render`);
- at exit, every tracked renderer is released before MuJoCo terminates the EGL display, so nothing
  is printed at interpreter exit whether or not the user closed the bodies and environments.

A renderer the user makes with ``mujoco.Renderer`` directly is not tracked: close it before forking.
"""

from __future__ import annotations

import atexit
import os
import sys
import weakref
from typing import Any, Protocol

if (
    "MUJOCO_GL" not in os.environ
    and not os.environ.get("DISPLAY")
    and sys.platform.startswith("linux")
):
    os.environ["MUJOCO_GL"] = "egl"
    # Mesa's EGL needs PyOpenGL to use the same platform.
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import mujoco  # noqa: E402

__all__ = ["mujoco", "load_model", "Renderer", "track", "check_can_render", "GLForkError"]


def load_model(xml: str, assets: dict[str, bytes] | None = None) -> mujoco.MjModel:
    """Compile an MJCF string, turning MuJoCo's compile error into a :class:`ConfigError`.

    Args:
        xml: The MJCF document.
        assets: Optional in-memory assets (meshes, textures) keyed by file name.

    Returns:
        The compiled model.
    """
    from bodyschema.errors import ConfigError

    try:
        return mujoco.MjModel.from_xml_string(xml, assets or {})
    except ValueError as exc:  # MuJoCo reports XML and compile errors as ValueError
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else repr(exc)
        raise ConfigError(f"the generated MuJoCo model does not compile: {first}") from exc


Renderer = mujoco.Renderer


class _Releasable(Protocol):
    def release(self) -> None: ...


_OWNERS: weakref.WeakSet[Any] = weakref.WeakSet()
_exit_hook_registered = False
_forked_with_display = False


class GLForkError(RuntimeError):
    """Raised (as a :class:`~bodyschema.errors.SensorError` by the camera) in a child forked while an
    EGL display was live."""


def _egl() -> Any:
    return sys.modules.get("mujoco.egl")


def _egl_display_live() -> bool:
    egl = _egl()
    return egl is not None and getattr(egl, "EGL_DISPLAY", None) is not None


def release_all() -> None:
    """Release every tracked renderer (their owners make new ones lazily)."""
    for owner in list(_OWNERS):
        owner.release()


_reinitialise_after_fork = False


def _before_fork() -> None:
    """Release our renderers and terminate the EGL display, so neither side of the fork reuses it.

    MuJoCo 3.3 and later make the display lazily (``mujoco.egl._terminate_display`` resets it); older
    releases make it once at import, so it is initialised again after the fork, on both sides.
    """
    global _reinitialise_after_fork, _forked_with_display
    if not _egl_display_live():
        return
    release_all()
    egl = _egl()
    try:
        if hasattr(egl, "_terminate_display"):
            egl._terminate_display()
        else:
            egl.EGL.eglTerminate(egl.EGL_DISPLAY)
            _reinitialise_after_fork = True
    except Exception:  # the display could not be terminated: a child must not render
        _forked_with_display = True


def _after_fork(child: bool) -> None:
    global _reinitialise_after_fork, _forked_with_display
    if _reinitialise_after_fork:
        egl = _egl()
        egl.EGL_DISPLAY = egl.create_initialized_egl_device_display()
        _reinitialise_after_fork = False
    if not child:
        _forked_with_display = False


def _at_exit() -> None:
    release_all()


def track(owner: _Releasable) -> None:
    """Register an object owning a renderer; its ``release()`` frees the GL context.

    Call it right after the owner made its renderer: the exit hook is registered after MuJoCo's own
    (made with the first GL context), so it runs first and the contexts are freed while EGL is alive.
    """
    global _exit_hook_registered
    _OWNERS.add(owner)
    if not _exit_hook_registered:
        atexit.register(_at_exit)
        _exit_hook_registered = True


def check_can_render() -> None:
    """Raise :class:`GLForkError` in a child forked while an EGL display could not be terminated."""
    if _forked_with_display:
        raise GLForkError(
            "this process was forked from one with a live EGL display, and a forked child cannot "
            "render with it; start worker processes with the spawn method (e.g. gym.make_vec(..., "
            "vector_kwargs={'context': 'spawn'}), multiprocessing.get_context('spawn'))"
        )


if hasattr(os, "register_at_fork"):
    os.register_at_fork(
        before=_before_fork,
        after_in_child=lambda: _after_fork(child=True),
        after_in_parent=lambda: _after_fork(child=False),
    )
