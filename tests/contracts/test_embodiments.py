"""Every body follows the one embodiment protocol (:mod:`bodyschema.embodiments.base`).

The bodies are found, not listed: every :class:`~bodyschema.embodiments.base.MujocoBody` subclass
defined in a module of ``bodyschema.embodiments``, so a body added later is checked too. Each is built
with its defaults and must: satisfy :class:`~bodyschema.embodiments.base.Embodiment`; advance robot time
by ``n * timestep`` in ``step(n)`` and start again at 0 after ``reset()``; give the same state after the
same steps from a reset; return an RGB uint8 frame from ``camera_frame()``; close what is attached to
it, twice without harm, and as a context manager.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import numpy as np
import pytest

import bodyschema.embodiments as embodiments_pkg
from bodyschema.embodiments.base import Embodiment, MujocoBody


def _bodies() -> list[type[MujocoBody]]:
    found: dict[str, type[MujocoBody]] = {}
    for info in pkgutil.iter_modules(embodiments_pkg.__path__):
        module = importlib.import_module(f"{embodiments_pkg.__name__}.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, MujocoBody) and cls is not MujocoBody and cls.__module__ == module.__name__:
                found[f"{cls.__module__}.{cls.__qualname__}"] = cls
    return [found[k] for k in sorted(found)]


BODIES = _bodies()


def test_every_body_is_found() -> None:
    names = {cls.__name__ for cls in BODIES}
    assert {"PlanarArm", "Fingertip", "Humanoid"} <= names, names


class _Probe:
    closed = 0

    def close(self) -> None:
        self.closed += 1


@pytest.mark.parametrize("cls", BODIES, ids=lambda c: c.__name__)
def test_body_follows_the_protocol(cls: type[MujocoBody]) -> None:
    body = cls()
    try:
        assert isinstance(body, Embodiment)
        body.reset()
        assert body.time == 0.0 and body.timestep > 0
        body.step(7)
        assert body.time == pytest.approx(7 * body.timestep)
        assert body.steps_for(10 * body.timestep) == 10 and body.steps_for(0.0) == 1
        state = np.concatenate([body.data.qpos, body.data.qvel]).copy()
        body.reset()
        assert body.time == 0.0
        body.step(7)
        assert np.array_equal(np.concatenate([body.data.qpos, body.data.qvel]), state)
        frame = body.camera_frame()
        assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3 and frame.std() > 0
        probe = body.attach(_Probe())
        body.close()
        body.close()
        assert probe.closed == 1
        assert body.camera_frame().shape == frame.shape  # a closed body renders again on demand
    finally:
        body.close()


@pytest.mark.parametrize("cls", BODIES, ids=lambda c: c.__name__)
def test_body_is_a_context_manager(cls: type[MujocoBody]) -> None:
    with cls() as body:
        probe = body.attach(_Probe())
        body.reset()
    assert probe.closed == 1
