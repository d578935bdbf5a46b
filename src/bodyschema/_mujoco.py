"""The one module that imports MuJoCo.

MuJoCo picks its OpenGL backend when it is first imported, from the ``MUJOCO_GL`` environment
variable.  On a machine without a display we default to ``egl`` (which runs on the CPU through
Mesa); a value the user has set is always respected.  Every other module gets ``mujoco`` from here::

    from bodyschema._mujoco import mujoco
"""

from __future__ import annotations

import os
import sys

if (
    "MUJOCO_GL" not in os.environ
    and not os.environ.get("DISPLAY")
    and sys.platform.startswith("linux")
):
    os.environ["MUJOCO_GL"] = "egl"
    # Mesa's EGL needs PyOpenGL to use the same platform.
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import mujoco  # noqa: E402

__all__ = ["mujoco", "load_model", "Renderer"]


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
