"""The body-discovery pipeline on synthetic frames: eq. (6) through the appearance, and the finger wiggle."""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.perception.body_filter import BodyFilterConfig, mask_iou
from bodyschema.perception.motion import MotionConfig
from bodyschema.perception.own_body import BodyFilter, hand_from_wiggle

H, W = 120, 160
BG = (120, 85, 55)
ARM = (235, 235, 240)  # the robot's white arm
OTHER = (230, 170, 140)  # an independent mover, skin-coloured


def _frame(disks: list[tuple[float, float, tuple[int, int, int], int]]) -> np.ndarray:
    img = np.full((H, W, 3), BG, np.uint8)
    for x, y, col, r in disks:
        cv2.circle(img, (int(round(x)), int(round(y))), r, col, -1)
    return img


def _babble(n: int = 300) -> BodyFilter:
    """An arm blob that moves only while the joints move; another blob that moves on its own."""
    bf = BodyFilter((H, W), MotionConfig(), BodyFilterConfig(), np.random.default_rng(1))
    body_x = 40.0
    for k in range(n):
        arm_moving = k % 20 < 6  # the arm moves 6 frames, rests 14
        if arm_moving:
            body_x = 40 + 15 * np.sin(k / 3.0)
        other_y = 40 + 20 * np.sin(k / 2.3)
        frame = _frame([(body_x, 80, ARM, 8), (125, other_y, OTHER, 8)])
        bf.observe(frame, 1.0 if arm_moving else 0.0, learn=k >= 20)
    return bf


def test_first_frame_is_not_compared():
    """The first frame only starts the stream: no motion, no change of I_vp."""
    bf = BodyFilter((H, W), MotionConfig(), BodyFilterConfig(), np.random.default_rng(0))
    assert bf.observe(_frame([(40, 80, ARM, 8)]), 1.0) is False
    assert np.all(bf.correlation.image == 128.0) and not bf.appearance.trained
    assert bf.observe(_frame([(46, 80, ARM, 8)]), 1.0) is True


def test_appearance_finds_the_body_and_not_the_independent_mover():
    """After babbling, the appearance alone finds the arm (IoU > 0.8) and not the other mover."""
    bf = _babble()
    test = _frame([(50, 80, ARM, 8), (125, 50, OTHER, 8)])
    mask = bf.appearance.segment(test)
    truth = np.zeros((H, W), np.uint8)
    cv2.circle(truth, (50, 80), 8, 1, -1)
    assert mask_iou(mask, truth.astype(bool)) > 0.8
    assert not mask[40:60, 115:135].any()
    own = bf.own_mask(test)
    assert own[80, 50] and not own[50, 125]


def test_correlation_pauses_when_asked():
    """correlate=False leaves I_vp as it was (the arm's map pauses while only the fingers move)."""
    bf = _babble(60)
    before = bf.correlation.image.copy()
    bf.observe(_frame([(70, 80, ARM, 8)]), 1.0, correlate=False)
    np.testing.assert_array_equal(bf.correlation.image, before)
    snap = bf.snapshot()
    assert set(snap) == {"motion", "correlation", "extracted", "other"}


def test_hand_is_what_moved_when_the_fingers_moved():
    """The wiggle's motion inside the own body is the hand; motion elsewhere is ignored."""
    arm = [(40, 100, ARM, 9), (60, 80, ARM, 9), (80, 60, ARM, 9)]
    before = _frame([*arm, (92, 50, ARM, 5), (140, 20, OTHER, 6)])
    after = _frame([*arm, (88, 54, ARM, 5), (140, 30, OTHER, 6)])  # fingers closed; the other moved too
    own = np.zeros((H, W), np.uint8)
    for x, y, _, r in [*arm, (92, 50, ARM, 6)]:
        cv2.circle(own, (x, y), r, 1, -1)
    hp = hand_from_wiggle(before, after, own.astype(bool), np.random.default_rng(0), MotionConfig(), 2)
    assert hp is not None and np.linalg.norm(hp - (90, 52)) < 6
    assert (
        hand_from_wiggle(before, before, own.astype(bool), np.random.default_rng(0), MotionConfig(), 2)
        is None
    )
