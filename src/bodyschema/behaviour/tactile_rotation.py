"""Active curvature measurement through the learned coordination (paper 001, Fig. 15).

:func:`rotate_until_shift`: rotate along theta, in the direction the theta unit gives for a desired
shift of the contact centroid along y, until that shift is reached or the force reaches the safety
threshold.  :class:`RotationConfig` holds its parameters and defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bodyschema.behaviour.tactile_servo import MAX_REQUEST
from bodyschema.behaviour.touch import Touch, Toucher
from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.models.feature_maps import CutaneoMotorCoordination

__all__ = ["RotationConfig", "RotationResult", "rotate_until_shift"]


class RotationConfig(Config):
    """Active curvature measurement: rotate along theta until a centroid shift (Fig. 15)."""

    target_shift_mm: float = param(
        2.0,
        unit="mm",
        gt=0,
        le=10.0,
        doc="prefixed centroid shift along y (at most 10 mm: a third of the array)",
    )
    step_deg: float = param(0.5, unit="deg", gt=0, le=5.0, doc="rotation step along theta (at most 5 deg)")
    max_steps: int = param(
        80, ge=1, le=1000, doc="largest number of steps (1000 half-degree steps: far past the force limit)"
    )


@dataclass
class RotationResult:
    """Outcome of one active curvature measurement.

    Attributes:
        rotation: Rotation performed along theta, rad (signed).
        shift: Centroid shift along y reached, m (signed).
        force: Normal force at the end, N.
        by_force: Whether the rotation stopped at the force threshold.
        angles: Rotation after each step, rad, shape (S,).
        shifts: Shift after each step, m, shape (S,).
    """

    rotation: float
    shift: float
    force: float
    by_force: bool
    angles: np.ndarray
    shifts: np.ndarray


def rotate_until_shift(
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    start: Touch,
    config: RotationConfig,
) -> RotationResult:
    """Rotate along theta until the centroid moves ``config.target_shift_mm`` along y or the force limit.

    The rotation's direction is the sign the theta output unit gives for the desired shift (the
    F^y feature map driven by the shift one movement can make towards the target), not a known
    kinematic relation.  The rotation stops at the wrist sensor's safety threshold
    (``toucher.max_force``, the paper's 20 N), after ``config.max_steps`` steps or on losing contact.

    Raises:
        InputError: If ``start`` has no contact.
    """
    if start.features is None:
        raise InputError("rotate_until_shift needs a start touch with contact")
    target_shift = config.target_shift_mm * 1e-3
    step = math.radians(config.step_deg)
    force_limit = toucher.max_force
    request = float(np.clip(target_shift, -MAX_REQUEST[1], MAX_REQUEST[1]))
    u = coord.directions(np.array([0.0, request, 0.0]))[1]
    sign = float(u) if u != 0 else 1.0
    y0 = start.features.yc
    angles, shifts = [], []
    rot, shift, force, by_force = 0.0, 0.0, start.force_ft, False
    for _ in range(config.max_steps):
        t = toucher.micro_move(np.array([0.0, sign * step, 0.0]))
        rot += sign * step
        if t.features is None:
            break
        shift, force = t.features.yc - y0, t.force_ft
        angles.append(rot)
        shifts.append(shift)
        if force >= force_limit:
            by_force = True
            break
        if abs(shift) >= abs(target_shift):
            break
    return RotationResult(rot, shift, force, by_force, np.array(angles), np.array(shifts))
