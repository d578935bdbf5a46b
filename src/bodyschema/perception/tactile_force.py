"""The normal force estimated from the 256 site readings of a tactile frame (the force check that can fail).

A piezoresistive array reports, per site, a reading ``r`` in [0, 1] of full scale that grows with
the pressure as ``r = g (1 - exp(-p / p_sat))`` (saturation, unknown gain ``g`` near 1).  Inverting
the nominal response and integrating over the sites' cells gives a force:

    raw(T)  = sum_ij A_ij * p_sat * (-ln(1 - min(T_ij - floor, r_max)))    (N, readings above the floor)
    F_est   = c * raw(T)^gamma

with ``A_ij`` the cell area of each site (the space-variant layout) and ``c``, ``gamma`` that a
calibration fits against a reference force sensor on presses of *one* object (a line in log-log).
Applied to every other touch, its error against the wrist F/T sensor is a check that can fail:
it sees what the sensor model does to the pressure (the elastomer's spread, the dead-band
threshold, saturation, gain mismatch, crosstalk, hysteresis, noise, the converter, the pre-filter)
and what the space-variant sampling misses, none of which a calibration on one cone can absorb for
all the others.

Pure NumPy: it takes frames and forces, so it works on a real array's logs.
"""

from __future__ import annotations

import numpy as np

from bodyschema.errors import InputError

__all__ = ["ArrayForceEstimator", "relative_errors"]


class ArrayForceEstimator:
    """``raw(frame)`` and, once calibrated, ``estimate(frame)``: the normal force of a frame, N.

    Args:
        cell_areas: Area each site stands for, shape (16, 16), m^2.
        p_sat: The array's nominal saturation pressure, Pa.
        floor: Readings up to this are noise (full scale), subtracted first.
        r_max: Largest reading inverted (the response is flat near 1), full scale.
    """

    def __init__(self, cell_areas: np.ndarray, p_sat: float, floor: float = 0.0, r_max: float = 0.98) -> None:
        if not p_sat > 0 or not 0 < r_max < 1:
            raise InputError(f"p_sat={p_sat} Pa, r_max={r_max}: expected p_sat > 0 and 0 < r_max < 1")
        self.areas = np.asarray(cell_areas, dtype=float)
        self.p_sat = float(p_sat)
        self.floor = float(floor)
        self.r_max = float(r_max)
        self.scale = float("nan")
        self.gamma = 1.0

    def raw(self, frame: np.ndarray) -> float:
        """The uncalibrated force of a frame (16, 16): the inverted response integrated, N."""
        t = np.asarray(frame, dtype=float)
        if t.shape != self.areas.shape:
            raise InputError(f"frame of shape {t.shape}; expected {self.areas.shape}")
        r = np.clip(t - self.floor, 0.0, self.r_max)
        return float(np.sum(self.areas * self.p_sat * -np.log1p(-r)))

    def calibrate(self, frames: np.ndarray, forces: np.ndarray) -> ArrayForceEstimator:
        """Fit ``F = c raw^gamma`` on frames (B, 16, 16) of reference forces (B,), N.

        A least-squares line in log-log (two or more distinct forces; with one, gamma = 1): the
        threshold and the spread lose a larger share of a light press, so raw grows faster than the
        force; the power law takes that in on the calibration object.

        Raises:
            InputError: For mismatched lengths or frames without any reading.
        """
        raws = np.array([self.raw(f) for f in frames])
        f = np.asarray(forces, dtype=float)
        if raws.shape != f.shape or not np.all(raws > 0) or not np.all(f > 0):
            raise InputError("force calibration: a frame without readings, a force <= 0, or unequal lengths")
        if len(np.unique(f)) >= 2:
            self.gamma, log_c = (float(v) for v in np.polyfit(np.log(raws), np.log(f), 1))
            self.scale = float(np.exp(log_c))
        else:
            self.gamma, self.scale = 1.0, float(np.mean(f / raws))
        return self

    def estimate(self, frame: np.ndarray) -> float:
        """The calibrated normal force of a frame, N.

        Raises:
            InputError: Before :meth:`calibrate`.
        """
        if not np.isfinite(self.scale):
            raise InputError("the array's force estimate is not calibrated; call calibrate() first")
        return self.of_raw(self.raw(frame))

    def of_raw(self, raw: float | np.ndarray) -> np.ndarray | float:
        """The calibrated force of uncalibrated array forces, N."""
        return self.scale * np.asarray(raw, dtype=float) ** self.gamma


def relative_errors(estimates: np.ndarray, references: np.ndarray) -> np.ndarray:
    """|estimate - reference| / reference for each touch (references must be positive)."""
    ref = np.asarray(references, dtype=float)
    if np.any(ref <= 0):
        raise InputError("relative force errors need positive reference forces")
    return np.abs(np.asarray(estimates, dtype=float) - ref) / ref
