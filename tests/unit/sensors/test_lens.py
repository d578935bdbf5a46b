"""The camera's lens (radial distortion) and sensor noise, and their calibration by OpenCV's procedure."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.calibration import calibrate_camera, calibrate_lens_with_board, marker_tracker
from bodyschema.embodiments.planar_arm import BOARD_PATTERN, BOARD_SQUARE_M, PlanarArm
from bodyschema.errors import SensorError
from bodyschema.perception.lens_calibration import calibrate_lens, undistort_pixels
from bodyschema.sensors.lens import Lens, LensConfig


def test_an_ideal_lens_leaves_frames_untouched():
    frame = np.random.default_rng(0).integers(0, 255, (24, 32, 3), dtype=np.uint8)
    lens = Lens(32, 24, 40.0, LensConfig(distortion_k1=0.0, noise_std=0.0))
    assert not lens.active and lens.apply(frame) is frame
    assert LensConfig().distortion_k1 < 0 and LensConfig().lens_calibration == "opencv"  # the default: real


def test_distortion_moves_a_point_as_the_model_says_and_noise_has_its_std():
    """A bright pixel at normalized radius r_u shows at r_u (1 + k1 r_u^2) (barrel: inwards)."""
    w, h, k1 = 320, 240, -0.25
    lens = Lens(w, h, 40.0, LensConfig(distortion_k1=k1, noise_std=0.0))
    f, cx, cy = lens.matrix[0, 0], lens.matrix[0, 2], lens.matrix[1, 2]
    frame = np.zeros((h, w, 3), np.uint8)
    u0, v0 = 300, 200
    frame[v0 - 1 : v0 + 2, u0 - 1 : u0 + 2] = 255
    out = lens.apply(frame)[:, :, 0].astype(float)
    vv, uu = np.nonzero(out > 0)
    seen = np.array([np.average(uu, weights=out[vv, uu]), np.average(vv, weights=out[vv, uu])])
    x, y = (u0 - cx) / f, (v0 - cy) / f
    scale = 1 + k1 * (x * x + y * y)
    assert np.allclose(seen, [cx + f * x * scale, cy + f * y * scale], atol=0.6)
    noisy = Lens(w, h, 40.0, LensConfig(distortion_k1=0.0, noise_std=5.0), np.random.default_rng(1)).apply(
        np.full((h, w, 3), 128, np.uint8)
    )
    assert abs(noisy.astype(float).std() - 5.0) < 0.3


@pytest.mark.parametrize("k1", [-0.25, 0.15])
def test_calibration_recovers_known_intrinsics_and_distortion_from_rendered_boards(k1: float) -> None:
    """The checkerboard rendered in ten poses through a lens with known k1 and sensor noise: OpenCV's
    procedure recovers the focal length within 1 %, the principal point within 3 px and the
    distortion (the radial scale at the image's side edges within 2 %); marker positions through the
    calibrated lens stay within 1.5 mm where the homography alone is off by more."""
    lens = LensConfig(distortion_k1=k1, noise_std=3.0)
    with PlanarArm(lens=lens, rng=np.random.default_rng(1)) as arm:
        cal = calibrate_lens_with_board(arm, BOARD_PATTERN, BOARD_SQUARE_M)
        true = arm.lens.matrix
        assert cal.n_views >= 8 and cal.reprojection_error_px < 0.5
        assert np.allclose(np.diag(cal.camera_matrix)[:2], true[0, 0], rtol=0.01)
        assert np.allclose(cal.camera_matrix[:2, 2], true[:2, 2], atol=3.0)
        r2 = (true[0, 2] / true[0, 0]) ** 2  # the left and right edges at mid-height (the boards' reach)
        k1_fit, k2_fit = cal.dist_coeffs[:2]
        assert abs((1 + k1_fit * r2 + k2_fit * r2 * r2) / (1 + k1 * r2) - 1) < 0.02
        errors = {}
        for name, use in (("lens", cal), ("homography", None)):
            tracker = marker_tracker(arm, calibrate_camera(arm, lens=use))
            rng, e = np.random.default_rng(0), []
            for _ in range(15):
                arm.reset(rng.uniform(arm.joint_limits[:, 0], arm.joint_limits[:, 1]), stick=True)
                seen, truth = tracker.positions(arm.camera_frame()), arm.true_positions()
                e += [np.linalg.norm(seen[n] - truth[n]) for n in ("hand", "stick_tip")]
            errors[name] = np.nanmean(e)
        assert errors["lens"] < 1.5e-3 < errors["homography"], errors


def test_undistorting_inverts_the_lens_and_too_few_boards_are_refused():
    with PlanarArm(lens=LensConfig(distortion_k1=-0.25, noise_std=0.0)) as arm:
        cal = calibrate_lens_with_board(arm, BOARD_PATTERN, BOARD_SQUARE_M)
    pts = np.array([[20.0, 20.0], [160.0, 120.0], [np.nan, np.nan]])
    und = undistort_pixels(pts, cal)
    assert np.isnan(und[2]).all() and np.allclose(und[1], [160, 120], atol=1.5)
    assert np.linalg.norm(und[0] - [160, 120]) > np.linalg.norm(pts[0] - [160, 120])  # barrel pulled in
    with pytest.raises(SensorError):
        calibrate_lens([np.zeros((240, 320, 3), np.uint8)] * 5, BOARD_PATTERN, BOARD_SQUARE_M)
