"""Purposive micro-movements through the learned cutaneo-motor coordination (paper 001, Figs. 14-15).

Once the motor maps are learned, the robot asks for a *sensory* change instead of a motor one: the
desired change of the tactile features goes through the feature maps and the output units give the
direction of each micro-movement.

* :func:`servo_to_pattern` (Fig. 14): move so that the sensed pattern becomes more similar to a
  target pattern, until the Euclidean distance is at most a threshold or a maximum number of moves.
* :func:`servo_to_prototype` (Fig. 14 as a classification aid): servo towards the most similar of
  the class prototypes, then restore the standard pressure with the wrist force loop and centre the
  contact again (:func:`restore_force_and_centre`), so the pattern is judged at the force the
  classifier was trained at.
* :func:`servo_to_target` (section 5's linking): the servo and its refinement towards one target,
  judged by its own stop rule on a still press (``link_threshold``).

The active curvature measurement of Fig. 15 is :mod:`bodyschema.behaviour.tactile_rotation`.
:class:`TactileServoConfig` holds the parameters and defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodyschema.behaviour.touch import Touch, Toucher
from bodyschema.config import Config, param
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.perception.tactile_features import PatternFeatures, pattern_distance

__all__ = [
    "TactileServoConfig",
    "ServoResult",
    "servo_to_pattern",
    "servo_to_target",
    "PrototypeServo",
    "servo_to_prototype",
    "restore_force_and_centre",
]


class TactileServoConfig(Config):
    """Tactile servoing towards a target pattern (Fig. 14)."""

    max_moves: int = param(
        30, ge=1, le=500, doc="largest number of movements of one servo run (500: 40 robot seconds)"
    )
    distance_threshold: float = param(
        0.03,
        gt=0,
        le=16.0,
        unit="full scale",
        paper=2.0,
        doc="stop distance of the servo to a prototype; the paper's 2 is in unknown units, ours is in "
        "full-scale units over 256 sites: 0.03 is about the noise between one frame and an 8-frame "
        "prototype, so the servo runs to what the maps resolve (0.3 stopped it where a pattern of "
        "the wrong class was as near: 0.78 classified right after it, 0.92-0.97 at 0.03, seeds 1-2); "
        "at most 16, the distance of a full frame from an empty one",
    )
    angle_step_deg: float = param(
        1.0, unit="deg", gt=0, le=5.0, doc="first rotation step (at most 5 deg, a micro-movement's limit)"
    )
    z_step_mm: float = param(
        0.1, unit="mm", gt=0, le=1.0, doc="first z step (at most 1 mm, a whole 13 N indentation)"
    )
    reselect: bool = param(
        True, doc="choose the most similar prototype after every move (paper: once, at the start)"
    )
    restore_force: bool = param(
        True,
        doc="after the tactile servo, bring the pressure back to the standard force with the wrist "
        "force loop before classifying: a pattern's intensity confounds force with curvature, so "
        "matching a prototype's intensity alone can settle at the wrong force",
    )
    rounds: int = param(
        3,
        ge=1,
        le=20,
        doc="servo-and-press rounds (with restore_force): after the force is restored the tactile servo "
        "centres the contact again with the rotations only (to refine_threshold, or until the maps "
        "can resolve no further change), then the force is restored once more; at most 20",
    )
    refine_tau: float = param(
        0.15,
        gt=0,
        lt=1.0,
        doc="output threshold the later rounds act on (below the maps' tau: centring needs the "
        "small changes the maps call undetermined; the shrinking steps stop oscillation); below 1",
    )
    refine: bool = param(
        True,
        doc="where the servo stops short of distance_threshold (every output undetermined, or out of "
        "moves), servo once more acting on outputs above refine_tau with half the first steps; off: "
        "the paper's single stage",
    )
    link_threshold: float = param(
        0.1,
        gt=0,
        le=16.0,
        unit="full scale",
        doc="stop distance of linking two patterns (servo_to_target), judged on a still press: what "
        "the array's noise, the arm's repeatability and the maps' smallest resolvable step leave of "
        "a link between two poses of one surface (at most 0.094 on seeds 0-2, 160 links), below the "
        "residual of patterns of surfaces three classes apart (at least 0.08, 10th percentile 0.14); "
        "the 0.3 of distance_threshold accepts those; at most 16 full scale",
    )
    refine_threshold: float = param(
        0.02,
        gt=0,
        le=16.0,
        unit="full scale",
        doc="stop distance of the later rounds (small: run to the maps' limit; at most 16 full scale)",
    )

    @property
    def angle_step(self) -> float:
        """First rotation step, rad."""
        return math.radians(self.angle_step_deg)

    @property
    def z_step(self) -> float:
        """First z step, m."""
        return self.z_step_mm * 1e-3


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
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    targets: np.ndarray,
    target_features: list[PatternFeatures | None],
    start: Touch,
    threshold: float,
    max_moves: int,
    angle_step: float,
    z_step: float,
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
    when every output is undetermined; the robot then returns to the pose of smallest distance.

    Args:
        toucher: The fingertip and its array, touching the surface.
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
    choose = _Targets(targets, select_by_shape)
    res = ServoResult()
    cur = start
    k, dist = choose.nearest(cur.pattern)
    best, best_dist, best_cmd = cur, dist, toucher.finger.command()
    res.distances.append(dist)
    steps = np.array([angle_step, angle_step, z_step], dtype=float)
    last = np.zeros(3)
    while res.moves < max_moves and dist > threshold:
        tf = target_features[k]
        if cur.features is None or tf is None:
            break
        dirs = _directions(coord, _desired_change(cur.features, tf), tau) * np.asarray(move, dtype=float)
        if not np.any(dirs):
            break
        _adapt_steps(steps, dirs, last)
        cur = toucher.micro_move(dirs * steps)
        res.moves += 1
        last = np.where(dirs != 0, dirs, last)
        if cur.features is None or cur.force_ft > toucher.max_force:
            break
        k, dist = choose.nearest(cur.pattern) if reselect else (k, choose.distance(cur.pattern, k))
        res.distances.append(dist)
        if dist < best_dist:
            best, best_dist, best_cmd = cur, dist, toucher.finger.command()
    if best is not cur:
        toucher.finger.move(best_cmd)
        res.moves += 1
        best = toucher.sense()
        k, best_dist = choose.nearest(best.pattern) if reselect else (k, choose.distance(best.pattern, k))
    res.final = best
    res.converged = best_dist <= threshold
    return res


class _Targets:
    """Candidate target patterns: the nearest one (by distance or by shape) and distances to them."""

    def __init__(self, targets: np.ndarray, by_shape: bool) -> None:
        t = np.asarray(targets, dtype=float)
        self.targets = t[None] if t.ndim == 2 else t
        self.flat = self.targets.reshape(len(self.targets), -1)
        self.shapes = self.flat / np.maximum(self.flat.sum(axis=1, keepdims=True), 1e-9)
        self.by_shape = by_shape

    def nearest(self, pattern: np.ndarray) -> tuple[int, float]:
        """Index of the chosen target and the plain distance to it."""
        d = np.linalg.norm(self.flat - pattern.ravel(), axis=1)
        if self.by_shape:
            tp = pattern.ravel()
            k = int(np.argmin(np.linalg.norm(self.shapes - tp / max(tp.sum(), 1e-9), axis=1)))
        else:
            k = int(np.argmin(d))
        return k, float(d[k])

    def distance(self, pattern: np.ndarray, k: int) -> float:
        """Distance to target ``k``."""
        return pattern_distance(pattern, self.targets[k])


def _directions(coord: CutaneoMotorCoordination, want: np.ndarray, tau: float | None) -> np.ndarray:
    """Directions (alpha, theta, z) the maps give for a desired change, at the maps' tau or ``tau``."""
    if tau is None:
        return coord.directions(want)
    u = coord.outputs(want)
    return np.where(np.abs(u) > tau, np.sign(u), 0.0)


def _adapt_steps(steps: np.ndarray, dirs: np.ndarray, last: np.ndarray) -> None:
    """Halve a step whose direction reversed (overshoot); grow it by a fifth while it persists."""
    flip = (dirs != 0) & (dirs == -last)
    keep = (dirs != 0) & (dirs == last)
    steps[flip] *= 0.5
    steps[keep] *= 1.2


def _servo_kwargs(config: TactileServoConfig) -> dict[str, Any]:
    return {"max_moves": config.max_moves, "angle_step": config.angle_step, "z_step": config.z_step}


def _servo_and_refine(
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    targets: np.ndarray,
    target_features: list[PatternFeatures | None],
    start: Touch,
    threshold: float,
    config: TactileServoConfig,
    reselect: bool,
) -> ServoResult:
    """The servo at the maps' tau, then (``config.refine``, if ``threshold`` is not reached) once more
    acting on outputs above ``config.refine_tau`` with half the first steps: what is left near a
    target are the small feature differences the maps call undetermined.  ``reselect``: choose the
    target again after every move, by shape (:func:`servo_to_pattern`)."""
    kw = _servo_kwargs(config)
    kw.update(reselect=reselect, select_by_shape=reselect)
    args = (toucher, coord, targets, target_features)
    res = servo_to_pattern(*args, start, threshold, **kw)
    if config.refine and not res.converged and res.final is not None:
        kw.update(angle_step=0.5 * config.angle_step, z_step=0.5 * config.z_step)
        fine = servo_to_pattern(
            *args,
            res.final,
            threshold,
            tau=config.refine_tau,
            **kw,
        )
        res.distances += fine.distances[1:]
        res.moves += fine.moves
        res.final, res.converged = fine.final, fine.converged
    return res


def servo_to_target(
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    target: Touch,
    start: Touch,
    config: TactileServoConfig,
    frames: int = 1,
) -> ServoResult:
    """Link two patterns of one surface taken at different poses and pressures (section 5).

    The servo towards ``target`` and its refinement (:func:`_servo_and_refine`), run to
    ``config.distance_threshold`` (what the maps resolve).  The stop rule is then judged on a still
    press of ``frames`` frames at the best pose: the link holds when it lies within
    ``config.link_threshold`` of the target.  A pattern of another curvature cannot be reached by
    matching centroid and intensity alone.

    Returns:
        Distances of the servo (the last entry: the still press's), moves, whether the link holds,
        and the final still touch.
    """
    res = _servo_and_refine(
        toucher,
        coord,
        target.pattern[None],
        [target.features],
        start,
        config.distance_threshold,
        config,
        False,
    )
    res.final = toucher.sense(frames)
    res.distances.append(pattern_distance(res.final.pattern, target.pattern))
    res.converged = res.distances[-1] <= config.link_threshold
    return res


@dataclass
class PrototypeServo:
    """Outcome of servoing towards class prototypes.

    Attributes:
        first_choice: The prototype most similar to the start pattern (the paper's initial choice).
        servo: The tactile servo run.
        tactile_pattern: Still press where the tactile servo left the finger, (16, 16).
        final: Still press after the force was restored (= ``tactile_pattern`` without
            ``restore_force``).
        moves: Movements made in all rounds.
    """

    first_choice: int
    servo: ServoResult
    tactile_pattern: np.ndarray
    final: Touch
    moves: int


def servo_to_prototype(
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    prototypes: np.ndarray,
    prototype_features: list[PatternFeatures | None],
    start: Touch,
    config: TactileServoConfig,
    force: float,
    frames: int,
) -> PrototypeServo:
    """Fig. 14: servo towards the most similar prototype, then (``restore_force``) press and centre.

    Args:
        toucher: The fingertip and its array, touching the surface at ``start``.
        coord: The learned coordination.
        prototypes: One pattern per class, shape (K, 16, 16).
        prototype_features: Their features.
        start: The touch at the start pose.
        config: Servo parameters (``reselect``: choose again after every move, by shape).
        force: The standard pressing force the prototypes were taken at, N.
        frames: Frames averaged into the still presses that are returned.
    """
    k = int(np.argmin([pattern_distance(start.pattern, p) for p in prototypes]))
    if config.reselect:
        res = _servo_and_refine(
            toucher, coord, prototypes, prototype_features, start, config.distance_threshold, config, True
        )
    else:
        res = _servo_and_refine(
            toucher,
            coord,
            prototypes[k][None],
            [prototype_features[k]],
            start,
            config.distance_threshold,
            config,
            False,
        )
    # the finger rests at the best pose found (or at the start): a still press there
    final = toucher.sense(frames)
    tactile = final.pattern
    moves = res.moves
    if config.restore_force:
        moves += restore_force_and_centre(toucher, coord, prototypes, prototype_features, config, force)
        final = toucher.sense(frames)
    return PrototypeServo(k, res, tactile, final, moves)


def restore_force_and_centre(
    toucher: Toucher,
    coord: CutaneoMotorCoordination,
    prototypes: np.ndarray,
    prototype_features: list[PatternFeatures | None],
    config: TactileServoConfig,
    force: float,
) -> int:
    """Bring the pressure back to ``force`` with the wrist force loop, centring in between.

    ``config.rounds`` presses; between two presses the tactile servo centres the contact on the most
    similar prototype (by shape) with the rotations only, acting on outputs above
    ``config.refine_tau``, until ``config.refine_threshold`` or no resolvable change is left.  A
    pattern's intensity confounds force with curvature, so the tactile servo alone can settle at
    the wrong force; the wrist force loop cannot centre the contact: together they can.

    Returns:
        The number of movements the centring made.
    """
    moves = 0
    for rnd in range(config.rounds):
        toucher.rig.press(force)
        now = toucher.sense()
        if rnd == config.rounds - 1:
            break
        again = servo_to_pattern(
            toucher,
            coord,
            prototypes,
            prototype_features,
            now,
            config.refine_threshold,
            select_by_shape=True,
            move=(True, True, False),
            tau=config.refine_tau,
            **_servo_kwargs(config),
        )
        moves += again.moves
        if again.moves == 0 or again.final is None:
            break
    return moves
