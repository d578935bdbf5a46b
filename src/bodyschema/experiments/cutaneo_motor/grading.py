"""Every use of ground truth in the cutaneo-motor experiment, and it only grades.

The robot never sees what is here: the true class of a test press or of a servo trial's surface,
the true radius of a cone whose curvature it estimates, the pad's true Winkler modulus.  These
functions take the protocol's records (what the robot answered) and the truth, and return scores;
nothing they return feeds a decision of the robot (they run after the protocol).

What is *not* ground truth, and so is not here: the encoders' signs that grade Table I are the
robot's own proprioception (its teacher in eq. 6); the classes of the *training* presses and the
radii of the calibration cones are the experimenter's knowledge of where the finger was put, which
the paper's supervised classifier and its curvature calibration use as well; the pad's penetration
fields, which the protocol records and integrates, are the array's raw input (the deformation its
read-out turns into pressure), recorded to calibrate the read-out and to sense the same presses
again through degraded arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.models.curvature_classifier import class_edges, radius_class
from bodyschema.perception.tactile_features import ArrayFeatures, feature_change
from bodyschema.sensors.tactile_array import TactileArray

__all__ = [
    "accuracy",
    "curvature_accuracy",
    "servo_grades",
    "estimate_error_mm",
    "robustness_accuracies",
    "calibration_error",
    "noise_free_changes",
    "noise_floor",
]


def accuracy(predicted: np.ndarray, labels: np.ndarray) -> float:
    """Fraction of answers equal to the true classes."""
    return float(np.mean(np.asarray(predicted) == np.asarray(labels)))


def curvature_accuracy(curvature: dict[str, Any]) -> float:
    """Held-out classification accuracy (section 5): predictions against the test presses' classes."""
    return accuracy(curvature["predicted"], curvature["test"]["labels"])


def servo_grades(
    servo: dict[str, np.ndarray], r_min: float, r_max: float, n_classes: int
) -> dict[str, np.ndarray]:
    """Per servo trial: whether each of the classifier's answers and the first prototype were right.

    Args:
        servo: The protocol's servo records (``radius``, ``before``, ``tactile``, ``final``, ``choice``).
        r_min: Smallest radius of the classes, m.
        r_max: Largest radius of the classes, m.
        n_classes: Number of classes.

    Returns:
        Boolean arrays ``success`` (after servoing and restoring the force), ``success_before`` (at
        the start), ``success_tactile_only`` (after the tactile servo alone) and
        ``prototype_class_right`` (the first prototype chosen is of the true class).
    """
    labels = radius_class(servo["radius"], class_edges(r_min, r_max, n_classes))
    return {
        "success": servo["final"] == labels,
        "success_before": servo["before"] == labels,
        "success_tactile_only": servo["tactile"] == labels,
        "prototype_class_right": servo["choice"] == labels,
    }


def estimate_error_mm(estimate: np.ndarray, truth: np.ndarray) -> float:
    """Mean absolute error of the active curvature estimates (Fig. 15), mm."""
    return float(np.mean(np.abs(np.asarray(estimate) - np.asarray(truth))) * 1e3)


def robustness_accuracies(rows: list[tuple[Any, ...]], labels: np.ndarray) -> list[tuple[float, float]]:
    """Per degraded sensor: accuracy of the intact classifier and of the adapted one on test presses."""
    return [(accuracy(row[3], labels), accuracy(row[4], labels)) for row in rows]


def calibration_error(modulus: float, pad_modulus: float) -> float:
    """Relative error of the array's calibrated modulus against the pad's true one."""
    return float(abs(modulus - pad_modulus) / pad_modulus)


def noise_free_changes(
    array: TactileArray, features: ArrayFeatures, before: np.ndarray, after: np.ndarray
) -> np.ndarray:
    """The feature change of each recorded movement as the array would sense it without noise.

    The size of a change "in the sensor" (Fig. 13's abscissa, and what "resolvable" is measured
    against): the same array's expected frames (gains, dead sites, saturation, pre-filter; no
    noise, no converter rounding) of the penetration fields before and after, through eq. (1)-(2).

    Args:
        array: The intact array the movements were sensed with.
        features: The robot's eq. (1) on that array.
        before: Penetration fields before each movement, shape (B, nv, nu), m.
        after: Penetration fields after, same shape.

    Returns:
        Changes (dx m, dy m, dp) in DOFS order (alpha, theta, z), shape (B, 3); NaN where a
        noise-free frame has no contact.
    """
    out = np.full((len(before), 3), np.nan)
    for n, (fb, fa) in enumerate(zip(before, after, strict=True)):
        c = feature_change(features(array.expected_frame(fb)), features(array.expected_frame(fa)))
        if c is not None:
            out[n] = c.as_array()
    return out


def noise_floor(measured: np.ndarray, noise_free: np.ndarray) -> np.ndarray:
    """Standard deviation of the sensed feature changes about their noise-free values, shape (3,).

    The sensor's noise floor for each pathway's feature (dx m, dy m, dp): what the noise alone adds
    to a change, over the recorded movements (NaN rows ignored).
    """
    diff = np.asarray(measured, dtype=float) - np.asarray(noise_free, dtype=float)
    return np.nanstd(diff, axis=0)
