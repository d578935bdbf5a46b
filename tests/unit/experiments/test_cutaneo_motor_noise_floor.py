"""The grading's noise floor: the scatter about the sensed changes' gain, not the gain itself."""

import numpy as np

from bodyschema.experiments.cutaneo_motor import grading


def test_noise_floor_fits_out_a_common_gain() -> None:
    rng = np.random.default_rng(3)
    ideal = rng.uniform(-1e-3, 1e-3, (4000, 3))  # changes up to 1 mm
    sigma = np.array([10e-6, 20e-6, 0.01])
    measured = 0.9 * ideal + sigma * rng.standard_normal(ideal.shape)  # the polymer's lag: gain 0.9
    floor = grading.noise_floor(measured, ideal)
    # the scatter, not the 10 % of every change the lag takes away (about 58 um for x and y)
    np.testing.assert_allclose(floor, sigma, rtol=0.06)


def test_noise_floor_ignores_rows_without_contact() -> None:
    rng = np.random.default_rng(4)
    ideal = rng.uniform(-1.0, 1.0, (500, 3))
    measured = ideal + 0.05 * rng.standard_normal(ideal.shape)
    ideal[::7, 1] = np.nan  # a noise-free frame without contact
    floor = grading.noise_floor(measured, ideal)
    assert np.all(np.isfinite(floor))
    np.testing.assert_allclose(floor, 0.05, rtol=0.1)
