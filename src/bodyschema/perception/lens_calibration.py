"""Lens calibration by OpenCV's standard procedure: a checkerboard seen in several poses.

"We pre-calibrate the distortion of the lens ... using a set of perspective images collected with the
camera before performing the actual experiments" (tool-use paper, section 4.1).  Each view's inner
corners are found by OpenCV's sector-based detector (``cv2.findChessboardCornersSB``: it finds the
lit board, whose outer squares touch the table, in all 10 views, where the classic
``cv2.findChessboardCorners`` finds 3), or else by the classic one, and refined by
``cv2.cornerSubPix`` (RMS reprojection 0.11 px against 0.15 px for the sector detector's own
corners, lit scene, noise 2); ``cv2.calibrateCamera`` then fits the intrinsic matrix and the radial
distortion (k1, k2; tangential terms and k3 fixed at zero: a symmetric lens) to all views.  The
root-mean-square reprojection error of the corners is the calibration's quality, in pixels.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import cv2
import numpy as np

from bodyschema.errors import SensorError

__all__ = ["LensCalibration", "calibrate_lens", "board_points", "undistort_pixels"]


@dataclass(frozen=True)
class LensCalibration:
    """Intrinsics and distortion recovered from checkerboard views.

    Attributes:
        camera_matrix: ``K``, shape (3, 3), px.
        dist_coeffs: OpenCV's ``(k1, k2, p1, p2, k3)``, shape (5,).
        reprojection_error_px: RMS reprojection error of the board corners, px.
        n_views: Views in which the whole board was found.
    """

    camera_matrix: np.ndarray
    dist_coeffs: np.ndarray
    reprojection_error_px: float
    n_views: int


def board_points(pattern: tuple[int, int], square_m: float) -> np.ndarray:
    """The inner corners of a checkerboard in its own plane, shape (cols * rows, 3), m (z = 0)."""
    cols, rows = pattern
    pts = np.zeros((cols * rows, 3), np.float32)
    pts[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square_m
    return pts


def calibrate_lens(
    frames: Iterable[np.ndarray], pattern: tuple[int, int], square_m: float, min_views: int = 4
) -> LensCalibration:
    """Fit intrinsics and radial distortion to checkerboard views.

    Args:
        frames: RGB frames (H, W, 3) uint8, each showing the board in a different pose.
        pattern: Inner corners ``(cols, rows)``.
        square_m: Side of one square, m.
        min_views: Fewest views with the whole board found.

    Returns:
        The calibration.

    Raises:
        SensorError: If the board was found in fewer than ``min_views`` frames.
    """
    obj, img, size = [], [], None
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 40, 1e-3)
    seen = 0
    for frame in frames:
        seen += 1
        grey = cv2.cvtColor(np.asarray(frame, np.uint8), cv2.COLOR_RGB2GRAY)
        size = grey.shape[::-1]
        ok, corners = cv2.findChessboardCornersSB(grey, pattern, flags=cv2.CALIB_CB_NORMALIZE_IMAGE)
        if not ok:
            ok, corners = cv2.findChessboardCorners(grey, pattern)
        if not ok:
            continue
        corners = np.asarray(corners, np.float32).reshape(-1, 1, 2)
        img.append(cv2.cornerSubPix(grey, corners, (3, 3), (-1, -1), crit))
        obj.append(board_points(pattern, square_m))
    if len(img) < min_views or size is None:
        raise SensorError(f"checkerboard found in {len(img)} of {seen} views; need >= {min_views}")
    flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
    rms, mat, dist, _, _ = cv2.calibrateCamera(obj, img, size, None, None, flags=flags)
    return LensCalibration(np.asarray(mat, float), np.asarray(dist, float).ravel()[:5], float(rms), len(img))


def undistort_pixels(pixels: np.ndarray, lens: LensCalibration) -> np.ndarray:
    """Distorted pixel coordinates, shape (..., 2), to where an ideal pinhole camera with the same ``K``
    would see them; NaN rows stay NaN."""
    p = np.asarray(pixels, dtype=float)
    flat = p.reshape(-1, 2)
    out = np.full_like(flat, np.nan)
    ok = np.all(np.isfinite(flat), axis=1)
    if ok.any():
        und = cv2.undistortPoints(
            flat[ok].reshape(-1, 1, 2), lens.camera_matrix, lens.dist_coeffs, P=lens.camera_matrix
        )
        out[ok] = und.reshape(-1, 2)
    return out.reshape(p.shape)
