"""Circular reaction (paper Fig. 4, eq. 6): random micro-movements, their teachers, and learning."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bodyschema.behaviour.circular_reaction import (
    CircularReactionConfig,
    collect_movements,
    sample_micro_movement,
    train_coordination,
)
from bodyschema.behaviour.touch import Toucher
from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.errors import InputError
from bodyschema.models.feature_maps import CoordinationConfig, CutaneoMotorCoordination
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig

RADII = (0.0102, 0.0298)


def toucher_of(finger: Fingertip, seed: int = 0) -> Toucher:
    array = TactileArray(finger.grid_u, finger.grid_v, TactileArrayConfig(), np.random.default_rng(seed))
    array.calibrate(finger.pad.modulus)
    return Toucher(TouchRig(finger, array))


@pytest.fixture(scope="module")
def finger() -> Fingertip:
    return Fingertip()


@pytest.fixture(scope="module")
def toucher(finger: Fingertip) -> Toucher:
    return toucher_of(finger)


def test_micro_movements_lie_in_the_configured_ranges() -> None:
    """Each component has a random sign and a magnitude within its range (deg and mm in the config)."""
    cfg = CircularReactionConfig(angle_min_deg=0.5, angle_max_deg=2.0, z_min_mm=0.05, z_max_mm=0.3)
    rng = np.random.default_rng(0)
    d = np.array([sample_micro_movement(rng, cfg) for _ in range(400)])
    assert np.all((np.abs(d[:, :2]) >= math.radians(0.5)) & (np.abs(d[:, :2]) <= math.radians(2.0)))
    assert np.all((np.abs(d[:, 2]) >= 5e-5) & (np.abs(d[:, 2]) <= 3e-4))
    assert 0.4 < np.mean(d > 0) < 0.6


def test_same_seed_same_movements(finger: Fingertip) -> None:
    """Movements with the same seeds (movements and sensor noise) give identical feature changes and
    teachers, whatever the finger did before."""
    cfg = CircularReactionConfig()
    a = collect_movements(toucher_of(finger), np.random.default_rng(3), 5, cfg, RADII)
    collect_movements(toucher_of(finger, 1), np.random.default_rng(8), 3, cfg, RADII)
    b = collect_movements(toucher_of(finger), np.random.default_rng(3), 5, cfg, RADII)
    assert np.array_equal(a["change"], b["change"]) and np.array_equal(a["teacher"], b["teacher"])


def test_the_encoders_teach_the_commanded_direction(toucher: Toucher) -> None:
    """The teacher is the encoders' sign: for rotations it is the commanded sign (the servo follows
    the command); the recorded fields are the pad's grid."""
    rec = collect_movements(
        toucher, np.random.default_rng(4), 40, CircularReactionConfig(), RADII, keep_fields=True
    )
    assert rec["change"].shape == rec["teacher"].shape == rec["delta"].shape == (40, 3)
    agree = np.sign(rec["delta"]) == rec["teacher"]
    assert np.mean(agree[:, :2]) > 0.95
    assert rec["field_before"].shape == (40, len(toucher.finger.grid_v), len(toucher.finger.grid_u))


def test_learning_lowers_the_rotation_errors(toucher: Toucher) -> None:
    """400 movements of eq. (6) lower the learning curve's errors for theta and alpha (Fig. 11)."""
    coord = CutaneoMotorCoordination.from_config(CoordinationConfig(), np.random.default_rng(0))
    cfg = CircularReactionConfig()
    test = collect_movements(toucher, np.random.default_rng(5), 60, cfg, RADII)
    curve = train_coordination(
        coord, toucher, np.random.default_rng(6), 400, test, cfg, RADII, eval_every=100
    )
    assert curve["iteration"].tolist() == [0, 100, 200, 300, 400]
    assert np.all(curve["errors"][-1, :2] < 0.2) and np.all(curve["errors"][0, :2] > 0.3)


def test_bad_start_radii_are_refused(toucher: Toucher) -> None:
    """An empty or negative radius range is an InputError."""
    with pytest.raises(InputError, match="radii"):
        collect_movements(toucher, np.random.default_rng(0), 1, CircularReactionConfig(), (0.02, 0.01))


def test_frames_per_reading_averages_that_many_frames(finger: Fingertip) -> None:
    """Each reading of a walk (its start and every movement's touch) is the mean of
    ``frames_per_reading`` frames: the array counts them, and the robot holds still for them."""
    counts = {}
    for frames in (1, 3):
        t = toucher_of(finger)
        t0 = t.rig.robot_time
        collect_movements(
            t, np.random.default_rng(3), 4, CircularReactionConfig(frames_per_reading=frames), RADII
        )
        counts[frames] = (t.rig.array.frames_read, t.rig.robot_time - t0)
    (n1, s1), (n3, s3) = counts[1], counts[3]
    assert n3 == 3 * n1  # the same readings (starts, movements), three frames each
    assert s3 - s1 == pytest.approx(2 * n1 / 50.0, abs=1e-6)  # two frame periods more each
