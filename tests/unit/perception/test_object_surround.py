"""The object search leaves out a match that is part of something larger of the object's colour."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from bodyschema.perception.objects import CueConfig, ObjectMemory, cue_channels

H, W = 120, 160
TABLE = (120, 85, 55)
RED = (200, 25, 25)


def _memory(surround: float) -> ObjectMemory:
    """A memory of a red ball of radius 4 px in an 11 x 10 window (the run's ball window at 160x120)."""
    img = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(img, (80, 62), 4, RED, -1)
    ch = cue_channels(img)
    mem = ObjectMemory(CueConfig(surround=surround))
    ys, xs = np.mgrid[57:67, 75:86]  # the object's window: the ball and the table round it
    mem.memorise(
        "ball", ch.cues_at(np.stack([xs.ravel(), ys.ravel()], 1))[None], (11, 10), np.random.default_rng(0)
    )
    return mem


def _gloved_scene() -> np.ndarray:
    """The ball near the centre and two red-gloved hands resting at the top of the view (as the
    robot's camera sees a person in red gloves, development seed 1)."""
    img = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(img, (80, 62), 4, RED, -1)
    cv2.ellipse(img, (40, 5), (18, 6), 0, 0, 360, RED, -1)
    cv2.ellipse(img, (115, 5), (18, 6), 0, 0, 360, RED, -1)
    return img


def test_a_glove_of_the_balls_colour_is_not_the_ball():
    ball = _memory(1.0).locate(_gloved_scene(), "ball")
    assert ball is not None and np.linalg.norm(ball.position - (80, 62)) < 2
    glove = _memory(0.0).locate(_gloved_scene(), "ball")  # the test off: the search goes to a glove
    assert glove is not None and glove.position[1] < 15


def test_the_ball_alone_is_found_where_it_is_and_a_glove_alone_is_not_the_ball():
    img = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(img, (50, 90), 4, RED, -1)
    ball = _memory(1.0).locate(img, "ball")
    assert ball is not None and ball.position == pytest.approx((50, 90), abs=1.5)
    gloves = np.full((H, W, 3), TABLE, np.uint8)
    cv2.ellipse(gloves, (40, 5), (18, 6), 0, 0, 360, RED, -1)
    assert _memory(1.0).locate(gloves, "ball") is None


@pytest.mark.parametrize("reference", ["seen", "template"])
def test_a_ball_memorised_with_a_diluted_colour_share_is_still_the_ball(reference):
    """A poke's voted cues may hold far less of the ball's colour than the ball shows (the table it
    uncovered as it moved): 19 % red in an 11 x 9 window (18.5 px) against the ball's 50 px. The
    'seen' reference counts the colour the found ball has in its own window, so the lone ball is
    still found; the memorised share ('template') takes the ball for part of something larger."""
    img = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(img, (80, 62), 4, RED, -1)
    ch = cue_channels(img)
    ys, xs = np.mgrid[45:79, 63:98]  # the ball and much table round it: about 5 % red
    cues = ch.cues_at(np.stack([xs.ravel(), ys.ravel()], 1))
    ys2, xs2 = np.mgrid[57:67, 75:86]
    ball = ch.cues_at(np.stack([xs2.ravel(), ys2.ravel()], 1))
    hist = 0.3 * ball + 0.7 * cues  # a share of red near the traced 0.19
    mem = ObjectMemory(CueConfig(surround_reference=reference))
    mem.memorise("ball", hist[None], (11, 9), np.random.default_rng(0))
    t = mem.template("ball")
    red = int(np.argmax(mem._weights(t, ch)[:4]))
    assert t.hist[red] * t.area < 0.5 * ch.counts(0, 0, W, H)[red]  # the diluted share, as traced
    scene = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(scene, (50, 90), 4, RED, -1)
    found = mem.locate(scene, "ball")
    if reference == "seen":
        assert found is not None and found.position == pytest.approx((50, 90), abs=1.5)
    else:
        assert found is None
