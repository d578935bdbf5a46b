"""Circular reaction: random feature-enhancement micro-movements and what they did to touch.

Piaget's circular reaction as the paper applies it (Fig. 4): the finger makes random micro-movements
along z, theta and alpha (x, y and gamma held), senses the tactile patterns before (T_t) and after
(T_t+1), and the sign of each encoder's change is the teacher of the motor maps (eq. 6).

:class:`TouchRig` couples the fingertip embodiment and its tactile array: it senses one 50 Hz frame
(simulating the frame period), reads the wrist force sensor beside it, and keeps the robot time.
:func:`collect_movements` and :func:`train_coordination` run the protocol.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.errors import InputError
from bodyschema.models.feature_maps import CutaneoMotorCoordination
from bodyschema.perception.tactile_features import (
    FeatureChange,
    PatternFeatures,
    feature_change,
    pattern_features,
)
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ, TactileArray

__all__ = [
    "Touch",
    "TouchRig",
    "MovementRanges",
    "StartRanges",
    "sample_micro_movement",
    "collect_movements",
    "train_coordination",
]

# index of each micro-movement component in the wrist pose (x, y, z, gamma, theta, alpha)
_POSE_INDEX = {"alpha": 5, "theta": 4, "z": 2}
_ORDER = ("alpha", "theta", "z")


@dataclass
class Touch:
    """One sensed frame with the force readings beside it.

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


@dataclass
class TouchRig:
    """The fingertip and its tactile array, sensed together.

    Args:
        finger: The embodiment.
        array: The tactile array on its pad grid.
        floor: Noise floor subtracted before computing features (full-scale units).
        max_force: Safety threshold of the force/torque sensor, N (paper 20 N).
    """

    finger: Fingertip
    array: TactileArray
    floor: float = 0.02
    max_force: float = 20.0
    area_weighted: bool = True
    force_log: list[tuple[float, float]] = field(default_factory=list)
    time_offset: float = 0.0

    def __post_init__(self) -> None:
        self.site_x = self.array.layout.x  # the robot's belief of where its sites are
        self.site_y = self.array.layout.y
        areas = self.array.layout.cell_areas()
        self.weights = areas / areas.mean() if self.area_weighted else None

    @property
    def robot_time(self) -> float:
        """Robot time used so far (all simulated physics, across resets), s."""
        return self.time_offset + self.finger.sim_time

    def sense(self, frames: int = 1) -> Touch:
        """Hold the pose for ``frames`` frame periods; read the mean frame and the wrist force.

        Averaging the frames of a still touch divides the array's noise by sqrt(frames).

        Raises:
            InputError: If ``frames`` < 1.
        """
        if frames < 1:
            raise InputError(f"frames={frames}: a touch is sensed over at least one frame")
        patterns = []
        for _ in range(frames):
            self.finger.move(self.finger.command(), duration=1.0 / FRAME_RATE_HZ)
            pen = self.finger.penetration_field()
            patterns.append(self.array.frame(pen))
            f_ft = self.finger.normal_force()
            f_ef = self.array.total_force(pen)
            if f_ft > 0.5:
                self.force_log.append((f_ft, f_ef))
        pattern = np.mean(patterns, axis=0)
        feats = pattern_features(pattern, self.site_x, self.site_y, floor=self.floor, weights=self.weights)
        return Touch(pattern, feats, f_ft, f_ef, self.finger.encoders())

    def start(self, radius: float, theta: float, alpha: float, force: float, frames: int = 1) -> Touch:
        """Touch the cone point of local ``radius`` (m) with offsets from the standard pose.

        Args:
            radius: Local cone radius, m.
            theta: Offset of theta from the standard pose, rad.
            alpha: Offset of alpha from the standard pose (the generatrix slope), rad.
            force: Pressing force, N.
            frames: Frames averaged into the returned touch (see :meth:`sense`).

        Raises:
            InputError: For a force outside (0, max_force] or a radius not in the scene.
        """
        if not 0 < force <= self.max_force:
            raise InputError(
                f"pressing force {force} N is outside the sensor's range (0, {self.max_force}] N"
            )
        pose = self.finger.standard_pose(radius)
        pose[4] += theta
        pose[5] += alpha
        self.time_offset += self.finger.sim_time
        self.finger.reset(pose)
        self.finger.press(force)
        return self.sense(frames)

    def micro_move(self, delta: np.ndarray) -> Touch:
        """Move by ``delta`` = (d_alpha, d_theta, d_z) (rad, rad, m) and sense."""
        cmd = self.finger.command()
        for k, name in enumerate(_ORDER):
            cmd[_POSE_INDEX[name]] += float(delta[k])
        self.finger.move(cmd)
        return self.sense()


@dataclass(frozen=True)
class MovementRanges:
    """Magnitudes of random micro-movements (drawn uniformly, random sign).

    Attributes:
        angle_min: Smallest rotation, rad.
        angle_max: Largest rotation, rad.
        z_min: Smallest shift along z, m.
        z_max: Largest shift along z, m.
    """

    angle_min: float = math.radians(0.5)
    angle_max: float = math.radians(3.0)
    z_min: float = 0.00005
    z_max: float = 0.0003


@dataclass(frozen=True)
class StartRanges:
    """Where random movement sequences start (uniform ranges).

    Attributes:
        r_min: Smallest cone radius, m.
        r_max: Largest cone radius, m.
        angle: Largest offset of theta and alpha from the standard pose, rad.
        f_min: Smallest pressing force, N.
        f_max: Largest pressing force, N.
        walk: Movements per sequence before starting afresh.
        angle_limit: Offsets beyond which a sequence is restarted, rad.
        f_low: Force below which a sequence is restarted, N.
    """

    r_min: float = 0.0102
    r_max: float = 0.0298
    angle: float = math.radians(4.0)
    f_min: float = 4.0
    f_max: float = 16.0
    walk: int = 8
    angle_limit: float = math.radians(9.0)
    f_low: float = 1.5


def sample_micro_movement(rng: np.random.Generator, ranges: MovementRanges) -> np.ndarray:
    """A random micro-movement (d_alpha, d_theta, d_z), shape (3,), rad, rad, m."""
    sign = rng.choice([-1.0, 1.0], size=3)
    mag = np.array(
        [
            rng.uniform(ranges.angle_min, ranges.angle_max),
            rng.uniform(ranges.angle_min, ranges.angle_max),
            rng.uniform(ranges.z_min, ranges.z_max),
        ]
    )
    return sign * mag


class _Walker:
    """Chains random micro-movements, restarting when the pose leaves the working range."""

    def __init__(self, rig: TouchRig, rng: np.random.Generator, moves: MovementRanges, starts: StartRanges):
        self.rig, self.rng, self.moves, self.starts = rig, rng, moves, starts
        self.left = 0
        self.touch: Touch | None = None
        self.ref = np.zeros(6)

    def _restart(self) -> None:
        s = self.starts
        for _ in range(20):
            r = self.rng.uniform(s.r_min, s.r_max)
            th, al = self.rng.uniform(-s.angle, s.angle, size=2)
            f = self.rng.uniform(s.f_min, s.f_max)
            self.ref = self.rig.finger.standard_pose(r)
            touch = self.rig.start(r, th, al, f)
            if touch.features is not None:
                self.touch, self.left = touch, s.walk
                return
        raise InputError("circular reaction: no contact after 20 random starts; check the scene")

    def step(
        self, fields: list[np.ndarray] | None = None
    ) -> tuple[FeatureChange, np.ndarray, np.ndarray, Touch, Touch] | None:
        if self.left <= 0 or self.touch is None:
            self._restart()
        assert self.touch is not None
        before = self.touch
        f_before = self.rig.finger.penetration_field() if fields is not None else None
        delta = sample_micro_movement(self.rng, self.moves)
        after = self.rig.micro_move(delta)
        if fields is not None:
            assert f_before is not None
            fields[:] = [f_before, self.rig.finger.penetration_field()]
        self.left -= 1
        self.touch = after
        enc = after.encoders - before.encoders
        teacher = np.sign(np.array([enc[5], enc[4], enc[2]]))
        off = after.encoders - self.ref
        s = self.starts
        if (
            after.features is None
            or after.force_ft > self.rig.max_force
            or after.force_ft < s.f_low
            or abs(off[4]) > s.angle_limit
            or abs(off[5]) > s.angle_limit
        ):
            self.left = 0  # restart next time
        change = feature_change(before.features, after.features)
        if change is None or after.force_ft > self.rig.max_force:
            return None
        return change, teacher, delta, before, after


def collect_movements(
    rig: TouchRig,
    rng: np.random.Generator,
    n: int,
    moves: MovementRanges | None = None,
    starts: StartRanges | None = None,
    on_step: Callable[[], None] | None = None,
    keep_fields: bool = False,
) -> dict[str, np.ndarray]:
    """Record ``n`` random micro-movements with contact before and after.

    Args:
        keep_fields: Also return the penetration fields before and after each movement, so the
            same touches can be sensed again through another (e.g. degraded) array.

    Returns:
        ``change`` (n, 3) feature changes (dx m, dy m, dp), ``teacher`` (n, 3) encoder signs and
        ``delta`` (n, 3) commanded movements, both in (alpha, theta, z) order; with ``keep_fields``
        also ``field_before`` and ``field_after`` (n, nv, nu), m.
    """
    walker = _Walker(rig, rng, moves or MovementRanges(), starts or StartRanges())
    ch: list[np.ndarray] = []
    te: list[np.ndarray] = []
    de: list[np.ndarray] = []
    fb: list[np.ndarray] = []
    fa: list[np.ndarray] = []
    fields: list[np.ndarray] | None = [] if keep_fields else None
    while len(ch) < n:
        out = walker.step(fields)
        if out is None:
            continue
        ch.append(out[0].as_array())
        te.append(out[1])
        de.append(out[2])
        if fields is not None:
            fb.append(fields[0])
            fa.append(fields[1])
        if on_step is not None:
            on_step()
    out_ = {"change": np.array(ch), "teacher": np.array(te), "delta": np.array(de)}
    if keep_fields:
        out_["field_before"], out_["field_after"] = np.array(fb), np.array(fa)
    return out_


def train_coordination(
    coord: CutaneoMotorCoordination,
    rig: TouchRig,
    rng: np.random.Generator,
    iterations: int,
    test_set: dict[str, np.ndarray],
    eval_every: int = 100,
    moves: MovementRanges | None = None,
    starts: StartRanges | None = None,
    on_step: Callable[[], None] | None = None,
) -> dict[str, np.ndarray]:
    """Learn the motor maps by circular reaction for ``iterations`` movements (eq. 6).

    Every ``eval_every`` iterations the maps are scored on the fixed ``test_set`` (the paper's
    "fixed number of randomly generated test cases", Fig. 11).

    Returns:
        ``iteration`` (E,), ``errors`` (E, 3) fraction not correct (wrong or undetermined) and
        ``wrong`` (E, 3), per degree of freedom (alpha, theta, z).
    """
    walker = _Walker(rig, rng, moves or MovementRanges(), starts or StartRanges())
    its, errs, wrongs = [], [], []

    def evaluate(it: int) -> None:
        sc = coord.score(test_set["change"], test_set["teacher"])
        its.append(it)
        errs.append(1.0 - sc["correct"])
        wrongs.append(sc["wrong"])

    evaluate(0)
    done = 0
    while done < iterations:
        out = walker.step()
        if out is None:
            continue
        coord.learn(out[0].as_array(), out[1])
        done += 1
        if on_step is not None:
            on_step()
        if done % eval_every == 0 or done == iterations:
            evaluate(done)
    return {"iteration": np.array(its), "errors": np.array(errs), "wrong": np.array(wrongs)}
