"""The robot's touch primitives, each felt through the tactile features (paper 001, eq. 1).

A :class:`Toucher` pairs a :class:`~bodyschema.embodiments.touch_rig.TouchRig` (the fingertip with its
array: moves and raw readings) with :class:`~bodyschema.perception.tactile_features.ArrayFeatures`
(the contact centroid and intensity of a frame).  Circular reaction, the tactile servo and the
active curvature estimate act through it: press at a cone height, hold still, make a micro-movement,
and get a :class:`Touch` back, the reading with its features.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchReading, TouchRig
from bodyschema.perception.tactile_features import ArrayFeatures, PatternFeatures
from bodyschema.perception.tactile_force import ArrayForceEstimator

__all__ = ["Touch", "Toucher"]


@dataclass
class Touch:
    """One sensed frame with its features and the force readings beside it.

    Attributes:
        pattern: Tactile frame (16, 16), full-scale units.
        features: Its centroid and intensity, or ``None`` without contact.
        force_ft: Wrist force/torque sensor's normal force, N.
        force_ef: Integral of the elastic-foundation pressure over the pad, N.
        encoders: Wrist joint positions (6,), m and rad.
    """

    pattern: np.ndarray
    features: PatternFeatures | None
    force_ft: float
    force_ef: float
    encoders: np.ndarray


class Toucher:
    """Touch primitives of a rig, felt through eq. (1).

    Args:
        rig: The fingertip and its array.
        area_weighted: Weight the sites by their cell areas in eq. (1) (see
            :func:`~bodyschema.perception.tactile_features.pattern_features`).

    The noise floor subtracted before the features is the array's (``rig.array.config.floor``).

    Attributes:
        force_estimator: The normal force from the 256 site readings
            (:class:`~bodyschema.perception.tactile_force.ArrayForceEstimator`, the array's nominal
            saturation and floor); calibrated by the protocol.
        force_checks: ``(force_ft, raw)`` of every touch felt with the F/T sensor above 0.5 N: the
            wrist sensor's reading and the frame's uncalibrated array force, for the force check.
    """

    def __init__(self, rig: TouchRig, area_weighted: bool = True) -> None:
        self.rig = rig
        cfg = rig.array.config
        self.features = ArrayFeatures(rig.array.layout, cfg.floor, area_weighted)
        self.force_estimator = ArrayForceEstimator(
            rig.array.layout.cell_areas(), cfg.saturation_kpa * 1e3, cfg.floor
        )
        self.force_checks: list[tuple[float, float]] = []

    @property
    def finger(self) -> Fingertip:
        """The body."""
        return self.rig.finger

    @property
    def max_force(self) -> float:
        """Safety threshold of the wrist F/T sensor, N."""
        return self.rig.max_force

    def feel(self, reading: TouchReading) -> Touch:
        """A reading with its features (and its force check logged)."""
        if reading.force_ft > 0.5:
            self.force_checks.append((reading.force_ft, self.force_estimator.raw(reading.pattern)))
        return Touch(
            reading.pattern,
            self.features(reading.pattern),
            reading.force_ft,
            reading.force_ef,
            reading.encoders,
        )

    def sense(self, frames: int = 1) -> Touch:
        """Hold still for ``frames`` frame periods and feel their mean (see :meth:`TouchRig.sense`)."""
        return self.feel(self.rig.sense(frames))

    def start(self, radius: float, theta: float, alpha: float, force: float, frames: int = 1) -> Touch:
        """Press the cone point of ``radius`` (m) with offsets (rad) at ``force`` (N) and feel it."""
        return self.feel(self.rig.start(radius, theta, alpha, force, frames))

    def micro_move(self, delta: np.ndarray, frames: int = 1) -> Touch:
        """Move by ``delta`` = (d_alpha, d_theta, d_z) (rad, rad, m) and feel the mean of ``frames``."""
        return self.feel(self.rig.micro_move(delta, frames))
