"""Tests of the person demonstrator's body: its MJCF, its place in the scene, its hands' geometry."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema._mujoco import mujoco
from bodyschema.embodiments.humanoid import HeadCameraConfig, Humanoid
from bodyschema.embodiments.humanoid_scene import scene_xml
from bodyschema.embodiments.person_mjcf import ARM_JOINTS, FINGER_JOINTS, FINGERS, HANDS, closure_angles
from bodyschema.errors import ConfigError, UnknownNameError


@pytest.fixture(scope="module")
def body():
    b = Humanoid(HeadCameraConfig(width=160, height=120), demonstrator="person")
    yield b
    b.close()


def _person_ids(m: mujoco.MjModel, kind: mujoco.mjtObj, count: int, body_of) -> list[int]:
    root = m.body("person").id
    out = []
    for i in range(count):
        b = body_of(i)
        while b not in (0, root):
            b = int(m.body_parentid[b])
        if b == root:
            out.append(i)
    return out


def test_every_person_element_is_named_and_counted(body):
    """Every body, joint, geom and site of the person is named; 7 arm and 11 hand joints a side."""
    m = body.model
    bodies = _person_ids(m, mujoco.mjtObj.mjOBJ_BODY, m.nbody, lambda i: i)
    joints = _person_ids(m, mujoco.mjtObj.mjOBJ_JOINT, m.njnt, lambda i: int(m.jnt_bodyid[i]))
    geoms = _person_ids(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom, lambda i: int(m.geom_bodyid[i]))
    sites = _person_ids(m, mujoco.mjtObj.mjOBJ_SITE, m.nsite, lambda i: int(m.site_bodyid[i]))
    for ids, get in ((bodies, m.body), (joints, m.joint), (geoms, m.geom), (sites, m.site)):
        assert ids and all(get(i).name for i in ids)
    assert len(joints) == 2 * (7 + 11)
    assert all(m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE for j in joints)
    for h in HANDS:
        for j in (*ARM_JOINTS, *FINGER_JOINTS):
            name = f"person_{h[0]}_{j}"
            assert m.actuator(f"{name}_servo").trnid[0] == m.joint(name).id
        for f in FINGERS:
            assert m.sensor(f"person_{h[0]}_{f}_touch").type == mujoco.mjtSensor.mjSENS_TOUCH
    assert m.body("person_r_thumb_metacarpal").id in bodies  # an opposable thumb on each hand
    assert m.body("person_l_thumb_metacarpal").id in bodies


def test_only_the_hands_collide_and_never_with_each_other(body):
    """Torso and arms are visual; hand geoms meet objects, table and robot but no person geom."""
    m = body.model
    geoms = _person_ids(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom, lambda i: int(m.geom_bodyid[i]))
    touching = [g for g in geoms if m.geom_contype[g] or m.geom_conaffinity[g]]
    hands = {m.body(f"person_{h[0]}_hand").id for h in HANDS}

    def in_hand(g: int) -> bool:
        b = int(m.geom_bodyid[g])
        while b and b not in hands:
            b = int(m.body_parentid[b])
        return b in hands

    def collide(a: int, b: int) -> bool:
        return bool(m.geom_contype[a] & m.geom_conaffinity[b] or m.geom_contype[b] & m.geom_conaffinity[a])

    assert touching and all(in_hand(g) for g in touching)
    for a in touching:
        assert not any(collide(a, b) for b in touching)
        assert collide(a, m.geom("ball").id) and collide(a, m.geom("table").id)


def test_closing_brings_thumb_and_fingers_round_the_grasp_point(body):
    """Closing shrinks the thumb-index gap monotonically; half closed, the grasp point lies between them."""
    m, d = body.model, mujoco.MjData(body.model)
    body.person.data = d
    try:
        body.person.reset()
        gaps, between = [], []
        for c in np.linspace(0.0, 1.0, 11):
            d.qpos[body.person._fq["right"]] = closure_angles(c)
            mujoco.mj_kinematics(m, d)
            thumb = d.site_xpos[m.site("person_r_thumb_pad").id]
            index = d.site_xpos[m.site("person_r_index_pad").id]
            g = body.person.grasp_point("right")
            gaps.append(float(np.linalg.norm(index - thumb)))
            t = np.clip(np.dot(g - thumb, index - thumb) / np.dot(index - thumb, index - thumb), 0, 1)
            between.append(float(np.linalg.norm(thumb + t * (index - thumb) - g)))
    finally:
        body.person.data = body.data
    assert np.all(np.diff(gaps) < 0)
    assert gaps[0] > 0.09 and gaps[-1] < 0.04
    assert min(between[5:9]) < 0.015


def test_person_in_the_scene(body):
    """The person replaces the twin arm: 'human' names it for shoulder and labels; the twin keeps its arm."""
    body.reset(objects={"ball": (-0.06, 0.0)})
    assert "human" not in body.arms and body.shoulder("human")[0].shape == (3,)
    with pytest.raises(UnknownNameError):
        body.joint_angles("human")
    assert (body.segmentation() == 2).any()
    for h in HANDS:
        p = body.person.grasp_point(h)
        assert 0.1 < p[2] < 0.2 and body.person.pad_forces(h).shape == (5,)
        assert np.all(body.person.pad_forces(h) == 0.0)  # the hands rest free of everything
    twin = Humanoid(HeadCameraConfig(width=64, height=48))
    try:
        assert twin.person is None and "human" in twin.arms
    finally:
        twin.close()


def test_unknown_demonstrator_is_a_config_error():
    """A demonstrator that is neither twin nor person is refused with one clear error."""
    with pytest.raises(ConfigError, match="demonstrator 'robot'"):
        scene_xml(160, 120, 50.0, "opposite", (0.9, 0.7, 0.5), (0.2, 0.2, 0.2), demonstrator="robot")


@pytest.mark.parametrize("side", ["opposite", "left", "right"])
def test_at_rest_the_person_touches_nothing(side):
    """At rest, in every stance, the person's hands keep 2 cm from the robot, the objects and the mug."""
    from bodyschema.embodiments.humanoid import SceneConfig

    b = Humanoid(
        HeadCameraConfig(width=64, height=48),
        side=side,
        demonstrator="person",
        scene=SceneConfig(distractor=True),
    )
    try:
        b.reset()
        m, d = b.model, b.data
        person = [g for g in range(m.ngeom) if b._geom_label[g] == 2 and m.geom_contype[g]]
        others = [
            g
            for g in range(m.ngeom)
            if (b._geom_label[g] == 1 or b._geom_label[g] >= 3) and m.geom_contype[g]
        ]
        others.append(m.geom("distractor").id)
        gap = min(mujoco.mj_geomDistance(m, d, a, c, 0.5, np.zeros(6)) for a in person for c in others)
        assert gap > 0.02
    finally:
        b.close()
