"""The force estimated from the 256 site readings: calibrated on one object, checked on others."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.errors import InputError
from bodyschema.perception.tactile_force import ArrayForceEstimator, relative_errors
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig

GU = np.arange(-0.016, 0.016 + 1e-12, 0.0005)
GV = np.arange(-0.0165, 0.0165 + 1e-12, 0.0005)


def _cylinder(depth: float, radius: float) -> np.ndarray:
    """Penetration of a cylinder (axis across the finger) pressed ``depth`` deep, shape (nv, nu)."""
    uu, vv = np.meshgrid(GU, GV)
    return np.maximum(depth - vv**2 / (2 * radius) - uu**2 / (2 * 0.025), 0.0)


def _presses(array: TactileArray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    fields = [_cylinder(d, radius) for d in (2e-4, 4e-4, 6e-4, 8e-4)]
    return np.array([array.frame(f) for f in fields]), np.array([array.total_force(f) for f in fields])


def _estimator(array: TactileArray) -> ArrayForceEstimator:
    c = array.config
    return ArrayForceEstimator(array.layout.cell_areas(), c.saturation_kpa * 1e3, c.floor)


def test_calibrated_on_one_cylinder_it_estimates_the_others() -> None:
    array = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(0))
    est = _estimator(array).calibrate(*_presses(array, 0.02))
    for radius in (0.011, 0.015, 0.028):
        frames, forces = _presses(array, radius)
        err = relative_errors([est.estimate(f) for f in frames], forces)
        assert np.median(err) < 0.08


def test_a_wrong_calibration_makes_the_force_check_fail() -> None:
    array = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(0))
    frames, forces = _presses(array, 0.02)
    wrong = _estimator(array).calibrate(frames, 1.3 * forces)  # a mis-scaled reference
    test_frames, test_forces = _presses(array, 0.015)
    err = relative_errors([wrong.estimate(f) for f in test_frames], test_forces)
    assert np.median(err) > 0.2


def test_a_damaged_array_fails_the_check_its_calibration_passed() -> None:
    array = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(1))
    est = _estimator(array).calibrate(*_presses(array, 0.02))
    array.damage(dead_fraction=0.15, gain_drift=-0.2)
    frames, forces = _presses(array, 0.02)
    assert np.median(relative_errors([est.estimate(f) for f in frames], forces)) > 0.15


def test_refuses_an_uncalibrated_estimate_and_empty_calibration() -> None:
    est = ArrayForceEstimator(np.ones((16, 16)) * 1e-5, 2e5)
    with pytest.raises(InputError):
        est.estimate(np.zeros((16, 16)))
    with pytest.raises(InputError):
        est.calibrate(np.zeros((3, 16, 16)), np.ones(3))
