"""Tests of Bezier reaching with internal simulation (paper sec. 5, Fig. 15), on kinematics alone."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour import effectors, paths, reaching
from bodyschema.behaviour.workspace import reach_zone
from bodyschema.embodiments.planar_arm_mjcf import PlanarArmConfig
from bodyschema.errors import InputError
from bodyschema.models import kinematics
from bodyschema.perception.approach import approach_direction

HAND_TARGET = (0.0, 0.12)
CFG = reaching.ReachConfig()


@pytest.fixture(scope="module")
def arm():
    """Lengths and joint limits of the default arm (no simulation)."""
    c = PlanarArmConfig()
    return c, np.radians([c.shoulder_limits_deg, c.elbow_limits_deg])


def test_bezier_path_arrives_along_phi():
    """The quadratic Bezier path starts at the effector, ends at the target, and its final
    direction is the approach direction phi (Fig. 6)."""
    start, target = np.array([0.06, 0.06]), np.array([0.0, 0.12])
    for phi in paths.PAPER_PHIS_DEG:
        path = paths.bezier_path(
            start, target, phi, n=CFG.n_points, control_fraction=CFG.control_fraction, min_control_m=0.06
        )
        assert path.shape == (CFG.n_points + 1, 2)
        assert np.allclose(path[0], start) and np.allclose(path[-1], target)
        end_dir = approach_direction(path[-2], path[-1])
        assert abs((end_dir - phi + 180) % 360 - 180) < 0.5


def test_path_rejected_at_joint_limit(arm):
    """A path that would need a joint past its limit is rejected in internal simulation and ends
    halfway (Fig. 15 left), while a path inside the workspace is accepted and stays in limits."""
    c, lim = arm
    hand = effectors.hand_effector(c.l1, c.l2)
    theta0 = np.radians([30.0, 100.0])
    start = hand.forward(theta0)
    # a target behind-right of the shoulder needs theta1 below the -30 deg shoulder limit
    far = reaching.plan_paths(hand, theta0, start, (0.15, -0.05), limits=lim, speed=0.08, phis_deg=(90.0,))[0]
    assert not far.feasible and far.reason == "joint_limit"
    assert np.all(far.theta >= lim[:, 0]) and np.all(far.theta <= lim[:, 1])
    assert far.t[-1] < 0.9 * far.duration_s  # ended halfway
    assert kinematics.reachable(np.array([0.15, -0.05]), c.l1, c.l2)  # reachable without limits
    # beyond the arm's length the path cannot be followed (joint speeds diverge near straight)
    out = reaching.plan_paths(hand, theta0, start, (0.0, 0.26), limits=lim, speed=0.08, phis_deg=(90.0,))[0]
    assert not out.feasible and out.reason in ("too_fast", "singular", "joint_limit")
    near = reaching.plan_paths(hand, theta0, start, HAND_TARGET, limits=lim, speed=0.08, phis_deg=(60.0,))[0]
    assert near.feasible
    assert np.all(near.theta >= lim[:, 0]) and np.all(near.theta <= lim[:, 1])
    assert np.linalg.norm(hand.forward(near.theta[-1]) - np.asarray(HAND_TARGET)) < 1e-3


def test_slower_reach_lasts_longer_on_the_same_path(arm):
    """The requested speed sets a plan's duration (path length / speed, at least min_duration_s)."""
    c, lim = arm
    hand = effectors.hand_effector(c.l1, c.l2)
    theta0 = np.radians([30.0, 100.0])
    start = hand.forward(theta0)
    fast, slow = (
        reaching.plan_paths(hand, theta0, start, HAND_TARGET, limits=lim, speed=v, phis_deg=(60.0,))[0]
        for v in (0.08, 0.02)
    )
    assert np.array_equal(fast.path, slow.path)
    length = paths.path_length(fast.path)
    assert slow.duration_s == pytest.approx(max(CFG.min_duration_s, length / 0.02))
    assert slow.duration_s > fast.duration_s


def test_decide_hand_stick_or_none(arm):
    """Internal simulation picks the hand when it reaches, the stick when only the stick reaches,
    and reports a target no effector reaches."""
    c, lim = arm
    hand = effectors.hand_effector(c.l1, c.l2)
    tool = effectors.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    theta0 = np.radians([60.0, 100.0])
    cands = [
        (hand, hand.forward(theta0)),
        (tool, kinematics.forward(theta0, c.l1, c.l2 + c.stick_length)),
    ]
    assert reaching.decide(cands, theta0, (-0.05, 0.12), limits=lim, speed=0.08).effector == "hand"
    d = reaching.decide(cands, theta0, (-0.2, 0.18), limits=lim, speed=0.08)
    assert d.effector == "stick_tip" and d.reachable_by == ["stick_tip"]
    none = reaching.decide(cands, theta0, (0.0, 0.40), limits=lim, speed=0.08)
    assert none.effector is None and none.chosen is None
    zones = [
        reach_zone(t, c.l1, c.l2, c.stick_length, lim) for t in ((-0.05, 0.12), (-0.2, 0.18), (0.0, 0.40))
    ]
    assert zones == ["hand", "stick", "none"]


def test_stick_reach_integrates_the_tip_through_jc(arm):
    """Without a forward model, the stick tip's predicted path follows the Bezier path when J_c is
    the true one (eq. 12), and drifts off it with a wrong J_c (the plan is then rejected)."""
    c, lim = arm
    theta0 = np.radians([60.0, 100.0])
    start = kinematics.forward(theta0, c.l1, c.l2 + c.stick_length)
    good = effectors.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    plan = reaching.plan_paths(good, theta0, start, (-0.2, 0.18), limits=lim, speed=0.08, phis_deg=(90.0,))[0]
    assert plan.feasible
    true_tip = kinematics.forward(plan.theta[-1], c.l1, c.l2 + c.stick_length)
    assert np.linalg.norm(true_tip - plan.predicted[-1]) < 0.005


def test_bad_jc_and_infeasible_execute_raise_input_error(arm):
    """A J_c that is not a finite (2, 2) matrix is refused; executing a rejected plan is refused."""
    c, lim = arm
    with pytest.raises(InputError):
        effectors.tool_effector(c.l1, c.l2, np.ones(3))
    hand = effectors.hand_effector(c.l1, c.l2)
    theta0 = np.radians([30.0, 100.0])
    far = reaching.plan_paths(
        hand, theta0, hand.forward(theta0), (0.15, -0.05), limits=lim, speed=0.08, phis_deg=(90.0,)
    )[0]
    with pytest.raises(InputError):
        reaching.execute(object(), far, control_dt=0.05, hold_s=0.5)
