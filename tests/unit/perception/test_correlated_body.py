"""The own body by visuo-proprioceptive correlation, not colour: a still white object and a moving
white glove are not the body (issue 10)."""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.perception.body_filter import BodyFilterConfig, mask_iou
from bodyschema.perception.motion import MotionConfig
from bodyschema.perception.own_body import BodyFilter, CorrelatedBody

H, W = 120, 160
BG = (120, 85, 55)
WHITE = (235, 235, 240)  # the robot's white: its arm, a mug and a glove alike


def _frame(disks: list[tuple[float, float, int]]) -> np.ndarray:
    img = np.full((H, W, 3), BG, np.uint8)
    for x, y, r in disks:
        cv2.circle(img, (int(round(x)), int(round(y))), r, WHITE, -1)
    return img


def _babble(n: int = 300) -> BodyFilter:
    """The arm moves only with the joints; a white mug stands still; a white glove moves on its own."""
    bf = BodyFilter((H, W), MotionConfig(), BodyFilterConfig(), np.random.default_rng(3))
    arm_x = 40.0
    for k in range(n):
        arm_moving = k % 20 < 6
        if arm_moving:
            arm_x = 40 + 15 * np.sin(k / 3.0)
        glove_y = 40 + 20 * np.sin(k / 2.3) if not arm_moving else 40 + 20 * np.sin((k - 1) / 2.3)
        frame = _frame([(arm_x, 85, 8), (125, glove_y, 8), (100, 100, 7)])
        bf.observe(frame, 1.0 if arm_moving else 0.0, learn=k >= 20)
    return bf


def test_colour_alone_takes_every_white_thing_for_the_body():
    bf = _babble()
    test = _frame([(50, 85, 8), (125, 45, 8), (100, 100, 7)])
    mask = bf.appearance.segment(test)
    assert mask[85, 50] and mask[100, 100] and mask[45, 125]  # the control: colour cannot tell them apart


def test_correlation_keeps_the_moving_arm_and_drops_a_still_mug_and_a_moving_glove():
    bf = _babble()
    body = CorrelatedBody(bf.appearance, bf.correlation)
    assert body.trained
    test = _frame([(50, 85, 8), (125, 45, 8), (100, 100, 7)])
    mask = body.segment(test)
    truth = np.zeros((H, W), np.uint8)
    cv2.circle(truth, (50, 85), 8, 1, -1)
    assert mask_iou(mask, truth.astype(bool)) > 0.8
    assert not mask[93:108, 93:108].any()  # the still mug
    assert not mask[35:55, 115:135].any()  # the glove
