"""Purposive micro-movements through the learned cutaneo-motor coordination (paper 001, Figs. 14-15).

Once the motor maps are learned, the robot asks for a *sensory* change instead of a motor one: the
desired change of the tactile features goes through the feature maps and the output units give the
direction of each micro-movement.

* :func:`servo_to_pattern` (Fig. 14): move so that the sensed pattern becomes more similar to a
  target pattern, until the Euclidean distance is at most a threshold or a maximum number of moves.
  A move that does not bring the patterns closer is undone and the step halved.
* :func:`rotate_until_shift` (Fig. 15): rotate along theta, in the direction the theta unit gives
  for a desired shift of the contact centroid along y, until that shift is reached or the force
  reaches the safety threshold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bodyschema.behaviour.circular_reaction import Touch, TouchRig
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.perception.tactile_features import PatternFeatures

__all__ = ["ServoResult", "servo_to_pattern", "RotationResult", "rotate_until_shift", "pattern_distance"]


def pattern_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean distance between two tactile patterns (full-scale units)."""
    return float(np.linalg.norm(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


@dataclass
class ServoResult:
    """Outcome of one servo run.

    Attributes:
        distances: Distance to the target after each accepted move (first entry: at the start).
        moves: Movements made (including undone ones).
        converged: Whether the distance reached the threshold.
        final: The last accepted touch.
    """

    distances: list[float] = field(default_factory=list)
    moves: int = 0
    converged: bool = False
    final: Touch | None = None


def _desired_change(cur: PatternFeatures, target: PatternFeatures) -> np.ndarray:
    return np.array([target.xc - cur.xc, target.yc - cur.yc, math.log(target.intensity / cur.intensity)])


def servo_to_pattern(
    rig: TouchRig,
    coord: CutaneoMotorCoordination,
    target: np.ndarray,
    target_features: PatternFeatures,
    start: Touch,
    threshold: float,
    max_moves: int = 30,
    angle_step: float = math.radians(1.0),
    z_step: float = 0.0001,
    min_fraction: float = 1.0 / 16.0,
) -> ServoResult:
    """Move by learned micro-movements until the sensed pattern is within ``threshold`` of ``target``.

    Args:
        rig: The fingertip and its array, touching the surface.
        coord: The learned coordination.
        target: Target pattern (16, 16).
        target_features: Its features.
        start: The touch at the current pose.
        threshold: Distance at which to stop (full-scale units).
        max_moves: Largest number of movements.
        angle_step: First rotation step, rad.
        z_step: First z step, m.
        min_fraction: Stop when steps shrink below this fraction of the first ones.

    Returns:
        The distances, the number of moves and whether the threshold was reached.
    """
    res = ServoResult()
    cur = start
    dist = pattern_distance(cur.pattern, target)
    res.distances.append(dist)
    res.final = cur
    scale = 1.0
    while res.moves < max_moves and dist > threshold and scale >= min_fraction:
        if cur.features is None:
            break
        dirs = coord.directions(_desired_change(cur.features, target_features))
        if not np.any(dirs):
            scale *= 0.5  # undetermined everywhere: the remaining change is too small to judge
            continue
        delta = dirs * np.array([angle_step, angle_step, z_step]) * scale
        before_cmd = rig.finger.command()
        nxt = rig.micro_move(delta)
        res.moves += 1
        d_new = pattern_distance(nxt.pattern, target)
        if nxt.features is not None and d_new < dist and nxt.force_ft <= rig.max_force:
            cur, dist = nxt, d_new
            res.distances.append(dist)
            res.final = cur
        else:
            rig.finger.move(before_cmd)  # undo
            res.moves += 1
            cur = rig.sense()
            dist = pattern_distance(cur.pattern, target)
            res.final = cur
            scale *= 0.5
    res.converged = dist <= threshold
    return res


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
    rig: TouchRig,
    coord: CutaneoMotorCoordination,
    start: Touch,
    target_shift: float,
    step: float = math.radians(0.5),
    max_steps: int = 80,
    force_limit: float = 20.0,
) -> RotationResult:
    """Rotate along theta until the centroid moves ``target_shift`` m along y or the force limit.

    The rotation's direction is the sign the theta output unit gives for the desired shift (the
    F^y feature map driven by ``target_shift``), not a known kinematic relation.
    """
    if start.features is None:
        raise ValueError("rotate_until_shift needs a start touch with contact")
    u = coord.directions(np.array([0.0, target_shift, 0.0]))[1]
    sign = float(u) if u != 0 else 1.0
    y0 = start.features.yc
    angles, shifts = [], []
    rot, shift, force, by_force = 0.0, 0.0, start.force_ft, False
    for _ in range(max_steps):
        t = rig.micro_move(np.array([0.0, sign * step, 0.0]))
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
