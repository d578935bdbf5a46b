"""Segmenting a continuous stream: onsets and ends found from the features, distractors dropped."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from bodyschema.errors import InputError
from bodyschema.experiments.action_mirroring.config import ActionMirroringConfig, at_camera_scale
from bodyschema.perception.action_features import stream_windows
from bodyschema.perception.action_observer import ActionObserver, Observation, ObserverConfig
from bodyschema.perception.body_filter import BodyAppearance
from bodyschema.perception.objects import ObjectMemory, cue_channels

H, W = 120, 160
TABLE = (120, 85, 55)
SKIN = (230, 175, 140)
RED = (200, 25, 25)


def test_stream_windows_split_at_stillness_and_skip_far_motion():
    """Two actions separated by a pause give two windows; motion far from the target gives none."""
    n = 100
    de = np.full(n, 1.5)
    act = np.zeros(n, bool)
    act[5:15] = True  # a distractor far from the target (d_e 1.5): no onset
    de[30:45], act[30:45] = 0.3, True  # first action
    de[45:60] = 0.3  # the hand rests near the target, still: the first action ends
    de[60:75], act[60:75] = 0.2, True  # second action, after the pause
    w = stream_windows(de, act, 0.9, 8)
    assert [a for a, _ in w] == [30, 60]
    assert w[0][1] == 45 + 8 and w[1][1] == 75 + 8
    assert stream_windows(de, np.zeros(n, bool), 0.9, 8) == []
    with pytest.raises(InputError):
        stream_windows(de, act[:-1], 0.9, 8)


def _frame(ball: tuple[float, float], hand: tuple[float, float] | None) -> np.ndarray:
    img = np.full((H, W, 3), TABLE, np.uint8)
    cv2.circle(img, (int(round(ball[0])), int(round(ball[1]))), 7, RED, -1)
    if hand is not None:  # an arm entering from the top border, its hand at ``hand``
        x, y = int(round(hand[0])), int(round(hand[1]))
        cv2.line(img, (x, 0), (x, y), SKIN, 9)
        cv2.circle(img, (x, y), 7, SKIN, -1)
    return img


def _script() -> list[tuple[tuple[float, float], tuple[float, float] | None]]:
    """(ball, hand) per frame: idle, a pass over the table, idle, a push, idle, another push, idle."""
    ball = np.array([80.0, 80.0])
    out: list[tuple[tuple[float, float], tuple[float, float] | None]] = []
    rest = np.array([80.0, 12.0])
    out += [(tuple(ball), tuple(rest))] * 15
    for x in np.linspace(20, 140, 14):  # the pass: across, above the ball, never touching it
        out.append((tuple(ball), (float(x), 45.0)))
    out += [(tuple(ball), tuple(rest))] * 15
    for _ in range(2):  # push the ball up (towards the demonstrator) and go back
        for y in np.linspace(12, 68, 8):
            out.append((tuple(ball), (80.0, float(y))))
        for _ in range(8):
            ball = ball + [0.0, -2.5]
            out.append((tuple(ball), (80.0, float(ball[1] - 12))))
        for y in np.linspace(ball[1] - 12, 12, 6):
            out.append((tuple(ball), (80.0, float(y))))
        out += [(tuple(ball), tuple(rest))] * 16
    return out


def _observer(params: ObserverConfig | None = None) -> ActionObserver:
    """An observer of the ball on the synthetic table (own body out of view)."""
    img = _frame((80, 80), None)
    ch = cue_channels(img)
    mem = ObjectMemory()
    ys, xs = np.mgrid[74:87, 74:87]
    mem.memorise(
        "ball", ch.cues_at(np.stack([xs.ravel(), ys.ravel()], 1))[None], (16, 16), np.random.default_rng(0)
    )
    app = BodyAppearance()  # the own body: a white disk, out of this stream's frames
    own = img.copy()
    cv2.circle(own, (12, 108), 8, (235, 235, 240), -1)
    body = np.zeros((H, W), bool)
    cv2.circle(body.view(np.uint8), (12, 108), 8, 1, -1)
    app.add(own, body)
    return ActionObserver(mem, app, (H, W), np.random.default_rng(1), params=params or ObserverConfig())


def test_observer_segments_a_stream_with_pauses_and_a_pass():
    """Of a synthetic stream the windows whose target moved are the two pushes; the pass moves nothing."""
    obs = _observer()
    obs.begin("ball", "other")
    frames = _script()
    for k, (ball, hand) in enumerate(frames):
        obs.add(_frame(ball, hand), 0.1 * k)
    seen = obs.finish_stream()
    acted = [o for o in seen if o.target_moved(6.0)]
    assert len(acted) == 2
    starts = [o.t[o.window[0]] for o in acted]
    assert 4.3 <= starts[0] <= 5.2 and 8.0 <= starts[1] <= 8.9, starts
    assert all(o.code is not None for o in acted)


def test_target_changed_by_hiding_moving_or_reappearing_but_not_by_a_pass():
    """A window changed the target when it moved, vanished into the hand or reappeared; a pass did not."""
    t = np.arange(12) * 0.1
    code = np.zeros((2, 3), np.uint8)
    still = np.tile([50.0, 50.0], (12, 1))
    passed = still.copy()
    passed[5:8] = np.nan  # occluded by a passing hand, found again where it was
    taken = still.copy()
    taken[6:] = np.nan  # taken into the hand: hidden at the end
    placed = still.copy()
    placed[:8] = np.nan  # in the hand at the start, set down
    shifted = still.copy()
    shifted[7:] = [60.0, 50.0]
    shifted[4:7] = np.nan  # hidden while it was carried: never seen moving
    cases = {"pass": passed, "taken": taken, "placed": placed, "shifted": shifted}
    seen = {
        k: Observation(code, None, "", "top", t, x, x.copy(), (2, 12)).target_changed(6.0)
        for k, x in cases.items()
    }
    assert seen == {"pass": False, "taken": True, "placed": True, "shifted": True}
    assert not Observation(code, None, "", "top", t, still, still.copy(), (2, 12)).target_changed(6.0)


SHADOW = (9, 11)  # offset of the arm's shadow on the table [px]: down and right, away from its root


def _lit_frame(ball: tuple[float, float], hand: tuple[float, float]) -> np.ndarray:
    """``_frame`` with the arm's shadow on the table (the table darkened to 0.5, its colour kept)."""
    img = _frame(ball, None)
    shade = np.zeros((H, W), np.uint8)
    x, y = int(round(hand[0])) + SHADOW[0], int(round(hand[1])) + SHADOW[1]
    cv2.line(shade, (x, 0), (x, y), 1, 9)
    cv2.circle(shade, (x, y), 7, 1, -1)
    table = np.all(img == TABLE, axis=2) & (shade > 0)
    img[table] = (np.asarray(TABLE) * 0.5).astype(np.uint8)
    hx, hy = int(round(hand[0])), int(round(hand[1]))
    cv2.line(img, (hx, 0), (hx, hy), SKIN, 9)
    cv2.circle(img, (hx, hy), 7, SKIN, -1)
    return img


@pytest.mark.parametrize("mode", ["foreground", "flicker"])
def test_the_other_hand_is_found_off_its_shadow_and_off_the_place_it_left(mode: str):
    """The other's hand, moving over the table with its shadow beside it, is placed on the hand by
    the foreground pixels (the shadow and the place the hand left dropped), on the shadow or behind
    the hand by every flicker pixel."""
    obs = _observer(ObserverConfig(effector_motion=mode))
    obs.begin("ball", "other")
    ball = (80.0, 100.0)
    path = [(60.0, 12.0)] * 6 + [(60.0 + 0.5 * float(y), float(y)) for y in np.linspace(12, 80, 8)]
    path += [(100.0, 80.0)] * 6 + [
        (60.0 + (float(y) - 12.0) * 40.0 / 68.0, float(y)) for y in np.linspace(80, 12, 4)
    ]
    errors = []
    for k, hand in enumerate(path):
        obs.add(_lit_frame(ball, hand), 0.1 * k)
        if k > 6 and np.all(np.isfinite(obs.last_effector)) and hand != path[k - 1]:
            errors.append(float(np.linalg.norm(obs.last_effector - hand)))
    err = float(np.mean(errors))
    if mode == "foreground":
        assert len(errors) >= 9 and err <= 6.0, errors
    else:
        assert err >= 9.0, errors


@pytest.mark.parametrize("activity", ["at_target", "anywhere"])
def test_a_window_ends_while_the_other_hand_fidgets_far_from_the_target(activity: str):
    """After a push, a hand fidgeting in a corner farther than start_distance from the ball does not
    keep the push's window open (``at_target``); with motion anywhere (``anywhere``) it runs on."""
    obs = _observer(ObserverConfig(stream_activity=activity))
    obs.begin("ball", "other")
    ball = np.array([120.0, 90.0])
    frames: list[tuple[tuple[float, float], tuple[float, float] | None]] = [(tuple(ball), (120.0, 12.0))] * 8
    for y in np.linspace(12, 78, 8):
        frames.append((tuple(ball), (120.0, float(y))))
    for _ in range(8):
        ball = ball + [0.0, -2.5]
        frames.append((tuple(ball), (120.0, float(ball[1] - 12))))
    for k in range(30):  # the hand goes to the far top-left corner and fidgets there
        frames.append((tuple(ball), (10.0 + 4.0 * (k % 2), 14.0 + 3.0 * (k % 3))))
    for k, (b, hand) in enumerate(frames):
        obs.add(_frame(b, hand), 0.1 * k)
    acted = [o for o in obs.finish_stream() if o.target_moved(6.0)]
    assert len(acted) == 1
    end = acted[0].window[1]
    if activity == "at_target":
        assert end <= 24 + 12, end  # the push ends at frame 24; eight still frames and a few more
    else:
        assert end >= len(frames) - 2, end


@pytest.mark.parametrize("hidden", ["in_hand", "stays"])
def test_a_target_taken_into_the_hand_goes_where_the_hand_goes(hidden: str):
    """A ball that vanishes under the other's hand and is carried off hidden ends at the hand
    (``in_hand``: the final target-effector bit 0, a hold); left where it was last seen
    (``stays``), the hand that carried it looks away from it (bit 1)."""
    obs = _observer(ObserverConfig(hidden_target=hidden))
    obs.begin("ball", "other")
    ball = (80.0, 80.0)
    frames = [_frame(ball, (80.0, 12.0))] * 8
    frames += [_frame(ball, (80.0, float(y))) for y in np.linspace(12, 78, 8)]
    carried = [(80.0, float(y)) for y in [80.0] * 4 + list(np.linspace(80, 40, 8))] + [(80.0, 40.0)] * 12
    for hand in carried:  # the ball in the hand: hidden under it
        img = np.full((H, W, 3), TABLE, np.uint8)
        x, y = int(hand[0]), int(hand[1])
        cv2.line(img, (x, 0), (x, y), SKIN, 9)
        cv2.circle(img, (x, y), 9, SKIN, -1)
        frames.append(img)
    for k, img in enumerate(frames):
        obs.add(img, 0.1 * k)
    acted = [o for o in obs.finish_stream() if o.target_changed(6.0)]
    assert len(acted) == 1 and acted[0].code is not None
    assert acted[0].code[1, 0] == (0 if hidden == "in_hand" else 1), acted[0].code


def _streaked(ball: tuple[float, float], hand: tuple[float, float]) -> np.ndarray:
    """``_frame`` with the arm's shadow running on down the table ahead of the hand: a band the shadow
    test drops (the table at half its brightness) ending in a spot too dark for it (a tenth)."""
    img = _frame(ball, None)
    x, y = int(round(hand[0])), int(round(hand[1]))
    band = np.zeros((H, W), np.uint8)
    cv2.line(band, (x, y + 8), (x, y + 30), 1, 5)
    spot = np.zeros((H, W), np.uint8)
    cv2.circle(spot, (x, y + 34), 3, 1, -1)
    img[band > 0] = (np.asarray(TABLE) * 0.5).astype(np.uint8)
    img[spot > 0] = (np.asarray(TABLE) * 0.1).astype(np.uint8)
    cv2.line(img, (x, 0), (x, y), SKIN, 9)
    cv2.circle(img, (x, y), 7, SKIN, -1)
    return img


@pytest.mark.parametrize("blob", ["largest", "all"])
def test_the_other_hand_is_not_placed_on_stray_pixels_of_its_shadow(blob: str):
    """A reach whose shadow runs ahead of the hand, its far end too dark for the shadow test: the
    hand is placed on the hand by the largest group of foreground pixels (``largest``), on the
    shadow's far end, about 30 px ahead, by all of them (``all``)."""
    obs = _observer(ObserverConfig(effector_blob=blob))
    obs.begin("ball", "other")
    ball = (130.0, 100.0)  # out of the reach's way
    path = [(50.0, 12.0)] * 6 + [(50.0, float(y)) for y in np.linspace(12, 60, 10)]
    errors = []
    for k, hand in enumerate(path):
        obs.add(_streaked(ball, hand), 0.1 * k)
        if k > 6 and np.all(np.isfinite(obs.last_effector)):
            errors.append(float(np.linalg.norm(obs.last_effector - hand)))
    assert len(errors) >= 6, errors
    err = float(np.median(errors))
    if blob == "largest":
        assert err <= 6.0, errors
    else:
        assert err >= 20.0, errors


def _ball_at(ball: tuple[float, float], hand: tuple[float, float] | None) -> np.ndarray:
    """``_frame`` with the ball drawn at a quarter-pixel position (its rim pixels follow it)."""
    img = _frame((-50.0, -50.0), hand)  # the ball out of view; drawn below, under the hand
    c = (int(round(4 * ball[0])), int(round(4 * ball[1])))
    ball_img = _frame((-50.0, -50.0), None)
    cv2.circle(ball_img, c, 7 * 4, RED, -1, shift=2)
    under = np.all(img == TABLE, axis=2)
    img[under] = ball_img[under]
    return img


def test_the_experiments_target_move_is_above_a_still_targets_jitter():
    """At the experiment's camera the per-frame target move that counts as activity (1 px at
    160x120, 2 px stated at 320) is above what a still target's centroid jitters (measured on the
    dev streams: at most 0.89 px a frame at 160x120, a rim pixel flipping with the camera noise;
    here a still ball seen 0.75 px apart in turn): a push's window ends although the still ball
    jitters; at the former 1 px at 320 (0.5 px here) the jitter kept it open to the stream's end."""
    scaled = at_camera_scale(ActionMirroringConfig()).observer.target_move
    ball = np.array([80.0, 80.0])
    frames = [_ball_at(tuple(ball), (80.0, 12.0))] * 6
    frames += [_ball_at(tuple(ball), (80.0, float(y))) for y in np.linspace(12, 68, 8)]
    for _ in range(8):  # push the ball up, then withdraw out of view
        ball = ball + [0.0, -2.5]
        frames.append(_ball_at(tuple(ball), (80.0, float(ball[1] - 12))))
    frames += [_ball_at(tuple(ball), (80.0, float(y))) for y in np.linspace(ball[1] - 12, 12, 5)]
    frames += [_ball_at(tuple(ball + [0.75 * (k % 2), 0.0]), None) for k in range(40)]
    ends = {}
    for move in (scaled, 0.5):
        obs = _observer(ObserverConfig(target_move=move))
        obs.begin("ball", "other")
        for k, f in enumerate(frames):
            obs.add(f, 0.1 * k)
        steps = np.linalg.norm(np.diff(np.asarray(obs._xt)[-35:], axis=0), axis=1)
        acted = [o for o in obs.finish_stream() if o.target_moved(6.0)]
        assert len(acted) == 1
        ends[move] = (acted[0].window[1], float(np.max(steps)))
    assert scaled == pytest.approx(1.0)
    assert 0.5 < ends[scaled][1] < scaled, ends  # the still ball's steps: over 0.5 px, under 1 px
    assert ends[scaled][0] <= 27 + 14, ends  # the push ends at frame 27: still 8 frames, and a few
    assert ends[0.5][0] >= len(frames) - 2, ends  # the former threshold runs on to the end


def test_the_effectors_end_state_is_where_it_was_last_seen():
    """A push after which the hand withdraws and rests unseen (still) while the ball rolls on: the
    window stays open with the ball, longer than a still spell after the hand was last seen, and
    the code's final target-effector bit is 1 (the hand is away, where it went), not the 0 an
    unknown (NaN) effector gave every such window."""
    obs = _observer()
    obs.begin("ball", "other")
    ball = np.array([80.0, 80.0])
    frames = [_frame(tuple(ball), (80.0, 12.0))] * 6
    frames += [_frame(tuple(ball), (80.0, float(y))) for y in np.linspace(12, 68, 8)]
    for _ in range(6):  # push the ball down, then withdraw to the top
        ball = ball + [0.0, 2.5]
        frames.append(_frame(tuple(ball), (80.0, float(ball[1] - 12))))
    frames += [_frame(tuple(ball), (80.0, float(y))) for y in np.linspace(ball[1] - 12, 12, 5)]
    for _ in range(20):  # the ball rolls on to the right; the hand rests at the top
        ball = ball + [2.5, 0.0]
        frames.append(_frame(tuple(ball), (80.0, 12.0)))
    frames += [_frame(tuple(ball), (80.0, 12.0))] * 12
    for k, f in enumerate(frames):
        obs.add(f, 0.1 * k)
    acted = [o for o in obs.finish_stream() if o.target_moved(6.0)]
    assert len(acted) == 1 and acted[0].code is not None
    a, b = acted[0].window
    seen = np.nonzero(np.all(np.isfinite(acted[0].effector_px[a:b]), axis=1))[0]
    assert b - a - 1 - seen[-1] > 8, (a, b, seen)  # the hand unseen for more than a still spell
    assert acted[0].code[1, 0] == 1, acted[0].code
