"""bodyschema: developmental body-schema learning in simulated robots.

Three paper experiments, each from MuJoCo bodies and rendered sensors to the paper's figures:
``tool-use`` (a planar arm incorporates a stick by the timing of sight and touch),
``cutaneo-motor`` (a fingertip with a 16x16 tactile array learns its micro-movements and feels
curvature) and ``action-mirroring`` (a humanoid finds its own arm and mirrors a demonstrator).

The public API is small::

    import bodyschema
    bodyschema.experiment_names()            # registered experiment names
    result, folder = bodyschema.run("tool-use", seed=0, quick=True)

Importing the package registers its Gymnasium environments (Gymnasium 1.x's ``gym.register_envs``
convention)::

    import gymnasium as gym
    import bodyschema
    gym.register_envs(bodyschema)
    env = gym.make("bodyschema/PlanarArm-v0")
"""

from __future__ import annotations

from typing import Any

from bodyschema import envs
from bodyschema._version import __version__
from bodyschema.errors import (
    BodySchemaError,
    ConfigError,
    InputError,
    SensorError,
    UnknownNameError,
)
from bodyschema.experiments import registry
from bodyschema.rng import RngStreams
from bodyschema.runs import execute

__all__ = [
    "__version__",
    "BodySchemaError",
    "ConfigError",
    "InputError",
    "SensorError",
    "UnknownNameError",
    "RngStreams",
    "envs",
    "experiment_names",
    "run",
]


def experiment_names() -> list[str]:
    """Names of the registered experiments (``bodyschema.experiments`` is the subpackage)."""
    return registry.names()


def run(name: str, seed: int = 0, overrides: tuple[str, ...] = (), **kwargs: Any):  # type: ignore[no-untyped-def]
    """Run one experiment; see :func:`bodyschema.runs.execute`."""
    return execute(name, seed, overrides, **kwargs)
