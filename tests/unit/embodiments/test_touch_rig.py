"""The fingertip with its tactile array (TouchRig): frames with the wrist force beside them."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.embodiments.fingertip import Fingertip
from bodyschema.embodiments.touch_rig import PoseErrorConfig, TouchRig
from bodyschema.errors import InputError
from bodyschema.sensors.tactile_array import FRAME_RATE_HZ, TactileArray, TactileArrayConfig


@pytest.fixture(scope="module")
def rig() -> TouchRig:
    finger = Fingertip()
    array = TactileArray(finger.grid_u, finger.grid_v, TactileArrayConfig(), np.random.default_rng(0))
    array.calibrate(finger.pad.modulus)
    return TouchRig(finger, array)


def test_a_press_reads_a_frame_and_both_forces(rig: TouchRig) -> None:
    """Pressing 13 N on a cone gives a contact frame; the F/T force is 13 N and the calibrated
    array's pressure integral agrees with it within 2 %."""
    r = rig.start(0.02, 0.0, 0.0, 13.0)
    assert r.pattern.shape == (16, 16) and r.pattern.max() > 0.3
    assert r.force_ft == pytest.approx(13.0, abs=0.15)
    assert r.force_ef == pytest.approx(r.force_ft, rel=0.02)
    assert r.encoders.shape == (6,)


def test_sensing_holds_the_pose_for_the_frame_periods(rig: TouchRig) -> None:
    """sense(n) takes n frame periods of robot time and reads n frames; robot time keeps counting
    across the reset of the next start."""
    rig.start(0.015, 0.0, 0.0, 10.0)
    t0, frames0 = rig.robot_time, rig.array.frames_read
    rig.sense(4)
    assert rig.robot_time - t0 == pytest.approx(4 / FRAME_RATE_HZ)
    assert rig.array.frames_read - frames0 == 4
    before = rig.robot_time
    rig.start(0.025, 0.0, 0.0, 10.0)
    assert rig.robot_time > before


def test_a_micro_movement_moves_only_alpha_theta_and_z(rig: TouchRig) -> None:
    """micro_move((d_alpha, d_theta, d_z)) changes the set-points of joints alpha, theta and z by
    exactly that, and no other joint's."""
    rig.start(0.02, 0.0, 0.0, 10.0)
    before = rig.finger.command()
    rig.micro_move(np.array([0.01, -0.02, 1e-4]))
    delta = rig.finger.command() - before
    assert np.allclose(delta, [0.0, 0.0, 1e-4, 0.0, -0.02, 0.01], atol=1e-15)


def test_force_beyond_the_sensor_and_a_foreign_grid_are_refused(rig: TouchRig) -> None:
    """A press above the F/T sensor's 20 N is an InputError; so is an array on another pad grid."""
    with pytest.raises(InputError, match="sensor's range"):
        rig.start(0.02, 0.0, 0.0, 25.0)
    other = TactileArray(
        rig.finger.grid_u[:-2], rig.finger.grid_v, TactileArrayConfig(), np.random.default_rng(0)
    )
    with pytest.raises(InputError, match="pad's"):
        TouchRig(rig.finger, other)


def test_the_arm_places_each_press_within_its_repeatability() -> None:
    """With pose error, two presses at one cone height differ by about the repeatability; without, not."""
    finger = Fingertip()
    try:
        array = TactileArray(finger.grid_u, finger.grid_v, TactileArrayConfig(), np.random.default_rng(0))
        exact = TouchRig(finger, array)
        a = exact.start(0.02, 0.0, 0.0, 8.0).encoders
        b = exact.start(0.02, 0.0, 0.0, 8.0).encoders
        assert np.allclose(a[[0, 1, 4, 5]], b[[0, 1, 4, 5]], atol=1e-9)
        sloppy = TouchRig(
            finger, array, pose_error=PoseErrorConfig(repeatability_mm=0.3), rng=np.random.default_rng(1)
        )
        xy = np.array([sloppy.start(0.02, 0.0, 0.0, 8.0).encoders[:2] for _ in range(12)])
        spread = xy.std(axis=0)
        assert np.all(spread > 0.3e-3 / 3 * 0.4) and np.all(spread < 0.3e-3 / 3 * 2.5)
    finally:
        finger.close()


def _memory_of_the_last_press(transfer_s: float) -> float:
    """y-centroid (sites) of a press at theta 0 after a long press at theta +6 deg, less the same
    press on a rested array: what the polymer remembers of the earlier contact's place."""
    finger = Fingertip()
    cfg = TactileArrayConfig(noise_std=0.0)
    array = TactileArray(finger.grid_u, finger.grid_v, cfg, np.random.default_rng(0))
    array.calibrate(finger.pad.modulus)
    arm = PoseErrorConfig(repeatability_mm=0.0, repeatability_deg=0.0, transfer_s=transfer_s, dwell_s=0.0)
    rig = TouchRig(finger, array, pose_error=arm)

    def centroid_y(pattern: np.ndarray) -> float:
        return float(pattern.sum(axis=0) @ np.arange(16) / pattern.sum())

    array.reset_state()
    rested = centroid_y(rig.start(0.02, 0.0, 0.0, 10.0).pattern)
    rig.start(0.02, np.radians(6.0), 0.0, 16.0)
    rig.sense(100)  # two seconds: the polymer settles on the tilted contact
    return centroid_y(rig.start(0.02, 0.0, 0.0, 10.0).pattern) - rested


def test_the_polymer_forgets_a_press_while_the_arm_carries_the_finger_to_the_next() -> None:
    """With hysteresis on, a press right after another remembers the earlier contact's place; the
    arm's 1 s transfer (the pad unloaded, the array scanning) relaxes that memory to under half."""
    at_once, carried = _memory_of_the_last_press(0.0), _memory_of_the_last_press(1.0)
    assert abs(at_once) > 0.03
    assert abs(carried) < 0.5 * abs(at_once)


def _first_over_settled(dwell_s: float) -> float:
    """Intensity of a fresh press's first frame over the same press's after 3 s (three creep tau)."""
    finger = Fingertip()
    cfg = TactileArrayConfig(noise_std=0.0)
    array = TactileArray(finger.grid_u, finger.grid_v, cfg, np.random.default_rng(0))
    array.calibrate(finger.pad.modulus)
    arm = PoseErrorConfig(repeatability_mm=0.0, repeatability_deg=0.0, dwell_s=dwell_s)
    rig = TouchRig(finger, array, pose_error=arm)
    rig.start(0.02, 0.0, 0.0, 10.0)
    rig.sense(150)
    first = rig.start(0.02, 0.0, 0.0, 10.0).pattern.sum()
    rig.sense(150)
    return float(first / rig.sense().pattern.sum())


def test_a_fresh_press_reads_low_until_the_polymer_catches_up_with_the_rising_load() -> None:
    """The array is scanned through the transfer (unloaded) and the force loop (loading), so a press
    read at once lags its settled reading by the polymer's hysteresis (h = 0.1 of the state); the
    arm's 1 s hold before the first reading leaves under half of that lag."""
    at_once, held = _first_over_settled(0.0), _first_over_settled(1.0)
    assert 0.9 < at_once < 0.98
    assert 1.0 - held < 0.5 * (1.0 - at_once)
