"""Perception of the action-mirroring experiment on synthetic frames and streams (no simulator)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from bodyschema.errors import InputError
from bodyschema.perception.action_features import (
    features,
    near_side,
    normalise,
    observation_window,
    side_points,
    to_pixels,
    touch_profile,
    vision_code,
)
from bodyschema.perception.action_observer import ActionObserver, Observation
from bodyschema.perception.body_filter import BodyAppearance, CorrelationMap, hand_point, mask_iou
from bodyschema.perception.motion import MotionConfig, MotionImage, flicker_image, merge_disks, segment_motion
from bodyschema.perception.objects import ObjectMemory, cue_channels

H, W = 120, 160


def _scene(disks: list[tuple[float, float, tuple[int, int, int]]], r: int = 8) -> np.ndarray:
    img = np.full((H, W, 3), (120, 85, 55), np.uint8)
    for x, y, col in disks:
        cv2.circle(img, (int(round(x)), int(round(y))), r, col, -1)
    return img


def test_flicker_is_absolute_difference():
    """Eq. (1): the flicker image is |I_m(t) - I_m(t - tau)| and zero for identical frames."""
    a = _scene([(40, 40, (250, 250, 250))])
    assert flicker_image(a, a).max() == 0
    b = _scene([(60, 40, (250, 250, 250))])
    f = flicker_image(b, a)
    assert f[40, 40] > 50 and f[40, 60] > 50 and f[100, 140] == 0


def test_two_moving_disks_give_two_centres():
    """Disk merging, eqs. (2)-(3): two separate movers give two segment centres, one at each mover."""
    prev = _scene([(30, 30, (230, 230, 230)), (120, 90, (230, 230, 230))])
    cur = _scene([(36, 30, (230, 230, 230)), (120, 96, (230, 230, 230))])
    seg = segment_motion(cur, prev, np.random.default_rng(0), MotionConfig(n_samples=150))
    assert seg.count == 2
    c = seg.centres[np.argsort(seg.centres[:, 0])]
    assert np.linalg.norm(c[0] - (33, 30)) < 6 and np.linalg.norm(c[1] - (120, 93)) < 6


def test_merge_disks_merges_only_intersecting():
    """Eq. (3): disks merge when their centres are closer than the sum of the radii, not otherwise."""
    pts = np.array([[0.0, 0.0], [5.0, 0.0], [100.0, 0.0]])
    centres, radii, labels = merge_disks(pts, r0=3.0)
    assert len(centres) == 2 and labels[0] == labels[1] != labels[2]
    np.testing.assert_allclose(centres[labels[0]], [2.5, 0.0])


def test_no_motion_gives_no_segments():
    """A still scene has no moving segments and the motion image stays dark."""
    a = _scene([(40, 40, (250, 250, 250))])
    seg = segment_motion(a, a, np.random.default_rng(0))
    assert seg.count == 0
    iv = MotionImage((H, W))
    assert iv.update(seg, np.random.default_rng(0)).max() == 0


def test_body_filter_marks_what_moves_with_the_joints():
    """Eq. (6): a blob that moves only while the joints move is marked body; an independent mover is not."""
    rng = np.random.default_rng(1)
    cmap = CorrelationMap((H, W))
    iv = MotionImage((H, W))
    app = BodyAppearance()
    body_x, other_y = 40.0, 40.0
    prev = None
    for k in range(300):
        arm_moving = k % 20 < 6  # the arm moves 6 frames, rests 14 (longer than the after-image)
        if arm_moving:
            body_x = 40 + 15 * np.sin(k / 3.0)
        other_y = 40 + 20 * np.sin(k / 2.3)  # moves all the time, on its own
        frame = _scene([(body_x, 80, (235, 235, 240)), (125, other_y, (230, 170, 140))])
        if prev is not None:
            seg = segment_motion(frame, prev, rng)
            img = iv.update(seg, rng)
            cmap.update(img, 1.0 if arm_moving else 0.0)
            if arm_moving:
                app.add(frame, cmap.body_region() & (seg.flicker > 18))
        prev = frame
    corr = cmap.total / np.maximum(cmap.seen, 1)
    assert corr[80, 40] > 0.6
    assert corr[40, 125] < 0.3
    mask = app.segment(_scene([(50, 80, (235, 235, 240)), (125, 50, (230, 170, 140))]))
    truth = np.zeros((H, W), bool)
    cv2.circle(truth.view(np.uint8), (50, 80), 8, 1, -1)
    assert mask_iou(mask, truth) > 0.8


def test_hand_point_is_distal_end_of_the_arm():
    """The hand is found at the far end of an arm-shaped mask, along the arm, from its root."""
    m = np.zeros((H, W), np.uint8)
    cv2.line(m, (20, 115), (60, 40), 1, 7)
    cv2.line(m, (60, 40), (100, 70), 1, 6)  # a folded elbow: the elbow is farther from the root in y
    p = hand_point(m.astype(bool))
    assert np.linalg.norm(p - (98, 69)) < 8


def test_object_memory_finds_objects_and_rejects_absent():
    """Binary search with channel matching finds a memorised red disk and green square; absent: None."""
    img = np.full((H, W, 3), (120, 85, 55), np.uint8)
    cv2.circle(img, (110, 30), 7, (200, 25, 25), -1)
    cv2.rectangle(img, (20, 70), (33, 83), (25, 165, 45), -1)
    ch = cue_channels(img)
    mem = ObjectMemory()
    rng = np.random.default_rng(0)
    ys, xs = np.nonzero((np.indices((H, W))[0] - 30) ** 2 + (np.indices((H, W))[1] - 110) ** 2 <= 64)
    mem.memorise("ball", ch.cues_at(np.stack([xs, ys], 1))[None], (16, 16), rng)
    ys, xs = np.mgrid[70:84, 20:34]
    mem.memorise("box", ch.cues_at(np.stack([xs.ravel(), ys.ravel()], 1))[None], (15, 15), rng)
    ball, box = mem.locate(ch, "ball"), mem.locate(ch, "box")
    assert ball is not None and np.linalg.norm(ball.position - (110, 30)) < 2
    assert box is not None and np.linalg.norm(box.position - (26.5, 76.5)) < 2
    empty = np.full((H, W, 3), (120, 85, 55), np.uint8)
    assert mem.locate(empty, "ball") is None


def _profile(de, dn, df, side="bottom"):
    t = np.linspace(0, 4, len(de))
    xt = np.stack([np.zeros(len(de)), np.ones(len(de)) - np.asarray(dn)], 1)  # on the near axis
    xe = xt + np.stack([np.asarray(de), np.zeros(len(de))], 1)
    prof = features(t, xt, xe, side)
    np.testing.assert_allclose(prof.d_e, de, atol=1e-9)
    np.testing.assert_allclose(prof.d_n, dn, atol=1e-9)
    return prof


def test_vision_code_of_table_iii():
    """Table III: initial/final 10% averaged and thresholded at 0.5 (d_e) and 0.85 (d_n, d_f)."""
    n = 50
    ramp = np.linspace(0, 1, n)
    hold = _profile(0.8 - 0.75 * np.clip(ramp * 3, 0, 1), np.full(n, 1.0), 2 - np.full(n, 1.0))
    np.testing.assert_array_equal(vision_code(hold), [[1, 1, 1], [0, 1, 1]])
    take_dn = 1.0 - 0.4 * np.clip(ramp * 2 - 0.5, 0, 1)
    take = _profile(0.8 - 0.7 * np.sin(np.pi * ramp), take_dn, 2 - take_dn)
    np.testing.assert_array_equal(vision_code(take), [[1, 1, 1], [1, 0, 1]])
    np.testing.assert_array_equal(vision_code(hold, effector_threshold=0.9)[0], [0, 1, 1])


def test_normalisation_and_sides():
    """Image centre -> origin, corner -> distance 1; near/far points lie opposite at the corner distance."""
    c = normalise(np.array([[W / 2, H / 2], [W, H]]), (H, W))
    np.testing.assert_allclose(c[0], [0, 0])
    assert abs(np.linalg.norm(c[1]) - 1.0) < 1e-9
    n, f = side_points("top")
    np.testing.assert_allclose(n, -f)
    mask = np.zeros((H, W), bool)
    mask[:30, 60:70] = True
    assert near_side(mask) == "top"
    with pytest.raises(InputError):
        side_points("upwards")


def test_observation_window_and_nothing_moving():
    """An action starts when d_e falls below the start distance and ends after stillness; no motion: None."""
    de = np.r_[np.full(5, 1.5), np.linspace(0.8, 0.1, 10), np.full(20, 0.1)]
    act = np.r_[np.zeros(5, bool), np.ones(15, bool), np.zeros(15, bool)]
    assert observation_window(de, act, 0.9, 5) == (5, 25)
    assert observation_window(de, np.zeros(len(de), bool), 0.9, 5) is None


def test_touch_profile_sums_taxels():
    """Eq. (12): T_i is the sum of the taxels of finger i."""
    t = np.arange(12, dtype=float).reshape(2, 2, 3)
    np.testing.assert_allclose(touch_profile(t), [[3, 12], [21, 30]])


def test_still_demonstration_is_not_recognised():
    """A demonstration in which nothing moves gives no vision code (a defined 'not recognised'), no crash."""
    img = _scene([(110, 30, (200, 25, 25)), (40, 100, (235, 235, 240))])
    ch = cue_channels(img)
    mem = ObjectMemory()
    ys, xs = np.mgrid[24:37, 104:117]
    mem.memorise(
        "ball", ch.cues_at(np.stack([xs.ravel(), ys.ravel()], 1))[None], (16, 16), np.random.default_rng(0)
    )
    app = BodyAppearance()
    body = np.zeros((H, W), bool)
    cv2.circle(body.view(np.uint8), (40, 100), 8, 1, -1)
    app.add(img, body)
    obs = ActionObserver(mem, app, (H, W), np.random.default_rng(0))
    obs.begin("ball", "other")
    for k in range(20):
        obs.add(img, 0.1 * k)
    o = obs.finish()
    assert o.code is None and o.reason
    with pytest.raises(InputError):
        obs.begin("ball", "someone")


def test_to_pixels_inverts_normalise():
    """Normalised image coordinates map back to the pixels they came from."""
    pts = np.array([[0.0, 0.0], [W, H], [37.5, 101.0]])
    np.testing.assert_allclose(to_pixels(normalise(pts, (H, W)), (H, W)), pts, atol=1e-12)


def test_target_moved_only_within_the_action_window():
    """A seen effect: the target track left its first position by more than min_px inside the window."""
    t = np.arange(10) * 0.1
    xt = np.tile([50.0, 50.0], (10, 1))
    xt[7:, 0] += 10.0  # it moved 10 px, at sample 7
    xt[3] = np.nan  # not found in one frame
    code = np.zeros((2, 3), np.uint8)
    moved = Observation(code, None, "", "top", t, xt, xt.copy(), (0, 10))
    assert moved.target_moved(6.0) and not moved.target_moved(12.0)
    assert not Observation(code, None, "", "top", t, xt, xt.copy(), (0, 7)).target_moved(6.0)
    assert not Observation(None, None, "x", "top", t, xt, xt.copy(), None).target_moved(6.0)
