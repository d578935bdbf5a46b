"""The person demonstrator as MJCF: a torso, a head, two seven-joint arms and two five-fingered hands.

The person is a human body, not the robot's twin: its own proportions (an adult's, scaled to the
table), joints and hands.  Each arm has a shoulder (yaw, pitch, humeral roll), an elbow, forearm
pronation and a wrist (flexion, deviation): seven hinges.  Each hand has a palm, four fingers of
two phalanges (knuckle and middle joint) and an opposable thumb (opposition, knuckle, end joint):
eleven hinges.  Every hinge has a position servo.  Each distal phalanx carries a touch site on its
pad (``<touch>`` sums the normal contact force in it).

Frames: the person's root frame has +x forward (towards the table centre), +y to its left, +z up;
at zero angles an arm points forward, horizontal, palm down, fingers straight.  The left side is
the right side mirrored (positions y -> -y, hinge axes (x, y, z) -> (-x, y, -z)), so equal angles
give mirror postures.

Contacts are kept cheap: only the hands collide (``contype=2``, ``conaffinity=1``: with the
objects, the table and the robot, never with the person's own parts); torso, head, upper arms and
forearms are visual only.  Pads have ``condim=4`` (torsional friction holds a grasped object).

:func:`person_parts` gives the MJCF fragments for the humanoid scene; :func:`kinematic_xml` gives
the person's arms alone (no fingers, no actuators) for inverse kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "HANDS",
    "ARM_JOINTS",
    "FINGERS",
    "FINGER_JOINTS",
    "PersonGeometry",
    "PERSON",
    "REST_POSTURE",
    "PersonParts",
    "person_parts",
    "kinematic_xml",
    "closure_angles",
    "joint_name",
]

HANDS = ("right", "left")
ARM_JOINTS = ("sh_yaw", "sh_pitch", "sh_roll", "elbow", "pronation", "wrist_flex", "wrist_dev")
FINGERS = ("thumb", "index", "middle", "ring", "little")
FINGER_JOINTS = (
    "thumb_opp",
    "thumb_mcp",
    "thumb_ip",
    *(f"{f}_{j}" for f in FINGERS[1:] for j in ("mcp", "pip")),
)

# Joint ranges of the right arm [rad] (the left mirrors them); wide enough for reaching on a table.
_ARM_RANGE = {
    "sh_yaw": (-1.7, 1.4),  # + swings the arm across the body
    "sh_pitch": (-1.3, 2.3),  # + lowers the arm
    "sh_roll": (-1.7, 1.7),  # humeral rotation
    "elbow": (0.0, 2.5),  # flexion (+ lifts the forearm)
    "pronation": (-1.6, 1.6),
    "wrist_flex": (-1.2, 1.3),  # + bends the hand palmwards
    "wrist_dev": (-0.6, 0.6),
}
_ARM_AXIS = {  # right arm, in its (unrotated) body frames
    "sh_yaw": (0, 0, 1),
    "sh_pitch": (0, 1, 0),
    "sh_roll": (1, 0, 0),
    "elbow": (0, -1, 0),
    "pronation": (1, 0, 0),
    "wrist_flex": (0, 1, 0),
    "wrist_dev": (0, 0, 1),
}
_ARM_KP = {  # position servo stiffness [N m / rad]
    "sh_yaw": 220,
    "sh_pitch": 260,
    "sh_roll": 160,
    "elbow": 180,
    "pronation": 40,
    "wrist_flex": 40,
    "wrist_dev": 30,
}
_FINGER_RANGE = {  # [rad]; tmcp and ip are the thumb's knuckle and end joint
    "opp": (0.0, 1.7),
    "mcp": (-0.4, 1.6),
    "pip": (0.0, 1.9),
    "tmcp": (-0.2, 1.0),
    "ip": (0.0, 1.3),
}


@dataclass(frozen=True)
class PersonGeometry:
    """The person's proportions [m]: an adult's arm, a little long for a table 0.9 m deep."""

    upper: float = 0.31  # shoulder to elbow
    fore: float = 0.27  # elbow to wrist
    palm: float = 0.09  # wrist to knuckles
    palm_half_width: float = 0.042
    shoulder_half_width: float = 0.18
    shoulder_forward: float = 0.10  # the shoulders lean this far ahead of the torso centre
    shoulder_height: float = 0.32  # above the table top
    torso_radius: float = 0.48  # torso centre from the table centre
    grasp: tuple[float, float, float] = (0.085, 0.022, -0.058)  # grasp point in the hand frame


PERSON = PersonGeometry()

# Finger lengths (proximal, distal) and radius [m], and knuckle y in the right hand (thumb at +y).
_FINGER_DIMS = {
    "index": (0.045, 0.042, 0.0085, 0.027),
    "middle": (0.048, 0.045, 0.0085, 0.009),
    "ring": (0.045, 0.042, 0.0082, -0.009),
    "little": (0.036, 0.033, 0.0075, -0.026),
}
_THUMB = {"base": (0.022, 0.034, -0.012), "dir": (0.139, 0.990, 0.0), "lengths": (0.03, 0.028, 0.027)}
_THUMB_R = 0.0095

# A rest posture of the right arm (the left mirrors it): hand in front of the shoulder, above the table.
REST_POSTURE = np.array([-1.48, 0.83, -1.42, 2.38, 1.02, 0.65, 0.48])


def joint_name(hand: str, joint: str) -> str:
    """The MJCF name of ``joint`` (an arm or finger joint) of the person's ``hand`` side."""
    return f"person_{hand[0]}_{joint}"


def closure_angles(closure: float) -> np.ndarray:
    """Finger joint angles (:data:`FINGER_JOINTS` order) [rad] of a hand closed by ``closure``.

    ``closure`` 0 is the open pre-shape of a grasp (fingers straight and spread up a little, thumb
    half opposed), 1 a fist.  Values are clipped to [-0.3, 1.2].
    """
    c = float(np.clip(closure, -0.3, 1.2))
    thumb = [1.0 + 0.6 * c, 0.9 * c, 1.0 * c]
    finger = [-0.25 + 1.45 * c, 0.1 + 1.2 * c]
    return np.array(thumb + finger * 4)


def _mirror(v: tuple[float, ...], hand: str, axis: bool = False) -> str:
    x, y, z = v
    if hand == "left":
        x, y, z = (-x, y, -z) if axis else (x, -y, z)
    return f"{x:.5g} {y:.5g} {z:.5g}"


def _finger_xml(hand: str, name: str) -> str:
    p, d, r, y = _FINGER_DIMS[name]
    n = f"person_{hand[0]}_{name}"
    lo, hi = _FINGER_RANGE["mcp"]
    lo2, hi2 = _FINGER_RANGE["pip"]
    return (
        f'<body name="{n}_proximal" pos="{_mirror((PERSON.palm, y, -0.004), hand)}">'
        f'<joint name="{n}_mcp" class="person_finger" axis="0 1 0" range="{lo} {hi}"/>'
        f'<geom name="{n}_proximal" class="person_phalanx" fromto="0 0 0 {p} 0 0" size="{r}"/>'
        f'<body name="{n}_distal" pos="{p} 0 0">'
        f'<joint name="{n}_pip" class="person_finger" axis="0 1 0" range="{lo2} {hi2}"/>'
        f'<geom name="{n}_distal" class="person_pad" fromto="0 0 0 {d - r} 0 0" size="{r}"/>'
        f'<site name="{n}_pad" class="person_pad" fromto="{0.3 * d} 0 {-0.2 * r} {d - r} 0 {-0.2 * r}" '
        f'size="{r + 0.003}"/>'
        "</body></body>"
    )


def _thumb_xml(hand: str) -> str:
    n = f"person_{hand[0]}_thumb"
    l1, l2, l3 = _THUMB["lengths"]
    d = np.array(_THUMB["dir"])
    opp_axis = _mirror((-1, 0, 0), hand, axis=True)
    flex_axis = _mirror((0, 0, -1), hand, axis=True)
    seg = [_mirror(tuple(d * length), hand) for length in (l1, l2, l3)]
    tip = _mirror(tuple(d * (l3 - _THUMB_R)), hand)
    pad0 = _mirror(tuple(d * 0.3 * l3), hand)
    r = _THUMB_R
    lo, hi = _FINGER_RANGE["opp"]
    lo2, hi2 = _FINGER_RANGE["tmcp"]
    lo3, hi3 = _FINGER_RANGE["ip"]
    return (
        f'<body name="{n}_metacarpal" pos="{_mirror(_THUMB["base"], hand)}">'
        f'<joint name="{n}_opp" class="person_finger" axis="{opp_axis}" range="{lo} {hi}"/>'
        f'<geom name="{n}_metacarpal" class="person_phalanx" fromto="0 0 0 {seg[0]}" size="{r + 0.002}"/>'
        f'<body name="{n}_proximal" pos="{seg[0]}">'
        f'<joint name="{n}_mcp" class="person_finger" axis="{flex_axis}" range="{lo2} {hi2}"/>'
        f'<geom name="{n}_proximal" class="person_phalanx" fromto="0 0 0 {seg[1]}" size="{r}"/>'
        f'<body name="{n}_distal" pos="{seg[1]}">'
        f'<joint name="{n}_ip" class="person_finger" axis="{flex_axis}" range="{lo3} {hi3}"/>'
        f'<geom name="{n}_distal" class="person_pad" fromto="0 0 0 {tip}" size="{r}"/>'
        f'<site name="{n}_pad" class="person_pad" fromto="{pad0} {tip}" size="{r + 0.003}"/>'
        "</body></body></body>"
    )


def _arm_xml(hand: str, fingers: bool) -> str:
    g = PERSON
    h = hand[0]
    side = 1.0 if hand == "left" else -1.0
    shoulder = f"{g.shoulder_forward} {side * g.shoulder_half_width} {g.shoulder_height}"

    def joints(names: tuple[str, ...]) -> str:
        return "".join(
            f'<joint name="person_{h}_{j}" class="person_arm" axis="{_mirror(_ARM_AXIS[j], hand, True)}" '
            f'range="{_ARM_RANGE[j][0]} {_ARM_RANGE[j][1]}"/>'
            for j in names
        )

    hand_parts = "".join(_finger_xml(hand, f) for f in FINGERS[1:]) + _thumb_xml(hand) if fingers else ""
    return (
        f'<body name="person_{h}_upper_arm" pos="{shoulder}" gravcomp="1">'
        f"{joints(ARM_JOINTS[:3])}"
        f'<geom name="person_{h}_upper_arm" class="person_sleeve" fromto="0 0 0 {g.upper} 0 0" size="0.045"'
        ' mass="1.6"/>'
        f'<body name="person_{h}_forearm" pos="{g.upper} 0 0" gravcomp="1">{joints(ARM_JOINTS[3:4])}'
        f'<geom name="person_{h}_forearm" class="person_sleeve" fromto="0 0 0 {g.fore - 0.02} 0 0" '
        'size="0.036" mass="1.0"/>'
        f'<geom name="person_{h}_wrist" class="person_skin_visual" fromto="{g.fore - 0.03} 0 0 {g.fore} 0 0" '
        'size="0.026"/>'
        f'<body name="person_{h}_hand" pos="{g.fore} 0 0" gravcomp="1">{joints(ARM_JOINTS[4:])}'
        f'<geom name="person_{h}_palm" class="person_palm" pos="{g.palm / 2} 0 0" '
        f'size="{g.palm / 2} {g.palm_half_width} 0.013"/>'
        f'<site name="person_{h}_grasp" pos="{_mirror(g.grasp, hand)}" size="0.005" rgba="0 0 0 0"/>'
        f"{hand_parts}</body></body></body>"
    )


def _defaults() -> str:
    """Default classes of the person (colours come from its materials)."""
    vis = 'contype="0" conaffinity="0" group="1"'
    touch = 'contype="2" conaffinity="1" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.9 0.95 0.001"'
    return f"""
    <default class="person">
      <default class="person_arm"><joint type="hinge" damping="6" armature="0.05"/></default>
      <default class="person_finger"><joint type="hinge" damping="0.05" armature="0.002"/></default>
      <default class="person_sleeve"><geom type="capsule" material="person_sleeve" {vis}/></default>
      <default class="person_skin_visual"><geom type="capsule" material="person_skin" {vis}/></default>
      <default class="person_palm">
        <geom type="box" material="person_glove" {touch} condim="3" mass="0.35"/>
      </default>
      <default class="person_phalanx">
        <geom type="capsule" material="person_glove" {touch} condim="3" mass="0.015"/>
      </default>
      <default class="person_pad">
        <geom type="capsule" material="person_glove" {touch} condim="4" mass="0.01"/>
        <site type="capsule" rgba="0 0 0 0"/>
      </default>
    </default>"""


def _materials(skin: str, glove: str, sleeve: str) -> str:
    return (
        f'    <material name="person_skin" rgba="{skin}" specular="0.15" shininess="0.2"/>\n'
        f'    <material name="person_glove" rgba="{glove}" specular="0.15" shininess="0.2"/>\n'
        f'    <material name="person_sleeve" rgba="{sleeve}" specular="0.05" shininess="0.05"/>\n'
    )


@dataclass(frozen=True)
class PersonParts:
    """The person's MJCF fragments for a scene: materials, defaults, body, actuators and sensors."""

    materials: str
    defaults: str
    body: str
    actuators: str
    sensors: str


def _root_xml(pos: np.ndarray, yaw: float, fingers: bool) -> str:
    g = PERSON
    x, y, z = (float(v) for v in pos)
    return (
        f'<body name="person" pos="{x:.4f} {y:.4f} {z:.4f}" euler="0 0 {yaw:.5f}" childclass="person">'
        f'<geom name="person_torso" class="person_sleeve" type="box" pos="0 0 {g.shoulder_height - 0.16}" '
        f'size="0.09 {g.shoulder_half_width - 0.01} 0.2"/>'
        f'<geom name="person_shoulders" class="person_sleeve" fromto="{g.shoulder_forward - 0.04} '
        f"{-g.shoulder_half_width} {g.shoulder_height} {g.shoulder_forward - 0.04} {g.shoulder_half_width} "
        f'{g.shoulder_height}" size="0.05"/>'
        f'<geom name="person_neck" class="person_skin_visual" fromto="0 0 {g.shoulder_height} 0.02 0 '
        f'{g.shoulder_height + 0.1}" size="0.04"/>'
        f'<geom name="person_head" class="person_skin_visual" type="ellipsoid" pos="0.04 0 '
        f'{g.shoulder_height + 0.2}" size="0.085 0.075 0.11"/>'
        f"{''.join(_arm_xml(h, fingers) for h in HANDS)}</body>"
    )


def person_parts(pos: np.ndarray, yaw: float, skin: str, glove: str, sleeve: str) -> PersonParts:
    """The person standing at ``pos`` (its root on the table top) facing ``yaw`` [rad].

    Args:
        pos: The root (torso centre at table height), world (3,) [m].
        yaw: Heading of the person's forward axis [rad].
        skin: Face and wrist colour, rgba text.
        glove: The hands' colour (skin, or a glove), rgba text.
        sleeve: Sleeve and shirt colour, rgba text.
    """
    acts, sens = [], []
    for hand in HANDS:
        for j in ARM_JOINTS:
            n = joint_name(hand, j)
            kp = _ARM_KP[j]
            acts.append(
                f'<position name="{n}_servo" joint="{n}" kp="{kp}" kv="{0.1 * kp:.1f}" forcerange="-60 60"/>'
            )
        for j in FINGER_JOINTS:
            n = joint_name(hand, j)
            kp = 1.2 if j.startswith("thumb") else 0.8
            acts.append(f'<position name="{n}_servo" joint="{n}" kp="{kp}" kv="0.02" forcerange="-0.8 0.8"/>')
        for f in FINGERS:
            sens.append(f'<touch name="person_{hand[0]}_{f}_touch" site="person_{hand[0]}_{f}_pad"/>')
    return PersonParts(
        materials=_materials(skin, glove, sleeve),
        defaults=_defaults(),
        body=_root_xml(pos, yaw, fingers=True),
        actuators="\n    ".join(acts),
        sensors="\n    ".join(sens),
    )


def kinematic_xml(pos: np.ndarray, yaw: float) -> str:
    """The person's arms and palms alone, at ``pos`` facing ``yaw``: the model its IK solves on.

    Same frames and joints as in the scene (:func:`person_parts`), no fingers, actuators or sensors.
    """
    grey = "0.5 0.5 0.5 1"
    return f"""<mujoco model="person_kinematics">
  <compiler angle="radian" autolimits="true"/>
  <asset>{_materials(grey, grey, grey)}</asset>
  <default>{_defaults()}</default>
  <worldbody>{_root_xml(pos, yaw, fingers=False)}</worldbody>
</mujoco>"""
