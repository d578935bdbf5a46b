"""Purposive micro-movements through the learned cutaneo-motor coordination (paper 001, Figs. 14-15).

Once the motor maps are learned, the robot asks for a *sensory* change instead of a motor one: the
desired change of the tactile features goes through the feature maps and the output units give the
direction of each micro-movement.

* :func:`servo_to_pattern` (Fig. 14): move so that the sensed pattern becomes more similar to a
  target pattern, until the Euclidean distance is at most a threshold or a maximum number of moves.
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


# Largest feature change requested for one movement (dx m, dy m, dp): the maps learned only the
# changes single micro-movements make, so a larger request is cut to what one movement can do.
MAX_REQUEST = np.array([0.0003, 0.0003, 0.1])


def _desired_change(
    cur: PatternFeatures, target: PatternFeatures, limit: np.ndarray = MAX_REQUEST
) -> np.ndarray:
    d = np.array([target.xc - cur.xc, target.yc - cur.yc, math.log(target.intensity / cur.intensity)])
    return np.clip(d, -limit, limit)


def servo_to_pattern(
    rig: TouchRig,
    coord: CutaneoMotorCoordination,
    targets: np.ndarray,
    target_features: list[PatternFeatures | None],
    start: Touch,
    threshold: float,
    max_moves: int = 30,
    angle_step: float = math.radians(1.0),
    z_step: float = 0.0001,
    reselect: bool = True,
    select_by_shape: bool = False,
    move: tuple[bool, bool, bool] = (True, True, True),
    tau: float | None = None,
) -> ServoResult:
    """Move by learned micro-movements until the sensed pattern is within ``threshold`` of a target.

    At each move the desired change of the features (centroid shifts and log intensity ratio from
    the current pattern to the target's) goes through the learned maps; every degree of freedom
    whose output unit is determined moves one step in the direction it gives.  Step sizes adapt
    per degree of freedom: halved when the direction reverses (the target was overshot), grown by
    a fifth while it persists.  The run stops at the threshold, after ``max_moves`` movements, or
    when every output is undetermined (no change the maps can still resolve); the robot then
    returns to the pose with the smallest distance.

    Args:
        rig: The fingertip and its array, touching the surface.
        coord: The learned coordination.
        targets: Candidate target patterns, shape (K, 16, 16) (one target: K = 1).
        target_features: Their features.
        start: The touch at the current pose.
        threshold: Distance at which to stop (full-scale units).
        max_moves: Largest number of movements.
        angle_step: First rotation step, rad.
        z_step: First z step, m.
        reselect: Choose the most similar target again after every move (otherwise only at the
            start, the paper's "initial selection of the most similar pattern").
        select_by_shape: Choose the target by the distance of the patterns divided by their sums
            (their shape, which the pressing force changes less than the curvature does); the stop
            test still uses the plain distance.
        move: Which of (alpha, theta, z) may move (e.g. only the rotations, to centre the contact
            while the force is held by other means).
        tau: Threshold on the output units for acting (default: the maps' own tau); a lower one
            lets the servo act on small changes, its shrinking steps keep it from oscillating.

    Returns:
        Distances, number of moves, whether the threshold was reached and the final touch.
    """
    targets = np.asarray(targets, dtype=float)
    if targets.ndim == 2:
        targets = targets[None]
    res = ServoResult()

    flat = targets.reshape(len(targets), -1)
    shapes = flat / np.maximum(flat.sum(axis=1, keepdims=True), 1e-9)

    def nearest(t: Touch) -> tuple[int, float]:
        d = np.linalg.norm(flat - t.pattern.ravel(), axis=1)
        if select_by_shape:
            tp = t.pattern.ravel()
            k = int(np.argmin(np.linalg.norm(shapes - tp / max(tp.sum(), 1e-9), axis=1)))
        else:
            k = int(np.argmin(d))
        return k, float(d[k])

    cur = start
    k, dist = nearest(cur)
    best, best_dist, best_cmd = cur, dist, rig.finger.command()
    res.distances.append(dist)
    steps = np.array([angle_step, angle_step, z_step], dtype=float)
    last = np.zeros(3)
    while res.moves < max_moves and dist > threshold:
        tf = target_features[k]
        if cur.features is None or tf is None:
            break
        want = _desired_change(cur.features, tf)
        if tau is None:
            dirs = coord.directions(want)
        else:
            u = coord.outputs(want)
            dirs = np.where(np.abs(u) > tau, np.sign(u), 0.0)
        dirs = dirs * np.asarray(move, dtype=float)
        if not np.any(dirs):
            break
        flip = (dirs != 0) & (dirs == -last)
        keep = (dirs != 0) & (dirs == last)
        steps[flip] *= 0.5
        steps[keep] *= 1.2
        cur = rig.micro_move(dirs * steps)
        res.moves += 1
        last = np.where(dirs != 0, dirs, last)
        if cur.features is None or cur.force_ft > rig.max_force:
            break
        if reselect:
            k, dist = nearest(cur)
        else:
            dist = pattern_distance(cur.pattern, targets[k])
        res.distances.append(dist)
        if dist < best_dist:
            best, best_dist, best_cmd = cur, dist, rig.finger.command()
    if best is not cur:
        rig.finger.move(best_cmd)
        res.moves += 1
        best = rig.sense()
        k, best_dist = nearest(best) if reselect else (k, pattern_distance(best.pattern, targets[k]))
    res.final = best
    res.converged = best_dist <= threshold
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
    F^y feature map driven by the shift one movement can make towards ``target_shift``), not a
    known kinematic relation.
    """
    if start.features is None:
        raise ValueError("rotate_until_shift needs a start touch with contact")
    request = float(np.clip(target_shift, -MAX_REQUEST[1], MAX_REQUEST[1]))
    u = coord.directions(np.array([0.0, request, 0.0]))[1]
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
