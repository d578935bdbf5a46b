"""The camera's exposure: a still scene is one render, a moving marker is smeared along its path."""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.perception.markers import marker_specs
from bodyschema.sensors.exposure import Shutter
from bodyschema.sensors.lens import CameraConfig

CLEAN = {"distortion_k1": 0.0, "noise_std": 0.0}


def _blob_spread(frame: np.ndarray, spec, direction: np.ndarray) -> tuple[float, float]:
    """Variance (px^2) of the marker's mask along ``direction`` and across it."""
    hsv = cv2.cvtColor(frame, cv2.COLOR_RGB2HSV)
    mask = np.zeros(frame.shape[:2], np.uint8)
    for lo, hi in spec.bands:
        mask |= cv2.inRange(hsv, np.array(lo, np.uint8), np.array(hi, np.uint8))
    vv, uu = np.nonzero(mask)
    pts = np.c_[uu, vv].astype(float)
    pts -= pts.mean(axis=0)
    along = pts @ direction
    across = pts @ np.array([-direction[1], direction[0]])
    return float(along.var()), float(across.var())


def test_a_still_scene_is_one_render_and_identical_states_average_to_it():
    """With the arm at rest the shutter asks for no sub-frames; the mean of three renders of one state
    equals that state's frame (the exposure only averages)."""
    with PlanarArm(lens=CameraConfig(**CLEAN)) as arm:
        arm.move(arm.joint_angles(), 0.2)
        assert arm.shutter.states(arm.time) == []
        still = arm.camera.frame(arm.data)
        state = (arm.data.qpos.copy(), arm.data.mocap_pos.copy())
        assert np.array_equal(arm.camera.exposed_frame(arm.data, [state] * 3), still)


def test_a_moving_marker_is_smeared_by_its_motion_over_the_exposure():
    """A uniform smear of length L adds L^2 / 12 to the blob's variance along the motion and nothing
    across it: the hand at ~0.3 m/s over 30 ms (L = its travel in those 30 ms, from MuJoCo) against the
    same scene with an instantaneous shutter."""
    spread = {}
    for exposure in (0.0, 0.03):
        with PlanarArm(lens=CameraConfig(exposure_s=exposure, **CLEAN)) as arm:
            arm.reset(np.radians([50.0, 60.0]), stick=False)
            arm.hide_target()
            spec = marker_specs(arm.marker_colours())["hand"]
            q = arm.joint_angles()
            for _ in range(8):
                q = q + [0.1, 0.0]
                arm.move(q, 0.05)
            arm.move(q + [0.1, 0.0], 0.02)
            start = arm.true_positions()["hand"]
            arm.step(15)  # the exposure: the last 30 ms (15 physics steps) before the frame
            end = arm.true_positions()["hand"]
            travel = end - start  # over the last 30 ms (the exposure)
            px = np.linalg.norm(travel) / (arm.config.cam_view_width_m / arm.config.cam_width)
            direction = np.array([travel[0], -travel[1]]) / np.linalg.norm(travel)  # image v points down
            spread[exposure] = _blob_spread(arm.camera_frame(), spec, direction)
    added = spread[0.03][0] - spread[0.0][0]
    assert px > 3.0
    assert abs(added - px**2 / 12) < 0.35 * px**2 / 12, (added, px)
    assert abs(spread[0.03][1] - spread[0.0][1]) < 0.3 * spread[0.0][1]


def test_the_shutter_picks_more_subframes_the_faster_the_markers_move():
    """The number of sub-frames is the motion over the exposure in 2 px steps, clipped to the maximum."""
    shutter = Shutter(0.03, 0.002, 8, 0.00225, [0], [0.3])
    for k in range(15):
        shutter.note(0.002 * k, np.array([0.01 * k]), np.zeros((1, 3)))
    motion_px = 0.14 * 0.3 / 0.00225  # 0.14 rad at 0.3 m: 18.7 px
    assert np.isclose(shutter.motion_px(), motion_px)
    assert len(shutter.states(0.028)) == 8  # ceil(18.7 / 2) = 10, clipped to 8
    slow = Shutter(0.03, 0.002, 8, 0.00225, [0], [0.3])
    for k in range(15):
        slow.note(0.002 * k, np.array([0.001 * k]), np.zeros((1, 3)))
    assert slow.states(0.028) == []  # 1.9 px: one render
