"""Tactile features of the cutaneo-motor paper: contact centroid and intensity, eqs. (1)-(2).

Eq. (1) as printed computes the intensity ``p_{t+1}`` from ``T_t``; it must be the sum of
``T_{t+1}`` (otherwise eq. (2)'s log ratio is always 0).  The centroid is computed with the sites'
nominal positions on the pad (m) rather than their indices: on a space-variant array the index is not
proportional to position, and a shift measured in metres means the same everywhere on the pad.

A pattern without contact has no centroid; :func:`pattern_features` then returns ``None`` (the
defined "no contact" result), never a NaN.

:class:`ArrayFeatures` binds eq. (1) to one array: the sites' nominal positions (what the robot
believes, even after the array is remounted), their cell-area weights and the array's noise floor.
:func:`pattern_distance` is the Euclidean similarity of two patterns the tactile servo and the
prototype choice use (paper section 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodyschema.errors import InputError
from bodyschema.sensors.tactile_array import ArtsLayout

__all__ = [
    "PatternFeatures",
    "pattern_features",
    "feature_change",
    "FeatureChange",
    "ArrayFeatures",
    "pattern_distance",
]


@dataclass(frozen=True)
class PatternFeatures:
    """Features of one tactile pattern.

    Attributes:
        xc: Contact centroid across the finger, m.
        yc: Contact centroid along the finger, m.
        intensity: Sum of the pattern, in sensor full-scale units (the paper's p_t).
    """

    xc: float
    yc: float
    intensity: float


@dataclass(frozen=True)
class FeatureChange:
    """Change of features between two patterns, eq. (2).

    Attributes:
        dx: Centroid shift across the finger x^c, m.
        dy: Centroid shift along the finger y^c, m.
        dp: Log intensity ratio p = log(p_{t+1} / p_t), dimensionless.
    """

    dx: float
    dy: float
    dp: float

    def as_array(self) -> np.ndarray:
        """(dx, dy, dp) as an array of shape (3,)."""
        return np.array([self.dx, self.dy, self.dp])


def pattern_features(
    pattern: np.ndarray,
    site_x: np.ndarray,
    site_y: np.ndarray,
    floor: float = 0.0,
    min_intensity: float = 1e-3,
    weights: np.ndarray | None = None,
) -> PatternFeatures | None:
    """Centroid and intensity of a pattern (eq. 1), or ``None`` when there is no contact.

    Args:
        pattern: Tactile pattern T(i, j), shape (16, 16) (any (n, m)), non-negative.
        site_x: Site x coordinates, shape (n,), m (index i).
        site_y: Site y coordinates, shape (m,), m (index j).
        floor: Values at or below this level (the noise floor) count as no pressure.
        min_intensity: Below this total the pattern counts as "no contact".
        weights: Optional per-site weights, shape like ``pattern`` (e.g. the sites' cell areas
            divided by their mean): on a space-variant array the plain sum of eq. (1) changes when
            the contact moves between dense and sparse sites; area weights make the intensity
            proportional to the pressure integral and the centroid that of the pressure.

    Raises:
        InputError: For a pattern of the wrong shape, negative or non-finite values.
    """
    t = np.asarray(pattern, dtype=float)
    if t.ndim != 2 or t.shape != (len(site_x), len(site_y)):
        raise InputError(f"tactile pattern has shape {t.shape}; expected {(len(site_x), len(site_y))}")
    if not np.all(np.isfinite(t)):
        raise InputError("tactile pattern contains NaN or inf; check the sensor stream")
    if np.any(t < 0):
        raise InputError(f"tactile pattern has negative values (min {t.min():.3g}); expected >= 0")
    if floor > 0:
        t = np.where(t > floor, t - floor, 0.0)
    if weights is not None:
        t = t * np.asarray(weights, dtype=float)
    p = float(t.sum())
    if p < min_intensity:
        return None
    xc = float(np.dot(t.sum(axis=1), site_x) / p)
    yc = float(np.dot(t.sum(axis=0), site_y) / p)
    return PatternFeatures(xc, yc, p)


def feature_change(before: PatternFeatures | None, after: PatternFeatures | None) -> FeatureChange | None:
    """Eq. (2): centroid shifts and log intensity ratio from ``before`` (T_t) to ``after`` (T_t+1).

    Returns ``None`` if either pattern has no contact.
    """
    if before is None or after is None:
        return None
    return FeatureChange(
        after.xc - before.xc,
        after.yc - before.yc,
        float(np.log(after.intensity / before.intensity)),
    )


def pattern_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean distance between two tactile patterns (full-scale units)."""
    return float(np.linalg.norm(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


class ArrayFeatures:
    """Eq. (1) on the frames of one array: ``features(pattern) -> PatternFeatures | None``.

    Args:
        layout: The array's nominal site layout (the robot's belief of where its sites are; a
            remounted array keeps it).
        floor: The array's noise floor, full-scale units (subtracted before the sums).
        area_weighted: Weight each site by its cell area over the mean cell area (see
            :func:`pattern_features`); without, the plain sums of eq. (1).
    """

    def __init__(self, layout: ArtsLayout, floor: float = 0.0, area_weighted: bool = True) -> None:
        self.site_x = layout.x
        self.site_y = layout.y
        self.floor = float(floor)
        areas = layout.cell_areas()
        self.weights = areas / areas.mean() if area_weighted else None

    def __call__(self, pattern: np.ndarray) -> PatternFeatures | None:
        return pattern_features(pattern, self.site_x, self.site_y, floor=self.floor, weights=self.weights)
