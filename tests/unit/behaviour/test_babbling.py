"""Tests of joint babbling and stick swinging (paper sec. 5, Figs. 13-14) on the simulated arm."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour import babbling
from bodyschema.behaviour.calibration import calibrate_camera, marker_tracker
from bodyschema.behaviour.recording import run_commands
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.experiments.tool_use.grading import Witness
from bodyschema.models import kinematics
from bodyschema.rng import RngStreams

DT = 0.05  # s, control period


@pytest.fixture(scope="module")
def rig():
    arm = PlanarArm()
    tracker = marker_tracker(arm, calibrate_camera(arm))
    yield arm, tracker
    arm.close()


def test_babbling_commands_move_one_joint_at_a_time_within_limits():
    """An episode is round(25 s / dt) commands; one joint moves at a time, never past its limits."""
    lim = np.radians([[-30.0, 210.0], [0.0, 150.0]])
    theta0 = np.radians([60.0, 145.0])  # the elbow 5 deg from its limit: its amplitude must shrink
    cmds = babbling.joint_babbling(theta0, lim, RngStreams(0)["protocol"], control_dt=DT)
    assert cmds.shape == (500, 2)
    moving = np.abs(np.diff(cmds, axis=0)) > 1e-9
    assert not np.any(moving.all(axis=1))
    margin = babbling.BabblingConfig().margin_rad
    assert np.all(cmds >= lim[:, 0] + margin - 1e-12) and np.all(cmds <= lim[:, 1] - margin + 1e-12)
    assert np.ptp(cmds[:, 0]) > 0.2  # the shoulder, far from its limits, swings widely


@pytest.mark.parametrize("edge", ["one_sided", "symmetric"])
def test_babbling_near_a_limit_swings_away_from_it(edge):
    """Centred 0.1 rad from the elbow's 0 limit, the elbow still swings by the drawn amplitudes.

    One-sided, every elbow oscillation goes away from the limit and back, up to twice its drawn
    amplitude; symmetric (the default), it shrinks to the 0.08 rad that fit both ways.
    """
    lim = np.radians([[-30.0, 210.0], [0.0, 150.0]])
    cfg = babbling.BabblingConfig(edge=edge)
    theta0 = np.array([1.0, lim[1, 0] + 0.1])
    cmds = babbling.joint_babbling(theta0, lim, RngStreams(3)["protocol"], cfg, control_dt=DT)
    elbow = cmds[:, 1]
    assert elbow.min() >= lim[1, 0] + cfg.margin_rad - 1e-12 and elbow.max() <= lim[1, 1] - cfg.margin_rad
    if edge == "one_sided":
        assert elbow.min() >= theta0[1] - 1e-12  # never towards the limit
        assert elbow.max() - theta0[1] > 0.3  # amplitudes up to 2 x 0.35 rad
    else:
        assert np.ptp(elbow) <= 2 * (0.1 - cfg.margin_rad) + 1e-12
    # the same draws either way: the episode's random stream is consumed identically
    assert np.array_equal(
        cmds[:, 0],
        babbling.joint_babbling(
            theta0, lim, RngStreams(3)["protocol"], babbling.BabblingConfig(), control_dt=DT
        )[:, 0],
    )


def test_babbling_recovers_jc(rig):
    """The seen tip displacements over 500 ms of babbling satisfy J_h^-1 dr_s = J_c dtheta with the
    theoretical J_c to 3% (eq. 13)."""
    arm, tracker = rig
    arm.reset(np.radians([60.0, 90.0]), stick=True)
    arm.hide_target()
    cmds = babbling.joint_babbling(
        arm.joint_angles(), arm.joint_limits, RngStreams(0)["protocol"], control_dt=DT
    )
    rec = run_commands(arm, cmds, tracker=tracker, control_dt=DT, vision_every=10)
    pairs = babbling.babbling_samples(rec, every_s=0.5)
    c = arm.config
    x = np.linalg.solve(kinematics.jacobian(pairs["theta_mid"], c.l1, c.l2), pairs["dr"][..., None])
    jc = np.linalg.lstsq(pairs["dtheta"], x[..., 0], rcond=None)[0].T
    theory = kinematics.theoretical_jc(c.l2, c.stick_length)
    assert np.linalg.norm(jc - theory) / np.linalg.norm(theory) < 0.03


def test_swing_centre_puts_the_tip_on_the_target_when_turned_back():
    """The swing centre, turned back by the offset, is the posture whose stick tip is on the target."""
    l1, l_tip = 0.1, 0.22
    lim = np.radians([[-30.0, 210.0], [0.0, 150.0]])
    target = np.array([0.0, 0.26])
    for off in (0.32, -0.32):
        centre = babbling.swing_centre(l1, l_tip, target, lim, off)
        assert centre is not None
        touching = centre - np.array([off, 0.0])
        assert np.allclose(kinematics.forward(touching, l1, l_tip), target, atol=1e-9)
    assert babbling.swing_centre(l1, l_tip, np.array([0.0, 0.5]), lim, 0.3) is None  # out of reach


def test_swing_until_hits(rig):
    """Swinging the stick across the target ends with the requested number of switch hits, each
    made by the stick with its tip at the target's rim."""
    arm, tracker = rig
    c = arm.config
    target = (-0.1, 0.25)
    arm.reset(stick=True, target_xy=target)
    centre = babbling.swing_centre(c.l1, c.l2 + c.stick_length, target, arm.joint_limits, -0.32)
    witness = Witness(arm)
    rec = babbling.swing_until_hits(
        witness,
        tracker,
        RngStreams(0)["protocol"],
        control_dt=DT,
        max_time_s=30,
        theta_center=centre,
        n_hits=2,
    )
    truth = witness.grade(rec)
    assert len(rec["hit_indices"]) == 2
    assert rec["switches"][rec["hit_indices"]].any(axis=1).all()
    assert set(truth.contact_geom.tolist()) == {"", "stick"}
    # at each hit the seen tip is at the target's rim (target radius + stick radius)
    for k in rec["hit_indices"]:
        gap = np.linalg.norm(rec["vision"]["stick_tip"][k] - rec["vision"]["target"][k])
        assert gap < c.target_radius + c.stick_radius + 0.01


def test_swing_stops_when_the_callback_asks(rig):
    """With n_hits=None the swing runs until on_step asks to stop (or time runs out)."""
    arm, _ = rig
    arm.reset(stick=True)
    arm.hide_target()
    rec = babbling.swing_until_hits(
        arm,
        None,
        RngStreams(3)["swing"],
        control_dt=DT,
        max_time_s=10,
        n_hits=None,
        on_step=lambda k, s, f: k >= 9,
    )
    assert len(rec["t"]) == 10
    rec = babbling.swing_until_hits(
        arm, None, RngStreams(3)["swing"], control_dt=DT, max_time_s=2, n_hits=None
    )
    assert len(rec["t"]) == round(2 / DT)
