"""The arm's babbling for body discovery: where the moves go, their profile, the finger wiggle."""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour.synergy_babbling import (
    REACH_RANGE,
    WIGGLE_HOLD,
    YAW_RANGE,
    SynergyBabbling,
)

HOME = np.array([0.6, 0.2, 0.12])


def _babbling(seed: int = 0) -> SynergyBabbling:
    return SynergyBabbling(np.random.default_rng(seed), HOME, 0.03, 0.05, move_time=0.6, pause_time=1.6)


def test_moves_alternate_between_table_raised_and_rest():
    """Even moves end on the table at grasp height, 4k+1 raised over the table, 4k+3 round the rest."""
    b = _babbling()
    cur = HOME.copy()
    for i in range(40):
        m = b.next_move(i, cur)
        np.testing.assert_array_equal(m.start, cur)
        if i % 2 == 0:
            assert m.goal[2] == 0.03
            assert YAW_RANGE[0] <= m.goal[0] <= YAW_RANGE[1] and REACH_RANGE[0] <= m.goal[1] <= REACH_RANGE[1]
        elif i % 4 == 1:
            assert 0.09 <= m.goal[2] <= 0.16 and 0.18 <= m.goal[1] <= 0.33
        else:
            assert np.all(np.abs(m.goal - HOME) <= [0.25, 0.05, 0.04])
        assert 0.48 <= m.move_time <= 0.72 and abs(m.total - m.move_time - 1.6) < 1e-12
        cur = m.goal


def test_minimum_jerk_move_then_still():
    """The move starts and ends at rest (minimum jerk) and stays at the goal during the pause."""
    m = _babbling().next_move(0, HOME)
    dt = 1e-4
    v0 = np.linalg.norm(m.coords(dt) - m.coords(0.0)) / dt
    v_mid = np.linalg.norm(m.coords(m.move_time / 2 + dt) - m.coords(m.move_time / 2)) / dt
    assert v0 < 1e-3 * v_mid
    np.testing.assert_allclose(m.coords(m.move_time), m.goal, atol=1e-12)
    np.testing.assert_allclose(m.coords(m.total), m.goal, atol=1e-12)


def test_finger_wiggle_at_the_pause():
    """The fingers close at the first frame after the wiggle time, open WIGGLE_HOLD later; the map pauses."""
    m = _babbling().next_move(0, HOME)
    frames = {}
    for k in range(1, int(m.total / 0.1) + 1):
        t = 0.1 * k
        cmd = m.fingers(t, np.full((2, 2, 3), k, np.uint8))
        if cmd is not None:
            frames[cmd] = t
    assert set(frames) == {0.0, 0.05}
    assert m.wiggle_time <= frames[0.0] < m.wiggle_time + 0.1
    assert frames[0.05] >= frames[0.0] + WIGGLE_HOLD - 1e-9
    before, after = m.wiggle_frames()
    assert before[0, 0, 0] == round(frames[0.0] / 0.1) and after[0, 0, 0] == round(frames[0.05] / 0.1)
    assert m.arm_only(0.1) and not m.arm_only(m.wiggle_time + 0.2)


def test_same_seed_same_moves():
    """The moves are a function of the generator's seed."""
    a, b, c = _babbling(3), _babbling(3), _babbling(4)
    ga = [a.next_move(i, HOME).goal for i in range(6)]
    gb = [b.next_move(i, HOME).goal for i in range(6)]
    gc = [c.next_move(i, HOME).goal for i in range(6)]
    np.testing.assert_array_equal(ga, gb)
    assert not np.array_equal(ga, gc)


def test_companion_moves_in_step_and_rests_in_the_pauses():
    """The second arm moves only during the first arm's move and stays near its own rest posture."""
    from bodyschema.behaviour.synergy_babbling import CompanionBabbling, SynergyBabbling

    rng = np.random.default_rng(4)
    home_r = np.array([0.3, 0.2, 0.12])
    first = SynergyBabbling(rng, np.array([-0.3, 0.25, 0.1]), 0.03, 0.05, 0.6, 1.6)
    other = CompanionBabbling(np.random.default_rng(5), home_r)
    cur = first.home.copy()
    for i in range(20):
        move = first.next_move(i, cur)
        other.next_move()
        at_start, at_end = other.coords(move, 0.0), other.coords(move, move.move_time)
        assert np.allclose(at_start, other.start) and np.allclose(at_end, other.goal)
        assert np.allclose(other.coords(move, move.total), at_end)  # still through the pause
        assert np.all(np.abs(other.goal - home_r) <= other.spread + 1e-12)
        cur = move.goal
    assert not np.allclose(other.start, other.goal)
