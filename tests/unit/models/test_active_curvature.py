"""Active curvature estimation (paper Fig. 15): the rotation per centroid shift is a line in 1/R."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.errors import InputError
from bodyschema.models.active_curvature import InverseRadiusFit, rotation_per_shift


def rolling(radii: np.ndarray, rho: float = 0.06, shift: float = 0.002) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and shift of a pad of radius rho rolling on surfaces of radii R: q = 1/rho + 1/R."""
    q = 1.0 / rho + 1.0 / np.asarray(radii)
    return q * shift, np.full(len(radii), shift)


def test_fit_recovers_the_rolling_line_and_inverts_it() -> None:
    """Calibrated on four known radii of ideal rolling, the fit finds a = 1/rho, b = 1 and estimates
    other radii to 1 um."""
    cal = np.array([0.011, 0.016, 0.022, 0.029])
    fit = InverseRadiusFit().fit(cal, *rolling(cal))
    assert fit.intercept == pytest.approx(1 / 0.06) and fit.slope == pytest.approx(1.0)
    test = np.array([0.0125, 0.019, 0.027])
    assert np.allclose(fit.radius(*rolling(test)), test, atol=1e-6)
    assert np.array_equal(fit.as_array(), [fit.intercept, fit.slope])


def test_a_flat_answer_is_the_largest_radius_and_signs_do_not_matter() -> None:
    """A rotation per shift at or below the intercept (flatter than any cone) gives r_max; the
    direction of rotation and shift does not change q."""
    cal = np.array([0.011, 0.029])
    fit = InverseRadiusFit(r_max=0.1).fit(cal, *rolling(cal))
    rot, sh = rolling(np.array([0.02]))
    assert fit.radius(-rot, -sh) == pytest.approx(fit.radius(rot, sh))
    assert fit.radius(np.array([0.001]), np.array([0.002]))[0] == 0.1
    assert rotation_per_shift(np.array([0.01]), np.array([0.0]))[0] == pytest.approx(1e4)


def test_an_uncalibrated_or_degenerate_fit_is_refused() -> None:
    """Estimating before fitting, or fitting on one radius, is an InputError."""
    with pytest.raises(InputError, match="calibration"):
        InverseRadiusFit().radius(np.array([0.1]), np.array([0.002]))
    with pytest.raises(InputError, match="distinct radii"):
        InverseRadiusFit().fit(np.array([0.02, 0.02]), np.ones(2), np.ones(2))
