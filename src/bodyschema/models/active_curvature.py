"""Active curvature estimation (paper 001, section 5, Fig. 15): curvature from rotation per shift.

Rotating the finger along theta on a cylinder of radius R moves the contact centroid along y; the
rotation needed per unit shift grows with the curvature 1/R ("the link between shifts of the contact
centroid along the y direction and the amplitude of rotations performed along theta depends on the
curvature radius").  For two curved bodies rolling on one another (the pad's radius rho along y, the
surface's R) the contact moves on the finger by d_s = d_theta * rho R / (rho + R), so the rotation
per shift q = |d_theta| / |d_s| is a line in the curvature 1/R:

    q = a + b / R        (ideally a = 1/rho and b = 1; the pad's compliance changes both)

:class:`InverseRadiusFit` fits a and b on cones of known radius (the calibration the paper's
"measurement of surface curvature" needs) and inverts the line for a new rotation and shift.  Pure
NumPy; the rotations come from :func:`bodyschema.behaviour.tactile_rotation.rotate_until_shift`.
"""

from __future__ import annotations

import numpy as np

from bodyschema.errors import InputError

__all__ = ["InverseRadiusFit", "rotation_per_shift"]


def rotation_per_shift(rotation: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """q = |rotation| / |shift| (rad per m); a shift below 1 um counts as 1 um."""
    rot = np.abs(np.asarray(rotation, dtype=float))
    return rot / np.maximum(np.abs(np.asarray(shift, dtype=float)), 1e-6)


class InverseRadiusFit:
    """The line q = a + b / R, fitted on known radii and inverted for estimates.

    Args:
        r_max: Largest radius an estimate may take, m (a rotation per shift at or below the line's
            intercept means a flat surface: the estimate is ``r_max``).

    Attributes:
        intercept: a, rad/m (after :meth:`fit`).
        slope: b, rad (after :meth:`fit`).
    """

    def __init__(self, r_max: float = 0.1) -> None:
        if not r_max > 0:
            raise InputError(f"r_max={r_max} m: expected a positive radius")
        self.r_max = float(r_max)
        self.intercept = float("nan")
        self.slope = float("nan")

    def fit(self, radii: np.ndarray, rotation: np.ndarray, shift: np.ndarray) -> InverseRadiusFit:
        """Least-squares line through (1/R, q) of calibration measurements.

        Args:
            radii: Known radii, shape (K,), m (K >= 2, not all equal).
            rotation: Rotation of each measurement, rad, shape (K,).
            shift: Centroid shift it reached, m, shape (K,).

        Raises:
            InputError: For fewer than two distinct radii or mismatched shapes.
        """
        r = np.asarray(radii, dtype=float)
        q = rotation_per_shift(rotation, shift)
        if r.shape != q.shape or len(np.unique(r)) < 2:
            raise InputError(f"fitting q = a + b/R needs two or more distinct radii; got {r.tolist()}")
        self.slope, self.intercept = (float(v) for v in np.polyfit(1.0 / r, q, 1))
        return self

    @property
    def fitted(self) -> bool:
        """Whether :meth:`fit` has run."""
        return bool(np.isfinite(self.slope))

    def radius(self, rotation: np.ndarray, shift: np.ndarray) -> np.ndarray:
        """Estimated radii, m, in [0, r_max], for measurements of the same shape.

        Raises:
            InputError: Before :meth:`fit`.
        """
        if not self.fitted:
            raise InputError("the 1/R fit has no calibration; call fit() on known radii first")
        q = rotation_per_shift(rotation, shift)
        with np.errstate(divide="ignore"):
            est = np.where(q > self.intercept, self.slope / np.maximum(q - self.intercept, 1e-9), np.inf)
        return np.clip(est, 0.0, self.r_max)

    def as_array(self) -> np.ndarray:
        """(a, b), the series' ``fit`` entry."""
        return np.array([self.intercept, self.slope])
