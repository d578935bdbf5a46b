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
    fields = [_cylinder(d, radius) for d in (5e-4, 7e-4, 9e-4, 1.1e-3)]  # about 4-20 N
    return np.array([array.frame(f) for f in fields]), np.array([array.total_force(f) for f in fields])


def _estimator(array: TactileArray) -> ArrayForceEstimator:
    c = array.config
    return ArrayForceEstimator(array.layout.cell_areas(), c.saturation_kpa * 1e3, c.floor)


def test_calibrated_on_one_cylinder_it_estimates_the_others() -> None:
    """Within about 10 % on other radii (the sensor model's spread, threshold and crosstalk are what
    a one-object calibration cannot absorb: the error grows away from the calibration radius)."""
    array = TactileArray(GU, GV, TactileArrayConfig(), np.random.default_rng(0))
    est = _estimator(array).calibrate(*_presses(array, 0.02))
    errs = {}
    for radius in (0.015, 0.02, 0.028):
        frames, forces = _presses(array, radius)
        errs[radius] = np.median(relative_errors([est.estimate(f) for f in frames], forces))
    assert errs[0.02] < 0.05 and errs[0.015] < 0.12 and errs[0.028] < 0.12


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
    frames, forces = _presses(array, 0.02)
    intact = np.median(relative_errors([est.estimate(f) for f in frames], forces))
    array.damage(dead_fraction=0.15, gain_drift=-0.2)
    frames, forces = _presses(array, 0.02)
    damaged = np.median(relative_errors([est.estimate(f) for f in frames], forces))
    assert damaged > 0.1 and damaged > 3 * intact


def test_refuses_an_uncalibrated_estimate_and_empty_calibration() -> None:
    est = ArrayForceEstimator(np.ones((16, 16)) * 1e-5, 2e5)
    with pytest.raises(InputError):
        est.estimate(np.zeros((16, 16)))
    with pytest.raises(InputError):
        est.calibrate(np.zeros((3, 16, 16)), np.ones(3))
