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

from bodyschema.experiments.cutaneo_motor.damage import resensed_changes
from bodyschema.models.curvature_classifier import class_edges, radius_class
from bodyschema.perception.tactile_features import ArrayFeatures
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
    "thin_layer_contact",
    "contact_model_errors",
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
    return resensed_changes(array, features, before, after, read=array.expected_frame)


def noise_floor(measured: np.ndarray, noise_free: np.ndarray) -> np.ndarray:
    """Scatter of the sensed feature changes about their noise-free values, shape (3,).

    The sensor's noise floor for each pathway's feature (dx m, dy m, dp): what the noise adds to a
    change, over the recorded movements (rows with a NaN ignored).  A live reading sees every change
    through the polymer's lag, attenuated by a common gain (about ``1 - hysteresis``); a gain keeps
    every change's sign and size order, so it is fitted out (least squares through the origin, per
    feature) and the floor is the standard deviation about ``gain * noise_free``.  Without the fit
    the gain's share, proportional to the change, would count as noise (about 9 % of a typical
    change at the default hysteresis) and make the smallest "resolvable" change twice too large.
    """
    m = np.asarray(measured, dtype=float)
    ideal = np.asarray(noise_free, dtype=float)
    ok = np.all(np.isfinite(m), axis=1) & np.all(np.isfinite(ideal), axis=1)
    if not np.any(ok):
        return np.full(m.shape[1], np.nan)
    m, ideal = m[ok], ideal[ok]
    power = np.sum(ideal**2, axis=0)
    gain = np.divide(np.sum(m * ideal, axis=0), power, out=np.ones(m.shape[1]), where=power > 0)
    return np.std(m - gain * ideal, axis=0)


def thin_layer_contact(force: float, modulus: float, r_u: float, r_v: float) -> tuple[float, float, float]:
    """Contact of a curved body on a thin elastic layer (Winkler foundation), from the force.

    The thin-layer limit of contact mechanics (K. L. Johnson, *Contact Mechanics*, 1985, s. 5.9:
    a layer thin against the contact acts as a Winkler foundation of modulus k = E'/t): with the
    gap ``u^2 / 2 r_u + v^2 / 2 r_v`` pressed ``delta`` deep the pressure is ``k (delta - gap)``
    over an ellipse of semi-axes ``a_i = sqrt(2 r_i delta)``, so ``F = pi k delta^2 sqrt(r_u r_v)``
    and the peak pressure is ``p0 = k delta``.

    Args:
        force: Normal force, N.
        modulus: Foundation modulus k, Pa/m.
        r_u: Radius of the relative curvature across the finger, m.
        r_v: Radius of the relative curvature along the finger, m.

    Returns:
        ``(a_u, a_v, p0)``: the semi-axes (m) and the peak pressure (Pa).
    """
    delta = np.sqrt(force / (np.pi * modulus * np.sqrt(r_u * r_v)))
    return float(np.sqrt(2 * r_u * delta)), float(np.sqrt(2 * r_v * delta)), float(modulus * delta)


def contact_model_errors(
    presses: dict[str, np.ndarray],
    grid_u: np.ndarray,
    grid_v: np.ndarray,
    modulus: float,
    pad_radii: tuple[float, float],
) -> dict[str, float]:
    """The pad's contact against :func:`thin_layer_contact` on the standard presses of the cones.

    A cone at the standard pose is locally a cylinder lying across the finger: along the finger
    (v) the relative curvature is ``1/R + 1/R_pad_y``, across it (u) the pad's own ``1/R_pad_x``.
    Measured from each press's penetration field (the pad's true modulus times the overlap) with the
    F/T reading as the force: the contact half width along v from the pressure's second moment
    (``a_v = sqrt(6 <v^2>)`` for the paraboloid pressure of a Winkler contact) and the peak pressure.

    Returns:
        Median relative errors ``{"width", "peak_pressure"}`` over the presses.
    """
    vv = np.meshgrid(grid_u, grid_v)[1]
    r_pad_u, r_pad_v = pad_radii
    width, peak = [], []
    for pen, radius, force in zip(presses["fields"], presses["radii"], presses["forces"], strict=True):
        p = modulus * np.maximum(pen, 0.0)
        if not p.sum() > 0 or not force > 0:
            continue
        vc = float((p * vv).sum() / p.sum())
        a_v = float(np.sqrt(6.0 * (p * (vv - vc) ** 2).sum() / p.sum()))
        _, a_theory, p0 = thin_layer_contact(
            float(force), modulus, r_pad_u, 1.0 / (1.0 / radius + 1.0 / r_pad_v)
        )
        width.append(abs(a_v / a_theory - 1.0))
        peak.append(abs(float(p.max()) / p0 - 1.0))
    return {"width": float(np.median(width)), "peak_pressure": float(np.median(peak))}
