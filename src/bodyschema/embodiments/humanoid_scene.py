"""The humanoid's scene as MJCF: geometry, the arms, the objects and the demonstrator.

:func:`scene_xml` fills ``humanoid.xml`` (the table, the robot's torso and head camera, the
demonstrator's torso) with the generated parts: two robot arms and the demonstrator's arm
(shoulder yaw and pitch, elbow, wrist, two sliding fingers with three touch taxels each), their
position servos and touch sensors, and the three objects.  The geometry constants here are the
body's design (the paper's iCub, scaled to the table), not experiment parameters.

World frame: origin on the table top at its centre, +x away from the robot, +z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from bodyschema.config import Config, param
from bodyschema.embodiments.person_mjcf import PERSON, person_parts
from bodyschema.errors import ConfigError

__all__ = [
    "ARMS",
    "ROBOT_ARMS",
    "DEMONSTRATORS",
    "OBJECTS",
    "SIDES",
    "TABLE_Z",
    "HOME_POINTS",
    "WORKSPACE",
    "OBJECT_HALF_HEIGHT",
    "HUMAN_HAND_RGBA",
    "SLEEVE_RGBA",
    "ArmGeometry",
    "ROBOT_ARM",
    "HUMAN_ARM",
    "ROBOT_BASE",
    "SHOULDER_OFFSET",
    "HUMAN_RADIUS",
    "HUMAN_LATERAL",
    "scene_xml",
    "rgba_text",
    "SceneConfig",
    "DISTRACTOR_POS",
]

DISTRACTOR_POS = np.array([0.12, 0.2])  # the white mug's place on the table, world (x, y) [m]
ROBOT_RGBA = (0.88, 0.88, 0.9, 1.0)  # the robot's white


class SceneConfig(Config):
    """How the scene looks: the flat cartoon of the first experiments, or a lit scene.

    ``lighting="lit"`` adds a directional light (a window's sun) that casts shadows (a 512 shadow
    map, enough for 160x120 and 320x240 images, see DESIGN.md), dims the headlight, and gives the
    table a wood-grain texture.  ``distractor`` puts a white mug of the robot's own colour on the
    table, in view but outside the arm's babbled workspace, so the own body cannot be found by its
    colour alone.
    """

    lighting: Literal["flat", "lit"] = param(
        "flat", doc="'flat': even light, no shadows, plain table; 'lit': directional light with shadows"
    )
    distractor: bool = param(False, doc="a static white mug, the robot's colour, on the table in view")


_XML = Path(__file__).with_name("humanoid.xml")

ARMS = ("left", "right", "human")
ROBOT_ARMS = ("left", "right")
DEMONSTRATORS = ("twin", "person")  # an arm built like the robot's, or a person's own body
# The person's 40 capsules at MuJoCo's default 28 x 16 facets tripled the CPU render time of a frame
# (19 -> 57 ms at 160x120, lit); 16 x 8 facets render in 22 ms and look the same at that size.
PERSON_MESH_QUALITY = ' numslices="16" numstacks="8"'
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
ROBOT_BASE = np.array([-0.40, 0.0, 0.0])
SHOULDER_OFFSET = {"left": np.array([0.14, 0.15, 0.13]), "right": np.array([0.14, -0.15, 0.13])}
HEAD = np.array([-0.08, 0.0, 0.64])  # head (camera) position relative to the robot base [m]
HUMAN_RADIUS = 0.36  # distance of the human shoulder from the table centre [m]
HUMAN_HEIGHT = 0.30  # human shoulder height above the table [m]
HUMAN_LATERAL = 0.06  # human shoulder offset to its left [m]

_OBJECT_XML = {
    "ball": '<geom name="ball" type="sphere" size="0.025" rgba="0.85 0.1 0.1 1" mass="0.06" '
    'condim="6" friction="1 0.01 0.01" solref="0.01 1"/>',
    "box": '<geom name="box" type="box" size="0.021 0.021 0.021" rgba="0.1 0.7 0.2 1" mass="0.06" '
    'condim="4" friction="1 0.01 0.001" solref="0.01 1"/>',
    "bottle": '<geom name="bottle" type="cylinder" size="0.02 0.04" rgba="0.12 0.25 0.9 1" mass="0.06" '
    'condim="4" friction="1 0.01 0.001" solref="0.01 1"/>',
}
OBJECT_HALF_HEIGHT = {"ball": 0.025, "box": 0.021, "bottle": 0.04}  # [m]

WORKSPACE = np.array([-0.06, 0.0])  # centre of the action workspace on the table, world (x, y) [m]
HUMAN_HAND_RGBA = (0.9, 0.68, 0.55, 1.0)  # the demonstrator's hand: skin
SLEEVE_RGBA = (0.2, 0.2, 0.22, 1.0)  # the demonstrator's sleeve (upper arm, forearm)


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


def rgba_text(values: tuple[float, ...] | list[float]) -> str:
    vals = [float(v) for v in values]
    if len(vals) not in (3, 4) or not all(0.0 <= v <= 1.0 for v in vals):
        raise ConfigError(
            f"demonstrator rgba={list(values)}: expected 3 or 4 numbers in [0, 1], e.g. [0.9, 0.7, 0.55, 1]"
        )
    if len(vals) == 3:
        vals.append(1.0)
    return " ".join(f"{v:.3f}" for v in vals)


def scene_xml(
    width: int,
    height: int,
    fovy: float,
    side: str,
    human_rgba: tuple[float, ...] | list[float],
    sleeve_rgba: tuple[float, ...] | list[float],
    scene: SceneConfig | None = None,
    demonstrator: str = "twin",
    skin_rgba: tuple[float, ...] | list[float] = HUMAN_HAND_RGBA,
) -> tuple[str, np.ndarray, float]:
    """The scene's MJCF for a head camera of ``width`` x ``height`` px and the demonstrator at ``side``.

    Args:
        width: Camera image width [px] (sizes the offscreen buffer).
        height: Camera image height [px].
        fovy: Vertical field of view of the head camera [deg].
        side: Where the demonstrator stands: a key of :data:`SIDES`.
        human_rgba: The demonstrator's hand colour (RGB or RGBA in [0, 1]).
        sleeve_rgba: The demonstrator's sleeve colour.
        scene: Lighting and distractor (the flat scene without a distractor by default).
        demonstrator: ``"twin"`` (an arm built like the robot's, named ``"human"``) or ``"person"``
            (a human body of its own, :mod:`bodyschema.embodiments.person_mjcf`; ``human_rgba``
            colours its hands, skin or glove).
        skin_rgba: The person's face and wrists (a person only).

    Returns:
        ``(xml, base (3,) [m], yaw [rad])``: the twin's shoulder or the person's root, and its heading.

    Raises:
        ConfigError: For an unknown side or demonstrator, or a bad colour.
    """
    if side not in SIDES:
        raise ConfigError(f"demonstrator side {side!r}: expected one of {sorted(SIDES)}")
    if demonstrator not in DEMONSTRATORS:
        raise ConfigError(f"demonstrator {demonstrator!r}: expected one of {list(DEMONSTRATORS)}")
    az = math.radians(SIDES[side])
    # Human shoulder: on a circle round the table centre, facing the centre; offset to its left.
    out = np.array([math.cos(az), math.sin(az)])
    left = np.array([-out[1], out[0]]) * -1.0  # the human faces -out; its left is -perp
    hpos = np.array([*(out * HUMAN_RADIUS + left * HUMAN_LATERAL), HUMAN_HEIGHT])
    human_yaw = math.atan2(-out[1], -out[0])
    cam_pos = ROBOT_BASE + HEAD + np.array([0.04, 0.0, 0.0])
    cam_target = np.array([-0.02, 0.0, 0.0])
    arms = "".join(
        _arm_xml(a, ROBOT_ARM, SHOULDER_OFFSET[a], "link", "finger", None, None) for a in ("left", "right")
    )
    hand = rgba_text(human_rgba)
    sleeve = rgba_text(sleeve_rgba)
    objects = "".join(
        f'<body name="{k}_body" pos="{0.3 + 0.1 * i} 0.6 0.1"><freejoint name="{k}_free"/>'
        f"{_OBJECT_XML[k]}</body>"
        for i, k in enumerate(OBJECTS)
    )
    look = _look(scene or SceneConfig())
    if demonstrator == "person":
        hpos = np.array([*(out * PERSON.torso_radius), TABLE_Z])
    parts = _demonstrator(demonstrator, hpos, human_yaw, hand, sleeve, look, rgba_text(skin_rgba))
    xml = _XML.read_text().format(
        offwidth=max(640, int(width)),
        offheight=max(480, int(height)),
        cam_xyaxes=_camera_axes(cam_pos, cam_target),
        head_pos=" ".join(f"{v:.4f}" for v in HEAD),
        fovy=f"{fovy:.2f}",
        robot_arms=arms,
        hand_rgba=hand,
        objects=objects,
        **parts,
        **look,
    )
    return xml, hpos, human_yaw


def _demonstrator(
    kind: str, base: np.ndarray, yaw: float, hand: str, sleeve: str, look: dict[str, str], skin: str
) -> dict[str, str]:
    """The template's demonstrator fields: body, defaults, actuators, sensors (person materials to look)."""
    if kind == "twin":
        human_arm = _arm_xml("human", HUMAN_ARM, np.zeros(3), "link", "hfinger", sleeve, hand)
        pos = " ".join(f"{v:.4f}" for v in base)
        return {
            "demonstrator": _TWIN_BODY.format(pos=pos, yaw=f"{yaw:.5f}", sleeve=sleeve, arm=human_arm),
            "person_defaults": "",
            "quality": "",
            "actuators": "\n    ".join(_actuators(a) for a in ARMS),
            "sensors": "\n    ".join(_sensors(a) for a in ARMS),
        }
    person = person_parts(base, yaw, skin, hand, sleeve)
    look["assets"] = _with_materials(look["assets"], person.materials)
    return {
        "demonstrator": "    " + person.body,
        "person_defaults": person.defaults,
        "quality": PERSON_MESH_QUALITY,
        "actuators": "\n    ".join([*(_actuators(a) for a in ROBOT_ARMS), person.actuators]),
        "sensors": "\n    ".join([*(_sensors(a) for a in ROBOT_ARMS), person.sensors]),
    }


_TWIN_BODY = """    <body name="human" pos="{pos}" euler="0 0 {yaw}">
      <geom name="human_torso" type="box" pos="-0.1 -0.08 -0.15" size="0.06 0.16 0.25" rgba="{sleeve}"
            contype="0" conaffinity="0"/>
      {arm}
    </body>"""


def _with_materials(assets: str, materials: str) -> str:
    """The template's asset block with ``materials`` added (a new block if there was none)."""
    if not assets:
        return f"  <asset>\n{materials}  </asset>\n"
    return assets.replace("  </asset>\n", f"{materials}  </asset>\n")


def _look(scene: SceneConfig) -> dict[str, str]:
    """The template's lighting, table and distractor fields for ``scene``."""
    flat = scene.lighting == "flat"
    mug = ""
    if scene.distractor:
        x, y = DISTRACTOR_POS
        mug = (
            f'    <geom name="distractor" type="cylinder" pos="{x} {y} 0.045" size="0.03 0.045" '
            f'rgba="{rgba_text(ROBOT_RGBA)}"/>\n'
        )
    if flat:
        return {
            "shadowsize": "0",
            "head_ambient": "0.5 0.5 0.5",
            "head_diffuse": "0.4 0.4 0.4",
            "key_diffuse": "0.3 0.3 0.3",
            "assets": "",
            "lights": "",
            "table_material": "",
            "distractor": mug,
        }
    return {
        "shadowsize": "512",
        "head_ambient": "0.35 0.35 0.35",
        "head_diffuse": "0.15 0.15 0.15",
        "key_diffuse": "0.15 0.15 0.15",
        "assets": (
            '  <asset>\n    <texture name="wood" type="2d" builtin="flat" rgb1="0.5 0.35 0.23" '
            'rgb2="0.36 0.25 0.15" mark="random" random="0.3" width="256" height="256"/>\n'
            '    <material name="table_mat" texture="wood" texrepeat="3 3" reflectance="0.05"/>\n'
            "  </asset>\n"
        ),
        "lights": (
            '    <light name="sun" directional="true" pos="0.8 0.6 1.6" dir="-0.45 -0.35 -1" '
            'diffuse="0.85 0.82 0.76" specular="0.1 0.1 0.1" castshadow="true"/>\n'
        ),
        "table_material": ' material="table_mat"',
        "distractor": mug,
    }
