"""Tests of the humanoid embodiment: readings, the reaching synergy, camera geometry, the grasp reflex."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.behaviour.synergies import SynergyController, action_code
from bodyschema.embodiments.humanoid import ARMS, HOME_POINTS, OBJECTS, WORKSPACE, HeadCameraConfig, Humanoid
from bodyschema.envs.humanoid import HumanoidEnv
from bodyschema.errors import ConfigError, UnknownNameError


@pytest.fixture(scope="module")
def body():
    b = Humanoid(HeadCameraConfig(width=160, height=120))
    yield b
    b.close()


def test_readings_have_shapes_and_are_finite(body):
    """Every named reading exists with its documented shape and finite values."""
    body.reset(objects={"ball": (-0.06, 0.0)})
    body.step(50)
    for arm in ARMS:
        assert body.joint_angles(arm).shape == (4,) and np.all(np.isfinite(body.joint_angles(arm)))
        assert body.joint_velocities(arm).shape == (4,)
        assert body.finger_touch(arm).shape == (2, 3)
        assert body.finger_opening(arm).shape == (2,)
    frame = body.camera_frame()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    seg = body.segmentation()
    assert set(np.unique(seg)) <= {0, 1, 2, 3, 4, 5} and (seg == 1).any() and (seg == 3).any()


def test_posture_reaches_the_commanded_point(body):
    """The built-in reaching synergy puts the grasp point where asked (hand down), within 5 mm."""
    p = np.array([-0.05, 0.02, 0.05])
    body.reset(arms={"left": body.posture_at("left", p)})
    assert np.linalg.norm(body.grasp_point("left") - p) < 0.005


def test_projection_agrees_with_the_segmentation(body):
    """A world point projects onto the pixels the renderer labels as that object."""
    body.reset(objects={"ball": (-0.06, 0.0)})
    u, v = body.project(body.object_position("ball"))[0]
    assert body.segmentation()[int(round(v)), int(round(u))] == 3 + OBJECTS.index("ball")


def test_same_commands_same_trajectory(body):
    """Same state and commands give the same trajectory, bit for bit."""
    out = []
    for _ in range(2):
        body.reset(objects={"box": (-0.06, 0.01)})
        body.set_arm_target("left", body.posture_at("left", np.array([-0.06, 0.01, 0.1])))
        body.step(300)
        out.append(np.r_[body.joint_angles("left"), body.object_position("box")])
    np.testing.assert_array_equal(out[0], out[1])


def test_grasp_reflex_holds_the_ball_by_touch(body):
    """Hold: the fingers lock on touch (both fingers feel the ball) and the ball leaves the table in hand."""
    body.reset(objects={"ball": (-0.06, 0.0)})
    home = body.synergy_coords("left", HOME_POINTS["left"])
    ctl = SynergyController(
        body, "left", lambda c: body.posture("left", *c), home, metric=np.array([0.3, 1, 1])
    )
    target = body.synergy_coords("left", body.object_position("ball"))
    ctl.start(action_code("hold"), lambda s, c: target[:2])
    touched = False
    for _ in range(600):
        ctl.update(0.02)
        body.step(10)
        touched |= bool(np.all(body.finger_touch("left").sum(axis=1) > 0.05))
        if ctl.done:
            break
    assert touched and ctl.holding
    assert body.holder("ball") == "left" and body.object_position("ball")[2] > 0.06


def test_bad_construction_is_a_clear_error():
    """An unknown side, a bad colour or an unknown arm name raise BodySchemaError subclasses."""
    with pytest.raises(ConfigError):
        Humanoid(side="under")
    with pytest.raises(ConfigError):
        Humanoid(human_rgba=(2.0, 0.0, 0.0))
    with pytest.raises(UnknownNameError):
        Humanoid.parking("teapot")


def test_camera_is_an_attached_sensor():
    """The head camera is a Camera attached to the body: its frames, closed with the body."""
    with Humanoid() as b:
        assert b.camera_frame().shape == (120, 160, 3)
        assert b.camera.frames_rendered == 1
    assert b.camera._renderer is None


def test_workspace_is_in_view(body):
    """The workspace centre (where objects are put) projects well inside the head camera's image."""
    u, v = body.project(np.array([*WORKSPACE, 0.0]))[0]
    assert 0.25 * 160 < u < 0.75 * 160 and 0.25 * 120 < v < 0.75 * 120


def test_env_rejects_a_bad_camera_size():
    """Humanoid-v0 with an image size outside the head camera's range is a ConfigError naming the key."""
    with pytest.raises(ConfigError, match="width"):
        HumanoidEnv(width=10)


def test_image_pipeline_gain_blur_and_noise():
    from bodyschema.embodiments.humanoid import image_pipeline

    frame = np.zeros((40, 40, 3), np.uint8)
    frame[:, 20:] = 100
    same = image_pipeline(frame, 1.0, 0.0, 0.0, None)
    assert np.array_equal(same, frame)
    bright = image_pipeline(frame, 2.0, 0.0, 0.0, None)
    assert bright[0, 30, 0] == 200 and image_pipeline(frame, 3.0, 0.0, 0.0, None)[0, 30, 0] == 255
    blurred = image_pipeline(frame, 1.0, 1.0, 0.0, None)
    assert 0 < blurred[5, 19, 0] < 100 and blurred[5, 0, 0] == 0  # the edge spreads, the far field stays
    noisy = image_pipeline(frame, 1.0, 0.0, 5.0, np.random.default_rng(0))
    diff = noisy[:, 25:].astype(float) - 100
    assert 4.0 < diff.std() < 6.0 and abs(diff.mean()) < 0.5


def test_lit_scene_casts_shadows_and_a_white_mug_is_scene_not_robot():
    from bodyschema.embodiments.humanoid import SceneConfig

    with Humanoid(HeadCameraConfig(), scene=SceneConfig(lighting="lit", distractor=True)) as lit:
        lit.reset()
        seg = lit.segmentation()
        mug = lit.model.geom("distractor").id
        frame = lit.camera_frame()
        assert lit.model.vis.quality.shadowsize == 512 and lit.model.light("sun").castshadow
        assert (lit.camera.segmentation(lit.data)[..., 0] == mug).any()  # the mug is in view
        assert not (seg[lit.camera.segmentation(lit.data)[..., 0] == mug] == 1).any()  # and not the robot
    with Humanoid(HeadCameraConfig()) as flat:
        flat.reset()
        assert flat.model.vis.quality.shadowsize == 0
        assert frame.std() > 0


def test_noise_needs_a_generator():
    with pytest.raises(ConfigError, match="noise"):
        Humanoid(HeadCameraConfig(noise_std=3.0))
