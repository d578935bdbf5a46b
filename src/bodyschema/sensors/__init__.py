"""Sensors: turn raw simulator readings into what the robot's hardware would report."""

from __future__ import annotations

import numpy as np

from bodyschema.errors import SensorError

__all__ = ["check_finite"]


def check_finite(sensor: str, step: int, value: np.ndarray | float) -> None:
    """Raise :class:`SensorError` naming ``sensor`` and ``step`` if ``value`` has a NaN or inf."""
    arr = np.asarray(value)
    if not np.all(np.isfinite(arr)):
        bad = int(np.size(arr) - np.count_nonzero(np.isfinite(arr)))
        raise SensorError(
            f"sensor {sensor!r} returned {bad} non-finite value(s) at step {step}; "
            "the simulation diverged or the sensor input is corrupt"
        )
