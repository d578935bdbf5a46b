"""Near and far sides from the direction of approach, on synthetic profiles (issue 10)."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.perception.action_features import approach_points, features, side_points, vision_code


def _take(entry: np.ndarray, n: int = 40, pull: float = 0.45) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A synthetic take: the effector comes from ``entry`` to the target at the centre, pulls it ``pull``
    back towards ``entry``, and leaves; normalised tracks (n, 2)."""
    entry = np.asarray(entry, float)
    u = entry / np.linalg.norm(entry)
    t = np.arange(n) * 0.1
    xt = np.zeros((n, 2))
    xe = np.zeros((n, 2))
    a, b, c = n // 4, n // 2, 3 * n // 4
    for i in range(n):
        if i < a:  # approach
            xe[i] = entry + (np.zeros(2) - entry) * i / a
        elif i < b:  # pull the target along the approach direction
            s = (i - a) / (b - a)
            xt[i] = u * pull * s
            xe[i] = xt[i]
        else:  # leave
            xt[i] = u * pull
            s = min(1.0, (i - b) / (c - b))
            xe[i] = xt[i] + u * 0.8 * s  # back out of reach, towards where it came from
    return t, xt, xe


@pytest.mark.parametrize("entry", [[0.0, -0.6], [0.55, -0.45], [0.8, 0.0], [-0.6, -0.4]])
def test_near_point_lies_where_the_effector_came_from(entry):
    t, xt, xe = _take(np.array(entry))
    pts = approach_points(xe, xt, start=5, radius=1.0)
    assert pts is not None
    near, far = pts
    u = np.asarray(entry) / np.linalg.norm(entry)
    assert np.allclose(near, u, atol=0.15) and np.allclose(far, -near)
    assert np.linalg.norm(near) == pytest.approx(1.0)


@pytest.mark.parametrize("entry", [[0.0, -0.6], [0.55, -0.45], [0.8, 0.0]])
def test_a_take_from_any_direction_codes_as_a_take(entry):
    """With the approach's near point, a pull towards the demonstrator codes as Table III's take
    (final target-near 0) from every direction, and the whole pull counts: the final d_n falls by
    the pull's length, more than towards the top border's midpoint when the pull is not vertical."""
    t, xt, xe = _take(np.array(entry))
    pts = approach_points(xe, xt, start=0)
    prof = features(t, xt, xe, "top", 1.0, pts)
    assert vision_code(prof)[1].tolist() == [1, 0, 1]
    assert prof.d_n[0] - prof.d_n[-1] == pytest.approx(0.45, abs=1e-6)
    border = features(t, xt, xe, "top", 1.0)
    if entry[0] != 0.0:
        assert border.d_n[0] - border.d_n[-1] < prof.d_n[0] - prof.d_n[-1] - 0.05


def test_no_direction_without_an_effector_seen_away_from_the_target():
    t, xt, xe = _take(np.array([0.0, -0.6]))
    xe[:] = np.nan
    assert approach_points(xe, xt, start=5) is None
    close = np.zeros_like(xt) + 0.05  # first seen right at the target
    assert approach_points(close, xt, start=5) is None
    xt[5] = np.nan
    assert approach_points(_take(np.array([0.0, -0.6]))[2], xt, start=5) is None  # target not found


def test_points_default_to_the_border_midpoints():
    t, xt, xe = _take(np.array([0.0, -0.6]))
    a = features(t, xt, xe, "top", 1.0)
    near, far = side_points("top", 1.0)
    b = features(t, xt, xe, "top", 1.0, (near, far))
    assert np.array_equal(a.d_n, b.d_n) and np.array_equal(a.d_f, b.d_f)


def test_a_target_that_leaves_the_view_follows_out_and_an_occluded_one_stays():
    from bodyschema.perception.action_observer import fill_target_track

    shape = (120, 160)
    track = np.array(
        [[80.0, 60.0], [80.0, 40.0], [80.0, 20.0], [80.0, 3.0], [np.nan, np.nan], [np.nan, np.nan]]
    )
    filled, left = fill_target_track(track, shape)
    assert left and np.allclose(filled[4:], [80.0, 0.0])  # on the top border where it left
    occluded = track.copy()
    occluded[3] = [80.0, 30.0]  # vanished in the middle of the image: the hand covers it
    filled, left = fill_target_track(occluded, shape)
    assert not left and np.allclose(filled[4:], [80.0, 30.0])
    back = track.copy()
    back[5] = [80.0, 5.0]  # seen again: not gone
    filled, left = fill_target_track(back, shape)
    assert not left and np.allclose(filled[4], [80.0, 3.0])
