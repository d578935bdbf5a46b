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
from bodyschema.perception.lens_calibration import LensCalibration, calibrate_lens
from bodyschema.perception.markers import Calibration, MarkerTracker, calibrate, marker_specs

__all__ = [
    "calibration_grid",
    "calibration_frames",
    "calibrate_camera",
    "marker_tracker",
    "board_poses",
    "board_frames",
    "calibrate_lens_with_board",
]

BOARD_HEIGHT_M = 0.12
"""Height above the table at which the experimenter holds the checkerboard, m."""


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


def calibrate_camera(arm: Any, n: int = 7, lens: LensCalibration | None = None) -> Calibration:
    """Pre-calibrate the camera once: show the calibration marker on an ``n`` x ``n`` grid and fit
    the pixel -> body homography (:func:`bodyschema.perception.markers.calibrate`).

    The calibration marker lies 0.5 mm above the marker plane, so the arm never hides it, and the
    target is hidden while the grid is shown.  With ``lens`` (:func:`calibrate_lens_with_board`)
    the homography maps undistorted pixels.
    """
    grid = calibration_grid(n)
    spec = marker_specs(arm.marker_colours())["calibration"]
    return calibrate(calibration_frames(arm, grid), grid, spec, lens=lens)


def board_poses(n: int = 10, tilt_deg: float = 25.0) -> list[tuple[np.ndarray, np.ndarray]]:
    """Where the experimenter holds the checkerboard: ``n`` poses over the view, tilted up to ``tilt_deg``.

    OpenCV's procedure needs the board in several orientations (a flat board alone cannot separate
    the focal length from the distance); the centres spread over the view so the distortion is
    seen from the centre to the edges.

    Returns:
        ``[(centre (3,) m, quaternion (4,) w x y z), ...]``.
    """
    out = []
    for k in range(n):
        a = 2 * np.pi * k / n
        centre = np.array([0.09 * np.cos(a), 0.16 + 0.07 * np.sin(a), BOARD_HEIGHT_M])
        axis = np.array([np.cos(a + 0.7), np.sin(a + 0.7), 0.0])
        half = np.radians(tilt_deg if k % 2 == 0 else -tilt_deg) / 2
        out.append((centre, np.r_[np.cos(half), np.sin(half) * axis]))
    return out


def board_frames(arm: Any, poses: list[tuple[np.ndarray, np.ndarray]]) -> Iterator[np.ndarray]:
    """Frames of the checkerboard held at each pose (target hidden meanwhile, the board put away after)."""
    target = arm.target_placement()
    arm.hide_target()
    try:
        for pos, quat in poses:
            arm.place_board(pos, quat)
            yield arm.camera_frame()
    finally:
        arm.place_board(None)
        if target is not None:
            arm.set_target(target)


def calibrate_lens_with_board(arm: Any, pattern: tuple[int, int], square_m: float) -> LensCalibration:
    """The lens's intrinsics and distortion from the checkerboard in :func:`board_poses`
    (:func:`bodyschema.perception.lens_calibration.calibrate_lens`)."""
    return calibrate_lens(board_frames(arm, board_poses()), pattern, square_m)


def marker_tracker(arm: Any, calibration: Calibration) -> MarkerTracker:
    """The tracker of the body's hand, stick-tip and target markers, through ``calibration``."""
    return MarkerTracker(calibration, marker_specs(arm.marker_colours()))
