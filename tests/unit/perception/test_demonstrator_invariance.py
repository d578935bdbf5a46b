"""Perception that does not depend on where a demonstrator's hand rests or how far its motion trails."""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.perception.action_features import FeatureProfile, reach_scale, vision_code
from bodyschema.perception.body_filter import hand_point

H, W = 120, 160


def _prof(d_e: np.ndarray) -> FeatureProfile:
    n = len(d_e)
    one = np.ones(n)
    return FeatureProfile(np.linspace(0, 3, n), np.asarray(d_e, float), one, one, 0 * one, 0 * one, "top")


def test_reach_scaled_code_is_invariant_to_how_far_the_hand_came_from():
    """With effector_scale=reach, d_e and c * d_e give one code for every c inside the scale's range."""
    n = 40
    s = np.linspace(0, 1, n)
    hold = 1.0 - 0.95 * np.clip(3 * s, 0, 1)  # approach, then in hand
    place = 0.05 + 0.95 * np.clip(3 * s - 2, 0, 1)  # in hand, then withdrawn
    take = 1.0 - 0.9 * np.sin(np.pi * s)  # far, close, far
    for d in (hold, place, take):
        ref = vision_code(_prof(d), effector_scale="reach")[:, 0]
        assert ref.tolist() == vision_code(_prof(d))[:, 0].tolist()  # scale 1: the paper's threshold
        for c in (0.45, 0.6, 0.8):
            assert vision_code(_prof(c * d), effector_scale="reach")[:, 0].tolist() == ref.tolist()
    # a hand resting 0.45 away: the fixed threshold sees no approach, the scaled one does
    assert vision_code(_prof(0.45 * hold))[:, 0].tolist() == [0, 0]
    assert vision_code(_prof(0.45 * hold), effector_scale="reach")[:, 0].tolist() == [1, 0]
    assert reach_scale(np.full(5, 0.1)) == 0.4 and reach_scale(np.full(5, 1.7)) == 1.0  # clipped


def test_the_hand_of_a_motion_trail_is_where_it_moves_now():
    """On an arm-shaped trail from the top border, the hand is the distal end of the pixels moving now."""
    trail = np.zeros((H, W), np.uint8)
    cv2.line(trail, (80, 0), (80, 90), 1, 9)  # the area the arm swept on its way to y = 90
    mask = trail.astype(bool)
    assert abs(hand_point(mask, root="border")[1] - 88) < 6  # the whole trail: its far end
    ys, xs = np.nonzero(mask[:45])  # withdrawn: only the upper half moves now
    moving = np.stack([xs, ys], axis=1).astype(float)
    p = hand_point(mask, root="border", moving=moving)
    assert abs(p[1] - 42) < 6 and abs(p[0] - 80) < 3
    few = moving[:3]  # too few moving pixels on the arm: the whole arm decides
    assert abs(hand_point(mask, root="border", moving=few)[1] - 88) < 6
    off = np.array([[10.0, 100.0]] * 20)  # moving pixels off the arm are ignored
    assert abs(hand_point(mask, root="border", moving=off)[1] - 88) < 6
