"""Tests of a held tool's end line and its staged reaches (behaviour.arrival, behaviour.staging), on
kinematics alone: a bent stick's exact J_c(theta) stands in for the learned one."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour import arrival, effectors, reaching, staging
from bodyschema.embodiments.planar_arm_mjcf import PlanarArmConfig
from bodyschema.embodiments.planar_arm_tools import tool_end_offset
from bodyschema.models import kinematics

L1 = L2 = 0.1
BEND = np.radians(45.0)
ALONG, ACROSS = tool_end_offset("bent", 0.12, 45.0)  # the documented geometry: (0.1024, 0.0424) m
STICK, ANGLE = float(np.hypot(ALONG, ACROSS)), float(np.arctan2(ACROSS, ALONG))
REST = np.radians([-20.0, 130.0])  # the arm's rest posture, near the shoulder's lower limit
RIGHT = np.array([0.247, 0.122])  # a target on the table's right that only the bent stick reaches
CFG = reaching.ReachConfig()


@pytest.fixture(scope="module")
def rig():
    """The bent stick's effector through its exact J_c, the hand, the joint limits and the rest end."""
    c = PlanarArmConfig()
    lim = np.radians([c.shoulder_limits_deg, c.elbow_limits_deg])
    tool = effectors.tool_effector(L1, L2, lambda th: kinematics.jc_at(th, L1, L2, STICK, ANGLE))
    return tool, effectors.hand_effector(L1, L2), lim, _end(REST)


def _end(theta: np.ndarray) -> np.ndarray:
    """The bent stick's end by its geometry, m."""
    fa = theta[0] + theta[1]
    return kinematics.forward(theta, L1, L2) + STICK * np.array([np.cos(fa + ANGLE), np.sin(fa + ANGLE)])


def _leads(plan: reaching.PathPlan) -> bool:
    """Geometry (the test's, not the robot's): whether the end is in front of both halves of the stick
    along the plan's arrival (u . forearm > 0 and u . second half > 0)."""
    u = arrival.arrival_direction(plan.predicted)
    fa = float(plan.theta[-1].sum())
    halves = [np.array([np.cos(fa), np.sin(fa)]), np.array([np.cos(fa + BEND), np.sin(fa + BEND)])]
    return all(float(u @ h) > 0.1 * np.linalg.norm(u) for h in halves)


def test_end_line_is_the_hand_to_end_vector(rig):
    """The end line read from the Jacobians' elbow columns is the hand-to-end vector (with the
    hand) and the elbow-to-end vector (without it), at any posture."""
    tool, hand, _, _ = rig
    for th in np.radians([[10.0, 40.0], [90.0, 100.0], [150.0, 20.0]]):
        elbow = L1 * np.array([np.cos(th[0]), np.sin(th[0])])
        assert np.allclose(
            arrival.end_line(tool, th, hand), _end(th) - kinematics.forward(th, L1, L2), atol=1e-12
        )
        assert np.allclose(arrival.end_line(tool, th), _end(th) - elbow, atol=1e-12)


def test_joint_move_predicts_the_end_by_integrating_the_jacobian(rig):
    """A staged joint move's predicted end (J_s integrated along it) lands on the end's true place
    within 1 mm, and no joint is commanded faster than the servos follow."""
    tool, _, _, start = rig
    th1 = np.radians([40.0, 60.0])
    move = staging.joint_move(tool, REST, start, th1, speed=0.1, config=CFG)
    assert np.allclose(move.theta[0], REST) and np.allclose(move.theta[-1], th1)
    assert np.linalg.norm(move.predicted[-1] - _end(th1)) < 1e-3
    speeds = np.abs(np.diff(move.theta, axis=0)) / np.diff(move.t)[:, None]
    assert speeds.max() <= CFG.max_joint_speed


def test_staged_reach_arrives_end_first_where_no_direct_path_does(rig):
    """To a target on the right, every executable direct path arrives with the stick's shaft in front;
    the staged reach starts at rest, stays inside the joint limits, ends on the target and arrives
    with the end in front of both halves."""
    tool, hand, lim, start = rig
    phis = (0.0, 45.0, 60.0, 90.0, 135.0, 180.0, 225.0, 240.0, 270.0, 315.0)
    direct = reaching.plan_paths(tool, REST, start, RIGHT, limits=lim, speed=0.1, phis_deg=phis, config=CFG)
    ok = [p for p in direct if p.feasible]
    assert ok and not any(_leads(p) for p in ok)
    stage = staging.stager(hand, _Rig(lim), RIGHT)
    dec = reaching.decide(
        [(tool, start)],
        REST,
        RIGHT,
        limits=lim,
        speed=0.1,
        phis_deg=phis,
        config=CFG,
        tool_end_first=True,
        staging=stage,
    )
    plan = dec.chosen
    assert plan is not None and "staged_at" in plan.extra
    assert np.allclose(plan.theta[0], REST)
    assert np.all((plan.theta >= lim[:, 0] - 1e-9) & (plan.theta <= lim[:, 1] + 1e-9))
    assert np.linalg.norm(_end(plan.theta[-1]) - RIGHT) < CFG.tol_m
    assert _leads(plan)
    assert np.all(np.diff(plan.t) > 0)


def test_arrival_score_peaks_at_the_chosen_angle_either_side(rig):
    """A plan arriving tool_arrival_deg to either side of the end line scores 1, along the line
    cos(tool_arrival_deg), straight against it -1 or less."""
    tool, hand, _, _ = rig
    th = np.radians([60.0, 90.0])
    line = arrival.end_line(tool, th, hand)
    psi = np.arctan2(line[1], line[0])
    for off, want in (
        (30.0, 1.0),
        (-30.0, 1.0),
        (0.0, np.cos(np.radians(30.0))),
        (180.0, np.cos(np.radians(150))),
    ):
        u = np.array([np.cos(psi + np.radians(off)), np.sin(psi + np.radians(off))])
        pred = np.array([-0.05 * u, [0.0, 0.0]])
        plan = reaching.PathPlan(
            "stick_tip", 0.0, pred, np.array([0.0, 1.0]), np.array([th, th]), pred, True, "ok", 1.0
        )
        assert staging.arrival_score(plan, tool, hand, 30.0) == pytest.approx(want, abs=1e-6)


class _Rig:
    """What :func:`staging.stager` reads of the rig: the arm at rest, the limits, speed and planner."""

    def __init__(self, lim: np.ndarray) -> None:
        self.limits = lim
        self.arm = type("Arm", (), {"joint_angles": staticmethod(lambda: REST.copy())})()
        self.cfg = type("Cfg", (), {"protocol": type("P", (), {"test_reach_speed": 0.1})(), "reach": CFG})()
