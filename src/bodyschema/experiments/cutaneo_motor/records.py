"""What the cutaneo-motor protocol's steps record, for ``metrics.py`` and ``grading.py``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.perception.tactile_features import ArrayFeatures
from bodyschema.sensors.tactile_array import TactileArray

__all__ = ["Records"]


@dataclass
class Records:
    """Everything the steps recorded, for ``metrics.py`` and ``grading.py``."""

    series: dict[str, Any] = field(default_factory=dict)
    table1: dict[str, np.ndarray] = field(default_factory=dict)
    curvature: dict[str, Any] = field(default_factory=dict)
    servo: dict[str, np.ndarray] = field(default_factory=dict)
    estimation: dict[str, Any] = field(default_factory=dict)
    robustness: dict[str, Any] = field(default_factory=dict)
    adaptation: dict[str, Any] = field(default_factory=dict)
    force_log: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    force_checks: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    force_scale: float = float("nan")
    force_gamma: float = 1.0
    force_checks_intact: int | None = None
    table1_fields: tuple[np.ndarray, np.ndarray] | None = None
    sensor_intact: TactileArray | None = None
    features: ArrayFeatures | None = None
    per_damage: dict[str, Any] = field(default_factory=dict)
    pad_grid: tuple[np.ndarray, np.ndarray] | None = None
    modulus: float = float("nan")
    frames: int = 0
    robot_time: float = 0.0
