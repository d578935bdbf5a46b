"""The salient blob and the cue votes of a pushed object (synthetic frames)."""

from __future__ import annotations

import cv2
import numpy as np

from bodyschema.perception.body_filter import BodyAppearance
from bodyschema.perception.motion import MotionConfig
from bodyschema.perception.objects import CueConfig, cue_channels
from bodyschema.perception.salience import PokedObject, SalienceConfig, salient_blob

H, W = 120, 160
BG = (60, 50, 40)  # dark, so that the red blob flickers against it
RED = (200, 25, 25)
GREEN = (25, 165, 45)
WHITE = (235, 235, 240)


def _frame(red=(100, 60), green=(30, 20), arm=(40, 100)) -> np.ndarray:
    img = np.full((H, W, 3), BG, np.uint8)
    cv2.circle(img, red, 7, RED, -1)
    cv2.rectangle(img, (green[0] - 6, green[1] - 6), (green[0] + 6, green[1] + 6), GREEN, -1)
    cv2.circle(img, arm, 9, WHITE, -1)
    return img


def _appearance() -> BodyAppearance:
    app = BodyAppearance()
    img = _frame()
    body = np.zeros((H, W), np.uint8)
    cv2.circle(body, (40, 100), 9, 1, -1)
    app.add(img, body.astype(bool))
    return app


def test_blob_nearest_the_centre_or_a_reference():
    """The coloured blob nearest the view's centre is salient; with a reference point, the nearest to it."""
    img = _frame()
    ch = cue_channels(img)
    no_body = np.zeros((H, W), bool)
    centre, (w, h) = salient_blob(ch, no_body, 20)
    assert np.linalg.norm(centre - (100, 60)) < 1.5 and 14 <= w <= 18 and 14 <= h <= 18
    near, _ = salient_blob(ch, no_body, 20, near=np.array([30.0, 20.0]))
    assert np.linalg.norm(near - (30, 20)) < 1.5
    assert salient_blob(ch, no_body, 500) is None  # every blob smaller than the minimum area


def test_grey_and_body_pixels_are_not_salient():
    """A scene with only the white arm and grey background has no salient blob."""
    img = np.full((H, W, 3), BG, np.uint8)
    cv2.circle(img, (80, 60), 9, WHITE, -1)
    body = np.zeros((H, W), np.uint8)
    cv2.circle(body, (80, 60), 10, 1, -1)
    assert salient_blob(cue_channels(img), body.astype(bool), 20) is None


def test_pushed_blob_votes_its_colour():
    """Following the pushed red blob votes histograms of its flicker points: red and background grey only."""
    app = _appearance()
    start = _frame()
    poked = PokedObject(
        np.array([100.0, 60.0]),
        start,
        app,
        CueConfig(),
        MotionConfig(),
        SalienceConfig(min_area=20),
        np.random.default_rng(0),
    )
    hists = [poked.add(_frame(red=(100 - 3 * k, 60))) for k in range(1, 6)]
    got = [h for h in hists if h is not None]
    assert len(got) >= 3
    for h in got:
        assert h[1] >= 0.3 and h[2] == h[3] == 0  # c_2 (red) present; c_3, c_4 (green, blue) absent
        assert abs(h[:4].sum() - 1.0) < 1e-9
    assert np.linalg.norm(poked.centre - (85, 60)) < 2


def test_still_or_jumping_blob_votes_nothing():
    """No vote while the blob is still, nor when the nearest blob is farther than max_jump (another blob)."""
    app = _appearance()
    poked = PokedObject(
        np.array([100.0, 60.0]),
        _frame(),
        app,
        CueConfig(),
        MotionConfig(),
        SalienceConfig(min_area=20, max_jump=10.0),
        np.random.default_rng(0),
    )
    assert poked.add(_frame()) is None
    assert poked.add(_frame(red=(60, 60), green=(150, 110))) is None
    assert np.linalg.norm(poked.centre - (100, 60)) < 1.5
