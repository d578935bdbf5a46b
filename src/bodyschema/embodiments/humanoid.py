"""A two-arm humanoid at a table, three objects, and a human demonstrator's arm (MuJoCo).

The body follows the paper's iCub in what matters for action mirroring: a head camera that looks
down at the table, two arms with a shoulder (yaw, pitch), an elbow and a wrist under position
servos, and two-finger hands whose inner finger pads carry three touch sensors each (the paper's
``T_ij``, finger ``i``, taxel ``j``).  A red ball, a green box and a blue bottle stand on the table.
A human demonstrator's arm and hand, with its own link lengths and appearance, enters from the
other side of the table; it is moved by its own position servos and acts on the objects only
through contacts and friction.

The class knows nothing of learning.  It moves when commanded and returns raw readings:

============================  ==============================================  ===========
reading                       meaning                                          shape
============================  ==============================================  ===========
``camera_frame()``            head camera RGB                                  (H, W, 3) u8
``segmentation()``            ground-truth labels (0 scene, 1 robot, 2 human,  (H, W) int
                              3 + k object k); for error measurement only
``joint_angles(arm)``         the arm's 4 joint angles [rad]                   (4,)
``joint_velocities(arm)``     their velocities [rad/s]                         (4,)
``finger_touch(arm)``         normal force on each taxel [N]                   (2, 3)
``finger_opening(arm)``       each finger's slide position [m]                 (2,)
``finger_velocities(arm)``    their velocities [m/s]                           (2,)
============================  ==============================================  ===========

Arms are named ``"left"``, ``"right"`` (the robot's) and ``"human"``.  Commands are joint
targets (``set_arm_target``) and finger openings (``set_fingers``); :meth:`posture` turns a
grasp-point location in an arm's own shoulder frame (yaw, horizontal reach, height) into joint
angles that keep the hand pointing down -- the reaching synergy built into the body.

World frame: origin on the table top at its centre, +x away from the robot, +z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bodyschema._mujoco import load_model, mujoco
from bodyschema.errors import ConfigError, UnknownNameError

__all__ = ["ArmGeometry", "Humanoid", "OBJECTS", "ARMS", "SIDES"]

_XML = Path(__file__).with_name("humanoid.xml")

ARMS = ("left", "right", "human")
OBJECTS = ("ball", "box", "bottle")
SIDES = {"opposite": 0.0, "left": 40.0, "right": -40.0}  # demonstrator azimuth about the table [deg]

TABLE_Z = 0.0  # table top height [m]

# Where each arm rests (its grasp point), world [m]: raised and to the arm's own left, in view.
HOME_POINTS = {
    "left": np.array([-0.10, 0.34, 0.10]),
    "right": np.array([-0.24, -0.20, 0.16]),
    "human": np.array([0.12, -0.40, 0.14]),
}


@dataclass(frozen=True)
class ArmGeometry:
    """Link lengths of an arm [m]: upper arm, forearm, palm, finger."""

    upper: float
    fore: float
    palm: float
    finger: float

    @property
    def hand(self) -> float:
        """Distance from the wrist axis to the grasp point between the fingers [m]."""
        return self.palm + 0.6 * self.finger


ROBOT_ARM = ArmGeometry(upper=0.18, fore=0.18, palm=0.05, finger=0.06)
HUMAN_ARM = ArmGeometry(upper=0.28, fore=0.26, palm=0.07, finger=0.07)

# Shoulder positions in world coordinates [m] (robot base at x=-0.40).
_ROBOT_BASE = np.array([-0.40, 0.0, 0.0])
_SHOULDER_OFFSET = {"left": np.array([0.14, 0.15, 0.13]), "right": np.array([0.14, -0.15, 0.13])}
_HEAD = np.array([-0.08, 0.0, 0.64])  # head (camera) position relative to the robot base [m]
_HUMAN_RADIUS = 0.36  # distance of the human shoulder from the table centre [m]
_HUMAN_HEIGHT = 0.30  # human shoulder height above the table [m]
_HUMAN_LATERAL = 0.06  # human shoulder offset to its left [m]

_OBJECT_XML = {
    "ball": '<geom name="ball" type="sphere" size="0.025" rgba="0.85 0.1 0.1 1" mass="0.06" '
    'condim="6" friction="1 0.01 0.01" solref="0.01 1"/>',
    "box": '<geom name="box" type="box" size="0.021 0.021 0.021" rgba="0.1 0.7 0.2 1" mass="0.06" '
    'condim="4" friction="1 0.01 0.001" solref="0.01 1"/>',
    "bottle": '<geom name="bottle" type="cylinder" size="0.02 0.04" rgba="0.12 0.25 0.9 1" mass="0.06" '
    'condim="4" friction="1 0.01 0.001" solref="0.01 1"/>',
}
OBJECT_HALF_HEIGHT = {"ball": 0.025, "box": 0.021, "bottle": 0.04}  # [m]


def _arm_xml(
    prefix: str,
    geo: ArmGeometry,
    pos: np.ndarray,
    link_cls: str,
    finger_cls: str,
    arm_rgba: str | None,
    hand_rgba: str | None,
) -> str:
    arm_c = f' rgba="{arm_rgba}"' if arm_rgba else ""
    hand_c = f' rgba="{hand_rgba}"' if hand_rgba else ""
    fl = geo.finger
    taxels = []
    for side, sgn in (("a", 1), ("b", -1)):
        for j in range(3):
            x = 0.01 + (j + 0.5) * (fl - 0.01) / 3.0
            taxels.append((side, sgn, j, x))

    def finger(side: str, sgn: int) -> str:
        sites = "".join(
            f'<site name="{prefix}_t{side}{j}" class="taxel" pos="{x:.4f} {-sgn * 0.006:.4f} 0"/>'
            for s, _, j, x in taxels
            if s == side
        )
        return (
            f'<body name="{prefix}_finger_{side}" pos="{geo.palm:.4f} 0 0">'
            f'<joint name="{prefix}_f{side}" class="{finger_cls}" axis="0 {sgn} 0"/>'
            f'<geom name="{prefix}_fg{side}" class="{finger_cls}" pos="{fl / 2:.4f} {sgn * 0.012:.4f} 0" '
            f'size="{fl / 2:.4f} 0.012 0.02"{hand_c} mass="0.03"/>{sites}</body>'
        )

    return f"""
      <body name="{prefix}_shoulder" pos="{pos[0]:.4f} {pos[1]:.4f} {pos[2]:.4f}" gravcomp="1">
        <joint name="{prefix}_yaw" class="{link_cls}" axis="0 0 1" range="-1.6 1.6"/>
        <joint name="{prefix}_pitch" class="{link_cls}" axis="0 1 0" range="-1.7 1.7"/>
        <geom name="{prefix}_upper" class="{link_cls}" fromto="0 0 0 {geo.upper:.4f} 0 0" size="0.028"{arm_c}
              mass="0.4"/>
        <body name="{prefix}_forearm" pos="{geo.upper:.4f} 0 0" gravcomp="1">
          <joint name="{prefix}_elbow" class="{link_cls}" axis="0 1 0" range="-0.2 2.6"/>
          <geom name="{prefix}_fore" class="{link_cls}" fromto="0 0 0 {geo.fore:.4f} 0 0" size="0.024"{arm_c}
                mass="0.3"/>
          <body name="{prefix}_hand" pos="{geo.fore:.4f} 0 0" gravcomp="1">
            <joint name="{prefix}_wrist" class="{link_cls}" axis="0 1 0" range="-1.6 2.2"/>
            <geom name="{prefix}_palm" type="box" pos="{geo.palm / 2:.4f} 0 0"
                  size="{geo.palm / 2:.4f} 0.058 0.018"
                  {hand_c or 'rgba="0.88 0.88 0.9 1"'} mass="0.1"/>
            <site name="{prefix}_grasp" pos="{geo.hand:.4f} 0 0" size="0.005" rgba="0 0 0 0"/>
            {finger("a", 1)}
            {finger("b", -1)}
          </body>
        </body>
      </body>"""


def _actuators(prefix: str) -> str:
    out = []
    for j, kp in (("yaw", 120), ("pitch", 200), ("elbow", 150), ("wrist", 60)):
        out.append(
            f'<position name="{prefix}_{j}_servo" joint="{prefix}_{j}" kp="{kp}" kv="{kp * 0.12:.1f}" '
            'forcerange="-40 40"/>'
        )
    for s in ("a", "b"):
        out.append(
            f'<position name="{prefix}_f{s}_servo" joint="{prefix}_f{s}" kp="300" kv="6" '
            'forcerange="-6 6" ctrlrange="-0.02 0.07"/>'
        )
    return "\n    ".join(out)


def _sensors(prefix: str) -> str:
    return "\n    ".join(
        f'<touch name="{prefix}_T{i}{j}" site="{prefix}_t{s}{j}"/>'
        for i, s in enumerate("ab")
        for j in range(3)
    )


def _camera_axes(pos: np.ndarray, target: np.ndarray) -> str:
    f = target - pos
    f /= np.linalg.norm(f)
    x = np.cross(f, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(x, f)
    return " ".join(f"{v:.5f}" for v in (*x, *y))


def _rgba(values: tuple[float, ...] | list[float]) -> str:
    vals = [float(v) for v in values]
    if len(vals) not in (3, 4) or not all(0.0 <= v <= 1.0 for v in vals):
        raise ConfigError(
            f"demonstrator rgba={list(values)}: expected 3 or 4 numbers in [0, 1], e.g. [0.9, 0.7, 0.55, 1]"
        )
    if len(vals) == 3:
        vals.append(1.0)
    return " ".join(f"{v:.3f}" for v in vals)


class Humanoid:
    """The humanoid, its table, objects and the demonstrator.

    Args:
        width: Camera image width [px].
        height: Camera image height [px].
        fovy: Vertical field of view of the head camera [deg].
        side: Where the demonstrator stands: ``"opposite"``, ``"left"`` or ``"right"`` (40 degrees
            round the table towards the robot's left or right).
        human_rgba: The demonstrator's hand colour (RGB or RGBA in [0, 1]).
        sleeve_rgba: The demonstrator's sleeve (upper arm, forearm) colour.

    Raises:
        ConfigError: For an unknown side, a bad colour or a size the renderer cannot make.
    """

    camera_name = "head_cam"

    def __init__(
        self,
        width: int = 320,
        height: int = 240,
        fovy: float = 50.0,
        side: str = "opposite",
        human_rgba: tuple[float, ...] = (0.9, 0.68, 0.55, 1.0),
        sleeve_rgba: tuple[float, ...] = (0.2, 0.2, 0.22, 1.0),
    ) -> None:
        if side not in SIDES:
            raise ConfigError(f"demonstrator side {side!r}: expected one of {sorted(SIDES)}")
        if not (16 <= width <= 1280 and 12 <= height <= 960):
            raise ConfigError(f"camera size {width}x{height}: expected 16..1280 x 12..960 pixels")
        self.width, self.height, self.side = int(width), int(height), side
        az = math.radians(SIDES[side])
        # Human shoulder: on a circle round the table centre, facing the centre; offset to its left.
        out = np.array([math.cos(az), math.sin(az)])
        left = np.array([-out[1], out[0]]) * -1.0  # the human faces -out; its left is -perp
        hpos = np.array([*(out * _HUMAN_RADIUS + left * _HUMAN_LATERAL), _HUMAN_HEIGHT])
        self.human_yaw = math.atan2(-out[1], -out[0])
        self._human_base = hpos
        cam_pos = _ROBOT_BASE + _HEAD + np.array([0.04, 0.0, 0.0])
        cam_target = np.array([-0.02, 0.0, 0.0])
        arms = "".join(
            _arm_xml(a, ROBOT_ARM, _SHOULDER_OFFSET[a], "link", "finger", None, None)
            for a in ("left", "right")
        )
        hand = _rgba(human_rgba)
        sleeve = _rgba(sleeve_rgba)
        human_arm = _arm_xml("human", HUMAN_ARM, np.zeros(3), "link", "hfinger", sleeve, hand)
        objects = "".join(
            f'<body name="{k}_body" pos="{0.3 + 0.1 * i} 0.6 0.1"><freejoint name="{k}_free"/>'
            f"{_OBJECT_XML[k]}</body>"
            for i, k in enumerate(OBJECTS)
        )
        xml = _XML.read_text().format(
            offwidth=max(640, self.width),
            offheight=max(480, self.height),
            cam_xyaxes=_camera_axes(cam_pos, cam_target),
            head_pos=" ".join(f"{v:.4f}" for v in _HEAD),
            fovy=f"{fovy:.2f}",
            robot_arms=arms,
            human_pos=" ".join(f"{v:.4f}" for v in hpos),
            human_yaw=f"{self.human_yaw:.5f}",
            sleeve_rgba=sleeve,
            hand_rgba=hand,
            human_arm=human_arm,
            objects=objects,
            actuators="\n    ".join(_actuators(a) for a in ARMS),
            sensors="\n    ".join(_sensors(a) for a in ARMS),
        )
        self.model = load_model(xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._jnt = {a: [m.joint(f"{a}_{j}").id for j in ("yaw", "pitch", "elbow", "wrist")] for a in ARMS}
        self._qadr = {a: np.array([m.jnt_qposadr[j] for j in ids]) for a, ids in self._jnt.items()}
        self._dadr = {a: np.array([m.jnt_dofadr[j] for j in ids]) for a, ids in self._jnt.items()}
        self._fq = {a: np.array([m.jnt_qposadr[m.joint(f"{a}_f{s}").id] for s in "ab"]) for a in ARMS}
        self._fd = {a: np.array([m.jnt_dofadr[m.joint(f"{a}_f{s}").id] for s in "ab"]) for a in ARMS}
        self._act = {
            a: np.array([m.actuator(f"{a}_{j}_servo").id for j in ("yaw", "pitch", "elbow", "wrist")])
            for a in ARMS
        }
        self._fact = {a: np.array([m.actuator(f"{a}_f{s}_servo").id for s in "ab"]) for a in ARMS}
        self._touch = {
            a: np.array([m.sensor_adr[m.sensor(f"{a}_T{i}{j}").id] for i in range(2) for j in range(3)])
            for a in ARMS
        }
        self._grasp_site = {a: m.site(f"{a}_grasp").id for a in ARMS}
        self._obj_body = {k: m.body(f"{k}_body").id for k in OBJECTS}
        self._obj_geom = {k: m.geom(k).id for k in OBJECTS}
        self._obj_qadr = {k: m.jnt_qposadr[m.joint(f"{k}_free").id] for k in OBJECTS}
        self._obj_dadr = {k: m.jnt_dofadr[m.joint(f"{k}_free").id] for k in OBJECTS}
        self._table_geom = m.geom("table").id
        self._finger_geoms = {a: {m.geom(f"{a}_fga").id, m.geom(f"{a}_fgb").id} for a in ARMS}
        self._hand_geoms = {a: self._finger_geoms[a] | {m.geom(f"{a}_palm").id} for a in ARMS}
        # ground-truth label of every geom: 1 robot, 2 human, 3+k object k, 0 scene
        robot_root = m.body("robot").id
        human_root = m.body("human").id
        self._geom_label = np.zeros(m.ngeom, dtype=np.int32)
        for g in range(m.ngeom):
            b = m.geom_bodyid[g]
            root = b
            while m.body_parentid[root] != 0:
                root = m.body_parentid[root]
            if root == robot_root:
                self._geom_label[g] = 1
            elif root == human_root:
                self._geom_label[g] = 2
        for k, name in enumerate(OBJECTS):
            self._geom_label[self._obj_geom[name]] = 3 + k
        self._renderer: Any = None  # one renderer for colour and segmentation frames
        self.frames_rendered = 0
        self.reset()

    # ------------------------------------------------------------------ geometry
    def shoulder(self, arm: str) -> tuple[np.ndarray, float]:
        """World position of ``arm``'s shoulder [m] and the heading of its forward axis [rad]."""
        self._check_arm(arm)
        if arm == "human":
            return self._human_base.copy(), self.human_yaw
        return _ROBOT_BASE + _SHOULDER_OFFSET[arm], 0.0

    def body_position(self, arm: str) -> np.ndarray:
        """World position of the body ``arm`` belongs to [m]: the robot's base or the human's shoulder."""
        self._check_arm(arm)
        return self._human_base.copy() if arm == "human" else _ROBOT_BASE.copy()

    def geometry(self, arm: str) -> ArmGeometry:
        """Link lengths of ``arm``."""
        self._check_arm(arm)
        return HUMAN_ARM if arm == "human" else ROBOT_ARM

    def posture(self, arm: str, yaw: float, reach: float, height: float, tilt: float = 0.0) -> np.ndarray:
        """Joint angles that put ``arm``'s grasp point at a location in its shoulder frame.

        The hand points straight down (plus ``tilt``).  Locations out of reach are clipped to the
        reachable annulus.

        Args:
            arm: ``"left"``, ``"right"`` or ``"human"``.
            yaw: Heading of the grasp point seen from the shoulder [rad].
            reach: Horizontal distance of the grasp point from the shoulder axis [m].
            height: Height of the grasp point above the table [m].
            tilt: Extra wrist pitch [rad].

        Returns:
            Joint angles (yaw, pitch, elbow, wrist) [rad], shape (4,).
        """
        geo = self.geometry(arm)
        base, _ = self.shoulder(arm)
        dz = (height + geo.hand) - (base[2] - TABLE_Z)  # wrist height relative to the shoulder
        r = max(float(reach), 0.02)
        d = math.hypot(r, dz)
        dmax, dmin = (geo.upper + geo.fore) * 0.995, abs(geo.upper - geo.fore) + 0.05
        if d > dmax or d < dmin:
            s = min(max(d, dmin), dmax) / d
            r, dz, d = r * s, dz * s, min(max(d, dmin), dmax)
        cos_e = (d * d - geo.upper**2 - geo.fore**2) / (2 * geo.upper * geo.fore)
        elbow = math.acos(max(-1.0, min(1.0, cos_e)))
        phi = math.atan2(-dz, r)  # downward angle of the wrist seen from the shoulder
        pitch = phi - math.atan2(geo.fore * math.sin(elbow), geo.upper + geo.fore * math.cos(elbow))
        wrist = math.pi / 2 - pitch - elbow + tilt
        return np.array([yaw, pitch, elbow, wrist])

    def synergy_coords(self, arm: str, point: np.ndarray) -> np.ndarray:
        """(yaw, reach, height) of a world point in ``arm``'s shoulder frame (the args of :meth:`posture`)."""
        base, heading = self.shoulder(arm)
        rel = np.asarray(point, float)[:2] - base[:2]
        yaw = (math.atan2(rel[1], rel[0]) - heading + math.pi) % (2 * math.pi) - math.pi
        return np.array([yaw, float(np.hypot(*rel)), float(point[2]) - TABLE_Z])

    def posture_at(self, arm: str, point: np.ndarray, tilt: float = 0.0) -> np.ndarray:
        """Joint angles that put ``arm``'s grasp point at the world ``point`` [m], hand down."""
        base, heading = self.shoulder(arm)
        rel = np.asarray(point, float)[:2] - base[:2]
        yaw = math.atan2(rel[1], rel[0]) - heading
        yaw = (yaw + math.pi) % (2 * math.pi) - math.pi
        return self.posture(arm, yaw, float(np.hypot(*rel)), float(point[2]), tilt)

    # ------------------------------------------------------------------ state
    def reset(
        self,
        objects: dict[str, np.ndarray] | None = None,
        arms: dict[str, np.ndarray] | None = None,
        fingers: dict[str, float] | None = None,
    ) -> None:
        """Put the scene in a given state (objects at rest, arms at postures) and zero velocities.

        Args:
            objects: Object name -> (x, y) table position [m] (or (x, y, z)); others are parked.
            arms: Arm name -> joint angles (4,) [rad]; others at their home posture.
            fingers: Arm name -> finger opening [m]; others open.
        """
        mujoco.mj_resetData(self.model, self.data)
        d = self.data
        for a in ARMS:
            q = self.home(a) if not arms or a not in arms else np.asarray(arms[a], float)
            d.qpos[self._qadr[a]] = q
            d.ctrl[self._act[a]] = q
            op = 0.05 if not fingers or a not in fingers else float(fingers[a])
            d.qpos[self._fq[a]] = op
            d.ctrl[self._fact[a]] = op
        for i, k in enumerate(OBJECTS):
            if objects and k in objects:
                p = np.asarray(objects[k], float)
                pos = np.array([p[0], p[1], p[2] if p.size > 2 else TABLE_Z + OBJECT_HALF_HEIGHT[k] + 0.0005])
            else:
                pos = self.parking(k, i)
            self.place_object(k, pos)
        mujoco.mj_forward(self.model, d)

    @staticmethod
    def parking(name: str, index: int | None = None) -> np.ndarray:
        """A resting place for an object that is not in play (on the table, off the action paths)."""
        i = OBJECTS.index(Humanoid._check_obj(name)) if index is None else index
        spots = [(0.17, 0.28), (0.24, 0.14), (0.09, 0.36)]
        x, y = spots[i]
        return np.array([x, y, TABLE_Z + OBJECT_HALF_HEIGHT[name] + 0.0005])

    def place_object(self, name: str, pos: np.ndarray) -> None:
        """Teleport object ``name`` to ``pos`` (x, y, z) [m], upright and at rest."""
        a = self._obj_qadr[self._check_obj(name)]
        self.data.qpos[a : a + 3] = pos
        self.data.qpos[a + 3 : a + 7] = (1, 0, 0, 0)
        self.data.qvel[self._obj_dadr[name] : self._obj_dadr[name] + 6] = 0.0

    def home_point(self, arm: str) -> np.ndarray:
        """Where ``arm``'s grasp point rests, world (3,) [m].

        For the demonstrator the rest point keeps its place relative to the demonstrator's own
        shoulder and heading (``HOME_POINTS["human"]`` is where it lies when the demonstrator stands
        opposite), so a demonstrator standing elsewhere rests its hand in its own frame.
        """
        self._check_arm(arm)
        if arm != "human":
            return HOME_POINTS[arm].copy()
        opposite = np.array([_HUMAN_RADIUS, -_HUMAN_LATERAL])  # the shoulder when standing opposite
        rel = HOME_POINTS["human"][:2] - opposite
        ang = self.human_yaw - math.pi  # rotation from the opposite stance to this one
        c, s_ = math.cos(ang), math.sin(ang)
        xy = self._human_base[:2] + np.array([c * rel[0] - s_ * rel[1], s_ * rel[0] + c * rel[1]])
        return np.array([xy[0], xy[1], HOME_POINTS["human"][2]])

    def home(self, arm: str) -> np.ndarray:
        """The arm's home posture: hand raised and retracted to the arm's own left [rad]."""
        return self.posture_at(arm, self.home_point(arm))

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` steps of ``timestep`` seconds."""
        mujoco.mj_step(self.model, self.data, int(n))

    @property
    def timestep(self) -> float:
        """Physics step [s]."""
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return float(self.data.time)

    def set_arm_target(self, arm: str, q: np.ndarray) -> None:
        """Command ``arm``'s joint position servos to ``q`` (4,) [rad]."""
        self.data.ctrl[self._act[self._check_arm(arm)]] = np.asarray(q, float)

    def set_fingers(self, arm: str, opening: float) -> None:
        """Command both fingers of ``arm`` to slide position ``opening`` [m] (0 closed, 0.05 open)."""
        self.data.ctrl[self._fact[self._check_arm(arm)]] = float(opening)

    # ------------------------------------------------------------------ readings
    def joint_angles(self, arm: str) -> np.ndarray:
        """Arm joint angles (yaw, pitch, elbow, wrist) [rad], shape (4,)."""
        return self.data.qpos[self._qadr[self._check_arm(arm)]].copy()

    def joint_velocities(self, arm: str) -> np.ndarray:
        """Arm joint velocities [rad/s], shape (4,)."""
        return self.data.qvel[self._dadr[self._check_arm(arm)]].copy()

    def finger_opening(self, arm: str) -> np.ndarray:
        """Slide position of the two fingers [m], shape (2,)."""
        return self.data.qpos[self._fq[self._check_arm(arm)]].copy()

    def finger_velocities(self, arm: str) -> np.ndarray:
        """Slide velocity of the two fingers [m/s], shape (2,)."""
        return self.data.qvel[self._fd[self._check_arm(arm)]].copy()

    def finger_touch(self, arm: str) -> np.ndarray:
        """Normal force on the taxels ``T_ij`` of the two fingers [N], shape (2, 3)."""
        return self.data.sensordata[self._touch[self._check_arm(arm)]].reshape(2, 3).copy()

    def grasp_point(self, arm: str) -> np.ndarray:
        """World position of the point between ``arm``'s fingers [m] (ground truth), shape (3,)."""
        return self.data.site_xpos[self._grasp_site[self._check_arm(arm)]].copy()

    def object_position(self, name: str) -> np.ndarray:
        """World position of object ``name`` [m] (ground truth), shape (3,)."""
        return self.data.xpos[self._obj_body[self._check_obj(name)]].copy()

    def object_contacts(self, name: str) -> set[str]:
        """What object ``name`` touches: any of ``"table"``, ``"<arm>_finger"``, ``"<arm>_hand"``."""
        g = self._obj_geom[self._check_obj(name)]
        out: set[str] = set()
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 != g and c.geom2 != g:
                continue
            other = c.geom2 if c.geom1 == g else c.geom1
            if other == self._table_geom:
                out.add("table")
            for a in ARMS:
                if other in self._finger_geoms[a]:
                    out.add(f"{a}_finger_{'a' if self.model.geom(other).name.endswith('a') else 'b'}")
                if other in self._hand_geoms[a]:
                    out.add(f"{a}_hand")
        return out

    def holder(self, name: str) -> str | None:
        """The arm holding object ``name`` (both fingers in contact, object off the table), else None."""
        c = self.object_contacts(name)
        for a in ARMS:
            if f"{a}_finger_a" in c and f"{a}_finger_b" in c and "table" not in c:
                return a
        return None

    # ------------------------------------------------------------------ camera
    def _render(self, segmentation: bool) -> np.ndarray:
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, self.height, self.width)
        r = self._renderer
        if segmentation:
            r.enable_segmentation_rendering()
        try:
            r.update_scene(self.data, camera=self.camera_name)
            img = np.array(r.render(), copy=True)
        finally:
            if segmentation:
                r.disable_segmentation_rendering()
        return img

    def camera_frame(self) -> np.ndarray:
        """The head camera's RGB image, shape (H, W, 3), uint8, top row first."""
        self.frames_rendered += 1
        return self._render(False).astype(np.uint8)

    def segmentation(self) -> np.ndarray:
        """Ground-truth label image (0 scene, 1 robot, 2 human, 3+k object k), shape (H, W), int32.

        For measuring perception errors only; nothing the robot perceives comes from here.
        """
        seg = self._render(True)
        ids, types = seg[..., 0], seg[..., 1]
        out = np.zeros(ids.shape, dtype=np.int32)
        is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
        out[is_geom] = self._geom_label[ids[is_geom]]
        return out

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u right, v down) of world points [m], shape (N, 2) from (N, 3)."""
        cam = self.model.camera(self.camera_name).id
        pos = self.data.cam_xpos[cam]
        rot = self.data.cam_xmat[cam].reshape(3, 3)
        p = (np.atleast_2d(points) - pos) @ rot  # camera frame: x right, y up, -z forward
        f = 0.5 * self.height / math.tan(math.radians(self.model.cam_fovy[cam]) / 2)
        u = self.width / 2 + f * p[:, 0] / -p[:, 2]
        v = self.height / 2 - f * p[:, 1] / -p[:, 2]
        return np.stack([u, v], axis=1)

    def close(self) -> None:
        """Free the renderers (idempotent)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> Humanoid:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def _check_arm(arm: str) -> str:
        if arm not in ARMS:
            raise UnknownNameError(f"unknown arm {arm!r}; expected one of {list(ARMS)}")
        return arm

    @staticmethod
    def _check_obj(name: str) -> str:
        if name not in OBJECTS:
            raise UnknownNameError(f"unknown object {name!r}; expected one of {list(OBJECTS)}")
        return name
