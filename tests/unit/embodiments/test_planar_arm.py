"""Contract tests of the tool-use robot: MJCF naming, determinism, palm switches through physics,
vision calibration, Bezier reaching with internal simulation, babbling, and the Gymnasium env."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour import babbling, reaching
from bodyschema.behaviour.recording import run_commands
from bodyschema.config import apply_overrides
from bodyschema.embodiments import planar_arm as pa
from bodyschema.errors import ConfigError, InputError
from bodyschema.models import kinematics
from bodyschema.perception.markers import MARKERS, MarkerTracker, find_marker
from bodyschema.rng import RngStreams
from bodyschema.sensors.touch import TouchSwitches

HAND_TARGET = (0.0, 0.12)  # reachable by hand from all four paper directions
STICK_TARGET = (-0.22, 0.12)  # beyond the hand's reach (0.20 m), within the stick's


@pytest.fixture(scope="module")
def rig():
    """One arm, its calibration and tracker for the whole module."""
    arm = pa.PlanarArm()
    cal = pa.calibrate_camera(arm)
    tracker = MarkerTracker(cal)
    yield arm, cal, tracker
    arm.close()


def _effectors(arm):
    c = arm.config
    hand = reaching.hand_effector(c.l1, c.l2)
    tool = reaching.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    return hand, tool


def _reach(arm, tracker, effector, target, phi, stick, *, hide_target=False):
    """Place the arm for an approach along ``phi``, plan by internal simulation, execute."""
    c = arm.config
    l_eff = c.l2 + (c.stick_length if stick else 0.0)
    found = reaching.find_start(c.l1, l_eff, target, phi, arm.joint_limits)
    assert found is not None
    arm.reset(found[1], stick=stick, target_xy=target)
    seen = tracker.positions(arm.camera_frame())
    plan = reaching.plan_paths(
        effector,
        arm.joint_angles(),
        seen[effector.name],
        seen["target"],
        limits=arm.joint_limits,
        phis_deg=(phi,),
    )[0]
    assert plan.feasible, plan.reason
    if hide_target:
        arm.hide_target()
    events = []

    def on_step(k, sample, frame):
        events.extend((k, e) for e in arm.contact_events)

    log = reaching.execute(arm, plan, tracker, hold_s=0.5, on_step=on_step)
    return log, events


def test_every_element_is_named(rig):
    """Every body, geom, joint, actuator, sensor and site of the MJCF has its documented name."""
    arm, _, _ = rig
    m = arm.model
    mj = pa.mujoco
    groups = [
        (mj.mjtObj.mjOBJ_BODY, m.nbody, pa.BODY_NAMES, {"world"}),
        (mj.mjtObj.mjOBJ_GEOM, m.ngeom, pa.GEOM_NAMES, set()),
        (mj.mjtObj.mjOBJ_JOINT, m.njnt, pa.JOINT_NAMES, set()),
        (mj.mjtObj.mjOBJ_ACTUATOR, m.nu, pa.ACTUATOR_NAMES, set()),
        (mj.mjtObj.mjOBJ_SENSOR, m.nsensor, pa.SENSOR_NAMES, set()),
        (mj.mjtObj.mjOBJ_SITE, m.nsite, pa.SITE_NAMES, set()),
    ]
    for obj, n, expected, extra in groups:
        names = {mj.mj_id2name(m, obj, i) for i in range(n)}
        assert None not in names and "" not in names
        assert names == set(expected) | extra


def test_shadows_off_and_camera_size(rig):
    """The rendered model has shadows and multisampling off and gives (240, 320, 3) uint8 frames."""
    arm, _, _ = rig
    assert arm.model.vis.quality.shadowsize == 0 and arm.model.vis.quality.offsamples == 0
    frame = arm.camera_frame()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8


def test_same_commands_same_trajectory():
    """Two robots given the same seeded babbling commands follow bit-identical trajectories."""
    runs = []
    for _ in range(2):
        arm = pa.PlanarArm()
        arm.reset(stick=True, target_xy=(-0.05, 0.25))
        cmds = babbling.joint_babbling(
            arm.joint_angles(), arm.joint_limits, RngStreams(7)["protocol"], duration_s=3.0
        )
        rec = run_commands(arm, cmds)
        runs.append((rec["theta_meas"], rec["switch_forces"], arm.data.qpos.copy()))
        arm.close()
    for a, b in zip(runs[0], runs[1], strict=True):
        assert np.array_equal(a, b)


def test_switches_silent_while_moving_without_contact(rig):
    """Babbling and swinging with the target removed never closes a switch nor loads a pad."""
    arm, _, _ = rig
    rng = RngStreams(1)["protocol"]
    for stick in (False, True):
        arm.reset(stick=stick)
        arm.hide_target()
        cmds = babbling.joint_babbling(arm.joint_angles(), arm.joint_limits, rng, duration_s=10.0)
        swing = babbling.swing_commands(arm.joint_angles(), arm.joint_limits, rng)
        cmds = np.vstack([cmds, [next(swing) for _ in range(200)]])
        rec = run_commands(arm, cmds)
        assert not rec["switches"].any()
        assert rec["switch_forces"].max() == 0.0
        assert (rec["contact_geom"] == "").all()


@pytest.mark.parametrize("phi", [60.0, 240.0])
def test_hand_contact_fires_switch_by_side(rig, phi):
    """A hand reach fires A when arriving from 60 deg and B from 240 deg (paper Fig. 11), by
    contact of the fingertip with the target; the same commands with no target fire nothing."""
    arm, _, tracker = rig
    hand, _ = _effectors(arm)
    log, events = _reach(arm, tracker, hand, HAND_TARGET, phi, stick=False)
    k = log["touch_index"]
    assert k > 0  # not at the start
    first = events[0][1]
    assert first.geom == "fingertip"
    assert events[0][0] <= k  # the contact precedes (or coincides with) the switch
    fired = log["switches"].any(axis=0)
    assert fired.tolist() == ([True, False] if phi < 180 else [False, True])
    seen_phi = reaching.approach_direction(log["vision"]["hand"][k], log["vision"]["target"][k])
    assert abs((seen_phi - phi + 180) % 360 - 180) < 15
    log0, events0 = _reach(arm, tracker, hand, HAND_TARGET, phi, stick=False, hide_target=True)
    assert not log0["switches"].any() and not events0


@pytest.mark.parametrize("phi", [90.0, 240.0])
def test_stick_tip_contact_fires_switch(rig, phi):
    """A reach with the stick (via J_c) presses a palm switch through the stick's tip touching the
    target, out of the hand's reach; the side decides A or B."""
    arm, _, tracker = rig
    _, tool = _effectors(arm)
    assert np.linalg.norm(STICK_TARGET) > arm.config.l1 + arm.config.l2 + arm.config.target_radius
    log, events = _reach(arm, tracker, tool, STICK_TARGET, phi, stick=True)
    k = log["touch_index"]
    assert k > 0
    step, first = events[0]
    assert first.geom == "stick"
    tip = log["truth"]["stick_tip"][step]
    assert np.linalg.norm(first.position - tip) < arm.config.stick_radius + 0.003
    assert {e.geom for _, e in events} == {"stick"}
    fired = log["switches"].any(axis=0)
    assert fired.tolist() == ([True, False] if phi < 180 else [False, True])


def test_removed_stick_neither_touches_nor_shows(rig):
    """Without the stick the same sweep through the target makes no contact and no tip marker."""
    arm, _, tracker = rig
    _, tool = _effectors(arm)
    log, events = _reach(arm, tracker, tool, STICK_TARGET, 90.0, stick=True)
    assert log["switches"].any()
    arm.reset(log["theta_cmd"][0], stick=False, target_xy=STICK_TARGET)
    rec = run_commands(arm, log["theta_cmd"], tracker=tracker)
    assert not rec["switches"].any() and (rec["contact_geom"] == "").all()
    assert np.isnan(rec["vision"]["stick_tip"]).all()
    assert np.isfinite(rec["vision"]["hand"]).all()
    arm.hold_stick(True)


def test_calibration_vision_error_within_3mm(rig):
    """Markers found by colour and mapped by the calibration are within 3 mm of MuJoCo's truth
    over the workspace (issue target), and the calibration fits its own points to < 1 mm."""
    arm, cal, tracker = rig
    assert cal.n_points == 49 and cal.rms_error_m < 1e-3
    errs = pa.vision_error_survey(arm, tracker, RngStreams(0)["sensor"], n=60)
    for name, e in errs.items():
        assert np.isfinite(e).all(), name
        assert e.max() <= 0.003, (name, e.max())


def test_marker_not_visible_is_nan():
    """A frame without a marker's colour gives NaN, and a blob gives its centroid."""
    frame = np.full((24, 32, 3), 200, np.uint8)
    assert np.isnan(find_marker(frame, MARKERS["target"])).all()
    frame[4:8, 10:14] = (0, 217, 0)
    assert np.allclose(find_marker(frame, MARKERS["target"]), (11.5, 5.5))
    with pytest.raises(InputError):
        find_marker(np.zeros((4, 4)), MARKERS["hand"])


def test_bezier_path_arrives_along_phi():
    """The quadratic Bezier path starts at the effector, ends at the target, and its final
    direction is the approach direction phi (Fig. 6)."""
    start, target = np.array([0.06, 0.06]), np.array([0.0, 0.12])
    for phi in reaching.PAPER_PHIS_DEG:
        path = reaching.bezier_path(start, target, phi)
        assert np.allclose(path[0], start) and np.allclose(path[-1], target)
        end_dir = reaching.approach_direction(path[-2], path[-1])
        assert abs((end_dir - phi + 180) % 360 - 180) < 0.5


def test_path_rejected_at_joint_limit():
    """A path that would need a joint past its limit is rejected in internal simulation and ends
    halfway (Fig. 15 left), while a path inside the workspace is accepted and stays in limits."""
    c = pa.PlanarArmConfig()
    lim = np.radians([c.shoulder_limits_deg, c.elbow_limits_deg])
    hand = reaching.hand_effector(c.l1, c.l2)
    theta0 = np.radians([30.0, 100.0])
    start = hand.forward(theta0)
    # a target behind-right of the shoulder needs theta1 below the -30 deg shoulder limit
    far = reaching.plan_paths(hand, theta0, start, (0.15, -0.05), limits=lim, phis_deg=(90.0,))[0]
    assert not far.feasible and far.reason == "joint_limit"
    assert np.all(far.theta >= lim[:, 0]) and np.all(far.theta <= lim[:, 1])
    assert far.t[-1] < 0.9 * far.duration_s  # ended halfway
    assert kinematics.reachable(np.array([0.15, -0.05]), c.l1, c.l2)  # reachable without limits
    # beyond the arm's length the path cannot be followed (joint speeds diverge near straight)
    out = reaching.plan_paths(hand, theta0, start, (0.0, 0.26), limits=lim, phis_deg=(90.0,))[0]
    assert not out.feasible and out.reason in ("too_fast", "singular", "joint_limit")
    near = reaching.plan_paths(hand, theta0, start, HAND_TARGET, limits=lim, phis_deg=(60.0,))[0]
    assert near.feasible
    assert np.all(near.theta >= lim[:, 0]) and np.all(near.theta <= lim[:, 1])
    assert np.linalg.norm(hand.forward(near.theta[-1]) - np.asarray(HAND_TARGET)) < 1e-3


def test_decide_hand_stick_or_none():
    """Internal simulation picks the hand when it reaches, the stick when only the stick reaches,
    and reports a target no effector reaches."""
    c = pa.PlanarArmConfig()
    lim = np.radians([c.shoulder_limits_deg, c.elbow_limits_deg])
    hand = reaching.hand_effector(c.l1, c.l2)
    tool = reaching.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    theta0 = np.radians([60.0, 100.0])
    cands = [
        (hand, hand.forward(theta0)),
        (tool, kinematics.forward(theta0, c.l1, c.l2 + c.stick_length)),
    ]
    assert reaching.decide(cands, theta0, (-0.05, 0.12), limits=lim).effector == "hand"
    d = reaching.decide(cands, theta0, (-0.2, 0.18), limits=lim)
    assert d.effector == "stick_tip" and d.reachable_by == ["stick_tip"]
    none = reaching.decide(cands, theta0, (0.0, 0.40), limits=lim)
    assert none.effector is None and none.chosen is None
    zones = [
        reaching.reach_zone(t, c.l1, c.l2, c.stick_length, lim)
        for t in ((-0.05, 0.12), (-0.2, 0.18), (0.0, 0.40))
    ]
    assert zones == ["hand", "stick", "none"]


def test_babbling_moves_one_joint_at_a_time_and_recovers_jc(rig):
    """Joint babbling moves one joint at a time within limits, and the seen tip displacements over
    500 ms satisfy J_h^-1 dr_s = J_c dtheta with the theoretical J_c to 3% (eq. 13)."""
    arm, _, tracker = rig
    arm.reset(np.radians([60.0, 90.0]), stick=True)
    arm.hide_target()
    cmds = babbling.joint_babbling(arm.joint_angles(), arm.joint_limits, RngStreams(0)["protocol"])
    assert cmds.shape == (500, 2)
    moving = np.abs(np.diff(cmds, axis=0)) > 1e-9
    assert not np.any(moving.all(axis=1))
    assert np.all(cmds >= arm.joint_limits[:, 0]) and np.all(cmds <= arm.joint_limits[:, 1])
    rec = run_commands(arm, cmds, tracker=tracker, vision_every=10)
    pairs = babbling.babbling_samples(rec, every_s=0.5)
    c = arm.config
    x = np.linalg.solve(kinematics.jacobian(pairs["theta_mid"], c.l1, c.l2), pairs["dr"][..., None])
    jc = np.linalg.lstsq(pairs["dtheta"], x[..., 0], rcond=None)[0].T
    theory = kinematics.theoretical_jc(c.l2, c.stick_length)
    assert np.linalg.norm(jc - theory) / np.linalg.norm(theory) < 0.03


def test_swing_until_hits(rig):
    """Swinging the stick across the target ends with the requested number of switch hits."""
    arm, _, tracker = rig
    target = (-0.1, 0.25)
    arm.reset(stick=True, target_xy=target)
    c = arm.config
    centre = babbling.swing_centre(c.l1, c.l2 + c.stick_length, target, arm.joint_limits)
    rng = RngStreams(0)["protocol"]
    rec = babbling.swing_until_hits(arm, tracker, rng, theta_center=centre, n_hits=2, max_time_s=30)
    assert len(rec["hit_indices"]) == 2
    assert rec["switches"][rec["hit_indices"]].any(axis=1).all()
    assert set(rec["contact_geom"].tolist()) == {"", "stick"}
    # at each hit the seen tip is at the target's rim (target radius + stick radius)
    for k in rec["hit_indices"]:
        gap = np.linalg.norm(rec["vision"]["stick_tip"][k] - rec["vision"]["target"][k])
        assert gap < c.target_radius + c.stick_radius + 0.01


def test_gym_env_passes_check_env():
    """bodyschema/PlanarArm-v0 passes Gymnasium's environment checker."""
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env

    import bodyschema.envs  # noqa: F401

    env = gym.make("bodyschema/PlanarArm-v0", render_mode="rgb_array")
    try:
        check_env(env.unwrapped)
        obs, _ = env.reset(seed=3)
        assert env.observation_space.contains(obs)
        assert env.render().shape == (240, 320, 3)
    finally:
        env.close()


@pytest.mark.parametrize(
    "override",
    [
        {"stick_length": 0.0},
        {"stick_length": -0.05},
        {"shoulder_limits_deg": [-60.0, 180.0]},
        {"elbow_limits_deg": [0.0, 170.0]},
        {"initial_angles_deg": [-40.0, 90.0]},
    ],
)
def test_bad_parameters_raise_config_error(override):
    """A stick length <= 0 or a joint limit outside the servo travel raises ConfigError."""
    with pytest.raises(ConfigError):
        pa.PlanarArm(**override)
    with pytest.raises(ConfigError):
        apply_overrides(pa.PlanarArmConfig(), override)


def test_touch_switch_threshold_hysteresis_debounce():
    """Switches close above the threshold, open below the release force, and debounce."""
    sw = TouchSwitches(0.2, release_fraction=0.5, debounce=2)
    assert sw.update([0.3, 0.0]).tolist() == [False, False]  # one sample is not enough
    assert sw.update([0.3, 0.0]).tolist() == [True, False]
    assert sw.update([0.15, 0.0]).tolist() == [True, False]  # above release (0.1)
    sw.update([0.05, 0.0])
    assert sw.update([0.05, 0.0]).tolist() == [False, False]
    with pytest.raises(ConfigError):
        TouchSwitches(0.0)
    with pytest.raises(InputError):
        sw.update([np.nan, 0.0])


def test_controller_kinematics_match_models_and_mujoco(rig):
    """The reaching controller's J_h and forward map equal models.kinematics (eq. 9), and the
    forward map puts the hand and the stick tip where MuJoCo has them."""
    arm, _, _ = rig
    c = arm.config
    hand = reaching.hand_effector(c.l1, c.l2)
    tool = reaching.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    rng = RngStreams(2)["body"]
    for _ in range(20):
        th = rng.uniform(arm.joint_limits[:, 0], arm.joint_limits[:, 1])
        assert np.allclose(hand.jacobian(th), kinematics.jacobian(th, c.l1, c.l2))
        assert np.allclose(hand.forward(th), kinematics.forward(th, c.l1, c.l2))
        js = kinematics.tool_jacobian(th, c.l1, c.l2, c.stick_length)
        assert np.allclose(tool.jacobian(th), js)
        arm.reset(th, stick=True)
        truth = arm.true_positions()
        assert np.allclose(truth["hand"], kinematics.forward(th, c.l1, c.l2), atol=1e-9)
        tip = kinematics.tool_point(th, c.l1, c.l2, c.stick_length)
        assert np.allclose(truth["stick_tip"], tip, atol=1e-9)
