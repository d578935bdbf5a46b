"""Tests of colour-marker tracking, the pixel -> body homography and the memory's visual signals."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from bodyschema.errors import InputError, SensorError
from bodyschema.perception.approach import approach_direction, distance_and_direction, nearest_on_bar
from bodyschema.perception.markers import (
    MarkerTracker,
    calibrate,
    find_marker,
    find_marker_axis,
    marker_spec,
    marker_specs,
)

GREEN = (0.0, 0.85, 0.0)
RED = (1.0, 0.0, 0.0)


def test_marker_not_visible_is_nan():
    """A frame without a marker's colour gives NaN, and a blob gives its centroid."""
    spec = marker_spec("target", GREEN)
    frame = np.full((24, 32, 3), 200, np.uint8)
    assert np.isnan(find_marker(frame, spec)).all()
    frame[4:8, 10:14] = (0, 217, 0)
    assert np.allclose(find_marker(frame, spec), (11.5, 5.5))
    with pytest.raises(InputError):
        find_marker(np.zeros((4, 4)), spec)


def test_red_hue_wraps_and_the_largest_blob_wins():
    """Red needs two hue bands; of two red blobs the larger one is the marker."""
    spec = marker_spec("hand", RED)
    assert len(spec.bands) == 2
    frame = np.zeros((40, 40, 3), np.uint8)
    frame[2:4, 2:4] = (255, 0, 0)  # 4 px
    frame[20:26, 30:36] = (250, 5, 10)  # 36 px, hue just below 180
    assert np.allclose(find_marker(frame, spec), (32.5, 22.5))


def _synthetic_frames(hmat_inv, xy, shape=(120, 160)):
    """One frame per body point: a 5x5 magenta blob where the inverse homography maps it."""
    frames = []
    for p in xy:
        u, v, w = hmat_inv @ np.array([p[0], p[1], 1.0])
        u, v = int(round(u / w)), int(round(v / w))
        f = np.zeros((*shape, 3), np.uint8)
        f[v - 2 : v + 3, u - 2 : u + 3] = (255, 0, 255)
        frames.append(f)
    return frames


def test_calibration_recovers_a_known_homography():
    """calibrate() fits the homography that made the frames; the tracker maps pixels back to metres."""
    to_body = np.array([[0.002, 0.0, -0.16], [0.0, -0.002, 0.24], [0.0, 0.0, 1.0]])
    # points that fall on whole pixels (2 mm a pixel), so the blobs' centroids are exact
    grid = np.array([(x, y) for y in np.linspace(0.04, 0.2, 5) for x in np.linspace(-0.12, 0.12, 5)])
    specs = marker_specs({"calibration": (1.0, 0.0, 1.0), "target": GREEN})
    cal = calibrate(_synthetic_frames(np.linalg.inv(to_body), grid), grid, specs["calibration"])
    assert cal.n_points == 25 and cal.max_error_m < 1e-6
    frame = np.zeros((120, 160, 3), np.uint8)
    frame[48:53, 78:83] = (0, 217, 0)  # pixel (80, 50)
    seen = MarkerTracker(cal, specs, names=("target",)).positions(frame)["target"]
    assert np.allclose(seen, to_body[:2, :2] @ [80, 50] + to_body[:2, 2], atol=1e-6)
    with pytest.raises(SensorError):
        calibrate([np.zeros((120, 160, 3), np.uint8)] * 4, grid[:4], specs["calibration"])


def test_tracker_needs_a_spec_for_every_name():
    """Tracking a marker whose colour the body did not give is refused."""
    cal = calibrate(
        _synthetic_frames(np.eye(3), [(10, 10), (100, 10), (10, 100), (100, 100)]),
        [(10, 10), (100, 10), (10, 100), (100, 100)],
        marker_spec("c", (1.0, 0.0, 1.0)),
    )
    with pytest.raises(InputError):
        MarkerTracker(cal, marker_specs({"hand": RED}), names=("hand", "target"))


def test_approach_direction_and_distance():
    """phi is the angle of the point -> target line from +x (Fig. 6), in [0, 360) deg; d its length."""
    target = np.array([0.0, 0.0])
    pts = np.array([[-0.1, 0.0], [0.0, -0.1], [0.1, 0.0], [0.0, 0.1], [np.nan, 0.0]])
    phi = approach_direction(pts, target)
    assert np.allclose(phi[:4], [0.0, 90.0, 180.0, 270.0]) and np.isnan(phi[4])
    d, phi_rad = distance_and_direction(pts, np.tile(target, (5, 1)))
    assert np.allclose(d[:4], 0.1) and np.allclose(phi_rad[:4], np.radians(phi[:4]))


def test_a_bar_marker_is_seen_with_its_extent_and_a_disc_as_a_point():
    """The blob's long axis gives a bar's half-length (sqrt(L^2 - W^2) / 2) along it; a disc, ~0."""
    spec = marker_spec("stick_tip", (0.0, 0.25, 1.0))
    frame = np.zeros((120, 160, 3), np.uint8)
    box = cv2.boxPoints(((80.0, 60.0), (50.0, 8.0), 30.0)).astype(np.int32)  # 50 x 8 px at 30 deg
    cv2.fillPoly(frame, [box], (0, 64, 255))
    centre, half = find_marker_axis(frame, spec)
    assert np.allclose(centre, (80, 60), atol=0.5)
    assert abs(np.linalg.norm(half) - np.sqrt(50**2 - 8**2) / 2) < 1.0
    assert abs(abs(np.degrees(np.arctan2(half[1], half[0])) % 180 - 30)) < 2.0
    disc = np.zeros_like(frame)
    cv2.circle(disc, (40, 40), 6, (0, 64, 255), -1)
    assert np.linalg.norm(find_marker_axis(disc, spec)[1]) < 1.0
    assert np.isnan(find_marker_axis(np.zeros_like(frame), spec)[1]).all()


def test_the_nearest_point_of_a_bar():
    """Beside the bar: the foot of the perpendicular; beyond an end: that end; a zero bar: its centre."""
    c = np.zeros((4, 2))
    half = np.array([[0.0, 0.025], [0.0, 0.025], [0.0, 0.0], [np.nan, np.nan]])
    q = np.array([[0.02, 0.01], [0.01, -0.05], [0.01, 0.05], [0.0, 0.0]])
    near = nearest_on_bar(c, half, q)
    assert np.allclose(near[:3], [[0.0, 0.01], [0.0, -0.025], [0.0, 0.0]]) and np.isnan(near[3]).all()
