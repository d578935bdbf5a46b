"""Camera-to-body calibration of the planar arm, once, before the experiments (paper section 4.1).

"We pre-calculate the transformation from camera-centered coordinates to body-centered coordinates
... using a set of perspective images collected with the camera before performing the actual
experiments."  :func:`calibrate_camera` is that procedure on the simulated robot: the calibration
marker is shown at a grid of known table positions (:func:`calibration_grid`), one frame is taken
at each (:func:`calibration_frames`), and :func:`bodyschema.perception.markers.calibrate` fits the
pixel -> body homography.  :func:`marker_tracker` then builds the tracker of the body's markers
(their colours are the body's: :meth:`~bodyschema.embodiments.planar_arm.PlanarArm.marker_colours`).

Example:
    >>> from bodyschema.embodiments.planar_arm import PlanarArm  # doctest: +SKIP
    >>> with PlanarArm() as arm:                                  # doctest: +SKIP
    ...     tracker = marker_tracker(arm, calibrate_camera(arm))
    ...     seen = tracker.positions(arm.camera_frame())          # {"hand", "stick_tip", "target"}
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from bodyschema.errors import ConfigError
from bodyschema.perception.markers import Calibration, MarkerTracker, calibrate, marker_specs

__all__ = ["calibration_grid", "calibration_frames", "calibrate_camera", "marker_tracker"]


def calibration_grid(
    n: int = 7,
    x_range: tuple[float, float] = (-0.30, 0.30),
    y_range: tuple[float, float] = (-0.02, 0.34),
) -> np.ndarray:
    """An ``n`` x ``n`` grid of table positions covering the workspace, shape (n*n, 2), m.

    Raises:
        ConfigError: If ``n < 2``.
    """
    if n < 2:
        raise ConfigError(f"calibration grid n={n}: need n >= 2 (at least 4 points)")
    xs = np.linspace(*x_range, n)
    ys = np.linspace(*y_range, n)
    return np.array([(x, y) for y in ys for x in xs])


def calibration_frames(arm: Any, grid: np.ndarray) -> Iterator[np.ndarray]:
    """Frames of the calibration marker shown at each grid point (target hidden meanwhile).

    Args:
        arm: The body (``place_calibration_marker``, ``target_placement``, ``camera_frame``).
        grid: Table positions of the marker, shape (N, 2), m.

    Yields:
        One RGB frame per grid point; afterwards the marker is hidden and the target put back.
    """
    target = arm.target_placement()
    arm.hide_target()
    try:
        for xy in grid:
            arm.place_calibration_marker(xy)
            yield arm.camera_frame()
    finally:
        arm.place_calibration_marker(None)
        if target is not None:
            arm.set_target(target)


def calibrate_camera(arm: Any, n: int = 7) -> Calibration:
    """Pre-calibrate the camera once: show the calibration marker on an ``n`` x ``n`` grid and fit
    the pixel -> body homography (:func:`bodyschema.perception.markers.calibrate`).

    The calibration marker lies 0.5 mm above the marker plane, so the arm never hides it, and the
    target is hidden while the grid is shown.
    """
    grid = calibration_grid(n)
    spec = marker_specs(arm.marker_colours())["calibration"]
    return calibrate(calibration_frames(arm, grid), grid, spec)


def marker_tracker(arm: Any, calibration: Calibration) -> MarkerTracker:
    """The tracker of the body's hand, stick-tip and target markers, through ``calibration``."""
    return MarkerTracker(calibration, marker_specs(arm.marker_colours()))
