"""The protocol every body follows, and the base class that implements its common part.

A body is a compiled MuJoCo model, its data and the sensors attached to it. All three bodies of the
package (:class:`~bodyschema.embodiments.planar_arm.PlanarArm`,
:class:`~bodyschema.embodiments.fingertip.Fingertip`, :class:`~bodyschema.embodiments.humanoid.Humanoid`)
follow :class:`Embodiment`, with one name for each idea:

============================  ====================================================================
``reset(...)``                back to a reproducible start state (the body's own arguments)
``step(n=1)``                 advance the physics ``n`` steps of ``timestep`` (commands persist)
``time``                      robot time since the last reset, s
``timestep``                  one physics step, s
``steps_for(duration_s)``     the number of steps that cover ``duration_s``
``camera_frame()``            the body's default camera, RGB (H, W, 3) uint8
``attach(sensor)``            a sensor that lives with the body (closed with it)
``close()`` / ``with body:``  release attached sensors (renderers) and anything else held
============================  ====================================================================

Commands are the body's own verbs (``PlanarArm.move``, ``Fingertip.move``, ``Humanoid.set_arm_target``):
they set actuator targets and, for ``move``, step for a duration. Sensors attach to a body rather than
belong to it: a :class:`~bodyschema.sensors.camera.Camera` renders any named camera of any model, so a
later body that carries several capabilities is assembled from the same parts.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from bodyschema._mujoco import mujoco

__all__ = ["Embodiment", "MujocoBody", "Closable"]


@runtime_checkable
class Closable(Protocol):
    """Anything holding a resource that ``close()`` releases (a renderer, a file)."""

    def close(self) -> None: ...


@runtime_checkable
class Embodiment(Protocol):
    """What every body offers (see the module docstring for the table)."""

    model: Any
    data: Any

    def reset(self, *args: Any, **kwargs: Any) -> Any: ...

    def step(self, n: int = 1) -> None: ...

    @property
    def time(self) -> float: ...

    @property
    def timestep(self) -> float: ...

    def steps_for(self, duration_s: float) -> int: ...

    def camera_frame(self) -> np.ndarray: ...

    def attach(self, sensor: Closable) -> Any: ...

    def close(self) -> None: ...

    def __enter__(self) -> Any: ...

    def __exit__(self, *exc: object) -> None: ...


class MujocoBody:
    """The common part of a body: stepping, time, attached sensors, closing.

    Subclasses set ``self.model`` and ``self.data`` and implement ``reset`` and ``camera_frame``; a body
    whose step must watch every physics step (contact events, reflexes) overrides :meth:`step`.
    """

    model: Any
    data: Any
    _attached: list[Closable]

    def attach(self, sensor: Closable) -> Any:
        """Keep ``sensor`` with this body; it is closed when the body is. Returns ``sensor``."""
        if not hasattr(self, "_attached"):
            self._attached = []
        self._attached.append(sensor)
        return sensor

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps (``mj_step`` with ``nstep``)."""
        if n > 0:
            mujoco.mj_step(self.model, self.data, int(n))

    @property
    def time(self) -> float:
        """Robot time since the last reset, s."""
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        """One physics step, s."""
        return float(self.model.opt.timestep)

    def steps_for(self, duration_s: float) -> int:
        """The number of physics steps that cover ``duration_s`` (at least one)."""
        return max(1, int(round(float(duration_s) / self.timestep)))

    def close(self) -> None:
        """Close every attached sensor (idempotent)."""
        attached = getattr(self, "_attached", [])
        while attached:
            attached.pop().close()

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
