"""Tests of the camera-to-body calibration (paper sec. 4.1) and of vision over the workspace."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.calibration import calibrate_camera, calibration_grid, marker_tracker
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.errors import ConfigError
from bodyschema.experiments.tool_use.grading import vision_error_survey
from bodyschema.rng import RngStreams


@pytest.fixture(scope="module")
def rig():
    arm = PlanarArm()
    cal = calibrate_camera(arm)
    yield arm, cal, marker_tracker(arm, cal)
    arm.close()


def test_calibration_fits_its_points_and_restores_the_scene(rig):
    """The 7 x 7 grid is seen in full and fitted to < 1 mm; afterwards the target is back where it
    was and the calibration marker is gone from view."""
    arm, cal, tracker = rig
    assert cal.n_points == 49 and cal.rms_error_m < 1e-3
    assert np.allclose(arm.target_placement(), arm.config.target_xy)
    assert np.allclose(tracker.positions(arm.camera_frame())["target"], arm.config.target_xy, atol=0.003)
    assert arm.data.mocap_pos[arm._calib_mocap][2] < 0


def test_calibration_vision_error_within_3mm(rig):
    """Markers found by colour and mapped by the calibration are within 3 mm of MuJoCo's truth
    over the workspace (issue target)."""
    arm, _, tracker = rig
    errs = vision_error_survey(arm, tracker, RngStreams(0)["sensor"], n=60)
    for name, e in errs.items():
        assert np.isfinite(e).all(), name
        assert e.max() <= 0.003, (name, e.max())


def test_calibration_grid_covers_the_workspace():
    """The grid is n x n over the ranges given, row by row; fewer than 2 per side is refused."""
    g = calibration_grid(3, (-0.3, 0.3), (0.0, 0.2))
    assert g.shape == (9, 2) and np.allclose(g[0], (-0.3, 0.0)) and np.allclose(g[-1], (0.3, 0.2))
    with pytest.raises(ConfigError):
        calibration_grid(1)


def test_the_rake_head_is_seen_as_a_bar_across_the_shaft():
    """The rake's tip marker, painted along its crossbar, is seen as a bar: its centre on the head's
    centre, its half-extent (from the blob alone) near half the crossbar and across the forearm; the
    straight stick's disc has next to none."""
    for shape, half_len in (("rake", 0.025), ("straight", 0.0)):
        arm = PlanarArm(tool_shape=shape)
        try:
            tracker = marker_tracker(arm, calibrate_camera(arm))
            arm.hold_stick(True)
            arm.move(np.array([0.6, 0.9]), 1.0)
            frame = arm.camera_frame()
            half = tracker.bar(frame, "stick_tip")
            truth = arm.true_positions()
            assert np.allclose(tracker.positions(frame)["stick_tip"], truth["stick_tip"], atol=0.003)
            assert abs(np.linalg.norm(half) - half_len) < 0.003, (shape, half)
            if shape == "rake":
                forearm = truth["stick_tip"] - truth["hand"]
                assert abs(forearm @ half) / np.linalg.norm(forearm) / np.linalg.norm(half) < 0.1
        finally:
            arm.close()
