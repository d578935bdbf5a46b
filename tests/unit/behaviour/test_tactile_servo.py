"""Purposive micro-movements through a learned coordination (paper Figs. 14-15)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.circular_reaction import (
    CircularReactionConfig,
    collect_movements,
    train_coordination,
)
from bodyschema.behaviour.tactile_rotation import RotationConfig, rotate_until_shift
from bodyschema.behaviour.tactile_servo import TactileServoConfig, servo_to_prototype, servo_to_target
from bodyschema.behaviour.touch import Touch, Toucher
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.errors import InputError
from bodyschema.models.active_curvature import rotation_per_shift
from bodyschema.models.feature_maps import CoordinationConfig, CutaneoMotorCoordination
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig

RADII = (0.0102, 0.0298)


@pytest.fixture(scope="module")
def learned() -> tuple[Toucher, CutaneoMotorCoordination]:
    """A fingertip whose coordination learned from 400 movements (rotations well learned)."""
    finger = Fingertip()
    array = TactileArray(finger.grid_u, finger.grid_v, TactileArrayConfig(), np.random.default_rng(0))
    array.calibrate(finger.pad.modulus)
    toucher = Toucher(TouchRig(finger, array))
    coord = CutaneoMotorCoordination.from_config(CoordinationConfig(), np.random.default_rng(1))
    cfg = CircularReactionConfig()
    test = collect_movements(toucher, np.random.default_rng(2), 20, cfg, RADII)
    train_coordination(coord, toucher, np.random.default_rng(3), 400, test, cfg, RADII, eval_every=400)
    return toucher, coord


def pose_touch(toucher: Toucher, r: float, th: float, al: float, force: float) -> Touch:
    return toucher.start(r, th, al, force, frames=4)


def test_linking_brings_a_touch_closer_to_another_of_the_same_surface(
    learned: tuple[Toucher, CutaneoMotorCoordination],
) -> None:
    """From another pose on the same cone the servo ends nearer the target pattern than it started,
    in at least 4 of 5 trials (section 5's linking)."""
    toucher, coord = learned
    rng = np.random.default_rng(7)
    closer = 0
    for _ in range(5):
        r = float(rng.uniform(0.012, 0.028))
        target = pose_touch(toucher, r, 0.0, 0.0, 13.0)
        th, al = rng.uniform(-0.06, 0.06, size=2)
        start = pose_touch(toucher, r, float(th), float(al), 13.0)
        res = servo_to_target(toucher, coord, target, start, TactileServoConfig(max_moves=15))
        closer += res.distances[-1] < 0.8 * res.distances[0]
    assert closer >= 4


def test_the_linking_stop_rule_refuses_a_surface_of_another_curvature(
    learned: tuple[Toucher, CutaneoMotorCoordination],
) -> None:
    """The link holds between two poses and forces on one cone (2 of 3 trials at least) and never
    onto a cone 12 mm away, however near force and pose come (the still press's distance decides)."""
    toucher, coord = learned
    rng = np.random.default_rng(11)
    cfg = TactileServoConfig(max_moves=20)
    same, other = 0, 0
    for _ in range(3):
        r = float(rng.uniform(0.013, 0.016))
        th, al = rng.uniform(-0.05, 0.05, size=2)
        start = pose_touch(toucher, r, float(th), float(al), float(rng.uniform(9.0, 16.0)))
        target = pose_touch(toucher, r, 0.0, 0.0, 13.0)
        same += servo_to_target(toucher, coord, target, start, cfg, 4).converged
        decoy = pose_touch(toucher, r + 0.012, 0.0, 0.0, float(rng.uniform(7.0, 18.0)))
        start = pose_touch(toucher, r, float(th), float(al), 13.0)
        res = servo_to_target(toucher, coord, decoy, start, cfg, 4)
        other += res.converged
        assert res.distances[-1] > cfg.link_threshold
    assert same >= 2 and other == 0


def test_restoring_the_force_ends_at_the_standard_pressure(
    learned: tuple[Toucher, CutaneoMotorCoordination],
) -> None:
    """With restore_force the still press is at the standard force (the wrist force loop), whatever
    force the servo started and ended at; without, the returned press is where the servo stopped."""
    toucher, coord = learned
    protos, feats = [], []
    for r in (0.013, 0.019, 0.025):
        t = pose_touch(toucher, r, 0.0, 0.0, 13.0)
        protos.append(t.pattern)
        feats.append(t.features)
    start = pose_touch(toucher, 0.019, 0.05, -0.04, 17.0)
    cfg = TactileServoConfig(max_moves=10)
    run = servo_to_prototype(toucher, coord, np.array(protos), feats, start, cfg, 13.0, frames=2)
    assert run.final.force_ft == pytest.approx(13.0, abs=0.3)
    assert run.moves >= run.servo.moves and 0 <= run.first_choice < 3
    # the servo and its refinement: at most a start and max_moves accepted moves each (the bound
    # the protocol's recorded traces are sized by)
    assert len(run.servo.distances) <= 2 * cfg.max_moves + 1
    start = pose_touch(toucher, 0.019, 0.05, -0.04, 17.0)
    plain = servo_to_prototype(
        toucher, coord, np.array(protos), feats, start, cfg.replace(restore_force=False), 13.0, frames=2
    )
    assert np.array_equal(plain.final.pattern, plain.tactile_pattern) and plain.moves == plain.servo.moves


def test_rotation_per_shift_grows_with_curvature(learned: tuple[Toucher, CutaneoMotorCoordination]) -> None:
    """Fig. 15: rotating until a 2 mm centroid shift takes more rotation per shift on a 12 mm cone
    than on a 28 mm one; each run stops at the shift or at the force threshold."""
    toucher, coord = learned
    cfg = RotationConfig()
    q = []
    for r in (0.012, 0.028):
        res = rotate_until_shift(toucher, coord, toucher.start(r, 0.0, 0.0, 13.0), cfg)
        assert abs(res.shift) >= 0.002 or res.by_force or len(res.angles) == cfg.max_steps
        q.append(float(rotation_per_shift(np.array([res.rotation]), np.array([res.shift]))[0]))
    assert q[0] > q[1]


def test_rotation_without_contact_is_refused(learned: tuple[Toucher, CutaneoMotorCoordination]) -> None:
    """A start touch without contact has no centroid to shift: InputError."""
    toucher, coord = learned
    toucher.finger.reset()
    touch = toucher.sense()
    assert touch.features is None
    with pytest.raises(InputError, match="contact"):
        rotate_until_shift(toucher, coord, touch, RotationConfig())
