"""Tests of the tool-use robot: MJCF naming, determinism, the protocol's verbs, palm switches through
physics, the removable stick, parameter validation and the kinematics MuJoCo builds."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour import babbling, effectors, paths, reaching
from bodyschema.behaviour.calibration import calibrate_camera, marker_tracker
from bodyschema.behaviour.recording import run_commands
from bodyschema.config import apply_overrides
from bodyschema.embodiments import planar_arm as pa
from bodyschema.embodiments.base import Embodiment
from bodyschema.errors import ConfigError, InputError
from bodyschema.experiments.tool_use.grading import Witness
from bodyschema.models import kinematics
from bodyschema.perception.approach import approach_direction
from bodyschema.rng import RngStreams

DT = 0.05  # s, control period
HAND_TARGET = (0.0, 0.12)  # reachable by hand from all four paper directions
STICK_TARGET = (-0.22, 0.12)  # beyond the hand's reach (0.20 m), within the stick's


@pytest.fixture(scope="module")
def rig():
    """One arm, its calibration and tracker for the whole module."""
    arm = pa.PlanarArm()
    cal = calibrate_camera(arm)
    tracker = marker_tracker(arm, cal)
    yield arm, cal, tracker
    arm.close()


def _effectors(arm):
    c = arm.config
    hand = effectors.hand_effector(c.l1, c.l2)
    tool = effectors.tool_effector(c.l1, c.l2, kinematics.theoretical_jc(c.l2, c.stick_length))
    return hand, tool


def _reach(arm, tracker, effector, target, phi, stick, *, hide_target=False):
    """Place the arm for an approach along ``phi``, plan by internal simulation, execute."""
    c = arm.config
    l_eff = c.l2 + (c.stick_length if stick else 0.0)
    found = paths.find_start(c.l1, l_eff, target, phi, arm.joint_limits)
    assert found is not None
    arm.reset(found[1], stick=stick, target_xy=target)
    seen = tracker.positions(arm.camera_frame())
    plan = reaching.plan_paths(
        effector,
        arm.joint_angles(),
        seen[effector.name],
        seen["target"],
        limits=arm.joint_limits,
        speed=0.08,
        phis_deg=(phi,),
    )[0]
    assert plan.feasible, plan.reason
    if hide_target:
        arm.hide_target()
    events = []

    def on_step(k, sample, frame):
        events.extend((k, e) for e in arm.contact_events)

    log = reaching.execute(arm, plan, tracker, control_dt=DT, hold_s=0.5, on_step=on_step)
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


def test_the_lit_scene_casts_shadows_and_the_flat_one_does_not(rig):
    """The default scene is lit by a lamp that casts shadows (512 map) onto matte markers; 'flat' has
    emissive markers and no shadows; both have multisampling off and give (240, 320, 3) uint8 frames."""
    arm, _, _ = rig
    q = arm.model.vis.quality
    assert q.shadowsize == 512 and q.offsamples == 0 and arm.model.light("lamp").castshadow
    marker = arm.model.geom("hand_marker")
    assert arm.model.mat_emission[marker.matid[0]] == 0
    frame = arm.camera_frame()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    with pa.PlanarArm(lighting="flat") as flat:
        assert flat.model.vis.quality.shadowsize == 0 and flat.model.nlight == 0
        assert flat.model.mat_emission[flat.model.geom("hand_marker").matid[0]] == 1


def test_follows_the_embodiment_protocol_and_move_is_step_for_a_duration():
    """The arm is an Embodiment; move(cmd, d) equals setting the command and step(steps_for(d)),
    bit for bit, and time advances by the physics steps taken."""
    runs = []
    for use_move in (True, False):
        with pa.PlanarArm() as arm:
            assert isinstance(arm, Embodiment)
            arm.reset(stick=True, target_xy=(-0.05, 0.25))
            q = arm.joint_angles()
            for k in range(20):
                cmd = q + [0.01 * k, -0.005 * k]
                if use_move:
                    arm.move(cmd, DT)
                else:
                    arm.move(cmd, arm.timestep)  # one physics step with the new command ...
                    arm.step(arm.steps_for(DT) - 1)  # ... then the rest of the period
            assert arm.time == pytest.approx(20 * arm.steps_for(DT) * arm.timestep)
            runs.append(arm.data.qpos.copy())
    assert np.array_equal(runs[0], runs[1])


def test_same_commands_same_trajectory():
    """Two robots given the same seeded babbling commands follow bit-identical trajectories."""
    runs = []
    for _ in range(2):
        with pa.PlanarArm() as arm:
            arm.reset(stick=True, target_xy=(-0.05, 0.25))
            cmds = babbling.joint_babbling(
                arm.joint_angles(),
                arm.joint_limits,
                RngStreams(7)["protocol"],
                babbling.BabblingConfig(duration_s=3.0),
                control_dt=DT,
            )
            rec = run_commands(arm, cmds, control_dt=DT)
            runs.append((rec["theta_meas"], rec["switch_forces"], arm.data.qpos.copy()))
    for a, b in zip(runs[0], runs[1], strict=True):
        assert np.array_equal(a, b)


def test_switches_silent_while_moving_without_contact(rig):
    """Babbling and swinging with the target removed never closes a switch nor loads a pad."""
    arm, _, _ = rig
    rng = RngStreams(1)["protocol"]
    for stick in (False, True):
        arm.reset(stick=stick)
        arm.hide_target()
        cmds = babbling.joint_babbling(
            arm.joint_angles(), arm.joint_limits, rng, babbling.BabblingConfig(duration_s=10.0), control_dt=DT
        )
        swing = babbling.swing_commands(arm.joint_angles(), arm.joint_limits, rng, control_dt=DT)
        cmds = np.vstack([cmds, [next(swing) for _ in range(200)]])
        witness = Witness(arm)
        rec = run_commands(witness, cmds, control_dt=DT)
        assert not rec["switches"].any()
        assert rec["switch_forces"].max() == 0.0
        assert (witness.grade(rec).contact_geom == "").all()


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
    seen_phi = approach_direction(log["vision"]["hand"][k], log["vision"]["target"][k])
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
    witness = Witness(arm)
    log, events = _reach(witness, tracker, tool, STICK_TARGET, phi, stick=True)
    truth = witness.grade(log)
    k = log["touch_index"]
    assert k > 0
    step, first = events[0]
    assert first.geom == "stick"
    tip = truth.positions["stick_tip"][step]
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
    witness = Witness(arm)
    rec = run_commands(witness, log["theta_cmd"], tracker=tracker, control_dt=DT)
    assert not rec["switches"].any() and (witness.grade(rec).contact_geom == "").all()
    assert np.isnan(rec["vision"]["stick_tip"]).all()
    assert np.isfinite(rec["vision"]["hand"]).all()
    arm.hold_stick(True)


def test_target_placement_is_what_was_set(rig):
    """target_placement() returns the set position, and None while the target is hidden."""
    arm, _, _ = rig
    arm.set_target((0.05, 0.2))
    assert np.allclose(arm.target_placement(), (0.05, 0.2))
    arm.hide_target()
    assert arm.target_placement() is None
    arm.reset()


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


def test_bad_command_raises_input_error(rig):
    """A command that is not two finite angles is refused before the physics moves."""
    arm, _, _ = rig
    t0 = arm.time
    for bad in ([0.1], [np.nan, 0.0]):
        with pytest.raises(InputError):
            arm.move(np.asarray(bad), DT)
    assert arm.time == t0


def test_controller_kinematics_match_models_and_mujoco(rig):
    """The reaching controller's J_h and forward map equal models.kinematics (eq. 9), and the
    forward map puts the hand and the stick tip where MuJoCo has them."""
    arm, _, _ = rig
    c = arm.config
    hand, tool = _effectors(arm)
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
