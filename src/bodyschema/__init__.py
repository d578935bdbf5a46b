"""bodyschema: developmental body-schema learning in simulated robots.

Three paper experiments, each from MuJoCo bodies and rendered sensors to the paper's figures:
``tool-use`` (a planar arm incorporates a stick by the timing of sight and touch),
``cutaneo-motor`` (a fingertip with a 16x16 tactile array learns its micro-movements and feels
curvature) and ``action-mirroring`` (a humanoid finds its own arm and mirrors a demonstrator).

The public API is small::

    import bodyschema
    bodyschema.experiments()                 # registered experiment names
    result, folder = bodyschema.run("tool-use", seed=0, quick=True)
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

from bodyschema.errors import (  # noqa: E402
    BodySchemaError,
    ConfigError,
    InputError,
    SensorError,
    UnknownNameError,
)
from bodyschema.rng import RngStreams  # noqa: E402

__all__ = [
    "__version__",
    "BodySchemaError",
    "ConfigError",
    "InputError",
    "SensorError",
    "UnknownNameError",
    "RngStreams",
    "experiments",
    "run",
]


def experiments() -> list[str]:
    """Names of the registered experiments."""
    from bodyschema.experiments import registry

    return registry.names()


def run(name: str, seed: int = 0, overrides: tuple[str, ...] = (), **kwargs: Any):  # type: ignore[no-untyped-def]
    """Run one experiment; see :func:`bodyschema.experiments.runner.execute`."""
    from bodyschema.experiments.runner import execute

    return execute(name, seed, overrides, **kwargs)
